"""Optimise the ascent of a launcher file: initial guess from its 6-DOF flight, mesh
continuation, the optimum as arrays (:class:`AscentOptimum`).

The guess is the file's own 6-DOF flight (:func:`hylaunch.cases.launcher.fly_launcher`)
sampled at each phase's times: position, velocity and mass from the trajectory, the motor
clock from the ignition times, the thrust direction from the body x axis (q_BI). The first
solve is on a coarse mesh; each refinement starts from the previous optimum
(:meth:`PhaseSolution.as_guess`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from hylaunch.errors import SimulationError
from hylaunch.studies.optimal.ascent_ocp import (
    I_K,
    I_M,
    I_P,
    I_TAU,
    NU,
    NX,
    AscentOptions,
    build_problem,
    environment_atmosphere,
    ignition_times,
    phase_model,
    sequence,
)
from hylaunch.studies.optimal.collocation import PhaseGuess, Solution, solve
from hylaunch.studies.optimal.launcher3dof import burns_from_stack


@dataclass(frozen=True)
class PhaseResult:
    """One optimised phase on its collocation grid (nodes and midpoints).

    t_s (n,), x (n, 10), u (n, 3); out columns: altitude [m], q [Pa], cos alpha [-],
    heat flux [W/m^2], axial load factor [g], thrust [N], steering direction (3)."""

    name: str
    stage: int
    steering: str
    t_s: np.ndarray
    x: np.ndarray
    u: np.ndarray
    out: np.ndarray


@dataclass(frozen=True)
class AscentOptimum:
    """Result of :func:`optimise_ascent`.

    payload_kg : the file's payload plus the optimised addition [kg]
    added_payload_kg : the addition (0 with objective final_mass) [kg]
    final_mass_kg : mass in the target orbit [kg]
    margin_kg : final mass minus the last configuration's burnout mass and the added
        payload: propellant left in the last stage [kg]
    kick_deg : optimised stage-1 pitch kick [deg]
    """

    source: str
    objective: str
    success: bool
    status: str
    iterations: int
    solve_s: float
    payload_kg: float
    added_payload_kg: float
    final_mass_kg: float
    margin_kg: float
    kick_deg: float
    phases: tuple[PhaseResult, ...]
    solutions: tuple[Solution, ...]

    def event_times(self) -> dict[str, float]:
        """Start and end time of each phase [s]."""
        return {p.name: (float(p.t_s[0]), float(p.t_s[-1])) for p in self.phases}


def _sample(result, conf: int, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(r, v, m) and body x axis of the 6-DOF flight in configuration ``conf`` at times t."""
    pieces = [ph.traj for ph in result.phases if ph.model.config.index == conf]
    if not pieces:
        pieces = [result.traj]
    ts = np.concatenate([p.t_s for p in pieces])
    order = np.argsort(ts, kind="stable")
    ts = ts[order]
    keep = np.concatenate([[True], np.diff(ts) > 0])
    ts = ts[keep]

    def col(a):
        return np.concatenate([np.asarray(a(p)) for p in pieces])[order][keep]

    r = col(lambda p: p.r_I)
    v = col(lambda p: p.v_I)
    m = col(lambda p: p.mass_kg)
    q = col(lambda p: p.q_BI)
    x = np.column_stack(
        [np.interp(t, ts, r[:, i]) for i in range(3)]
        + [np.interp(t, ts, v[:, i]) for i in range(3)]
        + [np.interp(t, ts, m)]
    )
    qi = np.column_stack([np.interp(t, ts, q[:, i]) for i in range(4)])
    q0, q1, q2, q3 = qi.T
    bx = np.column_stack(
        [q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)]
    )
    bx /= np.linalg.norm(bx, axis=1)[:, None]
    return x, bx


#: guessed fairing jettison after the start of its burn phase [s] when the 6-DOF flight of
#: the guess drops the fairing outside that burn (a guess only: the time is free)
FAIRING_GUESS_S = 5.0
#: when the 6-DOF flight of the guess burns its last stage out without a cutoff (a design
#: short of the orbit with that program): the guessed cutoff this fraction of the stage's
#: burn before its burnout, the propellant the circularisation's guess burns (of the order
#: of the 70-80 m/s that raise a 135 km perigee to a 400 km orbit, a few percent of a
#: kick stage's delta-v); a guess only, the optimiser moves the cutoff
CUTOFF_GUESS_FRACTION = 0.03
#: duration of the circularisation burn's guess in that case [s]
CIRCULARISATION_GUESS_S = 5.0


