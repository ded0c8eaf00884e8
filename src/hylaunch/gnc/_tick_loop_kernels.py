"""Compiled (numba) stretch of a closed-loop flight between two guidance ticks: the
Dormand-Prince steps of the launcher plant, the event signs, and at every autopilot tick
the true-state navigation read, the held steering (:func:`hermite_turn`), the air data,
the autopilot law (:func:`hylaunch.gnc._fsw_kernels.tick_kernel`: gains, PID, allocation,
servos, PWM), the RCS propellant book-keeping and the new held actuator command, all in
one call.

The loop is :func:`hylaunch.dynamics.simulate.simulate`'s iteration, operation for
operation, and the tick is ``FlightSoftware._autopilot`` with ``_core_compiled``
(:mod:`hylaunch.gnc.fsw_autopilot`), for a phase with the true-state navigation at the
autopilot rate, no command shaping after an ignition and no throttle. An iteration is
committed (the state written back, its output sample and tick row kept) only when it
completes; the kernel returns, with the state as it was at the top of an iteration, when
the next step would end at the end time or an arm time (``DONE``), after a step ending at a
guidance tick (``TAIL``: the step is taken and kept, Python ticks the components), or when
anything in the iteration is outside this compiled form (``PYTHON``: an irregular plant
stage, a step budget or step-size check that would fail, an event changing sign, a tick the
gain schedule has no compiled answer for): Python then takes that iteration on its own
path, so errors, events and partial trajectories are those of the Python loop. The flight-
software glue is :mod:`hylaunch.gnc.fsw_tickloop`.

Layouts: loop floats ``F_*``, loop integers ``I_*``, the flight software's state ``S_*``,
the phase constants ``Q_*``, a held steering ``G_*``, a tick row ``R_*``.
"""

from __future__ import annotations

import math

import numpy as np

from hylaunch.dynamics._dopri_kernels import _jit
from hylaunch.dynamics._fast_kernels import _conditions_c
from hylaunch.dynamics._loop_kernels import _crossed_c, _event_g_c, _new_step_size_c
from hylaunch.gnc import _fsw_kernels as fk
from hylaunch.gnc._guidance_kernels import _max2, _min2
from hylaunch.vehicle import _launcher_kernels as lk

DONE, PYTHON, TAIL = 0, 2, 3

# loop floats (fs)
(F_T, F_H, F_ERR_PREV, F_T_END, F_MAX_STEP, F_ATOL, F_RTOL, F_T0, F_GRACE, F_RATE,
 F_FLOOR, F_NEXT_NAV, F_NEXT_G, F_NEXT_AP, F_DT_NAV, F_DT_AP, F_ARM, F_H_TRY,
 F_ERR) = range(19)  # fmt: skip
N_F = 19
# loop integers (iv)
I_STEPS, I_REJECTED, I_BUDGET, I_NOUT, I_NTICK = range(5)
N_I = 5
# flight-software state (sv): integral, saturation flags, last direction used, servos,
# held vane command, PWM carry, held RCS torque, held ullage thrust, RCS propellant used
# at t_rcs and its flow, throttle
(S_INT, S_SAT, S_HASLAST, S_LAST, S_SERVO, S_DCMD, S_CARRY, S_RCS, S_ULL, S_USED, S_TRCS,
 S_FLOW, S_THR) = (0, 3, 6, 7, 10, 18, 22, 25, 28, 29, 30, 31, 32)  # fmt: skip
N_S = 33
# phase constants (qc)
(Q_T, Q_DELAY, Q_BURN, Q_TMS, Q_TS0, Q_HASEST, Q_EST_T, Q_EST_TAU, Q_EST_FLOW, Q_RCS_KG,
 Q_RMAX, Q_ULLAGE, Q_ULL_N, Q_ISP, Q_G0, Q_HASV, Q_HW, Q_TSTEER) = (
    0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 13, 14, 15, 16, 17, 18, 19)  # fmt: skip
