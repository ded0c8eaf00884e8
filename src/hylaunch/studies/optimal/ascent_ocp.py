"""The ascent of a hylaunch launcher file as a multiphase optimal control problem.

Phases follow the 6-DOF mission sequence (:mod:`hylaunch.mission.runner`) of the same
file: stage 1 from lift-off (vertical rise, pitch kick of a free angle over kick_s, hold,
blend into and fly a gravity turn at zero angle of attack: the file's lift-off program with
``kick_deg`` optimised), the separation and ignition coasts (a coast of zero duration,
e.g. hot staging with ``ignition_delay_s = 0``, is left out, as the 6-DOF mission leaves
it out: the phases on either side are linked directly), each upper stage with free
thrust direction, the fairing jettison at a free time inside its stage's burn, and for the
last stage a cutoff at a free time, a coast and the restart that circularises (or a direct
insertion without restart). Each phase is a configuration of the stack
(:func:`~hylaunch.studies.optimal.launcher3dof.burns_from_stack`) flown by the 3-DOF
point-mass model (ECI over the rotating Earth, J2, the environment's atmosphere as splines,
the configuration's axial coefficient vs Mach and Reynolds number and its normal force at
the angle of attack between the thrust axis and the air velocity); the motors are
the integral-exact C1 smoothing of the 6-DOF's tables
(:mod:`~hylaunch.studies.optimal.motor_smooth`).

State x = (r_I [m] (3), v_I [m/s] (3), m [kg], tau [s] (motor clock), dm_pay [kg] (payload
added to the file's), kick [rad]); the last two are constant parameters carried as states.
Control u = thrust direction (ECI), |u| = 1 where it steers.

Path constraints (limits of :mod:`hylaunch.analysis.constraints`): q alpha below its limit
(written q^2 2 (1 - cos alpha) <= (q alpha)_max^2, 2 (1 - cos a) = a^2 (1 - a^2 / 12 + ...)),
optional q and axial load-factor limits, the free-molecular heat flux 0.5 rho V^3 below the
fairing limit from the jettison to insertion, and no coast below the 121.9 km entry
interface after cutoff, climbing to the apoapsis where the restart is. Target: circular
orbit of radius a_E + target altitude (the 6-DOF's cutoff and circularisation radius) at
the file's inclination. With ``suborbital`` every stage burns its whole record and the
flight ends in a ballistic climb and the microgravity phase (specific force below
``microgravity_g`` and altitude above ``microgravity_alt_m``), whose duration is the
objective ``microgravity``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from hylaunch.analysis.constraints import (
    ENTRY_INTERFACE_ALT_M,
    PAYLOAD_HEAT_FLUX_W_M2,
    Q_ALPHA_LIMIT_KPA_DEG,
)
from hylaunch.errors import InputError
from hylaunch.studies.optimal.collocation import (
    EventConstraint,
    Link,
    MultiphaseProblem,
    Phase,
    PhaseGuess,
)
from hylaunch.studies.optimal.launcher3dof import altitude, j2_gravity
from hylaunch.studies.optimal.motor_smooth import smooth_motor

G0 = 9.80665
NX, NU = 10, 3
I_M, I_TAU, I_P, I_K = 6, 7, 8, 9


@dataclass(frozen=True)
class AscentOptions:
    """Options of the ascent problem (SI).

    objective : "payload" (maximise the payload added to the file's) or "final_mass"
        (maximise the mass in orbit with the file's payload: the propellant margin)
    circularise : cutoff, coast and restart of the last stage (False: direct insertion)
    q_alpha_max_Pa_rad, q_max_Pa, axial_g_max : path limits (None: not imposed)
    heat_flux_max_W_m2 : payload heating limit after the jettison [W/m^2]
    coast_min_alt_m : lowest altitude of the coast to apoapsis [m]
    n_burn, n_coast, n_orbit_coast, n_short : mesh intervals per phase kind
    knot_dt_s : grid step of the smoothed motor tables [s]
    """

    objective: str = "payload"
    circularise: bool = True
    q_alpha_max_Pa_rad: float | None = Q_ALPHA_LIMIT_KPA_DEG * 1e3 * math.pi / 180.0
    q_max_Pa: float | None = None
    axial_g_max: float | None = None
    heat_flux_max_W_m2: float = PAYLOAD_HEAT_FLUX_W_M2
    coast_min_alt_m: float = ENTRY_INTERFACE_ALT_M
    n_burn: int = 16
    n_coast: int = 2
    n_orbit_coast: int = 16
    n_short: int = 2
    knot_dt_s: float = 1.0
    suborbital: bool = False
    microgravity_g: float = 1e-4
    microgravity_alt_m: float = 100e3
    payload_delta_kg: float = 0.0

    def __post_init__(self) -> None:
        if self.objective not in ("payload", "final_mass", "microgravity"):
            raise InputError(
                f"objective = {self.objective!r}: need payload, final_mass or microgravity"
            )
        if (self.objective == "microgravity") != self.suborbital:
            raise InputError("objective = 'microgravity' goes with suborbital = True")


@dataclass(frozen=True)
class Seg:
    """One phase of the sequence before it is transcribed."""

    name: str
    conf: int  # index of the stack configuration
    burn: object  # Burn3DOF
    steering: str  # vertical, kick, hold, blend, turn, free, coast
    stage: int
    t0: float | None  # fixed start [s] (None: free, linked)
    tf: float | None  # fixed end [s]
    start: str = "continue"  # continue | reset (new stage) | drop (jettison)
    start_mass_kg: float = 0.0  # loaded mass of the configuration (reset) [kg]
    drop_kg: float = 0.0
    heat: bool = False  # payload heating limit applies
    coast_alt: bool = False  # entry-interface altitude limit applies
    n: int = 8
    cluster: bool = False
    t_kick0: float = 0.0  # lift-off program times (steering of stage 1)


# a phase shorter than this is left out of the sequence (no collocation on zero length) [s]
ZERO_DURATION_S = 1e-9


def ignition_times(segs) -> dict[int, float]:
    """Ignition time [s] of each stage of a sequence: 0 for stage 1 (motor clock from
    ignition on the pad), for an upper stage the start of its first burn phase."""
    t_ign = {1: 0.0}
    for s in segs:
        if s.stage > 1 and s.stage not in t_ign and s.steering != "coast" and s.t0 is not None:
            t_ign[s.stage] = s.t0
    return t_ign


def _coast(b):
    return replace(b, time_s=(), thrust_vac_N=(), choked=(), mdot_kg_s=())


def sequence(case, burns, drops, t_lift_s: float, opt: AscentOptions) -> list[Seg]:
    """The phases of the file's mission (module docstring) as :class:`Seg` records."""
    plan = case.plan
    confs = case.stack.configurations
    n_stages = max(c.stage for c in confs)
    segs: list[Seg] = []
    t = 0.0
    lp = plan.liftoff
    for k in range(1, n_stages + 1):
        idx = [i for i, c in enumerate(confs) if c.stage == k]
        first = burns[idx[0]]
        te = first.end_time_s
        last = k == n_stages
        full = not last or opt.suborbital  # the burn runs to the end of its record
        if k == 1:
            if len(idx) != 1:
                raise InputError(
                    "fairing.jettison_during_stage = 1: the optimiser needs the "
                    "fairing jettisoned in an upper stage"
                )
            tv = t_lift_s + lp.vertical_s
            tk, th, tb = tv + lp.kick_s, tv + lp.kick_s + lp.hold_s, tv + lp.kick_s + lp.hold_s
            tb2 = tb + lp.blend_s
            for name, st, a, b, n in (
                ("s1_vertical", "vertical", t_lift_s, tv, opt.n_short + 1),
                ("s1_kick", "kick", tv, tk, opt.n_short),
                ("s1_hold", "hold", tk, th, opt.n_short),
                ("s1_blend", "blend", tb, tb2, opt.n_short + 1),
                ("s1_turn", "turn", tb2, te, opt.n_burn),
            ):
                if b - a > 1e-9:
                    segs.append(
                        Seg(
                            name,
                            idx[0],
                            first,
                            st,
                            1,
                            a,
                            b,
                            n=n,
                            cluster=name == "s1_turn",
                            t_kick0=tv,
                        )
                    )
            t = te
        else:
            # ignition coast (the new stage, motor not lit), then the burn; with hot
            # staging (ignition_delay_s = 0) there is no coast, as in the 6-DOF mission,
            # and the burn itself starts the new stage (continuity linked to the phase
            # before the separation directly)
            t_ign = t + plan.ignition_delay_s
            new_stage = {"start": "reset", "start_mass_kg": first.initial_mass_kg}
            if plan.ignition_delay_s > ZERO_DURATION_S:
                segs.append(
                    Seg(
                        f"s{k}_ignition_coast",
                        idx[0],
                        _coast(first),
                        "coast",
                        k,
                        t,
                        t_ign,
                        n=opt.n_coast,
                        **new_stage,
                    )
                )
                new_stage = {}
            heat = any(s.heat for s in segs)
            if len(idx) == 2:  # fairing jettisoned in this stage's burn
                segs.append(
                    Seg(
                        f"s{k}_burn_fairing",
                        idx[0],
                        first,
                        "free",
                        k,
                        t_ign,
                        None,
                        heat=heat,
                        n=opt.n_burn // 2,
                        cluster=True,
                        **new_stage,
                    )
                )
                after = burns[idx[1]]
                drop = drops[idx[0]]
                heat = True
                cut_tf = t_ign + te if full else None
                segs.append(
                    Seg(
                        f"s{k}_burn",
                        idx[1],
                        after,
                        "free",
                        k,
                        None,
                        cut_tf,
                        start="drop",
                        drop_kg=drop,
                        heat=True,
                        n=opt.n_burn,
                    )
                )
            else:
                after = first
                segs.append(
                    Seg(
                        f"s{k}_burn",
                        idx[0],
                        first,
                        "free",
                        k,
                        t_ign,
                        t_ign + te if full else None,
                        heat=heat,
                        n=opt.n_burn,
                        cluster=full,
                        **new_stage,
                    )
                )
            t = t_ign + te
            if last and opt.suborbital:
                for name, n in (
                    ("ballistic_climb", opt.n_coast + 2),
                    ("microgravity", opt.n_orbit_coast),
                ):
                    segs.append(
                        Seg(f"s{k}_{name}", idx[-1], _coast(after), "coast", k, None, None, n=n)
                    )
            elif last and opt.circularise:
                segs.append(
                    Seg(
                        f"s{k}_coast_to_apoapsis",
                        idx[-1],
                        _coast(after),
                        "coast",
                        k,
                        None,
                        None,
                        heat=True,
                        coast_alt=True,
                        n=opt.n_orbit_coast,
                    )
                )
                segs.append(
                    Seg(
                        f"s{k}_circularisation",
                        idx[-1],
                        after,
                        "free",
                        k,
                        None,
                        None,
                        heat=True,
                        n=opt.n_short + 2,
                    )
                )
        if not last and plan.separation_delay_s > ZERO_DURATION_S:
            segs.append(
                Seg(
                    f"s{k}_separation_coast",
                    idx[-1],
                    _coast(burns[idx[-1]]),
                    "coast",
                    k,
                    t,
                    t + plan.separation_delay_s,
                    n=opt.n_coast,
                    heat=any(s.heat for s in segs),
                )
            )
            t += plan.separation_delay_s
    return segs


def environment_atmosphere(env, top_m: float = 600e3, dz_m: float = 500.0):
    """The flight environment's own atmosphere (e.g. US76 below 86 km and NRLMSIS above) as
    a smooth function h -> (rho, p, a, mu) on CasADi symbols: cubic B-splines of log rho,
    log p, a and log mu sampled every ``dz_m`` [m] up to ``top_m`` [m], held above the top."""
    z = np.arange(0.0, top_m + 0.5 * dz_m, dz_m)
    st = [env.atmosphere.at(float(h)) for h in z]
    cols = (
        np.log([s.rho_kg_m3 for s in st]),
        np.log([max(s.p_Pa, 1e-300) for s in st]),
        np.array([s.sound_speed_m_s for s in st]),
        np.log([s.mu_Pa_s for s in st]),
    )
    fs = [
        ca.interpolant(f"env_{k}", "bspline", [list(z)], list(c))
        for k, c in zip(("log_rho", "log_p", "a", "log_mu"), cols, strict=True)
    ]
    top = float(z[-1])

    def atm(h):
        hc = ca.fmin(ca.fmax(h, 0.0), top)
        return ca.exp(fs[0](hc)), ca.exp(fs[1](hc)), fs[2](hc), ca.exp(fs[3](hc))

    return atm


# Mach grid of the aerodynamic tables: 0.05 through the transonic drag rise, then coarser
AERO_MACH = tuple(
    [round(0.05 * i, 2) for i in range(29)]
    + [1.5 + 0.25 * i for i in range(11)]
    + [4.5 + 0.5 * i for i in range(12)]
)
AERO_LOG_RE = (3.0, 4.0, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0)
AERO_SIN_ALPHA = (0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0)


def aero_tables(aero, power_on: bool, name: str):
    """(CA(Mach, log10 Re/m) [-], N(Mach, sin alpha) [-]) as CasADi interpolants of a
    configuration's aerodynamic model: the axial coefficient with its Reynolds-number
    (skin-friction) dependence, and the normal force per unit cross-flow sine with its
    growth with the angle of attack (viscous cross-flow). The 6-DOF's aerodynamic force
    (:meth:`hylaunch.aero.launcher.LauncherAero.loads`) is
    -q S [CA x_B + N (v_hat - (v_hat . x_B) x_B)], x_B the body axis."""
    ca_tab = np.array(
        [[aero.axial(m, 10.0**lr, power_on) for lr in AERO_LOG_RE] for m in AERO_MACH]
    )
    nn = np.empty((len(AERO_MACH), len(AERO_SIN_ALPHA)))
    for i, m in enumerate(AERO_MACH):
        for j, sa in enumerate(AERO_SIN_ALPHA):
            al = math.asin(max(sa, 1e-4))
            c = aero.coefficients(max(m, 0.05), al, 0.0, 0.0, power_on, 1e6)
            nn[i, j] = c.CN / math.sin(al)
    g1 = [list(AERO_MACH), list(AERO_LOG_RE)]
    g2 = [list(AERO_MACH), list(AERO_SIN_ALPHA)]
    f_ca = ca.interpolant(f"ca_{name}", "bspline", g1, list(ca_tab.ravel(order="F")))
    f_nn = ca.interpolant(f"nn_{name}", "bspline", g2, list(nn.ravel(order="F")))
    return f_ca, f_nn


def _pad_axes(t, lat, lon, az, omega):
    """(up, along-azimuth, starboard) of the pad in ECI at time t (as the 6-DOF's program:
    geodetic vertical, ECI aligned with ECEF at t = 0)."""
    lo = lon + omega * t
    sl, cl, so, co = math.sin(lat), math.cos(lat), ca.sin(lo), ca.cos(lo)
    north = ca.vertcat(-sl * co, -sl * so, cl)
    east = ca.vertcat(-so, co, 0.0)
    up = ca.vertcat(cl * co, cl * so, sl)
    fwd = math.cos(az) * north + math.sin(az) * east
    return up, fwd


def phase_model(seg: Seg, case, atm, knot_dt_s: float):
    """(dynamics f(x, u, t), outputs h(x, u, t)) of one phase on CasADi symbols; outputs
    = (altitude [m], q [Pa], cos alpha, heat flux [W/m^2], axial load factor [g], thrust [N],
    steering direction (3))."""
    planet = case.environment.planet
    plan = case.plan
    lp = plan.liftoff
    b = seg.burn
    aero = case.stack.configurations[seg.conf].aero
    f_ca, f_nn = aero_tables(aero, bool(b.time_s), seg.name)
    mach_top, lre = AERO_MACH[-1], (AERO_LOG_RE[0], AERO_LOG_RE[-1])
    w_E = ca.DM([0.0, 0.0, planet.omega_eff])
    motor = smooth_motor(b, dt_s=knot_dt_s) if b.time_s else None
    funs = motor.functions() if motor is not None else None

    def parts(x, u, t):
        r, v, m, tau = x[0:3], x[3:6], x[I_M], x[I_TAU]
        h = altitude(r, planet)
        rho, p, a, mu = atm(h)
        v_rel = v - ca.cross(w_E, r)
        speed = ca.sqrt(ca.dot(v_rel, v_rel) + 1e-6)
        vhat = v_rel / speed
        mach = ca.fmin(speed / a, mach_top)
        log_re = ca.fmin(ca.fmax(ca.log10(rho * speed / mu + 1.0), lre[0]), lre[1])
        q = 0.5 * rho * speed**2
        if funs is None:
            thrust, mdot = 0.0 * tau, 0.0 * tau
        else:
            fv, ch, md = funs
            thrust = fv(tau) - ch(tau) * p * b.exit_area_m2
            mdot = md(tau)
        st = seg.steering
        if st == "free" or st == "coast":
            d = u
        elif st == "turn":
            d = vhat
        else:
            up, fwd = _pad_axes(t, plan.lat_rad, plan.lon_rad, plan.azimuth_rad, planet.omega_eff)
            k = x[I_K]
            if st == "vertical":
                eps = 0.0 * k
            elif st == "kick":
                eps = k * (t - seg.t_kick0) / lp.kick_s
            else:
                eps = k
            d = ca.cos(eps) * up + ca.sin(eps) * fwd
            if st == "blend":
                t_turn = seg.t_kick0 + lp.kick_s + lp.hold_s
                w = (t - t_turn) / lp.blend_s
                d = (1.0 - w) * d + w * vhat
                d = d / ca.sqrt(ca.dot(d, d))
        xb = vhat if st == "coast" else d  # body axis: the thrust, prograde in a coast
        xb = xb / ca.sqrt(ca.dot(xb, xb) + 1e-12)
        cross = vhat - ca.dot(vhat, xb) * xb  # |cross| = sin(alpha)
        sin_a = ca.sqrt(ca.dot(cross, cross) + 1e-8)
        n_coef = f_nn(ca.vertcat(mach, ca.fmin(sin_a, 1.0)))
        drag = -q * b.ref_area_m2 * (f_ca(ca.vertcat(mach, log_re)) * xb + n_coef * cross)
        acc = j2_gravity(r, planet) + (thrust * d + drag) / m
        clock = 1.0 if b.time_s else 0.0
        xdot = ca.vertcat(v, acc, -mdot, clock + 0.0 * tau, 0.0 * tau, 0.0 * tau)
        cos_a = ca.dot(xb, vhat)
        axial = (thrust + ca.dot(drag, xb)) / (m * G0)
        outs = ca.vertcat(h, q, cos_a, q * speed, axial, thrust, d)
        return xdot, outs

    return (lambda x, u, t: parts(x, u, t)[0]), (lambda x, u, t: parts(x, u, t)[1])


def _mesh(n: int, cluster: bool):
    if not cluster:
        return None
    s = 0.5 * (1.0 - np.cos(np.pi * np.arange(n + 1) / n))
    s[0], s[-1] = 0.0, 1.0
    return s


def build_problem(
    case,
    segs: list[Seg],
    guesses: list[PhaseGuess],
    x_start: np.ndarray,
    opt: AscentOptions,
    atm=None,
) -> MultiphaseProblem:
    """The :class:`MultiphaseProblem` of the sequence, from the guesses (one per phase)
    and the lift-off state ``x_start`` (r, v, m, tau; the payload and kick are free)."""
    atm = atm if atm is not None else environment_atmosphere(case.environment)
    planet = case.environment.planet
    m_pay = case.config.payload.mass_kg
    r_t = planet.a_m + (case.plan.target_alt_m or 400e3)
    v_t = math.sqrt(planet.gm_m3_s2 / r_t)
    cos_i = math.cos(case.plan.inclination_rad or 0.0)
    qa2 = None if opt.q_alpha_max_Pa_rad is None else (opt.q_alpha_max_Pa_rad / 1e3) ** 2
    phases = []
    m_hi = 1.2 * float(x_start[I_M]) + 1000.0
    p_lo, p_hi = (-m_pay, 5.0 * m_pay + 200.0) if opt.objective == "payload" else (0.0, 0.0)
    if opt.objective in ("microgravity", "final_mass"):
        p_lo = p_hi = opt.payload_delta_kg
    x_lo = [-2e7] * 6 + [1.0, 0.0, p_lo, 0.0]
    x_hi = [2e7] * 6 + [m_hi, 1e4, p_hi, math.radians(30.0)]
    for i, (sg, gs) in enumerate(zip(segs, guesses, strict=True)):
        f, outs = phase_model(sg, case, atm, opt.knot_dt_s)
        te = sg.burn.end_time_s

        def path(x, u, t, sg=sg, outs=outs):
            o = outs(x, u, t)
            g, lo, hi = [], [], []
            if sg.steering == "free":
                g.append(ca.dot(u, u))
                lo.append(1.0)
                hi.append(1.0)
            if sg.steering == "free" and qa2 is not None:
                g.append((o[1] / 1e3) ** 2 * 2.0 * (1.0 - o[2]))
                lo.append(-ca.inf)
                hi.append(qa2)
            if opt.q_max_Pa is not None:
                g.append(o[1] / opt.q_max_Pa)
                lo.append(-ca.inf)
                hi.append(1.0)
            if opt.axial_g_max is not None and sg.steering != "coast":
                g.append(o[4] / opt.axial_g_max)
                lo.append(-ca.inf)
                hi.append(1.0)
            if sg.heat:
                g.append(o[3] / opt.heat_flux_max_W_m2)
                lo.append(-ca.inf)
                hi.append(1.0)
            if sg.name.endswith("_microgravity"):
                g.append(o[0] / opt.microgravity_alt_m)
                lo.append(1.0)
                hi.append(ca.inf)
                g.append(-o[4] / opt.microgravity_g)
                lo.append(-ca.inf)
                hi.append(1.0)
            if sg.coast_alt:
                g.append(o[0] / opt.coast_min_alt_m)
                lo.append(1.0)
                hi.append(ca.inf)
                # the coast climbs to its apoapsis (as the 6-DOF's): sin(flight path) >= 0
                r, v = x[0:3], x[3:6]
                g.append(ca.dot(r, v) / ca.sqrt(ca.dot(r, r) * ca.dot(v, v)))
                lo.append(-1e-4)
                hi.append(1.0)
            return g, lo, hi

        n_path = len(path(ca.SX.sym("x", NX), ca.SX.sym("u", NU), ca.SX.sym("t"))[0])
        lo_p, hi_p = path(ca.SX.sym("x", NX), ca.SX.sym("u", NU), ca.SX.sym("t"))[1:]
        m0 = float(np.max(gs.x[:, I_M]))
        xs = [1e6] * 3 + [1e3] * 3 + [max(m0, 10.0), 100.0, 10.0, 0.01]
        tau_hi = te + 1e-3 if te > 0 else 1e4
        xl, xh = list(x_lo), list(x_hi)
        xh[I_TAU] = tau_hi
        x0l = x0h = None
        if i == 0:
            x0l = [*x_start[:8], p_lo, 0.0]
            x0h = [*x_start[:8], p_hi, math.radians(30.0)]
            x0l[I_M], x0h[I_M] = 1.0, m_hi  # set by the payload event below
        elif sg.start == "reset":
            x0l, x0h = list(xl), list(xh)
            x0l[I_TAU] = x0h[I_TAU] = 0.0
        t0 = (sg.t0, sg.t0) if sg.t0 is not None else (0.0, 1e5)
        tf = (sg.tf, sg.tf) if sg.tf is not None else (0.0, 1e5)
        fixed_u = sg.steering != "free"
        phases.append(
            Phase(
                sg.name,
                f,
                NX,
                NU,
                sg.n,
                gs,
                t0,
                tf,
                xl,
                xh,
                u_lo=[0.0] * 3 if fixed_u else [-1.01] * 3,
                u_hi=[0.0] * 3 if fixed_u else [1.01] * 3,
                x0_lo=x0l,
                x0_hi=x0h,
                path=(lambda x, u, t, path=path: ca.vertcat(*path(x, u, t)[0])) if n_path else None,
                path_lo=[float(v) for v in lo_p],
                path_hi=[float(v) for v in hi_p],
                x_scale=xs,
                t_scale=100.0,
                mesh=_mesh(sg.n, sg.cluster),
            )
        )
    links, events = [], []
    m_lift = float(x_start[I_M])
    events.append(EventConstraint(lambda e: e[0].x0[I_M] - e[0].x0[I_P], [m_lift], [m_lift], 100.0))
    for i in range(1, len(segs)):
        sg = segs[i]
        if sg.start == "reset":
            links.append(Link(i - 1, i, (0, 1, 2, 3, 4, 5, I_P, I_K)))
            mi = sg.start_mass_kg
            events.append(
                EventConstraint(lambda e, i=i: e[i].x0[I_M] - e[i].x0[I_P], [mi], [mi], 100.0)
            )
        elif sg.start == "drop":
            links.append(
                Link(i - 1, i, tuple(range(NX)), offset=(0.0,) * 6 + (-sg.drop_kg, 0.0, 0.0, 0.0))
            )
        else:
            links.append(Link(i - 1, i, tuple(range(NX))))

    def target(e):
        xf = e[-1].xf
        r, v = xf[0:3], xf[3:6]
        hv = ca.cross(r, v)
        return ca.vertcat(
            ca.sqrt(ca.dot(r, r)) - r_t,
            ca.sqrt(ca.dot(v, v)) - v_t,
            ca.dot(r, v) / (r_t * v_t),
            hv[2] / ca.sqrt(ca.dot(hv, hv)) - cos_i,
        )

    if not opt.suborbital:
        events.append(EventConstraint(target, [0.0] * 4, [0.0] * 4, [1e3, 1.0, 1e-3, 1e-4]))
    if opt.objective == "microgravity":
        obj, scale = (lambda e: e[-1].t0 - e[-1].tf), 10.0
    elif opt.objective == "payload":
        obj, scale = (lambda e: -e[0].x0[I_P]), 1.0
    else:
        obj, scale = (lambda e: -e[-1].xf[I_M]), 10.0
    return MultiphaseProblem(tuple(phases), obj, tuple(links), tuple(events), scale)
