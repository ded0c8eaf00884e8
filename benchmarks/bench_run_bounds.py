"""Margins of the run bounds of ``simulate()`` on the shipped flights.

For every ``simulate()`` call made by the shipped example flights (the launchers, the
sounding rocket and the verification cases) this prints the steps taken per second of
simulated time and the smallest step size the error control asked for after a rejected step,
relative to the run's span (the flight software's ticks on their Python path, which takes
the same steps as the compiled one), against the bounds (``STEPS_PER_S`` steps per simulated
second after ``STEPS_GRACE``; the floor ``H_FLOOR_REL`` of the span). docs/robustness.md quotes its
output.

    python benchmarks/bench_run_bounds.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    sim_mod = sys.modules.get("hylaunch.dynamics.simulate")
    if sim_mod is None:
        import hylaunch.dynamics.simulate  # noqa: F401

        sim_mod = sys.modules["hylaunch.dynamics.simulate"]
    from hylaunch.cases.flight_file import load_flight

    runs: list[dict] = []
    real_step_size = sim_mod.new_step_size
    real_record = sim_mod._record_outputs
    real_simulate = sim_mod.simulate

    def new_step_size(h, err, err_prev=1.0, after_reject=False, **kw):
        out = real_step_size(h, err, err_prev, after_reject, **kw)
        if err > 1.0:  # the size asked for after a rejected step
            runs[-1]["h_min"] = min(runs[-1]["h_min"], out)
        return out

    def record(step, t_end, *args):
        runs[-1]["steps"] += 1
        runs[-1]["t"] = t_end
        return real_record(step, t_end, *args)

    def simulate(vehicle, x0, environment, options, *a, **k):
        runs.append({"t0": options.t0_s, "t": options.t0_s, "span": options.t_end_s
                     - options.t0_s, "steps": 0, "h_min": math.inf})  # fmt: skip
        traj = real_simulate(vehicle, x0, environment, options, *a, **k)
        if runs[-1]["steps"] == 0 and len(traj.t_s) > 1:
            # no output grid: record() is not called, every accepted step end is a sample
            runs[-1]["steps"], runs[-1]["t"] = len(traj.t_s) - 1, float(traj.t_s[-1])
        return traj

    # the flight software's compiled stretches take the same steps as its Python path (bit for
    # bit), but their rejected steps never reach the Python step-size function watched here
    from hylaunch.gnc import fsw_tickloop

    fsw_tickloop.ENABLED = False
    sim_mod.new_step_size = new_step_size
    sim_mod._record_outputs = record
    sim_mod.simulate = simulate
    for name in ("hylaunch.mission.phases", "hylaunch.cases.sounding_rocket",
                 "hylaunch.cases.flight_file", "hylaunch.cases.rigid_body"):  # fmt: skip
        __import__(name)
        if hasattr(sys.modules[name], "simulate"):
            sys.modules[name].simulate = simulate
    files = sorted((ROOT / "examples").glob("*.toml")) + sorted(
        (ROOT / "examples" / "verification").glob("*.toml")
    )
    print(f"{'file':28s} {'runs':>4s} {'max steps/s':>12s} {'min h/span':>11s}")
    worst_rate, worst_h = 0.0, math.inf
    for f in files:
        n0 = len(runs)
        load_flight(f).run()
        mine = runs[n0:]
        rate = max(r["steps"] / max(r["t"] - r["t0"], 1e-9) for r in mine)
        h = min(r["h_min"] / r["span"] for r in mine)
        worst_rate, worst_h = max(worst_rate, rate), min(worst_h, h)
        print(f"{f.name:28s} {len(mine):4d} {rate:12.1f} {h:11.3g}")
    print(
        f"\nbounds: {sim_mod.STEPS_PER_S:g} steps/s after {sim_mod.STEPS_GRACE} steps "
        f"(margin {sim_mod.STEPS_PER_S / worst_rate:.0f}x); step floor {sim_mod.H_FLOOR_REL:g} "
        f"of the span (margin {worst_h / sim_mod.H_FLOOR_REL:.3g}x)"
    )


if __name__ == "__main__":
    main()
