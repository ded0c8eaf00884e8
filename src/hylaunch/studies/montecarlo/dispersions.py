"""Dispersion file: distributions on the numeric keys of a flight file, seeded draws per run.

A dispersion file (TOML) lists the dispersed keys; each key is a dotted path into the parsed
flight file (``mass.dry_mass_kg``, ``stage[1].name``, ``aero.cd_mach[*][1]`` for every row of
a table), or into a file the flight file references, written ``REF:KEY`` where ``REF`` is
the flight-file key that names the file (``stage[0].motor_file:chamber.cstar_efficiency``).
A thrust-curve file (``.eng`` or ``.csv``) has two keys, ``thrust_scale`` and ``time_scale``
(nominal 1): every thrust and every time of the curve is multiplied by them. The sensor keys
of a launcher's ``[gnc.navigation]`` (``gnc.navigation.imu.gyro_bias_instability_deg_h``,
:mod:`hylaunch.gnc.navigation.sensor_keys`) can be dispersed whether or not the flight file
writes them: an absent one has the preset's (or the aid's default) value as its nominal.
With ``[navigation] seed = "per_run"`` each run's sensors also draw their own random errors
(the flight file's ``gnc.navigation.seed`` replaced by a per-run integer, column
``in.gnc.navigation.seed``).

```toml
seed = 2026                        # campaign seed (the CLI's --seed overrides it)

[[dispersion]]
key = "mass.dry_mass_kg"
distribution = "normal"            # normal | uniform | truncated_normal
std = 0.3                          # in the key's unit; mean defaults to the file's value
apply = "value"                    # value (the draw is the value) | offset | scale

[[dispersion]]
key = "aero.cd_mach[*][1]"
distribution = "truncated_normal"
apply = "scale"                    # every Cd multiplied by the draw (mean defaults to 1)
std = 0.05
low = 0.8
high = 1.2

[[correlated]]                     # a Gaussian copula of dispersions declared above
keys = ["mass.dry_mass_kg", "motor.dry_mass_kg"]
correlation = [[1.0, 0.5], [0.5, 1.0]]
```

Draws. Run ``i`` of a campaign of seed ``s`` draws from its own generator,
``PCG64(SeedSequence(s, spawn_key=(i,)))`` (the i-th child of the campaign's seed sequence),
so its inputs do not depend on the number of workers or on the order in which runs complete.
Each run draws one standard normal ``z_j`` per dispersion (file order); a correlated group
replaces its ``z`` by ``L z`` with ``L`` the Cholesky factor of its correlation matrix; each
marginal is then ``mean + std z`` (normal), ``low + (high - low) Phi(z)`` (uniform) or the
inverse CDF of the truncated normal at ``Phi(z)`` (Gaussian copula; Nelsen, *An Introduction
to Copulas*, 2006, sec. 2.9). For normal marginals the correlation is exact; for the others it
is the correlation of the underlying normals.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator
from scipy.special import ndtr, ndtri

from hylaunch.errors import NO_VALUE, ConfigError
from hylaunch.io.config import Schema, read_text, read_toml, validate
from hylaunch.io.toml_write import toml_text
from hylaunch.studies.montecarlo.files import scaled_curve_text
from hylaunch.studies.montecarlo.wind import WindDraw, WindProfileConfig, set_wind

#: virtual numeric keys of a thrust-curve file (the factors on thrust and time, nominal 1)
CURVE_KEYS = {"thrust_scale": 1.0, "time_scale": 1.0}
CURVE_SUFFIXES = (".eng", ".csv")

#: smallest probability kept inside a truncated normal's bounds (below it the bounds are a
#: mistake: the draws would all be at a bound within round-off of the inverse CDF)
MIN_TRUNCATED_MASS = 1e-9


class DispersionConfig(Schema):
    """One dispersed key and its distribution (parameters in the key's unit, or of the
    offset / factor for ``apply = "offset"`` / ``"scale"``)."""

    key: str = Field(min_length=1)
    distribution: Literal["normal", "uniform", "truncated_normal"]
    apply: Literal["value", "offset", "scale"] = "value"
    mean: float | None = None
    std: float | None = Field(default=None, gt=0.0)
    low: float | None = None
    high: float | None = None

    @model_validator(mode="after")
    def _parameters(self) -> DispersionConfig:
        d = self.distribution
        if d == "normal":
            _need(self.std, "std", "normal needs std > 0")
            _none(self.low, "low", "a normal distribution takes no low (use truncated_normal)")
            _none(self.high, "high", "a normal distribution takes no high (use truncated_normal)")
        elif d == "uniform":
            _need(self.low, "low", "uniform needs low and high")
            _need(self.high, "high", "uniform needs low and high")
            _none(self.mean, "mean", "a uniform distribution takes low and high, not mean")
            _none(self.std, "std", "a uniform distribution takes low and high, not std")
        else:
            _need(self.std, "std", "truncated_normal needs std > 0")
            _need(self.low, "low", "truncated_normal needs low and high")
            _need(self.high, "high", "truncated_normal needs low and high")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ConfigError("high", self.high, f"must be > low = {self.low:g}")
        return self


def _need(value, key: str, why: str) -> None:
    if value is None:
        raise ConfigError(key, NO_VALUE, why)


def _none(value, key: str, why: str) -> None:
    if value is not None:
        raise ConfigError(key, value, why)


class CorrelatedConfig(Schema):
    """A group of dispersions (by key) with their correlation matrix (symmetric, unit
    diagonal, positive definite)."""

    keys: list[str] = Field(min_length=2)
    correlation: list[list[float]]

    @model_validator(mode="after")
    def _matrix(self) -> CorrelatedConfig:
        n = len(self.keys)
        c = self.correlation
        if len(c) != n or any(len(row) != n for row in c):
            raise ConfigError("correlation", c, f"must be a {n} x {n} matrix (one row per key)")
        a = np.array(c, dtype=float)
        if not np.allclose(np.diag(a), 1.0, rtol=0.0, atol=1e-12):
            raise ConfigError("correlation", c, "must have a unit diagonal")
        if not np.allclose(a, a.T, rtol=0.0, atol=1e-12):
            raise ConfigError("correlation", c, "must be symmetric")
        if np.abs(a).max() > 1.0:
            raise ConfigError("correlation", c, "entries must be in [-1, 1]")
        lam = float(np.linalg.eigvalsh(a).min())
        if lam <= 1e-12:
            raise ConfigError(
                "correlation", c, f"must be positive definite (smallest eigenvalue {lam:.3g})"
            )
        return self


class OutcomeConfig(Schema):
    """Tolerances of an orbit judged on target (launcher files)."""

    perigee_tolerance_km: float = Field(20.0, gt=0.0, le=1.0e5)
    apogee_tolerance_km: float = Field(20.0, gt=0.0, le=1.0e5)
    inclination_tolerance_deg: float = Field(0.5, gt=0.0, le=180.0)


class NavigationDispersionConfig(Schema):
    """``[navigation]``: the random errors of the sensors (launcher files navigating on the
    INS, ``gnc.navigation.mode = "ins"``). ``seed = "file"``: every run's sensors draw
    from the flight file's ``gnc.navigation.seed`` (the same turn-on errors and noise, scaled
    by any dispersed sigma); ``"per_run"``: each run draws its own seed (an independent
    unit per run)."""

    seed: Literal["file", "per_run"] = "file"


class DispersionFile(Schema):
    """Top level of a dispersion file."""

    description: str = ""
    seed: int | None = Field(default=None, ge=0)
    dispersion: list[DispersionConfig] = Field(default_factory=list)
    correlated: list[CorrelatedConfig] = Field(default_factory=list)
    wind: WindProfileConfig | None = None
    outcome: OutcomeConfig = OutcomeConfig()
    navigation: NavigationDispersionConfig = NavigationDispersionConfig()


# --- key paths -------------------------------------------------------------------------------

_PART = re.compile(r"([A-Za-z0-9_\-]+)|\[(\d+|\*)\]|\.")


def parse_key(key: str) -> tuple[Any, ...]:
    """``"stage[1].mass_kg"`` -> ``("stage", 1, "mass_kg")``; ``[*]`` -> ``"*"`` at that place
    (every item); ``None`` for a malformed path."""
    parts: list[Any] = []
    pos = 0
    expect_name = True
    while pos < len(key):
        m = _PART.match(key, pos)
        if m is None:
            return None
        if m.group(1) is not None:
            if not expect_name:
                return None
            parts.append(m.group(1))
            expect_name = False
        elif m.group(2) is not None:
            if expect_name and parts:
                return None
            parts.append("*" if m.group(2) == "*" else int(m.group(2)))
            expect_name = False
        else:
            if expect_name:
                return None
            expect_name = True
        pos = m.end()
    if expect_name or not parts or not isinstance(parts[0], str):
        return None
    return tuple(parts)


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def numeric_keys(data: Any, prefix: str = "") -> list[str]:
    """Dotted paths of every numeric value in a parsed TOML document."""
    out: list[str] = []
    if isinstance(data, dict):
        for k, v in data.items():
            out += numeric_keys(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out += numeric_keys(v, f"{prefix}[{i}]")
    elif _is_number(data):
        out.append(prefix)
    return out


def _leaves(data: Any, parts: tuple) -> list[tuple[Any, Any]] | None:
    """(container, index) of every place ``parts`` names in ``data`` (``"*"``: all items);
    None when a part is not there."""
    places = [(None, None, data)]
    for p in parts:
        nxt = []
        for _, _, node in places:
            if p == "*":
                if not isinstance(node, list) or not node:
                    return None
                nxt += [(node, i, v) for i, v in enumerate(node)]
            elif isinstance(p, int):
                if not isinstance(node, list) or p >= len(node):
                    return None
                nxt.append((node, p, node[p]))
            else:
                if not isinstance(node, dict) or p not in node:
                    return None
                nxt.append((node, p, node[p]))
        places = nxt
    return [(c, i) for c, i, _ in places]


def _unknown(key: str, valid: list[str], what: str) -> str:
    """'not a numeric key of FILE' with the closest valid key."""
    close = difflib.get_close_matches(key, valid, n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]}?" if close else ""
    return f"not a numeric key of {what}{hint}"


# --- the campaign spec -----------------------------------------------------------------------


@dataclass(frozen=True)
class Dispersed:
    """One validated dispersion: where it applies and how it is drawn."""

    key: str  # as written in the dispersion file
    ref: tuple | None  # flight-file key path of the referenced file, or None
    parts: tuple  # key path inside the flight file or the referenced file
    distribution: str
    apply: str
    mean: float  # of the parent normal (normal, truncated normal) [key unit]
    std: float
    low: float
    high: float


@dataclass(frozen=True)
class Campaign:
    """Everything a worker needs to draw and build run ``i``: the parsed flight file, the
    referenced files' contents, the validated dispersions and the Cholesky factors."""

    flight_path: str  # absolute
    kind: str
    flight: dict
    refs: dict  # REF key -> {"path": absolute, "kind": "toml" | "curve", "data" | "text"}
    dispersed: tuple[Dispersed, ...]
    groups: tuple[tuple[tuple[int, ...], tuple[tuple[float, ...], ...]], ...]
    seed: int
    outcome: OutcomeConfig
    digest: str  # SHA-256 of the inputs (flight, references, dispersions, seed)
    wind: WindDraw | None = None
    nav_seed_per_run: bool = False

    @property
    def columns(self) -> tuple[str, ...]:
        """Names of the drawn-input columns (``in.KEY``; a wind profile's components at
        each altitude as ``in.wind.north_m_s[k]``, ``in.wind.east_m_s[k]``; the per-run
        navigation seed as ``in.gnc.navigation.seed``)."""
        cols = tuple(f"in.{d.key}" for d in self.dispersed)
        if self.wind is not None:
            m = len(self.wind.altitude_m)
            cols += tuple(f"in.wind.{c}_m_s[{k}]" for c in ("north", "east") for k in range(m))
        if self.nav_seed_per_run:
            cols += (f"in.{NAV_SEED_KEY}",)
        return cols


