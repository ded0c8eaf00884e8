"""Compiled flight-software kernels vs their Python reference (equivalence tests).

Kind of check: regression against the Python reference. The kernels of
hylaunch.gnc._fsw_kernels evaluate the same equations in the same order of operations as
the Python functions (servo_update / servo_step over one autopilot period, vane_box +
allocate, pwm_step, flight_point_from_configuration + design_gains), so the comparison is
exact: equal floats, down to the sign of zeros,
on random inputs that cover every branch (limited and unlimited servos, delay or none,
saturated and unsaturated allocation, vanes without a jet, RCS for roll only, PWM below
the minimum on-time and at saturation, gains on the pad and in flight). The whole seed
flight with the kernels against the Python flight software must end every phase in the
same state (1e-9 relative, as for the compiled plant in tests/test_launcher_fastpath.py;
measured: bit-identical).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pytest

from hylaunch.gnc import _fsw_kernels as fk
from hylaunch.gnc.allocation import allocate, vane_box
from hylaunch.gnc.flight_software import FlightSoftware, GncParams
from hylaunch.vehicle import actuators as act
from test_launcher_fastpath import assert_same_phases

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "seed_launcher.toml"


def _same(a, b) -> bool:
    """Equal floats including the sign of zero, element by element (nested tuples)."""
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, bool) or isinstance(b, bool):
        return bool(a) == bool(b)
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


class _Env:
    class planet:  # a stand-in for the planet's namespace
        omega_eff = 7.292115e-5


def test_servo_period_matches_python():
    rng = np.random.default_rng(7)
    fs = FlightSoftware(GncParams(), _Env)
    n_limited = n_free = 0
    for k in range(600):
        vanes = act.JetVaneParams(
            max_deflection_rad=math.radians(rng.uniform(5.0, 25.0)),
            max_rate_rad_s=math.radians(rng.uniform(50.0, 400.0)),
            servo_natural_frequency_rad_s=rng.uniform(20.0, 120.0),
            servo_damping=(rng.uniform(0.3, 0.95) if k % 10 else 1.2),
        )
        lim = vanes.max_deflection_rad
        scale = 0.05 if k % 2 else 1.0  # small moves (exact solution) and large (limited)
        servo = [(float(rng.uniform(-lim, lim) * scale), float(rng.normal() * scale))
                 for _ in range(4)]  # fmt: skip
        old = tuple(float(v) for v in rng.uniform(-1.5 * lim, 1.5 * lim, 4) * scale)
        new = tuple(float(v) for v in rng.uniform(-1.5 * lim, 1.5 * lim, 4) * scale)
        T = (0.02, 0.05, 1.0 / 3.0)[k % 3]
        delay = (0.0, 0.01, T)[(k // 3) % 3]
        fs.servo, fs.delta_cmd = servo, old
        fk.ENABLED = False
        try:
            ref = fs._advance_servos(vanes, new, delay, T)
        finally:
            fk.ENABLED = True
        got = fk.advance_servos(vanes, servo, old, new, delay, T)
        assert _same(got, ref), (k, got, ref)
        assert _same(fs._advance_servos(vanes, new, delay, T), ref)
        moved = any(abs(a - b[0]) > 0.0 for a, b in zip(ref[1][-1], servo, strict=True))
        if scale == 1.0 and moved:
            n_limited += 1
        else:
            n_free += 1
    assert n_limited > 100 and n_free > 100


def test_allocation_matches_python():
    rng = np.random.default_rng(11)
    n_sat = n_clip = 0
    for k in range(3000):
        lim, rate = math.radians(rng.uniform(5.0, 25.0)), math.radians(rng.uniform(20.0, 400.0))
        cur = tuple(float(v) for v in rng.uniform(-lim, lim, 4))
        has_vanes = k % 7 != 0
        kp = float(rng.uniform(100.0, 2e4)) if has_vanes and k % 11 else 0.0
        kr = float(rng.uniform(10.0, 2e3)) if has_vanes and k % 13 else 0.0
        m = tuple(float(v) for v in rng.normal(size=3) * 10.0 ** rng.uniform(-1, 4, 3))
        if k % 17 == 0:
            m = (0.0, -0.0, m[2])
        rcs_max = (0.0, 0.0, 0.0) if k % 5 == 0 else tuple(float(v) for v in rng.uniform(1, 80, 3))
        pitch_yaw = k % 3 != 0
        T = (0.02, 0.05)[k % 2]
        box = vane_box(lim, rate, cur, T) if has_vanes else [(0.0, 0.0)] * 4
        ref = allocate(m, (kp, kr), box, rcs_max, pitch_yaw)
        got = fk.allocate_in_box(m, (kp, kr), lim, rate, cur if has_vanes else None, T,
                                 rcs_max, pitch_yaw)  # fmt: skip
        for f in dataclasses.fields(ref):
            assert _same(getattr(got, f.name), getattr(ref, f.name)), (k, f.name)
        n_sat += any(ref.saturated)
        n_clip += any(ref.clipped) and not any(ref.saturated)
    assert 300 < n_sat < 2900  # both saturated and unsaturated cases were compared
    assert n_clip > 30  # and vanes clipped with the RCS making up the rest


def test_pwm_matches_python():
    rng = np.random.default_rng(3)
    n_zero = n_full = 0
    for k in range(3000):
        p = act.RcsParams(
            propellant=(act.COLD_GAS_N2, act.HYDRAZINE)[k % 2],
            thrust_N=float(rng.uniform(1.0, 40.0)),
            pitch_arm_m=float(rng.uniform(0.5, 6.0)),
            control_period_s=(0.02, 0.05, 1.0 / 3.0)[k % 3],
            valve_resolution_s=(0.0, 0.001)[(k // 3) % 2],
        )
        cmd = tuple(float(v) for v in rng.normal(size=3) * 10.0 ** rng.uniform(-2, 3, 3))
        carry = tuple(float(v) for v in rng.normal(size=3) * 0.05)
        ref = act.pwm_step(p, cmd, carry)
        got = fk.pwm_step(p, cmd, carry)
        assert _same(got, ref), (k, got, ref)
        n_zero += ref[0].count(0.0)
        n_full += sum(abs(t) == p.control_period_s for t in ref[0])
    assert n_zero > 100 and n_full > 100


@pytest.fixture(scope="module")
def seed_case():
    from hylaunch.cases.launcher import load_launcher

    return load_launcher(EXAMPLE)


def test_gain_schedule_matches_python(seed_case):
    """Flight point + pole placement over each vane-steered configuration's burn: pad (no
    speed), subsonic to hypersonic, q from zero to 30 kPa, every mass of the burn."""
    from hylaunch.gnc.autopilot import design_gains
    from hylaunch.gnc.linear import flight_point_from_configuration

    rng = np.random.default_rng(5)
    design = seed_case.plan.gnc.design
    n = 0
    for cfg in seed_case.stack.configurations:
        hw = seed_case.plan.gnc.hardware(cfg.stage)
        if hw is None or hw.vanes is None or cfg.motor is None:
            continue
        v = hw.vanes
        for k in range(300):
            tm = float(rng.uniform(0.0, cfg.burn_time_s))
            m = float(rng.uniform(cfg.final_mass_kg, cfg.initial_mass_kg))
            q = float(rng.uniform(0.0, 3e4)) if k % 5 else 0.0
            mach = float(rng.uniform(0.0, 5.0)) if k % 7 else 0.0
            speed = 300.0 * mach if k % 3 else 0.5
            p_amb = float(rng.uniform(0.0, 1.0e5))
            args = (tm, m, q, mach, speed, p_amb, v, hw.jet_gamma, hw.area_ratio)
            fp = flight_point_from_configuration(cfg, "", *args)
            ref = design_gains(fp, design, v.servo_natural_frequency_rad_s)
            got = fk.scheduled_gains(cfg, *args, design, v.servo_natural_frequency_rad_s)
            assert got is not None
            g, k_pitch, k_roll = got
            assert _same((k_pitch, k_roll), (fp.vane_moment_per_rad, fp.roll_moment_per_rad))
            for f in dataclasses.fields(ref):
                a, b = getattr(g, f.name), getattr(ref, f.name)
                assert _same(a, b) or (a != a and b != b), (k, f.name, a, b)
            n += 1
    assert n >= 600  # stages 1 and 2 at least fly on vanes


def _unit(v):
    v = np.asarray(v, dtype=float)
    return tuple(float(c) for c in v / np.linalg.norm(v))


def _random_tick(rng, fs, cfg, hw, burning):
    """A random autopilot tick of ``fs`` in configuration ``cfg``: navigation state,
    shaped steering, air data and the flight software's own state (servos, last command,
    integral, anti-windup flags, PWM carry, last direction)."""
    from types import SimpleNamespace

    q = _unit(rng.normal(size=4))
    om = rng.normal(size=3) * 10.0 ** rng.uniform(-4, -1)
    m = float(rng.uniform(cfg.final_mass_kg, cfg.initial_mass_kg))
    y = np.array([7e6, 0.0, 0.0, 0.0, 7e3, 0.0, *q, *om, m])
    from hylaunch.gnc.attitude import body_axes_I

    b = body_axes_I(*q)
    d = _unit(np.array(b[0]) + rng.normal(size=3) * 10.0 ** rng.uniform(-4, -0.5))
    s = _unit(np.array(b[1]) + rng.normal(size=3) * 0.1)
    w = tuple(float(c) for c in rng.normal(size=3) * 10.0 ** rng.uniform(-4, -1.5))
    fc = SimpleNamespace(
        qbar_Pa=float(rng.uniform(0.0, 3e4)), mach=float(rng.uniform(0, 5)),
        airspeed_m_s=float(rng.uniform(0.5, 1500.0)), p_Pa=float(rng.uniform(0.0, 1e5)),
        alpha_rad=0.0, beta_rad=0.0,
    )  # fmt: skip
    tm = -1.0
    if burning:  # a tenth of the ticks in the tail-off (the last 2 s of the record)
        end = cfg.burn_time_s
        tm = float(rng.uniform(end - 2.0, end) if rng.uniform() < 0.1 else rng.uniform(0, end))
    lim = 0.35
    fs.servo = [(float(rng.uniform(-lim, lim)), float(rng.normal() * 0.5)) for _ in range(4)]
    if rng.uniform() < 0.2:
        fs.servo = [(0.0, 0.0)] * 4
    fs.delta_cmd = tuple(float(v) for v in rng.uniform(-lim, lim, 4))
    fs.integral = tuple(float(v) for v in rng.normal(size=3) * 1e-3)
    fs._sat = tuple(bool(v) for v in rng.uniform(size=3) < 0.3)
    fs.rcs_carry = tuple(float(v) for v in rng.normal(size=3) * 1e-3)
    fs._d_used = None if rng.uniform() < 0.1 else _unit(np.array(d) + rng.normal(size=3) * 0.01)
    return y, d, s, w, fc, tm


def test_autopilot_tick_kernel_matches_python(seed_case):
    """The whole autopilot tick in one compiled call (tick_kernel: slew, errors, jet
    check, gain schedule or coast gains, PID with anti-windup, dead band, allocation,
    servos, PWM) against the Python reference tick (FlightSoftware._slew_limited and
    _core with the kernels off): the same floats and flags, on random ticks of every
    configuration burning (tail-off included), coasting, in the slow RCS-only hold and in
    the ullage burn, with the RCS tank full or empty."""
    import copy

    from hylaunch.gnc.flight_software import PhaseSpec

    gnc = seed_case.plan.gnc
    rng = np.random.default_rng(21)
    seen = {"jet": 0, "tail-off": 0, "coast": 0, "slew": 0, "fallback": 0}
    for cfg in seed_case.stack.configurations:
        hw = gnc.hardware(cfg.stage)
        for kind in ("burn", "coast", "slow", "ullage"):
            burning = kind == "burn" and cfg.motor is not None
            fs = FlightSoftware(gnc, seed_case.environment)
            fs.start_phase(PhaseSpec("program", cfg, burning, 100.0, 0.0 if burning else -1.0,
                                     slow=kind in ("slow", "ullage"),
                                     ullage=kind == "ullage"))  # fmt: skip
            T = fs._period
            delay = min(gnc.computation_delay_s, T)
            vanes = hw.vanes if (hw is not None and burning) else None
            for k in range(60):
                y, d, s, w, fc, tm = _random_tick(rng, fs, cfg, hw, burning)
                shaped = k % 9 == 0
                rcs_max = (0.0, 0.0, 0.0) if k % 7 == 0 else fs._rcs.max_torque_N_m
                fa, fb = copy.copy(fs), copy.copy(fs)
                got = fa._core_compiled(y, d, s, w, shaped, fc, cfg, hw, vanes, tm, rcs_max,
                                        delay, T)  # fmt: skip
                fk.ENABLED = False
                try:
                    if shaped:  # as _autopilot: the shaped reference is not slewed
                        d_b = fb._d_used = d
                    else:
                        d_b = fb._slew_limited(d, T)
                    ref = fb._core(y, d_b, s, w, fc, cfg, hw, vanes, tm, rcs_max, delay, T)
                finally:
                    fk.ENABLED = True
                if got is None:
                    seen["fallback"] += 1
                    continue
                for i, (a, b) in enumerate(zip(got, ref, strict=True)):
                    if i == 2:  # the AllocationResult
                        for f in dataclasses.fields(b):
                            assert _same(getattr(a, f.name), getattr(b, f.name)), (k, f.name)
                    else:
                        assert _same(a, b), (cfg.stage, kind, k, i, a, b)
                for name in ("integral", "_sat", "_d_used"):
                    assert _same(getattr(fa, name), getattr(fb, name)), (k, name)
                jet = any(ref[2].deflections_rad) and vanes is not None
                seen["jet"] += jet
                seen["tail-off"] += vanes is not None and not jet
                seen["coast"] += vanes is None
                seen["slew"] += fb._d_used != d
    # every branch was compared, and the compiled form covers the seed configurations
    assert seen["jet"] > 100 and seen["tail-off"] > 5 and seen["coast"] > 300, seen
    assert seen["slew"] > 100 and seen["fallback"] == 0, seen


@functools.cache
def _seed_flights():
    from hylaunch.cases.launcher import load_launcher
    from hylaunch.gnc import _guidance_kernels as gk
    from hylaunch.gnc import _peg_kernels as pk
    from hylaunch.mission import fly_mission

    case = load_launcher(EXAMPLE)
    a = fly_mission(case.stack, case.environment, case.plan)
    fk.ENABLED = pk.ENABLED = gk.ENABLED = False
    try:
        b = fly_mission(case.stack, case.environment, case.plan)
    finally:
        fk.ENABLED = pk.ENABLED = gk.ENABLED = True
    return a, b


@pytest.mark.slow
def test_seed_flight_with_kernels_matches_python_flight_software():
    """Regression: the shipped closed-loop flight, compiled vs Python flight software:
    the same phases and events, every phase's final state within 1e-9 relative."""
    a, b = _seed_flights()
    assert_same_phases(a, b)


