"""The compiled stretches between guidance ticks (hylaunch.gnc.fsw_tickloop and
hylaunch.gnc._tick_loop_kernels) against the Python ticks of the flight software.

Kind of check: regression against the Python reference, bit for bit. The compiled stretch
is the Python loop's iteration and the autopilot's tick with the same operations in the
same order, so every float must be the same: the trajectory samples, the flight
software's log rows, its held actuator commands and its state at the end; no tolerance.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

import hylaunch.gnc.fsw_tickloop as tl
from hylaunch.cases.launcher import load_launcher
from hylaunch.dynamics.simulate import simulate as real_simulate
from hylaunch.gnc import _tick_loop_kernels as tk
from hylaunch.gnc.fsw_guidance import Steering, _peg_dir, hermite_turn
from hylaunch.mission import fly_mission
from hylaunch.mission import phases as mission_phases

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "seed_launcher.toml"


class _Stop(Exception):
    pass


def _bits(a) -> bytes:
    return np.asarray(a, dtype=float).tobytes()


def _first_phase(monkeypatch, enabled: bool, t_end_s: float) -> dict:
    """The seed launcher's first phase (stage 1 on its rail and program, flight software
    in the loop) flown to ``t_end_s``, with the compiled stretches on or off."""
    case = load_launcher(EXAMPLE)
    real = real_simulate
    out: dict = {}
    calls = {"n": 0}
    run_ticks = tk.run_ticks

    def counted(*a):
        calls["n"] += 1
        return run_ticks(*a)

    def capped(model, x, env, opts, events=(), components=(), rail=None):
        opts = dataclasses.replace(opts, t_end_s=min(opts.t_end_s, t_end_s))
        traj = real(model, x, env, opts, events=events, components=components, rail=rail)
        fsw = components[-1].compiled_ticks.args[0]
        out.update(traj=traj, fsw=fsw)
        raise _Stop

    monkeypatch.setattr(mission_phases, "simulate", capped)
    monkeypatch.setattr(tk, "run_ticks", counted)
    monkeypatch.setattr(tl, "ENABLED", enabled)
    with pytest.raises(_Stop):
        fly_mission(case.stack, case.environment, case.plan)
    out["kernel_calls"] = calls["n"]
    return out


def test_short_closed_loop_flight_same_bits_both_ways(monkeypatch):
    """12 s of the seed launcher's stage-1 flight (rail, lift-off, program, vanes in the
    jet), compiled stretches vs Python ticks: identical samples, log and commands."""
    a = _first_phase(monkeypatch, True, 12.0)
    b = _first_phase(monkeypatch, False, 12.0)
    assert a["kernel_calls"] > 50 and b["kernel_calls"] == 0  # both paths were flown
    ta, tb = a["traj"], b["traj"]
    assert len(ta.t_s) == len(tb.t_s) > 500
    assert _bits(ta.t_s) == _bits(tb.t_s)
    for name in ("r_I", "v_I", "q_BI", "omega_B", "mass_kg", "thrust_N", "moment_B"):
        assert _bits(getattr(ta, name)) == _bits(getattr(tb, name)), name
    fa, fb = a["fsw"], b["fsw"]
    assert len(fa.log) == len(fb.log) > 500
    assert _bits(fa.log) == _bits(fb.log)
    assert fa.log_mode == fb.log_mode
    assert repr(fa.act_cmds) == repr(fb.act_cmds) and fa.act_t == fb.act_t
    for name in ("integral", "_sat", "_d_used", "servo", "t_servo", "delta_cmd", "rcs_carry",
                 "rcs_cmd", "ullage_cmd", "rcs_used_kg", "t_rcs", "rcs_flow_kg_s"):  # fmt: skip
        assert repr(getattr(fa, name)) == repr(getattr(fb, name)), name


def test_steering_twin_same_bits():
    """The kernel's held steering (hermite turn, constant-rate turn, PEG linear tangent)
    against Steering.at, bit for bit, on random steerings and times."""
    rng = np.random.default_rng(7)

    def unit(v):
        v = np.asarray(v, dtype=float)
        return tuple((v / math.sqrt(float(v @ v))).tolist())

    class Sol:  # the fields Steering.at reads from a PEG solution
        def __init__(self, t_ref, lam, lamdot):
            self.t_ref_s, self.lam, self.lamdot = t_ref, lam, lamdot

    out = np.empty(9)
    for k in range(300):
        d, s, d1 = (unit(rng.normal(size=3)) for _ in range(3))
        w, w1 = (tuple((rng.normal(size=3) * 0.02).tolist()) for _ in range(2))
        t0 = float(rng.uniform(0.0, 500.0))
        kind = k % 3
        if kind == 0:
            st = Steering(t0, d, s, w, seg=(t0 + 0.1, d1, w1))
        elif kind == 1:
            st = Steering(t0, d, s, w)
        else:
            st = Steering(t0, d, s, w, peg=Sol(t0, d, tuple((rng.normal(size=3) * 1e-3).tolist())))
        for t in (t0, t0 + 0.02, t0 + 0.0999, t0 + 0.1, t0 + 0.37):
            ref = st.at(t)
            tk.steering_at(tl._steering_array(st), t, out)
            got = out.tolist()
            assert [got[0:3], got[3:6], got[6:9]] == [list(v) for v in ref], (kind, t)
    # the twins are those of the Python functions they stand for
    r = tk.hermite_turn(*d, *w, *d1, *w1, 0.1, 0.03)
    assert list(r) == [
        *hermite_turn(d, w, d1, w1, 0.1, 0.03)[0],
        *hermite_turn(d, w, d1, w1, 0.1, 0.03)[1],
    ]
    sol = Sol(1.0, d, (1e-3, -2e-3, 5e-4))
    pd, _, pw = _peg_dir(sol, 3.5)
    assert list(tk.peg_direction(*d, 1e-3, -2e-3, 5e-4, 2.5)) == [*pd, *pw]


@pytest.mark.slow
def test_table1_flight_same_outputs_both_ways(monkeypatch):
    """The shipped Table-1 flight (examples/seed_launcher.toml) to orbit, compiled
    stretches vs Python ticks: the same phases, events, samples and flight-software log,
    bit for bit."""
    case = load_launcher(EXAMPLE)
    flights = []
    for enabled in (True, False):
        monkeypatch.setattr(tl, "ENABLED", enabled)
        flights.append(fly_mission(case.stack, case.environment, case.plan))
    a, b = flights
    assert [p.name for p in a.phases] == [p.name for p in b.phases]
    for pa, pb in zip(a.phases, b.phases, strict=True):
        assert _bits(pa.traj.t_s) == _bits(pb.traj.t_s), pa.name
        for name in ("r_I", "v_I", "q_BI", "omega_B", "mass_kg"):
            assert _bits(getattr(pa.traj, name)) == _bits(getattr(pb.traj, name)), name
        assert [(e.name, e.time_s) for e in pa.traj.events] == [
            (e.name, e.time_s) for e in pb.traj.events
        ]
    ha, hb = a.gnc_log, b.gnc_log
    assert ha.keys() == hb.keys()
    for k in ha:
        if k != "mode":
            assert _bits(ha[k]) == _bits(hb[k]), k
