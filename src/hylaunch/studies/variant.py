"""The lightest 10 kg / 400 km variant of the paper's launcher: a simple one-parameter search.

Family of vehicles: the Table-1 propellant split scaled by one factor ``s``
(m_p,i = s m_p,i(Table 1), m_p,i(Table 1) = F t_b / (Isp g0) = 1718, 1509, 395 kg), with
shorter burns than Table 1 (60 / 120 / 150 s by default) so that the lift-off
thrust-to-weight is about 1.4 instead of 0.8. For each ``s`` the three motors are designed
by :func:`hylaunch.propulsion.design_solid` / :func:`~hylaunch.propulsion.design_hybrid`
(the same design choices as the paper's motors, :data:`hylaunch.propulsion.paper.PAPER_INPUTS`),
written as motor files, the launcher file is written and loaded like any user file, the
ascent program is tuned (:func:`hylaunch.studies.ascent.tune_ascent`, under the
acceptance criteria of :mod:`hylaunch.analysis.constraints`), and the delta-v margin at
insertion of a flight meeting them decides. Bisection on ``s`` finds the smallest
vehicle with a margin >= ``reserve_m_s``. This is a search over one family, not an
optimisation of the staging.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from hylaunch.propulsion import BurnRateLaw, design_hybrid, design_solid
from hylaunch.propulsion.config import motor_to_toml
from hylaunch.propulsion.paper import PAPER_INPUTS
from hylaunch.studies.ascent import plan_params, set_guidance, tune_ascent
from hylaunch.units import G0

TABLE1_PROPELLANT_KG = (1718.0, 1509.0, 395.0)  # F t_b / (Isp g0) of Table 1
TABLE1_FINS_M = {"root_chord_m": 0.9, "tip_chord_m": 0.45, "span_m": 0.5, "sweep_m": 0.45}
ISP_S = (243.0, 310.0, 310.0)  # delivered Isp of the designed motors (stage 1 at sea level)
# Stage-1 burn rate of the variant, pinned (the law of examples/motors/stage1_solid.toml
# when the variant was searched): 4.0 mm/s at 5 MPa, n = 0.35.
VARIANT_BURN_RATE = BurnRateLaw(a=4.0e-3 / (5.0e6**0.35), n=0.35)
VARIANT_BURN_RATE_SOURCE = "assumption: 4.0 mm/s at 5 MPa, n = 0.35 (low-rate AP/Al/HTPB)"


@dataclass(frozen=True)
class VariantSpec:
    """One member of the family: scale factor and burn times [s]."""

    scale: float
    burn_time_s: tuple[float, float, float] = (60.0, 120.0, 150.0)

    def thrust_N(self) -> tuple[float, ...]:
        """Average thrust of each motor: Isp g0 m_p / t_b [N] (stage 1 at sea level)."""
        return tuple(
            isp * G0 * self.scale * mp / tb
            for isp, mp, tb in zip(ISP_S, TABLE1_PROPELLANT_KG, self.burn_time_s, strict=True)
        )


def write_motor_files(spec: VariantSpec, out_dir: Path, prefix: str) -> list[str]:
    """Design the three motors of ``spec`` and write them as motor files; returns names."""
    out_dir.mkdir(parents=True, exist_ok=True)
    names = []
    f1, f2, f3 = spec.thrust_N()
    b1, b2, b3 = spec.burn_time_s
    d = PAPER_INPUTS["stage1_solid"]
    s1 = design_solid(
        d["propellant"], f1, b1, d["pc_Pa"], VARIANT_BURN_RATE,
        expansion_ratio=d["expansion_ratio"], p_amb_Pa=d["p_amb_Pa"],
        cstar_efficiency=d["cstar_efficiency"], name=f"{prefix}_stage1",
    )  # fmt: skip
    head = (
        f"# {prefix}_stage1: solid motor of the 400 km variant (hylaunch.studies.variant), "
        f"scale {spec.scale:.4f} of the Table-1 propellant,\n# {f1 / 1e3:.2f} kN average at "
        f"sea level for {b1:g} s; design choices of hylaunch.propulsion.paper.PAPER_INPUTS."
    )
    des = {"thrust_N": f1, "burn_time_s": b1, "isp_ambient": "sea-level"}
    text = motor_to_toml(
        s1.motor, s1.p_amb, description="variant stage-1 solid motor, BATES grain",
        propellant=d["propellant"], design=des, header=head,
        burn_rate_source=VARIANT_BURN_RATE_SOURCE,
    )  # fmt: skip
    names.append(_write(out_dir, f"{prefix}_stage1.toml", text))
    for k, (f, b) in enumerate(((f2, b2), (f3, b3)), start=2):
        d = PAPER_INPUTS[f"stage{k}_hybrid"]
        m = design_hybrid(
            d["fuel"], d["oxidizer"], f, b, d["pc_Pa"], d["of"], isp_target_s=310.0,
            p_amb_Pa=d["p_amb_Pa"], cstar_efficiency=d["cstar_efficiency"],
            name=f"{prefix}_stage{k}",
        )  # fmt: skip
        head = (
            f"# {prefix}_stage{k}: LOX / solid-methane hybrid of the 400 km variant "
            f"(hylaunch.studies.variant),\n# {f / 1e3:.2f} kN vacuum for {b:g} s; design "
            "choices of hylaunch.propulsion.paper.PAPER_INPUTS."
        )
        des = {"thrust_N": f, "burn_time_s": b, "isp_s": 310.0, "isp_ambient": "vacuum"}
        text = motor_to_toml(
            m.motor, m.p_amb, description="variant LOX / solid-methane pump-fed hybrid",
            fuel=d["fuel"], oxidizer=d["oxidizer"], design=des, header=head,
        )  # fmt: skip
        names.append(_write(out_dir, f"{prefix}_stage{k}.toml", text))
    return names


def _write(out_dir: Path, name: str, text: str) -> str:
    (out_dir / name).write_text(text)
    return name


def launcher_text(template: str, motor_paths: list[str], spec: VariantSpec, name: str) -> str:
    """The launcher file: ``template`` (the Table-1 file) with the variant's motors, name
    and the Table-1 fins scaled by s^(1/3) (geometric similarity)."""
    lines = []
    k, named = 0, False
    g = spec.scale ** (1.0 / 3.0)
    for line in template.splitlines():
        key = line.split("=")[0].strip()
        if key == "motor_file":
            line = f'motor_file = "{motor_paths[k]}"'
            k += 1
        elif key == "name" and not named:
            line, named = f'name = "{name}"', True
        elif key in TABLE1_FINS_M:
            line = f"{key} = {TABLE1_FINS_M[key] * g:.4f}"
        lines.append(line)
    return "\n".join(lines) + "\n"


def evaluate(spec: VariantSpec, template: str, work: Path, max_evals: int = 40):
    """Design, write, load, tune; returns (margin [m/s], launcher text, case, result).

    The margin is that of the best flight under the acceptance criteria
    (:mod:`hylaunch.analysis.constraints`) minus the penalty of any criterion it still
    violates, so a member that reaches the orbit only by violating one does not pass."""
    from hylaunch.analysis.constraints import flight_constraints
    from hylaunch.cases.launcher import load_launcher

    motors = write_motor_files(spec, work / "motors", f"v{spec.scale:.4f}".replace(".", "_"))
    text = launcher_text(template, [f"motors/{m}" for m in motors], spec, "variant")
    path = work / "variant.toml"
    path.write_text(text)
    case = load_launcher(path)
    plan, margin, res, _ = tune_ascent(case.stack, case.environment, case.plan, max_evals)
    if res is not None and not res.aborted:
        crit = flight_constraints(res, case.environment, case.stack)
        if crit["constraint_violations"]:
            margin = min(margin, 0.0) - crit["constraint_penalty_m_s"]
    return margin, set_guidance(text, plan_params(plan)), case, res


def lightest(template: str, work: Path, lo: float, hi: float, reserve_m_s: float = 50.0,
             iterations: int = 6, log=print):  # fmt: skip
    """Bisection on the scale factor between ``lo`` (fails) and ``hi`` (reaches orbit).

    Returns (scale, margin, launcher text, case) of the smallest passing member found.
    """
    best = None
    for s in (hi,):
        m, text, case, _ = evaluate(VariantSpec(s), template, work)
        log(f"scale {s:.4f}: lift-off {case.stack.liftoff_mass_kg:.0f} kg, margin {m:.0f} m/s")
        if m < reserve_m_s:
            raise RuntimeError(f"scale {s} does not reach the target (margin {m:.0f} m/s)")
        best = (s, m, text, case)
    for _ in range(iterations):
        s = 0.5 * (lo + hi)
        m, text, case, _ = evaluate(VariantSpec(s), template, work)
        log(f"scale {s:.4f}: lift-off {case.stack.liftoff_mass_kg:.0f} kg, margin {m:.0f} m/s")
        if m >= reserve_m_s:
            hi, best = s, (s, m, text, case)
        else:
            lo = s
    if not math.isfinite(best[1]):
        raise RuntimeError("no passing member")
    return best


def ship(spec: VariantSpec, text: str, examples: Path, margin_m_s: float, liftoff_kg: float):
    """Write the variant's motor files (``motors/seed400_sNNN_stageK.toml``, NNN the scale
    in hundredths) and its ideal-loop launcher file
    (``missions/seed_launcher_400km_scaled_ideal.toml``) into ``examples`` with a provenance
    header. The family's actuator file ``missions/seed_launcher_400km_scaled.toml`` (a
    larger member with the actuators' hardware and program) is not written here."""
    prefix = f"seed400_s{round(100 * spec.scale):03d}"
    motors = write_motor_files(spec, examples / "motors", prefix)
    body = launcher_text(text, [f"../motors/{m}" for m in motors], spec, "x")
    f1, f2, f3 = spec.thrust_N()
    b1, b2, b3 = spec.burn_time_s
    head = [
        "# The lightest 10 kg / 400 km circular variant found of the paper's launcher",
        f"# (hylaunch.studies.variant): the Table-1 propellant split scaled by {spec.scale:.4f},",
        f"# burns {b1:g} / {b2:g} / {b3:g} s at {f1 / 1e3:.2f} / {f2 / 1e3:.2f} / "
        f"{f3 / 1e3:.2f} kN (motors designed by hylaunch.propulsion",
        "# with the paper motors' design choices), pitch program tuned by",
        f"# hylaunch.studies.ascent. Lift-off mass {liftoff_kg:.0f} kg; delta-v margin at "
        f"insertion {margin_m_s:.0f} m/s.",
        "# Compare: the paper's text 1200 kg; SS-520-5 about 2.6 t for 3-4 kg; Lambda-4S 9.4 t",
        "# for 24 kg; Vanguard 10.25 t for 1.5 kg; Electron 12.5 t for 150-300 kg.",
        "# Units are in the key names (SI; angles in degrees).",
        "# Fly it: hylaunch fly examples/missions/seed_launcher_400km_scaled_ideal.toml "
        "--out out/seed400_scaled_ideal",
        "",
    ]
    lines = body.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("kind"))
    out = []
    named = False
    for ln in lines[start:]:
        if ln.startswith("name =") and not named:
            named = True
            ln = 'name = "seed launcher, lightest 10 kg / 400 km variant"'
        elif ln.startswith("description ="):
            ln = f'description = "Table-1 split scaled by {spec.scale:.4f}, shorter burns"'
        out.append(ln)
    path = examples / "missions" / "seed_launcher_400km_scaled_ideal.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(head + out) + "\n")
    return path