def load_campaign(flight_path: str | Path, dispersion_path: str | Path, seed: int | None = None):
    """Read and validate a flight file and its dispersion file into a :class:`Campaign`.

    Every dispersed key must name a numeric value present in the flight file (or in the file
    it references), or a sensor key of the launcher's ``[gnc.navigation]``
    (:func:`_navigation_nominal` writes its nominal into the campaign's copy); a wrong key
    is a :class:`ConfigError` naming it and the closest valid key. The flight file itself
    is validated by the caller (its kind's ``validate_*``).
    """
    from hylaunch.cases.flight_file import file_kind

    flight_path = Path(flight_path).resolve()
    src = str(dispersion_path)
    cfg = validate(DispersionFile, read_toml(dispersion_path), source=src)
    flight = read_toml(flight_path)
    kind = file_kind(flight, flight_path)
    flight_keys = numeric_keys(flight)
    if kind == "launcher":
        flight_keys += [k for k in navigation_sensor_keys() if k not in flight_keys]
    refs: dict[str, dict] = {}
    out: list[Dispersed] = []
    for k, d in enumerate(cfg.dispersion):
        where = f"dispersion[{k}].key"
        ref_key, _, inner = d.key.partition(":") if ":" in d.key else (None, "", d.key)
        ref_parts = None
        if ref_key is not None:
            ref_parts = parse_key(ref_key)
            places = _leaves(flight, ref_parts) if ref_parts else None
            if not places or len(places) != 1 or not isinstance(places[0][0][places[0][1]], str):
                strings = _string_keys(flight)
                close = difflib.get_close_matches(ref_key, strings, n=1, cutoff=0.5)
                hint = f"; did you mean {close[0]}?" if close else ""
                raise ConfigError(
                    where,
                    d.key,
                    f"{ref_key!r} is not a file key of {flight_path.name}{hint}",
                    source=src,
                )
            c, i = places[0]
            if ref_key not in refs:
                refs[ref_key] = _read_reference(flight_path, c[i], where, d.key, src)
        parts = parse_key(inner)
        if ref_key is None and kind == "launcher" and parts and parts[:2] == NAV_PREFIX:
            _navigation_nominal(flight, parts, where, d.key, src)
        if ref_key is None:
            data, valid, what = flight, flight_keys, flight_path.name
        else:
            r = refs[ref_key]
            data = r["data"] if r["kind"] == "toml" else dict(CURVE_KEYS)
            valid = numeric_keys(data)
            what = Path(r["path"]).name
        places = _leaves(data, parts) if parts else None
        if not places or not all(_is_number(c[i]) for c, i in places):
            raise ConfigError(where, d.key, _unknown(inner, valid, what), source=src)
        nominal = [float(c[i]) for c, i in places]
        out.append(_dispersed(d, k, ref_parts, parts, nominal, src))
    seen = [x.key for x in out]
    dup = next((key for key in seen if seen.count(key) > 1), None)
    if dup is not None:
        raise ConfigError("dispersion", dup, "a key may be dispersed once only", source=src)
    groups = _groups(cfg.correlated, out, src)
    wind = None
    if cfg.wind is not None:
        clash = next((x.key for x in out if x.key.startswith("environment.wind.")), None)
        if clash is not None:
            raise ConfigError(
                "wind", NO_VALUE, f"a [wind] profile replaces the file's wind: {clash} cannot "
                "be dispersed with it", source=src,
            )  # fmt: skip
        wind = WindDraw.of(cfg.wind)
    per_run = cfg.navigation.seed == "per_run"
    if per_run and (kind != "launcher" or _nav_mode(flight) != "ins"):
        raise ConfigError("navigation.seed", "per_run", "needs a launcher file navigating on "
                          "the INS (gnc.navigation.mode = 'ins')", source=src)  # fmt: skip
    if not out and wind is None and not per_run:
        raise ConfigError("dispersion", NO_VALUE, "needs at least one [[dispersion]] or a [wind]",
                          source=src)  # fmt: skip
    if seed is None:
        seed = 0 if cfg.seed is None else cfg.seed
    digest = _digest(flight, refs, cfg, seed)
    return Campaign(str(flight_path), kind, flight, refs, tuple(out), groups, int(seed),
                    cfg.outcome, digest, wind, per_run)  # fmt: skip


