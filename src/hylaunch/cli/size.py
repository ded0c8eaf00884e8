"""``hylaunch size MISSION.toml``: minimum lift-off mass of a launcher for a payload and a
target orbit, the motors designed and the complete mass model in the loop.

Thin: :func:`hylaunch.studies.sizing.run.size_vehicle` sizes,
:func:`hylaunch.studies.sizing.output.write_outputs` writes summary.toml, iterations.csv,
sizing.png, the launcher file and its motors into --out.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli._sizing_common import check_out, read_guidance, read_losses, read_start
from hylaunch.cli.options import Json, OutDir
from hylaunch.errors import InputError


def size(
    mission: Annotated[Path, typer.Argument(metavar="MISSION", help="sizing mission file (TOML)")],
    out: OutDir = Path("out/size"),
    fly: Annotated[
        bool,
        typer.Option(
            "--fly/--no-fly",
            help="optimise the design's ascent (3-DOF collocation), recalibrate the ascent "
            "losses on it and fly its steering in 6-DOF",
        ),
    ] = True,
    prefix: Annotated[
        str,
        typer.Option(
            "--prefix",
            metavar="NAME",
            help="name prefix of the written launcher and motor files (letters, digits, _, -)",
        ),
    ] = "sized",
    losses: Annotated[
        Path | None,
        typer.Option(
            "--losses",
            metavar="FILE",
            help="summary.toml of a previous hylaunch size: start from its design, its "
            "calibrated ascent losses and its ascent program (default: the file's starts, "
            "built-in losses, the template's program)",
        ),
    ] = None,
    as_json: Json = False,
) -> None:
    """Size a launcher for minimum lift-off mass (motors designed, complete mass model);
    write summary.toml, iterations.csv, sizing.png, PREFIX_launcher.toml and motors/ in
    --out. Exit 4 when no feasible design is found or the 6-DOF flight misses the orbit."""
    from hylaunch.studies.sizing.mission import load_sizing_mission
    from hylaunch.studies.sizing.output import REFERENCE_LAUNCHERS, summary_dict, write_outputs
    from hylaunch.studies.sizing.run import size_vehicle

    if not prefix.replace("_", "").replace("-", "").isalnum():
        raise InputError(f"--prefix {prefix!r}: need letters, digits, '_' or '-'")
    check_out(out)
    m = load_sizing_mission(mission)
    start_losses = guidance = guess_file = None
    if losses is not None:
        from hylaunch.io.config import check_file

        check_file(losses, "--losses")
        start_losses = read_losses(losses)
        start = read_start(losses)
        guidance = read_guidance(losses)
        near = sorted(losses.parent.glob("*_launcher.toml"))
        guess_file = near[0] if len(near) == 1 else None
        if start is not None and len(start) == len(m.stages):
            m = m.with_start(start)
        if len(start_losses.gravity_m_s2) != len(m.stages):
            raise InputError(
                f"--losses {losses}: {len(start_losses.gravity_m_s2)} stages, the mission has "
                f"{len(m.stages)}"
            )
    log = (lambda s: None) if as_json else (lambda s: typer.echo(s, err=True))
    log(
        f"sizing {m.spec.name}: {m.spec.payload.mass_kg:g} kg to {m.spec.orbit.altitude_km:g} km, "
        f"{len(m.variables())} design variables"
    )
    with tempfile.TemporaryDirectory(prefix="hylaunch-size-") as work:
        res = size_vehicle(m, Path(work), log=log, fly=fly, prefix=prefix, losses=start_losses,
                           guidance=guidance, guess_file=guess_file)  # fmt: skip
    files = write_outputs(res, out, prefix)
    doc = summary_dict(res)
    ok = res.feasible and (not res.checks or (res.final_check or res.checks[-1]).achieved)
    if as_json:
        doc["written"] = {k: str(v) for k, v in files.items()}
        typer.echo(json.dumps(doc, indent=2, default=float))
    else:
        r = doc["result"]
        typer.echo(
            f"{'converged' if res.converged else 'NOT converged'} after {r['iterations']} "
            f"iterations, {res.wall_s:.0f} s; {'feasible' if res.feasible else 'NOT feasible'}"
            + (f": {res.reason}" if res.reason else "")
        )
        typer.echo(
            f"lift-off mass {r['liftoff_kg']:.1f} kg (T/W {r['liftoff_thrust_to_weight']:.2f})"
        )
        for k, s in enumerate(doc["stage"], start=1):
            typer.echo(
                f"  stage {k} ({s['kind']}, {s['propellants']}): propellant "
                f"{s['propellant_kg']:.1f} kg, burn {s['burn_time_s']:.1f} s, pc "
                f"{s['pc_bar']:.1f} bar, eps "
                f"{s['expansion_ratio']:.1f}"
                + (f", O/F {s['of']:.2f}" if "of" in s else "")
                + (
                    f"; inert fraction {100 * s['inert_fraction']:.1f} %"
                    if "inert_fraction" in s
                    else ""
                )
            )
        if "optimum_3dof" in doc:
            o = doc["optimum_3dof"]
            typer.echo(
                f"optimal ascent (3-DOF, {o['status']}): margin {o['margin_m_s']:+.0f} m/s "
                f"({o['propellant_left_kg']:.2f} kg left) after {o['calibrations']} "
                "calibrations"
                + (f", payload changed {o['payload_change_kg']:+.2f} kg" if o["payload_change_kg"]
                   else "")
            )  # fmt: skip
        if "flight_6dof" in doc:
            f = doc["flight_6dof"]
            typer.echo(
                f"6-DOF ({f['control']} loop, optimal steering): margin "
                f"{f['margin_m_s']:+.0f} m/s, "
                f"{f['perigee_km']:.1f} x {f['apogee_km']:.1f} km, "
                f"{'orbit reached' if f['mission_achieved'] else 'orbit NOT reached'}"
                + (f"; violations: {f['violations']}" if f["violations"] else "")
            )
        typer.echo("for scale (lift-off mass, payload to LEO):")
        for n, mk, p, _ in REFERENCE_LAUNCHERS:
            typer.echo(f"  {n}: {mk:.0f} kg, {p} kg")
        for k, v in files.items():
            typer.echo(f"  {k}: {v}")
    if not ok:
        raise typer.Exit(4)


def register(app: typer.Typer) -> None:
    """Add the ``size`` command to the top-level app (idempotent)."""
    if not any(c.name == "size" for c in app.registered_commands):
        app.command("size")(size)
