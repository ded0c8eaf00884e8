"""Generators of the numbers quoted on the guidance page (docs/guidance.md), registered
through tools/docs_gnc.py: the PEG predictor's error and cold starts on the verification
cases of tests/test_peg.py (fast), and stage 3 of the Table-1 launcher flown on PEG in the
ideal-loop 6-DOF flight (slow)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

from docs_common import EX, ROOT, table

DEG = math.pi / 180.0
SEED = f"{EX}/seed_launcher.toml"


def _note(generator: str, what: str) -> str:
    return f"<small>Produced by tools/docs_numbers.py ({generator}): {what}.</small>\n"


def _ideal_loop_tuning(data):
    """The Table-1 file in the form its programs were tuned for with the ideal loop (as
    tests/test_peg_adapter.py flies it): the ideal torque, the 0.4132 deg kick, 5 s
    ignition delays and no stage-2 fins."""
    data["gnc"]["control"] = "ideal"
    data["guidance"]["kick_deg"] = 0.4132
    data["mission"]["ignition_delay_s"] = 5.0
    data["stage"][1].pop("fins", None)


GM, RE, G0 = 3.986004418e14, 6378137.0, 9.80665  # WGS-84 [m^3/s^2], [m]; [m/s^2]


def _peg_case(
    tw: float,
    burn_fraction: float,
    alt_m: float,
    speed_m_s: float,
    fpa_deg: float,
    out_of_plane_m_s: float,
    target_alt_m: float,
    step_s: float = 10.0,
):
    """(Peg, r0, v0) of the verification cases of tests/test_peg.py: a stage of
    thrust-to-weight ``tw`` at 1000 kg (Isp 320 s, burning ``burn_fraction`` of its mass),
    from a state in the plane i = 45 deg, RAAN 0.3 rad, to a circular orbit."""
    import numpy as np

    from hylaunch.gnc.peg import InverseSquare, Peg, StageBurn, circular_target, orbit_normal

    n = np.array(orbit_normal(math.radians(45.0), 0.3))
    node = np.array([math.cos(0.3), math.sin(0.3), 0.0])
    along = np.cross(n, node)
    thrust = tw * 1000.0 * G0
    mdot = thrust / (320.0 * G0)
    stage = StageBurn(thrust, mdot, burn_fraction * 1000.0 / mdot)
    gam = math.radians(fpa_deg)
    r0 = (RE + alt_m) * node
    v0 = speed_m_s * (math.sin(gam) * node + math.cos(gam) * along) + out_of_plane_m_s * n
    target = circular_target(RE + target_alt_m, GM, n)
    return Peg(target, (stage,), InverseSquare(GM), predictor_step_s=step_s), r0, v0


def peg_checks() -> dict[str, str]:
    """The predictor's error against a tight integration of the same steering, and the
    Newton iterations of cold starts at T/W 0.12 (docs/guidance.md)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    from hylaunch.gnc.peg import peg_cycle

    parts = []
    for step in (10.0, 20.0):
        peg, r0, v0 = _peg_case(0.5, 0.7, 180e3, 6000.0, 3.0, 30.0, 300e3, step)
        sol = peg_cycle(peg, None, 0.0, r0, v0, 1000.0)
        st = peg.stages[0]

        def rhs(t, x, sol=sol, st=st):
            r = x[:3]
            acc = st.thrust_N / (1000.0 - st.mdot_kg_s * t)
            return np.r_[x[3:], -GM * r / np.linalg.norm(r) ** 3 + acc * sol.direction(t)]

        y = solve_ivp(rhs, (0.0, sol.tgo_s), np.r_[r0, v0], method="DOP853", rtol=1e-11,
                      atol=1e-6).y[:, -1]  # fmt: skip
        dr = float(np.linalg.norm(y[:3] - np.asarray(sol.r_cut_I)))
        dv = float(np.linalg.norm(y[3:] - np.asarray(sol.v_cut_I)))
        parts.append((step, sol.tgo_s, dr, dv))
    (_, tgo, dr10, dv10), (_, _, dr20, dv20) = parts
    text = (
        f"For the T/W 0.5 stage of the verification below ({tgo:.0f} s to go from 180 km) the "
        f"predicted cutoff differs from a DOP853 integration (rtol 1e-11) of the same steering "
        f"by {dr10:.1g} m and {dv10:.1g} m/s with 10 s steps ({dr20:.1g} m and {dv20:.1g} m/s "
        "with 20 s steps).\n"
    )
    its = []
    for alt, speed, fpa, target in ((250e3, 7500.0, 0.5, 300e3), (180e3, 7000.0, 2.0, 250e3)):
        peg, r0, v0 = _peg_case(0.12, 0.8, alt, speed, fpa, 20.0, target)
        cold = peg_cycle(peg, None, 0.0, r0, v0, 1000.0)
        its.append(f"{'converged' if cold.converged else 'did not converge'} in "
                   f"{cold.iterations} Newton iterations from {alt / 1e3:.0f} km, "
                   f"{speed / 1e3:g} km/s ({cold.tgo_s:.0f} s burn)")  # fmt: skip
    low = "Here cold starts at T/W 0.12 " + " and ".join(its) + ".\n"
    note = _note("peg_checks", "`gnc.peg.peg_cycle` on the cases of tests/test_peg.py")
    return {"peg_predictor.md": text + "\n" + note, "peg_low_tw.md": low + "\n" + note}


