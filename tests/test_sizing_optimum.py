"""The sizing's loss calibration on the optimal ascent (studies.sizing.optimum): the gravity
and back-pressure integrals against closed forms on synthetic phases, the calibration's
defining invariant (the calibrated model's margin equals the optimum's), and (slow) the
whole check on the shipped 400 km design."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from hylaunch.studies.sizing import optimum as O
from hylaunch.studies.sizing.mission import load_sizing_mission
from hylaunch.studies.sizing.model import Linearisation, LossModel, SizingModel
from hylaunch.units import G0

ROOT = Path(__file__).resolve().parents[1]
MU = 3.986004418e14  # [m^3/s^2]
R0 = 6.378137e6  # [m]


def _phase(stage, steering, t, r_I, v_I, alt=None, thrust=None, mass=None):
    n = len(t)
    x = np.zeros((n, 10))
    x[:, 0:3], x[:, 3:6] = r_I, v_I
    x[:, 6] = 100.0 if mass is None else mass
    out = np.zeros((n, 9))
    out[:, 0] = 0.0 if alt is None else alt
    out[:, 5] = 1.0 if thrust is None else thrust
    return SimpleNamespace(stage=stage, steering=steering, t_s=np.asarray(t), x=x, out=out)


def test_gravity_integral_of_a_radial_climb_is_the_potential_difference():
    """Closed form: a vertical climb at constant speed V from r0 to r1 has sin(gamma) = 1
    and int mu / r^2 dt = (mu / V)(1 / r0 - 1 / r1). The coast phase between the burns
    counts for no stage; the two phases of stage 2 add. Tolerance: the trapezoid on 2001
    nodes of a 1/r^2 integrand, relative error below 1e-6."""
    V = 2000.0
    t = np.linspace(0.0, 100.0, 2001)
    r = R0 + V * t
    z = np.zeros_like(t)
    up = np.column_stack([r, z, z])
    vel = np.column_stack([np.full_like(t, V), z, z])
    ph1 = _phase(1, "turn", t, up, vel)
    coast = _phase(2, "coast", t, up, vel)
    ph2a = _phase(2, "free", t[:1001], up[:1001], vel[:1001])
    ph2b = _phase(2, "free", t[1000:], up[1000:], vel[1000:])
    opt = SimpleNamespace(phases=(ph1, coast, ph2a, ph2b))
    g = O.gravity_integrals(opt, 3, MU)
    want = MU / V * (1.0 / r[0] - 1.0 / r[-1])
    assert g[0] == pytest.approx(want, rel=1e-6)
    assert g[1] == pytest.approx(want, rel=1e-6)
    assert g[2] == 0.0


def test_back_pressure_loss_at_constant_conditions():
    """Closed form: at a constant altitude (ambient p) and mass m over T seconds of thrust
    the loss int p A_e / m dt is p A_e T / m exactly; the nodes without thrust add nothing
    and upper stages are not counted."""
    t = np.linspace(0.0, 40.0, 81)
    z = np.zeros((len(t), 3))
    thrust = np.where(t <= 30.0, 5.0e4, 0.0)
    p1 = _phase(1, "turn", t, z + R0, z, alt=np.full_like(t, 5.0e3), thrust=thrust)
    p2 = _phase(2, "free", t, z + R0, z, alt=np.full_like(t, 5.0e3))
    atm = SimpleNamespace(at=lambda h: SimpleNamespace(p_Pa=5.4e4))
    got = O.back_pressure_loss(SimpleNamespace(phases=(p1, p2)), atm, 0.2)
    # the trapezoid gives half an interval more at the thrust step (t = 30 to 30.5 s)
    assert got == pytest.approx(5.4e4 * 0.2 * 30.25 / 100.0, rel=1e-12)
    # stage 2 alone: thrust at every node of its 40 s
    got2 = O.back_pressure_loss(SimpleNamespace(phases=(p1, p2)), atm, 0.2, stage=2)
    assert got2 == pytest.approx(5.4e4 * 0.2 * 40.0 / 100.0, rel=1e-12)


def test_upper_stage_ambient_pressure_follows_its_ignition_altitude():
    """Closed form of LossModel.upper_p_amb_Pa: at the calibration's burn time and net
    velocity of stage 1 the second stage has its calibrated pressure; with a longer, faster
    stage 1 its ignition altitude is h0 (V T) / (V0 T0) (V = dv - g t_b) and its pressure
    the calibrated one times exp(-(h - h0) / H): a higher staging, a lower pressure. Without
    the calibration's altitude the pressure is the calibrated one; without an upper
    calibration, none."""
    from hylaunch.studies.sizing.model import SCALE_HEIGHT_M as H

    g, v0, h0 = (3.0, 3.0, 1.0), 1000.0 - 3.0 * 42.0, 8000.0
    loss = LossModel(g, 900.0, 8.0e4, upper_p_amb_eff_Pa=(3.5e4, 10.0),
                     upper_ignition_s=(42.0, 154.0), upper_ignition_alt_m=(h0, 7.0e4),
                     upper_ignition_v_m_s=(v0, 4000.0))  # fmt: skip
    tb = [42.0, 112.0, 160.0]
    assert loss.upper_p_amb_Pa(1, tb, [1000.0]) == pytest.approx(3.5e4, rel=1e-12)
    tb2 = [46.2, 112.0, 160.0]
    h = h0 * (1050.0 - 3.0 * 46.2) * 46.2 / (v0 * 42.0)
    got = loss.upper_p_amb_Pa(1, tb2, [1050.0])
    assert got == pytest.approx(3.5e4 * math.exp(-(h - h0) / H), rel=1e-12)
    assert got < 3.5e4 < loss.upper_p_amb_Pa(1, [38.0, 112.0, 160.0], [950.0])
    bare = LossModel(g, 900.0, 8.0e4, upper_p_amb_eff_Pa=(3.5e4, 10.0),
                     upper_ignition_s=(42.0, 154.0))  # fmt: skip
    assert bare.upper_p_amb_Pa(1, tb2, [1050.0]) == 3.5e4
    assert LossModel(g, 900.0, 8.0e4).upper_p_amb_Pa(1, tb, [1000.0]) == 0.0


HYBRID = """
[[stage]]
kind = "hybrid"
fuel = "solid-methane"
oxidizer = "lox"
propellant_kg = {{ min = 10, max = 5000, start = {mp} }}
burn_time_s = {tb}
pc_bar = 30
of = 3.2
expansion_ratio = 12
"""


def _three_hybrid_mission(tmp_path):
    """A 400 km sizing mission of three hybrid stages (900 / 300 / 100 kg, 80 / 100 / 120 s
    starts) on the 400 km launcher template, written in tmp_path and loaded."""
    tpl = (ROOT / "examples" / "missions" / "seed_launcher_400km_scaled_ideal.toml").as_posix()
    text = (
        f'kind = "sizing"\nname = "t"\nlauncher_template = "{tpl}"\n[payload]\nmass_kg = 10.0\n'
        "[orbit]\naltitude_km = 400.0\ninclination_deg = 45.0\n[sizing]\nreserve_m_s = 50\n"
        + "".join(HYBRID.format(mp=mp, tb=tb) for mp, tb in ((900, 80), (300, 100), (100, 120)))
    )
    (tmp_path / "m.toml").write_text(text)
    return load_sizing_mission(tmp_path / "m.toml")


@pytest.mark.parametrize("payload_delta_kg", [0.0, -3.0])
def test_calibrated_model_margin_equals_the_optimum(tmp_path, payload_delta_kg):
    """Invariant (the calibration's definition): at the calibration point, the model with
    the calibrated losses (and the payload the optimum was solved with) predicts the margin
    of the optimum, dv = c ln(m_f / (m_f - m_left)) minus the reserve, to rounding; the
    gravity terms are the integrals over the burn times."""
    m = _three_hybrid_mission(tmp_path)
    x0 = np.array([v.start for v in m.variables()], float)
    lin = Linearisation(x0, 0.15 * x0, 0.15 * np.eye(3), np.ones(3), np.ones(3), 10.0, 0.0, 3)
    model = SizingModel(m, lin, LossModel((7.0, 3.0, 1.0), 450.0, 3e4), 7669.0)
    e = model.evaluate(x0)
    real = SimpleNamespace(burn_s=(80.0, 100.0, 120.0), isp_vac_s=tuple(e["isp_vac_s"]))
    t = np.linspace(0.0, 50.0, 201)
    z = np.zeros_like(t)
    up = np.column_stack([R0 + 10.0 * t, z, z])
    vel = np.column_stack([np.full_like(t, 10.0), z, z])
    phases = tuple(
        _phase(k, "free", t, up, vel, alt=np.full_like(t, 1e3), thrust=np.ones_like(t))
        for k in (1, 2, 3)
    )
    opt = SimpleNamespace(phases=phases, final_mass_kg=40.0, margin_kg=2.0)
    env = SimpleNamespace(
        planet=SimpleNamespace(gm_m3_s2=MU),
        atmosphere=SimpleNamespace(at=lambda h: SimpleNamespace(p_Pa=2.0e4)),
    )
    areas = (0.01, 0.02, 0.005)  # [m^2]: every mean pressure below sea level's (no clamp)
    cal = O.calibrate(model, x0, real, opt, env, areas, payload_delta_kg)
    lin2 = Linearisation(x0, lin.dry0, lin.jac, lin.expelled_ratio, lin.isp_ratio,
                         10.0 + payload_delta_kg, 0.0, 3)  # fmt: skip
    e2 = SizingModel(m, lin2, cal, 7669.0).evaluate(x0)
    dv = G0 * real.isp_vac_s[-1] * math.log(40.0 / 38.0)
    assert e2["margin_m_s"] == pytest.approx(dv - 50.0, abs=1e-6)
    g_int = O.gravity_integrals(opt, 3, MU)
    assert np.allclose(cal.gravity_m_s2, g_int / np.array(real.burn_s), rtol=1e-12)
    assert 0.0 <= cal.p_amb_eff_Pa <= 101_325.0
    # each stage's back-pressure loss in the model is the optimum's integral at x0
    bp = [O.back_pressure_loss(opt, env.atmosphere, a, stage=k + 1) for k, a in enumerate(areas)]
    assert np.allclose(e2["back_pressure_loss_m_s"], bp, rtol=1e-9)
    assert cal.upper_ignition_s == pytest.approx((80.0, 180.0))
    assert cal.upper_ignition_alt_m == pytest.approx((1e3, 1e3))
    assert cal.payload_delta_kg == payload_delta_kg


@pytest.mark.slow
def test_optimum_check_on_the_shipped_400km_design(tmp_path):
    """Invariants on the real case (about a minute): at the shipped 400 km design the
    optimal ascent converges from the 6-DOF flight of its own program; the model
    calibrated on it predicts the optimum's margin at that design (to rounding); the
    calibrated gravity terms are a fraction of g (0 < g sin(gamma) < 9.81 m/s^2) and the
    back-pressure term lies between vacuum and sea level; the optimal steering flown in
    6-DOF reaches the orbit within 10 km of the target (the 6-DOF cutoff and
    circularisation tolerances are a few km)."""
    from hylaunch.cli._sizing_common import read_guidance, read_losses, read_start
    from hylaunch.studies.sizing.model import circular_speed_m_s
    from hylaunch.studies.sizing.run import build_point, linearise

    summary = ROOT / "examples" / "sized" / "400km" / "summary.toml"
    m = load_sizing_mission(ROOT / "examples" / "missions" / "size_400km.toml")
    m = m.with_start(read_start(summary))
    x = np.array([v.start for v in m.variables()], float)
    _, _, _, real = build_point(m, x, tmp_path, "t")
    lin = linearise(m, x, real, tmp_path, jacobian=False)
    model = SizingModel(m, lin, read_losses(summary), circular_speed_m_s(400e3))
    chk, cal = O.optimum_check(m, model, x, real, tmp_path, "t", read_guidance(summary))
    assert chk.converged and cal is not None, chk.optimum_status
    got = SizingModel(m, lin, cal, model.v_circ).evaluate(x)["margin_m_s"]
    assert got == pytest.approx(chk.optimum_margin_m_s - m.spec.sizing.reserve_m_s, abs=1e-6)
    assert all(0.0 < g < 9.81 for g in cal.gravity_m_s2)
    assert 0.0 <= cal.p_amb_eff_Pa <= 101_325.0
    s = chk.summary
    assert s["perigee_km"] == pytest.approx(400.0, abs=10.0)
    assert s["apogee_km"] == pytest.approx(400.0, abs=10.0)


def test_secant_losses_reproduce_both_calibrations(tmp_path):
    """Invariant of Broyden's secant update of L_0: the model with the updated losses
    gives the margin calibrated at the new point (the gradient term vanishes there) and the
    margin the previous calibration gave at its point, to rounding; without a previous
    point the losses are unchanged."""
    from dataclasses import replace

    from hylaunch.studies.sizing.model import secant_losses

    m = _three_hybrid_mission(tmp_path)
    xa = np.array([v.start for v in m.variables()], float)
    xb = xa * np.array([0.9, 1.1, 1.05])
    lin = Linearisation(xb, 0.15 * xb, 0.15 * np.eye(3), np.ones(3), np.ones(3), 10.0, 0.0, 3)
    prev = LossModel((7.0, 3.0, 1.0), 800.0, 3e4, "a", tuple(xa), -12.0)
    new = LossModel((6.0, 3.5, 1.0), 900.0, 3e4, "b", tuple(xb), 4.0)
    model = SizingModel(m, lin, new, 7669.0)
    upd = secant_losses(new, prev, model, model.lo, model.hi)
    got = SizingModel(m, lin, upd, 7669.0)
    assert got.evaluate(xa)["margin_m_s"] == pytest.approx(-12.0, abs=1e-6)
    assert got.evaluate(xb)["margin_m_s"] == pytest.approx(model.evaluate(xb)["margin_m_s"])
    assert secant_losses(new, replace(prev, x0=()), model, model.lo, model.hi) == new
    # a calibration on an optimum with a lighter payload gives no secant
    light = replace(new, payload_delta_kg=-5.5)
    assert secant_losses(light, prev, model, model.lo, model.hi) == light
    assert secant_losses(new, replace(prev, payload_delta_kg=-5.5), model, model.lo,
                         model.hi) == new  # fmt: skip


def test_a_lighter_payload_optimum_does_not_confirm_a_design():
    """Regression of the confirmation rule: an optimum solved with a lighter payload (the
    retry of a design short of the orbit) never confirms a design, whatever its margin;
    with the mission's payload, a margin within the tolerance of the reserve does."""
    from hylaunch.studies.sizing.run import CHECK_TOL_M_S, _close, _meets

    sz = SimpleNamespace(reserve_m_s=50.0)

    def chk(margin, delta):
        return O.FlightCheck(4700.0, margin, 2.0, "Solve_Succeeded", 30, delta, margin, True,
                             [], {})  # fmt: skip

    assert _close(chk(55.0, 0.0), sz) and _meets(chk(55.0, 0.0), sz)
    assert _meets(chk(120.0, 0.0), sz) and not _close(chk(120.0, 0.0), sz)
    assert not _meets(chk(50.0 - CHECK_TOL_M_S - 1.0, 0.0), sz)
    assert not _meets(chk(112.0, -5.5), sz) and not _close(chk(50.0, -5.5), sz)


def test_the_filter_does_not_cycle_between_two_iterates():
    """Regression of the step acceptance: a 400 km run alternated between 4241.8 kg 6 m/s
    short and 4240.7 kg 24 m/s short (violation cap 25 m/s), each acceptable from the other
    alone; against both accepted iterates the return to the first is refused. The step
    size is the largest relative change of a variable (closed form)."""
    from hylaunch.studies.sizing.run import acceptable, filter_accepts, step_size

    a, b = (4241.8, 6.0), (4240.7, 24.0)
    assert acceptable(*a, *b, 25.0) and acceptable(*b, *a, 25.0)
    assert filter_accepts([a], *b, 25.0)
    assert not filter_accepts([a, b], *a, 25.0)
    assert filter_accepts([a, b], 4230.0, 5.0, 25.0)  # lighter and closer to the margin
    x = np.array([100.0, 50.0, 2.0])
    assert step_size(x, np.array([104.0, 49.0, 2.1])) == pytest.approx(0.05)


def test_read_losses_upper_stage_pressures(tmp_path):
    """Error path and round trip of --losses: the upper stages' calibration keys of a
    summary are read into the LossModel (absent in an older summary: none); a list of
    another length than upper_p_amb_eff_Pa is a ConfigError naming the key."""
    from hylaunch.cli._sizing_common import read_losses
    from hylaunch.errors import ConfigError

    base = (
        "[losses]\ngravity_m_s2 = [3.3, 3.4, 1.0]\nother_m_s = 620.0\nstage1_p_amb_eff_Pa = 8e4\n"
    )
    up = (
        "upper_p_amb_eff_Pa = [5900.0, 0.0]\nupper_ignition_s = [46.8, 154.3]\n"
        "upper_ignition_alt_m = [8900.0, 71000.0]\n"
        "upper_ignition_v_m_s = [600.0, 4300.0]\n"
    )
    p = tmp_path / "summary.toml"
    p.write_text(base + up)
    loss = read_losses(p)
    assert loss.upper_p_amb_eff_Pa == (5900.0, 0.0)
    assert loss.upper_ignition_alt_m == (8900.0, 71000.0)
    assert loss.upper_ignition_v_m_s == (600.0, 4300.0)
    p.write_text(base)
    assert read_losses(p).upper_p_amb_eff_Pa == ()
    p.write_text(base + up.replace("[46.8, 154.3]", "[46.8]"))
    with pytest.raises(ConfigError, match="upper_ignition_s"):
        read_losses(p)
