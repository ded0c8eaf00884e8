"""Compiled (numba) kernels of the flight software's per-tick numerics.

The autopilot's arithmetic that runs at 50 Hz, in compiled form with the same equations
in the same order of operations as the Python reference, so that both give the same
numbers (tests/test_fsw_kernels.py compares them bit for bit):

- :func:`advance_servos`: the four vane servos over one autopilot period, the previous
  command until the computation delay and the new one after it, sampled at the period's
  sub-steps (reference: ``FlightSoftware._advance_servos`` with
  :func:`hylaunch.gnc.fsw_autopilot.servo_update` and
  :func:`hylaunch.vehicle.actuators.servo_step`);
- :func:`allocate_in_box`: the vanes' reachable deflection box over one period and the
  moment allocation among the vanes and the RCS (reference:
  :func:`hylaunch.gnc.allocation.vane_box` and :func:`hylaunch.gnc.allocation.allocate`);
- :func:`pwm_step`: the RCS pulse-width modulation of one period (reference:
  :func:`hylaunch.vehicle.actuators.pwm_step`);
- :func:`scheduled_gains` (from :mod:`hylaunch.gnc._schedule_kernels`): the gain
  schedule, i.e. the linearised flight point of the configuration and the pole placement
  on it (reference: :func:`hylaunch.gnc.linear.flight_point_from_configuration` and
  :func:`hylaunch.gnc.autopilot.design_gains`; the equations are cited there).

The built-in ``min`` and ``max`` of Python keep the first of equal arguments (which
matters for the sign of a zero); the helpers :func:`_min2` and :func:`_max2` do the same, so
that even the signs of zeros agree. ``ENABLED`` switches the flight software between these
kernels (True) and the Python reference (False, for the equivalence tests and the
before/after benchmark). Module-level functions only (numba's on-disk cache keeps no
closures).
"""

from __future__ import annotations

import math

import numpy as np

from hylaunch.dynamics._dopri_kernels import _jit
from hylaunch.gnc._guidance_kernels import _max2, _min2
from hylaunch.gnc._schedule_kernels import design_of, scheduled_gains
from hylaunch.gnc.allocation import AllocationResult
from hylaunch.vehicle.actuators import G0

#: use the compiled kernels in the flight software (False: the Python reference)
ENABLED = True


@_jit
def _clip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


# ----------------------------------------------------------------------------- servos


@_jit
def _servo_step(lim, rlim, wn, z, delta, rate, command, dt):
    """:func:`hylaunch.vehicle.actuators.servo_step` (semi-implicit Euler, limited)."""
    u = _min2(_max2(command, -lim), lim)
    n = math.ceil(dt * wn / 0.02)
    if n < 1:
        n = 1
    h = dt / n
    for _ in range(n):
        acc = wn * wn * (u - delta) - 2.0 * z * wn * rate
        rate = _min2(_max2(rate + h * acc, -rlim), rlim)
        delta += h * rate
        if delta > lim or delta < -lim:
            delta, rate = _min2(_max2(delta, -lim), lim), 0.0
    return delta, rate


@_jit
def _servo_update(lim, rlim, wn, z, delta, rate, command, dt):
    """:func:`hylaunch.gnc.fsw_autopilot.servo_update`: the exact second-order solution
    (Ogata, *Modern Control Engineering*) when no limit can be reached, else the limited
    servo."""
    u = _min2(_max2(command, -lim), lim)
    e0 = delta - u
    if not 0.0 < z < 1.0:
        return _servo_step(lim, rlim, wn, z, delta, rate, command, dt)
    k = 1.0 / math.sqrt(1.0 - z * z)
    if (wn * abs(e0) + abs(rate)) * k > rlim or abs(u) + (abs(e0) + abs(rate) / wn) * k > lim:
        return _servo_step(lim, rlim, wn, z, delta, rate, command, dt)
    sg, wd = z * wn, wn / k
    ex = math.exp(-sg * dt)
    c, s = math.cos(wd * dt), math.sin(wd * dt)
    e = ex * ((c + sg / wd * s) * e0 + s / wd * rate)
    r = ex * (-wn * wn / wd * s * e0 + (c - sg / wd * s) * rate)
    return u + e, r