#: key path of the launcher's navigation table, and of its seed
NAV_PREFIX = ("gnc", "navigation")
NAV_SEED_KEY = "gnc.navigation.seed"
#: largest navigation seed (the flight file's range)
NAV_SEED_MAX = 2**31 - 1


def navigation_sensor_keys() -> list[str]:
    """Every sensor key of ``[gnc.navigation]`` as a dispersion key path."""
    from hylaunch.gnc.navigation.sensor_keys import SECTIONS

    return [f"gnc.navigation.{s}.{k.name}" for s, keys in SECTIONS.items() for k in keys]


def _nav_mode(flight: dict) -> str:
    nav = flight.get("gnc", {}).get("navigation", {})
    return nav.get("mode", "true") if isinstance(nav, dict) else "true"


def _navigation_nominal(flight: dict, parts: tuple, where: str, key: str, src: str) -> None:
    """Write the nominal of a sensor key of ``[gnc.navigation]`` into ``flight`` when the
    file leaves it out: the value the flight would fly (the preset's for the IMU, the
    receiver's default for an aid), in the key's file unit; ``imu = "name"`` becomes the
    table ``{preset = "name"}``. A sensor key of a flight that navigates on the true state
    is an error (the dispersion would change nothing)."""
    from hylaunch.gnc.navigation.loop import IMU_NAMES, NavigationConfig
    from hylaunch.gnc.navigation.sensor_keys import SECTIONS, parameters

    if len(parts) != 4 or parts[2] not in SECTIONS or not isinstance(parts[3], str):
        return  # not a sensor key: the usual lookup reports it
    section, name = parts[2], parts[3]
    if name not in {k.name for k in SECTIONS[section]}:
        return
    if _nav_mode(flight) != "ins":
        raise ConfigError(where, key, "the flight file navigates on the true state: a sensor "
                          "key needs gnc.navigation.mode = 'ins'", source=src)  # fmt: skip
    nav = flight["gnc"]["navigation"]
    table = nav.get(section)
    if section == "imu" and not isinstance(table, dict):
        table = {"preset": "hg1700" if table is None else table}
    table = {} if table is None else table
    if not isinstance(table, dict):
        return  # a malformed table: the flight's own validation reports it
    nav[section] = table
    if name in table:
        return
    preset = table.get("preset", "hg1700") if section == "imu" else "hg1700"
    if preset not in IMU_NAMES:
        return  # the flight's own validation reports the preset
    table[name] = parameters(section, NavigationConfig("ins", preset).sensor_specs()[section])[name]


