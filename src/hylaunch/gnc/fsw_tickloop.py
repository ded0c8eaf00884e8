"""The flight software's autopilot ticks between two guidance ticks in one compiled call.

:class:`TickLoop` hands a stretch of a phase flown by
:class:`~hylaunch.gnc.flight_software.FlightSoftware` to
:func:`hylaunch.gnc._tick_loop_kernels.run_ticks` (plant steps, event signs, navigation
read, steering, air data, autopilot law, actuator command, one call) and brings its
results back: the loop state of :func:`hylaunch.dynamics.simulate.simulate`, the output
samples with the commands mapping in force at each, and for every tick the flight
software's state, its held :class:`~hylaunch.vehicle.actuator_command.ActuatorCommand` and
its log row, exactly as the Python ticks set them. Events without a compiled form are
evaluated afterwards at every sample of the stretch, in order; if one changes sign there
the stretch is discarded and the Python loop flies that guidance period itself.

Used when the phase has the true-state navigation at the autopilot rate, the launcher's
compiled plant, events with compiled forms over a round planet (others evaluated as
above) and ``SimOptions.compiled``; a stretch is not flown compiled in the command
shaping after an ignition or on a throttleable stage, and the kernel returns to Python
wherever the Python loop must see an iteration (module docstring of the kernels).
The rail, when the phase has one, is the plant's (its phase is held over a stretch).
"""

from __future__ import annotations

import math

import numpy as np

from hylaunch.dynamics.events import crossed
from hylaunch.gnc import _fsw_kernels as fk
from hylaunch.gnc import _tick_loop_kernels as tk
from hylaunch.gnc.navigation.interface import NavEstimate, TrueStateNavigation
from hylaunch.vehicle import _launcher_kernels as lk
from hylaunch.vehicle import actuators as act
from hylaunch.vehicle.actuator_command import ActuatorCommand

BUFFER_SAMPLES = 64
#: fly the stretches compiled (False: every tick on the Python path, the reference)
ENABLED = True


_STEERINGS: dict = {}  # id: (Steering, its array), the last few (Steering is immutable)


def _steering_array(st) -> np.ndarray:
    """A held :class:`~hylaunch.gnc.fsw_guidance.Steering` as the kernel's ``G_*`` layout."""
    hit = _STEERINGS.get(id(st))
    if hit is not None and hit[0] is st:
        return hit[1]
    a = _steering_new(st)
    if len(_STEERINGS) >= 8:
        _STEERINGS.clear()
    _STEERINGS[id(st)] = (st, a)
    return a


def _steering_new(st) -> np.ndarray:
    a = np.zeros(tk.N_G)
    a[tk.G_S : tk.G_S + 3] = st.s_I
    if st.peg is not None:  # Steering.at: the solution's direction, the held starboard
        sol = st.peg
        a[tk.G_PEG], a[tk.G_TREF] = 1.0, sol.t_ref_s
        a[tk.G_D : tk.G_D + 3] = sol.lam
        a[tk.G_W : tk.G_W + 3] = sol.lamdot
        return a
    a[tk.G_TREF] = st.t_ref_s
    a[tk.G_D : tk.G_D + 3] = st.d_I
    a[tk.G_W : tk.G_W + 3] = st.w_I
    if st.seg is not None:
        t1, d1, w1 = st.seg
        a[tk.G_SEG] = 1.0
        a[tk.G_T1] = t1
        a[tk.G_D1 : tk.G_D1 + 3] = d1
        a[tk.G_W1 : tk.G_W1 + 3] = w1
    return a