@_jit
def _advance(lim, rlim, wn, z, servo, old_cmd, new_cmd, delay, T):
    """Kernel of :func:`advance_servos`: (count, sample times (5), deflections at them
    (5 x 4), the four (deflection, rate) at the end); the first ``count`` samples hold."""
    taus = np.zeros(5)
    nt = 1
    if delay > 0.0:
        taus[nt] = delay
        nt += 1
    n = 3
    for k in range(n):
        taus[nt] = delay + (T - delay) * (k + 1) / n
        nt += 1
    out = np.zeros((5, 4))
    d = np.empty(4)
    r = np.empty(4)
    for i in range(4):
        d[i], r[i] = servo[i][0], servo[i][1]
    out[0, :] = d
    t_prev = 0.0
    for j in range(1, nt):
        tau = taus[j]
        use_old = tau <= delay + 1e-12 and delay > 0.0
        for i in range(4):
            u = old_cmd[i] if use_old else new_cmd[i]
            d[i], r[i] = _servo_update(lim, rlim, wn, z, d[i], r[i], u, tau - t_prev)
        out[j, :] = d
        t_prev = tau
    rows = (
        (out[0, 0], out[0, 1], out[0, 2], out[0, 3]),
        (out[1, 0], out[1, 1], out[1, 2], out[1, 3]),
        (out[2, 0], out[2, 1], out[2, 2], out[2, 3]),
        (out[3, 0], out[3, 1], out[3, 2], out[3, 3]),
        (out[4, 0], out[4, 1], out[4, 2], out[4, 3]),
    )
    end = ((d[0], r[0]), (d[1], r[1]), (d[2], r[2]), (d[3], r[3]))
    return nt, (taus[0], taus[1], taus[2], taus[3], taus[4]), rows, end


def advance_servos(vanes, servo, old_cmd, new_cmd, delay: float, T: float):
    """The four vane servos over one period T [s]: the old command until ``delay`` [s],
    then the new one, with the deflections at each sub-step.

    Parameters
    ----------
    vanes : :class:`~hylaunch.vehicle.actuators.JetVaneParams` (limits and servo)
    servo : four (deflection [rad], rate [rad/s]) at the period's start
    old_cmd, new_cmd : the four commanded deflections before / after the delay [rad]

    Returns (sample times from the period's start [s], the deflections at them [rad],
    the four (deflection, rate) at the period's end), as tuples and a list like
    ``FlightSoftware._advance_servos``.
    """
    s = tuple((float(a), float(b)) for a, b in servo)
    nt, taus, rows, end = _advance(
        vanes.max_deflection_rad, vanes.max_rate_rad_s, vanes.servo_natural_frequency_rad_s,
        vanes.servo_damping, s, _f4(old_cmd), _f4(new_cmd), float(delay), float(T),
    )  # fmt: skip
    return taus[:nt], rows[:nt], list(end)


def _f4(v) -> tuple[float, float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]), float(v[3]))


def _f3(v) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


# ----------------------------------------------------------------------------- allocation


@_jit
def _allocate(mx, my, mz, kp, kr, has_box, lim, rate, cur, dt, rcs_max, rcs_pitch_yaw, tol):
    """Kernel of :func:`allocate_in_box`; returns a (19,) vector: deflections (4), RCS
    torque (3), achieved (3), available (3), saturation flags (3, as 0 / 1), clipping
    flags (3, as 0 / 1)."""
    box = np.zeros((4, 2))
    if has_box:
        for i in range(4):
            lo = _max2(-lim, cur[i] - rate * dt)
            hi = _min2(lim, cur[i] + rate * dt)
            if lo <= hi:
                box[i, 0], box[i, 1] = lo, hi
            else:
                box[i, 0], box[i, 1] = hi, hi
    ms = (my, mz)
    common = np.zeros(2)
    avail_c = np.zeros(2)
    out = np.zeros(19)
    for j in range(2):
        a, b = j, j + 2
        lo, hi = 0.5 * (box[a, 0] + box[b, 0]), 0.5 * (box[a, 1] + box[b, 1])
        m = ms[j]
        if kp > 0.0:
            common[j] = _clip(m / kp, lo, hi)
            avail_c[j] = kp * (hi if m >= 0 else lo)
            out[17 + j] = 1.0 if common[j] != m / kp else 0.0
    r_lo = np.zeros(2)
    r_hi = np.zeros(2)
    for j in range(2):
        a, b = j, j + 2
        c = common[j]
        r_lo[j] = _max2(_max2(box[a, 0] - c, c - box[b, 1]), -1e300)
        r_hi[j] = _min2(_min2(box[a, 1] - c, c - box[b, 0]), 1e300)
    r0 = r1 = avail_x = 0.0
    if kr > 0.0:
        lo, hi = r_lo[0] + r_lo[1], r_hi[0] + r_hi[1]
        total = _clip(mx / (2.0 * kr), lo, hi)
        out[16] = 1.0 if total != mx / (2.0 * kr) else 0.0
        r0 = _clip(0.5 * total, r_lo[0], r_hi[0])
        r1 = _clip(total - r0, r_lo[1], r_hi[1])
        r0 = _clip(total - r1, r_lo[0], r_hi[0])
        avail_x = 2.0 * kr * (hi if mx >= 0 else lo)
    cy, cz = common[0], common[1]
    out[0], out[1], out[2], out[3] = cy + r0, cz + r1, cy - r0, cz - r1
    r = 0.5 * (r0 + r1)
    vx, vy, vz = 4.0 * kr * r, kp * cy, kp * cz
    m3 = (mx, my, mz)
    v3 = (vx, vy, vz)
    for i in range(3):
        t = 0.0
        if i == 0 or rcs_pitch_yaw:
            e = m3[i] - v3[i]
            if not abs(e) <= tol * _max2(abs(m3[i]), 1.0):
                t = _clip(e, -rcs_max[i], rcs_max[i])
        cap = rcs_max[i] if (i == 0 or rcs_pitch_yaw) else 0.0
        sgn = 1.0 if m3[i] >= 0 else -1.0
        ach = v3[i] + t
        out[4 + i] = t
        out[7 + i] = ach
        out[10 + i] = (avail_x if i == 0 else avail_c[i - 1]) + sgn * cap
        out[13 + i] = 1.0 if abs(ach - m3[i]) > tol * _max2(abs(m3[i]), 1.0) else 0.0
    return out


