"""Monte Carlo throughput: dispersed flights per second on a local Dask cluster.

Run by hand (not a test): ``python benchmarks/bench_mc.py`` (``--help`` for the sizes).

Timed, each in a fresh campaign directory:

1. hylaunch, ``examples/sounding_rocket.toml`` with ``examples/dispersions/sounding_rocket.toml``,
   ``--n-sr`` flights (default 10,000) on ``--workers`` local worker processes: the whole
   campaign (cluster start, worker warm-up, flights, part files, merge), its rate and the
   load average before and after (the machine may be shared);
2. the same flights in this process, one after the other, after a warm-up flight: the cost
   of one dispersed flight (draw, dispersed thrust-curve file, validation and build, flight,
   outputs), without Dask;
3. hylaunch, ``examples/seed_launcher.toml`` with ``examples/dispersions/seed_launcher.toml``,
   ``--n-launcher`` flights, and one warm launcher flight in this process;
4. RocketPy's ``MonteCarlo`` on the comparison rocket of ``tests/test_mc_rocketpy.py`` (the
   example over a flat Earth, the dispersions both codes express), ``--n-rocketpy`` flights
   (default: the sounding-rocket campaign's N), in its parallel mode on the same number of
   worker processes as ours (``simulate(parallel=True, n_workers=W)``, which needs the
   ``multiprocess`` package of the ``bench`` extra; serial when it is missing or W = 1),
   then hylaunch's campaign on the same rocket and workers: wall and CPU time (this process
   and its finished child processes) of each, the ratios, and the apogee's mean and standard
   deviation from each with their standard errors (normal samples: s / sqrt(n) and
   s / sqrt(2 n)) and the difference in units of the standard error of the difference
   (the test's bound is 4.5).

Prints one line per measurement and a JSON summary at the end. ``--only-rocketpy`` runs
part 4 alone.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the RocketPy comparison helpers (test module)

SR = ROOT / "examples" / "sounding_rocket.toml"
SR_DISP = ROOT / "examples" / "dispersions" / "sounding_rocket.toml"
LAUNCHER = ROOT / "examples" / "seed_launcher.toml"
LAUNCHER_DISP = ROOT / "examples" / "dispersions" / "seed_launcher.toml"


def _children_cpu_s() -> float:
    """CPU time [s] of this process's finished (and waited-for) descendants: the local
    cluster's nanny and worker processes once the cluster is closed."""
    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def campaign(flight, disp, n, workers, folder, label) -> dict:
    """One campaign on a fresh local cluster -> wall time, rate and the CPU time of the
    whole campaign (this process and the cluster's processes): CPU / workers bounds from
    below the wall time the campaign takes on idle cores (the CPU time of the flights does
    not depend on the load; that of Dask's event loops grows with the wall time)."""
    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.runner import run_campaign

    load0 = os.getloadavg()[0]
    t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu_s()
    res = run_campaign(flight, disp, n, folder / label, workers=workers, progress=False)
    wall = time.perf_counter() - t0
    cpu_client = time.process_time() - c0  # the scheduler runs in this process
    cpu = cpu_client + _children_cpu_s() - k0
    t = pq.read_table(res.table_path).to_pandas()
    load = (load0, os.getloadavg()[0])
    out = {"n": n, "workers": workers, "wall_s": wall, "flights_per_s": n / wall,
           "cpu_s": cpu, "cpu_client_s": cpu_client, "idle_wall_min_s": cpu / workers,
           "outcomes": t["outcome"].value_counts().to_dict(), "load_average": load}  # fmt: skip
    rate = f"{n / wall:.2f} flights/s (cluster start and warm-up included)"
    print(f"{label}: {n} flights on {workers} workers in {wall:.1f} s = {rate}; {out['outcomes']}"
          f"; load average {load[0]:.1f} -> {load[1]:.1f}")  # fmt: skip
    print(
        f"  CPU of the campaign: {cpu:.1f} s = {cpu / n * 1e3:.1f} ms per flight (client and "
        f"scheduler {cpu_client:.1f} s, cluster processes {cpu - cpu_client:.1f} s): at least "
        f"{cpu / workers:.1f} s of wall time on {workers} idle cores"
    )
    return out