class TickLoop:
    """The compiled stretches of one ``simulate()`` call of a flight-software phase.

    Parameters
    ----------
    fsw : the flight software
    components : the phase's components (true-state navigation, guidance, autopilot)
    fast : the launcher's compiled plant
        (:class:`~hylaunch.vehicle.launcher_compiled.LauncherFastPath`)
    events, event_values : the run's events and its ``_EventValues`` (compiled forms)
    env : environment; options : the run's SimOptions
    budget, rate, grace, floor_rel : the run bounds of ``simulate()``
    """

    def __init__(self, fsw, components, fast, events, event_values, env, options, budget,
                 rate, grace, floor_rel) -> None:  # fmt: skip
        self.fsw, self.env, self.evs = fsw, env, list(events)
        self._fast = fast
        self._idx = tuple(range(3))
        self._dt = [1.0 / c.rate_hz for c in components]
        ev = event_values
        self._kind, self._p, self._py = ev._kind, ev._p, list(ev._py)
        self._dir = np.array([e.direction for e in self.evs], dtype=np.int64)
        fs = np.zeros(tk.N_F)
        fs[tk.F_T_END], fs[tk.F_MAX_STEP] = options.t_end_s, options.max_step_s
        fs[tk.F_ATOL], fs[tk.F_RTOL], fs[tk.F_T0] = options.atol, options.rtol, options.t0_s
        fs[tk.F_GRACE], fs[tk.F_RATE], fs[tk.F_FLOOR] = grace, rate, floor_rel
        fs[tk.F_DT_NAV], fs[tk.F_DT_AP] = self._dt[0], self._dt[2]
        self._fs0, self._budget, self._t_end = fs, budget, options.t_end_s
        self._off = None  # the guidance tick before which the Python loop flies
        self._tbuf = np.empty(BUFFER_SAMPLES)
        self._xbuf = np.empty((BUFFER_SAMPLES, 14))
        self._rows = np.empty((BUFFER_SAMPLES, tk.N_R))
        self._k = np.empty((7, 14))
        self._y1 = np.empty(14)
        self._g = np.empty(len(self.evs))

    @staticmethod
    def make(fsw, components, fast, events, event_values, env, options, rail_dir, budget,
             rate, grace, floor_rel):  # fmt: skip
        """The TickLoop of a run, or None when it has no compiled form."""
        from hylaunch.vehicle.launcher_compiled import LauncherFastPath

        if not (ENABLED and fk.ENABLED and isinstance(fast, LauncherFastPath)):
            return None
        names = [c.name for c in components]
        if len(components) != 3 or names[1:] != ["guidance", "autopilot"]:
            return None
        nav = components[0]
        if type(nav) is not TrueStateNavigation or nav.rate_hz != components[2].rate_hz:
            return None
        if event_values._ep is None or options.output_step_s:
            return None
        return TickLoop(fsw, components, fast, events, event_values, env, options, budget,
                        rate, grace, floor_rel)  # fmt: skip

    def advance(self, ls, next_tick: list, state: dict, ts: list, xs: list, cmds: list):
        """Fly the compiled stretch from the loop state ``ls`` (a
        :class:`~hylaunch.dynamics.fastloop.LoopState`, updated) with ``next_tick`` (the
        components' next tick times, updated), appending the output samples to ts / xs /
        cmds and setting ``state["cmd"]``. Returns None when nothing was flown (the Python
        loop takes the next iteration), () when the stretch stops at the top of an
        iteration, (h_try, error) of its last step when that step ends at a guidance tick
        and the components' ticks and the step-size update are left to the caller."""
        t = ls.t
        n_nav, n_g, n_ap = next_tick
        arm = ls.arm_times[0] if ls.arm_times else math.inf
        t_stop = min(self._t_end, n_nav, n_g, n_ap, arm)
        margin = 1e-9 * max(1.0, abs(t_stop))
        if ((t_stop != n_ap and t_stop != n_g) or arm - t_stop <= margin
                or self._t_end - t_stop <= margin or self._off == n_g):  # fmt: skip
            return None
        ph = phase_constants(self.fsw, t, self._fast._hardware)
        if ph is None:
            return None
        (kk, arrays, ds), qc, has_v, delay, T = ph
        cur = state["cmd"]
        ca = self._fast.commands(cur)
        if ca is None:
            return None
        f = self.fsw
        cv = np.array(ca[0], dtype=float)
        fs = self._fs0.copy()
        fs[tk.F_T], fs[tk.F_H], fs[tk.F_ERR_PREV] = t, ls.h, ls.err_prev
        fs[tk.F_NEXT_NAV], fs[tk.F_NEXT_G], fs[tk.F_NEXT_AP], fs[tk.F_ARM] = n_nav, n_g, n_ap, arm
        iv = np.array([ls.n_steps, int(ls.rejected), self._budget, 0, 0], dtype=np.int64)
        x = np.array(ls.x, dtype=float)
        f0 = np.array(ls.f0, dtype=float)
        sv = fsw_state(f)
        armed = np.array(ls.armed, dtype=np.int64)
        armed[self._py] = 0  # evaluated in Python after the stretch
        g_prev = np.array(ls.g_prev, dtype=float)
        fa = self._fast._args
        cs, rec, mas, grid, rows, cdc_s = arrays
        code = tk.run_ticks(
            x, f0, fs, iv, sv, qc, _steering_array(f.steer), _steering_array(f.steer_prev),
            kk, cs, rec, mas, grid, rows, cdc_s, ds, self._kind, self._p, self._dir, armed,
            g_prev, cv, np.ascontiguousarray(ca[1], dtype=float),
            np.ascontiguousarray(ca[2], dtype=float), *fa, self._tbuf, self._xbuf, self._rows,
            self._k, self._y1, self._g,
        )  # fmt: skip
        n, m = int(iv[tk.I_NOUT]), int(iv[tk.I_NTICK])
        if n == 0:
            return None
        tb = self._tbuf[:n].tolist()
        gp = g_prev.tolist()
        env = self.env
        for i in self._py:  # events without a compiled form, at every sample in order
            ev, g0 = self.evs[i], ls.g_prev[i]
            for j in range(n):
                g1 = ev.function(tb[j], self._xbuf[j], env)
                if ls.armed[i] and g0 != 0.0 and not g0 * g1 > 0.0 and crossed(ev, g0, g1):
                    self._off = n_g  # discarded: Python flies this guidance period
                    return None
                g0 = g1
            gp[i] = g0
        ls.t, ls.x, ls.f0 = float(fs[tk.F_T]), x, f0
        ls.h, ls.err_prev = float(fs[tk.F_H]), float(fs[tk.F_ERR_PREV])
        ls.rejected, ls.n_steps = bool(iv[tk.I_REJECTED]), int(iv[tk.I_STEPS])
        ls.g_prev = gp
        next_tick[0], next_tick[2] = float(fs[tk.F_NEXT_NAV]), float(fs[tk.F_NEXT_AP])
        ts.extend(tb)
        xs.append(self._xbuf[:n].copy() if n > 1 else self._xbuf[0].copy())
        rows_l = self._rows[:m].tolist()
        ri = 0
        for j in range(n):
            if ri < m and rows_l[ri][tk.R_SAMPLE] == j:
                v = rows_l[ri]
                xv = v[tk.R_X : tk.R_X + 13]
                nav = NavEstimate(
                    v[tk.R_T],
                    (xv[0], xv[1], xv[2]),
                    (xv[3], xv[4], xv[5]),
                    (xv[6], xv[7], xv[8], xv[9]),
                    (xv[10], xv[11], xv[12]),
                )
                cmd, flow = replay(f, v, has_v, delay, T)
                # the navigation's output, then the autopilot's (simulate()'s merges)
                cur = {**cur, "nav": nav, "act": cmd, "mass_flow_kg_s": flow}
                ri += 1
            cmds.append(cur)
        state["cmd"] = cur
        if code == tk.TAIL:
            return float(fs[tk.F_H_TRY]), float(fs[tk.F_ERR])
        return ()


