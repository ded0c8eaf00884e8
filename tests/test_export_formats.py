"""The trajectory CSV and Parquet writers against the straightforward forms they replace
(regression: same bytes for the CSV, same table for the Parquet), and the IERS-B values of
the OEM's frame rotation read back from the value cache equal astropy's (published table)."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from hylaunch import _value_cache as vc
from hylaunch.io import export


def _traj(n: int, seed: int = 3):
    """A stand-in Trajectory: every column ``trajectory_columns`` reads, random doubles of
    all magnitudes (the repr of each must survive), phases of mixed names."""
    rng = np.random.default_rng(seed)

    def v(*shape):
        return rng.standard_normal(shape) * 10.0 ** rng.integers(-12, 12, size=shape)

    vec = {k: v(n, 3) for k in ("r_I", "v_I", "omega_B", "r_E", "v_E", "v_ned", "euler_rad")}
    vec |= {k: v(n, 3) for k in ("force_B", "moment_B", "accel_B")}
    sc = {k: v(n) for k in ("t_s", "mass_kg", "lat_rad", "lon_rad", "alt_m", "airspeed_m_s")}
    sc |= {k: v(n) for k in ("mach", "qbar_Pa", "alpha_rad", "beta_rad", "thrust_N")}
    phase = np.array(["stage1", "coast_é", "stage3"] * n)[:n]
    return SimpleNamespace(q_BI=v(n, 4), phase=phase, events=[], **vec, **sc)


def _csv_elementwise(cols) -> str:
    names = list(cols)
    lines = [",".join(names)]
    for k in range(len(cols["time_s"])):
        lines.append(
            ",".join(cols[c][k] if c == "phase" else repr(float(cols[c][k])) for c in names)
        )
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("n", [0, 1, 257])
def test_csv_same_bytes_as_elementwise_repr(tmp_path, n):
    """Regression: the column-wise CSV is the element-wise repr CSV byte for byte, extra
    columns (an integer one too) included."""
    traj = _traj(n)
    extra = {"static_margin_cal": np.arange(n), "x": np.full(n, np.nan)}
    p = export.write_csv(traj, tmp_path / "t.csv", extra)
    assert p.read_text() == _csv_elementwise(export.trajectory_columns(traj, extra))


@pytest.mark.parametrize("n", [0, 1, 257])
def test_parquet_same_table_as_pa_table(tmp_path, n):
    """Regression: the Parquet file built from the column buffers holds the table
    ``pa.table`` builds from the same columns (schema, values, metadata), and the same
    bytes as writing that table."""
    traj = _traj(n)
    extra = {"k": np.arange(n) * 0.5}
    p = export.write_parquet(traj, tmp_path / "a.parquet", {"case": "x"}, extra)
    ref = pa.table(export.trajectory_columns(traj, extra))
    meta = {"events": "[]", "hylaunch": json.dumps({"case": "x"})}
    ref = ref.replace_schema_metadata({**(ref.schema.metadata or {}), **meta})
    pq.write_table(ref, tmp_path / "b.parquet")
    got = pq.read_table(p)
    assert got.equals(pq.read_table(tmp_path / "b.parquet"), check_metadata=True)
    assert p.read_bytes() == (tmp_path / "b.parquet").read_bytes()


def test_arrow_array_other_dtypes_fall_back():
    """Invariant: a column that is neither float64 nor text goes through ``pa.array``."""
    a = export._arrow_array(np.arange(4, dtype=np.int32))
    assert a.type == pa.int32() and a.to_pylist() == [0, 1, 2, 3]
    s = export._arrow_array(np.arange(6.0)[::2])  # a strided view
    assert s.to_pylist() == [0.0, 2.0, 4.0]


@pytest.mark.filterwarnings("ignore:ERFA function")  # "dubious year" past the leap seconds
def test_iers_values_cached_equal_astropy(tmp_path, monkeypatch):
    """Published table: UT1-UTC and the pole of the frame rotation, computed and read back
    from the value cache, equal astropy's IERS-B values; the rotation is the same matrix."""
    from hylaunch.io import oem

    path = tmp_path / vc.FOLDER / "iers_b.json"
    monkeypatch.setattr(vc, "cache_file", lambda namespace, environ=None: path)
    monkeypatch.setattr(vc, "_MEMORY", {})
    for epoch in ("2020-03-20T12:00:00", "2099-01-01T00:00:00"):  # in and past the table
        u1, u2 = oem._jd_utc(oem._parse_epoch(epoch))
        ref = oem._iers_b_values(u1, u2)
        first = oem.eci_to_gcrf(epoch)
        vc._MEMORY.clear()
        again = oem.eci_to_gcrf(epoch)
        assert (first.dut1_s, first.xp_rad, first.yp_rad) == ref[1:]
        assert (again.dut1_s, again.xp_rad, again.yp_rad) == ref[1:]
        assert first.from_table == again.from_table == (ref[0] == 1.0)
        assert np.array_equal(first.C_GI, again.C_GI)
    assert oem.eci_to_gcrf("2020-03-20T12:00:00").from_table
    assert not oem.eci_to_gcrf("2099-01-01T00:00:00").from_table
    # UT1-UTC is within the +-0.9 s the IERS keeps it to by leap seconds
    assert abs(oem.eci_to_gcrf("2020-03-20T12:00:00").dut1_s) < 0.9
