"""Benchmark: the launcher flight with the flight software in the loop, cold and warm,
split into plant, flight software, flight-loop bookkeeping and outputs.

- cold: the first flight in a fresh process (with ``--fresh-cache`` numba's on-disk cache
  is a new empty directory, so the kernels compile inside it);
- warm: the second flight in the same process;
- plant: the compiled launcher plant (``LauncherFastPath.step`` / ``rhs``: mass
  properties, thrust, aerodynamics, actuator loads, gravity, atmosphere, equations of
  motion, Dormand-Prince stages) plus any step the Python plant takes instead;
- flight software: the discrete components' updates (guidance, PEG, autopilot, servo and
  RCS models, allocation): Python glue around the compiled kernels of
  :mod:`hylaunch.gnc._fsw_kernels` (the whole autopilot tick in one call: errors, gain
  schedule, PID, allocation, servos, RCS PWM),
  :mod:`hylaunch.gnc._schedule_kernels` (gain schedule),
  :mod:`hylaunch.gnc._peg_kernels` (the PEG predictor) and
  :mod:`hylaunch.gnc._guidance_kernels` (steering geometry);
- loop: the rest of :func:`hylaunch.dynamics.simulate.simulate` and the mission runner
  (events, output samples, phase changes);
- outputs: the derived trajectory columns and the mission analysis (orbit, budget,
  summary) after the flight.

Also the cost of one right-hand-side evaluation, Python reference vs compiled, at a
burning stage-1 state under a held actuator command; with ``--python-plant`` one more
flight with the Python plant (``SimOptions(compiled=False)``) and the Python air data of
the flight software, for the before/after; with ``--python-fsw`` one more flight with the
flight software's kernels switched off (its Python reference), the same flight to the bit.

    python benchmarks/bench_gnc_flight.py [FILE] [--fresh-cache] [--python-plant] [--python-fsw]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


class _Clock:
    """Accumulated wall time, process CPU time and call count of wrapped methods."""

    def __init__(self) -> None:
        self.s = self.cpu = 0.0
        self.n = 0

    def wrap(self, cls, name: str) -> None:
        orig = getattr(cls, name)
        clock = self
        wall, cpu = time.perf_counter, time.process_time

        def timed(*a, **k):
            t0, c0 = wall(), cpu()
            try:
                return orig(*a, **k)
            finally:
                clock.s += wall() - t0
                clock.cpu += cpu() - c0
                clock.n += 1

        setattr(cls, name, timed)

    def reset(self) -> None:
        self.s = self.cpu = 0.0
        self.n = 0


def _flight(case, plant: _Clock, fsw: _Clock, label: str) -> tuple[object, float]:
    from hylaunch.mission import fly_mission

    plant.reset()
    fsw.reset()
    t0, c0 = time.perf_counter(), time.process_time()
    res = fly_mission(case.stack, case.environment, case.plan)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    loop = wall - plant.s - fsw.s
    print(
        f"{label:<20} wall {wall:6.2f} s = plant {plant.s:5.2f} s ({plant.n} calls) + flight "
        f"software {fsw.s:5.2f} s ({fsw.n} updates) + loop {loop:5.2f} s",
        flush=True,
    )
    print(
        f"{'':<20} CPU  {cpu:6.2f} s = plant {plant.cpu:5.2f} s + flight software "
        f"{fsw.cpu:5.2f} s + loop {cpu - plant.cpu - fsw.cpu:5.2f} s (wall > CPU: the "
        "machine is shared)",
        flush=True,
    )
    return res, wall


def _outputs(case, res) -> float:
    from hylaunch.analysis.launcher import analyse_mission

    t0 = time.perf_counter()
    _ = res.traj.alt_m  # the derived columns of every phase
    t1 = time.perf_counter()
    analyse_mission(res, case.environment, case.stack, case.config.payload.mass_kg)
    t2 = time.perf_counter()
    print(f"outputs: derived columns {t1 - t0:.2f} s, analysis + summary {t2 - t1:.2f} s")
    return t2 - t0


def _per_rhs(case, n: int = 20000) -> None:
    """Cost of one right-hand side, Python reference vs compiled, at a burning stage-1
    state (10 km, Mach 1) under a held actuator command with moving vanes."""
    from hylaunch.dynamics.eom import make_rhs
    from hylaunch.dynamics.fastpath import make_fastpath
    from hylaunch.dynamics.state import initial_state
    from hylaunch.vehicle.actuator_command import ActuatorCommand
    from hylaunch.vehicle.launcher import LauncherModel

    env = case.environment
    cfg = case.stack.configurations[0]
    hw = case.plan.gnc.hardware(cfg.stage)
    model = LauncherModel(cfg, None, case.plan.loop, True, 0.0, 0.0,
                          env.planet.omega_eff, True, hardware=hw)  # fmt: skip
    x = initial_state(0.774, 0.5, 1.0e4, (250.0, 0.0, -200.0), (0.1, 0.9, 0.02),
                      (0.01, -0.02, 0.03), 0.6 * cfg.initial_mass_kg, env.planet)  # fmt: skip
    act = ActuatorCommand(30.0, (0.0, 0.01), ((0.01, 0.0, -0.01, 0.0), (0.02, 0.0, 0.0, 0.01)),
                          30.004, (0.0,) * 3, (0.0,) * 3, 0.0, 0.0, (1.0, 1.0), 0.02)  # fmt: skip
    cmd = {"phase": "flight", "act": act}
    rhs = make_rhs(model, env)
    fast = make_fastpath(model, env)
    for label, fn in (("Python reference", rhs), ("compiled", fast.rhs)):
        fn(30.01, x, cmd)
        t0 = time.process_time()
        for k in range(n):
            fn(30.01 + 1e-6 * k, x, cmd)
        us = (time.process_time() - t0) / n * 1e6
        print(f"one right-hand side, {label:<16}: {us:7.2f} us CPU (incl. the call from Python)")
    t0 = time.process_time()
    f0 = fast.rhs(30.0, x, cmd)
    for _ in range(n // 6):
        fast.step(30.0, x, f0, 0.01, 1e-6, 1e-8, cmd)
    us = (time.process_time() - t0) / (n // 6) * 1e6
    print(f"one compiled Dormand-Prince step (6 evaluations): {us:.2f} us CPU")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", nargs="?", default=str(ROOT / "examples" / "seed_launcher.toml"))
    ap.add_argument(
        "--fresh-cache",
        action="store_true",
        help="compile the kernels into a new, empty numba cache (true cold start)",
    )
    ap.add_argument(
        "--python-plant",
        action="store_true",
        help="also fly once with the Python plant (before/after)",
    )
    ap.add_argument(
        "--python-fsw",
        action="store_true",
        help="also fly once with the flight software's Python reference (kernels off)",
    )
    args = ap.parse_args()
    if args.fresh_cache:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="hylaunch-numba-")
    t0 = time.perf_counter()
    from hylaunch.cli.options import announce_kernel_compilation
    from hylaunch.gnc import flight_software
    from hylaunch.vehicle.launcher_compiled import LauncherFastPath

    announce_kernel_compilation()
    from hylaunch.cases.launcher import load_launcher

    t1 = time.perf_counter()
    case = load_launcher(args.file)
    t2 = time.perf_counter()
    print(f"{args.file}: control = {case.plan.gnc.control if case.plan.gnc else 'ideal'}")
    where = f" (numba cache {os.environ['NUMBA_CACHE_DIR']})" if args.fresh_cache else ""
    print(f"imports {t1 - t0:.2f} s, load + build case {t2 - t1:.2f} s{where}")
    plant, fsw = _Clock(), _Clock()
    plant.wrap(LauncherFastPath, "step")
    plant.wrap(LauncherFastPath, "rhs")
    fsw.wrap(flight_software._Component, "update")
    res, _ = _flight(case, plant, fsw, "cold flight")
    _, warm = _flight(case, plant, fsw, "warm flight")
    fsw_warm, fsw_cpu = fsw.s, fsw.cpu
    out = _outputs(case, res)
    print(
        f"samples {len(res.traj)}, phases {len(res.phases)}, flight to t = {res.traj.t_s[-1]:.1f} s"
    )
    _per_rhs(case)
    if args.python_fsw:
        from hylaunch.gnc import _fsw_kernels, _guidance_kernels, _peg_kernels

        _fsw_kernels.ENABLED = _peg_kernels.ENABLED = _guidance_kernels.ENABLED = False
        try:
            _, py = _flight(case, plant, fsw, "Python-FSW flight")
        finally:
            _fsw_kernels.ENABLED = _peg_kernels.ENABLED = _guidance_kernels.ENABLED = True
        print(f"Python flight software (before): {py:.2f} s per flight, its split above")
    if args.python_plant:
        import functools

        import hylaunch.dynamics.eom as eom
        import hylaunch.mission.phases as phases
        from hylaunch.dynamics.simulate import SimOptions

        phases.SimOptions = functools.partial(SimOptions, compiled=False)
        eom._cached_environment_arrays = lambda env: None  # the flight software's air data
        _, py = _flight(case, plant, fsw, "Python-plant flight")
        print(
            f"Python plant and air data (before): {py:.2f} s per flight (its plant time is "
            "in the loop column: nothing is compiled but the frames)"
        )
    share = 100.0 * fsw_warm / warm if warm > 0 else math.nan
    print(
        f"NOTE: the flight software (gnc: guidance, PEG, autopilot, servo, allocation; "
        f"Python glue around its kernels): {fsw_warm:.2f} s wall ({fsw_cpu:.2f} s CPU) of the "
        f"{warm:.2f} s warm flight ({share:.0f} %); outputs {out:.2f} s more. Target of the "
        "warm flight: 1 s.",
        file=sys.stdout,
    )


if __name__ == "__main__":
    main()