def phase_constants(fsw, t: float, hardware: bool):
    """(tick constants, phase constants qc (layout ``Q_*``), vanes in the jet, delay [s],
    period [s]) of the flight software's current phase, or None when its tick has no
    compiled form (command shaping, a throttle, no compiled gain schedule); ``hardware``:
    the plant flies the held actuator command. The phase's part is kept while the phase
    lasts, the burn estimator's part while its last sample does."""
    f = fsw
    if f._ramp_from is not None or f.steer is None or f.steer_prev is None:
        return None
    sp, rcs, period = f.spec, f._rcs, f._period
    hit = getattr(f, "_tl_phase", None)
    if hit is None or not (hit[0] is sp and hit[1] is rcs and hit[2] == period
                           and hit[3] == hardware):  # fmt: skip
        hit = (sp, rcs, period, hardware, _phase_constants(f, hardware))
        f._tl_phase = hit
        f._tl_est = None
    out = hit[4]
    if out is None:
        return None
    qc = out[1]
    est = f._est
    if sp.burning and est is not None and est.samples:
        last = est.samples[-1]
        he = getattr(f, "_tl_est", None)
        if he is None or not (he[0] is est and he[1] is last and he[2] is est.scale):
            t_s = last[0]
            # motor_time at the sample's own time is its tau_eq (the flow term is zero)
            he = (est, last, est.scale, (1.0, t_s, f.motor_time(t_s), est.scale.flow))
            f._tl_est = he
        qc[tk.Q_HASEST], qc[tk.Q_EST_T], qc[tk.Q_EST_TAU], qc[tk.Q_EST_FLOW] = he[3]
    else:
        qc[tk.Q_HASEST] = 0.0
    qc[tk.Q_TSTEER] = f.t_steer
    return out


