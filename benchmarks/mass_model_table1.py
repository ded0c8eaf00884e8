"""Table 1 with the complete mass model: each stage's added lines [kg], the inert fractions
before and after, and the 6-DOF flight of both (docs/mass_model.md).

The flight file is examples/seed_launcher.toml as shipped (its structure, motors and pitch
program); the complete model is switched on in a temporary copy: ``[structures]
mass_model = "complete"`` (maturity "estimated", electric pump drive) and ``burns = 2`` on
stage 3 (the circularisation restart). The pitch program is NOT re-tuned for the heavier
vehicle. The margin is that of :func:`hylaunch.studies.ascent.ascent_margin` (stage-3
delta-v left after circularising, less the circularisation burn still owed).

With ``--retune N`` the complete vehicle's pitch program (kick, the upper stages' initial
and final pitches) is also re-tuned by :func:`hylaunch.studies.ascent.tune_ascent` (N
flights, under the acceptance criteria), as the shipped program was for the basic vehicle.

Run: ``python benchmarks/mass_model_table1.py [--maturity estimated] [--no-fly] [--retune 150]``
"""

from __future__ import annotations

import argparse
import math
import re
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"


def complete_copy(text: str, maturity: str, base: Path) -> str:
    """The flight file with the complete mass model on, stage 3 restarting, and the motor
    paths made absolute (the copy lives in a temporary folder)."""
    text = re.sub(r'motor_file = "([^"]+)"', lambda m: f'motor_file = "{(base / m[1]).as_posix()}"',
                  text)  # fmt: skip
    text = text.replace(
        'motor_file = "' + (base / "motors/stage3_hybrid.toml").as_posix() + '"\n',
        'motor_file = "' + (base / "motors/stage3_hybrid.toml").as_posix() + '"\nburns = 2\n',
    )
    if "[structures]" in text:
        raise SystemExit("the flight file already has a [structures] section; edit this script")
    return text + f'\n[structures]\nmass_model = "complete"\nmaturity = "{maturity}"\n'


