"""Profile of a warm launcher flight with the flight software in the loop: the functions
that take the process's CPU time, by own time and by cumulative time (cProfile).

The first flight warms the compiled kernels and the caches; the second is profiled; a
third, unprofiled, gives the process CPU time of a warm flight without the profiler's
overhead (cProfile adds a fixed cost per Python call, so the profile shows where the
Python calls are, not their exact share); ``--repeat N`` flies it N times and gives the
least and the median (the machine is shared: the least is the flight's own cost).

``--floor`` gives the compiled floor of the flight: how many times each compiled kernel
of the loop runs in one warm flight (Dormand-Prince steps of the plant, right-hand sides
after a component tick, autopilot ticks, flight conditions of the air data) times its
own cost per call, timed on inputs captured every 2500th call of the flight (the mean
over them of the least of 5 runs of 500 calls, Python call overhead included). That sum
is what a flight with this step and tick structure costs even with no Python between the
kernels.

``--python-ticks`` flies every autopilot tick on the flight software's Python path (the
reference of the compiled stretches between guidance ticks, ``hylaunch.gnc.fsw_tickloop``):
the same flight, bit for bit, at the cost of the Python ticks; ``--both`` times the warm
flight both ways in this process, one after the other.

    python benchmarks/bench_profile_flight.py [FILE] [--top N] [--sort tottime|cumtime]
        [--repeat N] [--no-profile] [--floor] [--python-ticks | --both]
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
    ap.add_argument("--floor", action="store_true", help="kernel calls x cost per call")
    ap.add_argument("--python-ticks", action="store_true", help="the Python autopilot ticks")
    ap.add_argument("--both", action="store_true", help="warm flights compiled and Python ticks")
    args = ap.parse_args()
    import hylaunch.gnc.fsw_tickloop as tickloop

    tickloop.ENABLED = not args.python_ticks
    from hylaunch.cases.launcher import load_launcher
    from hylaunch.mission import fly_mission

    case = load_launcher(args.file)

    def fly():
        return fly_mission(case.stack, case.environment, case.plan)

    c0 = time.process_time()
    fly()
    print(f"first flight (compile or load kernels): {time.process_time() - c0:.2f} s CPU")
    for ticks in ["compiled", "Python"] if args.both else [None]:
        if ticks is not None:
            tickloop.ENABLED = ticks == "compiled"
            fly()  # warm on this path
        cpu = []
        for _ in range(max(1, args.repeat)):
            c0 = time.process_time()
            fly()
            cpu.append(time.process_time() - c0)
        cpu.sort()
        what = "" if ticks is None else f" ({ticks} autopilot ticks)"
        print(
            f"warm flight{what}: {cpu[0]:.2f} s CPU least, {cpu[len(cpu) // 2]:.2f} s median "
            f"of {len(cpu)} (process time, no profiler)"
        )
    tickloop.ENABLED = not args.python_ticks
    if args.floor:
        floor(fly)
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


def floor(fly) -> None:
    """Count the compiled kernels' calls in one warm flight and time each on a captured
    input; print calls, us per call and their product (module docstring)."""
    import timeit

    import numpy as np

    from hylaunch.dynamics import eom
    from hylaunch.gnc import _fsw_kernels as fk
    from hylaunch.vehicle import _launcher_kernels as lk

    calls: dict[str, list] = {}

    def counted(mod, name, label):
        real = getattr(mod, name)

        def wrapper(*a):
            entry = calls.setdefault(label, [0, [], real])
            entry[0] += 1
            if entry[0] % 2500 == 0:  # inputs spread over the flight
                entry[1].append(tuple(np.array(v) if isinstance(v, np.ndarray) else v for v in a))
            return real(*a)

        setattr(mod, name, wrapper)
        return real

    saved = [
        (lk, "dopri_kernel", counted(lk, "dopri_kernel", "plant step (DOPRI 5(4), 6 rhs)")),
        (lk, "rhs_kernel", counted(lk, "rhs_kernel", "plant rhs (after a tick)")),
        (fk, "tick_kernel", counted(fk, "tick_kernel", "autopilot tick")),
        (eom, "_conditions_kernel", counted(eom, "_conditions_kernel", "flight conditions")),
    ]
    try:
        fly()
    finally:
        for mod, name, real in saved:
            setattr(mod, name, real)
    total = 0.0
    print(f"{'compiled kernel':34s} {'calls':>8s} {'us/call':>8s} {'s':>7s}")
    for label, (n, inputs, real) in calls.items():
        if not inputs:
            continue
        # the mean over the captured inputs of the least of 5 runs of 500 calls each
        us = sum(min(timeit.repeat(lambda r=real, a=a: r(*a), number=500, repeat=5)) / 500
                 for a in inputs) / len(inputs)  # fmt: skip
        total += n * us
        print(f"{label:34s} {n:8d} {us * 1e6:8.2f} {n * us:7.3f}")
    print(f"{'floor (sum)':34s} {'':8s} {'':8s} {total:7.3f}")


if __name__ == "__main__":
    main()
