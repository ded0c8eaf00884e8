"""``hylaunch report DIR [--out FILE]``: rebuild the HTML report of a flight's output directory.

Thin: :func:`hylaunch.report.html.write_report` reads ``summary.json``, ``vehicle.json``,
``input.toml`` and the PNG figures that ``hylaunch fly FILE --out DIR`` wrote, and writes one
self-contained page (docs/outputs.md).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

REPORT_SUFFIXES = (".html", ".htm")


def report_target(out: Path | None) -> None:
    """``--out`` checked before any work: an ``.html`` file (never one of the flight's other
    outputs, such as ``summary.json``) in an existing folder, not a folder itself. Errors are
    one line naming ``--out`` (:class:`hylaunch.errors.InputError`)."""
    from hylaunch.errors import InputError

    if out is None:
        return
    if out.is_dir():
        raise InputError(f"--out = {str(out)!r}: is a folder; name the .html file to write")
    if out.suffix.lower() not in REPORT_SUFFIXES:
        raise InputError(f"--out = {str(out)!r}: must name an .html file (the report page)")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"--out = {str(out)!r}: the folder {str(parent)!r} does not exist")


def report(
    directory: Annotated[Path, typer.Argument(metavar="DIR", help="output directory of fly")],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            metavar="FILE",
            help="report file to write, an .html file (default: DIR/report.html)",
        ),
    ] = None,
) -> None:
    """Rebuild DIR/report.html from the outputs of `hylaunch fly FILE --out DIR`."""
    from hylaunch.io.manifest import check_outputs, write_manifest
    from hylaunch.report.html import write_report

    report_target(out)
    status = check_outputs(directory)["status"]
    path = write_report(directory, out)
    if path.resolve().parent == directory.resolve():
        write_manifest(directory, status)  # the folder's files, the rebuilt page among them
    print(f"report written to {path}")


def register(app: typer.Typer) -> None:
    """Add the ``report`` command to the top-level app (idempotent)."""
    if not any(c.name == "report" for c in app.registered_commands):
        app.command("report")(report)
