"""``hylaunch optimize FILE``: optimal ascent of a launcher file (3-DOF direct collocation).

Thin: :func:`hylaunch.studies.optimal.ascent_run.optimise_ascent` solves the problem from
the file's 6-DOF flight; :mod:`hylaunch.studies.optimal.ascent_output` writes the optimum
(TOML), the trajectory (CSV), the plots and a launcher file flying the optimal steering,
which ``--fly`` flies in 6-DOF to compare with the 3-DOF prediction.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli.options import (
    Json,
    OutDir,
    check_int,
    hidden_alias,
    output_folder,
    parse_heat_flux,
    parse_load_factor,
    parse_meshes,
    parse_q_alpha,
    pick,
    quantity_option,
    units_text,
)
from hylaunch.errors import InputError
from hylaunch.units import G0, parse_quantity

#: default intervals per burn phase: the hot-staged shipped launcher reaches IPOPT's
#: iteration limit on 8 and converges on 12 (``test_seed_launcher_optimum_on_target_orbit``)
DEFAULT_MESH = 12

#: valid ranges of the ascent limits, SI (q alpha [Pa rad], q [Pa], axial [m/s^2], [W/m^2])
KPA_DEG = 1e3 * math.pi / 180.0
Q_ALPHA_RANGE = (1.0 * KPA_DEG, 1e4 * KPA_DEG)
Q_RANGE = (1e3, 1e7)
AXIAL_RANGE = (1.0 * G0, 100.0 * G0)
HEAT_RANGE = (1.0, 1e6)
Q_ALPHA_RANGE_TEXT = "1 to 10000 kPa deg"
Q_RANGE_TEXT = "1 kPa to 10 MPa"
AXIAL_RANGE_TEXT = "1 to 100 g"
HEAT_RANGE_TEXT = "1 W/m^2 to 1 MW/m^2"


def _limits(q_alpha, q_max, axial, heat, q_alpha_old, q_max_old, axial_old, heat_old) -> dict:
    """The ascent limits in SI from the options (or their earlier spellings, bare numbers
    in kPa deg, kPa, g and W/m^2), each checked against its range with the option named."""
    key, text = pick(q_alpha, "--q-alpha-max", q_alpha_old, "--q-alpha-max-kPa-deg")
    text = "150 kPa deg" if text is None else text
    out = {"q_alpha_max_Pa_rad": parse_q_alpha(str(text), key=key, lo=Q_ALPHA_RANGE[0],
                                               hi=Q_ALPHA_RANGE[1])}  # fmt: skip
    key, text = pick(q_max, "--q-max", q_max_old, "--q-max-kPa")
    if text is None:
        out["q_max_Pa"] = None
    else:
        unit = "kPa" if key == "--q-max-kPa" else "Pa"
        out["q_max_Pa"] = parse_quantity(text, "pressure", key=key, default_unit=unit,
                                         minimum=Q_RANGE[0], maximum=Q_RANGE[1])  # fmt: skip
    key, text = pick(axial, "--axial-max", axial_old, "--axial-g-max")
    out["axial_g_max"] = (
        None if text is None
        else parse_load_factor(str(text), key=key, lo=AXIAL_RANGE[0], hi=AXIAL_RANGE[1]) / G0
    )  # fmt: skip
    key, text = pick(heat, "--heat-flux-max", heat_old, "--heat-flux-max-W-m2")
    text = "1135 W/m^2" if text is None else text
    out["heat_flux_max_W_m2"] = parse_heat_flux(str(text), key=key, lo=HEAT_RANGE[0],
                                                hi=HEAT_RANGE[1])  # fmt: skip
    return out


def optimize(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="launcher file (TOML)")],
    out: OutDir = Path("out/optimize"),
    objective: Annotated[
        str,
        typer.Option(
            "--objective",
            metavar="NAME",
            help="final-mass (mass in orbit with the file's payload) or payload (maximum "
            "payload; does not converge reliably yet)",
        ),
    ] = "final-mass",
    mesh: Annotated[
        str,
        typer.Option(
            "--mesh",
            metavar="N[,N...]",
            help="intervals per burn phase, coarse to fine (e.g. 12,24)",
        ),
    ] = str(DEFAULT_MESH),
    hessian: Annotated[
        str, typer.Option("--hessian", metavar="NAME", help="exact or lbfgs")
    ] = "exact",
    restart: Annotated[
        bool, typer.Option("--restart/--no-restart", help="cutoff, coast and circularisation")
    ] = True,
    q_alpha_max: Annotated[
        str | None,
        typer.Option(
            "--q-alpha-max",
            metavar="PRESSURE ANGLE",
            help="q alpha limit of the ascent: a pressure unit ("
            f"{units_text('pressure')}) and an angle unit (deg, rad), e.g. '150 kPa deg'; "
            f"a bare number in kPa deg; {Q_ALPHA_RANGE_TEXT} (default: 150 kPa deg)",
        ),
    ] = None,
    q_max: Annotated[
        str | None,
        quantity_option(
            "--q-max",
            f"dynamic pressure limit ({Q_RANGE_TEXT})",
            "pressure",
            "50 kPa",
            default="none",
        ),
    ] = None,
    axial_max: Annotated[
        str | None,
        typer.Option(
            "--axial-max",
            metavar="ACCELERATION",
            help="axial load limit: g (default), m/s^2, e.g. '6 g'; "
            f"{AXIAL_RANGE_TEXT} (default: none)",
        ),
    ] = None,
    heat_max: Annotated[
        str | None,
        typer.Option(
            "--heat-flux-max",
            metavar="HEAT_FLUX",
            help="payload heating limit after the jettison imposed on the optimum, below the "
            "1135 W/m^2 criterion for a margin: W/m^2 (default), kW/m^2, MW/m^2, W/cm^2, "
            f"e.g. '800 W/m^2'; {HEAT_RANGE_TEXT} (default: 1135 W/m^2)",
        ),
    ] = None,
    fly: Annotated[
        bool, typer.Option("--fly/--no-fly", help="fly the optimal steering in 6-DOF and compare")
    ] = True,
    max_iter: Annotated[
        int,
        typer.Option("--max-iter", metavar="N", help="IPOPT iterations per mesh [-], 10 to 20,000"),
    ] = 1500,
    verbose: Annotated[bool, typer.Option("--verbose", help="IPOPT's iteration log")] = False,
    q_alpha_old: Annotated[float | None, hidden_alias("--q-alpha-max-kPa-deg")] = None,
    q_max_old: Annotated[float | None, hidden_alias("--q-max-kPa")] = None,
    axial_old: Annotated[float | None, hidden_alias("--axial-g-max")] = None,
    heat_old: Annotated[float | None, hidden_alias("--heat-flux-max-W-m2")] = None,
    as_json: Json = False,
) -> None:
    """Optimise the ascent of a launcher file to its target orbit (maximum payload or final
    mass) under the ascent constraints; write optimum.toml, trajectory.csv, ascent.png and
    launcher_optimised.toml in --out."""
    from hylaunch.cases.flight_file import file_kind
    from hylaunch.cases.launcher import fly_launcher, load_launcher
    from hylaunch.io.config import check_file, read_toml
    from hylaunch.studies.optimal.ascent_ocp import AscentOptions
    from hylaunch.studies.optimal.ascent_output import write_all
    from hylaunch.studies.optimal.ascent_run import optimise_ascent

    check_file(file, "FILE")
    if objective not in ("payload", "final-mass"):
        raise InputError(f"--objective {objective!r}: need payload or final-mass")
    if hessian not in ("exact", "lbfgs"):
        raise InputError(f"--hessian {hessian!r}: need exact or lbfgs")
    check_int("--max-iter", max_iter, 10, 20_000)
    meshes = parse_meshes(mesh)
    limits = _limits(
        q_alpha_max, q_max, axial_max, heat_max, q_alpha_old, q_max_old, axial_old, heat_old
    )
    output_folder(out)
    data = read_toml(file)
    kind = file_kind(data, file)
    if kind != "launcher":
        raise InputError(f"FILE = {str(file)!r}: kind = {kind!r}; optimize needs a launcher file")
    case = load_launcher(file)
    if case.plan.target_alt_m is None or case.plan.inclination_rad is None:
        raise InputError(
            f"FILE = {str(file)!r}: optimize needs mission.target_altitude_m and "
            "mission.inclination_deg (an orbit mission)"
        )
    opts = AscentOptions(
        objective="payload" if objective == "payload" else "final_mass",
        circularise=restart,
        **limits,
    )
    log = (lambda s: None) if as_json else (lambda s: typer.echo(s, err=True))
    log(f"flying {file} in 6-DOF for the initial guess ...")
    flight = fly_launcher(case)
    res = optimise_ascent(
        case,
        flight,
        opts,
        meshes=meshes,
        hessian="exact" if hessian == "exact" else "limited-memory",
        max_iter=max_iter,
        log=log,
        verbose=verbose,
    )
    files = write_all(res, case, data, out)
    summary = {
        "file": str(file),
        "converged": res.success,
        "status": res.status,
        "iterations": res.iterations,
        "wall_s": round(res.solve_s, 2),
        "payload_kg": res.payload_kg,
        "added_payload_kg": res.added_payload_kg,
        "final_mass_kg": res.final_mass_kg,
        "margin_kg": res.margin_kg,
        "kick_deg": res.kick_deg,
        "file_6dof_insertion_mass_kg": flight.summary.get("insertion_mass_kg"),
        "written": {k: str(v) for k, v in files.items()},
    }
    if fly:
        log("flying the optimal steering in 6-DOF ...")
        f6 = fly_launcher(load_launcher(files["launcher"]))
        s = f6.summary
        m6 = s.get("insertion_mass_kg")
        summary["flown_6dof"] = {
            "mission_achieved": s.get("mission_achieved"),
            "perigee_km": s.get("perigee_km"),
            "apogee_km": s.get("apogee_km"),
            "inclination_deg": s.get("inclination_deg"),
            "insertion_mass_kg": m6,
            "relative_difference_final_mass": None
            if m6 is None
            else (m6 - res.final_mass_kg) / res.final_mass_kg,
            "constraint_violations": s.get("constraint_violations"),
        }
    if as_json:
        typer.echo(json.dumps(summary, indent=2, default=float))
        return
    typer.echo(
        f"{'converged' if res.success else 'NOT converged'} ({res.status}), "
        f"{res.iterations} iterations, {res.solve_s:.1f} s"
    )
    typer.echo(
        f"payload {res.payload_kg:.3f} kg (added {res.added_payload_kg:+.3f} kg), final mass "
        f"{res.final_mass_kg:.3f} kg, stage margin {res.margin_kg:.3f} kg, kick "
        f"{res.kick_deg:.4f} deg"
    )
    if fly:
        f = summary["flown_6dof"]
        typer.echo(
            f"6-DOF with the optimal steering: achieved {f['mission_achieved']}, "
            f"{f['perigee_km']:.1f} x {f['apogee_km']:.1f} km, insertion mass "
            f"{f['insertion_mass_kg']:.3f} kg ({100 * f['relative_difference_final_mass']:+.2f} % "
            f"vs 3-DOF); violations: {f['constraint_violations'] or 'none'}"
        )
    for k, v in files.items():
        typer.echo(f"  {k}: {v}")
    if not res.success:
        raise typer.Exit(4)


def register(app: typer.Typer) -> None:
    """Add the ``optimize`` command to the top-level app (idempotent)."""
    if not any(c.name == "optimize" for c in app.registered_commands):
        app.command("optimize")(optimize)