def _string_keys(data: Any, prefix: str = "") -> list[str]:
    out: list[str] = []
    if isinstance(data, dict):
        for k, v in data.items():
            out += _string_keys(v, f"{prefix}.{k}" if prefix else str(k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out += _string_keys(v, f"{prefix}[{i}]")
    elif isinstance(data, str):
        out.append(prefix)
    return out


def _read_reference(flight_path: Path, name: str, where: str, key: str, src: str) -> dict:
    """Contents of a file the flight file names (relative to the flight file's folder)."""
    from hylaunch.errors import InputError

    p = Path(name)
    p = p if p.is_absolute() else flight_path.parent / p
    try:
        if p.suffix.lower() in CURVE_SUFFIXES:
            from hylaunch.io.thrustcurve import read_thrust_curve

            read_thrust_curve(p)  # validated as the flight would
            return {"path": str(p.resolve()), "kind": "curve", "text": read_text(p)}
        if p.suffix.lower() == ".toml":
            return {"path": str(p.resolve()), "kind": "toml", "data": read_toml(p)}
    except InputError as exc:
        raise ConfigError(where, key, f"its file cannot be read: {exc}", source=src) from None
    raise ConfigError(
        where, key, f"{p.name}: only TOML files and thrust curves (.eng, .csv) can be dispersed",
        source=src,
    )  # fmt: skip


def _dispersed(d: DispersionConfig, k: int, ref, parts, nominal: list[float], src: str):
    """A :class:`Dispersed` with its defaults (mean: the nominal value, 0 or 1)."""
    mean = d.mean
    if mean is None:
        if d.apply == "value":
            if len(set(nominal)) != 1:
                raise ConfigError(
                    f"dispersion[{k}].mean", NO_VALUE,
                    f"{d.key} names values that differ: give mean, or apply = 'scale' or 'offset'",
                    source=src,
                )  # fmt: skip
            mean = nominal[0]
        else:
            mean = 0.0 if d.apply == "offset" else 1.0
    lo = -math.inf if d.low is None else d.low
    hi = math.inf if d.high is None else d.high
    if d.distribution == "truncated_normal":
        a, b = (lo - mean) / d.std, (hi - mean) / d.std
        if float(ndtr(b) - ndtr(a)) < MIN_TRUNCATED_MASS:
            raise ConfigError(
                f"dispersion[{k}].low", d.low,
                f"[low, high] = [{d.low:g}, {d.high:g}] holds no probability of the normal "
                f"(mean {mean:g}, std {d.std:g})",
                source=src,
            )  # fmt: skip
    std = 0.0 if d.std is None else d.std
    return Dispersed(d.key, ref, parts, d.distribution, d.apply, mean, std, lo, hi)


def _groups(groups: list[CorrelatedConfig], out: list[Dispersed], src: str):
    keys = [d.key for d in out]
    used: set[str] = set()
    res = []
    for g, grp in enumerate(groups):
        idx = []
        for key in grp.keys:
            if key not in keys:
                close = difflib.get_close_matches(key, keys, n=1, cutoff=0.5)
                hint = f"; did you mean {close[0]}?" if close else ""
                raise ConfigError(
                    f"correlated[{g}].keys", key, f"not a dispersed key{hint}", source=src
                )
            if key in used:
                raise ConfigError(
                    f"correlated[{g}].keys", key, "already in another correlated group", source=src
                )
            used.add(key)
            idx.append(keys.index(key))
        chol = np.linalg.cholesky(np.array(grp.correlation, dtype=float))
        res.append((tuple(idx), tuple(tuple(float(v) for v in row) for row in chol)))
    return tuple(res)


def _digest(flight: dict, refs: dict, cfg: DispersionFile, seed: int) -> str:
    contents = {k: {q: v for q, v in r.items() if q != "path"} for k, r in refs.items()}
    blob = json.dumps(
        {"flight": flight, "refs": contents, "dispersions": cfg.model_dump(), "seed": seed},
        sort_keys=True, default=str,
    )  # fmt: skip
    return hashlib.sha256(blob.encode()).hexdigest()


# --- draws -----------------------------------------------------------------------------------


def run_generator(seed: int, run: int) -> np.random.Generator:
    """The generator of run ``run``: the ``run``-th child of the campaign's seed sequence."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(run,))))


def draw(campaign: Campaign, run: int) -> np.ndarray:
    """The drawn inputs of run ``run`` (one per dispersion, file order; see the module doc)."""
    rng = run_generator(campaign.seed, run)
    z = rng.standard_normal(len(campaign.dispersed))
    for idx, chol in campaign.groups:
        ii = list(idx)
        z[ii] = np.array(chol) @ z[ii]
    x = np.array([marginal(d, float(zj)) for d, zj in zip(campaign.dispersed, z, strict=True)])
    if campaign.wind is not None:
        m = len(campaign.wind.altitude_m)
        north, east = campaign.wind.components(rng.standard_normal(m), rng.standard_normal(m))
        x = np.concatenate([x, north, east])
    if campaign.nav_seed_per_run:  # drawn last: the other draws are those without it
        x = np.append(x, float(rng.integers(0, NAV_SEED_MAX, endpoint=True)))
    return x


def marginal(d: Dispersed, z: float) -> float:
    """The value of dispersion ``d`` at the standard normal deviate ``z``."""
    if d.distribution == "normal":
        return d.mean + d.std * z
    if d.distribution == "uniform":
        return d.low + (d.high - d.low) * float(ndtr(z))
    pa = float(ndtr((d.low - d.mean) / d.std))
    pb = float(ndtr((d.high - d.mean) / d.std))
    x = d.mean + d.std * float(ndtri(pa + (pb - pa) * float(ndtr(z))))
    return min(max(x, d.low), d.high)


# --- the dispersed files ---------------------------------------------------------------------


def _set(data: Any, parts: tuple, d: Dispersed, x: float) -> None:
    for c, i in _leaves(data, parts):
        nominal = float(c[i])
        c[i] = x if d.apply == "value" else nominal + x if d.apply == "offset" else nominal * x


def dispersed_flight(campaign: Campaign, values: np.ndarray, workdir: Path) -> dict:
    """The parsed flight file with the draws applied; a dispersed referenced file is written
    to ``workdir`` (named by its contents' hash) and the flight file points to it."""
    flight = copy.deepcopy(campaign.flight)
    ref_data: dict[str, Any] = {}
    nd = len(campaign.dispersed)
    if campaign.wind is not None:
        set_wind(flight, campaign.wind.altitude_m, values[nd:])
    if campaign.nav_seed_per_run:  # an integer below 2^31: exact in the float column
        flight["gnc"]["navigation"]["seed"] = int(values[-1])
    for d, x in zip(campaign.dispersed, values[:nd], strict=True):
        if d.ref is None:
            _set(flight, d.parts, d, float(x))
            continue
        ref_key = d.key.partition(":")[0]
        r = campaign.refs[ref_key]
        if ref_key not in ref_data:
            ref_data[ref_key] = (
                copy.deepcopy(r["data"]) if r["kind"] == "toml" else dict(CURVE_KEYS)
            )
        _set(ref_data[ref_key], d.parts, d, float(x))
    for ref_key, data in ref_data.items():
        r = campaign.refs[ref_key]
        if r["kind"] == "toml":
            text = toml_text(data)
        else:
            text = scaled_curve_text(r["text"], Path(r["path"]).suffix, **data)
        stem, suffix = Path(r["path"]).stem, Path(r["path"]).suffix
        name = f"{stem}.{hashlib.sha256(text.encode()).hexdigest()[:16]}{suffix}"
        path = workdir / name
        if not path.exists():
            tmp = path.with_name(path.name + ".tmp")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(path)
        ((c, i),) = _leaves(flight, parse_key(ref_key))
        c[i] = str(path)
    return flight
