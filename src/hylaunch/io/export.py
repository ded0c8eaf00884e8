"""Trajectory export: CSV and Parquet with unit-suffixed column names, events as JSON.

Columns (one row per sample; vectors split into components):

- ``time_s``, ``phase``
- ``r_I_{x,y,z}_m``, ``v_I_{x,y,z}_m_s`` (ECI), ``q_BI_{0,1,2,3}`` (scalar first),
  ``omega_B_{x,y,z}_rad_s`` (inertial body rates), ``mass_kg``
- ``r_E_{x,y,z}_m``, ``v_E_{x,y,z}_m_s`` (ECEF, Earth-relative velocity)
- ``lat_deg``, ``lon_deg`` (geodetic), ``alt_m`` (above the ellipsoid)
- ``v_north_m_s``, ``v_east_m_s``, ``v_down_m_s``
- ``yaw_deg``, ``pitch_deg``, ``roll_deg`` (3-2-1 from NED)
- ``airspeed_m_s``, ``mach``, ``qbar_Pa``, ``alpha_deg``, ``beta_deg``
- ``force_B_{x,y,z}_N``, ``moment_B_{x,y,z}_N_m`` (vehicle loads, no gravity),
  ``thrust_N``, ``accel_B_{x,y,z}_m_s2`` (sensed specific force)
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

_VEC = (
    ("r_I", "m"),
    ("v_I", "m_s"),
    ("omega_B", "rad_s"),
    ("r_E", "m"),
    ("v_E", "m_s"),
)
_LOADS = (("force_B", "N"), ("moment_B", "N_m"), ("accel_B", "m_s2"))


def trajectory_columns(traj, extra: dict[str, np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """The Trajectory as an ordered dict of 1-D columns with unit-suffixed names; ``extra``
    columns (one value per sample, e.g. a vehicle's static margin) are appended."""
    cols: dict[str, np.ndarray] = {"time_s": np.asarray(traj.t_s, dtype=float)}
    cols["phase"] = np.asarray(traj.phase).astype(str)
    for name, unit in _VEC[:3]:
        arr = np.asarray(getattr(traj, name))
        for i, ax in enumerate("xyz"):
            cols[f"{name}_{ax}_{unit}"] = arr[:, i]
    q = np.asarray(traj.q_BI)
    for i in range(4):
        cols[f"q_BI_{i}"] = q[:, i]
    cols["mass_kg"] = np.asarray(traj.mass_kg)
    for name, unit in _VEC[3:]:
        arr = np.asarray(getattr(traj, name))
        for i, ax in enumerate("xyz"):
            cols[f"{name}_{ax}_{unit}"] = arr[:, i]
    cols["lat_deg"] = np.degrees(traj.lat_rad)
    cols["lon_deg"] = np.degrees(traj.lon_rad)
    cols["alt_m"] = np.asarray(traj.alt_m)
    ned = np.asarray(traj.v_ned)
    for i, ax in enumerate(("north", "east", "down")):
        cols[f"v_{ax}_m_s"] = ned[:, i]
    eul = np.degrees(traj.euler_rad)
    for i, ax in enumerate(("yaw", "pitch", "roll")):
        cols[f"{ax}_deg"] = eul[:, i]
    cols["airspeed_m_s"] = np.asarray(traj.airspeed_m_s)
    cols["mach"] = np.asarray(traj.mach)
    cols["qbar_Pa"] = np.asarray(traj.qbar_Pa)
    cols["alpha_deg"] = np.degrees(traj.alpha_rad)
    cols["beta_deg"] = np.degrees(traj.beta_rad)
    for name, unit in _LOADS:
        arr = np.asarray(getattr(traj, name))
        for i, ax in enumerate("xyz"):
            cols[f"{name}_{ax}_{unit}"] = arr[:, i]
        if name == "moment_B":
            cols["thrust_N"] = np.asarray(traj.thrust_N)
    for name, values in (extra or {}).items():
        cols[name] = np.asarray(values, dtype=float)
    return cols


def trajectory_dataframe(traj, extra: dict[str, np.ndarray] | None = None):
    """The Trajectory as a :class:`pandas.DataFrame`: the columns of
    :func:`trajectory_columns` (unit-suffixed names, ``extra`` appended), one row per
    sample; the events in ``df.attrs["events"]`` (``[{"name", "time_s"}]``)."""
    import pandas as pd

    df = pd.DataFrame(trajectory_columns(traj, extra))
    df.attrs["events"] = events_list(traj)
    return df


def write_csv(traj, path: str | Path, extra: dict[str, np.ndarray] | None = None) -> Path:
    """Write the trajectory (and ``extra`` columns) as CSV (header row of column names, full
    float precision)."""
    p = Path(path)
    cols = trajectory_columns(traj, extra)
    names = list(cols)
    # each column formatted once, as Python floats (``tolist`` gives the same doubles as
    # ``float`` of each element, so the same ``repr``); the phase column as it is
    text = [
        [str(v) for v in cols[c].tolist()]
        if c == "phase"
        else list(map(repr, np.asarray(cols[c], dtype=float).tolist()))
        for c in names
    ]
    with p.open("w", newline="") as fh:
        fh.write(",".join(names) + "\n")
        if text and text[0]:
            fh.write("\n".join(map(",".join, zip(*text, strict=True))) + "\n")
    return p


def _arrow_array(values: np.ndarray):
    """A pyarrow array of a float64 or text column, built from its buffers (``pa.array``
    imports pandas on its first call, some 0.4 s of CPU); other dtypes by ``pa.array``."""
    import pyarrow as pa

    if values.dtype == np.float64 and values.ndim == 1:
        data = np.ascontiguousarray(values)
        return pa.Array.from_buffers(pa.float64(), len(data), [None, pa.py_buffer(data)])
    if values.dtype.kind == "U" and values.ndim == 1:
        encoded = [str(v).encode("utf-8") for v in values.tolist()]
        offsets = np.zeros(len(encoded) + 1, dtype=np.int32)
        np.cumsum([len(e) for e in encoded], out=offsets[1:])
        bufs = [None, pa.py_buffer(offsets), pa.py_buffer(b"".join(encoded))]
        return pa.Array.from_buffers(pa.string(), len(encoded), bufs)
    return pa.array(values)


def write_parquet(
    traj,
    path: str | Path,
    metadata: dict[str, Any] | None = None,
    extra: dict[str, np.ndarray] | None = None,
) -> Path:
    """Write the trajectory (and ``extra`` columns) as Parquet (pyarrow); events and
    ``metadata`` as file metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    p = Path(path)
    cols = trajectory_columns(traj, extra)
    table = pa.Table.from_arrays([_arrow_array(v) for v in cols.values()], names=list(cols))
    meta = {"events": json.dumps(events_list(traj))}
    if metadata:
        meta["hylaunch"] = json.dumps(metadata)
    table = table.replace_schema_metadata({**(table.schema.metadata or {}), **meta})
    pq.write_table(table, p)
    return p


def events_list(traj) -> list[dict[str, Any]]:
    """Events as ``[{"name", "time_s"}]`` in time order."""
    return [{"name": e.name, "time_s": float(e.time_s)} for e in traj.events]


def write_json(obj: dict[str, Any], path: str | Path) -> Path:
    """Write a JSON object (e.g. the flight summary) with 2-space indentation."""
    p = Path(path)
    p.write_text(json.dumps(obj, indent=2) + "\n")
    return p