def in_process(flight, disp, n) -> dict:
    """Dispersed flights one after the other in this process, after one warm-up flight: wall
    and CPU time per flight (the CPU time is what other jobs on the machine do not change)."""
    from hylaunch.studies.montecarlo.dispersions import load_campaign
    from hylaunch.studies.montecarlo.runner import run_batch

    c = load_campaign(flight, disp)
    t0 = time.perf_counter()
    run_batch(c, 0, 1)
    first = time.perf_counter() - t0
    t0, c0 = time.perf_counter(), time.process_time()
    run_batch(c, 1, n + 1)
    each = (time.perf_counter() - t0) / n
    cpu = (time.process_time() - c0) / n
    print(f"in process: first flight {first:.2f} s (imports, kernels, tables); then")
    print(f"  {each * 1e3:.1f} ms per dispersed flight = {1 / each:.2f} flights/s on one core"
          f" ({cpu * 1e3:.1f} ms of CPU: {1 / cpu:.1f} flights/s per idle core)")  # fmt: skip
    return {"first_s": first, "per_flight_s": each, "flights_per_s": 1 / each,
            "cpu_per_flight_s": cpu}  # fmt: skip


def _apogee_stats(apo) -> dict:
    """Mean and sample standard deviation of the apogees [m] with their standard errors
    (normal samples: s / sqrt(n), s / sqrt(2 n))."""
    n, m, sd = apo.size, float(apo.mean()), float(apo.std(ddof=1))
    return {
        "n": n,
        "mean_m": m,
        "std_m": sd,
        "se_mean_m": sd / math.sqrt(n),
        "se_std_m": sd / math.sqrt(2 * n),
    }


