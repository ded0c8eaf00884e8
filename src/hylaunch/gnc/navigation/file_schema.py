"""The ``[gnc.navigation]`` table of a launcher file (validated like every input).

```toml
[gnc.navigation]
mode = "ins"                        # "true" | "ins"
imu = "hg1700"                      # or the table [gnc.navigation.imu] below
aids = ["gps"]                      # ["gps"] | ["gps_cots"] | ["magnetometer", "radio_altimeter"]
seed = 1
alignment = "pad"                   # "pad" | "transfer"
align_time_s = 600.0
heading = "survey"                  # "survey" | "gyrocompass"
heading_sigma_deg = 0.0573
filter_states = "full"              # "biases" | "scale" | "full"

[gnc.navigation.imu]                # the preset and any of its error terms
preset = "hg1700"
gyro_bias_instability_deg_h = 1.0

[gnc.navigation.gps]                # and the aids' error terms
[gnc.navigation.magnetometer]
[gnc.navigation.radio_altimeter]
```

The numeric keys, their units and valid ranges are those of
:mod:`hylaunch.gnc.navigation.sensor_keys`; a key out of range or unknown is a one-line
:class:`~hylaunch.errors.ConfigError` naming its path, as for every file key.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, create_model, model_validator

from hylaunch.gnc.navigation.sensor_keys import SECTIONS, SensorKey
from hylaunch.io.config import Schema


def _field(k: SensorKey):
    lo = {"gt": k.low} if k.low_open else {"ge": k.low}
    return (float | None, Field(None, le=k.high, description=k.doc, **lo))


class _ImuBase(Schema):
    """The IMU: a preset and any of its error terms (``imu = "hg1700"`` is the preset
    alone)."""

    preset: Literal["hg1700", "crossbow", "sbg"] = "hg1700"

    @model_validator(mode="before")
    @classmethod
    def _preset_name(cls, data: Any) -> Any:
        return {"preset": data} if isinstance(data, str) else data


def _model(name: str, section: str, base: type[Schema] = Schema):
    return create_model(name, __base__=base, **{k.name: _field(k) for k in SECTIONS[section]})


ImuFileConfig = _model("ImuFileConfig", "imu", _ImuBase)
GpsFileConfig = _model("GpsFileConfig", "gps")
MagnetometerFileConfig = _model("MagnetometerFileConfig", "magnetometer")
RadioAltimeterFileConfig = _model("RadioAltimeterFileConfig", "radio_altimeter")


def overrides_of(table) -> tuple[tuple[str, float], ...]:
    """The keys a section of the file sets, ``((key, value), ...)`` in the key table's
    order (the preset or the default for the others)."""
    section = {
        ImuFileConfig: "imu",
        GpsFileConfig: "gps",
        MagnetometerFileConfig: "magnetometer",
        RadioAltimeterFileConfig: "radio_altimeter",
    }[type(table)]
    return tuple(
        (k.name, float(getattr(table, k.name)))
        for k in SECTIONS[section]
        if getattr(table, k.name) is not None
    )


class NavigationFileConfig(Schema):
    """What the flight software navigates on (``[gnc.navigation]``,
    :mod:`hylaunch.gnc.navigation.loop`): the true state, or the INS/EKF on an IMU preset
    with its aids, and any sensor error term set by hand."""

    mode: Literal["true", "ins"] = "true"
    imu: ImuFileConfig = ImuFileConfig()  # type: ignore[valid-type]
    aids: list[Literal["gps", "gps_cots", "magnetometer", "radio_altimeter"]] = Field(
        default_factory=lambda: ["gps"], max_length=3
    )
    seed: int = Field(0, ge=0, le=2**31 - 1)
    alignment: Literal["pad", "transfer"] = "pad"
    align_time_s: float = Field(600.0, ge=30.0, le=86400.0)
    heading: Literal["survey", "gyrocompass"] = "survey"
    heading_sigma_deg: float = Field(0.0573, gt=0.0, lt=11.5)
    filter_states: Literal["biases", "scale", "full"] = "full"
    gps: GpsFileConfig = GpsFileConfig()  # type: ignore[valid-type]
    magnetometer: MagnetometerFileConfig = MagnetometerFileConfig()  # type: ignore[valid-type]
    radio_altimeter: RadioAltimeterFileConfig = RadioAltimeterFileConfig()  # type: ignore[valid-type]


__all__ = [
    "GpsFileConfig",
    "ImuFileConfig",
    "MagnetometerFileConfig",
    "NavigationFileConfig",
    "RadioAltimeterFileConfig",
    "overrides_of",
]
