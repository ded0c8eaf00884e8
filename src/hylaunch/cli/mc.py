"""``hylaunch mc FILE DISPERSIONS --n N --out DIR``: a Monte Carlo campaign of a flight file.

Thin: :mod:`hylaunch.studies.montecarlo` validates the flight file and the dispersion file
first (a bad key or distribution is one line on stderr, exit 2, and nothing is written),
flies the campaign on Dask (a local cluster of worker processes, or ``--scheduler``), streams
the runs to Parquet part files, merges them into ``DIR/runs.parquet`` and writes
``statistics.json``, the figures and ``ground_points.kml``. ``--resume`` completes a campaign
that was interrupted, with the same arguments.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

_SEED = "campaign seed, an integer >= 0 (default: the dispersion file's, else 0)"
_WORKERS = "local worker processes [-], 1 to 1024 (default: the CPU count)"
_SCHED = (
    "address of a running Dask scheduler, e.g. tcp://127.0.0.1:8786 "
    "(default: a local cluster of --workers processes)"
)
_KINDS = "flight file (launcher, sounding rocket, rigid body)"

_BATCH = "flights per task [-], at least 1 (default: a tenth of N, capped per flight kind)"

Int = int | None

#: ranges of the integer options, checked by :func:`check_counts` [-]
N_RANGE = (1, 10_000_000)
WORKERS_RANGE = (1, 1024)


def check_counts(n: int, seed: Int, workers: Int, batch_size: Int) -> None:
    """The integer options in their ranges, before any work: one line naming the option, the
    value and the range (:class:`hylaunch.errors.InputError`)."""
    from hylaunch.errors import InputError

    for key, value, (lo, hi) in (
        ("--n", n, N_RANGE),
        ("--seed", seed, (0, None)),
        ("--workers", workers, WORKERS_RANGE),
        ("--batch-size", batch_size, (1, None)),
    ):
        if value is None or (value >= lo and (hi is None or value <= hi)):
            continue
        span = f"in [{lo}, {hi}]" if hi is not None else f">= {lo}"
        raise InputError(f"{key} = {value}: must be an integer {span}")


def mc(
    file: Annotated[Path, typer.Argument(metavar="FILE", help=_KINDS)],
    dispersions: Annotated[
        Path, typer.Argument(metavar="DISPERSIONS", help="dispersion file (TOML)")
    ],
    n: Annotated[
        int,
        typer.Option("--n", metavar="N", help="number of flights [-], 1 to 10,000,000"),
    ],
    out: Annotated[Path, typer.Option("--out", metavar="DIR", help="campaign directory (created)")],
    seed: Annotated[Int, typer.Option("--seed", metavar="N", help=_SEED)] = None,
    workers: Annotated[Int, typer.Option("--workers", metavar="N", help=_WORKERS)] = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", metavar="ADDRESS", help=_SCHED)
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="complete the campaign in --out")
    ] = False,
    batch_size: Annotated[Int, typer.Option("--batch-size", metavar="N", help=_BATCH)] = None,
    progress: Annotated[
        bool, typer.Option("--progress/--no-progress", help="progress bar on stderr")
    ] = True,
    plots: Annotated[bool, typer.Option("--plots/--no-plots", help="write the PNG figures")] = True,
    as_json: Annotated[bool, typer.Option("--json", help="print the statistics as JSON")] = False,
) -> None:
    """Fly N dispersed flights of FILE and write the runs table, statistics, plots and KML."""
    from hylaunch.cli.options import output_folder
    from hylaunch.io.config import check_file
    from hylaunch.studies.montecarlo.dispersions import load_campaign
    from hylaunch.studies.montecarlo.report import write_report
    from hylaunch.studies.montecarlo.runner import run_campaign, validate_nominal

    check_counts(n, seed, workers, batch_size)
    check_file(file, "FILE")
    check_file(dispersions, "DISPERSIONS")
    output_folder(str(out))
    campaign = load_campaign(file, dispersions, seed)
    validate_nominal(campaign)
    result = run_campaign(
        file, dispersions, n, out, workers=workers, scheduler=scheduler, resume=resume,
        batch_size=batch_size, progress=progress, campaign=campaign,
    )  # fmt: skip
    stats = write_report(campaign, result.table_path, out, plots=plots)
    if as_json:
        print(json.dumps(stats, indent=2))
        return
    from rich.console import Console

    Console().print(statistics_table(stats))
    rate = result.n_flown / result.elapsed_s if result.elapsed_s > 0 else float("nan")
    print(f"{result.n_flown} flights in {result.elapsed_s:.1f} s ({rate:.2f} flights/s); "
          f"results in {out}")  # fmt: skip


def statistics_table(stats: dict):
    """A rich table: outcomes, success probability and the spread of the main outputs."""
    from rich.table import Table

    from hylaunch.studies.montecarlo.report import PLOTTED

    t = Table(title=f"{stats['flight']}: {stats['n']} flights (seed {stats['seed']})")
    t.add_column("quantity")
    t.add_column("mean", justify="right")
    t.add_column("std", justify="right")
    t.add_column("min", justify="right")
    t.add_column("max", justify="right")
    for name, count in stats["outcomes"].items():
        t.add_row(f"outcome {name}", str(count), "", "", "")
    lo, hi = stats["success_ci95"]
    t.add_row("success probability", f"{stats['success_probability']:.4f}",
              f"95 % [{lo:.4f}, {hi:.4f}]", "", "")  # fmt: skip
    for c in PLOTTED[stats["kind"]]:
        d = stats["outputs"].get(c)
        if d and d.get("n"):
            t.add_row(c, *(f"{d[k]:.6g}" for k in ("mean", "std", "min", "max")))
    for name, e in stats["ellipses"].items():
        s3 = e["sigma3"]
        axes = f"{s3['semi_major_m']:.1f} x {s3['semi_minor_m']:.1f}"
        t.add_row(
            f"{name} 3-sigma ellipse [m]", axes, f"az {e['major_azimuth_deg']:.1f} deg", "", ""
        )
    return t


def register(app: typer.Typer) -> None:
    """Add the ``mc`` command to the top-level app (idempotent)."""
    if not any(c.name == "mc" for c in app.registered_commands):
        app.command("mc")(mc)
