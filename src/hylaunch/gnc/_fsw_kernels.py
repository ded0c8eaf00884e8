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
from hylaunch.gnc._schedule_kernels import _gains, design_of, scheduled_gains
from hylaunch.gnc.allocation import AllocationResult
from hylaunch.vehicle._launcher_kernels import _at_mass_c, _motor_c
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
    for i in range(4):
        out[0, i] = d[i]
    t_prev = 0.0
    for j in range(1, nt):
        tau = taus[j]
        use_old = tau <= delay + 1e-12 and delay > 0.0
        for i in range(4):
            u = old_cmd[i] if use_old else new_cmd[i]
            d[i], r[i] = _servo_update(lim, rlim, wn, z, d[i], r[i], u, tau - t_prev)
        for i in range(4):
            out[j, i] = d[i]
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


# ----------------------------------------------------------------------------- one tick

# variable input vector of :func:`tick_kernel` (u): the navigation state, the shaped
# steering, the air data and the flight software's state at the tick
(U_Q, U_OM, U_MASS, U_D, U_S, U_W, U_SLEW, U_HASLAST, U_LAST, U_TM, U_QBAR, U_MACH, U_V,
 U_P, U_INT, U_SATP, U_RMAX, U_SERVO, U_OLD, U_CARRY) = (
    0, 4, 7, 8, 11, 14, 17, 18, 19, 22, 23, 24, 25, 26, 27, 30, 33, 36, 44, 48)  # fmt: skip
N_U = 51
# constants of a phase (k): period, limits, actuator constants
(K_SLEWLIM, K_T, K_VB, K_FMIN, K_CWN, K_DBH, K_DB, K_RB, K_TQ, K_TMIN, K_HASV, K_LIM,
 K_RATE, K_SWN, K_SZ, K_DELAY, K_PPER, K_PQ, K_PTHR, K_PISP) = (
    0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21)  # fmt: skip
N_K = 22
# output vector layout (o)
(O_D, O_ERR, O_M, O_INT, O_AL, O_NT, O_TAU, O_DEF, O_END, O_ON, O_MEAN, O_CARRY, O_PROP,
 O_JET, O_KP, O_KR, O_STATUS) = (
    0, 3, 6, 9, 12, 31, 32, 37, 57, 65, 68, 71, 74, 75, 76, 77, 78)  # fmt: skip
N_O = 79


@_jit
def _slew(d0, d1, d2, l0, l1, l2, lim):
    """``FlightSoftware._slew_limited``: d turned from the last direction l by at most lim."""
    c = _max2(-1.0, _min2(1.0, l0 * d0 + l1 * d1 + l2 * d2))
    ang = math.acos(c)
    if ang > lim and ang > 1e-12:
        p0, p1, p2 = d0 - c * l0, d1 - c * l1, d2 - c * l2
        pn = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
        if pn > 1e-12:
            cl, sl = math.cos(lim), math.sin(lim)
            a0 = cl * l0 + sl * p0 / pn
            a1 = cl * l1 + sl * p1 / pn
            a2 = cl * l2 + sl * p2 / pn
            n = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            return a0 / n, a1 / n, a2 / n
    return d0, d1, d2