def two_body_arc(r_I, v_I, mu_m3_s2: float, t: np.ndarray) -> np.ndarray:
    """States (r, v) [m, m/s] of the Keplerian coast from (r_I, v_I) at the times ``t``
    [s] after it (point-mass gravity, r'' = -mu r / |r|^3; Curtis, *Orbital Mechanics for
    Engineering Students*, 3rd ed., eq. 2.22), shape (len(t), 6)."""
    from scipy.integrate import solve_ivp

    def f(_t, y):
        r = y[:3]
        return np.concatenate([y[3:], -mu_m3_s2 * r / np.linalg.norm(r) ** 3])

    y0 = np.concatenate([np.asarray(r_I, float), np.asarray(v_I, float)])
    t = np.asarray(t, float)
    if t[-1] <= 0.0:
        return np.tile(y0, (len(t), 1))
    sol = solve_ivp(f, (0.0, float(t[-1])), y0, t_eval=t, rtol=1e-10, atol=1e-6)
    return sol.y.T


def time_to_apoapsis_s(r_I, v_I, mu_m3_s2: float) -> float:
    """Time [s] from (r_I, v_I) to the next apoapsis of its two-body orbit (Kepler's
    equation, Curtis, *Orbital Mechanics for Engineering Students*, 3rd ed., eqs. 3.11 and
    3.14; the eccentric anomaly from e cos E = 1 - r / a and e sin E = r.v / sqrt(mu a),
    Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., eq. 2-68): a
    descending state's next apoapsis is the one after its perigee; 0 when the orbit is not
    closed (a >= 0 fails) or circular to 1e-9."""
    r_I, v_I = np.asarray(r_I, float), np.asarray(v_I, float)
    r, v2 = float(np.linalg.norm(r_I)), float(v_I @ v_I)
    a = 1.0 / (2.0 / r - v2 / mu_m3_s2)
    if a <= 0.0 or not math.isfinite(a):
        return 0.0
    rv = float(r_I @ v_I)
    e_vec = ((v2 - mu_m3_s2 / r) * r_I - rv * v_I) / mu_m3_s2
    e = float(np.linalg.norm(e_vec))
    if e < 1e-9:
        return 0.0
    # atan2 keeps E accurate near the apsides, where acos(cos E) loses half the digits
    E = math.atan2(rv / math.sqrt(mu_m3_s2 * a), 1.0 - r / a)  # (-pi, pi]: < 0 descending
    n = math.sqrt(mu_m3_s2 / a**3)
    return (math.pi - (E - e * math.sin(E))) / n


def perigee_radius_m(r_I, v_I, mu_m3_s2: float) -> float:
    """Perigee radius [m] of the two-body orbit through (r_I, v_I), a (1 - e) (Curtis,
    3rd ed., eq. 2.73 with h^2 / mu = a (1 - e^2)); inf when it is not closed."""
    r_I, v_I = np.asarray(r_I, float), np.asarray(v_I, float)
    r, v2 = float(np.linalg.norm(r_I)), float(v_I @ v_I)
    a = 1.0 / (2.0 / r - v2 / mu_m3_s2)
    if a <= 0.0 or not math.isfinite(a):
        return math.inf
    h2 = float(np.sum(np.cross(r_I, v_I) ** 2))
    e = math.sqrt(max(1.0 - h2 / (mu_m3_s2 * a), 0.0))
    return a * (1.0 - e)


