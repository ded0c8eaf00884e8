"""Sensitivities of the optimal payload to orbit: the hybrids' specific impulse, each
stage's inert mass, and the hybrids' throttle level.

Each variant is the launcher file's configurations changed as below and re-optimised for
the maximum payload (:func:`hylaunch.studies.optimal.ascent_run.optimise_ascent`, warm
started from the nominal optimum):

- Isp x (1 + d) of the hybrid stages: vacuum thrust x (1 + d) at the same mass flow (the
  propellant load and burn time unchanged);
- inert mass of stage k + dm: every configuration that still carries stage k is heavier by
  dm (reported against the stage's inert fraction m_inert / (m_inert + m_prop));
- throttle level L of the hybrids: thrust and mass flow x L and the record stretched by 1/L
  (F_L(t) = L F(L t), same propellant and, to first order, the same Isp: the chamber
  pressure's effect on c* and the nozzle's on C_F are neglected; ASSUMPTION).

Command: ``hylaunch sensitivity examples/seed_launcher.toml --out out/sensitivity``
(writes sensitivity.csv and sensitivity.png, :func:`write_outputs`).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np


def _isp(stages: set[int], factor: float, stage_of):
    def mod(burns, drops):
        out = []
        for i, b in enumerate(burns):
            if stage_of[i] in stages and b.time_s:
                b = replace(b, thrust_vac_N=tuple(f * factor for f in b.thrust_vac_N))
            out.append(b)
        return tuple(out), drops, 0.0

    return mod


def _inert(stage: int, dm_kg: float, stage_of):
    def mod(burns, drops):
        out = []
        for i, b in enumerate(burns):
            if stage_of[i] <= stage:
                b = replace(
                    b,
                    initial_mass_kg=b.initial_mass_kg + dm_kg,
                    final_mass_kg=b.final_mass_kg + dm_kg,
                )
            out.append(b)
        return tuple(out), drops, dm_kg

    return mod


def _throttle(stages: set[int], level: float, stage_of):
    def mod(burns, drops):
        out = []
        for i, b in enumerate(burns):
            if stage_of[i] in stages and b.time_s:
                b = replace(
                    b,
                    time_s=tuple(t / level for t in b.time_s),
                    thrust_vac_N=tuple(f * level for f in b.thrust_vac_N),
                    choked=b.choked,
                    mdot_kg_s=tuple(m * level for m in b.mdot_kg_s),
                )
            out.append(b)
        return tuple(out), drops, 0.0

    return mod


def stage_inert_kg(case) -> dict[int, tuple[float, float]]:
    """(inert mass, propellant) [kg] per stage from the stack summary."""
    out = {}
    for k, s in enumerate(case.stack.summary()["stages"], start=1):
        prop = s["propellant_expelled_kg"]
        inert = s["structure_kg"] + s["motor_burnout_kg"]
        out[k] = (inert, prop)
    return out


def sensitivities(
    path,
    isp=(-0.05, 0.05),
    inert_rel=(-0.1, 0.1),
    throttle=(0.8, 0.9),
    meshes=(8,),
    log=None,
    objective: str = "final_mass",
) -> list[dict]:
    """The variants of the module docstring, each with its optimum: ``payload_kg`` (the
    maximum payload, objective "payload") and ``final_mass_kg`` (the mass in orbit with
    the file's payload, objective "final_mass")."""
    from hylaunch.cases.launcher import fly_launcher, load_launcher
    from hylaunch.studies.optimal.ascent_ocp import AscentOptions
    from hylaunch.studies.optimal.ascent_run import optimise_ascent

    say = log or (lambda s: None)
    case = load_launcher(path)
    stage_of = [c.stage for c in case.stack.configurations]
    n = max(stage_of)
    hybrids = {k for k in range(1, n + 1) if _is_hybrid(case, k)}
    opt = AscentOptions(objective=objective)
    say("nominal: flying the file and optimising ...")
    flight = fly_launcher(case)
    nom = optimise_ascent(case, flight, opt, meshes=meshes, log=say)
    seed = [p.as_guess() for p in nom.solutions[-1].phases]
    recs = [
        {
            "variant": "nominal",
            "parameter": "",
            "value": 0.0,
            "payload_kg": nom.payload_kg,
            "final_mass_kg": nom.final_mass_kg,
            "margin_kg": nom.margin_kg,
            "converged": nom.success,
        }
    ]
    runs = []
    for d in isp:
        runs.append(("isp", "hybrid Isp change [-]", d, _isp(hybrids, 1.0 + d, stage_of)))
    inert = stage_inert_kg(case)
    for k in range(1, n + 1):
        m_i, m_p = inert[k]
        for r in inert_rel:
            dm = r * m_i
            f = (m_i + dm) / (m_i + dm + m_p)
            runs.append(
                (f"inert_stage{k}", f"stage {k} inert fraction [-]", f, _inert(k, dm, stage_of))
            )
    for lv in throttle:
        runs.append(("throttle", "hybrid throttle level [-]", lv, _throttle(hybrids, lv, stage_of)))
    for i, (name, label, val, mod) in enumerate(runs, start=1):
        say(f"[{i}/{len(runs)}] {name} = {val:.4g} ...")
        res = optimise_ascent(case, flight, opt, meshes=meshes, log=say, guesses=seed, modify=mod)
        recs.append(
            {
                "variant": name,
                "parameter": label,
                "value": float(val),
                "payload_kg": res.payload_kg,
                "final_mass_kg": res.final_mass_kg,
                "margin_kg": res.margin_kg,
                "converged": res.success,
            }
        )
        say(f"  payload {res.payload_kg:.3f} kg ({'ok' if res.success else 'NOT converged'})")
    for k in range(1, n + 1) if inert_rel else ():
        m_i, m_p = inert[k]
        recs.append(
            {
                "variant": f"inert_stage{k}",
                "parameter": f"stage {k} inert fraction [-]",
                "value": m_i / (m_i + m_p),
                "payload_kg": nom.payload_kg,
                "final_mass_kg": nom.final_mass_kg,
                "margin_kg": nom.margin_kg,
                "converged": nom.success,
            }
        )
    return recs


def _is_hybrid(case, k: int) -> bool:
    st = case.config.stage[k - 1]
    name = (st.motor_file or "").lower()
    return "hybrid" in name or (k > 1 and "solid" not in name)


def plot(recs: list[dict], path, key: str = "margin_kg") -> Path:
    """One panel per parameter: the optimum (``key``: margin_kg, the propellant left in
    the last stage, or payload_kg) vs the parameter."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    nom = next(r for r in recs if r["variant"] == "nominal")
    groups: dict[str, list[dict]] = {}
    for r in recs:
        if r["variant"] != "nominal":
            groups.setdefault(r["variant"], []).append(r)
    fig, axs = plt.subplots(1, len(groups), figsize=(4 * len(groups), 3.8), squeeze=False)
    for ax, (name, rs) in zip(axs[0], groups.items(), strict=True):
        rs = sorted(rs, key=lambda r: r["value"])
        if name in ("isp", "throttle"):
            ref = 0.0 if name == "isp" else 1.0
            rs = sorted([*rs, {**nom, "value": ref}], key=lambda r: r["value"])
        x = np.array([r["value"] for r in rs])
        y = np.array([r[key] for r in rs])
        ax.plot(x, y, "o-")
        for r in rs:
            if not r["converged"]:
                ax.plot([r["value"]], [r[key]], "rx")
        ax.set_xlabel(next(r["parameter"] for r in rs if r["parameter"]))
        ax.set_ylabel("optimal payload [kg]" if key == "payload_kg" else "propellant margin [kg]")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return Path(path)


#: columns of sensitivity.csv, in order
CSV_COLUMNS = (
    "variant",
    "parameter",
    "value",
    "payload_kg",
    "final_mass_kg",
    "margin_kg",
    "converged",
)


def write_csv(recs: list[dict], path) -> Path:
    """The records of :func:`sensitivities` as CSV (:data:`CSV_COLUMNS`; the parameter
    label quoted)."""
    lines = [",".join(CSV_COLUMNS)] + [
        ",".join(f'"{r[k]}"' if k == "parameter" else str(r[k]) for k in CSV_COLUMNS) for r in recs
    ]
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def write_outputs(recs: list[dict], out, objective: str = "final_mass", plots: bool = True):
    """sensitivity.csv and (``plots``) sensitivity.png in the directory ``out`` (created):
    the plot shows the optimal payload for the payload objective, else the propellant
    margin. Returns {name: path}."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = {"csv": write_csv(recs, out / "sensitivity.csv")}
    if plots:
        key = "payload_kg" if objective == "payload" else "margin_kg"
        files["plot"] = plot(recs, out / "sensitivity.png", key)
    return files
