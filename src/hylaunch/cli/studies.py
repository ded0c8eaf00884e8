"""``hylaunch microgravity FILE`` and ``hylaunch sensitivity FILE``: the studies built on the
3-DOF ascent optimisation.

Thin: :func:`hylaunch.studies.microgravity_opt.microgravity_curve` solves the suborbital
problem (longest microgravity time) for each payload and
:func:`hylaunch.studies.microgravity_opt.write_outputs` writes the curve;
:func:`hylaunch.studies.sensitivity.sensitivities` re-optimises the ascent of a launcher
file for each variant (hybrid Isp, stage inert fractions, hybrid throttle level) and
:func:`hylaunch.studies.sensitivity.write_outputs` writes the table and the plot. Every
option is checked before anything runs; the output directory is created only when the
results are in.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli._sizing_common import check_out
from hylaunch.cli.optimize import DEFAULT_MESH
from hylaunch.cli.options import Json, OutDir, Plots, parse_meshes, units_text
from hylaunch.errors import InputError
from hylaunch.units import parse_quantity

EXIT_NOT_CONVERGED = 4

#: payload masses of the microgravity curve: (0, 100 t] [kg]
PAYLOAD_RANGE_KG = (0.0, 1.0e5)
_NONE = ("none", "")

_MESH = "intervals per burn phase, coarse to fine (e.g. 8,24) [-]"


def parse_payloads(text: str, key: str = "--payloads") -> list[float]:
    """Payload masses [kg] from ``"100,200,300 kg"`` (a unit after the last value applies to
    every bare value), ``"100 kg,0.2 t"`` or bare numbers (kg); each in (0, 100 t], no
    repeats."""
    items = [s.strip() for s in str(text).split(",")]
    if not items or any(not s for s in items):
        raise InputError(f"{key} = {text!r}: expected comma-separated masses, e.g. '100,200 kg'")
    m = re.match(r"^[-+.\deE]+\s*([A-Za-z]+)$", items[-1])
    common = m.group(1) if m else None
    bare = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")
    out = []
    for s in items:
        shown = f"{s} {common}" if common and bare.match(s) else s
        try:
            v = parse_quantity(shown, "mass", key=key, default_unit="kg")
        except InputError as exc:  # name the text as given, not the value with the unit added
            raise InputError(str(exc).replace(repr(shown), repr(str(text)))) from None
        if not PAYLOAD_RANGE_KG[0] < v <= PAYLOAD_RANGE_KG[1]:
            raise InputError(
                f"{key} = {text!r} ({v:.6g} kg): each payload must be in (0, 100000] kg"
            )
        out.append(v)
    if len(set(out)) != len(out):
        raise InputError(f"{key} = {text!r}: a payload is repeated")
    return out


def parse_fractions(text: str, key: str, lo: float, hi: float) -> tuple[float, ...]:
    """Comma-separated fractions from ``"-5%,+5%"`` or ``"-0.05,0.05"`` [-]; ``"none"`` is
    the empty tuple. Each must lie in [lo, hi] (shown in percent in the error)."""
    if str(text).strip().lower() in _NONE:
        return ()
    out = []
    for s in str(text).split(","):
        s = s.strip()
        pct = s.endswith("%")
        try:
            v = float(s[:-1] if pct else s) / (100.0 if pct else 1.0)
        except ValueError:
            raise InputError(
                f"{key} = {text!r}: expected comma-separated fractions or percentages, "
                "e.g. '-5%,+5%', or 'none'"
            ) from None
        if not math.isfinite(v) or not lo <= v <= hi:
            raise InputError(
                f"{key} = {text!r} ({100 * v:.6g} %): each must be in "
                f"[{100 * lo:g}, {100 * hi:g}] %"
            )
        out.append(v)
    if len(set(out)) != len(out):
        raise InputError(f"{key} = {text!r}: a value is repeated")
    return tuple(out)


def _check_launcher(file: Path, verb: str):
    """The launcher case of FILE (validated); an InputError for another kind."""
    from hylaunch.cases.flight_file import file_kind
    from hylaunch.cases.launcher import validate_launcher
    from hylaunch.io.config import check_file, read_toml

    check_file(file, "FILE")
    data = read_toml(file)
    kind = file_kind(data, file)
    if kind != "launcher":
        raise InputError(f"FILE = {str(file)!r}: kind = {kind!r}; {verb} needs a launcher file")
    return validate_launcher(data, file)


def _log(as_json: bool):
    return (lambda s: None) if as_json else (lambda s: typer.echo(s, err=True))


def _finish(doc: dict, lines: list[str], files: dict, failure: str, as_json: bool) -> None:
    """Print a study's result (``doc`` plus the files written as JSON, or its text lines and
    the files), then exit 4 with ``failure`` on stderr if it is not empty."""
    if as_json:
        written = {k: str(v) for k, v in files.items()}
        typer.echo(json.dumps({**doc, "written": written}, indent=2, default=float))
    else:
        for line in lines:
            typer.echo(line)
        for k, v in files.items():
            typer.echo(f"  {k}: {v}")
    if failure:
        typer.echo(f"{failure} (outputs written)", err=True)
        raise typer.Exit(EXIT_NOT_CONVERGED)


def microgravity(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="suborbital launcher file (TOML)")],
    payloads: Annotated[
        str,
        typer.Option(
            "--payloads",
            metavar="MASS[,MASS...]",
            help=f"payload masses, comma-separated: {units_text('mass')}; a unit after the "
            "last value applies to all, e.g. '100,200,300 kg'; each in (0, 100000] kg",
        ),
    ] = "100,200,300,400,500 kg",
    out: OutDir = Path("out/microgravity"),
    mesh: Annotated[str, typer.Option("--mesh", metavar="N[,N...]", help=_MESH)] = "8",
    plots: Plots = True,
    as_json: Json = False,
) -> None:
    """Longest microgravity time (below 1e-4 g, above 100 km) against payload mass of a
    suborbital launcher, optimised over the trajectory (3-DOF collocation); write
    microgravity_vs_payload.csv and .png in --out. Exit 4 if a point did not converge."""
    from hylaunch.studies.microgravity_opt import microgravity_curve, write_outputs

    masses = parse_payloads(payloads)
    meshes = parse_meshes(mesh)
    check_out(out)
    case = _check_launcher(file, "microgravity")
    if case.config.mission.mode != "suborbital":
        raise InputError(
            f"FILE = {str(file)!r}: mission.mode = {case.config.mission.mode!r}; "
            "microgravity needs a suborbital launcher file (mission.mode = 'suborbital')"
        )
    log = _log(as_json)
    log(f"{len(masses)} payload(s), one optimisation each")
    recs = microgravity_curve(file, masses, meshes, log=log)
    files = write_outputs(recs, out, Path(file).stem, plots)
    bad = [r["payload_kg"] for r in recs if not r["converged"]]
    lines = []  # the text output (the JSON carries the records)
    for r in [] if as_json else recs:
        if r.get("file_6dof_microgravity_s") is not None:
            lines.append(
                f"the file's 6-DOF flight at {r['file_payload_kg']:.1f} kg: "
                f"{r['file_6dof_microgravity_s']:.1f} s of microgravity"
            )
        lines.append(
            f"{r['payload_kg']:8.1f} kg  {r['microgravity_s']:7.1f} s  apogee "
            f"{r['apogee_km']:7.1f} km  kick {r['kick_deg']:.3f} deg  "
            f"{'ok' if r['converged'] else 'NOT converged'}"
        )
    _finish(
        {"file": str(file), "points": recs},
        lines,
        files,
        f"not converged at {', '.join(f'{p:g}' for p in bad)} kg" if bad else "",
        as_json,
    )


def sensitivity(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="launcher file (TOML)")],
    out: OutDir = Path("out/sensitivity"),
    isp_change: Annotated[
        str,
        typer.Option(
            "--isp-change",
            metavar="FRACTION[,...]",
            help="relative changes of the hybrid stages' Isp (vacuum thrust at the same "
            "mass flow): % or a fraction [-], e.g. '-5%,+5%'; each in [-50, 50] %; 'none' "
            "skips them",
        ),
    ] = "-5%,+5%",
    inert_change: Annotated[
        str,
        typer.Option(
            "--inert-change",
            metavar="FRACTION[,...]",
            help="relative changes of each stage's inert mass: % or a fraction [-], e.g. "
            "'-10%,+10%'; each in [-90, 200] %; 'none' skips them",
        ),
    ] = "-10%,+10%",
    throttle: Annotated[
        str,
        typer.Option(
            "--throttle",
            metavar="LEVEL[,...]",
            help="throttle levels of the hybrids (thrust and mass flow x L, burn / L): % or a "
            "fraction [-], e.g. '80%,90%'; each in [10, 100] %; 'none' skips them",
        ),
    ] = "80%,90%",
    objective: Annotated[
        str,
        typer.Option(
            "--objective",
            metavar="NAME",
            help="final-mass (mass in orbit with the file's payload; the plot shows the "
            "propellant margin) or payload (maximum payload; does not converge reliably yet)",
        ),
    ] = "final-mass",
    mesh: Annotated[str, typer.Option("--mesh", metavar="N[,N...]", help=_MESH)] = str(
        DEFAULT_MESH
    ),
    plots: Plots = True,
    as_json: Json = False,
) -> None:
    """Sensitivities of the optimal ascent of a launcher file to the hybrids' Isp, each
    stage's inert fraction and the hybrids' throttle level (one optimisation per variant,
    warm-started from the nominal); write sensitivity.csv and .png in --out. Exit 4 if a
    variant did not converge."""
    from hylaunch.studies.sensitivity import sensitivities, write_outputs

    if objective not in ("payload", "final-mass"):
        raise InputError(f"--objective {objective!r}: need payload or final-mass")
    isp = parse_fractions(isp_change, "--isp-change", -0.5, 0.5)
    inert = parse_fractions(inert_change, "--inert-change", -0.9, 2.0)
    levels = parse_fractions(throttle, "--throttle", 0.1, 1.0)
    if not (isp or inert or levels):
        raise InputError(
            "--isp-change, --inert-change and --throttle are all 'none': nothing to vary"
        )
    meshes = parse_meshes(mesh)
    check_out(out)
    case = _check_launcher(file, "sensitivity")
    if case.plan.target_alt_m is None or case.plan.inclination_rad is None:
        raise InputError(
            f"FILE = {str(file)!r}: sensitivity needs mission.target_altitude_m and "
            "mission.inclination_deg (an orbit mission)"
        )
    obj = "payload" if objective == "payload" else "final_mass"
    log = _log(as_json)
    n_stages = max(c.stage for c in case.stack.configurations)
    n = 1 + len(isp) + n_stages * len(inert) + len(levels)
    log(f"{n} optimisations (the nominal and {n - 1} variants)")
    recs = sensitivities(
        file, isp=isp, inert_rel=inert, throttle=levels, meshes=meshes, log=log, objective=obj
    )
    files = write_outputs(recs, out, obj, plots)
    bad = [f"{r['variant']} = {r['value']:.4g}" for r in recs if not r["converged"]]
    lines = [
        f"{r['variant']:14s} {r['value']:9.4f}  payload {r['payload_kg']:8.3f} kg, "
        f"final mass {r['final_mass_kg']:8.3f} kg, margin {r['margin_kg']:7.3f} kg"
        f"{'' if r['converged'] else '  NOT converged'}"
        for r in ([] if as_json else recs)
    ]
    _finish(
        {"file": str(file), "objective": obj, "variants": recs},
        lines,
        files,
        f"not converged: {'; '.join(sorted(set(bad)))}" if bad else "",
        as_json,
    )


def register(app: typer.Typer) -> None:
    """Add the ``microgravity`` and ``sensitivity`` commands to the top-level app
    (idempotent)."""
    names = {c.name for c in app.registered_commands}
    if "microgravity" not in names:
        app.command("microgravity")(microgravity)
    if "sensitivity" not in names:
        app.command("sensitivity")(sensitivity)
