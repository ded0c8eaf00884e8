"""Shared sections of the flight files: ``[environment]`` (planet, gravity, atmosphere,
space weather, wind), ``[initial_conditions]`` and ``[simulation]``, and their builders.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from hylaunch.dynamics.environment import Environment, make_environment
from hylaunch.dynamics.simulate import SimOptions
from hylaunch.dynamics.state import initial_state
from hylaunch.earth.atmosphere import SpaceWeather
from hylaunch.earth.constants import PLANETS, PlanetConstants
from hylaunch.earth.wind import ConstantWind, WindProfile
from hylaunch.errors import NO_VALUE, ConfigError
from hylaunch.io.config import IsoDateTime, Schema, unknown_name_error

#: the profile direction key of every flight-file kind, and what it means
WIND_FROM_KEY = "profile_from_deg"
WIND_FROM_MEANING = (
    "the meteorological direction the wind blows FROM, clockwise from north [deg] "
    "(a wind from the west is 270; the air moves towards this + 180)"
)


class WindConfig(Schema):
    """``[environment.wind]`` of every flight-file kind: a constant wind or a profile.

    Constant: ``north_m_s``, ``east_m_s``, ``down_m_s``, the NED components of the air
    velocity (where the air moves; a wind from the west has ``east_m_s > 0``, as the u, v
    components of a wind report). Profile: ``profile_alt_m`` (altitude above the ellipsoid,
    increasing), ``profile_speed_m_s`` and ``profile_from_deg``, the meteorological
    direction the wind blows FROM, clockwise from north (WMO-No. 8, ch. 5), as a wind
    report reads; linear in the north and east components between the altitudes.
    """

    north_m_s: float = 0.0
    east_m_s: float = 0.0
    down_m_s: float = 0.0
    profile_alt_m: list[float] | None = None
    profile_speed_m_s: list[float] | None = None
    profile_from_deg: list[float] | None = None

    @model_validator(mode="before")
    @classmethod
    def _old_direction_key(cls, data):
        if isinstance(data, dict) and "profile_direction_deg" in data:
            raise ConfigError(
                "environment.wind.profile_direction_deg",
                NO_VALUE,
                f"not a key; give {WIND_FROM_KEY}, {WIND_FROM_MEANING}",
            )
        return data

    @model_validator(mode="after")
    def _profile_complete(self) -> WindConfig:
        parts = (self.profile_alt_m, self.profile_speed_m_s, self.profile_from_deg)
        given = [p is not None for p in parts]
        if any(given) and not all(given):
            raise ValueError(
                f"a wind profile needs profile_alt_m, profile_speed_m_s and {WIND_FROM_KEY}"
            )
        if all(given) and (self.north_m_s or self.east_m_s or self.down_m_s):
            raise ValueError("give either north_m_s/east_m_s/down_m_s or a profile, not both")
        return self


def build_wind(w: WindConfig) -> ConstantWind | WindProfile:
    """The wind model of ``[environment.wind]``; a profile's meteorological "from"
    directions become the azimuths the air moves towards (+ 180 deg), the convention of
    :class:`hylaunch.earth.wind.WindProfile`."""
    if w.profile_alt_m is not None:
        return WindProfile(
            tuple(w.profile_alt_m),
            tuple(w.profile_speed_m_s),
            tuple((d + 180.0) % 360.0 for d in w.profile_from_deg),
        )
    return ConstantWind(w.north_m_s, w.east_m_s, w.down_m_s)


class SpaceWeatherConfig(Schema):
    """Solar and geomagnetic indices for NRLMSIS (defaults: mean activity)."""

    f107: float = Field(default=150.0, gt=0)
    f107a: float = Field(default=150.0, gt=0)
    ap: float = Field(default=4.0, ge=0)


class EnvironmentConfig(Schema):
    """Planet, gravity, atmosphere and wind. Planet fields override the named planet."""

    planet: str = "wgs84"
    equatorial_radius_m: float | None = Field(default=None, gt=0)
    inverse_flattening: float | None = Field(default=None, ge=0)
    gm_m3_s2: float | None = Field(default=None, gt=0)
    rotation_rate_rad_s: float | None = None
    rotating: bool | None = None
    j2: float | None = None
    j3: float | None = None
    j4: float | None = None
    gravity: Literal["point-mass", "j2", "j2-j4"] = "j2"
    atmosphere: Literal["us76", "us76-msis", "vacuum"] = "us76-msis"
    msis_date: IsoDateTime = "2020-03-20T12:00"
    space_weather: SpaceWeatherConfig = SpaceWeatherConfig()
    wind: WindConfig = WindConfig()


class InitialConditionsConfig(Schema):
    """Geodetic position, Earth-relative NED velocity, NED Euler attitude and body rates."""

    latitude_deg: float = Field(ge=-90, le=90)
    longitude_deg: float = Field(ge=-180, le=360)
    altitude_m: float = Field(ge=-5000)
    v_ned_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    euler_yaw_pitch_roll_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    body_rates_deg_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    body_rates_frame: Literal["inertial", "earth"] = "inertial"


class SimulationConfig(Schema):
    """Run options (see :class:`hylaunch.dynamics.SimOptions`)."""

    t_end_s: float = Field(gt=0)
    integrator: Literal["dopri54", "rk4"] = "dopri54"
    rtol: float = Field(default=1e-10, gt=0)
    atol: float = Field(default=1e-9, gt=0)
    step_s: float = Field(default=0.01, gt=0)
    max_step_s: float = Field(default=1.0, gt=0)
    output_step_s: float | None = Field(default=None, gt=0)


def build_planet(cfg: EnvironmentConfig) -> PlanetConstants:
    """Planet constants: the named planet with the overrides in ``cfg``."""
    try:
        p = PLANETS[cfg.planet]
    except KeyError:
        raise unknown_name_error("environment.planet", cfg.planet, PLANETS, "planet") from None
    changes = {}
    if cfg.equatorial_radius_m is not None:
        changes["a_m"] = cfg.equatorial_radius_m
    if cfg.inverse_flattening is not None:
        changes["f"] = 0.0 if cfg.inverse_flattening == 0 else 1.0 / cfg.inverse_flattening
    if cfg.gm_m3_s2 is not None:
        changes["gm_m3_s2"] = cfg.gm_m3_s2
    if cfg.rotation_rate_rad_s is not None:
        changes["omega_rad_s"] = cfg.rotation_rate_rad_s
    if cfg.rotating is not None:
        changes["rotating"] = cfg.rotating
    for k in ("j2", "j3", "j4"):
        if getattr(cfg, k) is not None:
            changes[k] = getattr(cfg, k)
    return replace(p, **changes) if changes else p


def build_environment(cfg: EnvironmentConfig, site_deg: tuple[float, float]) -> Environment:
    """Environment (planet, gravity, atmosphere, wind) from its config section."""
    wind = build_wind(cfg.wind)
    sw = cfg.space_weather
    return make_environment(
        build_planet(cfg),
        cfg.gravity,
        cfg.atmosphere,
        wind,
        site_deg=site_deg,
        date=cfg.msis_date,
        weather=SpaceWeather(sw.f107, sw.f107a, sw.ap),
    )


def build_initial_state(
    ic: InitialConditionsConfig, mass_kg: float, planet: PlanetConstants
) -> np.ndarray:
    """State vector from the ``[initial_conditions]`` section."""
    for key, val in (
        ("v_ned_m_s", ic.v_ned_m_s),
        ("euler_yaw_pitch_roll_deg", ic.euler_yaw_pitch_roll_deg),
        ("body_rates_deg_s", ic.body_rates_deg_s),
    ):
        if len(val) != 3:
            raise ConfigError(f"initial_conditions.{key}", val, "needs 3 components")
    return initial_state(
        math.radians(ic.latitude_deg),
        math.radians(ic.longitude_deg),
        ic.altitude_m,
        ic.v_ned_m_s,
        np.radians(ic.euler_yaw_pitch_roll_deg),
        np.radians(ic.body_rates_deg_s),
        mass_kg,
        planet,
        rates=ic.body_rates_frame,
    )


def build_options(sim: SimulationConfig) -> SimOptions:
    """:class:`SimOptions` from the ``[simulation]`` section."""
    return SimOptions(
        t_end_s=sim.t_end_s,
        integrator=sim.integrator,
        rtol=sim.rtol,
        atol=sim.atol,
        step_s=sim.step_s,
        max_step_s=sim.max_step_s,
        output_step_s=sim.output_step_s,
    )
