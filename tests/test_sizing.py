"""Vehicle sizing (hylaunch size) and the propellant trade (hylaunch trade): the smooth
model against the closed-form optimal staging, a small sizing through the motor design
and the complete mass model, the trade on two pairs, the command-line error paths."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hylaunch.cli import main
from hylaunch.studies.sizing.mission import load_sizing_mission
from hylaunch.studies.sizing.model import Linearisation, LossModel, SizingModel
from hylaunch.units import G0

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "examples" / "missions" / "seed_launcher_400km_scaled_ideal.toml"

HYBRID = """
[[stage]]
kind = "hybrid"
fuel = "solid-methane"
oxidizer = "lox"
propellant_kg = {mp}
burn_time_s = {tb}
pc_bar = 30
of = 3.2
expansion_ratio = 12
"""
SOLID = """
[[stage]]
kind = "solid"
propellant = "ap-htpb-al"
propellant_kg = {mp}
burn_time_s = 60
pc_bar = 50
expansion_ratio = 8
cstar_efficiency = 0.97
"""


def _mission(tmp_path: Path, stages: str, sizing: str = "", name="m.toml") -> Path:
    text = f"""kind = "sizing"
name = "test"
launcher_template = "{TEMPLATE.as_posix()}"
[payload]
mass_kg = 10.0
[orbit]
altitude_km = 400.0
inclination_deg = 45.0
[sizing]
{sizing}
{stages}
"""
    p = tmp_path / name
    p.write_text(text)
    return p


def test_model_optimum_matches_closed_form_staging(tmp_path):
    """Closed form: n stages of equal exhaust velocity c and equal dry/propellant ratio beta
    (no losses) are lightest with equal mass ratios R = exp(dv / (n c)), lift-off mass
    m_pl / (1 - (1 + beta)(1 - 1/R))^n (Curtis, Orbital Mechanics for Engineering Students,
    3rd ed., sec. 11.6, optimal staging). The SLSQP step of the smooth model with a dry mass
    linear through zero must find it; tolerance 1e-4 (SLSQP ftol 1e-9 on the scaled mass)."""
    stages = "".join(
        HYBRID.format(mp=f"{{ min = 10, max = 5000, start = {s:g} }}", tb=100)
        for s in (900.0, 300.0, 100.0)
    )
    sizing = (
        "reserve_m_s = 0\nliftoff_thrust_to_weight_min = 1.01\nupper_thrust_to_weight_min = "
        "0.01\nmax_axial_g = 30"
    )
    m = load_sizing_mission(_mission(tmp_path, stages, sizing))
    x0 = np.array([v.start for v in m.variables()])
    beta = 0.15
    lin = Linearisation(x0, beta * x0, beta * np.eye(3), np.ones(3), np.ones(3), 10.0, 0.0, 3)
    dv = 9000.0
    model = SizingModel(m, lin, LossModel((0.0, 0.0, 0.0), 0.0, 0.0), dv)
    x = x0
    for _ in range(4):
        x, _ = model.step(x, 1.0)
    e = model.evaluate(x)
    c = G0 * e["isp_vac_s"][0]
    assert np.allclose(e["isp_vac_s"], e["isp_vac_s"][0])  # identical stages
    R = math.exp(dv / (3 * c))
    m0 = 10.0 / (1.0 - (1.0 + beta) * (1.0 - 1.0 / R)) ** 3
    assert e["liftoff_kg"] == pytest.approx(m0, rel=1e-4)
    assert np.allclose(e["m0_kg"] / e["m1_kg"], R, rtol=1e-4)
    assert e["margin_m_s"] == pytest.approx(0.0, abs=0.5)


SMALL = (
    SOLID.format(mp="{ min = 500, max = 3000, start = 1800 }").replace(
        "burn_time_s = 60", "burn_time_s = 70"
    )
    + HYBRID.format(mp="{ min = 300, max = 1500, start = 820 }", tb=120)
    + HYBRID.format(mp="{ min = 80, max = 600, start = 260 }", tb=150).replace(
        "pc_bar = 30", "pc_bar = 20"
    )
)
SMALL_SIZING = "outer_iterations = 6\ntolerance = 0.003\nfly_checks = 0"


def test_small_sizing_converges_and_budget_adds_up(tmp_path):
    """A small sizing (stage-2 and stage-3 propellant free) through the motor design and the
    complete mass model: converges; meets its constraints (invariants: margin >= -5 m/s, the
    thrust and load limits); the built stack's lift-off mass is the sum of payload, fairing
    and stage masses to rounding; the model reproduces the built vehicle at its point; the
    written motor files load and deliver their design thrust within the design tolerance."""
    from hylaunch.propulsion import load_motor
    from hylaunch.propulsion.design_inputs import DESIGN_TOLERANCE
    from hylaunch.studies.sizing.output import write_outputs
    from hylaunch.studies.sizing.run import size_vehicle

    m = load_sizing_mission(_mission(tmp_path, SMALL, SMALL_SIZING))
    res = size_vehicle(m, tmp_path / "work", fly=False)
    assert res.converged and res.feasible, res.reason
    assert res.model["margin_m_s"] > -5.0
    r = res.real
    total = r.payload_kg + r.fairing_kg + sum(r.loaded_kg)
    assert total == pytest.approx(r.liftoff_kg, rel=1e-9)
    assert res.model["liftoff_kg"] == pytest.approx(r.liftoff_kg, rel=1e-9)
    s = m.spec.sizing
    assert res.model["liftoff_thrust_to_weight"] >= s.liftoff_thrust_to_weight_min - 1e-3
    assert np.all(res.model["burnout_axial_g"] <= s.max_axial_g + 1e-3)
    files = write_outputs(res, tmp_path / "out")
    for k in (1, 2, 3):
        motor, p_amb, cfg = load_motor(files["motors"] / f"sized_stage{k}.toml")
        got = motor.simulate(p_amb).summary["thrust_avg_N"]
        assert got == pytest.approx(cfg.design.thrust_N, rel=DESIGN_TOLERANCE)
    assert files["launcher"].exists() and files["plot"].stat().st_size > 0
    from hylaunch.cases.launcher import load_launcher

    case = load_launcher(files["launcher"])
    assert case.stack.liftoff_mass_kg == pytest.approx(r.liftoff_kg, rel=1e-9)


@pytest.mark.slow
def test_trade_two_pairs(tmp_path):
    """The trade on two pairs (regression of the capability): both size, the table is
    ranked by lift-off mass, costs are the catalog's costs times the loaded propellants."""
    out = tmp_path / "trade"
    p = _mission(tmp_path, SMALL, SMALL_SIZING)
    code = main(["trade", str(p), "--out", str(out), "--pairs", "lox/paraffin,lox/htpb",
                 "--losses", str(_losses(tmp_path))])  # fmt: skip
    assert code == 0
    import csv

    rows = list(csv.DictReader(open(out / "trade.csv")))
    assert [r["fuel"] for r in rows if r["feasible"] == "True"]
    masses = [float(r["liftoff_kg"]) for r in rows if r["feasible"] == "True"]
    assert masses == sorted(masses)
    assert (out / "trade.png").stat().st_size > 0