def rocketpy_comparison(n: int, workers: int, folder: Path) -> dict:
    """RocketPy's MonteCarlo and hylaunch's campaign on the comparison rocket, ``n`` flights
    each on ``workers`` processes: wall, CPU, ratios and the apogee statistics."""
    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.dispersions import load_campaign
    from hylaunch.studies.montecarlo.runner import run_batch, run_campaign
    from test_mc_rocketpy import comparison_files, rocketpy_monte_carlo

    flight, disp = comparison_files(folder)
    # one flight here first: it compiles the kernels into the cache if an edit of the
    # sources selected an empty one, so that the workers load them, as after an install
    run_batch(load_campaign(flight, disp), 0, 1)
    rp_workers = workers if workers > 1 and importlib.util.find_spec("multiprocess") else 1
    mode = f"parallel, {rp_workers} workers" if rp_workers > 1 else "serial"
    if rp_workers != workers:
        print(
            f"RocketPy MonteCarlo runs serial (parallel mode: needs the multiprocess package "
            f"and 2 or more workers; asked for {workers})"
        )
    sides = {}
    load0 = os.getloadavg()[0]
    t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu_s()
    rp = rocketpy_monte_carlo(flight, n, folder, n_workers=rp_workers)
    sides["rocketpy"] = {
        "wall_s": time.perf_counter() - t0,
        "workers": rp_workers,
        "cpu_s": time.process_time() - c0 + _children_cpu_s() - k0,
        "load_average": (load0, os.getloadavg()[0]),
        **_apogee_stats(rp),
    }
    load0 = os.getloadavg()[0]
    t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu_s()
    res = run_campaign(
        flight, disp, n, folder / "hylaunch_mc", seed=1, workers=workers, progress=False
    )
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0 + _children_cpu_s() - k0
    t = pq.read_table(res.table_path).to_pandas()
    ours = t.loc[t["outcome"] == "nominal", "apogee_agl_m"].to_numpy()
    sides["hylaunch"] = {
        "wall_s": wall,
        "workers": workers,
        "cpu_s": cpu,
        "load_average": (load0, os.getloadavg()[0]),
        "outcomes": t["outcome"].value_counts().to_dict(),
        **_apogee_stats(ours),
    }
    for name, label in (
        ("rocketpy", f"RocketPy MonteCarlo ({mode})"),
        ("hylaunch", f"hylaunch campaign, same rocket ({workers} workers)"),
    ):
        x = sides[name]
        print(
            f"{label}: {x['n']} flights in {x['wall_s']:.1f} s = {x['n'] / x['wall_s']:.2f} "
            f"flights/s; CPU {x['cpu_s']:.1f} s = {x['cpu_s'] / x['n'] * 1e3:.1f} ms per "
            f"flight; load average {x['load_average'][0]:.1f} -> {x['load_average'][1]:.1f}"
        )
        print(
            f"  apogee above the pad {x['mean_m']:.1f} (se {x['se_mean_m']:.1f}) +- "
            f"{x['std_m']:.1f} (se {x['se_std_m']:.1f}) m"
        )
    a, b = sides["hylaunch"], sides["rocketpy"]
    se_d_mean = math.hypot(a["se_mean_m"], b["se_mean_m"])
    se_d_std = math.hypot(a["se_std_m"], b["se_std_m"])
    d_mean, d_std = a["mean_m"] - b["mean_m"], a["std_m"] - b["std_m"]
    out = {
        "n": n,
        **sides,
        "mean_difference_m": d_mean,
        "mean_difference_se": d_mean / se_d_mean,
        "std_difference_m": d_std,
        "std_difference_se": d_std / se_d_std,
        "wall_ratio": b["wall_s"] / a["wall_s"],
        "cpu_ratio": b["cpu_s"] / a["cpu_s"],
    }
    print(
        f"hylaunch - RocketPy: mean {d_mean:+.1f} m = {d_mean / se_d_mean:+.2f} se, standard "
        f"deviation {d_std:+.1f} m = {d_std / se_d_std:+.2f} se (se of the difference "
        f"{se_d_mean:.1f} and {se_d_std:.1f} m; the test's bound 4.5 se)"
    )
    print(f"ratio RocketPy / hylaunch: wall {out['wall_ratio']:.1f}, CPU {out['cpu_ratio']:.1f}")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-sr", type=int, default=10_000)
    ap.add_argument("--n-launcher", type=int, default=8)
    ap.add_argument("--n-rocketpy", type=int, default=None,
                    help="RocketPy comparison flights (default: --n-sr)")  # fmt: skip
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--skip-launcher", action="store_true")
    ap.add_argument("--skip-rocketpy", action="store_true")
    ap.add_argument("--only-rocketpy", action="store_true",
                    help="only the RocketPy comparison (part 4)")  # fmt: skip
    args = ap.parse_args(argv)
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    summary: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if not args.only_rocketpy:
            summary["sounding_rocket"] = campaign(SR, SR_DISP, args.n_sr, args.workers, folder,
                                                  "sr")  # fmt: skip
            summary["sounding_rocket_in_process"] = in_process(SR, SR_DISP, min(args.n_sr, 100))
        if not (args.skip_launcher or args.only_rocketpy):
            summary["launcher"] = campaign(
                LAUNCHER, LAUNCHER_DISP, args.n_launcher, args.workers, folder, "launcher"
            )
            summary["launcher_in_process"] = in_process(LAUNCHER, LAUNCHER_DISP, 2)
        if args.only_rocketpy or not args.skip_rocketpy:
            n = args.n_sr if args.n_rocketpy is None else args.n_rocketpy
            summary["rocketpy_comparison"] = rocketpy_comparison(n, args.workers, folder)
    print(json.dumps(summary, indent=2, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
