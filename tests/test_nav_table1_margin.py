"""The Table-1 launcher's margin on its open-loop stage-1 program, and what the stage-1 path
tracking buys on a navigated flight now that PEG steers the upper stages from ignition.

With the stage-1 program open loop (``[gnc] path_time_constant_s = 0``) and the true state,
a pitch kick 0.08 deg (1.4 mrad) above the file's 0.30 deg still ends in an impact during
the stage-2 burn: a change of the size of the HG1700's pad-levelling tilt (1 mrad, 1-sigma
per axis: its 1 mg accelerometer bias over g).

On the HG1700 + magnetometer + radio altimeter navigation of seed 1 the open-loop program
no longer fails: the upper stages' PEG (``q_blend_Pa = 0``, closed loop from ignition)
absorbs the flatter stage-1 path and the flight reaches a 405.6 x 419.8 km orbit
(inclination 44.988 deg; off target, the file's tolerance being 5 km). Flown with the file's
stage-1 path tracking (``path_time_constant_s = 5``, :mod:`hylaunch.gnc.guidance`) the same
navigation reaches 401.5 x 419.6 km. What the tracking still buys, from the two flights: the
perigee error 5.6 -> 1.5 km, the peak q alpha 142.9 -> 140.0 kPa deg (the load relief
commands 140), the drag loss 342 -> 313 m/s. What it does not change: the apogee, 419.8 /
419.6 km in both against 404.3 km on the true state (the file's flight: 402.7 x 404.3 km,
139.7 kPa deg, drag loss 312 m/s): that error comes from the navigation (insertion velocity
error about 21 m/s in both), not from the stage-1 path.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from hylaunch.cases.launcher import fly_launcher, validate_launcher

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"
MAG = {"mode": "ins", "imu": "hg1700", "aids": ["magnetometer", "radio_altimeter"], "seed": 1}


def _fly(kick_deg: float | None = None, nav: dict | None = None, tracking: bool = True) -> dict:
    data = tomllib.loads(SEED.read_text())
    if kick_deg is not None:
        data["guidance"]["kick_deg"] = kick_deg
    if nav is not None:
        data["gnc"]["navigation"] = nav
    if not tracking:
        data["gnc"]["path_time_constant_s"] = 0.0
    return fly_launcher(validate_launcher(data, SEED)).summary


def test_open_loop_stage1_fails_just_above_the_file_kick():
    """Regression (the vehicle's margin on its open-loop program, no navigation): the
    true-state flight with the kick 0.08 deg (1.4 mrad) above the file's 0.30 deg impacts
    during the stage-2 burn, a change of the size of the HG1700's pad tilt."""
    s = _fly(0.38, tracking=False)
    assert "impact during the stage-2 burn" in str(s["aborted"])


@pytest.mark.slow
def test_hg1700_magnetometer_flight_with_and_without_path_tracking():
    """Regression, slow (about 110 s of CPU, two flights): the HG1700 + magnetometer + radio
    altimeter navigation of seed 1 reaches the orbit on the open-loop stage-1 program and
    with the file's path tracking; the tracking lowers the perigee error, the peak q alpha
    and the drag loss, and leaves the navigation's apogee error as it is."""
    open_loop = _fly(nav=MAG, tracking=False)
    tracked = _fly(nav=MAG)
    for s in (open_loop, tracked):
        # an orbit (on target within 5 km or not: this navigation is judged within 30 km)
        assert not s["aborted"], s["aborted"]
        assert s["viable_orbit"] and s["outcome_class"] in ("orbit", "off_target_orbit")
        assert abs(s["perigee_km"] - 400.0) < 30.0 and abs(s["apogee_km"] - 400.0) < 30.0
    # the apogee error is the navigation's: 419.8 vs 419.6 km flown; 1 km is 7 times that
    assert abs(open_loop["apogee_km"] - tracked["apogee_km"]) < 1.0
    # perigee error 5.6 km open loop, 1.5 km tracked: the gain of 4.1 km, at least half of it
    gain_km = abs(open_loop["perigee_km"] - 400.0) - abs(tracked["perigee_km"] - 400.0)
    assert gain_km > 2.0, gain_km
    # the load relief commands 140 kPa deg: tracked 139.96 stays within 0.5 of it, the open
    # loop overshoots it by 2.9 (at least 1 asked)
    assert tracked["max_q_alpha_kPa_deg"] < 140.5 < 141.0 < open_loop["max_q_alpha_kPa_deg"]
    # drag loss 342 vs 313 m/s flown: at least half the 29 m/s saved
    assert open_loop["dv_drag_loss_m_s"] - tracked["dv_drag_loss_m_s"] > 15.0