def allocate_in_box(
    moment_B, vane_gains, max_deflection_rad, max_rate_rad_s, current_rad, dt_s, rcs_max_N_m,
    rcs_pitch_yaw: bool = True, tol: float = 1e-9,
) -> AllocationResult:  # fmt: skip
    """``allocate(moment_B, vane_gains, vane_box(max_deflection_rad, max_rate_rad_s,
    current_rad, dt_s), rcs_max_N_m, rcs_pitch_yaw, tol)`` compiled
    (:func:`hylaunch.gnc.allocation.allocate`; ``current_rad`` None: no vanes, the box
    is [0, 0] for every vane).

    Parameters
    ----------
    moment_B : demanded moment [N m] (body axes); vane_gains : (k_p, k_r) [N m/rad]
    max_deflection_rad [rad], max_rate_rad_s [rad/s] : vane limits
    current_rad : the four deflections now [rad]; dt_s : control period [s]
    rcs_max_N_m : RCS torque per axis [N m]
    """
    has_box = current_rad is not None
    cur = _f4(current_rad) if has_box else (0.0, 0.0, 0.0, 0.0)
    o = _allocate(
        float(moment_B[0]), float(moment_B[1]), float(moment_B[2]), float(vane_gains[0]),
        float(vane_gains[1]), has_box, float(max_deflection_rad), float(max_rate_rad_s), cur,
        float(dt_s), _f3(rcs_max_N_m), bool(rcs_pitch_yaw), float(tol),
    ).tolist()  # fmt: skip
    return AllocationResult(
        (o[0], o[1], o[2], o[3]),
        (o[4], o[5], o[6]),
        (moment_B[0], moment_B[1], moment_B[2]),
        (o[7], o[8], o[9]),
        (o[10], o[11], o[12]),
        (o[13] > 0.5, o[14] > 0.5, o[15] > 0.5),
        (o[16] > 0.5, o[17] > 0.5, o[18] > 0.5),
    )


# ----------------------------------------------------------------------------- RCS PWM


@_jit
def _pwm(period, q, tmin, thrust, isp, tmax, cmd, carry):
    """Kernel of :func:`pwm_step`; returns a (10,) vector: on-times (3), mean torque (3),
    carry (3), propellant."""
    out = np.zeros(10)
    fired = 0.0
    for i in range(3):
        want = cmd[i] * period + carry[i]
        t = _min2(abs(want) / tmax[i], period)
        t = math.floor(t / q + 1e-9) * q if q > 0.0 else t
        if t < tmin - 1e-12:
            t = 0.0
        h = math.copysign(t * tmax[i], want)
        out[i] = math.copysign(t, want)
        out[3 + i] = h / period
        out[6 + i] = _max2(_min2(want - h, tmax[i] * tmin), -tmax[i] * tmin) if t < period else 0.0
        fired += 2.0 * t
    out[9] = thrust * fired / (isp * G0)
    return out


def pwm_step(p, torque_cmd_N_m, carry_Nms=(0.0, 0.0, 0.0)):
    """:func:`hylaunch.vehicle.actuators.pwm_step` compiled: (on-times [s], mean torque
    [N m], carry [N m s], propellant [kg]) of one control period of the RCS ``p``
    (:class:`~hylaunch.vehicle.actuators.RcsParams`) under a torque demand [N m]."""
    o = _pwm(
        p.control_period_s, p.valve_resolution_s, p.propellant.min_on_time_s, p.thrust_N,
        p.propellant.isp_s, _f3(p.max_torque_N_m), _f3(torque_cmd_N_m), _f3(carry_Nms),
    ).tolist()  # fmt: skip
    return (o[0], o[1], o[2]), (o[3], o[4], o[5]), (o[6], o[7], o[8]), o[9]


__all__ = [
    "ENABLED",
    "advance_servos",
    "allocate_in_box",
    "design_of",
    "pwm_step",
    "scheduled_gains",
]
