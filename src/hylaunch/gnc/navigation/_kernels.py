"""Compiled (numba) strapdown step of :mod:`.ins`, for the zonal gravity models.

:func:`strapdown_zonal` performs the same floating-point operations in the same order as
:func:`hylaunch.gnc.navigation.ins.strapdown_step` with
:func:`hylaunch.earth.gravity.zonal_accel` as the gravity (Heun's rule for the
gravitation and the position, the exact velocity increment, the quaternion product by the
increment's rotation vector), so its results are the Python reference's bit for bit (test);
it also returns the gravitation at the new position, which the filter needs for the
published acceleration. Module-level functions only, for numba's on-disk cache.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from hylaunch.earth.gravity import zonal_accel

_zonal = numba.njit(cache=True)(zonal_accel)


@numba.njit(cache=True)
def strapdown_zonal(rx, ry, rz, vx, vy, vz, q0, q1, q2, q3, t0, t1, t2, a, b, c, dt,
                    gm, ar, j2, j3, j4):  # fmt: skip
    """One strapdown step (see :func:`.ins.strapdown_step`) on floats: position [m] and
    velocity [m/s] ECI, q_BI, the compensated increments dtheta_B [rad] and dv_B [m/s]
    over dt [s], and the zonal gravity's gm [m^3/s^2], reference radius [m], J2, J3, J4.

    Returns 19 floats: r_I (3), v_I (3), q_BI (4), dv_I (3), the gravitation at the new
    position (3) [m/s^2], and 0, 0, 0 (padding kept for a fixed tuple type)."""
    dvx = (
        (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * a
        + 2 * (q1 * q2 - q0 * q3) * b
        + 2 * (q1 * q3 + q0 * q2) * c
    )
    dvy = (
        2 * (q1 * q2 + q0 * q3) * a
        + (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * b
        + 2 * (q2 * q3 - q0 * q1) * c
    )
    dvz = (
        2 * (q1 * q3 - q0 * q2) * a
        + 2 * (q2 * q3 + q0 * q1) * b
        + (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * c
    )
    g0x, g0y, g0z = _zonal(rx, ry, rz, gm, ar, j2, j3, j4)
    h = 0.5 * dt
    px = rx + h * (2.0 * vx + dvx + g0x * dt)
    py = ry + h * (2.0 * vy + dvy + g0y * dt)
    pz = rz + h * (2.0 * vz + dvz + g0z * dt)
    g1x, g1y, g1z = _zonal(px, py, pz, gm, ar, j2, j3, j4)
    v1x = vx + dvx + h * (g0x + g1x)
    v1y = vy + dvy + h * (g0y + g1y)
    v1z = vz + dvz + h * (g0z + g1z)
    r1x = rx + h * (vx + v1x)
    r1y = ry + h * (vy + v1y)
    r1z = rz + h * (vz + v1z)
    # rotation vector -> quaternion (as _rot.rotvec_quat)
    ang = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
    if ang < 1e-8:
        s = 0.5 - ang * ang / 48.0
        e0 = 1.0 - ang * ang / 8.0
    else:
        s = math.sin(0.5 * ang) / ang
        e0 = math.cos(0.5 * ang)
    e1, e2, e3 = s * t0, s * t1, s * t2
    n0 = q0 * e0 - q1 * e1 - q2 * e2 - q3 * e3
    n1 = q0 * e1 + q1 * e0 + q2 * e3 - q3 * e2
    n2 = q0 * e2 - q1 * e3 + q2 * e0 + q3 * e1
    n3 = q0 * e3 + q1 * e2 - q2 * e1 + q3 * e0
    nn = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)
    if n0 < 0.0:
        nn = -nn
    gx, gy, gz = _zonal(r1x, r1y, r1z, gm, ar, j2, j3, j4)
    return (r1x, r1y, r1z, v1x, v1y, v1z, n0 / nn, n1 / nn, n2 / nn, n3 / nn,
            dvx, dvy, dvz, gx, gy, gz, 0.0, 0.0, 0.0)  # fmt: skip


@numba.njit(cache=True)
def triad_measure(u, dt, matrix, nonlinearity, lim, nonlinear, extra, has_extra, bias,
                  b_run, gm_a, gm_w, gm_on, w6, rw_coef, rw_on, quantum, carry):  # fmt: skip
    """One triad measurement (see :meth:`.sensors._Triad.measure`, the same operations in
    the same order): the true increment u over dt [s], the turn-on error matrix and
    non-linearity, the range over the interval ``lim`` (inf: none), the gyro's
    g-sensitivity term ``extra``, the turn-on bias, the in-run bias ``b_run`` with its
    Gauss-Markov coefficients (``gm_a``, ``gm_w``), the unit normal draws ``w6`` (in-run
    bias, then random walk), the random-walk coefficient N sqrt(dt), the LSB and the
    quantisation remainder.

    Returns (y, b_run, carry): the measured increment and the new in-run bias and
    remainder (new arrays)."""
    if lim < math.inf:
        u = np.minimum(np.maximum(u, -lim), lim)
    y = np.dot(matrix, u)
    if lim < math.inf and nonlinear:
        y = y + nonlinearity * u * np.abs(u) / lim
    if has_extra:
        y = y + extra
    if gm_on:
        b_run = gm_a * b_run + gm_w * w6[0:3]
    y = y + (bias + b_run) * dt
    if rw_on:
        y = y + rw_coef * w6[3:6]
    if quantum > 0.0:
        acc = y + carry
        y = np.rint(acc / quantum) * quantum
        carry = acc - y
    return y, b_run, carry


@numba.njit(cache=True)
def increments_zonal(x0, x1, dt, gm, ar, j2, j3, j4):
    """Error-free IMU increments between two plant states (see
    :func:`.sensors.ideal_increments`, the same operations in the same order) with the zonal
    gravity: (dtheta_B [rad], dv_B [m/s]) over dt [s]."""
    a0, a1, a2, a3 = x0[6], x0[7], x0[8], x0[9]
    b0, b1, b2, b3 = x1[6], x1[7], x1[8], x1[9]
    w = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3
    x = a0 * b1 - a1 * b0 - a2 * b3 + a3 * b2
    y = a0 * b2 + a1 * b3 - a2 * b0 - a3 * b1
    z = a0 * b3 - a1 * b2 + a2 * b1 - a3 * b0
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    sn = math.sqrt(x * x + y * y + z * z)
    k = 2.0 * math.atan2(sn, w) / sn if sn > 1e-12 else 2.0 / max(w, 1e-300)
    dth = np.array([k * x, k * y, k * z])
    g0 = _zonal(x0[0], x0[1], x0[2], gm, ar, j2, j3, j4)
    g1 = _zonal(x1[0], x1[1], x1[2], gm, ar, j2, j3, j4)
    h = 0.5 * dt
    dv_i = x1[3:6] - x0[3:6] - h * np.array([g0[0] + g1[0], g0[1] + g1[1], g0[2] + g1[2]])
    q0, q1, q2, q3 = a0, a1, a2, a3
    c = np.empty((3, 3))
    c[0, 0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    c[0, 1] = 2 * (q1 * q2 + q0 * q3)
    c[0, 2] = 2 * (q1 * q3 - q0 * q2)
    c[1, 0] = 2 * (q1 * q2 - q0 * q3)
    c[1, 1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    c[1, 2] = 2 * (q2 * q3 + q0 * q1)
    c[2, 0] = 2 * (q1 * q3 + q0 * q2)
    c[2, 1] = 2 * (q2 * q3 - q0 * q1)
    c[2, 2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return dth, np.dot(c, dv_i)


__all__ = ["increments_zonal", "strapdown_zonal", "triad_measure"]
