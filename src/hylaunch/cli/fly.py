"""``hylaunch fly FILE --out DIR [--json]``: fly a vehicle file and write the results.

Thin: :func:`hylaunch.cases.flight_file.load_flight` validates and builds everything
first (a bad file is one line on stderr, exit 2, and nothing is written), then the flight
runs and DIR receives ``trajectory.csv``, ``trajectory.parquet``, ``summary.json``, the PNG
plots, a copy of the input file (``input.toml``), ``vehicle.json`` (masses and motors),
``flight.kml``, for a launcher in orbit ``orbit.oem`` (CCSDS OEM, GCRF), and ``report.html``
(docs/outputs.md), and last ``manifest.json`` (every file with its size and SHA-256): a folder
without it is incomplete (:mod:`hylaunch.io.manifest`). A numerical failure writes the partial
trajectory, the summary with the failure named, ``report.html`` saying that the run failed
and why, and the manifest last, then exits 3 with the message (time, phase, quantity).
"""

from __future__ import annotations

import json
import sys
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli.options import output_folder, status
from hylaunch.errors import InputError, SimulationError
from hylaunch.io.manifest import begin_outputs, write_manifest

# A flight that ran to its end without doing what its mission asks (a launcher whose orbit is
# not on target within the file's mission.*_tolerance_* keys, or not reached, an impact
# during a burn, no lift-off; hylaunch.analysis.outcome): outputs written, exit 4.
EXIT_MISSION_NOT_ACHIEVED = 4


def write_outputs(
    traj,
    out: Path,
    name: str,
    ground_alt_m: float | None,
    planet=None,
    plots: bool = True,
    kind: str | None = None,
) -> dict:
    """CSV, Parquet, summary JSON and (``plots``) the figures of ``traj`` in ``out``; returns
    the summary (``kind``: the flight-file kind, ``"launcher"`` for orbital terms)."""
    from hylaunch.io.export import write_csv, write_json, write_parquet
    from hylaunch.report.plots import plot_flight
    from hylaunch.report.summary import flight_summary

    summary = flight_summary(traj, ground_alt_m, planet, kind=kind)
    write_csv(traj, out / "trajectory.csv")
    write_parquet(traj, out / "trajectory.parquet", metadata={"name": name})
    write_json(summary, out / "summary.json")
    if plots and len(traj) >= 2:
        plot_flight(traj, out, name, kind=kind)
    return summary


