"""Navigation in the loop of the launcher's flight software: navigation error and orbit
error at insertion for each IMU preset and aid set, against the true-state flight.

For each launcher file (default: the Table 1 launcher and its 400 km variant, both flown
with actuators: ``examples/seed_launcher.toml``, ``seed_launcher_400km.toml``) the file is
flown with ``[gnc.navigation] mode = "true"`` and then with ``mode = "ins"`` for every IMU
preset (hg1700, crossbow, sbg) and aid set (a space GPS; a COTS GPS under the export limit;
magnetometer + radio altimeter). Printed per flight: the navigation error norms at
insertion (position, velocity, attitude) with the filter's 3-sigma, the osculating
perigee / apogee / inclination and their differences from the true-state flight, and the
outcome. The flights run in worker processes (``--workers``; 1 on a shared machine); the
results are kept as JSON lines (``--results``) so that ``--print-only`` reprints the table.
The table of docs/navigation.md is written by ``python tools/docs_numbers.py nav_table``
from :func:`fly` and :func:`markdown`.

    python benchmarks/nav_table.py [--files F ...] [--imus ...] [--aids ...] [--workers 1]
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing
import sys
import time
import tomllib
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILES = ("examples/seed_launcher.toml", "examples/seed_launcher_400km.toml")
IMUS = ("hg1700", "crossbow", "sbg")
AIDS = {"gps": ["gps"], "gps_cots": ["gps_cots"], "mag+radalt": ["magnetometer", "radio_altimeter"]}
KEYS = (
    "navigation", "perigee_km", "apogee_km", "inclination_deg", "insertion_time_s",
    "nav_position_error_m", "nav_velocity_error_m_s", "nav_attitude_error_deg",
    "nav_position_3sigma_m", "nav_velocity_3sigma_m_s", "nav_attitude_3sigma_deg",
    "nav_gps_fixes", "nav_last_gps_fix_s", "mission_achieved", "aborted", "outcome",
    "outcome_class",
)  # fmt: skip


def fly(path: str, imu: str | None, aids: list[str] | None, seed: int,
        transfer_att_rad: float | None = None) -> dict:  # fmt: skip
    """Fly one file with the given navigation (imu None: true state); summary subset.
    ``transfer_att_rad``: a transfer alignment of that 1-sigma per axis [rad] instead of the
    pad alignment (to separate the lift-off attitude error from the rest)."""
    from dataclasses import replace

    from hylaunch.cases.launcher import fly_launcher, validate_launcher

    p = ROOT / path
    data = tomllib.loads(p.read_text())
    nav = {"mode": "true"} if imu is None else {"mode": "ins", "imu": imu, "aids": aids,
                                                "seed": seed}  # fmt: skip
    data.setdefault("gnc", {})["navigation"] = nav
    t0 = time.process_time()
    try:
        case = validate_launcher(data, p)
        if transfer_att_rad is not None and imu is not None:
            nv = replace(case.plan.gnc.navigation, alignment="transfer",
                         align_sigma_att_rad=transfer_att_rad)  # fmt: skip
            case = replace(case, plan=replace(case.plan, gnc=replace(case.plan.gnc, navigation=nv)))
        fl = fly_launcher(case)
        s = fl.summary
        out = {k: s.get(k) for k in KEYS}
        log = getattr(fl.result, "nav_log", None)
        out["alignment"] = None if log is None else log.get("alignment")
        if imu is not None and "gps" not in (aids or []):
            try:  # the budget never turns a flown row into a failed one
                out["unaided"] = unaided(fl, case)
            except Exception as exc:
                out["unaided"] = None
                out["unaided_error"] = f"{type(exc).__name__}: {exc}"
    except Exception as exc:  # a failed flight is a row of the table, with its reason
        out = {"navigation": "true-state" if imu is None else f"ins+ekf ({imu}, {aids})",
               "error": f"{type(exc).__name__}: {exc}"}  # fmt: skip
    out.update(file=path, imu=imu, aids="+".join(aids or []), seed=None if imu is None else seed,
               cpu_s=time.process_time() - t0, transfer_att_rad=transfer_att_rad)  # fmt: skip
    return out


def unaided(fl, case) -> dict | None:
    """The inputs of the closed-form budget of the unaided phases of a flight without a
    space GPS (:func:`hylaunch.gnc.navigation.bounds.unaided_budget`, evaluated by
    :func:`bound_markdown`) and what the flight shows. The phases from the flight itself
    (the last GPS fix or altimeter return, the cutoff, the restart after the ullage, the
    insertion; the velocity gained by the thrust, the sum of the sensed specific force's
    norm); the sigmas at the last aid are the filter's (its 1-sigma per axis, the mean over
    the axes), the in-run biases added (they wander on after the last aid); without GPS the
    accelerometer bias is the unit's. The flown errors at the cutoff and the restart are
    from the navigation record."""
    from dataclasses import asdict

    import numpy as np

    from hylaunch.gnc.navigation.bounds import UnaidedPhases, UnaidedSigmas

    res = fl.result
    la = (res.nav_log or {}).get("last_position_aid")
    ev = {e.name: e.time_s for e in res.traj.events}
    if (la is None or "cutoff" not in ev or "apoapsis" not in ev
            or fl.summary.get("insertion_time_s") is None):  # fmt: skip
        return None
    tr = res.traj
    t = np.asarray(tr.t_s)
    thrust = np.asarray(tr.thrust_N) > 0.0
    f = np.linalg.norm(np.asarray(tr.accel_B), axis=1) * thrust

    def integral(y, t0, t1):
        m = (t >= t0) & (t <= t1)
        return float(np.trapezoid(y[m], t[m])) if m.sum() > 1 else 0.0

    t_a, t_cut = float(la["t_s"]), float(ev["cutoff"])
    t_rs = float(ev["apoapsis"]) + case.plan.gnc.ullage_s
    t_ins = float(fl.summary["insertion_time_s"])
    r_rs = float(np.interp(t_rs, t, np.linalg.norm(np.asarray(tr.r_I), axis=1)))
    spec = case.plan.gnc.navigation.sensor_specs()["imu"]
    cd = np.asarray(la["cov_diag"])

    def sig(sl):
        return float(np.sqrt(np.mean(cd[sl])))

    sf = sig([15, 19, 23]) if len(cd) == 42 else spec.accel.scale_factor
    ba = float(np.hypot(sig(slice(9, 12)), spec.accel.bias_instability))
    if "gps_cots" not in case.plan.gnc.navigation.aids:
        # no aid observes the horizontal accelerometer bias: the pad levelling turns it into
        # a tilt, and the magnetometer's attitude is limited by the field model's error
        # (283 nT on 50 uT: 6 mrad), correlated along the track, which the filter fuses
        # as white noise; the bound takes the unit's own bias
        ba = float(np.hypot(spec.accel.bias_turn_on, spec.accel.bias_instability))
    s = UnaidedSigmas(att_rad=sig(slice(6, 9)), vel_m_s=sig(slice(3, 6)), pos_m=sig(slice(0, 3)),
                      accel_bias_m_s2=ba,
                      gyro_bias_rad_s=float(np.hypot(sig(slice(12, 15)),
                                                     spec.gyro.bias_instability)),
                      accel_scale=sf)  # fmt: skip
    p = UnaidedPhases(t_aid_s=t_a, burn_s=integral(thrust.astype(float), t_a, t_cut),
                      dv_burn_m_s=integral(f, t_a, t_cut), coast_s=t_rs - t_cut,
                      radius_m=r_rs, mu_m3_s2=case.environment.planet.gm_m3_s2,
                      dv_circ_m_s=integral(f, t_rs, t_ins))  # fmt: skip
    e = res.nav_log["errors"]
    te = np.asarray(e["t_s"])

    def flown(key, t1):
        k = np.nonzero(te <= t1 + 1e-9)[0]
        return float(e[key][k[-1]]) if len(k) else None

    return {"sigmas": asdict(s), "phases": asdict(p),
            "flown_dv_cutoff_m_s": flown("velocity_error_m_s", t_cut),
            "flown_dv_restart_m_s": flown("velocity_error_m_s", t_rs),
            "flown_att_restart_deg": flown("attitude_error_deg", t_rs)}  # fmt: skip


def _f(v, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def print_table(rows: list[dict]) -> None:
    """The table, per file, the true-state flight first."""
    for path in dict.fromkeys(r["file"] for r in rows):
        rs = [r for r in rows if r["file"] == path]
        ref = next((r for r in rs if r["imu"] is None and "error" not in r), None)
        seeds = sorted({r.get("seed") for r in rs if r.get("seed") is not None})
        print(f"\n{path} (seed {', '.join(map(str, seeds)) or '-'})")
        print(f"{'navigation':44s} {'|dr| m':>9s} {'3s':>8s} {'|dv| m/s':>9s} {'3s':>7s} "
              f"{'att deg':>8s} {'3s':>7s} {'hp km':>8s} {'ha km':>8s} {'dhp':>7s} {'dha':>7s} "
              f"{'di deg':>8s} {'GPS last s':>10s}  outcome")  # fmt: skip
        for r in sorted(rs, key=lambda r: (r["imu"] is not None, r["imu"] or "", r["aids"])):
            if "error" in r:
                print(f"{r['navigation']:44s} failed: {r['error']}")
                continue
            d = {}
            for k in ("perigee_km", "apogee_km", "inclination_deg"):
                ok = ref is not None and r[k] is not None and ref[k] is not None
                d[k] = r[k] - ref[k] if ok else None
            out = _outcome(r)
            print(f"{r['navigation']:44s} {_f(r['nav_position_error_m'], '9.1f')} "
                  f"{_f(r['nav_position_3sigma_m'], '8.1f')} "
                  f"{_f(r['nav_velocity_error_m_s'], '9.3f')} "
                  f"{_f(r['nav_velocity_3sigma_m_s'], '7.3f')} "
                  f"{_f(r['nav_attitude_error_deg'], '8.4f')} "
                  f"{_f(r['nav_attitude_3sigma_deg'], '7.4f')} {_f(r['perigee_km'], '8.1f')} "
                  f"{_f(r['apogee_km'], '8.1f')} {_f(d['perigee_km'], '+7.1f')} "
                  f"{_f(d['apogee_km'], '+7.1f')} {_f(d['inclination_deg'], '+8.4f')} "
                  f"{_f(r['nav_last_gps_fix_s'], '10.1f')}  {out}")  # fmt: skip


def _outcome(r: dict) -> str:
    """The flight's outcome against its file's target (:mod:`hylaunch.analysis.outcome`, the
    classification of ``hylaunch fly``): ``on target``, ``off target: apogee +1918.2 km
    outside 5 km``, or the words of any other class; a row recorded without its class says
    so instead of calling any orbit a success."""
    cls, words = r.get("outcome_class"), str(r.get("outcome") or "")
    if cls == "orbit":
        return "on target"
    if cls == "off_target_orbit":
        return words.removeprefix("orbit reached, ")
    if cls:
        return words or cls
    return f"not classified ({r.get('aborted') or words or 'no outcome recorded'})"


def markdown(rows: list[dict]) -> str:
    """The table as Markdown, one table per file, the true-state flight first: the
    lift-off attitude error of the alignment (N, E tilt and the rotation about down,
    mrad), the navigation error norms at insertion (or at the end of a failed flight) with
    the filter's 3-sigma, the osculating orbit and its difference from the true-state
    flight, the last GPS fix, the outcome and the flight's CPU time."""
    out = []
    for path in dict.fromkeys(r["file"] for r in rows):
        rs = [r for r in rows if r["file"] == path]
        ref = next((r for r in rs if r["imu"] is None and "error" not in r), None)
        seeds = sorted({r.get("seed") for r in rs if r.get("seed") is not None})
        out.append(f"\n`{path}`, seed {', '.join(map(str, seeds)) or '-'}:\n")
        out.append("| navigation | lift-off att. err. mrad (N, E, D) | dr m (3 sigma) | "
                   "dv m/s (3 sigma) | att deg (3 sigma) | hp x ha km | dhp / dha km | "
                   "di deg | last GPS s | outcome | CPU s |")  # fmt: skip
        out.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in sorted(rs, key=lambda r: (r["imu"] is not None, r["imu"] or "", r["aids"])):
            name = r["navigation"] if r["imu"] else "true state"
            if "error" in r:
                out.append(f"| {name} | failed: {r['error']} |||||||||")
                continue
            al = r.get("alignment") or {}
            e = al.get("liftoff_error_ned_mrad") or al.get("liftoff_error_I_mrad")
            att0 = "-" if e is None else ", ".join(f"{v:.2f}" for v in e)
            d = {}
            for k in ("perigee_km", "apogee_km", "inclination_deg"):
                ok = ref is not None and r is not ref and r[k] is not None and ref[k] is not None
                d[k] = r[k] - ref[k] if ok else None
            nav = tuple(
                f"{_f(r[f'nav_{q}_error_{u}'], '.3g')} ({_f(r[f'nav_{q}_3sigma_{u}'], '.2g')})"
                for q, u in (("position", "m"), ("velocity", "m_s"), ("attitude", "deg"))
            )
            if r["imu"] is None:
                nav = ("-", "-", "-")
            orbit = f"{_f(r['perigee_km'], '.1f')} x {_f(r['apogee_km'], '.1f')}"
            dd = f"{_f(d['perigee_km'], '+.1f')} / {_f(d['apogee_km'], '+.1f')}"
            di, gps = _f(d["inclination_deg"], "+.4f"), _f(r.get("nav_last_gps_fix_s"), ".1f")
            out.append(f"| {name} | {att0} | {nav[0]} | {nav[1]} | {nav[2]} | {orbit} | {dd} | "
                       f"{di} | {gps} | {_outcome(r)} | {r['cpu_s']:.0f} |")  # fmt: skip
        bound = bound_markdown(rs, ref)
        if bound:
            out.append(bound)
    return "\n".join(out) + "\n"


