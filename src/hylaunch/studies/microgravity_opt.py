"""The paper's suborbital question: the longest microgravity time of a suborbital launcher
against its payload mass, optimised over the trajectory.

For each payload the 3-DOF collocation problem of :mod:`hylaunch.studies.optimal.ascent_ocp`
in its suborbital form is solved: every stage burns its whole record (the file's sequence),
the stage-1 pitch kick and the upper stages' thrust direction are free, the fairing goes at
a free time under the heating limit, and the flight ends in a ballistic climb and a
microgravity phase whose duration is maximised, with the specific force below 1e-4 g and
the altitude above 100 km along it (the criteria of
:func:`hylaunch.analysis.microgravity.microgravity_time`). The payloads are solved in
sequence, each from the previous optimum (continuation in the payload mass); the first
from the file's 6-DOF flight.

Command: ``hylaunch microgravity examples/seed_suborbital.toml --payloads
100,200,300,400,500 --out out/microgravity`` (writes microgravity_vs_payload.csv and
microgravity_vs_payload.png, :func:`write_outputs`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hylaunch.errors import InputError


def _flight_times(flight, h_mg_m: float) -> dict:
    """(start, end) of the guess's ballistic climb and microgravity phases from the 6-DOF:
    burnout of the last stage, the ascending and descending 100 km crossings."""
    tr = flight.result.traj
    ev = {e.name: e.time_s for e in tr.events}
    n = max(int(k[5]) for k in ev if k.startswith("stage") and k.endswith("_burnout"))
    t_bo = ev[f"stage{n}_burnout"]
    t = np.asarray(tr.t_s)
    h = np.asarray(tr.alt_m)
    above = np.where((h > h_mg_m) & (t > t_bo))[0]
    if above.size < 2:
        raise InputError(
            f"{flight.case.source}: the 6-DOF flight does not climb above "
            f"{h_mg_m / 1e3:.0f} km after burnout; no guess for the microgravity phase"
        )
    t_a, t_b = float(t[above[0]]), float(t[above[-1]])
    return {
        f"s{n}_ballistic_climb": (t_bo, t_a),
        f"s{n}_microgravity": (t_a, t_b),
    }


def microgravity_curve(
    path: str | Path,
    payloads_kg,
    meshes: tuple[int, ...] = (8,),
    log=None,
) -> list[dict]:
    """Optimal microgravity time [s] vs payload mass [kg] of a suborbital launcher file.

    Returns one record per payload: payload_kg, microgravity_s, kick_deg, apogee_km,
    converged, iterations; the first record also carries the 6-DOF flight's own
    microgravity time (``file_6dof_microgravity_s``) at the file's payload.
    """
    from hylaunch.cases.launcher import fly_launcher, load_launcher
    from hylaunch.studies.optimal.ascent_ocp import AscentOptions
    from hylaunch.studies.optimal.ascent_run import optimise_ascent

    say = log or (lambda s: None)
    case = load_launcher(path)
    if case.config.mission.mode != "suborbital":
        raise InputError(f"{path}: mission.mode = {case.config.mission.mode!r}: need suborbital")
    m0 = case.config.payload.mass_kg
    pay = sorted(float(p) for p in payloads_kg)
    if not pay or pay[0] <= 0.0:
        raise InputError(f"payloads = {pay} kg: need positive masses")
    say(f"flying {path} in 6-DOF for the initial guess ...")
    flight = fly_launcher(case)
    times = _flight_times(flight, 100e3)
    # continuation: from the payload closest to the file's, outwards on both sides
    k0 = int(np.argmin([abs(p - m0) for p in pay]))
    order = list(range(k0, len(pay))) + list(range(k0 - 1, -1, -1))
    out: dict[int, dict] = {}
    prev = {}
    for i, k in enumerate(order, start=1):
        opt = AscentOptions(
            objective="microgravity",
            suborbital=True,
            circularise=False,
            payload_delta_kg=pay[k] - m0,
        )
        seed = prev.get(k - 1 if k > k0 else k + 1)
        say(f"[{i}/{len(order)}] payload {pay[k]:.1f} kg ...")
        res = optimise_ascent(
            case,
            flight,
            opt,
            meshes=meshes,
            log=say,
            times=times,
            guesses=None if seed is None else [p.as_guess() for p in seed.solutions[-1].phases],
        )
        prev[k] = res
        mg = res.phases[-1]
        out[k] = {
            "payload_kg": pay[k],
            "microgravity_s": float(mg.t_s[-1] - mg.t_s[0]),
            "kick_deg": res.kick_deg,
            "apogee_km": float(np.max(mg.out[:, 0]) / 1e3),
            "converged": bool(res.success),
            "iterations": int(res.iterations),
        }
        say(f"  microgravity {out[k]['microgravity_s']:.1f} s, apogee {out[k]['apogee_km']:.1f} km")
    recs = [out[k] for k in range(len(pay))]
    recs[k0]["file_payload_kg"] = m0
    recs[k0]["file_6dof_microgravity_s"] = flight.summary.get("microgravity_time_s")
    return recs


def plot_curve(recs: list[dict], path: str | Path, title: str = "") -> Path:
    """Microgravity time vs payload mass (and the apogee on a second axis)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = [r["payload_kg"] for r in recs]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(p, [r["microgravity_s"] for r in recs], "o-", label="optimal (3-DOF)")
    for r in recs:
        if r.get("file_6dof_microgravity_s") is not None:
            ax.plot(
                [r["file_payload_kg"]],
                [r["file_6dof_microgravity_s"]],
                "s",
                label="the file's 6-DOF flight",
            )
    ax.set_xlabel("payload [kg]")
    ax.set_ylabel("microgravity time (< 1e-4 g, > 100 km) [s]")
    ax2 = ax.twinx()
    ax2.plot(p, [r["apogee_km"] for r in recs], "--", color="gray")
    ax2.set_ylabel("apogee [km] (dashed)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    ax.set_title(title or "microgravity time vs payload")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


#: columns of microgravity_vs_payload.csv, in order
CSV_COLUMNS = ("payload_kg", "microgravity_s", "apogee_km", "kick_deg", "converged", "iterations")


def write_outputs(recs: list[dict], out, title: str = "", plots: bool = True) -> dict:
    """microgravity_vs_payload.csv (:data:`CSV_COLUMNS`) and (``plots``)
    microgravity_vs_payload.png in the directory ``out`` (created). Returns {name: path}."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    lines = [",".join(CSV_COLUMNS)] + [",".join(str(r[k]) for k in CSV_COLUMNS) for r in recs]
    csv = out / "microgravity_vs_payload.csv"
    csv.write_text("\n".join(lines) + "\n")
    files = {"csv": csv}
    if plots:
        files["plot"] = plot_curve(recs, out / "microgravity_vs_payload.png", title)
    return files
