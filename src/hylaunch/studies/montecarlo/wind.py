"""A statistical wind profile for Monte Carlo campaigns: the north and east components at
each altitude drawn with their vertical correlation, written as the flight file's wind
profile."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from pydantic import Field, model_validator

from hylaunch.errors import ConfigError
from hylaunch.io.config import Schema


class WindProfileConfig(Schema):
    """A statistical wind profile: mean and standard deviation of the north and east
    components (the direction the air moves) at each altitude, and the vertical correlation
    length of their deviations, ``rho(h1, h2) = exp(-|h1 - h2| / L)`` (an exponential
    correlation model of wind deviations; cf. NASA-HDBK-1001, ch. 2, for measured profile
    statistics)."""

    altitude_m: list[float] = Field(min_length=1)
    mean_north_m_s: list[float]
    mean_east_m_s: list[float]
    std_north_m_s: list[float]
    std_east_m_s: list[float]
    correlation_length_m: float = Field(2000.0, gt=0.0)

    @model_validator(mode="after")
    def _profile(self) -> WindProfileConfig:
        n = len(self.altitude_m)
        for key in ("mean_north_m_s", "mean_east_m_s", "std_north_m_s", "std_east_m_s"):
            v = getattr(self, key)
            if len(v) != n:
                raise ConfigError(key, v, f"needs one value per altitude ({n})", "m/s")
            if key.startswith("std") and min(v) < 0:
                raise ConfigError(key, v, "must be >= 0", "m/s")
        h = self.altitude_m
        if any(b <= a for a, b in itertools.pairwise(h)):
            raise ConfigError("altitude_m", h, "must increase", "m")
        return self


@dataclass(frozen=True)
class WindDraw:
    """A validated statistical wind profile and the Cholesky factor of its correlation."""

    altitude_m: tuple[float, ...]
    mean_north_m_s: tuple[float, ...]
    mean_east_m_s: tuple[float, ...]
    std_north_m_s: tuple[float, ...]
    std_east_m_s: tuple[float, ...]
    chol: tuple[tuple[float, ...], ...]

    @classmethod
    def of(cls, w: WindProfileConfig) -> WindDraw:
        h = np.array(w.altitude_m, dtype=float)
        corr = np.exp(-np.abs(h[:, None] - h[None, :]) / w.correlation_length_m)
        # exp(-|dh| / L) is positive definite for distinct altitudes (an Ornstein-Uhlenbeck
        # covariance); a tiny diagonal term keeps Cholesky safe for very close altitudes
        chol = np.linalg.cholesky(corr + 1e-12 * np.eye(h.size))
        return cls(tuple(w.altitude_m), tuple(w.mean_north_m_s), tuple(w.mean_east_m_s),
                   tuple(w.std_north_m_s), tuple(w.std_east_m_s),
                   tuple(tuple(float(v) for v in row) for row in chol))  # fmt: skip

    def components(self, zn: np.ndarray, ze: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """North and east components [m/s] at the altitudes for standard normals zn, ze."""
        c = np.array(self.chol)
        north = np.array(self.mean_north_m_s) + np.array(self.std_north_m_s) * (c @ zn)
        east = np.array(self.mean_east_m_s) + np.array(self.std_east_m_s) * (c @ ze)
        return north, east


def set_wind(flight: dict, altitude_m, components: np.ndarray) -> None:
    """Replace the flight file's wind (constant components or profile) by the drawn profile
    (north, east components at each altitude), written in the wind keys of every flight-file
    kind: ``profile_speed_m_s`` and ``profile_from_deg``, the meteorological direction the
    wind blows FROM (:class:`hylaunch.cases.common.WindConfig`)."""
    m = len(altitude_m)
    north, east = components[:m], components[m:]
    # the air moves towards atan2(east, north); it blows from the opposite azimuth
    from_deg = [
        (math.degrees(math.atan2(e, n)) + 180.0) % 360.0 for n, e in zip(north, east, strict=True)
    ]
    wind = flight.setdefault("environment", {}).setdefault("wind", {})
    for key in ("north_m_s", "east_m_s", "down_m_s", "profile_from_deg"):
        wind.pop(key, None)
    wind["profile_alt_m"] = [float(h) for h in altitude_m]
    wind["profile_speed_m_s"] = [math.hypot(n, e) for n, e in zip(north, east, strict=True)]
    wind["profile_from_deg"] = from_deg