@_jit
def tick_kernel(u, k, cs, rec, mas, grid, rows, cdc, ds):
    """The autopilot tick after the steering and the air data, in one call: command slew,
    attitude and rate errors (:mod:`hylaunch.gnc.attitude`), the jet check, the gain
    schedule or the coast PD gains, the PID with anti-windup
    (:func:`hylaunch.gnc.autopilot.autopilot_step`), the RCS dead band of the long
    coasts, the allocation, the four servos over the period and the RCS PWM; the same
    operations in the same order as ``FlightSoftware._autopilot`` with the kernels above.

    ``u`` : the tick's inputs (layout ``U_*``); ``k`` : the phase's constants (layout
    ``K_*``); cs, rec, mas, grid, rows, cdc : the configuration's
    arrays (:func:`hylaunch.gnc._schedule_kernels._config_arrays`); ds : the design
    array. Returns the outputs (layout ``O_*``); ``o[O_STATUS]`` 1: the gain schedule
    has no compiled answer here (the caller takes the Python tick)."""
    o = np.zeros(N_O)
    q0, q1, q2, q3 = u[U_Q], u[U_Q + 1], u[U_Q + 2], u[U_Q + 3]
    d0, d1, d2 = u[U_D], u[U_D + 1], u[U_D + 2]
    if u[U_SLEW] > 0.5 and u[U_HASLAST] > 0.5:
        d0, d1, d2 = _slew(d0, d1, d2, u[U_LAST], u[U_LAST + 1], u[U_LAST + 2], k[K_SLEWLIM])
    o[O_D], o[O_D + 1], o[O_D + 2] = d0, d1, d2
    # body axes (rows of C_BI) and the commanded frame
    a, b, c, d = q0, q1, q2, q3
    b10, b11, b12 = a * a + b * b - c * c - d * d, 2.0 * (b * c + a * d), 2.0 * (b * d - a * c)
    b20, b21, b22 = 2.0 * (b * c - a * d), a * a - b * b + c * c - d * d, 2.0 * (c * d + a * b)
    b30, b31, b32 = 2.0 * (b * d + a * c), 2.0 * (c * d - a * b), a * a - b * b - c * c + d * d
    s0, s1, s2 = u[U_S], u[U_S + 1], u[U_S + 2]
    sd = s0 * d0 + s1 * d1 + s2 * d2
    y0, y1, y2 = s0 - sd * d0, s1 - sd * d1, s2 - sd * d2
    n = math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
    y0, y1, y2 = y0 / n, y1 / n, y2 / n
    z0, z1, z2 = d1 * y2 - d2 * y1, d2 * y0 - d0 * y2, d0 * y1 - d1 * y0
    ex = 0.5 * ((b20 * z0 + b21 * z1 + b22 * z2) - (b30 * y0 + b31 * y1 + b32 * y2))
    ey = 0.5 * ((b30 * d0 + b31 * d1 + b32 * d2) - (b10 * z0 + b11 * z1 + b12 * z2))
    ez = 0.5 * ((b10 * y0 + b11 * y1 + b12 * y2) - (b20 * d0 + b21 * d1 + b22 * d2))
    o[O_ERR], o[O_ERR + 1], o[O_ERR + 2] = ex, ey, ez
    w0, w1, w2 = u[U_W], u[U_W + 1], u[U_W + 2]
    px = u[U_OM] - (b10 * w0 + b11 * w1 + b12 * w2)
    py = u[U_OM + 1] - (b20 * w0 + b21 * w1 + b22 * w2)
    pz = u[U_OM + 2] - (b30 * w0 + b31 * w1 + b32 * w2)
    tm, mass, T = u[U_TM], u[U_MASS], k[K_T]
    ae = cs[5]
    jet_ok = False
    if k[K_VB] > 0.5:
        fv, md = _motor_c(tm, 0.0, rec, ae)
        jet_ok = fv > 0.0 and md > 0.0 and fv >= k[K_FMIN]
    kp_v = kr_v = 0.0
    # mass properties (Configuration.mass_properties): the coast gains and the dead band
    mmot = mass - cs[0]
    xl, ixm, iym, _, _, _ = _at_mass_c(mmot, mas)
    xm = cs[4] + xl
    sm = cs[1] + mmot * xm
    xcg = sm / mass
    iyy = cs[2] + iym + mmot * xm * xm - sm * xcg
    ixx = cs[3] + ixm
    if jet_ok:
        ok, g, kp_v, kr_v = _gains(tm, mass, u[U_QBAR], u[U_MACH], u[U_V], u[U_P], cs, rec,
                                   mas, grid, rows, cdc, ds)  # fmt: skip
        if not ok:
            o[O_STATUS] = 1.0
            return o
        kp, kd, ki, kp_r, kd_r = g[0], g[1], g[2], g[3], g[4]
    else:  # fsw_autopilot._coast_gains
        wn = k[K_CWN]
        zc = 0.9
        kp, kd, ki = iyy * wn * wn, 2 * zc * wn * iyy, 0.0
        kp_r, kd_r = ixx * wn * wn * 4, 2 * zc * wn * ixx * 2
    # autopilot_step: PID in pitch and yaw (integral held on a saturated axis), PD in roll
    ix, iy, iz = u[U_INT], u[U_INT + 1], u[U_INT + 2]
    iy = iy if u[U_SATP + 1] > 0.5 else iy + ey * T
    iz = iz if u[U_SATP + 2] > 0.5 else iz + ez * T
    mx = -(kp_r * ex + kd_r * px)
    my = -(kp * ey + kd * py + ki * iy)
    mz = -(kp * ez + kd * pz + ki * iz)
    if not jet_ok:
        ix = iy = iz = 0.0
        if k[K_DBH] > 0.5:  # the RCS-only hold's attitude and rate dead bands
            db, rb, tmin = k[K_DB], k[K_RB], k[K_TMIN]
            dbr0 = _max2(rb, k[K_TQ] * tmin / ixx)
            dbr1 = _max2(rb, k[K_TQ + 1] * tmin / iyy)
            dbr2 = _max2(rb, k[K_TQ + 2] * tmin / iyy)
            if not abs(ex) >= 3.0 * db:
                mx = -kd_r * px if abs(px) >= dbr0 else 0.0
            if not abs(ey) >= db:
                my = -kd * py if abs(py) >= dbr1 else 0.0
            if not abs(ez) >= db:
                mz = -kd * pz if abs(pz) >= dbr2 else 0.0
    o[O_M], o[O_M + 1], o[O_M + 2] = mx, my, mz
    o[O_INT], o[O_INT + 1], o[O_INT + 2] = ix, iy, iz
    # allocation in the reachable box
    has_v = k[K_HASV] > 0.5
    lim = k[K_LIM] if has_v else 0.0
    rate = k[K_RATE] if has_v else 0.0
    sv = U_SERVO
    cur = (u[sv], u[sv + 2], u[sv + 4], u[sv + 6])
    rmax = (u[U_RMAX], u[U_RMAX + 1], u[U_RMAX + 2])
    al = _allocate(mx, my, mz, kp_v, kr_v, has_v, lim, rate, cur, T, rmax, True, 1e-9)
    for i in range(19):
        o[O_AL + i] = al[i]
    # the four servos over the period (the old command until the delay)
    servo = ((u[sv], u[sv + 1]), (u[sv + 2], u[sv + 3]), (u[sv + 4], u[sv + 5]),
             (u[sv + 6], u[sv + 7]))  # fmt: skip
    idle = True
    for i in range(8):
        if not abs(u[sv + i]) < 1e-12:
            idle = False
    if not has_v and idle:
        o[O_NT] = 2.0
        o[O_TAU + 1] = T
    else:
        new = (al[0], al[1], al[2], al[3]) if has_v else (0.0, 0.0, 0.0, 0.0)
        old = (u[U_OLD], u[U_OLD + 1], u[U_OLD + 2], u[U_OLD + 3])
        nt, taus, out, end = _advance(k[K_LIM], k[K_RATE], k[K_SWN], k[K_SZ], servo, old,
                                      new, k[K_DELAY], T)  # fmt: skip
        o[O_NT] = nt
        for j in range(5):
            o[O_TAU + j] = taus[j]
            for i in range(4):
                o[O_DEF + 4 * j + i] = out[j][i]
        for i in range(4):
            o[O_END + 2 * i], o[O_END + 2 * i + 1] = end[i][0], end[i][1]
    # RCS PWM of this frame
    pw = _pwm(k[K_PPER], k[K_PQ], k[K_TMIN], k[K_PTHR], k[K_PISP],
              (k[K_TQ], k[K_TQ + 1], k[K_TQ + 2]), (al[4], al[5], al[6]),
              (u[U_CARRY], u[U_CARRY + 1], u[U_CARRY + 2]))  # fmt: skip
    for i in range(10):
        o[O_ON + i] = pw[i]
    o[O_JET] = 1.0 if jet_ok else 0.0
    o[O_KP], o[O_KR] = kp_v, kr_v
    return o


__all__ = [
    "ENABLED",
    "advance_servos",
    "allocate_in_box",
    "design_of",
    "pwm_step",
    "scheduled_gains",
    "tick_kernel",
]
