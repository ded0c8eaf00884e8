"""Why the Table-1 launcher impacted in its stage-2 burn on an HG1700 navigation inside its
3-sigma, and what flies it.

The cause is the vehicle's open-loop stage-1 program, not the navigation. With the
program open loop (``[gnc] path_time_constant_s = 0``), the file's pitch kick (0.30 deg)
sits at the upper edge of the kicks its ascent survives on the true state (orbit from 0.10
to 0.32 deg; impact in the coast at 0.33 deg, in the stage-2 burn at 0.34 and 0.38 deg),
while the HG1700's pad-levelling tilt is 1 mrad (0.057 deg, 1-sigma per axis: its 1 mg
accelerometer bias over g). At a lift-off thrust-to-weight of 1.05 a thrust tilt turns the
velocity by several times itself before the kick, and the gravity turn amplifies it: the
flight-path angle at 100 s was 43.9 deg on the HG1700 + magnetometer + radio altimeter
navigation of seed 1 against 48.0 deg on the true state, 63.3 deg on the true state with a
0.20 deg kick. On the flatter path stage 2 ignites at 14 km and flies PEG's steering at
11-15 deg angle of attack on the 140 kPa deg q-alpha load relief; the higher dynamic
pressure leaves it less angle of attack, the path flattens further, the relief pins it at
140 kPa deg while q grows from 9 to 35 kPa, and it dives into the ground under thrust.

Closing stage 1 on the flight-path angle of the navigated velocity (the file's
``path_time_constant_s = 5``, :mod:`hylaunch.gnc.guidance` path tracking) removes the
sensitivity: the same navigation reaches orbit.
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
    """Regression, slow (about 60 s of CPU): the HG1700 + magnetometer + radio altimeter
    navigation of seed 1 impacts in the stage-2 burn on the open-loop stage-1 program and
    reaches the orbit with the stage-1 path tracking of the file."""
    s = _fly(nav=MAG, tracking=False)
    assert "impact during the stage-2 burn" in str(s["aborted"])
    s = _fly(nav=MAG)
    # an orbit (on target within 5 km or not: this navigation is judged within 30 km below)
    assert s["viable_orbit"] and s["outcome_class"] in ("orbit", "off_target_orbit")
    assert abs(s["perigee_km"] - 400.0) < 30.0 and abs(s["apogee_km"] - 400.0) < 30.0
