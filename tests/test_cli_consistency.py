"""One command line: every command's --help, the unit-aware quantity parser, the shared option
names, --version, thermo catalog, the kernel-compilation notice and hylaunch retune."""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import typer.main

from cli_stderr import stderr_lines
from hylaunch.cli import _register, app, main, options
from hylaunch.errors import InputError
from hylaunch.units import (
    ATM,
    G0,
    LBF,
    PSI,
    parse_ambient,
    parse_angle,
    parse_force,
    parse_length,
    parse_mass,
    parse_pressure,
    parse_quantity,
    parse_time,
)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _commands() -> list[tuple[str, ...]]:
    """Every leaf command of the app as its word path, e.g. ("thermo", "point")."""
    _register()
    root = typer.main.get_command(app)
    out = []

    def walk(cmd, path):
        subs = getattr(cmd, "commands", None)
        if subs:
            for name, sub in subs.items():
                walk(sub, (*path, name))
        else:
            out.append(path)

    walk(root, ())
    return sorted(out)


COMMANDS = _commands()


def _help(capsys, words) -> str:
    assert main([*words, "--help"]) == 0
    return capsys.readouterr().out


def _rows(text: str) -> dict[str, tuple[str, str]]:
    """Option -> (its spec column, its help with wrapped lines joined) of click's plain help."""
    rows: dict[str, tuple[str, str]] = {}
    name = None
    for line in text.splitlines():
        if re.match(r"^  --[a-z]", line):
            spec, _, helptext = line.strip().partition("  ")
            name = spec.split()[0]
            rows[name] = (spec, helptext.strip())
        elif name and line.startswith("   "):
            spec, helptext = rows[name]
            rows[name] = (spec, f"{helptext} {line.strip()}".strip())
        else:
            name = None
    return rows


# A unit in brackets ([-], [K], [s]) or in words (in s, in m s^-1 Pa^-n, a unit list).
UNIT = re.compile(
    r"\[[^\]]*[A-Za-z/\-][^\]]*\]|\bin (s|m|K|deg|m s\^-1)\b"
    r"|\b(Pa|N|s|m|kg|deg|g|K|W/m\^2) \(default\)"
)
QUANTITY_METAVARS = set(options.METAVAR.values()) | {
    "RATIO", "KELVIN", "SECONDS", "FACTOR", "ACCELERATION", "HEAT_FLUX", "ISP", "TEMPERATURE",
}  # fmt: skip


def test_every_command_is_walked():
    """Invariant: the walk finds the commands the product documents."""
    for words in [("fly",), ("mc",), ("retune",), ("report",), ("thermo", "point"),
                  ("thermo", "sweep"), ("thermo", "compare"), ("thermo", "catalog"),
                  ("motor", "simulate"), ("motor", "design")]:  # fmt: skip
        assert words in COMMANDS, words


@pytest.mark.parametrize("words", COMMANDS, ids=[" ".join(w) for w in COMMANDS])
def test_help_shows_units_and_defaults_and_no_bool_placeholder(capsys, words):
    """Output contract: in every command's --help, no option or argument shows a type
    placeholder (``<bool>``, ``<path>``, ``<int range>``, ``<str>``: each has a metavar such
    as FILE, DIR or N), every option that takes a value shows its default (or that it is
    required), and every quantity option (a unit-aware text or a float) names its unit."""
    text = _help(capsys, words)
    placeholders = re.findall(r"<[a-z][a-z ]*>", text)
    assert not placeholders, (words, placeholders)
    rows = _rows(text)
    assert rows, text
    command = typer.main.get_command(app)
    for w in words:
        command = command.commands[w]
    params = {p.opts[0]: p for p in command.params if getattr(p, "opts", None)}
    for name, (spec, helptext) in rows.items():
        if name == "--help":
            continue
        param = params[name]
        if getattr(param, "is_flag", False):
            assert len(spec.split()) == 1 or " / " in spec, (name, spec)
            continue
        assert re.search(r"default: |required\]", helptext), (words, name)
        metavar = spec.split()[1] if len(spec.split()) > 1 else ""
        is_float = param.bare_type() == "float"
        if metavar in QUANTITY_METAVARS or is_float:
            assert UNIT.search(helptext), (words, name, helptext)