@contextmanager
def phase_status(title: str, enabled: bool = True):
    """Print ``title`` on stderr, then one line per finished phase of a mission
    (``hylaunch.mission.phases.PHASE_OBSERVERS``: name, simulated time span, the event that
    ended it, wall time so far), and the total; stdout stays clean for ``--json``."""
    if not enabled:
        yield
        return
    from hylaunch.mission import phases

    t0 = time.perf_counter()

    def line(phase: str, t_start_s: float, t_end_s: float, ended: str) -> None:
        wall = time.perf_counter() - t0
        why = f", {ended}" if ended else ""
        print(f"  {phase}: t = {t_start_s:.1f} -> {t_end_s:.1f} s{why} ({wall:.1f} s)",
              file=sys.stderr, flush=True)  # fmt: skip

    print(f"{title}...", file=sys.stderr, flush=True)
    phases.PHASE_OBSERVERS.append(line)
    try:
        yield
    finally:
        phases.PHASE_OBSERVERS.remove(line)
    print(f"  flown in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)


def write_flight_outputs(flight, traj, file: Path, out: Path, plots: bool) -> dict:
    """Every output of a flight that ran to its end (trajectory files, summary, figures,
    the kind's extra analysis and files, KML, OEM for a launcher, the report) and the
    manifest last; returns the summary."""
    summary = write_outputs(traj, out, flight.name, flight.ground_alt_m, flight.planet, plots,
                            flight.kind)  # fmt: skip
    if flight.extra is not None:
        from hylaunch.io.export import write_json

        summary.update(flight.extra(out, plots))
        write_json(summary, out / "summary.json")
    from hylaunch.io.kml import write_kml

    write_kml(traj, out / "flight.kml", flight.name, flight.planet,
              impacts=summary.get("dropped_bodies", ()))  # fmt: skip
    if flight.kind == "launcher":
        from hylaunch.io.oem import write_launcher_oem

        write_launcher_oem(traj, summary, flight.case, out / "orbit.oem")
    from hylaunch.report.html import write_flight_report

    write_flight_report(flight, traj, file, out)
    achieved = summary.get("mission_achieved") is not False
    write_manifest(out, "ok" if achieved else "mission not achieved")
    return summary


def failure_record(exc: SimulationError) -> dict:
    """The summary keys of a run that failed: ``run_failed``, ``mission_achieved`` (false),
    ``outcome_class`` (``failure``), ``outcome`` (``run failed: <message>``) and ``failure``
    (the message, and the time [s], phase and quantity where it happened)."""
    return {
        "run_failed": True,
        "mission_achieved": False,
        "outcome_class": "failure",
        "outcome": f"run failed: {exc}",
        "failure": {
            "message": str(exc),
            "time_s": exc.time,
            "phase": exc.phase,
            "quantity": exc.quantity,
        },
    }


def write_failed_run(exc: SimulationError, flight, file: Path, out: Path, plots: bool) -> dict:
    """What a failed run can still write: the partial trajectory (CSV, Parquet, figures),
    ``summary.json`` of the partial flight with the failure named (:func:`failure_record`),
    the KML of the path flown, the input copy, ``vehicle.json`` and ``report.html`` saying
    that the run failed and why, and ``manifest.json`` last (status ``run failed: ...``).
    Each file is best effort: one that cannot be made from the partial trajectory is left
    out, the others are still written. Returns the summary."""
    from hylaunch.io.export import write_json

    partial = exc.partial if exc.partial is not None and len(exc.partial) > 0 else None
    summary: dict = {"name": flight.name}
    if partial is not None:
        try:
            summary.update(write_outputs(partial, out, flight.name, flight.ground_alt_m,
                                         flight.planet, plots, flight.kind))  # fmt: skip
        except Exception as why:  # a partial flight too short or odd for a figure or a key
            summary["partial_outputs_note"] = f"some partial outputs not written: {why}"
    summary.update(failure_record(exc))
    write_json(summary, out / "summary.json")
    if partial is not None and len(partial) >= 2:
        try:
            from hylaunch.io.kml import write_kml

            write_kml(partial, out / "flight.kml", flight.name, flight.planet)
        except Exception:  # the KML is a convenience: the trajectory files hold the path
            pass
    from hylaunch.report.html import write_flight_report

    write_flight_report(flight, partial, file, out)
    write_manifest(out, f"run failed: {exc}")
    return summary


def fly(
    file: Annotated[
        Path,
        typer.Argument(
            metavar="FILE", help="flight file (TOML): a launcher, a sounding rocket or a rigid body"
        ),
    ],
    out_dir: Annotated[
        str, typer.Option("--out", metavar="DIR", help="output directory (created)")
    ],
    as_json: Annotated[bool, typer.Option("--json", help="print the summary as JSON")] = False,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write the PNG figures")] = True,
    progress: Annotated[
        bool,
        typer.Option(
            "--progress/--no-progress",
            help="status lines on stderr for a launcher: each phase of the flight as it ends, "
            "then the analysis and outputs",
        ),
    ] = True,
) -> None:
    """Fly a flight file (a launcher to orbit, a sounding rocket or a rigid-body case) and
    write the results."""
    from hylaunch.cases.flight_file import load_flight
    from hylaunch.io.config import check_file

    check_file(file, "FILE")  # named as the other commands name their file argument
    out = output_folder(out_dir)
    flight = load_flight(file)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        why = f"cannot create the folder ({exc.strerror})"
        raise InputError(f"--out = {out_dir!r}: {why}") from None
    begin_outputs(out)
    say = progress and flight.kind == "launcher"  # the other kinds fly in about a second
    try:
        with phase_status(f"flying {file} ({flight.kind})", say):
            traj = flight.run()
    except SimulationError as exc:
        write_failed_run(exc, flight, file, out, plots)
        print(f"partial outputs written to {out}", file=sys.stderr)
        raise
    with status(f"analysing the flight and writing the outputs to {out}", say):
        summary = write_flight_outputs(flight, traj, file, out, plots)
    achieved = summary.get("mission_achieved") is not False
    for line in flight.warnings():
        print(f"warning: {line}", file=sys.stderr)
    if as_json:
        print(json.dumps(summary, indent=2))
    else:
        from rich.console import Console

        from hylaunch.report.summary import summary_table

        Console().print(summary_table(summary, title=flight.name))
        if flight.kind == "launcher":
            from hylaunch.report.launcher_plots import budget_table, launcher_table

            Console().print(launcher_table(summary))
            if "dv_ideal_m_s" in summary:
                Console().print(budget_table(summary))
        print(f"results written to {out}")
        if achieved and summary.get("outcome_class"):
            print(f"mission achieved: {summary['outcome']}")
    if not achieved:
        print(f"mission not achieved: {summary['outcome']}", file=sys.stderr)
        raise typer.Exit(EXIT_MISSION_NOT_ACHIEVED)


def register(app: typer.Typer) -> None:
    """Add the ``fly`` command to the top-level app (idempotent)."""
    if not any(c.name == "fly" for c in app.registered_commands):
        app.command("fly")(fly)
