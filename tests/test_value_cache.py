"""The on-disk value cache of library results (CoolProp's nitrogen density, astropy's IERS
values): a hit returns the library's exact floats, and a stale, corrupt or missing entry is
recomputed by the library, never used."""

from __future__ import annotations

import json
import math

import pytest

from hylaunch import _value_cache as vc


@pytest.fixture()
def env(tmp_path, monkeypatch):
    """A private cache base (NUMBA_CACHE_DIR) and an empty per-process memory."""
    monkeypatch.setattr(vc, "_MEMORY", {})
    return {"NUMBA_CACHE_DIR": str(tmp_path)}


def _counting(values):
    calls = []

    def compute():
        calls.append(1)
        return values

    return compute, calls


def test_hit_returns_the_stored_floats_exactly(env):
    """Invariant: a value read back from the file is the identical double (repr round trip)."""
    x = 0.1 + 0.2  # 0.30000000000000004, not representable in fewer digits
    compute, calls = _counting((x, math.pi))
    a = vc.cached_floats("t", "lib 1", (1.5, "N2"), 2, compute, env)
    vc._MEMORY.clear()  # a new process: the file alone
    b = vc.cached_floats("t", "lib 1", (1.5, "N2"), 2, compute, env)
    assert a == b == (x, math.pi) and len(calls) == 1
    assert vc.cache_file("t", env).parent.name == vc.FOLDER


def test_other_version_is_recomputed(env):
    """Stale: a file written by another library version is not used."""
    vc.cached_floats("t", "lib 1", (2.0,), 1, lambda: (1.0,), env)
    vc._MEMORY.clear()
    compute, calls = _counting((2.0,))
    assert vc.cached_floats("t", "lib 2", (2.0,), 1, compute, env) == (2.0,)
    assert len(calls) == 1
    assert json.loads(vc.cache_file("t", env).read_text())["version"] == "lib 2"


@pytest.mark.parametrize(
    "bad",
    ["{not json", json.dumps({"version": "lib 1", "entries": []}), json.dumps([1, 2])],
)
def test_corrupt_file_is_recomputed(env, bad):
    """Corrupt: a file that does not parse or has the wrong shape is rewritten."""
    path = vc.cache_file("t", env)
    path.parent.mkdir(parents=True)
    path.write_text(bad)
    compute, calls = _counting((3.0,))
    assert vc.cached_floats("t", "lib 1", (3.0,), 1, compute, env) == (3.0,)
    assert len(calls) == 1
    vc._MEMORY.clear()
    assert vc.cached_floats("t", "lib 1", (3.0,), 1, compute, env) == (3.0,)
    assert len(calls) == 1  # the rewritten file now serves it


@pytest.mark.parametrize("entry", [[], ["1.0"], [1.0, 2.0], [float("nan")], 7.0, [True]])
def test_corrupt_entry_is_recomputed(env, entry):
    """Corrupt: an entry that is not the expected number of finite floats is not used."""
    key = json.dumps([repr(4.0)])
    path = vc.cache_file("t", env)
    path.parent.mkdir(parents=True)
    raw = json.dumps({"version": "lib 1", "entries": {key: entry}})
    path.write_text(raw)
    compute, calls = _counting((4.5,))
    assert vc.cached_floats("t", "lib 1", (4.0,), 1, compute, env) == (4.5,)
    assert len(calls) == 1


def test_unwritable_folder_still_answers(env, tmp_path):
    """Invariant: a folder that cannot be written costs only the recomputation."""
    (tmp_path / vc.FOLDER).write_text("a file where the folder should be")
    compute, calls = _counting((5.0,))
    assert vc.cached_floats("t", "lib 1", (5.0,), 1, compute, env) == (5.0,)
    vc._MEMORY.clear()
    assert vc.cached_floats("t", "lib 1", (5.0,), 1, compute, env) == (5.0,)
    assert len(calls) == 2


def test_switched_off(env):
    """HYLAUNCH_VALUE_CACHE=0: the library is called every time, nothing is written."""
    env = dict(env, HYLAUNCH_VALUE_CACHE="0")
    compute, calls = _counting((6.0,))
    for _ in range(2):
        assert vc.cached_floats("t", "lib 1", (6.0,), 1, compute, env) == (6.0,)
    assert len(calls) == 2 and not vc.cache_file("t", env).exists()


def test_nitrogen_density_is_coolprop_s(monkeypatch, tmp_path):
    """Published case (CoolProp is the reference): the cached nitrogen density equals
    CoolProp's PropsSI bit for bit, computed and read back; a corrupt value in the file is
    replaced by CoolProp's."""
    from CoolProp.CoolProp import PropsSI

    from hylaunch.vehicle import actuators as act

    # a private file, os.environ untouched (numba re-reads NUMBA_CACHE_DIR from it)
    path = tmp_path / vc.FOLDER / "coolprop.json"
    monkeypatch.setattr(vc, "cache_file", lambda namespace, environ=None: path)
    monkeypatch.setattr(vc, "_MEMORY", {})
    for p_Pa in (30e6, 2e6, 2.4e6):
        ref = PropsSI("D", "P", p_Pa, "T", 293.15, "Nitrogen")
        assert act._n2_density(p_Pa, 293.15) == ref
        vc._MEMORY.clear()
        assert act._n2_density(p_Pa, 293.15) == ref
    # about 218.5 kg/m^3 at 20 MPa, 293 K (Span et al. 2000; ideal gas would give 229.8)
    assert act._n2_density(20e6, 293.15) == pytest.approx(218.54, abs=0.05)
    data = json.loads(path.read_text())
    for k in data["entries"]:
        data["entries"][k] = [1.0e300 * 1e10] if "3" in k else ["x"]  # inf and non-float
    path.write_text(json.dumps(data))
    vc._MEMORY.clear()
    assert act._n2_density(30e6, 293.15) == PropsSI("D", "P", 30e6, "T", 293.15, "Nitrogen")
    assert act._n2_density(2e6, 293.15) == PropsSI("D", "P", 2e6, "T", 293.15, "Nitrogen")