N_Q = 20
# held steering (st): PEG flag, segment flag, t_ref, d, s, w, segment end (t1, d1, w1);
# with a PEG solution: its t_ref, lam (in d) and lamdot (in w)
G_PEG, G_SEG, G_TREF, G_D, G_S, G_W, G_T1, G_D1, G_W1 = 0, 1, 2, 3, 6, 9, 12, 13, 16
N_G = 19
# tick row: sample index, tick time, the state read, the tick kernel's outputs, then the
# tick's own values
(R_SAMPLE, R_T, R_X, R_O, R_USED, R_FLOW, R_ULL, R_EMPTY, R_QBAR, R_ALPHA, R_BETA,
 R_RCS_PREV, R_ULL_PREV, R_THR) = (
    0, 1, 2, 16, 16 + fk.N_O, 17 + fk.N_O, 18 + fk.N_O, 19 + fk.N_O, 20 + fk.N_O,
    21 + fk.N_O, 22 + fk.N_O, 23 + fk.N_O, 26 + fk.N_O, 27 + fk.N_O)  # fmt: skip
N_R = 28 + fk.N_O


@_jit
def hermite_turn(a0x, a0y, a0z, b0x, b0y, b0z, a1x, a1y, a1z, b1x, b1y, b1z, T, tau_s):
    """:func:`hylaunch.gnc.fsw_guidance.hermite_turn` (the same operations in the same
    order): direction and rate at tau_s into a turn of T from (d0, w0) to (d1, w1)
    (cubic Hermite interpolation, Burden & Faires, *Numerical Analysis*, sec. 3.5)."""
    s = _min2(_max2(tau_s / T, 0.0), 1.0)
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    g00, g10, g01, g11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    u0x, u0y, u0z = b0y * a0z - b0z * a0y, b0z * a0x - b0x * a0z, b0x * a0y - b0y * a0x
    u1x, u1y, u1z = b1y * a1z - b1z * a1y, b1z * a1x - b1x * a1z, b1x * a1y - b1y * a1x
    h10T, h11T = h10 * T, h11 * T
    px = h00 * a0x + h10T * u0x + h01 * a1x + h11T * u1x
    py = h00 * a0y + h10T * u0y + h01 * a1y + h11T * u1y
    pz = h00 * a0z + h10T * u0z + h01 * a1z + h11T * u1z
    qx = (g00 * a0x + g01 * a1x) / T + g10 * u0x + g11 * u1x
    qy = (g00 * a0y + g01 * a1y) / T + g10 * u0y + g11 * u1y
    qz = (g00 * a0z + g01 * a1z) / T + g10 * u0z + g11 * u1z
    n = math.sqrt(px * px + py * py + pz * pz)
    dx, dy, dz = px / n, py / n, pz / n
    k = dx * qx + dy * qy + dz * qz
    ex, ey, ez = (qx - k * dx) / n, (qy - k * dy) / n, (qz - k * dz) / n
    along = (1.0 - s) * (b0x * a0x + b0y * a0y + b0z * a0z) + s * (
        b1x * a1x + b1y * a1y + b1z * a1z
    )
    w0 = dy * ez - dz * ey + along * dx
    w1 = dz * ex - dx * ez + along * dy
    w2 = dx * ey - dy * ex + along * dz
    return dx, dy, dz, w0, w1, w2


@_jit
def peg_direction(lx, ly, lz, kx, ky, kz, dt):
    """Direction and rate of a PEG solution dt [s] after its reference time:
    d = unit(lam + lamdot dt), w = d x dd/dt (:func:`hylaunch.gnc.peg_adapter.steering`,
    the same operations in the same order; the linear-tangent steering of PEG, Jaggers,
    AIAA 1977-1051)."""
    px, py, pz = lx + kx * dt, ly + ky * dt, lz + kz * dt
    pn = math.sqrt(px * px + py * py + pz * pz)
    ux, uy, uz = px / pn, py / pn, pz / pn
    c = ux * kx + uy * ky + uz * kz
    ax, ay, az = (kx - c * ux) / pn, (ky - c * uy) / pn, (kz - c * uz) / pn
    return ux, uy, uz, uy * az - uz * ay, uz * ax - ux * az, ux * ay - uy * ax


