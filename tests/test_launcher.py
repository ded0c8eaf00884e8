"""The paper's launcher flown end to end from its file (cases.launcher, mission)."""

from __future__ import annotations

import math
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hylaunch.analysis.orbit import apsides_from_energy, elements_from_state
from hylaunch.cases.launcher import LauncherFlight, fly_launcher, validate_launcher
from hylaunch.errors import ConfigError
from hylaunch.io.config import read_toml
from launcher_files import ideal_table1_text

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TOL_ROUTES_M = 1.0  # [m] two routes to the apsides agree to round-off of 7e6 m radii


def ideal_table1_data() -> dict:
    """The shipped Table-1 file as the ideal-loop regression flies it (tests/launcher_files.py:
    ``control = "ideal"``, kick 0.4132 deg, no stage-2 fins), i.e. without the two changes
    that make the file flyable with the physical actuators (docs/gnc_loop.md; that flight is
    tests/test_gnc_loop.py)."""
    return tomllib.loads(ideal_table1_text())


@pytest.fixture(scope="module")
def seed() -> LauncherFlight:
    """examples/seed_launcher.toml in its ideal-loop form, flown with a coarser tolerance
    (fast test)."""
    path = EXAMPLES / "seed_launcher.toml"
    case = validate_launcher(ideal_table1_data(), path)
    case = replace(case, plan=replace(case.plan, rtol=1e-7, atol=1e-5))
    return fly_launcher(case)


def test_table1_reaches_orbit_checked_by_two_routes(seed):
    """Published case (paper Table 1, flown as given) + independent check: the insertion
    state's apsides from the vector elements and from energy and angular momentum agree;
    the orbit is viable (perigee > 150 km) and near the 400 km target."""
    s = seed.summary
    x = seed.result.insertion_state
    planet = seed.case.environment.planet
    el = elements_from_state(x[0:3], x[3:6], planet.gm_m3_s2, planet.a_m)
    _, _, (rp2, ra2) = apsides_from_energy(x[0:3], x[3:6], planet.gm_m3_s2)
    assert abs(el.rp_m - rp2) < TOL_ROUTES_M and abs(el.ra_m - ra2) < TOL_ROUTES_M
    assert s["viable_orbit"] and s["orbit_class"] == "orbit"
    assert s["last_burn_end"] == "circularised"
    # and credibly (studies.constraints): no near-orbital coast below the entry interface,
    # the fairing off in powered flight, the payload below 1135 W/m^2, q alpha in the limit
    assert s["constraint_violations"] == []
    assert s["coast_min_altitude_km"] > 121.92 and not s["fairing_jettison_in_coast"]
    # J2 makes the osculating radius oscillate by ~10 km around the two-body target
    assert 370.0 < s["perigee_km"] <= s["apogee_km"] < 430.0
    assert s["inclination_deg"] == pytest.approx(45.0, abs=0.05)  # yaw-steered to the plane
    # Table 1 as given: lift-off thrust-to-weight near 1.1 on the mass it implies
    assert 0.8 < s["liftoff_thrust_to_weight"] < 1.2
    assert s["liftoff_mass_kg"] > 4000.0  # ~3.8 t of propellant, not the text's 1200 kg


def test_budget_adds_up(seed):
    """Invariant: the inertial budget terms add up to the achieved speed change (residual
    below 0.1% of it: trapezoidal quadrature on the step samples), and the final inertial
    speed is the Earth-rotation gain plus the achieved change."""
    s = seed.summary
    assert abs(s["dv_residual_m_s"]) < 1e-3 * s["dv_achieved_m_s"]
    speed = np.linalg.norm(seed.result.insertion_state[3:6])
    assert speed == pytest.approx(s["dv_earth_rotation_gain_m_s"] + s["dv_achieved_m_s"], abs=1e-6)
    omega_r = 7.292115e-5 * (6378137.0 + 10.0) * math.cos(math.radians(44.34))
    assert s["dv_earth_rotation_gain_m_s"] == pytest.approx(omega_r, rel=5e-3)  # geodetic r
    for key in ("dv_gravity_loss_m_s", "dv_drag_loss_m_s", "dv_steering_loss_m_s"):
        assert s[key] > 0.0


