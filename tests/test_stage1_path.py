"""Stage 1 closed on the trajectory (hylaunch.gnc.guidance.PathTracking) in the 6-DOF loop
with the flight software and the physical actuators, on the shipped Table-1 file."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(scope="module")
def seed_case():
    from hylaunch.cases.launcher import load_launcher

    return load_launcher(EXAMPLES / "seed_launcher.toml")


def _stage1(case, env, law, t_end_s):
    """The first t_end_s of the stage-1 burn flown by the flight software (from the pad
    through the tower); returns the trajectory and the flight software's record."""
    from hylaunch.dynamics.eom import Rail
    from hylaunch.dynamics.events import time_event
    from hylaunch.dynamics.simulate import SimOptions, simulate
    from hylaunch.gnc.flight_software import FlightSoftware, PhaseSpec
    from hylaunch.vehicle.launcher import LauncherModel

    p = case.plan
    cfg = case.stack.configurations[0]
    fsw = FlightSoftware(p.gnc, env)
    comps = fsw.start_phase(PhaseSpec("program", cfg, True, 0.0, 0.0, law=law))
    hist = (fsw.act_t, fsw.act_cmds)
    model = LauncherModel(cfg, None, None, True, 0.0, 0.0, env.planet.omega_eff, True,
                          hardware=p.gnc.hardware(1), history=hist)  # fmt: skip
    opts = SimOptions(t_end_s=t_end_s, rtol=p.rtol, atol=p.atol, max_step_s=5.0, phase="stage1")
    traj = simulate(model, _pad_state(case, env), env, opts,
                    events=[time_event(t_end_s, "end", True)], components=comps,
                    rail=Rail(p.rail_length_m))  # fmt: skip
    return traj, fsw.history()


def _pad_state(case, env):
    from hylaunch.dynamics.state import initial_state

    p = case.plan
    return initial_state(p.lat_rad, p.lon_rad, p.alt_m, (0.0, 0.0, 0.0),
                         (p.azimuth_rad, 0.5 * math.pi, 0.0), (0.0, 0.0, 0.0),
                         case.stack.configurations[0].initial_mass_kg, env.planet,
                         rates="earth")  # fmt: skip


def test_stage1_tracks_its_reference_path_in_a_headwind(seed_case):
    """Closed loop (robustness without re-tuning, fast part): the first 50 s of the stage-1
    burn in a 15 m/s wind from the east (a headwind at the launch azimuth of 81 deg). The
    open-loop program (its gravity turn on the air-relative velocity) leaves the reference
    path: at 1.4 km (40 s) the air-relative flight-path angle is 20 deg below it (the fins'
    drift in the vertical rise, then the turn started 14 deg off; the full flight impacts at
    93 s); more than 15 deg asserted. Path tracking holds it within 0.1 deg at 1.4 and 2.2 km
    (the correction has taken the drift out by then; 6e-4 deg reached); the actuators
    saturate for less than 1 s (a few ticks, 0.66 s reached) and the flown q alpha stays
    below the load-relief limit."""
    from hylaunch.dynamics.environment import Environment
    from hylaunch.dynamics.eom import Rail
    from hylaunch.earth.wind import ConstantWind
    from hylaunch.gnc.guidance import PathTracking
    from hylaunch.mission.closed_loop import reference_path
    from hylaunch.mission.phases import liftoff_time

    case = seed_case
    p = case.plan
    env0 = case.environment
    env = Environment(env0.planet, env0.gravity, env0.atmosphere, ConstantWind(0.0, -15.0, 0.0))
    law = replace(p.liftoff, t_ref_s=liftoff_time(case.stack.configurations[0], env, p.alt_m))
    path = reference_path(case.stack, env, p, law, _pad_state(case, env), Rail(p.rail_length_m))
    errs = {}
    for name, lw in (("program", law), ("tracking", PathTracking(law, path, 5.0))):
        traj, h = _stage1(case, env, lw, 50.0)
        v_air = np.asarray(traj.v_ned) - np.array([0.0, -15.0, 0.0])
        fwd = v_air[:, 0] * math.cos(p.azimuth_rad) + v_air[:, 1] * math.sin(p.azimuth_rad)
        gam = np.arctan2(-v_air[:, 2], fwd)
        alt = np.asarray(traj.alt_m)
        errs[name] = {
            h: math.degrees(float(np.interp(h, alt, gam)) - path.gamma(h)) for h in (1400.0, 2200.0)
        }
        if name == "tracking":
            qa = h["qbar_Pa"] * np.radians(h["alpha_total_deg"])
            sat_s = 0.02 * ((h["sat_pitch"] + h["sat_yaw"] + h["sat_roll"]) > 0.5).sum()
    assert errs["program"][1400.0] < -15.0
    assert abs(errs["tracking"][1400.0]) < 0.1
    assert abs(errs["tracking"][2200.0]) < 0.1
    assert qa.max() < p.gnc.q_alpha_limit_Pa_rad
    assert sat_s < 1.0
