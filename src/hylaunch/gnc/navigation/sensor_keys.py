"""The numeric sensor keys of ``[gnc.navigation]``: every error term of the IMU, the GPS
receiver, the magnetometer and the radio altimeter, in the units their datasheets use, on
top of the IMU preset and the aids' defaults.

```toml
[gnc.navigation]
mode = "ins"
aids = ["gps"]

[gnc.navigation.imu]               # or imu = "hg1700": the preset alone
preset = "hg1700"                  # hg1700 | crossbow | sbg
gyro_bias_instability_deg_h = 1.0  # any key of IMU_KEYS; absent: the preset's value
accel_bias_turn_on_mg = 0.5

[gnc.navigation.gps]               # GPS_KEYS; absent: the receiver's defaults
sigma_horizontal_m = 1.5

[gnc.navigation.magnetometer]      # MAGNETOMETER_KEYS
[gnc.navigation.radio_altimeter]   # RADIO_ALTIMETER_KEYS
```

Each key names its unit; the SI value is the file value times the key's factor. The
tables below are the single definition of the keys: the file schema (:mod:`.file_schema`),
the validation of :class:`~hylaunch.gnc.navigation.loop.NavigationConfig`, the specs the
flight loop builds (:func:`imu_spec`, :func:`gps_spec`, :func:`magnetometer_spec`,
:func:`radio_altimeter_spec`) and the effective parameters of the summary
(:func:`effective_parameters`) all read them. A key left out keeps the preset's (or the
default's) SI value exactly, so a file with no overrides flies the preset bit for bit.
The 1-sigma conventions are those of :mod:`.sensors` and :mod:`.aids` (IEEE Std 952-1997
for the random-walk and bias-instability terms).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from hylaunch.errors import InputError
from hylaunch.gnc.navigation.imu_presets import (
    DEG,
    DEG_H,
    DEG_SQRT_H,
    G0,
    MRAD,
    MS_SQRT_H,
    PPM,
)


@dataclass(frozen=True)
class SensorKey:
    """One numeric sensor key.

    Parameters
    ----------
    name : the key in the file (its unit in the name)
    field : attribute of the SI spec it sets (``"gyro.bias_turn_on"``: of a triad)
    factor : SI value = file value x factor
    low, high : valid range of the file value
    low_open : True when ``low`` itself is refused (a strictly positive quantity)
    doc : what it is
    """

    name: str
    field: str
    factor: float
    low: float
    high: float
    low_open: bool = False
    doc: str = ""

    def check(self, section: str, value: Any) -> float:
        """The value as a float, or an :class:`InputError` naming the key, the value and
        the valid range."""
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        v = float(value) if ok else math.nan
        lo_ok = v > self.low if self.low_open else v >= self.low
        if not (ok and math.isfinite(v) and lo_ok and v <= self.high):
            raise InputError(
                f"gnc.navigation.{section}.{self.name} = {value!r}: must be in {self.range_text()}"
            )
        return v

    def range_text(self) -> str:
        """``"[0, 100]"`` or ``"(0, 100]"``."""
        return f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}]"


def _triad_keys(prefix: str, bias_unit: str, bias_factor: float, rw: str, rw_factor: float,
                quantum: str, quantum_factor: float, rng: str, rng_factor: float,
                rng_high: float, bias_high: float, what: str) -> tuple[SensorKey, ...]:  # fmt: skip
    t = "gyro" if prefix == "gyro" else "accel"
    return (
        SensorKey(f"{prefix}_bias_turn_on_{bias_unit}", f"{t}.bias_turn_on", bias_factor, 0.0,
                  bias_high, doc=f"{what} turn-on to turn-on bias, 1-sigma per axis"),
        SensorKey(f"{prefix}_bias_instability_{bias_unit}", f"{t}.bias_instability",
                  bias_factor, 0.0, bias_high,
                  doc=f"{what} in-run bias (first-order Gauss-Markov), steady-state 1-sigma"),
        SensorKey(f"{prefix}_bias_tau_s", f"{t}.bias_tau_s", 1.0, 0.0, 1.0e7, low_open=True,
                  doc=f"{what} in-run bias correlation time"),
        SensorKey(f"{prefix}_{rw}", f"{t}.random_walk", rw_factor, 0.0, 100.0,
                  doc=f"{what} random walk (white noise of the increments)"),
        SensorKey(f"{prefix}_scale_factor_ppm", f"{t}.scale_factor", PPM, 0.0, 1.0e5,
                  doc=f"{what} scale-factor error, 1-sigma per axis"),
        SensorKey(f"{prefix}_scale_nonlinearity_ppm", f"{t}.scale_nonlinearity", PPM, 0.0,
                  1.0e5, doc=f"{what} scale-factor non-linearity, fraction of full scale"),
        SensorKey(f"{prefix}_misalignment_mrad", f"{t}.misalignment_rad", MRAD, 0.0, 100.0,
                  doc=f"{what} triad misalignment, 1-sigma per axis"),
        SensorKey(f"{prefix}_nonorthogonality_mrad", f"{t}.nonorthogonality_rad", MRAD, 0.0,
                  100.0, doc=f"{what} axis non-orthogonality, 1-sigma per pair"),
        SensorKey(f"{prefix}_quantum_{quantum}", f"{t}.quantum", quantum_factor, 0.0, 1.0e4,
                  doc=f"{what} increment LSB (0: none)"),
        SensorKey(f"{prefix}_range_{rng}", f"{t}.range", rng_factor, 0.0, rng_high,
                  low_open=True, doc=f"{what} measurement range per axis"),
    )  # fmt: skip


#: ``[gnc.navigation.imu]``: the IMU's error terms (:class:`~.sensors.ImuSpec`)
IMU_KEYS: tuple[SensorKey, ...] = (
    *_triad_keys("gyro", "deg_h", DEG_H, "arw_deg_sqrt_h", DEG_SQRT_H, "urad", 1e-6,
                 "deg_s", DEG, 1.0e5, 3.6e5, "gyro"),
    SensorKey("gyro_g_sensitivity_deg_h_g", "g_sensitivity", DEG_H / G0, 0.0, 1.0e4,
              doc="gyro g-sensitivity, 1-sigma of each element of the 3x3 matrix"),
    *_triad_keys("accel", "mg", 1e-3 * G0, "vrw_m_s_sqrt_h", MS_SQRT_H, "mm_s", 1e-3,
                 "g", G0, 1.0e4, 1.0e4, "accelerometer"),
    SensorKey("latency_s", "latency_s", 1.0, 0.0, 0.1,
              doc="delay from the time of validity to the output"),
)  # fmt: skip

#: ``[gnc.navigation.gps]``: the receiver (:class:`~.aids.GpsSpec`); the filter takes the
#: fix covariance from the receiver, so it follows these
GPS_KEYS: tuple[SensorKey, ...] = (
    SensorKey("rate_hz", "rate_hz", 1.0, 0.0, 100.0, low_open=True, doc="fix rate"),
    SensorKey("latency_s", "latency_s", 1.0, 0.0, 1.0, doc="delay of the fix"),
    SensorKey("sigma_horizontal_m", "sigma_h_m", 1.0, 0.0, 1.0e4, low_open=True,
              doc="horizontal position noise, 1-sigma per axis"),
    SensorKey("sigma_vertical_m", "sigma_v_m", 1.0, 0.0, 1.0e4, low_open=True,
              doc="vertical position noise, 1-sigma"),
    SensorKey("sigma_velocity_m_s", "sigma_vel_m_s", 1.0, 0.0, 100.0, low_open=True,
              doc="velocity noise, 1-sigma per axis"),
)  # fmt: skip

#: ``[gnc.navigation.magnetometer]`` (:class:`~.aids.MagnetometerSpec`)
MAGNETOMETER_KEYS: tuple[SensorKey, ...] = (
    SensorKey("rate_hz", "rate_hz", 1.0, 0.0, 1000.0, low_open=True, doc="sample rate"),
    SensorKey("noise_nT", "noise_T", 1e-9, 0.0, 1.0e5, doc="white noise, 1-sigma per axis"),
    SensorKey("bias_nT", "bias_T", 1e-9, 0.0, 1.0e5, doc="sensor offset per axis, 1-sigma"),
    SensorKey("hard_iron_nT", "hard_iron_T", 1e-9, 0.0, 1.0e5,
              doc="vehicle hard-iron field per body axis, 1-sigma"),
    SensorKey("soft_iron_percent", "soft_iron", 1e-2, 0.0, 20.0,
              doc="elements of the symmetric soft-iron matrix, 1-sigma"),
)  # fmt: skip

#: ``[gnc.navigation.radio_altimeter]`` (:class:`~.aids.RadioAltimeterSpec`); the filter
#: takes each sample's sigma from the sensor
RADIO_ALTIMETER_KEYS: tuple[SensorKey, ...] = (
    SensorKey("rate_hz", "rate_hz", 1.0, 0.0, 1000.0, low_open=True, doc="sample rate"),
    SensorKey("max_range_m", "max_range_m", 1.0, 0.0, 1.0e5, low_open=True,
              doc="largest height with a return"),
    SensorKey("sigma_m", "sigma_m", 1.0, 0.0, 1000.0, low_open=True, doc="noise floor"),
    SensorKey("sigma_percent", "sigma_frac", 1e-2, 0.0, 50.0,
              doc="noise proportional to the height"),
    SensorKey("beam_half_angle_deg", "beam_half_angle_deg", 1.0, 0.0, 89.0, low_open=True,
              doc="half-angle of the beam"),
)  # fmt: skip

#: the sections and their keys
SECTIONS: dict[str, tuple[SensorKey, ...]] = {
    "imu": IMU_KEYS,
    "gps": GPS_KEYS,
    "magnetometer": MAGNETOMETER_KEYS,
    "radio_altimeter": RADIO_ALTIMETER_KEYS,
}

Overrides = tuple[tuple[str, float], ...]


def check_overrides(section: str, values: Mapping[str, Any] | Iterable[tuple[str, Any]]):
    """``values`` (file units) checked against the section's keys -> ``((key, value), ...)``
    in key-table order; an unknown key or a value out of range is an :class:`InputError`
    naming ``gnc.navigation.<section>.<key>``."""
    keys = {k.name: k for k in SECTIONS[section]}
    items = dict(values.items() if isinstance(values, Mapping) else values)
    for name in items:
        if name not in keys:
            import difflib

            close = difflib.get_close_matches(name, list(keys), n=1, cutoff=0.5)
            hint = f"; did you mean {close[0]}?" if close else ""
            raise InputError(f"gnc.navigation.{section}.{name}: unknown key{hint}")
    return tuple((k.name, keys[k.name].check(section, items[k.name]))
                 for k in SECTIONS[section] if k.name in items)  # fmt: skip


def _get(spec, path: str):
    obj = spec
    for p in path.split("."):
        obj = getattr(obj, p)
    return obj


def _apply(spec, section: str, overrides: Overrides):
    """``spec`` (a frozen dataclass) with the overridden fields set to value x factor."""
    keys = {k.name: k for k in SECTIONS[section]}
    top: dict[str, Any] = {}
    sub: dict[str, dict[str, float]] = {}
    for name, value in check_overrides(section, overrides):
        k = keys[name]
        si = value * k.factor
        if "." in k.field:
            triad, attr = k.field.split(".")
            sub.setdefault(triad, {})[attr] = si
        else:
            top[k.field] = si
    for triad, attrs in sub.items():
        top[triad] = replace(getattr(spec, triad), **attrs)
    return replace(spec, **top) if top else spec


def imu_spec(preset_spec, overrides: Overrides = ()):
    """The IMU of a preset (:class:`~.sensors.ImuSpec`) with the overrides (file units,
    :data:`IMU_KEYS`) applied; the name gets ``"+overrides"`` when any is given."""
    spec = _apply(preset_spec, "imu", overrides)
    if overrides:
        spec = replace(spec, name=f"{preset_spec.name}+overrides",
                       source=f"{preset_spec.source}; overridden: "
                       f"{', '.join(k for k, _ in overrides)}")  # fmt: skip
    return spec


def gps_spec(base, overrides: Overrides = ()):
    """A :class:`~.aids.GpsSpec` with the overrides (:data:`GPS_KEYS`) applied."""
    return _apply(base, "gps", overrides)


def magnetometer_spec(base, overrides: Overrides = ()):
    """A :class:`~.aids.MagnetometerSpec` with the overrides applied."""
    return _apply(base, "magnetometer", overrides)


def radio_altimeter_spec(base, overrides: Overrides = ()):
    """A :class:`~.aids.RadioAltimeterSpec` with the overrides applied."""
    return _apply(base, "radio_altimeter", overrides)


def parameters(section: str, spec) -> dict[str, float]:
    """The effective parameters of a built spec in the file's units, every key of the
    section (the summary's record of what flew)."""
    return {k.name: _shown(float(_get(spec, k.field)) / k.factor) for k in SECTIONS[section]}


def _shown(v: float) -> float:
    """v to 12 significant digits (the unit conversion's round-off, 1e-16 relative, is not
    a parameter: 0.1 mg, not 0.09999999999999999)."""
    return float(f"{v:.12g}")


#: the magnetic field magnitude used to size the soft-iron error in the filter's
#: magnetometer sigma: the largest surface field of the IGRF (about 66 uT near the south
#: magnetic pole; Alken et al. 2021, Earth Planets Space 73:49), an upper bound
B_MAX_T = 66e-6
#: the filter's magnetometer residual for the default sensor [T]: 300 nT of which 100 nT
#: is the default sensor noise, the rest the unmodelled field (crustal and external fields
#: the IGRF leaves out, Alken et al. 2021) and the vehicle's unmodelled iron
MAG_FILTER_SIGMA_T = 300e-9
MAG_UNMODELLED_T = math.sqrt(MAG_FILTER_SIGMA_T**2 - 100e-9**2)


def magnetometer_filter_sigma(spec, overridden: bool) -> float:
    """The filter's 1-sigma magnetometer residual per axis [T]: 300 nT for the default
    sensor; with overridden sensor errors, the unmodelled field (283 nT) and the sensor's
    noise, offset, hard iron and soft iron x :data:`B_MAX_T` in quadrature (independent
    errors add in variance)."""
    if not overridden:
        return MAG_FILTER_SIGMA_T
    return math.sqrt(
        MAG_UNMODELLED_T**2 + spec.noise_T**2 + spec.bias_T**2 + spec.hard_iron_T**2
        + (spec.soft_iron * B_MAX_T) ** 2
    )  # fmt: skip


__all__ = [
    "GPS_KEYS",
    "IMU_KEYS",
    "MAGNETOMETER_KEYS",
    "RADIO_ALTIMETER_KEYS",
    "SECTIONS",
    "SensorKey",
    "check_overrides",
    "gps_spec",
    "imu_spec",
    "magnetometer_filter_sigma",
    "magnetometer_spec",
    "parameters",
    "radio_altimeter_spec",
]
