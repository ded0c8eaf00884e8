"""``hylaunch retune FILE [--out NEW.toml | --in-place]``: re-tune a launcher's ascent program.

Thin: :func:`hylaunch.studies.ascent.retune_file` searches the pitch kick and the upper
stages' final (and, with ``--theta0``, initial) pitch angles by Nelder-Mead, flying the
mission once per evaluation, for the largest delta-v margin that meets the acceptance
criteria. The file given is read, never written, unless ``--in-place``; by default the tuned
file is ``FILE`` with ``_retuned`` before its suffix, next to it.
"""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli.options import Json, check_int, hidden_alias, output_file
from hylaunch.errors import InputError

_OUT = (
    "tuned launcher file to write (default: FILE with '_retuned' before the suffix, next to FILE)"
)
#: range of --evals [-]
EVALS_RANGE = (1, 10_000)
_EVALS = "largest number of flights of the search [-], 1 to 10,000"
_CRITERIA = (
    "coast_min_altitude_km",
    "transfer_perigee_km",
    "max_heat_flux_after_jettison_W_m2",
    "max_q_alpha_kPa_deg",
    "constraint_violations",
)


def default_out(file: Path) -> Path:
    """``dir/name_retuned.toml`` for ``dir/name.toml``."""
    return file.with_name(f"{file.stem}_retuned{file.suffix or '.toml'}")


def retune(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="launcher file (TOML)")],
    out: Annotated[Path | None, typer.Option("--out", metavar="NEW.toml", help=_OUT)] = None,
    in_place: Annotated[
        bool, typer.Option("--in-place", help="overwrite FILE with the tuned program")
    ] = False,
    evals: Annotated[int, typer.Option("--evals", metavar="N", help=_EVALS)] = 100,
    theta0: Annotated[
        bool,
        typer.Option(
            "--theta0/--no-theta0",
            help="also tune the upper stages' initial pitch angles (a lofted ascent)",
        ),
    ] = False,
    progress: Annotated[
        bool, typer.Option("--progress/--no-progress", help="progress bar on stderr")
    ] = True,
    as_json: Json = False,
    write_alias: Annotated[bool, hidden_alias("--write")] = False,
) -> None:
    """Re-tune the ascent program (pitch kick, upper-stage pitch angles) of a launcher file
    and write the tuned file; FILE is left as it is unless --in-place."""
    from hylaunch.cases.flight_file import file_kind
    from hylaunch.cases.launcher import load_launcher
    from hylaunch.io.config import check_file, read_toml

    check_file(file, "FILE")
    check_int("--evals", evals, *EVALS_RANGE)
    in_place = in_place or write_alias
    if in_place and out is not None:
        raise InputError("give either --out or --in-place, not both")
    target = file if in_place else (out if out is not None else default_out(file))
    if not in_place and target.resolve() == file.resolve():
        raise InputError(
            f"--out = {str(target)!r}: is FILE itself; give --in-place to overwrite it"
        )
    output_file(target, "FILE" if in_place else "--out")
    _check_references(file, target)
    kind = file_kind(read_toml(file), file)
    if kind != "launcher":
        raise InputError(f"FILE = {str(file)!r}: kind = {kind!r}; retune tunes a launcher file")
    case = load_launcher(file)  # validates the file (exit 2, nothing written) before the search
    params, margin, crit, text = _search(file, case, evals, theta0, progress)
    target.write_text(text)
    result = {
        "file": str(file),
        "written": str(target),
        "kick_deg": params[0],
        "params_deg": params,
        "margin_m_s": margin,
        "criteria": None if crit is None else {k: crit[k] for k in _CRITERIA if k in crit},
    }
    if as_json:
        print(json.dumps(result, indent=2, default=str))
        return
    print(
        "kick_deg, thetaf_deg..."
        + (", theta0_deg..." if theta0 else "")
        + f": {[round(v, 4) for v in params]}; delta-v margin {margin:.0f} m/s"
    )
    for k, v in (result["criteria"] or {}).items():
        print(f"  {k}: {v}")
    print(f"tuned file written to {target}")


# a key naming another file (motor_file, thrust_curve, ...) with a relative path
_REFERENCE = re.compile(r'^\s*(\w*(?:_file|curve)\w*)\s*=\s*"([^"]+)"', re.M)


def _check_references(file: Path, target: Path) -> None:
    """A tuned file written to another folder than FILE would lose the files FILE names by a
    relative path (they are relative to the file's own folder): an InputError naming one."""
    if target.parent.resolve() == file.parent.resolve():
        return
    for key, ref in _REFERENCE.findall(file.read_text(encoding="utf-8")):
        if not Path(ref).is_absolute():
            raise InputError(
                f"--out = {str(target)!r}: not in the folder of FILE, whose {key} = {ref!r} "
                f"is relative to it; write the tuned file in {file.parent} (the default) or "
                "give absolute paths in FILE"
            )


def _search(file: Path, case, evals: int, theta0: bool, show: bool):
    """retune_file with a progress bar on stderr (flights flown, best margin so far)."""
    from hylaunch.studies import ascent

    if not show:
        return ascent.retune_file(file, evals, free_theta0=theta0, case=case)
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    bar = Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(file=sys.stderr),
        transient=False,
    )
    with bar:
        task = bar.add_task("ascent search (flights)", total=evals)

        def tick(n: int, best: float) -> None:
            bar.update(task, completed=min(n, evals), description=f"best margin {best:.0f} m/s")

        return ascent.retune_file(file, evals, free_theta0=theta0, progress=tick, case=case)


def register(app: typer.Typer) -> None:
    """Add the ``retune`` command to the top-level app (idempotent)."""
    if not any(c.name == "retune" for c in app.registered_commands):
        app.command("retune")(retune)
