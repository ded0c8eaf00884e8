"""The guidance tick of the flight software and the steering it holds.

The guidance of :class:`~hylaunch.gnc.flight_software.FlightSoftware`: the held
:class:`Steering` it publishes, the load relief of the commanded direction, and the
closed-loop PEG phases (the PEG re-solution every ``peg_period_s``, its blend into the
stage's program in dense air, the burn estimator that measures how the motor burns, the
cold start of the last burn and the cutoff on the frozen time to go).

:class:`GuidanceTick` holds these methods of ``FlightSoftware``; they read and set its
state (``p``, ``env``, ``spec``, ``steer``, ``peg_sol``, ...), documented there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from hylaunch.gnc.burn_estimate import (
    BurnEstimator,
    MotorScale,
    consumption_table,
    equivalent_time,
    scaled_burn,
)
from hylaunch.gnc.guidance import air_velocity_I
from hylaunch.gnc.peg import peg_cycle

Vec = tuple[float, float, float]
FAR = 1e30  # [s] a cutoff time not yet known


@dataclass(frozen=True)
class Steering:
    """A held guidance output: direction d_I (unit, ECI) at t_ref, starboard s_I, rate w_I;
    d turns about w_I at |w_I| between ticks, or follows a PEG solution ``peg``, or, with
    ``seg = (t1_s, d1_I, w1_I)``, turns from (d_I, w_I) at t_ref to (d1_I, w1_I) at t1 with
    its direction and rate continuous (:func:`hermite_turn`), then on at w1_I."""

    t_ref_s: float
    d_I: Vec
    s_I: Vec
    w_I: Vec
    peg: object = None
    seg: tuple | None = None

    def at(self, t: float) -> tuple[Vec, Vec, Vec]:
        """(d_I, s_I, w_I) at time t [s]."""
        if self.peg is not None:
            dd, _, w = _peg_dir(self.peg, t)  # the starboard reference is the held one
            return dd, self.s_I, w
        t0, d, w = self.t_ref_s, self.d_I, self.w_I
        if self.seg is not None:
            t1, d1, w1 = self.seg
            if t < t1:
                dd, ww = hermite_turn(d, w, d1, w1, t1 - t0, t - t0)
                return dd, self.s_I, ww
            t0, d, w = t1, d1, w1
        dt = t - t0
        wx, wy, wz = w
        c = (wy * d[2] - wz * d[1], wz * d[0] - wx * d[2], wx * d[1] - wy * d[0])
        d = _unit((d[0] + c[0] * dt, d[1] + c[1] * dt, d[2] + c[2] * dt))
        return d, self.s_I, w


def _cross(a, b) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def hermite_turn(d0: Vec, w0: Vec, d1: Vec, w1: Vec, span_s: float, tau_s: float):
    """Direction and angular velocity at ``tau_s`` [s] into a turn of ``span_s`` [s] from
    (d0, w0) to (d1, w1) (unit directions, rates [rad/s], ECI): (d [unit], w [rad/s]).

    The direction is the cubic Hermite curve p(s) = h00 d0 + h10 T u0 + h01 d1 + h11 T u1,
    s = tau / T, with the end tangents u = w x d, normalised (d = p / |p|); its rate is
    w = d x d' plus the rates' components along d, linear in s (the roll rate). At both
    ends d and w are the end values exactly, so that a chain of such turns has a direction
    and a rate continuous in time (cubic Hermite interpolation: Burden & Faires, *Numerical
    Analysis*, 9th ed., sec. 3.5; unit-vector curves by normalisation stay within the
    chord's angle, here a fraction of a degree per guidance period)."""
    # written out component by component (the cost of a call at every autopilot tick),
    # each expression the vector form's operations in their order: the same floats
    T = span_s
    s = min(max(tau_s / T, 0.0), 1.0)
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    g00, g10, g01, g11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    a0x, a0y, a0z = d0
    b0x, b0y, b0z = w0
    a1x, a1y, a1z = d1
    b1x, b1y, b1z = w1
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
    w = (
        dy * ez - dz * ey + along * dx,
        dz * ex - dx * ez + along * dy,
        dx * ey - dy * ex + along * dz,
    )
    return (dx, dy, dz), w


def _unit(a) -> Vec:
    n = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return (a[0] / n, a[1] / n, a[2] / n)


def _dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def load_relief(d: Vec, v_air: Vec, qbar_Pa: float, limit_Pa_rad: float) -> Vec:
    """Turn the commanded direction ``d`` towards the unit air-relative velocity until the
    commanded angle of attack alpha_c obeys q alpha_c <= limit (rotation in the plane of
    the two vectors) [unit ECI]."""
    c = max(-1.0, min(1.0, _dot(d, v_air)))
    alpha = math.acos(c)
    if qbar_Pa <= 0.0 or alpha * qbar_Pa <= limit_Pa_rad or alpha < 1e-9:
        return d
    allowed = limit_Pa_rad / qbar_Pa
    # unit vector normal to v_air in the plane (v_air, d)
    p = (d[0] - c * v_air[0], d[1] - c * v_air[1], d[2] - c * v_air[2])
    pn = math.sqrt(_dot(p, p))
    ca, sa = math.cos(allowed), math.sin(allowed)
    return _unit(tuple(ca * v_air[i] + sa * p[i] / pn for i in range(3)))


#: fraction of the pitch/yaw control moment the commanded angle of attack may take to trim
#: (the rest is the attitude loop's, for the command's motion and the disturbances)
TRIM_AUTHORITY_FRACTION = 0.5
#: the trim is one the jet can hold over this much of the motor record ahead [s]: a finned
#: stage's weathercock period at its burnout dynamic pressure is a few seconds, and its
#: jet (the vanes' force) falls from 80 % to 20 % of its peak in half a second
TRIM_LOOKAHEAD_S = 2.0


def trim_alpha_limit(m_alpha_N_m_rad: float, available_N_m: float,
                     fraction: float = TRIM_AUTHORITY_FRACTION) -> float:  # fmt: skip
    """Largest commanded angle of attack whose aerodynamic moment the actuators can trim
    with ``fraction`` of the moment they have [rad]: fraction M_avail / |M_alpha|
    (linear moment slope M_alpha [N m/rad], either sign: a stable airframe resists the
    angle of attack, an unstable one diverges from it; inf when M_alpha = 0)."""
    if m_alpha_N_m_rad == 0.0:
        return math.inf
    return fraction * max(available_N_m, 0.0) / abs(m_alpha_N_m_rad)


def _peg_dir(sol, t: float):
    from hylaunch.gnc.peg_adapter import steering

    return steering(sol, t, np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0]))