def test_predictor_matches_python():
    """The PEG predictor of one steering and of a batch (burns and coasts, cut inside a
    piece or after the last) in inverse-square gravity: the same floats as the Python
    RK4."""
    from hylaunch.gnc import _peg_kernels as pk
    from hylaunch.gnc.peg_predict import _predict_one, predict
    from hylaunch.gnc.peg_targets import InverseSquare

    grav = InverseSquare(3.986004418e14)
    rng = np.random.default_rng(9)
    for k in range(200):
        m0 = float(rng.uniform(500.0, 3000.0))
        f1, md1 = float(rng.uniform(5e3, 6e4)), float(rng.uniform(2.0, 25.0))
        d1 = float(rng.uniform(5.0, 0.5 * m0 / md1))
        pieces = [(0.0, d1, f1, md1, m0)]
        if k % 2:  # a coast, then a restart
            c = float(rng.uniform(10.0, 600.0))
            pieces += [(d1, d1 + c, 0.0, 0.0, m0 - md1 * d1),
                       (d1 + c, d1 + c + 5.0, 3e3, 1.5, m0 - md1 * d1)]  # fmt: skip
        r0 = rng.normal(size=3) * 1e3 + np.array([6.5e6, 0.0, 0.0])
        v0 = rng.normal(size=3) * 50.0 + np.array([0.0, 7.0e3, 500.0])
        lam, lamdot = rng.normal(size=3), rng.normal(size=3) * 1e-3
        tgo = float(rng.uniform(0.0, 1.2 * pieces[-1][1]))
        h = (1.0, 2.0, 0.3)[k % 3]
        pk.ENABLED = False
        try:
            ref = _predict_one(pieces, r0, v0, lam, lamdot, tgo, grav, h)
        finally:
            pk.ENABLED = True
        got = _predict_one(pieces, r0, v0, lam, lamdot, tgo, grav, h)
        for a, b in zip(got, ref, strict=True):
            assert a.shape == b.shape and a.tolist() == b.tolist(), k
        # a batch of steerings (one lamdot for all, as in the velocity-only phase, or one
        # each), cut at different times
        nb = 2 + k % 6
        lam_b, ld_b = rng.normal(size=(nb, 3)), rng.normal(size=(nb, 3)) * 1e-3
        if k % 3 == 0:
            ld_b = np.broadcast_to(ld_b[0], lam_b.shape)
        tgo_b = rng.uniform(0.0, 1.2 * pieces[-1][1], nb)
        pk.ENABLED = False
        try:
            ref = predict(pieces, r0, v0, lam_b, ld_b, tgo_b, grav, h)
        finally:
            pk.ENABLED = True
        got = predict(pieces, r0, v0, lam_b, ld_b, tgo_b, grav, h)
        for a, b in zip(got, ref, strict=True):
            assert a.shape == b.shape and a.tolist() == b.tolist(), k