def _ideal_seed_case():
    """The Table-1 file in its ideal-loop tuning (:func:`_ideal_loop_tuning`), built."""
    from hylaunch.cases.launcher import validate_launcher
    from hylaunch.io.config import read_toml

    data = read_toml(ROOT / SEED)
    _ideal_loop_tuning(data)
    return validate_launcher(data, ROOT / SEED)


def _fly_stage3(case, plan, peg: bool, free_node: bool = False):
    """(mission result, the PEG law or None) of ``case`` flown by the ideal-loop runner with
    ``plan``; with ``peg``, stage 3 flies ``gnc.peg_adapter.peg_upper_stage`` (a horizontal
    cutoff at 150 km under the 400 km apoapsis) instead of its program, as
    tests/test_peg_adapter.py flies it."""
    import hylaunch.mission.runner as runner
    from hylaunch.gnc.peg_adapter import peg_upper_stage

    env = case.environment
    a, gm = env.planet.a_m, env.planet.gm_m3_s2
    cfg3 = next(c for c in case.stack.configurations if c.stage == 3)
    inc = math.radians(case.config.mission.inclination_deg)
    original, laws = runner._upper_law, []

    def upper_law(gu, t_ign, burn_s, x):
        if peg and gu is plan.upper[1]:
            law = peg_upper_stage(cfg3, t_ign, x, gm, inc, a + plan.target_alt_m, a + 150e3,
                                  free_node=free_node)  # fmt: skip
            laws.append(law)
            return law
        return original(gu, t_ign, burn_s, x)

    runner._upper_law = upper_law
    try:
        res = runner.fly_mission(case.stack, env, plan)
    finally:
        runner._upper_law = original
    return res, (laws[0] if laws else None)


def peg_6dof() -> dict[str, str]:
    """Stage 3 of the Table-1 launcher (ideal-loop tuning, ideal torque) on its tuned
    program and on PEG, also with stage 2 detuned and with the node free
    (docs/guidance.md): five flights."""
    import numpy as np

    from hylaunch.analysis.orbit import elements_from_state

    case = _ideal_seed_case()
    a = case.environment.planet.a_m
    u2 = case.plan.upper[0]
    low = replace(u2, thetaf_rad=u2.thetaf_rad - 3.0 * DEG)
    detuned = replace(case.plan, upper=(low, case.plan.upper[1]))
    runs = [("open loop (tuned program)", case.plan, False, False),
            ("PEG", case.plan, True, False),
            ("open loop, stage 2 final pitch -3 deg", detuned, False, False),
            ("PEG, stage 2 final pitch -3 deg", detuned, True, False),
            ("PEG, node free", case.plan, True, True)]  # fmt: skip
    rows, info = [], {}
    for label, plan, peg, free in runs:
        res, law = _fly_stage3(case, plan, peg, free)
        x = np.asarray(res.traj.state[-1])
        el = elements_from_state(x[0:3], x[3:6])
        cut = next((e for e in res.traj.events if e.name == "cutoff"), None)
        info[label] = (res, law, cut, float(x[13]))
        end = res.last_burn_end if not res.aborted else str(res.aborted)
        rows.append([label, end, f"{(el.rp_m - a) / 1e3:.1f} x {(el.ra_m - a) / 1e3:.1f} km",
                     f"{math.degrees(el.i_rad):.4f} deg", f"{x[13]:.1f} kg"])  # fmt: skip
    head = ["stage 3", "ends", "orbit (perigee x apogee, above the equatorial radius)",
            "inclination", "final mass"]  # fmt: skip
    _, law, cut, m_peg = info["PEG"]
    _, _, cut_ol, m_ol = info["open loop (tuned program)"]
    text = ""
    if law is not None and cut is not None and cut_ol is not None:
        r, v = np.asarray(cut.state[0:3]), np.asarray(cut.state[3:6])
        fpa = math.degrees(math.asin(r @ v / np.linalg.norm(r) / np.linalg.norm(v)))
        h_ol = (np.linalg.norm(np.asarray(cut_ol.state[0:3])) - a) / 1e3
        d = law.guidance.diagnostics()
        text = (
            f"PEG's cutoff is at {(np.linalg.norm(r) - a) / 1e3:.1f} km and {fpa:.3f} deg of "
            f"flight-path angle (the tuned program cuts off at {h_ol:.0f} km); it spends "
            f"{abs(m_ol - m_peg):.1f} kg {'more' if m_ol > m_peg else 'less'} than the tuned "
            f"program. {int(d.converged.sum())} of its {len(d.t_s)} cycles converged, at most "
            f"{int(d.iterations.max())} Newton iterations per cycle.\n"
        )
    return {"peg_6dof.md": table(head, rows) + "\n" + text + "\n" + _note(
        "peg_6dof", f"{SEED} in its ideal-loop tuning flown by the mission runner, stage 3 on "
        "its program or on `gnc.peg_adapter.peg_upper_stage`")}  # fmt: skip


PEG_FAST: dict[str, Callable[[], dict[str, str]]] = {"peg_checks": peg_checks}
PEG_SLOW: dict[str, Callable[[], dict[str, str]]] = {"peg_6dof": peg_6dof}