def _coast_guess(case, flight, segs, ev, k_last):
    """(cutoff time, apoapsis time, states at the cutoff) for a 6-DOF flight that burnt its
    last stage out without a cutoff: the cutoff :data:`CUTOFF_GUESS_FRACTION` of that
    stage's burn before the burnout, the apoapsis the next one of the two-body coast from
    there (past its perigee when the state descends; at least one second on). When that
    coast has no apoapsis ahead (an open orbit, or descending with its perigee below the
    planet's polar radius: the arc meets the ground first), the cutoff moves back, in whole
    seconds of the burn, to the latest state whose coast has one. None when the flight has
    no burnout of that stage; SimulationError when no state of the burn has an apoapsis
    ahead."""
    t_bo = ev.get(f"stage{k_last}_burnout")
    t_ig = ignition_times(segs).get(k_last)
    burn = [s for s in segs if s.stage == k_last and s.name == f"s{k_last}_burn"]
    if t_bo is None or t_ig is None or not burn or t_bo <= t_ig:
        return None
    t_cut = t_bo - CUTOFF_GUESS_FRACTION * (t_bo - t_ig)
    planet = case.environment.planet
    mu = planet.gm_m3_s2
    # the polar radius, the smallest of the ellipsoid: a perigee below it is below the
    # ground wherever it falls
    r_surf = float(planet.b_m)
    ts = np.concatenate([[t_cut], t_cut - np.arange(1.0, t_cut - t_ig, 1.0)])  # latest first
    xs, _ = _sample(flight.result, burn[0].conf, ts)
    for t, x in zip(ts, xs, strict=True):
        r_I, v_I = x[0:3], x[3:6]
        dt = time_to_apoapsis_s(r_I, v_I, mu)  # 0: not closed (or circular)
        if dt >= 1.0 and (float(r_I @ v_I) > 0.0 or perigee_radius_m(r_I, v_I, mu) >= r_surf):
            return float(t), float(t) + dt, x
    r_I, v_I = xs[0, 0:3], xs[0, 3:6]
    r, v = float(np.linalg.norm(r_I)), float(np.linalg.norm(v_I))
    gamma_deg = math.degrees(math.asin(max(-1.0, min(1.0, float(r_I @ v_I) / (r * v)))))
    r_p = perigee_radius_m(r_I, v_I, mu)
    raise SimulationError(
        f"initial guess: no state of stage {k_last}'s burn ({t_ig:.1f} to {t_bo:.1f} s) of "
        f"the 6-DOF flight has an apoapsis ahead to coast to (at the guessed cutoff "
        f"t = {t_cut:.1f} s: radius {r / 1e3:.1f} km, flight-path angle {gamma_deg:+.2f} "
        f"deg, perigee radius {r_p / 1e3:.0f} km against the surface's {r_surf / 1e3:.0f} "
        f"km); give the phase times (times=) or a guess flight that reaches its cutoff"
    )


def guess_from_flight(
    case, flight, segs, kick_rad: float, n: int = 41, times: dict | None = None
) -> list[PhaseGuess]:
    """Per-phase guesses from a flown 6-DOF mission (module docstring); ``times`` gives
    (start, end) [s] of phases the mission's events do not fix."""
    ev = {e.name: e.time_s for e in flight.result.traj.events}
    k_last = max(s.stage for s in segs)
    t_cut = ev.get("cutoff")
    t_apo = ev.get("apoapsis", t_cut)
    t_end = ev.get("circularised", flight.result.insertion_time_s)
    t_jet = ev.get("fairing_jettison")
    coast = None  # the cutoff state of a flight that burnt out short of its cutoff
    if t_cut is None and any(s.name.endswith("_coast_to_apoapsis") for s in segs):
        coast = _coast_guess(case, flight, segs, ev, k_last)
        if coast is not None:
            t_cut, t_apo, x_cut = coast
            t_end = t_apo + CIRCULARISATION_GUESS_S
            mu = case.environment.planet.gm_m3_s2
    out = []
    t_ign = ignition_times(segs)
    for s in segs:
        a = s.t0
        b = s.tf
        if s.name.endswith("_burn_fairing"):
            b = t_jet
            end = t_cut if s.stage == k_last and t_cut is not None else math.inf
            if a is not None and (b is None or not a < b < end):
                # the 6-DOF flight dropped the fairing outside this burn (or never): guess
                # the jettison early in it; the optimiser moves it
                b = t_jet = a + FAIRING_GUESS_S
        if s.name == f"s{s.stage}_burn" and s.t0 is None:
            a = t_jet
        if s.stage == k_last and s.name == f"s{k_last}_burn" and b is None:
            b = t_cut if t_cut is not None else t_end
        if s.name.endswith("_coast_to_apoapsis"):
            a, b = t_cut, t_apo
        if s.name.endswith("_circularisation"):
            a, b = t_apo, max(t_end, t_apo + 0.5)
        if times and s.name in times:
            a, b = times[s.name]
        if a is None or b is None or not b > a:
            raise SimulationError(
                f"initial guess: the 6-DOF flight of the file has no "
                f"usable times for phase {s.name} ({a}, {b})"
            )
        t = np.linspace(a, b, n)
        xs, bx = _sample(flight.result, s.conf, t)
        tig = t_ign.get(s.stage, 0.0)
        if coast is not None and s.name.endswith(("_coast_to_apoapsis", "_circularisation")):
            # the flight burnt on past the guessed cutoff: the two-body coast from there,
            # the mass held; the circularisation from the apoapsis along the velocity
            xs = np.column_stack([two_body_arc(x_cut[:3], x_cut[3:6], mu, t - t_cut),
                                  np.full(n, x_cut[6])])  # fmt: skip
            bx = xs[:, 3:6] / np.linalg.norm(xs[:, 3:6], axis=1)[:, None]
        x = np.zeros((n, NX))
        x[:, :7] = xs
        if s.name.endswith("_ignition_coast"):
            x[:, I_TAU] = 0.0
        elif s.name.endswith("_coast_to_apoapsis"):
            x[:, I_TAU] = t_cut - tig
        elif s.name.endswith(("_ballistic_climb", "_microgravity")):
            x[:, I_TAU] = ev[f"stage{s.stage}_burnout"] - tig
        elif s.name.endswith("_separation_coast"):
            x[:, I_TAU] = s.burn.end_time_s if s.burn.time_s else (a - tig)
        elif coast is not None and s.name.endswith("_circularisation"):
            x[:, I_TAU] = (t_cut - tig) + (t - t_apo)  # the motor clock resumes
        else:
            x[:, I_TAU] = t - tig
        if s.name.endswith("_separation_coast"):
            x[:, I_TAU] = a - tig
        x[:, I_P] = 0.0
        x[:, I_K] = kick_rad
        u = bx if s.steering == "free" else np.zeros((n, NU))
        out.append(PhaseGuess(t, x, u))
    return out