def _phase_constants(f, hardware: bool):
    sp, p = f.spec, f.p
    cfg = sp.cfg
    hw = p.hardware(cfg.stage)
    if hw is not None and hw.throttle is not None and sp.burning:
        return None
    vanes = hw.vanes if (hw is not None and sp.burning) else None
    T = f._period
    delay = min(p.computation_delay_s, T)
    kc = f._tick_constants(cfg, hw, vanes, delay, T)
    if kc is None:
        return None
    rcs = f._rcs
    qc = np.zeros(tk.N_Q)
    qc[tk.Q_T], qc[tk.Q_DELAY], qc[tk.Q_BURN] = T, delay, 1.0 if sp.burning else 0.0
    qc[tk.Q_TMS], qc[tk.Q_TS0] = sp.t_motor_start_s, sp.t_start_s
    qc[tk.Q_RCS_KG] = p.rcs_propellant_kg
    qc[tk.Q_RMAX : tk.Q_RMAX + 3] = rcs.max_torque_N_m
    qc[tk.Q_ULLAGE], qc[tk.Q_ULL_N] = 1.0 if sp.ullage else 0.0, p.ullage_thrust_N
    qc[tk.Q_ISP], qc[tk.Q_G0] = rcs.propellant.isp_s, act.G0
    qc[tk.Q_HASV] = 1.0 if vanes is not None else 0.0
    qc[tk.Q_HW] = 1.0 if hardware else 0.0
    return kc, qc, vanes is not None, delay, T


def fsw_state(fsw) -> np.ndarray:
    """The flight software's tick state as the kernel's ``S_*`` layout."""
    f = fsw
    last = getattr(f, "_d_used", None)
    sv = f.servo
    return np.array((
        *f.integral, *getattr(f, "_sat", (False, False, False)),
        0.0 if last is None else 1.0, *(last if last is not None else (0.0, 0.0, 0.0)),
        *sv[0], *sv[1], *sv[2], *sv[3], *f.delta_cmd, *f.rcs_carry, *f.rcs_cmd, f.ullage_cmd,
        f.rcs_used_kg, f.t_rcs, f.rcs_flow_kg_s, f.throttle,
    ), dtype=float)  # fmt: skip