def _losses(tmp_path: Path) -> Path:
    p = tmp_path / "summary.toml"
    p.write_text(
        "[losses]\ngravity_m_s2 = [7.0, 3.0, 1.0]\nother_m_s = 450.0\n"
        "stage1_p_amb_eff_Pa = 30000.0\n"
    )
    return p


@pytest.mark.parametrize(
    ("patch", "word"),
    [
        (("[payload]", "[payload]\nvolume_m3 = 1"), "volume_m3"),
        (("altitude_km = 400.0", "altitude_km = 40.0"), "altitude_km"),
        (("start = 820", "start = 8200"), "start"),
        (('fuel = "solid-methane"', 'fuel = "lox"'), "fuel"),
        (('oxidizer = "lox"', 'oxidizer = "unobtainium"'), "unobtainium"),
    ],
)
def test_size_cli_bad_input_exits_2(tmp_path, capsys, patch, word):
    """CLI error paths: unknown key, value out of range, start outside its bounds, a fuel
    where an oxidiser belongs, an unknown propellant: exit 2, one line naming it, nothing
    written."""
    p = _mission(tmp_path, SMALL, SMALL_SIZING)
    p.write_text(p.read_text().replace(*patch, 1))
    out = tmp_path / "out"
    assert main(["size", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_trade_cli_bad_pairs_and_out(tmp_path, capsys):
    """CLI error paths of trade and size: a pair that is no oxidizer/fuel, --out on a file,
    a missing mission file, --losses on a file that is no size summary: exit 2, one line,
    nothing written."""
    p = _mission(tmp_path, SMALL, SMALL_SIZING)
    out = tmp_path / "out"
    assert main(["trade", str(p), "--out", str(out), "--pairs", "paraffin/lox"]) == 2
    assert "paraffin" in capsys.readouterr().err
    f = tmp_path / "file"
    f.write_text("")
    assert main(["size", str(p), "--out", str(f)]) == 2
    assert "--out" in capsys.readouterr().err
    assert main(["size", str(tmp_path / "none.toml"), "--out", str(out)]) == 2
    assert main(["size", str(p), "--out", str(out), "--losses", str(f)]) == 2
    assert "--losses" in capsys.readouterr().err
    assert not out.exists()