@_jit
def steering_at(st, t, out):
    """``Steering.at`` of a held steering (layout ``G_*``; a PEG solution's lam and lamdot
    in the d and w slots) into out (9,): direction d_I, starboard s_I, rate w_I at t [s]."""
    t0 = st[G_TREF]
    if st[G_PEG] > 0.5:
        r = peg_direction(st[G_D], st[G_D + 1], st[G_D + 2], st[G_W], st[G_W + 1],
                          st[G_W + 2], t - t0)  # fmt: skip
        out[0], out[1], out[2] = r[0], r[1], r[2]
        out[3], out[4], out[5] = st[G_S], st[G_S + 1], st[G_S + 2]
        out[6], out[7], out[8] = r[3], r[4], r[5]
        return
    d0, d1, d2 = st[G_D], st[G_D + 1], st[G_D + 2]
    wx, wy, wz = st[G_W], st[G_W + 1], st[G_W + 2]
    out[3], out[4], out[5] = st[G_S], st[G_S + 1], st[G_S + 2]
    if st[G_SEG] > 0.5:
        t1 = st[G_T1]
        if t < t1:
            r = hermite_turn(d0, d1, d2, wx, wy, wz, st[G_D1], st[G_D1 + 1], st[G_D1 + 2],
                             st[G_W1], st[G_W1 + 1], st[G_W1 + 2], t1 - t0, t - t0)  # fmt: skip
            out[0], out[1], out[2] = r[0], r[1], r[2]
            out[6], out[7], out[8] = r[3], r[4], r[5]
            return
        t0 = t1
        d0, d1, d2 = st[G_D1], st[G_D1 + 1], st[G_D1 + 2]
        wx, wy, wz = st[G_W1], st[G_W1 + 1], st[G_W1 + 2]
    dt = t - t0
    c0, c1, c2 = wy * d2 - wz * d1, wz * d0 - wx * d2, wx * d1 - wy * d0
    a0, a1, a2 = d0 + c0 * dt, d1 + c1 * dt, d2 + c2 * dt
    n = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    out[0], out[1], out[2] = a0 / n, a1 / n, a2 / n
    out[6], out[7], out[8] = wx, wy, wz


