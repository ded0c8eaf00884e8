"""A weak first stage recovered by the upper-stage guidance, and the steering handed over
without a step at a change of phase (gnc.fsw_guidance.GuidanceTick._continued)."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from hylaunch.gnc.flight_software import GncParams
from hylaunch.gnc.fsw_guidance import GuidanceTick, Steering

ROOT = Path(__file__).resolve().parents[1]


def _rot_z(theta: float) -> tuple[float, float, float]:
    return (math.cos(theta), math.sin(theta), 0.0)


class _Tick(GuidanceTick):
    """The hand-over state of the flight software alone (GuidanceTick's attributes)."""

    def __init__(self):
        self.p = GncParams()
        self.spec = SimpleNamespace(slow=False)
        self.steer = self.steer_prev = None
        self.t_steer = -1e30


def _uniform_turn_across_a_phase_change(w0: float, t_change: float):
    """A command turning about z at the constant rate w0 [rad/s], published at 10 Hz by a
    law without a rate (the chord since the last tick, as stage 1's gravity turn) and,
    from ``t_change`` [s], by a new phase's law with that rate (the stage-1 coast),
    read at 50 Hz -> (read times [s], angles [rad], rates [rad/s])."""
    g = _Tick()
    tg, ta = 0.1, 0.02
    ts, angles, rates = [], [], []
    last = None
    for k in range(16):
        t = k * tg
        d = _rot_z(w0 * t)
        if t >= t_change - 1e-12:
            if g.spec is not None and not getattr(g.spec, "coast", False):
                g.spec = SimpleNamespace(slow=False, coast=True)  # a new phase
            w, chord = (0.0, 0.0, w0), False
        elif last is not None:
            c = np.cross(last, d) / tg
            w, chord = (float(c[0]), float(c[1]), float(c[2])), True
        else:
            w, chord = (0.0, 0.0, 0.0), False
        last = d
        g._publish(t, Steering(t, d, (0.0, 0.0, -1.0), w), chord)
        for j in range(5):
            tt = t + j * ta
            dd, _, ww = g.steering_at(tt)
            ts.append(tt)
            angles.append(math.atan2(dd[1], dd[0]))
            rates.append(ww[2])
    return np.array(ts), np.array(angles), np.array(rates)


def test_phase_change_hands_over_a_uniform_turn_without_a_step_invariant():
    """Invariant: a command turning at a constant 1.1 deg/s (stage 1's gravity turn at its
    burnout) keeps its direction one guidance period and the 20 ms computation delay late
    across the change of phase to the coast, to 1e-6 rad (the Hermite chord of a uniform
    rotation), and its rate within 1e-3 relative. Handed over as it is, the new phase's
    direction stepped forward by that period's turn (w T, 1.9 mrad) and the next tick's
    turn stalled for it: 6 (turn - w T) / T^2 of angular acceleration, about 50 deg/s^2,
    where the Table-1 stack coasting on its RCS has 0.3 deg/s^2 (183 N m over 32,700 kg
    m^2)."""
    w0 = math.radians(1.1)
    t_change = 0.8
    ts, angles, rates = _uniform_turn_across_a_phase_change(w0, t_change)
    late = ts > 0.35  # after the first turns (the first tick has no rate to hand over)
    lag = 0.1 + GncParams().guidance_delay_s
    want = w0 * (ts[late] - lag)
    assert np.max(np.abs(angles[late] - want)) < 1e-6
    assert np.max(np.abs(rates[late] / w0 - 1.0)) < 1e-3
    # the angular acceleration read between 50 Hz samples [rad/s^2]: none to speak of
    acc = np.abs(np.diff(rates[late])) / 0.02
    assert acc.max() < 0.01 * w0 / 0.02


def test_new_phase_after_a_peg_solution_or_a_slow_coast_is_handed_over_as_it_is():
    """Regression: a new phase after a PEG solution (continuous in time, its own rate),
    or a slow vacuum coast (its guidance ticks at the coast rate), is not interpolated."""
    g = _Tick()
    g._publish(0.0, Steering(0.0, _rot_z(0.0), (0.0, 0.0, -1.0), (0.0, 0.0, 0.01)), False)
    g.spec = SimpleNamespace(slow=True)
    new = Steering(0.1, _rot_z(0.001), (0.0, 0.0, -1.0), (0.0, 0.0, 0.01))
    g._publish(0.1, new, False)
    assert g.steer is new


def _dispersed_run(run: int):
    """Fly run ``run`` of the shipped Table-1 dispersion campaign (seed 2026) as the
    Monte Carlo does (its own stack, the nominal stack's knowledge) -> the batch row."""
    from hylaunch.studies.montecarlo.dispersions import load_campaign
    from hylaunch.studies.montecarlo.runner import run_batch

    c = load_campaign(ROOT / "examples/seed_launcher.toml",
                      ROOT / "examples/dispersions/seed_launcher.toml")  # fmt: skip
    row = run_batch(c, run, run + 1)
    return {k: v[0] for k, v in row.items()}


@pytest.mark.slow
def test_weak_first_stage_reaches_orbit_regression():
    """Regression (Table-1 dispersion campaign, run 12: stage-1 burn-rate coefficient
    -3.8 %, c* efficiency 0.966 against 0.97): stage 2 ignites lower and slower than
    nominal and stays above the program's blend pressure for its whole burn; on the
    open-loop program it
    burnt out flat in the dense air and stage 3 tumbled (impact). Steered by PEG from
    ignition (q alpha bounded by the load relief) it reaches the orbit within 5 km of
    perigee and apogee and 0.05 deg of inclination (the tolerance of the campaign's
    outcome)."""
    r = _dispersed_run(12)
    assert r["outcome"] == "orbit", r["outcome_detail"]
    assert r["outcome_detail"].startswith("on target"), r["outcome_detail"]
    assert abs(r["perigee_km"] - 400.0) < 5.0
    assert abs(r["apogee_km"] - 400.0) < 5.0


def test_blended_peg_command_hands_over_the_rate_of_its_blend_invariant(monkeypatch):
    """Invariant: PEG's direction d0 and the air-relative velocity va held fixed (neither
    turns), the blended command unit((1 - k) d0 + k va), k = q / q_blend, turns only
    because q falls (k' (va - d0)); the steering handed over carries that rate (the chord
    of the turn since the last tick), within 2 % of the command's own rate from the
    closed form d' = (I - d d^T) p' / |p|, where the weighted rates of d0 and va (both
    zero) would hand over none."""
    from hylaunch.gnc import fsw_guidance as fg

    d0, va = _rot_z(math.radians(30.0)), _rot_z(0.0)
    q_blend, q0, q_dot = 2000.0, 1900.0, -100.0  # [Pa], [Pa], [Pa/s]: q falling as it climbs
    monkeypatch.setattr(fg, "_peg_dir", lambda sol, t: (d0, None, (0.0, 0.0, 0.0)))
    monkeypatch.setattr(fg, "air_velocity_I", lambda y, fc: va)

    class _Peg(_Tick):
        def __init__(self):
            super().__init__()
            self.p = GncParams(q_blend_Pa=q_blend, q_alpha_limit_Pa_rad=1e12)
            self.spec = SimpleNamespace(kind="peg", burning=False, law=None, slow=False,
                                        cfg=SimpleNamespace(stage=None))  # fmt: skip
            self.peg_sol, self.omega = object(), 7.292115e-5

        def _nav_state(self, commands, x):
            return x

        def _air_data(self, t, y, phase):
            return SimpleNamespace(qbar_Pa=q0 + q_dot * t, airspeed_m_s=500.0)

        def _peg_tick(self, t, y):
            pass

    def command(t):  # the blended direction and its rate, closed form
        k = (q0 + q_dot * t) / q_blend
        p = (1.0 - k) * np.array(d0) + k * np.array(va)
        dp = (q_dot / q_blend) * (np.array(va) - np.array(d0))
        n = np.linalg.norm(p)
        d = p / n
        return d, np.cross(d, (dp - d * (d @ dp)) / n)

    g = _Peg()
    x = np.array([6.4e6, 0.0, 0.0, 0.0, 7.0e3, 1.0])
    for k in range(8):
        g._guidance(0.1 * k, x, {"phase": "flight"})
    t = 0.7 + 0.05  # between the last two ticks' hand-overs, one period late
    _, _, w = g.steering_at(t)
    _, w_true = command(t - 0.1 - g.p.guidance_delay_s)
    assert np.linalg.norm(w_true) > 1e-3  # about 0.8 deg/s
    assert np.linalg.norm(np.array(w) - w_true) < 0.02 * np.linalg.norm(w_true)