def replay(fsw, v: list, has_v: bool, delay: float, T: float):
    """Set the flight software's state, held command and log row after the tick of row
    ``v`` (layout ``R_*``) as ``FlightSoftware._autopilot`` sets them; returns its output
    (the held ActuatorCommand, the thrusters' mass flow [kg/s])."""
    f = fsw
    sp, p = f.spec, f.p
    t = v[tk.R_T]
    o = v[tk.R_O : tk.R_O + fk.N_O]
    f._d_used = (o[0], o[1], o[2])
    f.integral = (o[9], o[10], o[11])
    a = o[fk.O_AL : fk.O_AL + 19]
    sat = (a[13] > 0.5, a[14] > 0.5, a[15] > 0.5)
    clip = (a[16] > 0.5, a[17] > 0.5, a[18] > 0.5)
    f._sat = sat
    nt = int(o[fk.O_NT])
    taus = tuple(o[fk.O_TAU : fk.O_TAU + nt])
    dd = o[fk.O_DEF : fk.O_DEF + 20]
    rows = ((dd[0], dd[1], dd[2], dd[3]), (dd[4], dd[5], dd[6], dd[7]),
            (dd[8], dd[9], dd[10], dd[11]), (dd[12], dd[13], dd[14], dd[15]),
            (dd[16], dd[17], dd[18], dd[19]))  # fmt: skip
    deltas = rows[:nt]
    e = o[fk.O_END : fk.O_END + 8]
    servo = [(e[0], e[1]), (e[2], e[3]), (e[4], e[5]), (e[6], e[7])]
    new_cmd = (a[0], a[1], a[2], a[3]) if has_v else (0.0, 0.0, 0.0, 0.0)
    w = o[fk.O_ON : fk.O_PROP + 1]
    on, mean = (w[0], w[1], w[2]), (w[3], w[4], w[5])
    f.rcs_carry = (w[6], w[7], w[8])
    empty = v[tk.R_EMPTY] > 0.5
    ull = p.ullage_thrust_N if (sp.ullage and not empty) else 0.0
    flow = v[tk.R_FLOW]
    f.rcs_used_kg, f.t_rcs, f.rcs_flow_kg_s = v[tk.R_USED], t, flow
    thr0 = f.throttle
    err = (o[3], o[4], o[5])
    cmd = ActuatorCommand(t, taus, deltas, t + delay, f.rcs_cmd, mean, f.ullage_cmd, ull,
                          (thr0, f.throttle), T, err)  # fmt: skip
    f.rcs_cmd, f.ullage_cmd, f.delta_cmd = mean, ull, new_cmd
    f.servo, f.t_servo = servo, t + T
    f.last_act = cmd
    f.act_t.append(t)
    f.act_cmds.append(cmd)
    # FlightSoftware._log_tick, the same row
    sol = f.peg_sol if sp.kind == "peg" else None
    cut = f._predicted_cutoff(sol)
    f.log_mode.append(sp.kind)
    f.log.append((
        t, sp.cfg.stage or 0, *deltas[0], *new_cmd, e[1], e[3], e[5], e[7],
        sat[0] or clip[0], sat[1] or clip[1], sat[2] or clip[2], o[6], o[7], o[8],
        a[7], a[8], a[9], a[10], a[11], a[12], *err, *on, f.rcs_used_kg, thr0,
        sol.tgo_s - (t - sol.t_ref_s) if sol else math.nan,
        sol.t_cutoff_s if sol else math.nan, cut[0], cut[1],
        ull, v[tk.R_QBAR], math.degrees(math.hypot(v[tk.R_ALPHA], v[tk.R_BETA])),
        float(empty),
    ))  # fmt: skip
    return cmd, flow


def compiled_tick(fsw, t: float, y: np.ndarray) -> dict | None:
    """``FlightSoftware._autopilot`` at t on the navigated state ``y`` (14,) in one
    compiled call (:func:`hylaunch.gnc._tick_loop_kernels.tick`) and the replay of its
    row; None when the tick has no compiled form here (the Python tick runs)."""
    if not ENABLED:
        return None
    from hylaunch.dynamics.eom import _cached_environment_arrays

    ea = _cached_environment_arrays(fsw.env)
    ph = phase_constants(fsw, t, False) if ea is not None else None
    if ph is None:
        return None
    (kk, arrays, ds), qc, has_v, delay, T = ph
    row = np.empty(tk.N_R)
    st = tk.tick(float(t), np.ascontiguousarray(y, dtype=float), fsw_state(fsw), qc,
                 _steering_array(fsw.steer), _steering_array(fsw.steer_prev), kk, *arrays, ds,
                 *ea, np.zeros(lk.N_CV), row)  # fmt: skip
    if st != 0:
        return None
    cmd, flow = replay(fsw, row.tolist(), has_v, delay, T)
    return {"act": cmd, "mass_flow_kg_s": flow}


__all__ = ["TickLoop", "compiled_tick", "fsw_state", "phase_constants", "replay"]