def test_earth_relative_budget(seed):
    """Invariant: the Earth-relative budget closes too (0.1 % of the gain) and ends at
    |v_I - omega x r| at insertion; it starts from rest, so it has no pad speed. Both budgets
    share the ideal and back-pressure terms (frame-free), and the steering loss is far smaller
    relative to the Earth: the early vertical thrust is along v_E, not along v_I, which
    carries the pad's eastward speed. The coasts' part of the gravity loss is a part."""
    s = seed.summary
    assert abs(s["dv_E_residual_m_s"]) < 1e-3 * s["dv_E_achieved_m_s"]
    x = seed.result.insertion_state
    w = np.array([0.0, 0.0, seed.case.environment.planet.omega_eff])
    speed_E = float(np.linalg.norm(x[3:6] - np.cross(w, x[0:3])))
    assert s["insertion_earth_relative_speed_m_s"] == pytest.approx(speed_E, rel=1e-12)
    assert s["dv_E_achieved_m_s"] == pytest.approx(speed_E, rel=1e-9)
    assert s["dv_E_ideal_m_s"] == s["dv_ideal_m_s"]
    assert s["dv_E_pressure_loss_m_s"] == s["dv_pressure_loss_m_s"]
    assert s["dv_E_steering_loss_m_s"] < 0.3 * s["dv_steering_loss_m_s"]
    for frame in ("dv", "dv_E"):
        assert 0.0 < s[f"{frame}_gravity_loss_coast_m_s"] < s[f"{frame}_gravity_loss_m_s"]


def test_sequence_and_hand_over(seed):
    """Invariant: events in the planned order; at each separation the state mass drops by
    exactly stack.separate(); the attitude loop tracks within 5 deg in powered flight."""
    names = [e.name for e in seed.result.traj.events]
    order = ["rail_exit", "stage1_burnout", "stage1_separation", "stage2_ignition",
             "stage2_burnout", "stage2_separation", "stage3_ignition", "cutoff", "apoapsis",
             "circularised"]  # fmt: skip
    assert [n for n in names if n in order] == order
    assert "fairing_jettison" in names
    traj, stack = seed.result.traj, seed.case.stack
    t, m = np.asarray(traj.t_s), np.asarray(traj.mass_kg)
    jumps = np.flatnonzero((np.diff(t) == 0.0) & (np.diff(m) < 0.0))
    sep_times = [e.time_s for e in traj.events if e.name in stack.events]
    assert len(sep_times) == len(stack.events)
    i = 0
    for k in jumps:  # events at the same instant are applied one after the other
        mass = m[k]
        while i < len(sep_times) and sep_times[i] == t[k]:
            mass = stack.separate(i, mass)
            i += 1
        assert m[k + 1] == pytest.approx(mass, abs=1e-9)
    assert i == len(stack.events)
    # yaw steering to the 45 deg plane from 44.3 deg latitude runs near the vertex of the
    # ground track, where the target plane turns fast: the 4 rad/s loop lags by a few deg
    assert seed.summary["max_attitude_error_deg"] < 5.0


def test_bad_file_is_a_config_error():
    """Input: a missing direction (neither inclination nor azimuth) names the key."""
    data = read_toml(EXAMPLES / "seed_launcher.toml")
    del data["mission"]["inclination_deg"]
    with pytest.raises(ConfigError, match="inclination_deg"):
        validate_launcher(data, EXAMPLES / "seed_launcher.toml")


def test_suborbital_descent_to_100km_matches_the_conic():
    """Closed form: in point-mass gravity the time from burnout (above 100 km) to the
    descent through 100 km is the Kepler time on the conic of the burnout state (drag
    above 100 km is ~1e-4 m/s^2). Tolerance 2 s: the crossing is interpolated linearly
    between samples up to 30 s apart (error ~ g dt^2 / 8 / v_z ~ 0.8 s)."""
    from hylaunch.dynamics import make_environment

    path = EXAMPLES / "seed_suborbital.toml"
    case = validate_launcher(read_toml(path), path)
    env = make_environment(case.environment.planet, "point-mass", "us76-msis",
                           site_deg=(44.34, 28.68))  # fmt: skip
    fl = fly_launcher(replace(case, environment=env))
    s, traj = fl.summary, fl.result.traj
    assert s["suborbital_apogee_km"] > 300.0 and s["microgravity_time_s"] > 300.0
    x, t_bo = fl.result.insertion_state, fl.result.insertion_time_s
    gm = env.planet.gm_m3_s2
    r, v = x[0:3], x[3:6]
    assert r @ v > 0.0  # still climbing at burnout
    en = 0.5 * v @ v - gm / np.linalg.norm(r)
    a = -gm / (2 * en)
    e = math.sqrt(1 + 2 * en * np.linalg.norm(np.cross(r, v)) ** 2 / gm**2)
    t, h = np.asarray(traj.t_s), np.asarray(traj.alt_m) - 100e3
    rr = np.linalg.norm(np.asarray(traj.r_I), axis=1)
    k = int(np.flatnonzero((h[:-1] >= 0) & (h[1:] < 0))[-1])
    f = -h[k] / (h[k + 1] - h[k])
    t_dn, r_dn = t[k] + f * (t[k + 1] - t[k]), rr[k] + f * (rr[k + 1] - rr[k])
    e_bo = math.acos((1 - np.linalg.norm(r) / a) / e)
    e_dn = 2 * math.pi - math.acos((1 - r_dn / a) / e)
    dt = math.sqrt(a**3 / gm) * ((e_dn - e * math.sin(e_dn)) - (e_bo - e * math.sin(e_bo)))
    assert t_dn - t_bo == pytest.approx(dt, abs=2.0)


