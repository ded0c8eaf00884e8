"""One wind schema: ``[environment.wind]`` has the same keys and the same convention
(meteorological: a profile gives the direction the wind blows FROM) in every flight-file
kind; the earlier launcher / rigid-body key is refused with the new key named; the Monte
Carlo wind draw writes the same keys for every kind."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hylaunch.cases.common import WindConfig, build_wind
from hylaunch.cases.launcher import validate_launcher
from hylaunch.cases.rigid_body import validate_rigid_body
from hylaunch.cases.sounding_rocket import validate_sounding_rocket
from hylaunch.dynamics.simulate import simulate
from hylaunch.errors import ConfigError
from hylaunch.io.config import read_toml, validate
from hylaunch.studies.montecarlo.wind import set_wind

EX = Path(__file__).resolve().parents[1] / "examples"
FILES = {
    "sounding_rocket": (EX / "sounding_rocket.toml", validate_sounding_rocket),
    "rigid_body": (EX / "verification" / "nesc_case06.toml", validate_rigid_body),
    "launcher": (EX / "seed_suborbital.toml", validate_launcher),
}
PROFILE = {
    "profile_alt_m": [0.0, 2000.0, 10000.0],
    "profile_speed_m_s": [5.0, 12.0, 30.0],
    "profile_from_deg": [270.0, 300.0, 20.0],
}


def _case(kind: str, wind: dict):
    path, build = FILES[kind]
    data = read_toml(path)
    data.setdefault("environment", {})["wind"] = wind
    return build(data, path)


@pytest.mark.parametrize(
    ("from_deg", "north", "east"),
    [(0.0, -1.0, 0.0), (90.0, 0.0, -1.0), (180.0, 1.0, 0.0), (270.0, 0.0, 1.0)],
)
def test_from_direction_is_meteorological(from_deg, north, east):
    # Closed form: a wind FROM azimuth A moves the air towards A + 180 deg, so a westerly
    # (from 270) has a positive east component; tolerance: rounding of cos/sin.
    w = build_wind(validate(WindConfig, {"profile_alt_m": [0.0], "profile_speed_m_s": [10.0],
                                         "profile_from_deg": [from_deg]}))  # fmt: skip
    assert w.ned(500.0) == pytest.approx((10.0 * north, 10.0 * east, 0.0), abs=1e-12)


def test_every_kind_reads_the_same_keys_the_same_way():
    # Invariant: the same [environment.wind] table gives the same air velocity at every
    # altitude in a sounding-rocket, a rigid-body and a launcher file.
    hs = (0.0, 700.0, 2000.0, 5000.0, 10000.0, 20000.0)
    ned = {k: [_case(k, PROFILE).environment.wind.ned(h) for h in hs] for k in FILES}
    for k in ("rigid_body", "launcher"):
        assert ned[k] == ned["sounding_rocket"], k  # the same code path: bit for bit
    # and a constant wind's components are where the air moves, in every kind
    for k in FILES:
        w = _case(k, {"north_m_s": 1.5, "east_m_s": -2.0}).environment.wind
        assert w.ned(3000.0) == (1.5, -2.0, 0.0), k


@pytest.mark.parametrize("kind", list(FILES))
def test_earlier_direction_key_names_the_new_key(kind):
    # Robustness: the key that meant "towards" is refused (never read with a flipped
    # meaning), in one line naming the new key and its convention.
    wind = {"profile_alt_m": [0.0], "profile_speed_m_s": [5.0], "profile_direction_deg": [90.0]}
    with pytest.raises(ConfigError) as exc:
        _case(kind, wind)
    msg = str(exc.value)
    assert "environment.wind.profile_direction_deg" in msg and "profile_from_deg" in msg
    assert "FROM" in msg and "\n" not in msg


@pytest.mark.parametrize("kind", list(FILES))
@pytest.mark.parametrize(
    ("wind", "fragment"),
    [
        ({"profile_alt_m": [0.0], "profile_speed_m_s": [5.0]}, "profile_from_deg"),
        ({**PROFILE, "east_m_s": 3.0}, "not both"),
    ],
)
def test_incomplete_or_double_wind_is_an_error(kind, wind, fragment):
    with pytest.raises(ConfigError, match=fragment):
        _case(kind, wind)


@pytest.mark.parametrize("kind", list(FILES))
def test_monte_carlo_draw_round_trips_through_every_kind(kind):
    # Invariant: the drawn north / east components written as the file's profile are read
    # back as the same air velocity at the profile's altitudes (tolerance: atan2 / cos /
    # sin rounding on components of order 10 m/s).
    alt = [0.0, 1500.0, 6000.0]
    comp = np.array([3.0, -4.0, 0.5, 2.0, 7.5, -9.0])  # north at each altitude, then east
    path, build = FILES[kind]
    data = read_toml(path)
    data.setdefault("environment", {})["wind"] = {"north_m_s": 1.0, "east_m_s": 2.0}
    set_wind(data, alt, comp)
    assert "north_m_s" not in data["environment"]["wind"]
    w = build(data, path).environment.wind
    for k, h in enumerate(alt):
        assert w.ned(h) == pytest.approx((comp[k], comp[3 + k], 0.0), abs=1e-12)


def test_rigid_body_profile_flies_as_the_equal_constant_wind():
    # Invariant through the flight: a profile of one speed from the west is the constant
    # wind east_m_s = speed; the NESC drag sphere (case 6) then drifts east, the wind's way,
    # and not faster than the wind. Tolerance 1e-6 m: the profile's north component is
    # 10 cos(90 deg) ~ 6e-16 m/s instead of 0.
    speed = 10.0
    prof = {"profile_alt_m": [0.0, 1e5], "profile_speed_m_s": [speed] * 2,
            "profile_from_deg": [270.0] * 2}  # fmt: skip
    runs = []
    for wind in (prof, {"east_m_s": speed}):
        c = _case("rigid_body", wind)
        runs.append(simulate(c.model, c.x0, c.environment, c.options))
    a, b = runs
    assert np.max(np.abs(a.r_I - b.r_I)) < 1e-6
    v_east = a.v_ned[-1, 1] - a.v_ned[0, 1]
    assert 0.0 < v_east < speed * (1.0 + 1e-3), v_east
    assert math.isfinite(a.alt_m[-1])