def test_ambient_is_one_option_everywhere(capsys):
    """Invariant: the ambient pressure is --ambient in every command that takes it; the
    earlier spellings are hidden."""
    for words in [("thermo", "point"), ("thermo", "sweep"), ("motor", "simulate"),
                  ("motor", "design")]:  # fmt: skip
        rows = _rows(_help(capsys, words))
        assert "--ambient" in rows and "vacuum" in rows["--ambient"][1], words
        assert "--ambient-pressure" not in rows and "--pamb" not in rows


def test_hidden_ambient_alias_gives_the_same_motor_run(capsys):
    """Regression: motor simulate --ambient-pressure (the earlier spelling) and --ambient
    give identical summaries; both at once is a one-line error."""
    f = str(EXAMPLES / "motors" / "stage3_hybrid.toml")
    runs = []
    for opt in ("--ambient", "--ambient-pressure"):
        assert main(["motor", "simulate", f, opt, "20 kPa", "--json"]) == 0
        runs.append(json.loads(capsys.readouterr().out))
    assert runs[0] == runs[1]
    code = main(["motor", "simulate", f, "--ambient", "1 bar", "--ambient-pressure", "1 bar"])
    err = capsys.readouterr().err
    assert code == 2 and "not both" in err and len(stderr_lines(err)) == 1


def test_version(capsys):
    """Output contract: --version prints the installed distribution's version."""
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"hylaunch {version('hylaunch')}"


# ----------------------------------------------------------------------------- units


def test_conversion_factors_are_exact():
    """Closed form: the factors are the definitions (NIST SP 811, appendix B)."""
    assert parse_force("1 lbf", key="k") == 0.45359237 * 9.80665 == LBF
    assert parse_force("2 kN", key="k") == 2000.0
    assert parse_quantity("1 kgf", "force", key="k") == G0
    assert parse_time("6000 ms", key="k") == 6.0
    assert parse_time("2 min", key="k") == 120.0
    assert parse_pressure("30 bar") == 3.0e6
    assert parse_pressure("1 atm") == ATM == 101_325.0
    assert parse_pressure("1 psi") == PSI
    assert math.isclose(PSI, 6894.757293168361, rel_tol=1e-15)
    assert parse_length("400 km") == 4.0e5
    assert parse_length("1 nmi") == 1852.0 and parse_length("1 ft") == 0.3048
    assert parse_length("1 mi") == 1609.344
    assert parse_mass("10 kg") == 10.0 and parse_mass("1 lb") == 0.45359237
    assert parse_angle("180 deg") == math.pi and parse_angle("90") == math.pi / 2
    assert parse_angle("1.5 rad") == 1.5
    assert parse_ambient("vacuum") == 0.0 and parse_ambient("sea-level") == ATM


@pytest.mark.parametrize(
    ("text", "kind", "fragment"),
    [("2 furlongs", "length", "unknown length unit"), ("abc", "time", "expected a number"),
     ("-3 kg", "mass", "> 0"), ("inf N", "force", "expected a number")],
)  # fmt: skip
def test_bad_quantity_names_the_key(text, kind, fragment):
    """Robustness: a bad quantity is an InputError naming the option and the text."""
    with pytest.raises(InputError) as exc:
        parse_quantity(text, kind, key="--opt", positive=True)
    assert "--opt" in str(exc.value) and repr(text) in str(exc.value)
    assert fragment in str(exc.value)


def test_range_is_checked_in_si():
    """Robustness: the range check applies to the value in SI, and says so."""
    with pytest.raises(InputError, match=r"<= 1.5708 rad"):
        parse_quantity("100 deg", "angle", key="--pitch", default_unit="deg", maximum=math.pi / 2)