class GuidanceTick:
    """The guidance component's tick and the PEG phase handling of
    :class:`~hylaunch.gnc.flight_software.FlightSoftware` (a part of that class)."""

    def _guidance(self, t: float, x: np.ndarray, commands) -> dict:
        sp = self.spec
        y = self._nav_state(commands, x)
        fc = self._air_data(t, y, commands.get("phase", "flight"))
        chord = False  # the rate handed over is the turn since the last tick
        if sp.kind == "peg":
            if sp.burning:
                self._sample_burn(t, y, fc.qbar_Pa)
            self._peg_tick(t, y)
            sol = self.peg_sol
            d0, _, w0 = _peg_dir(sol, t)
            h = np.cross(y[0:3], y[3:6])
            s = tuple((-h / np.linalg.norm(h)).tolist())
            d, w = d0, w0
            if fc.qbar_Pa > 0.0 and fc.airspeed_m_s > 1.0 and self.p.q_blend_Pa > 0.0:
                # dense air: the stage's program (or zero angle of attack), PEG as it thins
                k = min(1.0, fc.qbar_Pa / self.p.q_blend_Pa)
                if sp.law is not None:
                    va, _, wa = sp.law.command(t, y, fc, self.omega)
                else:
                    va, wa = air_velocity_I(y, fc), (0.0, 0.0, 0.0)
                d = _unit(tuple((1.0 - k) * d0[i] + k * va[i] for i in range(3)))
                w = tuple((1.0 - k) * w0[i] + k * wa[i] for i in range(3))
                last = getattr(self, "_g_out", None)
                if 0.0 < k < 1.0 and last is not None and last[2] is None and (
                        getattr(self, "_g_spec", None) is sp):  # fmt: skip
                    # the blend's weight moves with q: d' has the part k' (va - d0), which
                    # the weighted rates leave out (a deg/s as PEG takes over from the
                    # velocity, the command's rate stepping at every tick); the rate is
                    # the chord of the turn since the last tick, as for a law without one
                    dt = t - last[0]
                    if dt > 1e-9:
                        c = np.cross(last[1], d) / dt
                        w = (float(c[0]), float(c[1]), float(c[2]))
                        chord = True
            if fc.qbar_Pa > 0.0 and fc.airspeed_m_s > 1.0:
                va = air_velocity_I(y, fc)
                d = load_relief(d, va, fc.qbar_Pa, self.p.q_alpha_limit(sp.cfg.stage))
            new = Steering(t, d, s, w, sol if d == d0 else None)
        else:
            if sp.burning:  # where the motor is on its record (motor_time)
                self._sample_burn(t, y, fc.qbar_Pa)
                self._est.update()
            d, s, w = sp.law.command(t, y, fc, self.omega)
            pad = getattr(sp.law, "_pad_axes", None)
            if pad is not None:
                # roll held to the launch plane: the program's own reference (d x up) is
                # ill-conditioned while d is near the vertical and swings with a crosswind
                s = pad(t, self.omega)[2]
            if sp.burning and fc.airspeed_m_s > 1.0 and commands.get("phase") != "rail":
                va = air_velocity_I(y, fc)
                # the law's starboard reference is kept (made normal to d by the autopilot)
                d = load_relief(d, va, fc.qbar_Pa, self.p.q_alpha_limit(sp.cfg.stage))
                d = self._authority_relief(t, y, fc, d, va)
            last = getattr(self, "_g_out", None)
            if getattr(self, "_g_spec", None) is not sp:
                # a new phase: the step from the last law's command is no rate; a law
                # without one keeps the rate in force (the trajectory's turn at a burnout)
                last = None
                if w == (0.0, 0.0, 0.0) and self.steer is not None and self.steer.peg is None:
                    w = self.steer.at(t)[2]
            if w == (0.0, 0.0, 0.0) and last is not None and last[2] is None:
                # a law without a rate (the gravity turn): the feed-forward from the turn of
                # the command handed over (relieved) since the last tick
                dt = t - last[0]
                if dt > 1e-9:
                    c = np.cross(last[1], d) / dt
                    w = (float(c[0]), float(c[1]), float(c[2]))
                    chord = True
            new = Steering(t, d, s, w)
        self._publish(t, new, chord)
        return {}

    def _publish(self, t: float, new: Steering, chord: bool) -> None:
        """Hand the tick's steering over (:meth:`_continued`), valid from
        t + ``guidance_delay_s``; the previous one until then."""
        new = self._continued(t, new, chord)
        if self.steer is None:
            self.steer_prev = new
        else:
            self.steer_prev = self.steer if t >= self.t_steer else self.steer_prev
        self.steer = new
        self.t_steer = t + self.p.guidance_delay_s

    def _continued(self, t: float, new: Steering, chord: bool) -> Steering:
        """The tick's steering ``new`` handed over without a step of direction or rate.

        Held from its tick, a law's output steps at every guidance tick: its direction by
        the change of the law's rate over the period, its rate (the autopilot's
        feed-forward, times the rate gain) by the change itself, a sawtooth in the vane
        commands at the guidance rate. Within a phase, when the law's output (not a PEG
        solution, which is continuous in time) was also the last tick's, the steering
        becomes a turn (:func:`hermite_turn`) from the steering in force when it takes
        over (t1 = t + ``guidance_delay_s``) to the law's direction d_k of this tick,
        reached one guidance period T later, where the next tick's turn starts: the
        samples interpolated one period late, direction and rate continuous. The end rate
        is the law's rate at the tick; for a law without one (``chord``: the rate is the
        chord c_k of the turn since the last tick, the rate half a period earlier) it is
        c_k + (c_k - c_(k-1)) / 2, exact for a command turning at a constant angular
        acceleration (the interpolation then reproduces it; held chords would step the
        rate by the acceleration times T at every tick). A turn faster than
        ``command_rate_limit_rad_s`` (a change of law) is handed over as it is, for the
        autopilot's command slew."""
        last = getattr(self, "_g_out", None)
        same = getattr(self, "_g_spec", None) is self.spec
        self._g_out, self._g_spec = (t, new.d_I, new.peg, new.w_I if chord else None), self.spec
        if new.peg is not None or self.steer is None:
            return new
        if same:
            if last is None or last[2] is not None:
                return new
            span = t - last[0]
        elif self.steer.peg is None and not self.spec.slow:
            # a new phase after a law's steering (the stage-1 burnout into its coast): the
            # steering in force runs one period behind its law; the new law's direction
            # handed over as it is would step forward by that period's turn and the next
            # tick's turn stall for it (an angular acceleration of (turn - w T) 6 / T^2,
            # about 50 deg/s^2 for 1.1 deg/s at 10 Hz, where the Table-1 stack coasting on
            # its RCS has 0.3: 183 N m over 32,700 kg m^2); it is reached one guidance
            # period later, as within a phase
            span = 1.0 / self.p.guidance_rate_hz
        else:
            return new
        if span <= 1e-9:
            return new
        t_s = t + self.p.guidance_delay_s
        d0, _, w0 = self.steer.at(t_s)
        d1, w1 = new.d_I, new.w_I
        if chord and last[3] is not None:
            w1 = tuple(1.5 * w1[i] - 0.5 * last[3][i] for i in range(3))
        turn = math.acos(max(-1.0, min(1.0, _dot(d0, d1))))
        if turn > self.p.command_rate_limit_rad_s * span:
            return new
        return Steering(t_s, d0, new.s_I, w0, None, (t_s + span, d1, w1))

    def _peg_tick(self, t: float, y: np.ndarray) -> None:
        sp = self.spec
        if self.peg_sol is not None and t < self.t_peg_next - 1e-9:
            return
        peg, idx, t_end = sp.peg
        scale = MotorScale()
        if sp.burning:
            # where the motor is on its record and how it burns: measured (burn_estimate)
            est = self._est
            tau = est.tau_eq() if est is not None else None
            if tau is None:
                tau = sp.t_motor_start_s + (t - sp.t_start_s)
            else:
                scale = est.update()
            ign = 0.0
        else:
            tau = sp.t_motor_start_s
            ign = max(0.0, sp.ignition_at_s - t)
        if tau > t_end - 0.5:  # the tail-off: the last solution is held
            if self.peg_sol is not None:
                return
            tau = t_end - 0.5
        tau = max(tau, 0.0)
        burn = scaled_burn(sp.cfg.thrust_mdot, tau, t_end, scale)
        later = peg.stages[idx + 1 :]
        prev = self.peg_sol
        if not later and prev is not None and sp.burning:
            # the last burn: thrust and flow averaged over the time to go, not over the
            # record left (its tail-off would bias the cutoff late)
            tgo = prev.tgo_s - (t - prev.t_ref_s)
            if 0.0 < tgo < burn.duration_s:
                w = scaled_burn(sp.cfg.thrust_mdot, tau, t_end, scale, max(tgo, 0.2))
                burn = replace(burn, thrust_N=w.thrust_N, mdot_kg_s=w.mdot_kg_s)
        burn = replace(burn, thrust_N=burn.thrust_N * (1.0 - self.vane_loss(sp.cfg)))
        stages = (burn, *later)
        peg = replace(peg, stages=stages)
        sol = peg_cycle(peg, self.peg_sol, t, y[0:3], y[3:6], float(y[13]), 0,
                        burn.duration_s, 1.0, ign)  # fmt: skip
        if not later and prev is None and sp.burning and 0.0 < sol.tgo_s < burn.duration_s:
            sol = self._last_burn_cold(peg, burn, t, y, tau, t_end, ign, sol, scale)
        self.peg_sol = sol
        self.peg_log.append(sol)
        self.t_peg_next = t + self.p.peg_period_s
        if len(stages) == 1 and sp.burning and (sol.mode == "frozen" or sol.tgo_s < peg.freeze_s):
            self.t_cutoff_s = sol.t_cutoff_s

    def _authority_relief(self, t: float, y: np.ndarray, fc, d: Vec, va: Vec) -> Vec:
        """The commanded direction turned towards the air-relative velocity ``va`` until
        its angle of attack is one the actuators can trim (:func:`trim_alpha_limit`, the
        rotation of :func:`load_relief`): the moment available is the vane pair's at its
        stop with the jet as it is now (the motor at :meth:`motor_time`; none below
        ``vane_min_thrust_fraction`` of the peak thrust, as the autopilot has it) plus the
        RCS's, against the airframe's M_alpha at the flight point (the linear model of
        :func:`~hylaunch.gnc.linear.flight_point_from_configuration`). Only while a stage
        burns: a weaker first stage off its reference path is commanded an angle of
        attack its vanes hold at their stop, and in its tail-off, where the vanes lose
        their jet, the RCS's 183 N m cannot hold it against the fins (the command then
        relaxes towards the air-relative velocity, as the finned stage weathercocks)."""
        sp, p = self.spec, self.p
        if not sp.burning or fc.qbar_Pa <= 0.0 or fc.airspeed_m_s <= 1.0:
            return d
        cfg = sp.cfg
        if cfg.motor is None:
            return d
        from hylaunch.gnc.linear import flight_point_from_configuration
        from hylaunch.vehicle.actuators import JetVaneParams

        hw = p.hardware(cfg.stage)
        vanes = hw.vanes if hw is not None else None
        t_motor = self.motor_time(t)
        fp = flight_point_from_configuration(
            cfg, "", t_motor, float(y[13]), fc.qbar_Pa, fc.mach, fc.airspeed_m_s, fc.p_Pa,
            vanes or JetVaneParams(), hw.jet_gamma if hw is not None else 1.2,
            hw.area_ratio if hw is not None else 10.0,
        )  # fmt: skip
        avail = 0.0
        if self.rcs_used_at(t) < p.rcs_propellant_kg:
            avail = self._rcs.max_torque_N_m[1]
        f_vac, _ = cfg.thrust_mdot(t_motor, 0.0)
        if vanes is not None and self._f_vac_peak > 0.0 and f_vac > 0.0:
            # the jet's mean over the next TRIM_LOOKAHEAD_S of the record (the vane moment
            # follows the thrust), faded out from twice the autopilot's threshold to it:
            # the command relaxes over the seconds before the tail-off, in the time the
            # airframe needs to follow, not in the half second of the tail-off itself
            flow = est.scale.flow if (est := self._est) is not None else 1.0
            n = 8
            f_low = sum(cfg.thrust_mdot(t_motor + flow * TRIM_LOOKAHEAD_S * i / n, 0.0)[0]
                        for i in range(n + 1)) / (n + 1)  # fmt: skip
            f_low = min(f_low, f_vac)
            f_min = p.vane_min_thrust_fraction
            k = (f_low / self._f_vac_peak - f_min) / f_min if f_min > 0.0 else 1.0
            k = min(1.0, max(0.0, k)) * f_low / f_vac
            avail += k * abs(fp.vane_moment_per_rad) * vanes.max_deflection_rad
        limit = trim_alpha_limit(fp.m_alpha, avail)
        if not math.isfinite(limit):
            return d
        # the same rotation as load_relief, with the limit as an angle
        return load_relief(d, va, 1.0, limit)

    def motor_time(self, t: float) -> float:
        """The burning stage's motor time as the flight software knows it [s]: where the
        motor is on its nominal record by the propellant used (the burn estimator's
        tau_eq at the last guidance tick, advanced at its measured flow ratio; the clock
        since ignition before the first tick). The vane effectiveness (the jet's dynamic
        pressure follows the thrust), the jet's tail-off and the gains are read there: by
        the clock alone, a stage-1 motor 3 % weaker and 3 % longer is believed in its
        tail-off 3 s before it is, its vanes set to zero while its jet is at full thrust."""
        sp = self.spec
        est = self._est
        if est is None or not est.samples or est.samples[-1][0] > t:
            return sp.t_motor_start_s + (t - sp.t_start_s)
        hit = getattr(self, "_mt_table", None)
        if hit is None or hit[0] is not sp.cfg:  # the whole record, its tail-off included
            hit = (sp.cfg, consumption_table(sp.cfg.thrust_mdot, sp.cfg.motor_end_time_s))
            self._mt_table = hit
        tau = equivalent_time(hit[1], est.used0 + est.samples[-1][3])
        return tau + est.scale.flow * (t - est.samples[-1][0])

    def _sample_burn(self, t: float, y: np.ndarray, qbar_Pa: float) -> None:
        """Feed the burn estimator of the stage in progress (created at the phase's first
        tick; the propellant used is the mass lost less the RCS and ullage propellant the
        flight software commanded; a phase continuing a stage's burn, after the fairing
        jettison or the restart, continues its count and its exhaust-velocity ratio)."""
        sp = self.spec
        stage = sp.cfg.stage or 0
        m = float(y[13])
        if self._est is None:
            used0, scale = 0.0, MotorScale()
            if sp.t_motor_start_s > 0.0 and stage in self._stage_used:
                used0, scale = self._stage_used[stage]
            loss = self.vane_loss(sp.cfg)
            t_end = sp.peg[2] if sp.peg is not None else sp.cfg.motor_end_time_s
            self._est = BurnEstimator(sp.cfg.thrust_mdot, t_end, used0,
                                      self.env.planet.gm_m3_s2, loss, scale=scale)  # fmt: skip
            self._est_m0, self._est_rcs0 = m, self.rcs_used_at(t)
        used = (self._est_m0 - m) - (self.rcs_used_at(t) - self._est_rcs0)
        self._est.add(t, y[0:3], y[3:6], max(used, 0.0), qbar_Pa, m)
        self._stage_used[stage] = (self._est.used0 + max(used, 0.0), self._est.scale)

    def _last_burn_cold(self, peg, burn, t, y, tau, t_end, ign, sol, scale):
        """A cold start of the last burn (the restart): the time to go T for which the
        thrust and flow averaged over the record's [tau, tau + T] give a PEG solution of
        time to go T (bisection, to 0.1 ms). Averaged over a longer window the record's
        tail-off lowers the mean and the burn, front-loaded, overshoots (2.8 m/s in a 1.5 s
        restart ending in the tail-off, averaged over the record left); a fixed-point
        iteration on T does not converge there (a longer window, a lower mean, a longer
        time to go)."""
        loss = 1.0 - self.vane_loss(self.spec.cfg)

        def solve(window: float):
            w = scaled_burn(self.spec.cfg.thrust_mdot, tau, t_end, scale, window)
            b2 = replace(w, duration_s=burn.duration_s, thrust_N=w.thrust_N * loss)
            return peg_cycle(replace(peg, stages=(b2,)), None, t, y[0:3], y[3:6],
                             float(y[13]), 0, b2.duration_s, 1.0, ign)  # fmt: skip

        hi = burn.duration_s  # sol: the window of the whole burn left, tgo < hi
        lo = min(0.2, 0.5 * hi)
        s_lo = solve(lo)
        if s_lo.tgo_s <= lo:
            return s_lo
        while hi - lo > 1e-4:
            mid = 0.5 * (lo + hi)
            s_mid = solve(mid)
            if s_mid.tgo_s > mid:
                lo = mid
            else:
                hi, sol = mid, s_mid
        return sol

    def vane_loss(self, cfg) -> float:
        """Thrust fraction the stage's vanes take at zero deflection [-] (their drag over the
        vacuum thrust, a constant of the nozzle: :func:`~hylaunch.vehicle.launcher.vane_constants`);
        the guidance predicts with the thrust net of it."""
        hw = self.p.hardware(cfg.stage)
        if hw is None or hw.vanes is None or cfg.exit_area_m2 <= 0.0:
            return 0.0
        from hylaunch.vehicle.launcher import vane_constants

        q_per_f, _, s_cd0, _, _ = vane_constants(hw, cfg.exit_area_m2)
        return 4.0 * q_per_f * s_cd0

    def steering_at(self, t: float) -> tuple[Vec, Vec, Vec]:
        """The held guidance command valid at t (the previous one until the delay ends)."""
        st = self.steer if t >= self.t_steer else self.steer_prev
        return st.at(t)


__all__ = [
    "FAR",
    "TRIM_AUTHORITY_FRACTION",
    "GuidanceTick",
    "Steering",
    "Vec",
    "hermite_turn",
    "load_relief",
    "trim_alpha_limit",
]