def bound_markdown(rs: list[dict], ref: dict | None) -> str:
    """The unaided rows of one file against the closed-form budget of their unaided phases
    (:func:`unaided`): 1-sigma per axis, the flown values beside, the flight's CPU time
    last (as in the table above it); empty without such rows."""
    us = [r for r in rs if r.get("unaided")]
    if not us:
        return ""
    out = ["\nWhy the unaided rows are off: the closed-form budget of the phases after the "
           "last aid (1-sigma per axis; `hylaunch.gnc.navigation.bounds`), against the "
           "flight (norms):\n",
           "| navigation | last aid s | dV after it m/s | dv at cutoff m/s: tilt, gyro, "
           "bias, scale -> total (flown) | coast: bias term along-track m/s | dv at restart "
           "along-track / radial m/s (flown norm) | attitude at restart deg (flown) | "
           "apsis change km: 1 sigma, 3 sigma (flown) | CPU s |",
           "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    from hylaunch.gnc.navigation.bounds import UnaidedPhases, UnaidedSigmas, unaided_budget

    for r in sorted(us, key=lambda r: (r["imu"], r["aids"])):
        w = r["unaided"]
        ph = UnaidedPhases(**w["phases"])
        u = {**w, **unaided_budget(UnaidedSigmas(**w["sigmas"]), ph),
             "t_aid_s": ph.t_aid_s, "dv_burn_m_s": ph.dv_burn_m_s}  # fmt: skip
        fl = "-"
        if ref is not None and r.get("perigee_km") is not None and ref.get("perigee_km"):
            dh = max(
                abs(r["perigee_km"] - ref["perigee_km"]), abs(r["apogee_km"] - ref["apogee_km"])
            )
            fl = f"{dh:.3g}"
        out.append(
            f"| {r['navigation']} | {u['t_aid_s']:.1f} | {u['dv_burn_m_s']:.0f} | "
            f"{u['dv_att_m_s']:.3g}, {u['dv_gyro_m_s']:.3g}, {u['dv_bias_m_s']:.3g}, "
            f"{u['dv_scale_m_s']:.3g} -> {u['dv_cutoff_m_s']:.3g} "
            f"({_f(u['flown_dv_cutoff_m_s'], '.3g')}) | {u['dv_t_bias_m_s']:.3g} | "
            f"{u['dv_t_m_s']:.3g} / {u['dv_r_m_s']:.3g} ({_f(u['flown_dv_restart_m_s'], '.3g')}) "
            f"| {math.degrees(u['att_restart_rad']):.3g} "
            f"({_f(u['flown_att_restart_deg'], '.3g')}) | {u['dh_apsis_m'] / 1e3:.3g}, "
            f"{3 * u['dh_apsis_m'] / 1e3:.3g} ({fl}) | {r['cpu_s']:.0f} |"
        )  # fmt: skip
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", nargs="+", default=list(FILES))
    ap.add_argument("--imus", nargs="+", default=list(IMUS), choices=IMUS)
    ap.add_argument("--aids", nargs="+", default=list(AIDS), choices=list(AIDS))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument(
        "--results",
        default="out/nav_table.jsonl",
        help="JSON lines of the flights (appended; reused by --print-only)",
    )
    ap.add_argument("--print-only", action="store_true")
    ap.add_argument("--transfer-att-rad", type=float, default=None,
                    help="transfer alignment of this 1-sigma per axis [rad] instead of the pad "
                    "alignment")  # fmt: skip
    ap.add_argument(
        "--skip-true",
        action="store_true",
        help="fly only the INS/EKF flights (the true-state rows already in --results)",
    )
    a = ap.parse_args(argv)
    res = Path(a.results)
    if not a.print_only:
        res.parent.mkdir(parents=True, exist_ok=True)
        # imported once here: the forked workers fly the same code even if the tree changes
        import hylaunch.cases.launcher
        import hylaunch.mission.closed_loop  # noqa: F401

        jobs = [] if a.skip_true else [(f, None, None) for f in a.files]
        jobs += [(f, i, AIDS[k]) for f in a.files for i in a.imus for k in a.aids]
        ctx = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(a.workers, mp_context=ctx) as ex, res.open("a") as fh:
            futs = [ex.submit(fly, f, i, ad, a.seed, a.transfer_att_rad) for f, i, ad in jobs]
            for n, fu in enumerate(as_completed(futs), 1):
                r = fu.result()
                fh.write(json.dumps(r) + "\n")
                fh.flush()
                print(f"[{n}/{len(jobs)}] {r['file']} {r['navigation']} "
                      f"({r['cpu_s']:.0f} s CPU)", file=sys.stderr, flush=True)  # fmt: skip
    rows = [json.loads(line) for line in res.read_text().splitlines() if line.strip()]
    # the latest row of each (file, imu, aids) flight
    last = {(r["file"], r["imu"], r["aids"]): r for r in rows}
    print_table(list(last.values()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