def fly(case, label: str) -> dict:
    """Fly a case in 6-DOF: margin [m/s] and the orbit at insertion."""
    from hylaunch.analysis.launcher import analyse_mission
    from hylaunch.analysis.outcome import target_of
    from hylaunch.studies.ascent import ascent_margin

    t0 = time.perf_counter()
    print(f"flying {label} ...", file=sys.stderr, flush=True)
    margin, res = ascent_margin(case.stack, case.environment, case.plan)
    out = {"margin_m_s": margin}
    if res is not None:
        summ, _, _ = analyse_mission(res, case.environment, case.stack, case.config.payload.mass_kg,
                                     target=target_of(case.config.mission))  # fmt: skip
        out.update({k: summ[k] for k in ("perigee_km", "apogee_km", "orbit_class", "outcome",
                                         "outcome_class",
                                         "insertion_mass_kg", "stage_inert_fraction")})  # fmt: skip
    print(f"  {label}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    return out


def main(argv=None) -> int:
    from hylaunch.cases.launcher import load_launcher

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maturity", default="estimated")
    ap.add_argument("--no-fly", action="store_true")
    ap.add_argument("--retune", type=int, default=0, help="flights of the pitch re-tune (0: none)")
    a = ap.parse_args(argv)
    basic = load_launcher(SEED)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "seed_launcher_complete.toml"
        p.write_text(complete_copy(SEED.read_text(), a.maturity, SEED.parent))
        full = load_launcher(p)
    sb, sf = basic.stack.summary(), full.stack.summary()
    lines = full.stack.info["mass_model"]
    print(f"## Table 1 with the complete mass model (maturity {a.maturity})\n")
    names = [s["name"] for s in sf["stages"]]
    rows = sorted({i.name for v in lines.values() for i in v}, key=lambda n: (
        "growth" in n, n))  # fmt: skip
    print("| added line [kg] | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * len(names))
    for r in rows:
        vals = [next((i.mass_kg for i in lines[n] if i.name == r), None) for n in names]
        print(f"| {r} | " + " | ".join("-" if v is None else f"{v:.1f}" for v in vals) + " |")
    tot = [sum(i.mass_kg for i in lines[n] if i.where != "below") for n in names]
    print("| **total on the stage (boil-off booked to the stage below)** | "
          + " | ".join(f"**{v:.1f}**" for v in tot) + " |")  # fmt: skip
    print("| inert fraction, basic | " + " | ".join(
        f"{s['inert_fraction']:.1%}" for s in sb["stages"]) + " |")  # fmt: skip
    print("| inert fraction, complete | " + " | ".join(
        f"{s['inert_fraction']:.1%}" for s in sf["stages"]) + " |")  # fmt: skip
    print(f"\nlift-off mass: basic {sb['liftoff_mass_kg']:.0f} kg, complete "
          f"{sf['liftoff_mass_kg']:.0f} kg\n")  # fmt: skip
    if a.no_fly:
        return 0
    rb, rf = fly(basic, "basic"), fly(full, "complete")
    print("| 6-DOF flight (shipped pitch program) | basic | complete |")
    print("|---|---:|---:|")
    for k, f in (("margin_m_s", "{:.0f}"), ("perigee_km", "{:.1f}"), ("apogee_km", "{:.1f}"),
                 ("insertion_mass_kg", "{:.1f}")):  # fmt: skip
        print(f"| {k} | " + " | ".join("-" if r.get(k) is None else f.format(r[k])
                                       for r in (rb, rf)) + " |")  # fmt: skip
    print(f"| outcome | {rb.get('outcome')} | {rf.get('outcome')} |")
    m = rf["margin_m_s"]
    verdict = "reaches" if m >= 0 and rf.get("outcome_class") == "orbit" else "does not reach"
    print(
        f"\nTable 1 with a complete mass model ({a.maturity}) and the shipped program "
        f"{verdict} the 400 km orbit: margin {m:+.0f} m/s (basic: {rb['margin_m_s']:+.0f} m/s)."
    )
    if a.retune > 0:
        retune(full, a.retune, a.maturity)
    return 0


def retune(case, evals: int, maturity: str) -> None:
    """Re-tune the complete vehicle's pitch program and report the best flight."""
    from dataclasses import replace

    from hylaunch.analysis.launcher import analyse_mission
    from hylaunch.analysis.outcome import target_of
    from hylaunch.studies.ascent import SEARCH_LIMITS, tune_ascent

    t0 = time.perf_counter()

    def progress(k, best):
        if k % 10 == 0:
            print(f"  re-tune: {k} flights, best margin {best:+.0f} m/s, "
                  f"{time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)  # fmt: skip

    plan, m, res, k = tune_ascent(
        case.stack, case.environment, case.plan, evals, free_theta0=True, limits=SEARCH_LIMITS,
        progress=progress,
    )  # fmt: skip
    print(f"\n### Pitch program re-tuned for the complete vehicle ({k} flights)\n")
    lo = plan.liftoff
    ups = ", ".join(f"{math.degrees(u.theta0_rad or 0):.2f} -> {math.degrees(u.thetaf_rad):.2f} deg"
                    for u in plan.upper)  # fmt: skip
    print(f"kick {lo.kick_deg:.3f} deg; upper stages {ups}")
    if res is None:
        print("no flight completed")
        return
    summ, _, _ = analyse_mission(res, case.environment, replace(case).stack,
                                 case.config.payload.mass_kg,
                                 target=target_of(case.config.mission))  # fmt: skip
    print(
        f"margin {m:+.0f} m/s; orbit {summ['perigee_km']:.1f} x {summ['apogee_km'] or 0:.1f} km; "
        f"outcome: {summ['outcome']}; violations: {summ['constraint_violations'] or 'none'}"
    )
    verdict = "reaches" if m >= 0 and summ["outcome_class"] == "orbit" else "does not reach"
    print(
        f"\nTable 1 with a complete mass model ({maturity}), program re-tuned, {verdict} "
        f"the 400 km orbit: margin {m:+.0f} m/s."
    )


if __name__ == "__main__":
    raise SystemExit(main())