def test_design_quantities_with_units_equal_si(capsys):
    """Regression: motor design with '2 kN', '6000 ms', '30 bar' is the design with the same
    values in SI."""
    base = ["motor", "design", "--fuel", "paraffin", "--oxidizer", "n2o", "--eps", "8",
            "--ambient", "sea-level", "--json"]  # fmt: skip
    assert main([*base, "--thrust", "2 kN", "--burn-time", "6000 ms", "--pc", "30 bar"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main([*base, "--thrust", "2000", "--burn-time", "6", "--pc", "3000000"]) == 0
    b = json.loads(capsys.readouterr().out)
    assert a == b


_DESIGN = ["motor", "design", "--fuel", "paraffin", "--oxidizer", "n2o", "--thrust", "2 kN",
           "--burn-time", "6 s"]  # fmt: skip


def _recorded_design_inputs(monkeypatch, capsys, extra: list[str]) -> dict:
    """The keyword inputs motor design hands to design_hybrid for ``extra`` options (the
    design itself replaced by a recorder that stops the command: the conversion at the
    boundary is what is checked here; the designs are covered above)."""
    from hylaunch.propulsion import design

    seen = {}

    def record(*args, **kw):
        seen.update(kw)
        raise InputError("recorded")

    monkeypatch.setattr(design, "design_hybrid", record)
    assert main([*_DESIGN, *extra]) == 2
    assert "recorded" in capsys.readouterr().err
    return seen


@pytest.mark.parametrize(
    ("text", "isp_s"), [("250", 250.0), ("250 s", 250.0), ("2451.6625 m/s", 250.0)]
)
def test_design_isp_with_units_is_si(monkeypatch, capsys, text, isp_s):
    """Closed form: --isp '250 s', a bare 250 (s) and 2451.6625 m/s (c = g0 Isp, g0 =
    9.80665 m/s^2 exact) reach the design as 250 s (to rounding of the division)."""
    seen = _recorded_design_inputs(monkeypatch, capsys, ["--isp", text])
    assert seen["isp_target_s"] == pytest.approx(isp_s, rel=1e-15)


@pytest.mark.parametrize(
    ("text", "T_K"), [(None, 293.15), ("280", 280.0), ("280 K", 280.0), ("20 degC", 293.15)]
)
def test_design_tank_temperature_with_units_is_kelvin(monkeypatch, capsys, text, T_K):
    """Closed form: --tank-temperature '280 K', a bare 280 (K) and 20 degC (T = t + 273.15 K,
    ITS-90) reach the blowdown design in K; absent, the documented 293.15 K."""
    extra = ["--eps", "5", "--feed", "blowdown"]
    extra += [] if text is None else ["--tank-temperature", text]
    seen = _recorded_design_inputs(monkeypatch, capsys, extra)
    assert seen["blowdown_temperature_K"] == pytest.approx(T_K, rel=1e-15)


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [(["--isp", "5000 s"], ["--isp", "'5000 s'", "[1, 1000] s"]),
     (["--isp", "0"], ["--isp", "'0'", "[1, 1000] s"]),
     (["--isp", "250 kN"], ["--isp", "'250 kN'", "unknown specific-impulse unit"]),
     (["--isp", "fast"], ["--isp", "'fast'", "expected a number", "1 to 1000 s"]),
     (["--eps", "5", "--tank-temperature", "400 K"],
      ["--tank-temperature", "'400 K'", "[185, 305] K"]),
     (["--eps", "5", "--tank-temperature", "-10"],
      ["--tank-temperature", "'-10'", "[185, 305] K"]),
     (["--eps", "5", "--tank-temperature", "290 F"],
      ["--tank-temperature", "'290 F'", "unknown temperature unit"])],
)  # fmt: skip
def test_design_bad_isp_or_tank_temperature_is_one_line(tmp_path, capsys, extra, fragments):
    """Robustness: a bad --isp or --tank-temperature is one line naming the option, the value
    and the valid range or units, exit 2, nothing written."""
    out = tmp_path / "motor.toml"
    code = main([*_DESIGN, *extra, "--write", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and len(stderr_lines(err)) == 1, err
    assert all(f in err for f in fragments), err
    assert not out.exists()


def test_tank_temperature_range_is_the_saturation_table():
    """Invariant: the CLI's --tank-temperature range is the N2O saturation table's."""
    from hylaunch.cli import motor
    from hylaunch.propulsion.feed import N2O_TABLE_T_K

    assert motor.N2O_TABLE_T_K == N2O_TABLE_T_K


# ----------------------------------------------------------------------------- catalog


def test_thermo_catalog_json_matches_the_catalog(capsys):
    """Invariant: thermo catalog --json lists every catalog entry with its record's values."""
    from hylaunch.thermo.catalog import get_propellant, propellant_names

    assert main(["thermo", "catalog", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert sorted(rows) == propellant_names()
    for name, r in rows.items():
        p = get_propellant(name)
        assert (r["role"], r["density_kg_m3"], r["cost_per_kg"]) == (
            p.role, p.density_kg_m3, p.cost_per_kg
        )  # fmt: skip
        assert r["cryogenic"] == (p.storage_temperature_K < 123.15)
        assert all(c["enthalpy_source"] for c in r["components"])
    assert rows["lox"]["cryogenic"] and rows["solid-methane"]["cryogenic"]
    assert not rows["n2o"]["cryogenic"] and rows["n2o"]["storage"] == "ambient"
    assert rows["lox"]["components"][0]["formula"] == "O2"
    assert main(["thermo", "catalog"]) == 0
    assert "solid-methane" in capsys.readouterr().out


def test_thermo_catalog_lists_a_user_entry_with_its_sources(tmp_path, capsys, monkeypatch):
    """Output contract: an entry of a user file (thermo --catalog FILE) is listed with the
    sources its file gives."""
    from hylaunch.thermo import catalog

    monkeypatch.setattr(catalog, "_user", {})
    monkeypatch.setattr(catalog, "_user_sources", set())
    monkeypatch.delenv(catalog.USER_CATALOG_ENV, raising=False)
    extra = tmp_path / "extra.toml"
    extra.write_text(
        '[propellants.my-ethanol]\nrole = "fuel"\nphase = "liquid"\n'
        'description = "ethanol"\nstorage_temperature_K = 298.15\n'
        'storage_temperature_source = "room"\ndensity_kg_m3 = 789.0\n'
        'density_source = "CRC Handbook, 20 C"\ncost_per_kg = 1.0\ncost_estimate = true\n'
        'cost_source = "estimate"\n[[propellants.my-ethanol.components]]\n'
        'species = "C2H5OH(L)"\nformula = { C = 2.0, H = 6.0, O = 1.0 }\nmass_fraction = 1.0\n'
    )
    assert main(["thermo", "--catalog", str(extra), "catalog", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    r = rows["my-ethanol"]
    assert r["density_source"] == "CRC Handbook, 20 C" and r["storage"] == "ambient"
    assert r["components"][0]["formula"] == "C2H6O" and r["components"][0]["cea_species"]


# ----------------------------------------------------------------------------- compile notice


def test_compile_notice_once_and_only_for_hylaunch_kernels(capsys, monkeypatch):
    """Output contract: the first numba compilation of a hylaunch kernel in a process prints
    the notice once on stderr; a kernel of another package and later compilations do not."""
    from numba import njit

    options.announce_kernel_compilation()
    options.announce_kernel_compilation()  # idempotent: one listener
    monkeypatch.setitem(options._notice, "said", False)

    def compiled(module: str, body: str):
        ns = {"__name__": module}
        exec(f"def f(x):\n    return {body}\n", ns)
        return njit(ns["f"])

    compiled("elsewhere.kernels", "x + 1.0")(1.0)
    assert options.COMPILE_NOTICE not in capsys.readouterr().err
    compiled("hylaunch.probe", "x * 2.0")(1.0)
    compiled("hylaunch.probe", "x * 3.0")(1.0)
    err = capsys.readouterr().err
    assert err.count(options.COMPILE_NOTICE) == 1


@pytest.mark.slow
def test_compile_notice_on_a_cold_cache_only(tmp_path):
    """Output contract, end to end: a cold numba cache prints the notice, a warm one does
    not (about 30 s: the propulsion kernels compile)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    cmd = [sys.executable, "-c", "import sys; from hylaunch.cli import main; sys.exit(main())",
           "motor", "simulate",
           str(EXAMPLES / "motors" / "stage3_hybrid.toml"), "--json"]  # fmt: skip
    cold = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    warm = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    assert cold.stderr.count(options.COMPILE_NOTICE) == 1
    assert options.COMPILE_NOTICE not in warm.stderr
    assert json.loads(cold.stdout) == json.loads(warm.stdout)


# ----------------------------------------------------------------------------- retune


def test_retune_cli_writes_what_the_search_returns(tmp_path, capsys, monkeypatch):
    """Output contract of the command (the search replaced by a recorded result, the flights
    are covered by the slow test below): FILE_retuned.toml next to FILE holds the tuned
    file's text, FILE is byte-identical, the progress callback is driven, and the reported
    parameters are the written ones (--in-place: in the slow test)."""
    from hylaunch.studies import ascent

    src = tmp_path / "launcher.toml"
    text = (EXAMPLES / "seed_launcher.toml").read_text()
    src.write_text(text.replace('"motors/', f'"{(EXAMPLES / "motors").as_posix()}/'))
    before = src.read_bytes()
    params = [1.25, 20.5, -3.75]
    calls = []

    def search(path, max_evals, free_theta0=False, progress=None, **kw):
        for n in range(1, max_evals + 1):
            if progress is not None:
                progress(n, 100.0 + n)
            calls.append(n)
        return params, 103.0, None, ascent.set_guidance(Path(path).read_text(), params)

    monkeypatch.setattr(ascent, "retune_file", search)
    assert main(["retune", str(src), "--evals", "3", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    new = tmp_path / "launcher_retuned.toml"
    assert src.read_bytes() == before and calls == [1, 2, 3]
    assert new.read_text() == ascent.set_guidance(before.decode(), params)
    assert result["written"] == str(new) and result["params_deg"] == params
    assert re.search(r"^kick_deg = 1.2500$", new.read_text(), re.M)


@pytest.mark.slow
def test_retune_writes_a_new_file_and_leaves_the_input(tmp_path, capsys):
    """Output contract, with the flights (two launcher flights, slow): retune writes
    FILE_retuned.toml next to FILE with the tuned parameters, FILE byte-identical; the
    written kick is the one reported."""
    src = tmp_path / "launcher.toml"
    text = (EXAMPLES / "seed_launcher.toml").read_text()
    src.write_text(text.replace('"motors/', f'"{(EXAMPLES / "motors").as_posix()}/'))
    before = src.read_bytes()
    code = main(["retune", str(src), "--evals", "2", "--no-progress", "--json"])
    out = capsys.readouterr().out
    assert code == 0, out
    result = json.loads(out)
    assert src.read_bytes() == before
    new = tmp_path / "launcher_retuned.toml"
    assert result["written"] == str(new) and new.is_file()
    kick = re.search(r"^kick_deg = (\S+)$", new.read_text(), re.M)
    assert kick and float(kick.group(1)) == pytest.approx(result["kick_deg"], abs=1e-4)
    assert main(["retune", str(src), "--evals", "1", "--in-place", "--no-progress"]) == 0
    assert src.read_bytes() != before and "kick_deg" in src.read_text()


@pytest.mark.parametrize(
    "extra",
    [["--out", "{src}"], ["--out", "{tmp}/x.toml", "--in-place"], ["--out", "{tmp}/no/x.toml"],
     ["--out", "{tmp}/sub/x.toml"]],
)  # fmt: skip
def test_retune_refuses_before_flying(tmp_path, capsys, extra):
    """Robustness: --out on FILE itself, --out with --in-place, an --out in a missing
    directory, or in another folder than FILE (whose motor files are named relative to its
    folder) is one line, exit 2, and nothing written."""
    src = tmp_path / "launcher.toml"
    src.write_text((EXAMPLES / "seed_launcher.toml").read_text())
    (tmp_path / "sub").mkdir()
    args = [a.format(src=src, tmp=tmp_path) for a in extra]
    code = main(["retune", str(src), *args])
    err = capsys.readouterr().err
    assert code == 2 and len(stderr_lines(err)) == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["launcher.toml", "sub"]
    assert not any((tmp_path / "sub").iterdir())


def test_retune_refuses_a_file_of_another_kind(capsys):
    """Robustness: a sounding-rocket file is named as the wrong kind, exit 2."""
    code = main(["retune", str(EXAMPLES / "sounding_rocket.toml")])
    err = capsys.readouterr().err
    assert code == 2 and "launcher" in err and len(stderr_lines(err)) == 1