@_jit
def _tick(t, x, sv, qc, st_a, st_b, kk, cs, rec, mas, grid, rows, cdc_s, ds, ep, at, wt,
          cv, row):  # fmt: skip
    """One autopilot tick at (t, x) (x: the navigated state): updates sv and cv in place,
    fills row; returns (status, tau, dl): status 1 when the tick has no compiled form
    here."""
    no = np.zeros(1)
    nd = np.zeros((1, 4))
    st = st_a if t >= qc[Q_TSTEER] else st_b
    sd = np.empty(9)
    steering_at(st, t, sd)
    stc, cd = _conditions_c(t, x, ep, at, wt)
    if stc != 0:
        return 1, no, nd
    qbar, mach, vair, p_amb = cd[55], cd[44], cd[43], cd[46]
    if qc[Q_BURN] > 0.5:
        if qc[Q_HASEST] > 0.5 and not qc[Q_EST_T] > t:
            tm = qc[Q_EST_TAU] + qc[Q_EST_FLOW] * (t - qc[Q_EST_T])
        else:
            tm = qc[Q_TMS] + (t - qc[Q_TS0])
    else:
        tm = -1.0
    used = sv[S_USED] + sv[S_FLOW] * _max2(0.0, t - sv[S_TRCS])
    empty = used >= qc[Q_RCS_KG]
    T, delay = qc[Q_T], qc[Q_DELAY]
    u = np.empty(fk.N_U)
    for j in range(8):
        u[fk.U_Q + j] = x[6 + j]
    for j in range(3):
        u[fk.U_D + j] = sd[j]
        u[fk.U_S + j] = sd[3 + j]
        u[fk.U_W + j] = sd[6 + j]
        u[fk.U_LAST + j] = sv[S_LAST + j]
        u[fk.U_INT + j] = sv[S_INT + j]
        u[fk.U_SATP + j] = sv[S_SAT + j]
        u[fk.U_RMAX + j] = 0.0 if empty else qc[Q_RMAX + j]
        u[fk.U_CARRY + j] = sv[S_CARRY + j]
    u[fk.U_SLEW] = 1.0
    u[fk.U_HASLAST] = sv[S_HASLAST]
    u[fk.U_TM], u[fk.U_QBAR], u[fk.U_MACH], u[fk.U_V], u[fk.U_P] = tm, qbar, mach, vair, p_amb
    for j in range(8):
        u[fk.U_SERVO + j] = sv[S_SERVO + j]
    for j in range(4):
        u[fk.U_OLD + j] = sv[S_DCMD + j]
    o = fk.tick_kernel(u, kk, cs, rec, mas, grid, rows, cdc_s, ds)
    if o[fk.O_STATUS] != 0.0:
        return 1, no, nd
    ull = qc[Q_ULL_N] if (qc[Q_ULLAGE] > 0.5 and not empty) else 0.0
    ull_prop = ull * T / (qc[Q_ISP] * qc[Q_G0])
    flow_new = (o[fk.O_PROP] + ull_prop) / T
    flow = (sv[S_FLOW] * delay + flow_new * (T - delay)) / T
    # the tick's row (before the state moves on)
    row[R_T] = t
    for j in range(14):
        row[R_X + j] = x[j]
    for j in range(fk.N_O):
        row[R_O + j] = o[j]
    row[R_USED], row[R_FLOW], row[R_ULL] = used, flow, ull
    row[R_EMPTY] = 1.0 if empty else 0.0
    row[R_QBAR], row[R_ALPHA], row[R_BETA] = qbar, cd[53], cd[54]
    for j in range(3):
        row[R_RCS_PREV + j] = sv[S_RCS + j]
    row[R_ULL_PREV], row[R_THR] = sv[S_ULL], sv[S_THR]
    # the held command the plant sees from here (launcher_compiled._command_arrays)
    nt = int(o[fk.O_NT])
    tau = np.empty(nt)
    dl = np.empty((nt, 4))
    for j in range(nt):
        tau[j] = o[fk.O_TAU + j]
        for i in range(4):
            dl[j, i] = o[fk.O_DEF + 4 * j + i]
    cv[lk.C_MFLOW] = flow
    if qc[Q_HW] > 0.5:
        cv[lk.C_ACT] = 1.0
        cv[lk.C_T0], cv[lk.C_TSW] = t, t + delay
        for j in range(3):
            cv[lk.C_RP + j] = sv[S_RCS + j]
            cv[lk.C_RN + j] = o[fk.O_MEAN + j]
        cv[lk.C_UP], cv[lk.C_UN] = sv[S_ULL], ull
        cv[lk.C_TH0], cv[lk.C_TH1] = sv[S_THR], sv[S_THR]
        cv[lk.C_PER] = T
    else:
        tau, dl = no, nd
    # the flight software's state after the tick
    for j in range(3):
        sv[S_LAST + j] = o[fk.O_D + j]
        sv[S_INT + j] = o[fk.O_INT + j]
        sv[S_SAT + j] = 1.0 if o[fk.O_AL + 13 + j] > 0.5 else 0.0
        sv[S_CARRY + j] = o[fk.O_CARRY + j]
        sv[S_RCS + j] = o[fk.O_MEAN + j]
    sv[S_HASLAST] = 1.0
    for j in range(8):
        sv[S_SERVO + j] = o[fk.O_END + j]
    for j in range(4):
        sv[S_DCMD + j] = o[fk.O_AL + j] if qc[Q_HASV] > 0.5 else 0.0
    sv[S_ULL] = ull
    sv[S_USED], sv[S_TRCS], sv[S_FLOW] = used, t, flow
    return 0, tau, dl


