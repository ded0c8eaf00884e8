"""CLI ``hylaunch motor``: simulate a motor file, validation errors (exit 2, nothing written),
and the design command."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.io.config import load_toml
from hylaunch.propulsion.config import MotorFile

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "motors"
KEYS = (
    "total_impulse_Ns",
    "burn_time_s",
    "isp_avg_s",
    "thrust_avg_N",
    "thrust_max_N",
    "pc_max_Pa",
    "fuel_mass_kg",
    "oxidizer_mass_kg",
    "of_avg",
)


@pytest.mark.parametrize(
    "name",
    [
        "stage1_solid",
        "stage2_hybrid",
        "stage3_hybrid",
        "stage3_hybrid_throttled",
        "n2o_paraffin_blowdown",
        "star_solid",
    ],
)
def test_example_files_validate(name):
    cfg = load_toml(EXAMPLES / f"{name}.toml", MotorFile)
    assert cfg.motor.name == name


def test_simulate_writes_csv_plots_and_json(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        ["motor", "simulate", str(EXAMPLES / "stage3_hybrid.toml"), "--out", str(out), "--json"]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for k in KEYS:
        assert k in data
    assert data["flags"] is not None
    assert (out / "history.csv").stat().st_size > 1000
    assert (out / "pressure_thrust.png").exists()
    header = (out / "history.csv").read_text().splitlines()[0].split(",")
    for col in (
        "time_s",
        "pc_Pa",
        "thrust_N",
        "mdot_ox_kg_s",
        "mdot_fuel_kg_s",
        "of",
        "port_radius_m",
        "isp_s",
        "oxidizer_mass_kg",
        "fuel_mass_kg",
        "mass_kg",
    ):
        assert col in header
    # Invariant: the ambient option changes thrust by p_a A_e (choked nozzle)
    code = main(
        [
            "motor",
            "simulate",
            str(EXAMPLES / "stage3_hybrid.toml"),
            "--json",
            "--ambient-pressure",
            "10 kPa",
        ]
    )
    assert code == 0
    low = json.loads(capsys.readouterr().out)
    assert low["thrust_avg_N"] < data["thrust_avg_N"]


def _bad_file(tmp_path, old, new):
    text = (EXAMPLES / "stage2_hybrid.toml").read_text()
    assert old in text
    p = tmp_path / "bad.toml"
    p.write_text(text.replace(old, new, 1))
    return p


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ("throat_diameter_m = ", "throat_diameter_m = -", "nozzle.throat_diameter_m"),
        ("oxidizer_mass_kg = ", "oxidizer_mass_kg = -", "feed.oxidizer_mass_kg"),
        ("[nozzle]", "[nozzle]\nthroat_diam_m = 0.1", "nozzle.throat_diam_m"),
        ('fuel = "solid-methane"', 'fuel = "lox"', "propellant.fuel"),
    ],
)
def test_bad_values_exit_2_with_key_and_write_nothing(tmp_path, capsys, old, new, key):
    p = _bad_file(tmp_path, old, new)
    out = tmp_path / "never"
    assert main(["motor", "simulate", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert key in err
    assert len(stderr_lines(err)) == 1
    assert not out.exists()


def test_missing_and_malformed_files_exit_2(tmp_path, capsys):
    assert main(["motor", "simulate", str(tmp_path / "nope.toml")]) == 2
    bad = tmp_path / "m.toml"
    bad.write_text("[motor\nname = 1")
    assert main(["motor", "simulate", str(bad)]) == 2
    assert (
        main(
            [
                "motor",
                "simulate",
                str(EXAMPLES / "stage3_hybrid.toml"),
                "--ambient-pressure",
                "-3 bar",
            ]
        )
        == 2
    )
    assert "error" in capsys.readouterr().err


def test_design_command_json_and_write(tmp_path, capsys):
    f = tmp_path / "m.toml"
    code = main(
        [
            "motor",
            "design",
            "--fuel",
            "paraffin",
            "--oxidizer",
            "n2o",
            "--thrust",
            "2000",
            "--burn-time",
            "20",
            "--pc",
            "30 bar",
            "--of",
            "6.5",
            "--eps",
            "10",
            "--write",
            str(f),
            "--json",
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)[0]
    assert data["summary"]["thrust_avg_N"] == pytest.approx(2000.0, rel=0.01)
    assert main(["motor", "simulate", str(f), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["thrust_avg_N"] == pytest.approx(data["summary"]["thrust_avg_N"], rel=1e-6)
    assert (
        main(
            [
                "motor",
                "design",
                "--thrust",
                "-5",
                "--burn-time",
                "2",
                "--fuel",
                "paraffin",
                "--oxidizer",
                "lox",
                "--eps",
                "5",
            ]
        )
        == 2
    )


def test_throttled_example_ends_by_web_burnthrough(capsys):
    # Outcome: the shaped schedule of the throttled example burns through the web first; the
    # run is not a crash: exit 0, flag in the JSON summary.
    assert (
        main(["motor", "simulate", str(EXAMPLES / "stage3_hybrid_throttled.toml"), "--json"]) == 0
    )
    data = json.loads(capsys.readouterr().out)
    codes = {f["code"] for f in data["flags"]}
    assert "web_burnthrough" in codes
    assert data["burn_time_s"] > 250.0


def _design(capsys, *args):
    """Run ``hylaunch motor design`` with ``args``; (exit code, stdout, stderr)."""
    code = main(["motor", "design", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


HYBRID_SL = (
    "--fuel",
    "paraffin",
    "--oxidizer",
    "n2o",
    "--thrust",
    "2000",
    "--burn-time",
    "6",
    "--pc",
    "30 bar",
    "--of",
    "7",
    "--eps",
    "5",
    "--ambient",
    "sea-level",
)


def test_hybrid_designed_at_sea_level_is_reported_on_its_own_terms(capsys):
    # Regression: a hybrid designed at a non-vacuum ambient used to end in a KeyError in the
    # Table-1 comparison. Now the motor is reported against its own inputs: thrust and burn
    # time against the requested values (met within 1 %), no Isp target since eps was given,
    # and no mention of the paper's Table 1.
    code, out, err = _design(capsys, *HYBRID_SL, "--json")
    assert code == 0, err
    d = json.loads(out)[0]
    assert d["compared_with"] == "inputs"
    rows = {r["quantity"].split(" ")[0]: r for r in d["targets"]}
    assert rows["thrust_avg_N"]["target"] == 2000.0 and rows["thrust_avg_N"]["met"]
    assert rows["burn_time_s"]["target"] == 6.0 and rows["burn_time_s"]["met"]
    assert rows["isp_avg_s"]["target"] is None and rows["isp_avg_s"]["met"] is None
    assert rows["isp_vac_avg_s"]["delivered"] > rows["isp_avg_s"]["delivered"]
    assert "Table 1" not in out and "270 s" not in out
    # the rich report prints too (this is where the KeyError was)
    code, out, err = _design(capsys, *HYBRID_SL)
    assert code == 0, err
    assert "Table 1" not in out


def test_own_solid_at_sea_level_is_not_judged_against_table1(capsys):
    # Regression: a sea-level solid of one's own was reported as "target 243.8, NO" against
    # the paper's vacuum Isp logic. With --isp the target is the user's own (at sea level).
    code, out, err = _design(
        capsys,
        "--propellant",
        "ap-htpb-al",
        "--thrust",
        "5 kN",
        "--burn-time",
        "8 s",
        "--pc",
        "5 MPa",
        "--eps",
        "8",
        "--ambient",
        "sea-level",
        "--burn-rate-a",
        str(8e-3 / 7e6**0.35),
        "--json",
    )
    assert code == 0, err
    d = json.loads(out)[0]
    assert all(r["met"] is not False for r in d["targets"]), d["targets"]
    assert "Table 1" not in out and "not reachable" not in out


def test_paper_flag_compares_with_table1_and_rejects_own_motor_options(capsys):
    # Published case: only --paper compares with Table 1 (310 s for stage 3); mixing it with
    # one's own motor options is an input error.
    code, out, err = _design(capsys, "--paper", "stage3_hybrid", "--json")
    assert code == 0, err
    d = json.loads(out)[0]
    assert d["compared_with"] == "paper Table 1"
    rows = {r["quantity"].split(" ")[0]: r for r in d["targets"]}
    assert rows["isp_avg_s"]["target"] == 310.0
    code, _, err = _design(capsys, "--paper", "stage3_hybrid", "--thrust", "2000")
    assert code == 2 and "--paper" in err and "--thrust" in err


@pytest.mark.parametrize(
    ("args", "option", "shown"),
    [
        (("--eps", "0"), "--eps", "(1, 500]"),
        (("--eps", "5", "--safety-factor", "0"), "--safety-factor", "[1, 10]"),
        (("--eps", "5", "--thrust", "1e308"), "--thrust", "(0, 1e+08] N"),
        (("--isp", "nan"), "--isp", "1 to 1000 s"),
        (("--eps", "nan"), "--eps", "(1, 500]"),
        (("--eps", "5", "--of", "0"), "--of", "(0, 100]"),
        (("--eps", "5", "--of", "40"), "--of", "CEA table"),
        (("--eps", "5", "--pc", "500 bar"), "--pc", "CEA table"),
        (("--eps", "5", "--thrust", "2 kW"), "--thrust", "kN"),
        (("--eps", "5", "--burn-time", "inf"), "--burn-time", "s"),
        (("--eps", "5", "--burn-time", "0.1"), "--burn-time", "[0.5, 10000] s"),
        (
            ("--eps", "5", "--tank-temperature", "400", "--feed", "blowdown"),
            "--tank-temperature",
            "K",
        ),
        (("--eps", "5", "--pc", "48 bar", "--feed", "blowdown"), "--pc", "MPa"),
        (
            ("--eps", "5", "--feed", "pressure", "--tank-pressure", "20 bar"),
            "--tank-pressure",
            "Pa",
        ),
        (("--eps", "5", "--tank-pressure", "50 bar"), "--tank-pressure", "pump outlet"),
        (
            ("--eps", "5", "--feed", "blowdown", "--tank-pressure", "5 MPa"),
            "--tank-pressure",
            "vapour",
        ),
    ],
)
def test_bad_design_options_exit_2_with_option_and_range(tmp_path, capsys, args, option, shown):
    # Robustness: every bad option is one line on stderr naming the option and its valid range
    # (never a ZeroDivisionError, OverflowError or traceback), and nothing is written.
    base = dict(zip(HYBRID_SL[:-2:2], HYBRID_SL[1:-2:2], strict=True))
    base.pop("--eps")
    for k, v in zip(args[::2], args[1::2], strict=True):
        base[k] = v
    f = tmp_path / "m.toml"
    argv = [x for kv in base.items() for x in kv] + ["--write", str(f)]
    code, _, err = _design(capsys, *argv)
    assert code == 2, err
    lines = stderr_lines(err)
    assert len(lines) == 1 and option in lines[0] and shown in lines[0], err
    assert "Traceback" not in err
    assert not f.exists()


def test_thrust_and_burn_time_accept_units(capsys):
    # Closed form: '2 kN' is 2000 N exactly and '6000 ms' is 6 s, so the design is identical.
    a = _design(capsys, *HYBRID_SL, "--json")
    args = list(HYBRID_SL)
    args[args.index("--thrust") + 1] = "2 kN"
    args[args.index("--burn-time") + 1] = "6000 ms"
    b = _design(capsys, *args, "--json")
    assert a[0] == b[0] == 0
    assert json.loads(a[1])[0]["geometry"] == json.loads(b[1])[0]["geometry"]


def test_all_zero_pump_schedule_is_a_config_error(tmp_path, capsys):
    # Regression: an all-zero flow schedule ended in ZeroDivisionError; now a one-line error.
    text = (EXAMPLES / "stage3_hybrid.toml").read_text()
    lines = [
        "mass_flow_kg_s = [0.0, 0.0, 0.0, 0.0]" if ln.startswith("mass_flow_kg_s") else ln
        for ln in text.splitlines()
    ]
    p = tmp_path / "zero.toml"
    p.write_text("\n".join(lines) + "\n")
    assert main(["motor", "simulate", str(p), "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert "feed.mass_flow_kg_s" in err and "> 0" in err and len(stderr_lines(err)) == 1


@pytest.mark.parametrize("feed", ["pump", "pressure", "blowdown"])
def test_design_feed_is_written_and_round_trips(tmp_path, capsys, feed):
    # Invariant: the written motor file is the designed motor (same simulated thrust and burn
    # time from a fresh load) and says which feed it has; the budget lists pump power only
    # for pump-fed, pressurant only for pump- (tank inlet) and pressure-fed, neither for a
    # blowdown.
    f = tmp_path / f"{feed}.toml"
    code, out, err = _design(capsys, *HYBRID_SL, "--feed", feed, "--write", str(f), "--json")
    assert code == 0, err
    d = json.loads(out)[0]
    assert d["feed"] == feed
    assert ("pump_kg" in d["budget"]) == (feed == "pump")
    assert ("pressurant_kg" in d["budget"]) == (feed != "blowdown")
    cfg = load_toml(f, MotorFile)
    assert cfg.feed.kind == feed and cfg.design.feed == feed
    assert (cfg.design.pump_power_W is not None) == (feed == "pump")
    assert main(["motor", "simulate", str(f), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["thrust_avg_N"] == pytest.approx(d["summary"]["thrust_avg_N"], rel=1e-6)
    assert again["burn_time_s"] == pytest.approx(d["summary"]["burn_time_s"], rel=1e-6)


def test_blowdown_with_lox_is_an_error_naming_feed_and_oxidizer(tmp_path, capsys):
    # Input error: LOX does not self-pressurise; the error names both options, writes nothing.
    args = list(HYBRID_SL)
    args[args.index("--oxidizer") + 1] = "lox"
    args[args.index("--of") + 1] = "2.5"
    f = tmp_path / "m.toml"
    code, _, err = _design(capsys, *args, "--feed", "blowdown", "--write", str(f))
    assert code == 2
    assert "--feed" in err and "--oxidizer" in err and len(stderr_lines(err)) == 1
    assert not f.exists()


def test_design_uses_the_law_measured_with_its_oxidizer_and_writes_its_source(tmp_path, capsys):
    # Regression: the written file had source = "" and an N2O motor used the paraffin/GOX law
    # silently. HTPB/N2O now uses the HTPB/N2O law, named with its source, without warning.
    f = tmp_path / "htpb.toml"
    args = list(HYBRID_SL)
    args[args.index("--fuel") + 1] = "htpb"
    args[args.index("--of") + 1] = "6"
    code, out, err = _design(capsys, *args, "--write", str(f), "--json")
    assert code == 0, err
    d = json.loads(out)[0]
    assert d["regression"]["name"] == "htpb-n2o-doran2007" and d["warnings"] == []
    assert "warning" not in err
    cfg = load_toml(f, MotorFile)
    assert cfg.regression.name == "htpb-n2o-doran2007"
    assert cfg.regression.measured_oxidizer == "n2o" and "2007" in cfg.regression.source


def test_design_warns_when_the_law_was_measured_with_another_oxidizer(tmp_path, capsys):
    # paraffin / N2O: no checked paraffin / N2O law, so the paraffin / GOX law is used and the
    # design says so once on stderr, in the JSON and in the written file.
    f = tmp_path / "paraffin.toml"
    code, out, err = _design(capsys, *HYBRID_SL, "--write", str(f), "--json")
    assert code == 0
    d = json.loads(out)[0]
    assert len(d["warnings"]) == 1 and "GOX" in d["warnings"][0]
    lines = [ln for ln in err.splitlines() if ln.startswith("warning:")]
    assert len(lines) == 1 and "GOX" in lines[0] and "N2O" in lines[0]
    text = f.read_text()
    assert "# WARNING: regression law paraffin-gox-karabeyoglu2004" in text
    cfg = load_toml(f, MotorFile)
    assert cfg.design.warnings == d["warnings"]
    assert cfg.regression.source.startswith("Karabeyoglu")
    # simulating the file repeats the warning (its law's oxidiser is not the file's)
    assert main(["motor", "simulate", str(f), "--json"]) == 0
    assert "warning:" in capsys.readouterr().err


@pytest.mark.parametrize("a", ["inf", "1e308", "1e-12"])
def test_solid_burn_rate_outside_its_range_names_the_option(capsys, a):
    # Robustness: an infinite, overflowing or vanishing burn-rate law is a one-line exit 2.
    code, _, err = _design(
        capsys, "--propellant", "ap-htpb-al", "--thrust", "5 kN", "--burn-time", "8",
        "--pc", "5 MPa", "--eps", "8", "--ambient", "sea-level", "--burn-rate-a", a,
    )  # fmt: skip
    assert code == 2 and "--burn-rate-a" in err and len(stderr_lines(err)) == 1


def test_design_help_shows_each_unit(capsys):
    # the help is rendered with rich markup, where a bracketed '[s]' would vanish: check the
    # rendered text
    assert main(["motor", "design", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for unit in (
        "kN",
        "lbf",
        "ms",
        "MPa",
        "psi",
        "s (default)",
        "m/(s*Pa^n)",
        "K (default)",
        "[-]",
        "kPa",
    ):
        assert unit in text, unit


def test_grain_burning_through_at_once_is_a_named_outcome(tmp_path, capsys):
    """Outcome: the stage-3 hybrid with its grain's outer radius a fraction of a millimetre
    above the port burns through at once; motor simulate names it ('the grain burns through
    early', with the oxidiser left) and exits 4 after printing; the shipped motor burns to
    depletion (exit 0)."""
    src = EXAMPLES / "stage3_hybrid.toml"
    text = src.read_text()
    bad = tmp_path / "burnthrough.toml"
    bad.write_text(text.replace("outer_radius_m = 0.2297809331", "outer_radius_m = 0.0284"))
    assert main(["motor", "simulate", str(bad), "--json"]) == 4
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["burn_as_designed"] is False
    assert data["outcome"].startswith("the grain burns through early")
    assert "mission not achieved: the grain burns through early" in captured.err
    assert main(["motor", "simulate", str(src), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["outcome"] == "burn to depletion"
