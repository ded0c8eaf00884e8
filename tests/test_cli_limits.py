"""The ascent limits of ``hylaunch optimize`` as quantities with units (q alpha, dynamic
pressure, axial load, heat flux), and the rule that no option of any command carries a unit
in its name. Each test says which kind of check it is."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.cli.optimize import _limits
from hylaunch.cli.options import parse_heat_flux, parse_load_factor, parse_q_alpha
from hylaunch.errors import InputError
from hylaunch.units import G0, PSI

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"
DEG = math.pi / 180.0
WIDE = {"lo": 0.0, "hi": math.inf}


def test_q_alpha_units_are_exact():
    """Closed form: q alpha is a pressure times an angle; each factor is the unit parser's
    exact one (1 deg = pi/180 rad, 1 psi = 6894.757... Pa), so the products agree to
    round-off."""
    assert parse_q_alpha("150 kPa deg", key="k", **WIDE) == pytest.approx(150e3 * DEG, rel=1e-15)
    assert parse_q_alpha("150", key="k", **WIDE) == pytest.approx(150e3 * DEG, rel=1e-15)
    assert parse_q_alpha("2.618 kPa rad", key="k", **WIDE) == pytest.approx(2618.0, rel=1e-15)
    assert parse_q_alpha("20 psi deg", key="k", **WIDE) == pytest.approx(20 * PSI * DEG, rel=1e-15)


def test_heat_flux_and_load_factor_units_are_exact():
    """Closed form: 1 W/cm^2 = 1e4 W/m^2, 1 kW/m^2 = 1e3 W/m^2; 1 g = 9.80665 m/s^2
    (CGPM 1901)."""
    assert parse_heat_flux("0.08 W/cm^2", key="k", **WIDE) == pytest.approx(800.0, rel=1e-15)
    assert parse_heat_flux("1.135 kW/m^2", key="k", **WIDE) == pytest.approx(1135.0, rel=1e-15)
    assert parse_heat_flux("800 W/m2", key="k", **WIDE) == 800.0
    assert parse_load_factor("6 g", key="k", **WIDE) == pytest.approx(6 * G0, rel=1e-15)
    assert parse_load_factor("58.8399 m/s^2", key="k", **WIDE) == 58.8399


@pytest.mark.parametrize(
    "parser, text, fragment",
    [
        (parse_q_alpha, "150 kPa", "150 kPa deg"),
        (parse_q_alpha, "150 kPadeg", "space"),
        (parse_q_alpha, "150 furlong deg", "pressure unit"),
        (parse_heat_flux, "800 BTU", "W/m^2"),
        (parse_load_factor, "6 gee", "m/s^2"),
        (parse_q_alpha, "abc", "number"),
    ],
)
def test_bad_limits_name_the_option_and_the_units(parser, text, fragment):
    """Bad input: the error names the option, the text and what is accepted."""
    with pytest.raises(InputError) as e:
        parser(text, key="--opt", **WIDE)
    msg = str(e.value)
    assert "--opt" in msg and repr(text) in msg and fragment in msg and "\n" not in msg


def test_earlier_spellings_give_the_same_limits():
    """Invariant: the hidden earlier options, bare numbers in kPa deg, kPa, g and W/m^2,
    give the limits of the new ones with their units."""
    new = _limits("145 kPa deg", "40 kPa", "6 g", "800 W/m^2", None, None, None, None)
    old = _limits(None, None, None, None, 145.0, 40.0, 6.0, 800.0)
    assert new == pytest.approx(old, rel=1e-15)
    assert new["q_alpha_max_Pa_rad"] == pytest.approx(145e3 * DEG, rel=1e-15)
    assert new["q_max_Pa"] == 40e3 and new["axial_g_max"] == pytest.approx(6.0, rel=1e-15)
    default = _limits(None, None, None, None, None, None, None, None)
    assert default == pytest.approx(
        {"q_alpha_max_Pa_rad": 150e3 * DEG, "q_max_Pa": None, "axial_g_max": None,
         "heat_flux_max_W_m2": 1135.0}
    )  # fmt: skip


@pytest.mark.parametrize(
    "args, word",
    [
        (["--q-alpha-max", "0.5 kPa deg"], "--q-alpha-max"),
        (["--q-alpha-max", "150 kPa"], "--q-alpha-max"),
        (["--q-max", "20 furlong"], "--q-max"),
        (["--q-max", "0.1 kPa"], "--q-max"),
        (["--axial-max", "500 g"], "--axial-max"),
        (["--heat-flux-max", "2 MW/m^2"], "--heat-flux-max"),
        (["--q-alpha-max", "150", "--q-alpha-max-kPa-deg", "150"], "--q-alpha-max-kPa-deg"),
    ],
)
def test_optimize_bad_limit_exits_2_before_flying(tmp_path, capsys, args, word):
    """Bad input: one line naming the option, exit 2, nothing written, no flight flown
    (nothing is said about the initial guess)."""
    out = tmp_path / "o"
    assert main(["optimize", str(SEED), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err and "flying" not in err
    assert len(stderr_lines(err)) == 1
    assert not out.exists()


def _option_names() -> list[tuple[str, str]]:
    import typer.main

    from hylaunch.cli import _register, app

    _register()
    out = []

    def walk(cmd, path):
        subs = getattr(cmd, "commands", None)
        if subs:
            for name, sub in subs.items():
                walk(sub, (*path, name))
            return
        for p in cmd.params:
            for opt in getattr(p, "opts", ()):
                if not getattr(p, "hidden", False):
                    out.append((" ".join(path), opt))

    walk(typer.main.get_command(app), ())
    return out


UNIT_IN_NAME = re.compile(r"-(k?Pa|MPa|bar|deg|rad|g|W-m2|kg|km|m|mm|s|ms|N|kN|K)(-|$)")


def test_no_option_carries_a_unit_in_its_name():
    """Invariant: a quantity option takes its unit in the value ('150 kPa deg'), never in
    its name (the earlier spellings that did are hidden)."""
    bad = [(cmd, opt) for cmd, opt in _option_names() if UNIT_IN_NAME.search(opt)]
    assert not bad, bad
    assert any(opt == "--q-alpha-max" for _, opt in _option_names())
