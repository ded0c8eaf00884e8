"""Mission sequence: staging hand-over, budget consistency, orbit keeping (hylaunch.mission)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hylaunch.analysis.budget import delta_v_budget
from hylaunch.analysis.launcher import evaluate_phase
from hylaunch.analysis.orbit import elements_from_state, state_from_elements
from hylaunch.dynamics import SimOptions, make_environment, simulate, time_event
from hylaunch.earth.constants import WGS84
from hylaunch.earth.frames import dcm_to_quat
from hylaunch.gnc import IdealAttitudeLoop, Prograde
from hylaunch.gnc.attitude import commanded_axes
from hylaunch.mission import concat_trajectories
from hylaunch.vehicle.launcher import LauncherModel
from hylaunch.vehicle.stack import table1_stack

TOL_MASS = 1e-9  # [kg] round-off on masses of a few tonnes
TOL_REL = 1e-10  # [-] round-off on first and second moments of mass


@pytest.fixture(scope="module")
def stack():
    return table1_stack(10.0)


def _moments(cfg, mass_kg):
    mp = cfg.mass_properties(-1.0, mass_kg)
    s = -mp.cg_B[0]
    iyy = mp.inertia_B[1][1]
    return mass_kg, mass_kg * s, iyy + mass_kg * s * s, mp.inertia_B[0][0]


def test_separations_remove_exactly_the_separated_parts(stack):
    """Invariant: at every separation or jettison the mass, the first moment about the datum
    and the second moments (transverse about the datum, axial) drop by exactly those of
    the parts that leave (plus the spent motor at its current mass at a stage separation),
    summed independently from the part list."""
    cfgs = stack.configurations
    assert len(stack.events) == len(cfgs) - 1
    for i, name in enumerate(stack.events):
        a, b = cfgs[i], cfgs[i + 1]
        stage_sep = a.stage != b.stage
        m_before = a.final_mass_kg if stage_sep else 0.5 * (a.initial_mass_kg + a.final_mass_kg)
        m_after = stack.separate(i, m_before)
        gone = [p for p in a.parts if p not in b.parts and not p.group.startswith("motor")]
        dm = sum(p.mass_kg for p in gone)
        ds = sum(p.mass_kg * p.cg_m for p in gone)
        dj = sum(p.iyy_kg_m2 + p.mass_kg * p.cg_m**2 for p in gone)
        dx = sum(p.ixx_kg_m2 for p in gone)
        if stage_sep:
            mm = m_before - a.fixed_mass_kg
            xl, ixm, iym, *_ = a.motor.at_mass(mm)
            xm = a.stages[0].fwd_m + xl
            dm, ds, dj, dx = dm + mm, ds + mm * xm, dj + iym + mm * xm * xm, dx + ixm
        before, after = _moments(a, m_before), _moments(b, m_after)
        assert before[0] - after[0] == pytest.approx(dm, abs=TOL_MASS), name
        assert before[1] - after[1] == pytest.approx(ds, rel=TOL_REL, abs=1e-9), name
        assert before[2] - after[2] == pytest.approx(dj, rel=TOL_REL, abs=1e-8), name
        assert before[3] - after[3] == pytest.approx(dx, rel=TOL_REL, abs=1e-9), name


def _aligned_state(r, v, mass):
    x = np.zeros(14)
    x[0:3], x[3:6], x[13] = r, v, mass
    fake = x.copy()
    fake[6] = 1.0
    d, s, _ = Prograde().command(0.0, fake, None, 0.0)
    c = np.array(commanded_axes(d, s))
    x[6:10] = dcm_to_quat(c)
    return x


def test_vacuum_burn_along_velocity_budget_closes(stack):
    """Consistency: no aerodynamics, no Earth rotation, vacuum, thrust along the inertial
    velocity (ideal attitude loop): the achieved speed gain equals the ideal delta-v minus
    the gravity loss from the trajectory within 0.1%; steering, drag and pressure terms
    vanish (< 1 m/s)."""
    planet = replace(WGS84, rotating=False)
    env = make_environment(planet, "point-mass", "vacuum")
    cfg = stack.configurations[-1]
    loop = IdealAttitudeLoop(8.0, 0.9)
    model = LauncherModel(cfg, Prograde(), loop, True, 0.0, 0.0, 0.0, aero=False)
    r0 = np.array([planet.a_m + 200e3, 0.0, 0.0])
    v0 = 6000.0 * np.array([math.sin(math.radians(10.0)), math.cos(math.radians(10.0)), 0.0])
    x0 = _aligned_state(r0, v0, cfg.initial_mass_kg)
    traj = simulate(
        model,
        x0,
        env,
        SimOptions(t_end_s=1e4, rtol=1e-9, atol=1e-6, max_step_s=2.0),
        events=[time_event(cfg.motor_end_time_s, "burnout", terminal=True)],
    )
    s = evaluate_phase(model, traj, env)
    b = delta_v_budget(
        traj.t_s, traj.v_I, traj.mass_kg, s.thrust_vac_I, s.aero_force_I, s.gravity_I,
        s.p_amb_Pa, s.exit_area_m2,
    )  # fmt: skip
    assert b.dv_ideal_m_s > 4000.0  # a real burn of the Table-1 stage 3
    assert b.achieved_m_s == pytest.approx(b.dv_ideal_m_s - b.dv_gravity_loss_m_s, rel=1e-3)
    assert abs(b.dv_steering_loss_m_s) < 1.0
    assert b.dv_drag_loss_m_s == 0.0 and b.dv_pressure_loss_m_s == 0.0


def test_coast_keeps_the_orbit(stack):
    """Invariant: a coast on a 400 km circular orbit in point-mass gravity keeps the
    energy, angular momentum and inclination over one period to the integrator tolerance
    (rtol 1e-10: relative drifts below 1e-9)."""
    planet = WGS84
    env = make_environment(planet, "point-mass", "vacuum")
    r, v = state_from_elements(planet.a_m + 400e3, 0.0, math.radians(45.0), 0.3, 0.0, 0.1)
    cfg = stack.configurations[-1]
    x0 = _aligned_state(r, v, cfg.final_mass_kg)
    model = LauncherModel(cfg, Prograde(), IdealAttitudeLoop(), False, 0.0, -1.0, planet.omega_eff)
    el0 = elements_from_state(r, v, planet.gm_m3_s2)
    traj = simulate(
        model, x0, env, SimOptions(t_end_s=el0.period_s, rtol=1e-10, atol=1e-6, max_step_s=60.0)
    )
    el1 = elements_from_state(traj.r_I[-1], traj.v_I[-1], planet.gm_m3_s2)
    assert el1.energy_J_kg == pytest.approx(el0.energy_J_kg, rel=1e-9)
    assert el1.h_m2_s == pytest.approx(el0.h_m2_s, rel=1e-9)
    assert el1.i_rad == pytest.approx(el0.i_rad, abs=1e-9)
    assert np.linalg.norm(traj.r_I[-1] - r) < 1.0  # [m] back where it started


def test_concat_keeps_samples_and_events(stack):
    """Invariant: the concatenation has every sample of its pieces in order and the events
    of both, sorted by time."""
    env = make_environment(WGS84, "point-mass", "vacuum")
    r, v = state_from_elements(WGS84.a_m + 400e3, 0.0, 0.5, 0.0, 0.0, 0.0)
    cfg = stack.configurations[-1]
    x0 = _aligned_state(r, v, cfg.final_mass_kg)
    model = LauncherModel(cfg, Prograde(), IdealAttitudeLoop(), False, 0.0, -1.0, 0.0)
    a = simulate(model, x0, env, SimOptions(t_end_s=50.0), events=[time_event(20.0, "t20")])
    b = simulate(
        model, a.state[-1], env, SimOptions(t_end_s=90.0, t0_s=50.0),
        events=[time_event(70.0, "t70")],
    )  # fmt: skip
    c = concat_trajectories([a, b])
    assert len(c) == len(a) + len(b)
    assert np.all(np.diff(c.t_s) >= 0.0)
    assert [e.name for e in c.events] == ["t20", "t70"]
    assert np.array_equal(c.alt_m, np.concatenate([a.alt_m, b.alt_m]))


def test_fairing_on_dynamic_pressure(stack):
    """Event location: with ``fairing_qbar_Pa`` the jettison happens where the dynamic
    pressure (calm air, Earth-relative speed) falls through the limit, located to 1e-6 of
    it, after the lift-off and before orbit."""
    from pathlib import Path

    from hylaunch.cases.launcher import fly_launcher, validate_launcher
    from hylaunch.io.config import read_toml
    from hylaunch.mission import dynamic_pressure_Pa

    root = Path(__file__).resolve().parents[1]
    path = root / "examples" / "missions" / "seed_launcher_400km_scaled_ideal.toml"
    data = read_toml(path)
    data["mission"]["fairing_qbar_Pa"] = 20.0  # q is 55 Pa when the fairing becomes next
    case = validate_launcher(data, path)
    fl = fly_launcher(replace(case, plan=replace(case.plan, circularise=False)))
    ev = fl.result.traj.event("fairing_jettison")
    assert ev is not None
    q = dynamic_pressure_Pa(ev.time_s, ev.state, case.environment)
    assert q == pytest.approx(20.0, rel=1e-6)


def test_zero_duration_phase_is_recorded_without_flying():
    """Invariant (no flight): a coast of zero duration (separation at burnout, hot staging)
    ends where it starts, with its end event recorded at that time; a time event at the
    phase's start time is never crossed, so simulating it would coast until impact."""
    from hylaunch.cases.launcher import load_launcher
    from hylaunch.mission.phases import _Runner

    case = load_launcher(Path(__file__).resolve().parents[1] / "examples" / "seed_launcher.toml")
    run = _Runner(case.stack, case.environment, case.plan)
    x = np.arange(14.0)  # any state: the phase must hand it back unchanged
    ended, (t, y, model) = run.run("coast", x, 100.7, None, False, 0.0, [], duration=0.0,
                                   end_name="stage1_separation")  # fmt: skip
    assert ended == "stage1_separation" and t == 100.7 and model is None
    assert np.array_equal(y, x) and run.phases == []
    assert [(r.name, r.time_s) for r in run.records] == [("stage1_separation", 100.7)]


@pytest.mark.slow
def test_hot_staging_at_burnout_flies_to_orbit(tmp_path):
    """Regression: the Table-1 file with separation_delay_s = 0 (stage 2 separates and
    ignites at the stage-1 burnout) coasted until impact; now it separates at the burnout
    and reaches the 400 km target within 5 km."""
    from hylaunch.cases.launcher import fly_launcher, validate_launcher
    from hylaunch.io.config import read_toml

    path = Path(__file__).resolve().parents[1] / "examples" / "seed_launcher.toml"
    data = read_toml(path)
    data["mission"]["separation_delay_s"] = 0.0
    flight = fly_launcher(validate_launcher(data, path))
    ev = {e.name: e.time_s for e in flight.result.traj.events}
    assert ev["stage1_separation"] == ev["stage1_burnout"]
    assert abs(flight.summary["perigee_km"] - 400.0) < 5.0
    assert abs(flight.summary["apogee_km"] - 400.0) < 5.0
