"""Ideal attitude tracking: a computed-torque attitude loop with perfect actuators.

The launcher model asks this loop for the total moment about the cg that makes the body's
inertial angular acceleration equal to the demanded one,

    alpha_B = -wn^2 phi_B - 2 zeta wn (omega_B - omega_cmd_B)

so that the attitude error phi obeys phi'' + 2 zeta wn phi' + wn^2 phi = (feed-forward
error), a second-order loop of natural frequency wn and damping zeta. Inverting the core's
rotational equation (see :mod:`hylaunch.dynamics.eom`)

    I omega' = M - omega x (I omega) - I' omega - mdot r_e x (omega x r_e)

gives M = I alpha + omega x (I omega) + I' omega + mdot r_e x (omega x r_e). The control
moment is M minus the aerodynamic (and thrust) moment. This is attitude tracked ideally:
unlimited, instantaneous torque, no actuator or sensor model (``[gnc] control = "ideal"``,
a comparison against the flight software with its actuators). The rotational dynamics are
still integrated in full 6-DOF; the tracking error and the control moment needed are
reported.

The attitude error is the small rotation of the body from the commanded frame,
phi_B = 1/2 (b2.c3 - b3.c2, b3.c1 - b1.c3, b1.c2 - b2.c1), with b_i the body axes and c_i
the commanded axes in ECI (the skew part of C_BC = C_BI C_CI^T; exact to first order,
saturating as sin for large errors).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hylaunch.errors import InputError


def body_axes_I(q0: float, q1: float, q2: float, q3: float):
    """Rows of C_BI (body axes in ECI) of the scalar-first quaternion q_BI."""
    a, b, c, d = q0, q1, q2, q3
    r1 = (a * a + b * b - c * c - d * d, 2.0 * (b * c + a * d), 2.0 * (b * d - a * c))
    r2 = (2.0 * (b * c - a * d), a * a - b * b + c * c - d * d, 2.0 * (c * d + a * b))
    r3 = (2.0 * (b * d + a * c), 2.0 * (c * d - a * b), a * a - b * b - c * c + d * d)
    return r1, r2, r3


def commanded_axes(d, s):
    """Commanded frame (c1, c2, c3) in ECI: c1 = d, c2 = s made normal to d, c3 = c1 x c2."""
    k = s[0] * d[0] + s[1] * d[1] + s[2] * d[2]
    y = (s[0] - k * d[0], s[1] - k * d[1], s[2] - k * d[2])
    n = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    y = (y[0] / n, y[1] / n, y[2] / n)
    z = (d[1] * y[2] - d[2] * y[1], d[2] * y[0] - d[0] * y[2], d[0] * y[1] - d[1] * y[0])
    return d, y, z


def _dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def attitude_error(b, c) -> tuple[float, float, float]:
    """Small-rotation attitude error of body axes ``b`` from commanded axes ``c`` [rad]."""
    b1, b2, b3 = b
    c1, c2, c3 = c
    return (
        0.5 * (_dot(b2, c3) - _dot(b3, c2)),
        0.5 * (_dot(b3, c1) - _dot(b1, c3)),
        0.5 * (_dot(b1, c2) - _dot(b2, c1)),
    )


@dataclass(frozen=True)
class IdealAttitudeLoop:
    """Computed-torque attitude loop (perfect actuators).

    Parameters
    ----------
    natural_frequency_rad_s : wn of the error dynamics [rad/s]
    damping : zeta of the error dynamics [-]
    """

    natural_frequency_rad_s: float = 4.0
    damping: float = 0.9

    def __post_init__(self) -> None:
        if not self.natural_frequency_rad_s > 0.0:
            raise InputError(
                f"guidance.attitude_natural_frequency_rad_s = {self.natural_frequency_rad_s!r}"
                " rad/s: must be > 0 rad/s"
            )
        if not self.damping > 0.0:
            raise InputError(f"guidance.attitude_damping = {self.damping!r}: must be > 0")

    def total_moment(self, x, mp, d_I, s_I, w_I) -> tuple[tuple[float, float, float], tuple]:
        """Moment about the cg [N m] (body axes) that gives the demanded angular
        acceleration, and the attitude error phi_B [rad].

        Parameters
        ----------
        x : state (quaternion and body rates are read)
        mp : the vehicle's :class:`~hylaunch.dynamics.model.MassProperties` at this instant
        d_I, s_I, w_I : commanded body x axis, starboard reference and inertial rate (ECI)
        """
        b = body_axes_I(x.item(6), x.item(7), x.item(8), x.item(9))
        c = commanded_axes(d_I, s_I)
        ex, ey, ez = attitude_error(b, c)
        wc = (_dot(b[0], w_I), _dot(b[1], w_I), _dot(b[2], w_I))
        p, q, r = x.item(10), x.item(11), x.item(12)
        wn, z = self.natural_frequency_rad_s, self.damping
        k1, k2 = wn * wn, 2.0 * z * wn
        ax = -k1 * ex - k2 * (p - wc[0])
        ay = -k1 * ey - k2 * (q - wc[1])
        az = -k1 * ez - k2 * (r - wc[2])
        (i11, i12, i13), (i21, i22, i23), (i31, i32, i33) = mp.inertia_B
        (d11, d12, d13), (d21, d22, d23), (d31, d32, d33) = mp.inertia_rate_B
        hx = i11 * p + i12 * q + i13 * r
        hy = i21 * p + i22 * q + i23 * r
        hz = i31 * p + i32 * q + i33 * r
        mx = i11 * ax + i12 * ay + i13 * az + (q * hz - r * hy) + d11 * p + d12 * q + d13 * r
        my = i21 * ax + i22 * ay + i23 * az + (r * hx - p * hz) + d21 * p + d22 * q + d23 * r
        mz = i31 * ax + i32 * ay + i33 * az + (p * hy - q * hx) + d31 * p + d32 * q + d33 * r
        mdot = mp.mdot_kg_s
        if mdot != 0.0:
            ne, cg = mp.nozzle_exit_B, mp.cg_B
            rx, ry, rz = ne[0] - cg[0], ne[1] - cg[1], ne[2] - cg[2]
            # w x r_e, then r_e x (w x r_e)
            ux, uy, uz = q * rz - r * ry, r * rx - p * rz, p * ry - q * rx
            mx += mdot * (ry * uz - rz * uy)
            my += mdot * (rz * ux - rx * uz)
            mz += mdot * (rx * uy - ry * ux)
        return (mx, my, mz), (ex, ey, ez)