def retimed(guesses, segs, m_start_kg: float, configurations=None) -> list[PhaseGuess]:
    """Another vehicle's per-phase guesses on this sequence: each phase's times mapped
    linearly onto its fixed start and end (a free start follows the previous phase's end,
    a free end keeps the guess's duration), the motor clock of a burning phase running with
    the time from its start value; the masses those of this vehicle's configurations at
    that motor clock (``configurations``: the stack's, by each phase's ``conf``), else
    scaled by the ratio of the lift-off masses."""
    out, prev = [], None
    k_m = m_start_kg / float(guesses[0].x[0, I_M])
    for g, s in zip(guesses, segs, strict=True):
        t = np.asarray(g.t_s, float)
        a = s.t0 if s.t0 is not None else (prev if prev is not None else t[0])
        b = s.tf if s.tf is not None else a + (t[-1] - t[0])
        tn = a + (t - t[0]) * (b - a) / max(t[-1] - t[0], 1e-9)
        x = np.array(g.x, float)
        if x[-1, I_TAU] > x[0, I_TAU]:  # burning: the clock runs with the time from its start
            x[:, I_TAU] = x[0, I_TAU] + (tn - tn[0])
        if configurations is not None:
            conf = configurations[s.conf]
            x[:, I_M] = [conf.mass_at(max(float(tau), 0.0)) for tau in x[:, I_TAU]]
        else:
            x[:, I_M] *= k_m
        out.append(PhaseGuess(tn, x, np.array(g.u, float)))
        prev = b
    return out


def _results(case, segs, sol: Solution, opt) -> tuple[PhaseResult, ...]:
    atm = environment_atmosphere(case.environment)
    res = []
    for s, ps in zip(segs, sol.phases, strict=True):
        _, outs = phase_model(s, case, atm, opt.knot_dt_s)
        xs, us, ts = ca.SX.sym("x", NX), ca.SX.sym("u", NU), ca.SX.sym("t")
        fo = ca.Function("o", [xs, us, ts], [outs(xs, us, ts)])
        o = np.array(fo.map(len(ps.t_s))(ps.x.T, ps.u.T, ps.t_s.reshape(1, -1))).T
        res.append(PhaseResult(s.name, s.stage, s.steering, ps.t_s, ps.x, ps.u, o))
    return tuple(res)


