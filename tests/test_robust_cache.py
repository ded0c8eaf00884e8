"""The verified thermo cache: every kind of damage to a cached table is detected and the
table rebuilt (invariant: the rebuilt values equal a fresh CEA build bit for bit), with a
one-line notice; an unusable cache directory falls back to memory.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cli_stderr import stderr_lines
from hylaunch.thermo import TableGrid, build_table
from hylaunch.thermo import cache as cache_mod
from hylaunch.thermo import tables as tables_mod

# a 4 x 4 grid: the smallest the interpolant takes; builds in well under a second
GRID = TableGrid([2.6, 2.8, 3.0, 3.2], np.geomspace(20e5, 80e5, 4))


@pytest.fixture()
def cache_dir(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("HYLAUNCH_CACHE", str(d))
    monkeypatch.setattr(cache_mod, "_MEMORY", {})
    return d


@pytest.fixture()
def counted(monkeypatch):
    """Counts the CEA builds of the tables module."""
    calls = []
    real = tables_mod._compute

    def compute(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(tables_mod, "_compute", compute)
    return calls


def _build():
    return build_table("solid-methane", "lox", GRID)


def _rewrite(path: Path, **changes) -> None:
    """Rewrite a cache file with some of its arrays replaced (the stored checksum kept)."""
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: np.array(z[k]) for k in z.files}
    arrays.update(changes)
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


def _expect_rebuild(capsys, counted, fresh, why: str):
    n = len(counted)
    again = _build()
    assert len(counted) == n + 1, "a damaged file must be rebuilt, not used"
    assert again.from_cache is False
    np.testing.assert_array_equal(again.values, fresh.values)
    err = stderr_lines(capsys.readouterr().err)
    assert len(err) == 1 and err[0].startswith("notice: thermo cache file")
    assert why in err[0] and "rebuilding" in err[0]
    # the rebuilt file verifies: the next build reads it
    third = _build()
    assert third.from_cache is True and len(counted) == n + 1
    np.testing.assert_array_equal(third.values, fresh.values)


def test_intact_file_is_read_and_carries_its_checksum(cache_dir, counted, capsys):
    fresh = _build()
    assert fresh.from_cache is False and len(counted) == 1
    with np.load(fresh.cache_path, allow_pickle=False) as z:
        assert str(z["checksum"]) == cache_mod.checksum(fresh.key, z["values"])
        assert '"eps_ref": 40.0' in str(z["inputs"])
    again = _build()
    assert again.from_cache is True and len(counted) == 1
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    ("damage", "why"),
    [
        ("zero", "empty file"),
        ("truncated", "unreadable"),
        ("garbled", "unreadable"),
    ],
)
def test_damaged_bytes_are_rebuilt(cache_dir, counted, capsys, damage, why):
    fresh = _build()
    p = Path(fresh.cache_path)
    data = p.read_bytes()
    if damage == "zero":
        p.write_bytes(b"")
    elif damage == "truncated":
        p.write_bytes(data[: len(data) // 2])
    else:
        rng = np.random.default_rng(7)
        p.write_bytes(data[:64] + rng.integers(0, 256, len(data) - 64, dtype=np.uint8).tobytes())
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, why)


def test_scaled_table_detected_by_the_checksum_of_contents(cache_dir, counted, capsys):
    # every value x 1.1: a well-formed file of the right shape and inputs; only a checksum
    # of the contents tells it apart
    fresh = _build()
    with np.load(fresh.cache_path) as z:
        values = np.array(z["values"])
    _rewrite(Path(fresh.cache_path), values=values * 1.1)
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, "checksum mismatch")


def test_all_nan_table_rebuilt(cache_dir, counted, capsys):
    fresh = _build()
    _rewrite(Path(fresh.cache_path), values=np.full(fresh.values.shape, np.nan))
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, "checksum mismatch")


def test_all_nan_table_with_matching_checksum_still_refused(cache_dir, counted, capsys):
    fresh = _build()
    nan = np.full(fresh.values.shape, np.nan)
    forged = np.array(cache_mod.checksum(fresh.key, nan))
    _rewrite(Path(fresh.cache_path), values=nan, checksum=forged)
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, "no finite value")


def test_file_of_other_inputs_refused(cache_dir, counted, capsys):
    fresh = _build()
    _rewrite(Path(fresh.cache_path), key=np.array("0" * 64))
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, "other inputs")


def test_fifo_in_place_of_the_file_is_never_opened(cache_dir, counted, capsys):
    fresh = _build()
    p = Path(fresh.cache_path)
    p.unlink()
    os.mkfifo(p)  # np.load would block on it forever
    capsys.readouterr()
    _expect_rebuild(capsys, counted, fresh, "not a regular file")


def test_unusable_cache_directory_falls_back_to_memory(tmp_path, monkeypatch, counted, capsys):
    blocker = tmp_path / "not-a-dir"
    blocker.write_text("a file where the cache directory should be\n")
    monkeypatch.setenv("HYLAUNCH_CACHE", str(blocker / "cache"))
    monkeypatch.setattr(cache_mod, "_MEMORY", {})
    first = _build()
    assert first.cache_path is None and len(counted) == 1
    err = stderr_lines(capsys.readouterr().err)
    assert len(err) == 1 and "cannot be used" in err[0] and "in memory" in err[0]
    second = _build()  # from memory: no second CEA build, no second notice
    assert second.from_cache is True and len(counted) == 1
    np.testing.assert_array_equal(second.values, first.values)
    assert capsys.readouterr().err == ""


_BUILDER = """
import numpy as np
from hylaunch.thermo import TableGrid, build_table
grid = TableGrid([2.6, 2.8, 3.0, 3.2], np.geomspace(20e5, 80e5, 4))
t = build_table("solid-methane", "lox", grid)
print(float(t.values.sum()).hex())
"""


def test_concurrent_rebuilds_of_a_damaged_file(cache_dir):
    """Invariant: two processes that find the same damaged file both rebuild it, atomically;
    both get the fresh values and the file left behind verifies."""
    fresh = _build()
    p = Path(fresh.cache_path)
    p.write_bytes(p.read_bytes()[:100])
    env = {**os.environ, "HYLAUNCH_CACHE": str(cache_dir)}
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _BUILDER], env=env, stdout=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    outs = [pr.communicate(timeout=120)[0].strip() for pr in procs]
    assert all(pr.returncode == 0 for pr in procs)
    assert outs[0] == outs[1] == float(fresh.values.sum()).hex()
    values, why = cache_mod.verify_file(p, fresh.key)
    assert why == "" and values is not None
    np.testing.assert_array_equal(values, fresh.values)
    assert not [q for q in cache_dir.iterdir() if q.suffix == ".tmp"]
