"""The autopilot tick of the flight software and the actuator command it holds.

The autopilot of :class:`~hylaunch.gnc.flight_software.FlightSoftware`: the gain-scheduled
PID of :mod:`hylaunch.gnc.autopilot` (or the PD attitude hold without a jet, with its dead
band in the long vacuum coasts), the command shaping (the bounded slew of the commanded
direction and the ramp-in after an ignition), the allocation among the vanes and the RCS,
the vane servos solved over the period, the RCS PWM and the held :class:`ActuatorCommand`
the vehicle model sees.

:class:`AutopilotTick` holds these methods of ``FlightSoftware``; they read and set its
state (``p``, ``spec``, ``servo``, ``integral``, ``rcs_*``, ...), documented there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hylaunch.gnc import _fsw_kernels as fk
from hylaunch.gnc._schedule_kernels import _config_arrays, _design_array
from hylaunch.gnc.allocation import AllocationResult, allocate, vane_box
from hylaunch.gnc.attitude import attitude_error, body_axes_I, commanded_axes
from hylaunch.gnc.autopilot import autopilot_step, design_gains
from hylaunch.gnc.fsw_guidance import Vec, _dot, _unit
from hylaunch.gnc.fsw_tickloop import compiled_tick
from hylaunch.gnc.linear import flight_point_from_configuration
from hylaunch.vehicle import actuators as act
from hylaunch.vehicle.actuator_command import ActuatorCommand

#: the vane set whose servo constants move idle vanes back to zero (no vanes in the jet)
_IDLE_VANES = act.JetVaneParams()


class AutopilotTick:
    """The autopilot component's tick and its command shaping of
    :class:`~hylaunch.gnc.flight_software.FlightSoftware` (a part of that class)."""

    def _autopilot(self, t: float, x: np.ndarray, commands) -> dict:
        sp = self.spec
        p = self.p
        T = self._period
        y = self._nav_state(commands, x)
        if fk.ENABLED:  # the whole tick in one compiled call (same floats)
            out = compiled_tick(self, t, y)
            if out is not None:
                return out
        dI, sI, wI = self.steering_at(t)
        shaped = self._ramp_from is not None
        if shaped:
            b = body_axes_I(*y[6:10].tolist())
            dI, sI, wI = self._ramp_in(t, dI, sI, wI, b, y[10:13].tolist())
            self._d_used = dI  # the shaped reference is rate-limited itself
        fc = self._air_data(t, y, commands.get("phase", "flight"))
        cfg = sp.cfg
        hw = p.hardware(cfg.stage)
        t_motor = self.motor_time(t) if sp.burning else -1.0
        vanes = hw.vanes if (hw is not None and sp.burning) else None
        rcs = self._rcs
        # the RCS tank: empty once the load is spent (thrusters and ullage stop)
        empty = self.rcs_used_at(t) >= p.rcs_propellant_kg
        rcs_max = (0.0, 0.0, 0.0) if empty else rcs.max_torque_N_m
        delay = min(p.computation_delay_s, T)
        core = None
        if fk.ENABLED:
            core = self._core_compiled(y, dI, sI, wI, shaped, fc, cfg, hw, vanes, t_motor,
                                       rcs_max, delay, T)  # fmt: skip
        if core is None:
            if not shaped:
                dI = self._slew_limited(dI, T)
            core = self._core(y, dI, sI, wI, fc, cfg, hw, vanes, t_motor, rcs_max, delay, T)
        err, m_cmd, al, new_cmd, taus, deltas, servo, on, mean, carry, prop = core
        self.rcs_carry = carry
        ull = p.ullage_thrust_N if (sp.ullage and not empty) else 0.0
        ull_prop = ull * T / (rcs.propellant.isp_s * act.G0)
        flow_new = (prop + ull_prop) / T
        # propellant: the previous command's flow until the switch, then the new one
        used0 = self.rcs_used_at(t)
        flow = (self.rcs_flow_kg_s * delay + flow_new * (T - delay)) / T
        self.rcs_used_kg, self.t_rcs, self.rcs_flow_kg_s = used0, t, flow
        thr0 = self.throttle
        if hw is not None and hw.throttle is not None and sp.burning:
            self.throttle = act.throttle_step(hw.throttle, thr0, 1.0, T)
        cmd = ActuatorCommand(
            t, taus, deltas, t + delay, self.rcs_cmd, mean, self.ullage_cmd, ull,
            (thr0, self.throttle), T, err,
        )  # fmt: skip
        self.rcs_cmd, self.ullage_cmd, self.delta_cmd = mean, ull, new_cmd
        self.servo, self.t_servo = servo, t + T
        self.last_act = cmd
        self.act_t.append(t)
        self.act_cmds.append(cmd)
        self._log_tick(t, cfg, sp, deltas, new_cmd, al, m_cmd, err, on, thr0, ull, fc, empty)
        return {"act": cmd, "mass_flow_kg_s": flow}

    def _core(self, y, dI, sI, wI, fc, cfg, hw, vanes, t_motor, rcs_max, delay, T):
        """The tick's control law after the steering (the Python reference of
        :func:`hylaunch.gnc._fsw_kernels.tick_kernel`): errors, gains, PID, dead band,
        allocation, servos and PWM; sets ``integral`` and ``_sat``."""
        sp, p = self.spec, self.p
        b = body_axes_I(*y[6:10].tolist())
        err = attitude_error(b, commanded_axes(dI, sI))
        wc = (_dot(b[0], wI), _dot(b[1], wI), _dot(b[2], wI))
        om = y[10:13].tolist()
        rate_err = (om[0] - wc[0], om[1] - wc[1], om[2] - wc[2])
        jet_ok = False
        kp_v = kr_v = 0.0
        if vanes is not None:
            # a dying (or building) jet: below the thrust fraction the vanes are held at
            # zero and the axis is the RCS's (GncParams.vane_min_thrust_fraction)
            fv, md = cfg.thrust_mdot(t_motor, 0.0)
            jet_ok = fv > 0.0 and md > 0.0 and fv >= p.vane_min_thrust_fraction * self._f_vac_peak
        mass = float(y[13])
        sched = None
        if jet_ok and fk.ENABLED:  # compiled flight point + design_gains
            sched = fk.scheduled_gains(
                cfg, t_motor, mass, fc.qbar_Pa, fc.mach, fc.airspeed_m_s, fc.p_Pa, vanes,
                hw.jet_gamma, hw.area_ratio, fk.design_of(p), vanes.servo_natural_frequency_rad_s,
            )  # fmt: skip
        if sched is not None:
            g, kp_v, kr_v = sched
        elif jet_ok:
            fp = flight_point_from_configuration(
                cfg, "", t_motor, mass, fc.qbar_Pa, fc.mach, fc.airspeed_m_s, fc.p_Pa, vanes,
                hw.jet_gamma, hw.area_ratio,
            )  # fmt: skip
            g = design_gains(fp, p.design, vanes.servo_natural_frequency_rad_s)
            kp_v, kr_v = fp.vane_moment_per_rad, fp.roll_moment_per_rad
        else:
            g = _coast_gains(cfg, t_motor, mass, p.coast_natural_frequency_rad_s)
        sat_prev = getattr(self, "_sat", (False, False, False))
        m_cmd, integ = autopilot_step(g, err, rate_err, self.integral, T, hold=sat_prev)
        if not jet_ok:
            integ = (0.0, 0.0, 0.0)
        if not jet_ok and sp.slow and not sp.ullage:
            # RCS-only hold with an attitude dead band: inside it only the rate is damped
            # (and not below the rate band), outside it the PD brings the error back; this
            # keeps the limit cycle of on-off thrusters from spending propellant on nothing
            # the rate band is at least the rate step of one minimum impulse bit (a roll
            # couple on a slender stage turns it by ~1 deg/s), the roll band 3 times wider
            ii = cfg.mass_properties(t_motor, mass).inertia_B
            tq, tmin = self._rcs.max_torque_N_m, self._rcs.propellant.min_on_time_s
            db = (3.0 * p.coast_deadband_rad, p.coast_deadband_rad, p.coast_deadband_rad)
            dbr = [max(p.coast_rate_band_rad_s, tq[i] * tmin / ii[i][i]) for i in range(3)]
            kd = (g.kd_roll, g.kd, g.kd)
            m_cmd = tuple(
                m_cmd[i]
                if abs(err[i]) >= db[i]
                else (-kd[i] * rate_err[i] if abs(rate_err[i]) >= dbr[i] else 0.0)
                for i in range(3)
            )
        self.integral = integ
        lim = vanes.max_deflection_rad if vanes is not None else 0.0
        cur = tuple(s[0] for s in self.servo)
        if fk.ENABLED:  # compiled vane_box + allocate
            rate = vanes.max_rate_rad_s if vanes is not None else 0.0
            cur_v = cur if vanes is not None else None
            al = fk.allocate_in_box(m_cmd, (kp_v, kr_v), lim, rate, cur_v, T, rcs_max)
        else:
            box = [(0.0, 0.0)] * 4
            if vanes is not None:
                box = vane_box(lim, vanes.max_rate_rad_s, cur, T)
            al = allocate(m_cmd, (kp_v, kr_v), box, rcs_max, True)
        self._sat = al.saturated
        # vane servos over the period: old command until the delay, then the new one
        new_cmd = al.deflections_rad if vanes is not None else (0.0, 0.0, 0.0, 0.0)
        taus, deltas, servo = self._advance_servos(vanes, new_cmd, delay, T)
        # RCS PWM for this frame
        pwm = fk.pwm_step if fk.ENABLED else act.pwm_step
        on, mean, carry, prop = pwm(self._rcs, al.rcs_torque_N_m, self.rcs_carry)
        return err, m_cmd, al, new_cmd, taus, deltas, servo, on, mean, carry, prop

    def _core_compiled(self, y, dI, sI, wI, shaped, fc, cfg, hw, vanes, t_motor, rcs_max,
                       delay, T):  # fmt: skip
        """:meth:`_core` (with the command slew) in one compiled call
        (:func:`hylaunch.gnc._fsw_kernels.tick_kernel`); None when the configuration has
        no compiled form or the gain schedule none here (then :meth:`_core` runs)."""
        kc = self._tick_constants(cfg, hw, vanes, delay, T)
        if kc is None:
            return None
        k, arrays, ds = kc
        last = getattr(self, "_d_used", None)
        sv = self.servo
        u = np.array((
            *y[6:14].tolist(), *dI, *sI, *wI, 0.0 if shaped else 1.0,
            0.0 if last is None else 1.0, *(last if last is not None else (0.0, 0.0, 0.0)),
            t_motor, fc.qbar_Pa, fc.mach, fc.airspeed_m_s, fc.p_Pa, *self.integral,
            *getattr(self, "_sat", (False, False, False)), *rcs_max,
            *sv[0], *sv[1], *sv[2], *sv[3], *self.delta_cmd, *self.rcs_carry,
        ), dtype=float)  # fmt: skip
        o = fk.tick_kernel(u, k, *arrays, ds)
        if o[fk.O_STATUS] != 0.0:
            return None
        v = o.tolist()
        self._d_used = (v[0], v[1], v[2])
        self.integral = (v[9], v[10], v[11])
        a = v[fk.O_AL : fk.O_AL + 19]
        al = AllocationResult(
            (a[0], a[1], a[2], a[3]), (a[4], a[5], a[6]), (v[6], v[7], v[8]),
            (a[7], a[8], a[9]), (a[10], a[11], a[12]), (a[13] > 0.5, a[14] > 0.5, a[15] > 0.5),
            (a[16] > 0.5, a[17] > 0.5, a[18] > 0.5),
        )  # fmt: skip
        self._sat = al.saturated
        nt = int(v[fk.O_NT])
        taus = tuple(v[fk.O_TAU : fk.O_TAU + nt])
        dd = v[fk.O_DEF : fk.O_DEF + 20]
        rows = ((dd[0], dd[1], dd[2], dd[3]), (dd[4], dd[5], dd[6], dd[7]),
                (dd[8], dd[9], dd[10], dd[11]), (dd[12], dd[13], dd[14], dd[15]),
                (dd[16], dd[17], dd[18], dd[19]))  # fmt: skip
        deltas = rows[:nt]
        e = v[fk.O_END : fk.O_END + 8]
        servo = [(e[0], e[1]), (e[2], e[3]), (e[4], e[5]), (e[6], e[7])]
        new_cmd = al.deflections_rad if vanes is not None else (0.0, 0.0, 0.0, 0.0)
        w = v[fk.O_ON : fk.O_PROP + 1]
        return ((v[3], v[4], v[5]), (v[6], v[7], v[8]), al, new_cmd, taus, deltas, servo,
                (w[0], w[1], w[2]), (w[3], w[4], w[5]), (w[6], w[7], w[8]), w[9])  # fmt: skip

    def _tick_constants(self, cfg, hw, vanes, delay: float, T: float):
        """(constants (``K_*``), the configuration's arrays, the design array) of the
        compiled tick in this phase, kept while the phase lasts; None without a compiled
        form (no motor, or aerodynamics other than a LauncherAero)."""
        hit = getattr(self, "_kc", None)
        if hit is not None:
            (s0, v0, d0, t0), out = hit
            if s0 is self.spec and v0 is vanes and d0 == delay and t0 == T:
                return out
        p, sp, rcs = self.p, self.spec, self._rcs
        hv = hw.vanes if hw is not None and hw.vanes is not None else _IDLE_VANES
        arrays = _config_arrays(cfg, hv, hw.jet_gamma if hw is not None else 1.2,
                                hw.area_ratio if hw is not None else 10.0)  # fmt: skip
        out = None
        if arrays is not None:
            sv = vanes if vanes is not None else _IDLE_VANES
            k = np.array((
                p.command_rate_limit_rad_s * T, T, 0.0 if vanes is None else 1.0,
                p.vane_min_thrust_fraction * self._f_vac_peak, p.coast_natural_frequency_rad_s,
                1.0 if (sp.slow and not sp.ullage) else 0.0, p.coast_deadband_rad,
                p.coast_rate_band_rad_s, *rcs.max_torque_N_m, rcs.propellant.min_on_time_s,
                0.0 if vanes is None else 1.0, sv.max_deflection_rad, sv.max_rate_rad_s,
                sv.servo_natural_frequency_rad_s, sv.servo_damping, delay,
                rcs.control_period_s, rcs.valve_resolution_s, rcs.thrust_N, rcs.propellant.isp_s,
            ), dtype=float)  # fmt: skip
            ds = _design_array(fk.design_of(p), hv.servo_natural_frequency_rad_s)
            out = (k, arrays, ds.copy())
        self._kc = ((sp, vanes, delay, T), out)
        return out

    def _ramp_in(self, t: float, d: Vec, s: Vec, w: Vec, b, om) -> tuple[Vec, Vec, Vec]:
        """The shaped command after an ignition (``ignition_ramp_s``).

        For ``ignition_hold_s`` the reference is the body's own axis and rate (the jet
        builds up; the body keeps the motion it had, nothing is asked of the vanes in pitch
        and yaw). Then a reference direction d_r
        with rate w_r pursues the new command: the wanted rate is the command's own rate
        plus a turn towards it at min(rate limit, sqrt(2 a e), e / ignition_ramp_s) (e the
        angle left, a = ``ignition_accel_limit_rad_s2``: the time-optimal approach with a
        linear end), and w_r moves towards it by at most a x period per tick, so that the
        reference's angular acceleration, hence the moment it asks for, is bounded. The
        starboard reference turns from the old to the new one with a smoothstep weight over
        ``ignition_ramp_s``. The shaping ends once the reference has caught the command."""
        p = self.p
        t_rel = t - self._t_ramp
        _, so, _ = self._ramp_from.at(t)
        if t_rel < p.ignition_hold_s or self._ref is None:
            wb = tuple(om[0] * b[0][i] + om[1] * b[1][i] + om[2] * b[2][i] for i in range(3))
            db = tuple(float(c) for c in b[0])
            self._ref, self._t_ref = (db, wb), t
            return db, so, wb
        (dr, wr), dt = self._ref, t - self._t_ref
        if dt > 0.0:  # propagate the reference over the last tick at its rate
            c = (wr[1] * dr[2] - wr[2] * dr[1], wr[2] * dr[0] - wr[0] * dr[2],
                 wr[0] * dr[1] - wr[1] * dr[0])  # fmt: skip
            dr = _unit(tuple(dr[i] + c[i] * dt for i in range(3)))
        ax = (dr[1] * d[2] - dr[2] * d[1], dr[2] * d[0] - dr[0] * d[2], dr[0] * d[1] - dr[1] * d[0])
        sn = math.sqrt(_dot(ax, ax))
        e = math.atan2(sn, _dot(dr, d))
        a_lim = p.ignition_accel_limit_rad_s2
        v = min(p.command_rate_limit_rad_s, math.sqrt(2.0 * a_lim * e), e / p.ignition_ramp_s)
        w_des = tuple(w[i] + (v * ax[i] / sn if sn > 1e-12 else 0.0) for i in range(3))
        dw = tuple(w_des[i] - wr[i] for i in range(3))
        n = math.sqrt(_dot(dw, dw))
        step = a_lim * max(dt, self._period)
        if n > step:
            dw = tuple(c * step / n for c in dw)
        wr = tuple(wr[i] + dw[i] for i in range(3))
        self._ref, self._t_ref = (dr, wr), t
        u = min(1.0, (t_rel - p.ignition_hold_s) / p.ignition_ramp_s)
        k = u * u * (3.0 - 2.0 * u)
        ss = _unit(tuple((1.0 - k) * so[i] + k * s[i] for i in range(3)))
        rel = math.sqrt(sum((wr[i] - w[i]) ** 2 for i in range(3)))
        if u >= 1.0 and e < math.radians(0.05) and rel < math.radians(0.05):
            self._ramp_from = None  # caught up: the command as it comes from now on
        return dr, ss, wr

    def _slew_limited(self, d: Vec, T: float) -> Vec:
        """The commanded direction turned from the last one used by at most
        ``command_rate_limit_rad_s`` x period (command shaping: a step of the guidance, at
        an ignition or a change of law, is followed at a bounded rate)."""
        last = getattr(self, "_d_used", None)
        lim = self.p.command_rate_limit_rad_s * T
        if last is not None:
            c = max(-1.0, min(1.0, _dot(last, d)))
            ang = math.acos(c)
            if ang > lim and ang > 1e-12:
                p = (d[0] - c * last[0], d[1] - c * last[1], d[2] - c * last[2])
                pn = math.sqrt(_dot(p, p))
                if pn > 1e-12:
                    cl, sl = math.cos(lim), math.sin(lim)
                    d = _unit(tuple(cl * last[i] + sl * p[i] / pn for i in range(3)))
        self._d_used = d
        return d

    def _advance_servos(self, vanes, new_cmd, delay: float, T: float):
        """Solve the four servos over one period (the old command until ``delay``)."""
        servo = list(self.servo)
        if vanes is None:
            if all(abs(d) < 1e-12 and abs(r) < 1e-12 for d, r in servo):
                z = (0.0, 0.0, 0.0, 0.0)
                return (0.0, T), (z, z), [(0.0, 0.0)] * 4
            vanes = act.JetVaneParams()
        if fk.ENABLED:
            return fk.advance_servos(vanes, servo, self.delta_cmd, new_cmd, delay, T)
        taus = [0.0]
        if delay > 0.0:
            taus.append(delay)
        n = 3
        taus += [delay + (T - delay) * (k + 1) / n for k in range(n)]
        out = [tuple(s[0] for s in servo)]
        t_prev = 0.0
        for tau in taus[1:]:
            u = self.delta_cmd if tau <= delay + 1e-12 and delay > 0.0 else new_cmd
            servo = [servo_update(vanes, d, r, u[i], tau - t_prev) for i, (d, r) in
                     enumerate(servo)]  # fmt: skip
            out.append(tuple(s[0] for s in servo))
            t_prev = tau
        return tuple(taus), tuple(out), servo


def servo_update(p: act.JetVaneParams, delta: float, rate: float, command: float, dt: float):
    """Advance one vane servo by dt [s] under a held command: the exact solution of the
    linear second-order servo, delta'' = wn^2 (u - delta) - 2 zeta wn delta' (u clipped to
    the stop), when it provably stays inside its rate and position limits; otherwise the
    limited servo of :func:`hylaunch.vehicle.actuators.servo_step`. Returns (delta, rate).

    With e = delta - u, sigma = zeta wn, wd = wn sqrt(1 - zeta^2) (0 < zeta < 1):
    e(t) = exp(-sigma t) [(cos wd t + sigma/wd sin wd t) e0 + sin(wd t)/wd r0],
    r(t) = exp(-sigma t) [-wn^2/wd sin(wd t) e0 + (cos wd t - sigma/wd sin wd t) r0]
    (Ogata, *Modern Control Engineering*, second-order systems); the bounds
    |r| <= (wn |e0| + |r0|) / sqrt(1 - zeta^2) and |e| <= (|e0| + |r0| / wn) / sqrt(1 - zeta^2)
    over all t decide whether a limit can be reached.
    """
    lim, rlim = p.max_deflection_rad, p.max_rate_rad_s
    wn, z = p.servo_natural_frequency_rad_s, p.servo_damping
    u = min(max(command, -lim), lim)
    e0 = delta - u
    if not 0.0 < z < 1.0:
        return act.servo_step(p, delta, rate, command, dt)
    k = 1.0 / math.sqrt(1.0 - z * z)
    if (wn * abs(e0) + abs(rate)) * k > rlim or abs(u) + (abs(e0) + abs(rate) / wn) * k > lim:
        return act.servo_step(p, delta, rate, command, dt)
    sg, wd = z * wn, wn / k
    ex = math.exp(-sg * dt)
    c, s = math.cos(wd * dt), math.sin(wd * dt)
    e = ex * ((c + sg / wd * s) * e0 + s / wd * rate)
    r = ex * (-wn * wn / wd * s * e0 + (c - sg / wd * s) * rate)
    return u + e, r


@dataclass(frozen=True)
class _CoastGains:
    kp: float
    kd: float
    ki: float
    kp_roll: float
    kd_roll: float


def _coast_gains(cfg, t_motor: float, mass: float, wn: float) -> _CoastGains:
    """PD attitude hold without a jet: I wn^2, 2 zeta wn I (zeta 0.9) per axis."""
    mp = cfg.mass_properties(t_motor, mass)
    iy, ix = mp.inertia_B[1][1], mp.inertia_B[0][0]
    z = 0.9
    return _CoastGains(iy * wn * wn, 2 * z * wn * iy, 0.0, ix * wn * wn * 4, 2 * z * wn * ix * 2)


__all__ = ["AutopilotTick", "servo_update"]