def optimise_ascent(
    case,
    flight=None,
    options: AscentOptions | None = None,
    meshes: tuple[int, ...] = (8, 16),
    hessian: str = "exact",
    max_iter: int = 1500,
    tol: float = 1e-7,
    log: Callable[[str], None] | None = None,
    verbose: bool = False,
    times: dict | None = None,
    guesses: list | None = None,
    modify: Callable | None = None,
    retime: bool = False,
) -> AscentOptimum:
    """Optimise the ascent of a built launcher case (:func:`hylaunch.cases.launcher.load_launcher`).

    Parameters
    ----------
    case : the launcher case (its mission must be an orbit with a target altitude)
    flight : its 6-DOF flight (flown here when None) for the initial guess
    options : objective, constraints and mesh (:class:`AscentOptions`)
    meshes : burn-phase interval counts of the continuation (coarse to fine)
    hessian : "exact" or "limited-memory"
    log : progress lines (e.g. ``print``)
    times : (start, end) [s] of the guess for phases the 6-DOF events do not fix
    guesses : per-phase guesses (e.g. a previous optimum's ``as_guess``) instead of the flight
    modify : (burns, drops) -> (burns, drops, lift-off mass change [kg]): a variant of the
        vehicle's configurations (e.g. :mod:`hylaunch.studies.sensitivity`)
    retime : ``guesses`` are another vehicle's (e.g. a neighbouring design's optimum, same
        phase sequence): map them onto this sequence's times (:func:`retimed`)
    """
    from hylaunch.cases.launcher import fly_launcher
    from hylaunch.mission.phases import liftoff_time

    options = options if options is not None else AscentOptions()
    say = log or (lambda s: None)
    if case.plan.target_alt_m is None and not options.suborbital:
        raise SimulationError("optimise: the mission has no target orbit (suborbital)")
    t_start = time.perf_counter()
    if flight is None and guesses is None:
        say("flying the file in 6-DOF for the initial guess ...")
        flight = fly_launcher(case)
    stack, env = case.stack, case.environment
    burns, drops = burns_from_stack(stack)
    dm_lift = 0.0
    if modify is not None:
        burns, drops, dm_lift = modify(burns, drops)
    conf0 = stack.configurations[0]
    t_lift = liftoff_time(conf0, env, case.plan.alt_m)
    if t_lift is None:
        raise SimulationError("optimise: no lift-off (stage-1 thrust below the weight)")
    # lift-off state: on the pad, rotating with the Earth, the propellant burnt on the pad gone
    from hylaunch.earth.frames import geodetic_to_ecef

    r_E = np.asarray(
        geodetic_to_ecef(case.plan.lat_rad, case.plan.lon_rad, case.plan.alt_m, env.planet)
    )
    w = env.planet.omega_eff
    c, s_ = math.cos(w * t_lift), math.sin(w * t_lift)
    r0 = np.array([c * r_E[0] - s_ * r_E[1], s_ * r_E[0] + c * r_E[1], r_E[2]])
    v0 = np.cross([0.0, 0.0, w], r0)
    x_start = np.concatenate([r0, v0, [conf0.mass_at(t_lift) + dm_lift, t_lift]])
    kick0 = math.radians(case.plan.liftoff.kick_deg)
    opt = replace(options, n_burn=meshes[0])
    segs = sequence(case, burns, drops, t_lift, opt)
    atm = environment_atmosphere(env)
    sols = []
    if guesses is not None and retime:
        if len(guesses) != len(segs):
            raise SimulationError(
                f"initial guess: {len(guesses)} phases given, the sequence has {len(segs)}"
            )
        guesses = retimed(guesses, segs, x_start[I_M], stack.configurations)
    if guesses is None:
        guesses = guess_from_flight(case, flight, segs, kick0, times=times)
        if options.objective == "payload":
            # continuation in the objective: the maximum final mass with the file's payload
            # first (it converges from the 6-DOF guess), then the payload from it
            say("maximum final mass with the file's payload first (objective continuation) ...")
            prob = build_problem(
                case, segs, guesses, x_start, replace(opt, objective="final_mass"), atm
            )
            sol = solve(prob, tol=tol, max_iter=max_iter, hessian=hessian, verbose=verbose, log=say)
            sols.append(sol)
            guesses = [p.as_guess() for p in sol.phases]
    for level, n in enumerate(meshes):
        opt = replace(options, n_burn=n, n_orbit_coast=max(options.n_orbit_coast, n))
        segs = sequence(case, burns, drops, t_lift, opt)
        prob = build_problem(case, segs, guesses, x_start, opt, atm)
        say(f"mesh {level + 1}/{len(meshes)}: {n} intervals per burn, {len(segs)} phases ...")
        sol = solve(prob, tol=tol, max_iter=max_iter, hessian=hessian, verbose=verbose, log=say)
        sols.append(sol)
        guesses = [p.as_guess() for p in sol.phases]
    last = sol.phases[-1]
    p_add = float(sol.phases[0].x[0, I_P])
    m_f = float(last.x[-1, I_M])
    b_last = burns[segs[-1].conf]
    margin = m_f - b_last.final_mass_kg - p_add
    phases = _results(case, segs, sol, opt)
    return AscentOptimum(
        source=case.source,
        objective=options.objective,
        success=sol.success,
        status=sol.status,
        iterations=sum(s.iterations for s in sols),
        solve_s=time.perf_counter() - t_start,
        payload_kg=case.config.payload.mass_kg + p_add,
        added_payload_kg=p_add,
        final_mass_kg=m_f,
        margin_kg=margin,
        kick_deg=math.degrees(float(sol.phases[0].x[0, I_K])),
        phases=phases,
        solutions=tuple(sols),
    )
