"""Profile of a warm launcher flight with the flight software in the loop: the functions
that take the process's CPU time, by own time and by cumulative time (cProfile).

The first flight warms the compiled kernels and the caches; the second is profiled; a
third, unprofiled, gives the process CPU time of a warm flight without the profiler's
overhead (cProfile adds a fixed cost per Python call, so the profile shows where the
Python calls are, not their exact share); ``--repeat N`` flies it N times and gives the
least and the median (the machine is shared: the least is the flight's own cost).

    python benchmarks/bench_profile_flight.py [FILE] [--top N] [--sort tottime|cumtime]
        [--repeat N] [--no-profile]
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", nargs="?", default=str(ROOT / "examples" / "seed_launcher.toml"))
    ap.add_argument("--top", type=int, default=30, help="functions listed (default 30)")
    ap.add_argument("--sort", default="tottime", choices=("tottime", "cumtime"))
    ap.add_argument("--repeat", type=int, default=1, help="unprofiled warm flights (default 1)")
    ap.add_argument("--no-profile", action="store_true", help="only the timed warm flights")
    args = ap.parse_args()
    from hylaunch.cases.launcher import load_launcher
    from hylaunch.mission import fly_mission

    case = load_launcher(args.file)

    def fly():
        return fly_mission(case.stack, case.environment, case.plan)

    c0 = time.process_time()
    fly()
    print(f"first flight (compile or load kernels): {time.process_time() - c0:.2f} s CPU")
    cpu = []
    for _ in range(max(1, args.repeat)):
        c0 = time.process_time()
        fly()
        cpu.append(time.process_time() - c0)
    cpu.sort()
    print(
        f"warm flight: {cpu[0]:.2f} s CPU least, {cpu[len(cpu) // 2]:.2f} s median of "
        f"{len(cpu)} (process time, no profiler)"
    )
    if args.no_profile:
        return
    prof = cProfile.Profile()
    c0 = time.process_time()
    prof.enable()
    fly()
    prof.disable()
    print(f"profiled warm flight: {time.process_time() - c0:.2f} s CPU (with the profiler)")
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats(args.sort).print_stats(args.top)
    print(out.getvalue())


if __name__ == "__main__":
    main()
