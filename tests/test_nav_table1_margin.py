"""Why the Table-1 launcher impacts in its stage-2 burn on a navigation that is inside its
3-sigma: the file's pitch kick (0.30 deg) sits at the upper edge of the window of kicks
its ascent survives, so an attitude error of a fraction of a milliradian at the kick is
enough, and the HG1700's pad-levelling tilt is 1 mrad (1-sigma per axis, the
accelerometer bias over g).

The mechanism (flights of examples/seed_launcher.toml): a steeper early gravity turn
leaves stage 1 on a flatter path (flight path angle 43.9 deg at 100 s on the HG1700 +
magnetometer + radio altimeter navigation of seed 1, 48.0 deg on the true state), stage 2
ignites at 14 km and flies PEG's steering at 11-15 deg angle of attack, on the 140 kPa deg
q-alpha load relief; on the flatter path the dynamic pressure is higher, the relief lets
it less angle of attack, the path flattens more: the load relief pins it at 140 kPa deg
from 140 s on while q grows from 9 to 35 kPa and the vehicle dives into the ground under
thrust. The true-state flight flies the same file with the kick at 0.10 to 0.32 deg and
fails from 0.33 deg (checked: 0.10, 0.15, 0.20, 0.25, 0.28, 0.31, 0.32 orbit; 0.33 impact
in the coast, 0.34 and 0.38 impact in the stage-2 burn).
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from hylaunch.cases.launcher import fly_launcher, validate_launcher

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"


def _fly(kick_deg: float, nav: dict | None = None) -> dict:
    data = tomllib.loads(SEED.read_text())
    data["guidance"]["kick_deg"] = kick_deg
    if nav is not None:
        data["gnc"]["navigation"] = nav
    return fly_launcher(validate_launcher(data, SEED)).summary


def test_true_state_flight_fails_just_above_the_file_kick():
    """Regression (the vehicle's margin, no navigation): the true-state flight with the kick
    0.04 deg (0.7 mrad) above the file's 0.30 deg impacts during the stage-2 burn (at
    256 s), a failure the size of the HG1700 pad tilt produces."""
    s = _fly(0.34)
    assert "impact during the stage-2 burn" in str(s["aborted"])
    assert 200.0 < s["insertion_time_s"] < 290.0


@pytest.mark.slow
def test_kick_window_and_the_hg1700_magnetometer_flight():
    """Regression, slow (about 70 s of CPU): the true-state flight reaches its orbit with
    the kick at 0.10 and 0.32 deg (the window's edges as far as checked); the HG1700 +
    magnetometer + radio altimeter navigation of seed 1, which impacts in the stage-2 burn
    with the file's 0.30 deg, reaches an orbit with the kick moved inside the window
    (0.20 deg: 400.8 x 419.7 km, the mission achieved)."""
    for kick in (0.10, 0.32):
        s = _fly(kick)
        assert s["mission_achieved"] and abs(s["perigee_km"] - 400.0) < 10.0, kick
    nav = {"mode": "ins", "imu": "hg1700", "aids": ["magnetometer", "radio_altimeter"],
           "seed": 1}  # fmt: skip
    s = _fly(0.30, nav)
    assert "impact during the stage-2 burn" in str(s["aborted"])
    s = _fly(0.20, nav)
    assert s["mission_achieved"] and s["viable_orbit"]
    assert abs(s["perigee_km"] - 400.0) < 20.0 and abs(s["apogee_km"] - 400.0) < 30.0