@_jit
def tick(t, x, sv, qc, st_a, st_b, kk, cs, rec, mas, grid, rows, cdc_s, ds, ep, at, wt, cv,
         row):  # fmt: skip
    """One autopilot tick (:func:`_tick`) on its own; returns the status (0: row filled)."""
    st, _, _ = _tick(t, x, sv, qc, st_a, st_b, kk, cs, rec, mas, grid, rows, cdc_s, ds, ep, at,
                     wt, cv, row)  # fmt: skip
    return st


@_jit
def _commit_step(nout, t1, y1, xn, fn, n1, tbuf, xbuf, x, f0, iv, g_prev, g_new, n, n_ev):
    """Keep an accepted step: its sample (t1, y1) in the buffers, the normalised state xn
    and its derivative fn as the next step's start, the step count n1 and the event values."""
    tbuf[nout] = t1
    for j in range(n):
        xbuf[nout, j] = y1[j]
        x[j] = xn[j]
        f0[j] = fn[j]
    iv[I_NOUT] = nout + 1
    iv[I_STEPS] = n1
    for i in range(n_ev):
        g_prev[i] = g_new[i]


@_jit
def run_ticks(x, f0, fs, iv, sv, qc, st_a, st_b, kk, cs, rec, mas, grid, rows, cdc_s, ds,
              ev_kind, ev_p, ev_dir, armed, g_prev, cv, tau, dl, ep, at, wt, lp, mt, mm, ag,
              ar, vd, fkn, cdc, tbuf, xbuf, rows_out, k, y1, g_new):  # fmt: skip
    """Fly from the loop state (fs, iv, x, f0, g_prev) and the flight software's state
    (sv) until Python must take over (module docstring); every argument that changes is
    advanced in place, iteration by iteration. Output samples go to tbuf / xbuf, tick rows
    to rows_out. Returns the code (``DONE``, ``PYTHON`` or ``TAIL``: then the step's size
    and error are in fs[F_H_TRY], fs[F_ERR])."""
    n = x.shape[0]
    n_ev = ev_kind.shape[0]
    cap, cap_r = tbuf.shape[0], rows_out.shape[0]
    t_end = fs[F_T_END]
    xn = np.empty(n)
    fn = np.empty(n)
    svn = np.empty(sv.shape[0])
    cvn = np.empty(cv.shape[0])
    while True:
        t = fs[F_T]
        h = fs[F_H]
        nout, ntick = iv[I_NOUT], iv[I_NTICK]
        if nout + 1 > cap or ntick + 1 > cap_r:
            return DONE
        # simulate(): t_stop = min(t_end, the components' next ticks, the next arm time)
        t_stop = _min2(_min2(_min2(t_end, fs[F_NEXT_NAV]), fs[F_NEXT_G]), fs[F_NEXT_AP])
        t_stop = _min2(t_stop, fs[F_ARM])
        margin = 1e-9 * max(1.0, abs(t_stop))
        if ((t_stop != fs[F_NEXT_AP] and t_stop != fs[F_NEXT_G])
                or fs[F_ARM] - t_stop <= margin or t_end - t_stop <= margin):  # fmt: skip
            return DONE
        h_try = _min2(_min2(h, fs[F_MAX_STEP]), t_stop - t)
        if t_stop - t - h_try < 1e-10 * max(1.0, abs(t)):
            h_try = t_stop - t
        err, st = lk.dopri_kernel(t, x, f0, h_try, fs[F_ATOL], fs[F_RTOL], k, y1, ep, at, wt,
                                  lp, mt, mm, ag, ar, vd, fkn, cdc, cv, tau, dl)  # fmt: skip
        if st != 0:
            return PYTHON
        n1 = iv[I_STEPS] + 1
        if n1 > iv[I_BUDGET] or n1 > fs[F_GRACE] + fs[F_RATE] * (t - fs[F_T0]):
            return PYTHON
        if not math.isfinite(err):
            return PYTHON
        if err > 1.0:
            h_new = _new_step_size_c(h_try, err, fs[F_ERR_PREV], False, 4)
            if h_new < fs[F_FLOOR] * max(1.0, abs(t), t_end - fs[F_T0]):
                return PYTHON
            iv[I_STEPS] = n1
            iv[I_REJECTED] = 1
            fs[F_H] = h_new
            continue
        t1 = t + h_try
        for i in range(n_ev):
            g_new[i] = _event_g_c(ev_kind[i], ev_p[i], t1, y1, ep)
            if armed[i] != 0 and _crossed_c(ev_dir[i], g_prev[i], g_new[i]):
                return PYTHON
        for j in range(n):
            xn[j] = y1[j]
            fn[j] = k[6, j]
        q0, q1, q2, q3 = xn[6], xn[7], xn[8], xn[9]
        qn = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
        xn[6], xn[7], xn[8], xn[9] = q0 / qn, q1 / qn, q2 / qn, q3 / qn
        tol_t = 1e-12 * max(1.0, abs(t1))
        due_nav = t1 >= fs[F_NEXT_NAV] - tol_t
        due_ap = t1 >= fs[F_NEXT_AP] - tol_t
        if t1 >= fs[F_NEXT_G] - tol_t:
            # the guidance ticks at the step's end: the step is committed, the components'
            # ticks, f0 and the step-size update are Python's (h, the rejected flag and
            # err_prev stay those of the top of the iteration)
            _commit_step(nout, t1, y1, xn, fn, n1, tbuf, xbuf, x, f0, iv, g_prev, g_new, n, n_ev)
            fs[F_T] = t1
            fs[F_H_TRY], fs[F_ERR] = h_try, err
            return TAIL
        if due_nav != due_ap:
            return PYTHON
        ticked = False
        tau_n, dl_n = tau, dl
        if due_ap:
            for j in range(sv.shape[0]):
                svn[j] = sv[j]
            for j in range(cv.shape[0]):
                cvn[j] = cv[j]
            row = rows_out[ntick]
            stt, tau_n, dl_n = _tick(t1, xn, svn, qc, st_a, st_b, kk, cs, rec, mas, grid,
                                     rows, cdc_s, ds, ep, at, wt, cvn, row)  # fmt: skip
            if stt != 0:
                return PYTHON
            st2 = lk.rhs_kernel(t1, xn, fn, ep, at, wt, lp, mt, mm, ag, ar, vd, fkn, cdc, cvn,
                                tau_n, dl_n)  # fmt: skip
            if st2 != 0:
                return PYTHON
            for j in range(n):
                if not math.isfinite(fn[j]):
                    return PYTHON
            row[R_SAMPLE] = nout
            ticked = True
        # commit the iteration
        _commit_step(nout, t1, y1, xn, fn, n1, tbuf, xbuf, x, f0, iv, g_prev, g_new, n, n_ev)
        if ticked:
            for j in range(sv.shape[0]):
                sv[j] = svn[j]
            for j in range(cv.shape[0]):
                cv[j] = cvn[j]
            tau = tau_n
            dl = dl_n
            iv[I_NTICK] = ntick + 1
            fs[F_NEXT_NAV] += fs[F_DT_NAV]
            fs[F_NEXT_AP] += fs[F_DT_AP]
        h_new = _new_step_size_c(h_try, err, fs[F_ERR_PREV], iv[I_REJECTED] != 0, 4)
        fs[F_ERR_PREV] = _max2(err, 1e-4)
        iv[I_REJECTED] = 0
        fs[F_H] = _max2(h_new, h) if h_try < h else h_new
        fs[F_T] = t1