def test_steering_geometry_matches_python():
    """In-plane command (osculating plane, and yawed towards target planes of several
    inclinations, inside and at the yaw limit) and flight-path angle: the same floats."""
    from hylaunch.gnc import _guidance_kernels as gk
    from hylaunch.gnc import guidance as gd

    rng = np.random.default_rng(13)
    n_limited = 0
    for k in range(2000):
        r = rng.normal(size=3)
        r = r / np.linalg.norm(r) * rng.uniform(6.4e6, 7.0e6)
        v = rng.normal(size=3) * rng.uniform(10.0, 8000.0)
        x = np.concatenate([r, v, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1000.0]])
        theta, rate = float(rng.uniform(-0.5, 1.5)), float(rng.normal() * 1e-2)
        plane = None
        if k % 3:
            plane = gd.TargetPlane(math.radians(rng.uniform(0.0, 98.0)),
                                   gain=float(rng.uniform(0.5, 4.0)))  # fmt: skip
        gk.ENABLED = False
        try:
            ref = (gd._in_plane(theta, rate, x, plane), gd.flight_path_angle(x))
        finally:
            gk.ENABLED = True
        got = (gd._in_plane(theta, rate, x, plane), gd.flight_path_angle(x))
        assert _same(got, ref), k
        if plane is not None:
            u = r / np.linalg.norm(r)
            v_h = math.sqrt(max(float(v @ v) - float(v @ u) ** 2, 1.0))
            n_limited += abs(plane.gain * float(v @ np.array(plane.normal(x)))) / v_h > (
                plane.max_yaw_rad)  # fmt: skip
    assert n_limited > 100  # the yaw limit was reached in part of the cases