def test_400km_ideal_loop_variant_reaches_the_circular_orbit():
    """Published-case comparison (paper: 10 kg to 400 km; text: ~1200 kg): the lightest
    variant of the family in its ideal-loop form, flown end to end at the file's
    tolerances, circularises at 400 km (J2 makes the osculating apsides differ from the
    two-body target by up to ~10 km) with 10 kg, at less than half the Table-1 lift-off
    mass. The family's actuator file is examples/missions/seed_launcher_400km_scaled.toml."""
    path = EXAMPLES / "missions" / "seed_launcher_400km_scaled_ideal.toml"
    fl = fly_launcher(validate_launcher(read_toml(path), path))
    s = fl.summary
    assert s["last_burn_end"] == "circularised" and s["viable_orbit"]
    assert s["constraint_violations"] == [] and s["max_q_alpha_kPa_deg"] < 150.0
    assert 390.0 < s["perigee_km"] <= s["apogee_km"] < 410.0
    assert s["payload_kg"] == 10.0
    assert s["liftoff_mass_kg"] < 0.5 * 4329.0
    assert abs(s["dv_residual_m_s"]) < 1.0


def test_table1_low_coast_program_is_flagged(seed):
    """Regression of a review finding: the earlier Table-1 program (kick 0.6187 deg, final
    pitches 18.43 / 2.78 deg, continuous initial pitches) osculates a 386 km circular orbit
    at the end, but cuts off at ~90 km, coasts at near-orbital speed down to ~89 km with
    the fairing on (jettisoned in the coast) and flies q alpha ~258 kPa deg: the summary
    must say "orbit (constraints violated ...)" and viable_orbit False."""
    case = seed.case
    plan = case.plan
    upper = tuple(
        replace(u, thetaf_rad=math.radians(th), theta0_rad=None)
        for u, th in zip(plan.upper, (18.4323, 2.7802), strict=True)
    )
    plan = replace(plan, liftoff=replace(plan.liftoff, kick_deg=0.6187), upper=upper)
    s = fly_launcher(replace(case, plan=plan)).summary
    assert s["osculating_orbit_viable"] and not s["viable_orbit"]
    assert s["orbit_class"].startswith("orbit (constraints violated")
    assert s["coast_min_altitude_km"] < 100.0 and s["fairing_jettison_in_coast"]
    assert s["max_q_alpha_kPa_deg"] > 200.0 and len(s["constraint_violations"]) >= 3


def test_set_guidance_round_trip_with_initial_pitches(tmp_path):
    """Invariant: parameters written by studies.ascent.set_guidance (kick, final and
    initial pitches) are read back by the launcher schema to 1e-4 deg (4 decimals), and
    writing twice does not duplicate theta0_deg lines."""
    from hylaunch.studies.ascent import plan_params, set_guidance

    src = EXAMPLES / "seed_launcher.toml"
    p = [0.5, 20.0, 1.0, 40.0, 15.0]
    text = set_guidance(set_guidance(src.read_text(), [1.0, 2.0, 3.0, 4.0, 5.0]), p)
    assert text.count("theta0_deg") == 2
    path = tmp_path / "seed.toml"
    path.write_text(text.replace('"motors/', f'"{EXAMPLES}/motors/'))
    case = validate_launcher(read_toml(path), path)
    assert plan_params(case.plan, free_theta0=True) == pytest.approx(p, abs=1e-4)
