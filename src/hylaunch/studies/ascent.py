"""Tuning the open-loop ascent program: a simple search, not an optimiser of record.

The performance measure of an ascent to a circular target orbit is the delta-v margin at
the end of the last burn,

    margin = dv_left - dv_circ - k_r |r_target - r_a|

with dv_left = Isp_vac g0 ln(m / m_burnout) of the propellant left in the last stage
(m_burnout of the configuration flying at the end: with the fairing if it is still on),
dv_circ = sqrt(mu / r_a) - h / r_a the apoapsis burn that would circularise the osculating
orbit (zero once circularised; when the apoapsis is already behind, the burn that makes
the velocity circular at the current radius, with r_a replaced by r), and
k_r = 0.56e-3 (m/s)/m the Hohmann cost of moving the apoapsis (about v / (4 r) per apsis,
twice). A vehicle reaches the 400 km circular orbit when the margin is >= 0 AND the
flight meets the acceptance criteria of :mod:`hylaunch.analysis.constraints` (no coasting
at near-orbital speed below the entry interface, payload heating after the fairing
jettison, q alpha). The search maximises the merit = margin - penalty of the violated
criteria (:func:`hylaunch.analysis.constraints.penalty`) with Nelder-Mead (scipy) over the
pitch kick and the final pitch angles of the upper stages' linear-tangent laws, and
optionally (``free_theta0``) their initial pitch angles (lofting).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.optimize import minimize

from hylaunch.analysis.budget import stage_isp_vac_s
from hylaunch.analysis.constraints import ENTRY_INTERFACE_ALT_M, Q_ALPHA_LIMIT_KPA_DEG, AscentLimits
from hylaunch.errors import SimulationError
from hylaunch.mission import MissionPlan, fly_mission
from hylaunch.units import G0

K_APOAPSIS = 0.56e-3  # [(m/s)/m] cost of moving the apoapsis (Hohmann, two small burns)
# The file re-tuner searches against limits 3% tighter than the acceptance limits, so that
# the shipped program keeps a reserve against small model or tolerance changes.
SEARCH_LIMITS = AscentLimits(
    coast_min_alt_m=1.03 * ENTRY_INTERFACE_ALT_M, q_alpha_limit_kPa_deg=0.97 * Q_ALPHA_LIMIT_KPA_DEG
)
KICK_MAX_DEG = 6.0  # [deg] largest pitch kick searched (larger kicks load the vehicle early)


def ascent_merit(stack, env, plan: MissionPlan, limits=None):
    """Fly the mission; return (margin - constraint penalty [m/s], margin [m/s],
    constraint metrics (dict, :func:`~hylaunch.analysis.constraints.flight_constraints`)
    or None, MissionResult or None). A numerical failure counts as -1e4 m/s.
    ``limits``: :class:`~hylaunch.analysis.constraints.AscentLimits` (None: the defaults;
    tighter ones leave a reserve in the tuned program)."""
    from hylaunch.analysis.constraints import AscentLimits, flight_constraints

    margin, res = ascent_margin(stack, env, plan)
    if res is None:
        return margin, margin, None, None
    if res.aborted:
        return margin - 1.0e3, margin, None, res
    crit = flight_constraints(res, env, stack, limits or AscentLimits())
    return margin - crit["constraint_penalty_m_s"], margin, crit, res


def ascent_margin(stack, env, plan: MissionPlan):
    """Fly the mission and return (margin [m/s], MissionResult or None).

    A numerical failure counts as a margin of -1e4 m/s.
    """
    try:
        res = fly_mission(stack, env, plan)
    except SimulationError:
        return -1.0e4, None
    return result_margin(res, env, plan), res


def result_margin(res, env, plan: MissionPlan) -> float:
    """The delta-v margin [m/s] (module docstring) of a flown MissionResult ``res``."""
    x = res.insertion_state
    gm = env.planet.gm_m3_s2
    r, v = x[0:3], x[3:6]
    h = float(np.linalg.norm(np.cross(r, v)))
    rn = float(np.linalg.norm(r))
    en = 0.5 * float(v @ v) - gm / rn
    if en >= 0.0:
        return 0.0, res
    a = -gm / (2.0 * en)
    e = math.sqrt(max(0.0, 1.0 + 2.0 * en * h * h / (gm * gm)))
    ra = a * (1.0 + e)
    cfg = next(ph.model.config for ph in reversed(res.phases) if ph.name.startswith("stage"))
    m = float(x[13])
    dv_left = stage_isp_vac_s(cfg) * G0 * math.log(max(m, cfg.final_mass_kg) / cfg.final_mass_kg)
    target = env.planet.a_m + (plan.target_alt_m or 400e3)
    v_up = float(r @ v) / rn
    if res.last_burn_end == "circularised":
        dv_circ, miss = 0.0, abs(target - ra)
    elif v_up >= 0.0:  # apoapsis ahead: circularise there
        dv_circ, miss = math.sqrt(gm / ra) - h / ra, abs(target - ra)
    else:  # apoapsis behind: circularise now, at the current radius
        w = v - v_up * r / rn
        w_h = float(np.linalg.norm(w))
        dv_circ = math.hypot(math.sqrt(gm / rn) - w_h, v_up)
        miss = abs(target - rn)
    return dv_left - dv_circ - K_APOAPSIS * miss


def _with_params(plan: MissionPlan, p) -> MissionPlan:
    n = len(plan.upper)
    kick, thf, th0 = p[0], p[1 : 1 + n], p[1 + n : 1 + 2 * n]
    upper = list(plan.upper)
    for i, th in enumerate(thf):
        upper[i] = replace(upper[i], thetaf_rad=math.radians(th))
    for i, th in enumerate(th0):
        upper[i] = replace(upper[i], theta0_rad=math.radians(th))
    return replace(plan, liftoff=replace(plan.liftoff, kick_deg=float(kick)), upper=tuple(upper))


def plan_params(plan: MissionPlan, free_theta0: bool = False) -> list[float]:
    """[kick_deg, thetaf_deg of each upper stage (, theta0_deg of each)] of a plan; a
    theta0 left to the body pitch at ignition (None) starts at 20 deg."""
    p = [plan.liftoff.kick_deg, *(math.degrees(u.thetaf_rad) for u in plan.upper)]
    if free_theta0:
        p += [20.0 if u.theta0_rad is None else math.degrees(u.theta0_rad) for u in plan.upper]
    return p


def tune_ascent(stack, env, plan: MissionPlan, max_evals: int = 60, step_deg: float = 3.0,
                free_theta0: bool = False, constrained: bool = True, x0=None,
                limits=None, progress=None):  # fmt: skip
    """Nelder-Mead on (kick, upper-stage final pitches [, initial pitches]) maximising
    :func:`ascent_merit` (``constrained``) or the bare :func:`ascent_margin`.

    Returns (best plan, best margin [m/s] (without the penalty), its MissionResult, number
    of flights); the best is the highest merit. ``progress``, if given, is called after each
    new flight with (flights so far, best margin so far [m/s]).
    """
    x0 = np.array(plan_params(plan, free_theta0) if x0 is None else x0, dtype=float)
    cache: dict[tuple, float] = {}
    best = {"f": -math.inf, "m": -math.inf, "plan": plan, "res": None}

    def f(p):
        p = np.array(p, dtype=float)
        p[0] = min(max(p[0], 0.05), KICK_MAX_DEG)
        p[1:] = np.clip(p[1:], -85.0, 85.0)
        key = tuple(np.round(p, 4))
        if key in cache:
            return cache[key]
        pl = _with_params(plan, p)
        if constrained:
            merit, m, _, res = ascent_merit(stack, env, pl, limits)
        else:
            m, res = ascent_margin(stack, env, pl)
            merit = m
        cache[key] = -merit
        if merit > best["f"]:
            best.update(f=merit, m=m, plan=pl, res=res)
        if progress is not None:
            progress(len(cache), best["m"])
        return -merit

    simplex = [x0]
    for i in range(len(x0)):
        y = x0.copy()
        y[i] += 0.3 if i == 0 else step_deg
        simplex.append(y)
    minimize(
        f,
        x0,
        method="Nelder-Mead",
        options={"maxfev": max_evals, "initial_simplex": np.array(simplex), "xatol": 0.01},
    )
    return best["plan"], best["m"], best["res"], len(cache)


def retune_file(
    path, max_evals: int = 100, free_theta0: bool = False, x0=None, limits=SEARCH_LIMITS,
    progress=None, case=None,
):  # fmt: skip
    """Tune the ascent program of a launcher file from its own values (constrained merit);
    returns the parameters [kick_deg, thetaf_deg... (, theta0_deg...)], the margin [m/s],
    the constraint metrics of the best flight and the file text with the parameters. The
    file itself is not written (``hylaunch retune FILE --out NEW.toml`` writes the text);
    ``progress`` as in :func:`tune_ascent`; ``case``: the file already loaded
    (:func:`~hylaunch.cases.launcher.load_launcher`), to save loading it again."""
    from pathlib import Path

    from hylaunch.analysis.constraints import flight_constraints
    from hylaunch.cases.launcher import load_launcher

    case = load_launcher(path) if case is None else case
    plan, margin, res, _ = tune_ascent(case.stack, case.environment, case.plan, max_evals,
                                       free_theta0=free_theta0, x0=x0, limits=limits,
                                       progress=progress)  # fmt: skip
    params = plan_params(plan, free_theta0)
    crit = None if res is None else flight_constraints(res, case.environment, case.stack)
    return params, margin, crit, set_guidance(Path(path).read_text(), params)


def set_guidance(text: str, params: list[float]) -> str:
    """Replace kick_deg and the upper stages' thetaf_deg in a launcher file's text; with
    twice as many upper-stage values as ``[[guidance.upper]]`` tables, the second half are
    their theta0_deg (written after each thetaf_deg, replacing any present)."""
    kick, *rest = params
    n = sum(1 for ln in text.splitlines() if ln.strip().startswith("[[guidance.upper]]"))
    thf, th0 = rest[:n], rest[n : 2 * n] if len(rest) >= 2 * n else []
    out, j = [], 0
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        if key == "kick_deg":
            line = f"kick_deg = {kick:.4f}"
        elif key == "theta0_deg" and th0:
            continue
        elif key == "thetaf_deg" and j < len(thf):
            line = f"thetaf_deg = {thf[j]:.4f}"
            if th0:
                line += f"\ntheta0_deg = {th0[j]:.4f}"
            j += 1
        out.append(line)
    return "\n".join(out) + "\n"
