"""Benchmark: the first run in a fresh environment, where numba compiles the flight kernels,
against the first run once the kernel cache has been built (the install step of
``.ci/run``).

- cold: ``hylaunch fly FILE --out TMP --json --no-plots`` in a new process with an empty
  numba cache directory (``NUMBA_CACHE_DIR``): every kernel of the case load and of the
  flight compiles (the CLI says so on stderr);
- built: the same command in another new process on the cache the cold run left, which is
  what a user's first run costs once the install step has flown the example files (the
  kernels go in ``NUMBA_CACHE_DIR/hylaunch-<digest>``, the folder of the kernels' current
  sources: :mod:`hylaunch._numba_cache`);
- the warm flight inside one process is ``benchmarks/bench_gnc_flight.py``'s.

Process CPU (user + system of the child, ``resource.getrusage(RUSAGE_CHILDREN)``) and wall
time of each run; the CPU column is the one to compare on a shared machine.

Bytecode: an installed package has its modules compiled (``pip install`` writes the
``.pyc`` files), so the children write and reuse bytecode in a private folder
(``PYTHONPYCACHEPREFIX``, ``PYTHONDONTWRITEBYTECODE`` cleared): the cold run writes it, the
built runs read it. ``--source-only`` keeps the caller's setting instead (with
``PYTHONDONTWRITEBYTECODE=1`` every run compiles the package's sources, some 0.5 s of CPU).
The value cache (:mod:`hylaunch._value_cache`: CoolProp's and astropy's values) goes beside
the kernels under ``NUMBA_CACHE_DIR``, so the cold run starts without it too.

``--phases`` adds a third new process on the built cache that says where its CPU goes: the
CLI's imports, the case load (validation and build), the flight, the analysis and outputs,
and within them the kernels numba loads from its cache (count, CPU, per kernel), with the
first import of each large third-party package and the process CPU at that moment.

    python benchmarks/bench_cold_start.py [--phases] [--source-only] [FILE ...]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _env(cache: str, bytecode: bool) -> dict[str, str]:
    """The children's environment: the numba cache, and a private bytecode folder beside it
    unless ``bytecode`` is False (the caller's setting then)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache)
    if bytecode:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = str(Path(cache) / "pycache")
    return env


def _run(file: str, cache: str, bytecode: bool = True) -> tuple[float, float, bool]:
    """(CPU [s], wall [s], compile notice seen) of one CLI flight in a new process."""
    env = _env(cache, bytecode)
    out = tempfile.mkdtemp(prefix="hylaunch-cold-")
    exe = Path(sys.executable).with_name("hylaunch")
    cli = str(exe) if exe.exists() else (shutil.which("hylaunch") or "hylaunch")
    cmd = [cli, "fly", file, "--out", out, "--json", "--no-plots"]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return cpu, wall, "compiling" in p.stderr


#: the child of ``--phases``: the CLI's flight with its phases timed in process CPU [s]
_PHASES = r"""
import json, sys, time
CPU = time.process_time
out = {"imports": {}, "kernels": [0, 0.0]}
WATCH = ("numpy", "scipy", "numba", "pydantic", "typer", "cea", "CoolProp", "pymsis",
         "pyarrow", "pandas", "simplekml", "astropy", "matplotlib", "casadi", "dask", "rich")
def hook(event, args):
    if event == "import":
        top = args[0].split(".")[0]
        if top in WATCH and top not in out["imports"]:
            out["imports"][top] = CPU()
sys.addaudithook(hook)
from hylaunch.cli import _register, main
_register()
out["cli_imports"] = CPU()
import numba.core.caching as caching
import hylaunch.cases.flight_file as ff
import hylaunch.cli.fly as cf
def timed(name, f):
    def g(*a, **k):
        t = CPU()
        try:
            return f(*a, **k)
        finally:
            out[name] = out.get(name, 0.0) + CPU() - t
    return g
load = caching.Cache.load_overload
def load_overload(self, *a, **k):
    t = CPU()
    try:
        return load(self, *a, **k)
    finally:
        out["kernels"][0] += 1
        out["kernels"][1] += CPU() - t
caching.Cache.load_overload = load_overload
from numba.core import event
class Compiles(event.Listener):
    def on_start(self, ev):
        out["compiled"] = out.get("compiled", 0) + 1
    def on_end(self, ev):
        pass
event.register("numba:compile", Compiles())
load_flight = ff.load_flight
def patched_load(*a, **k):
    flight = timed("case_load", load_flight)(*a, **k)
    object.__setattr__(flight, "run", timed("flight", flight.run))  # a frozen dataclass
    return flight
ff.load_flight = patched_load
cf.write_flight_outputs = timed("outputs", cf.write_flight_outputs)
code = main(sys.argv[1:])
out["total"] = CPU()
out["exit"] = code
print("PHASES " + json.dumps(out), file=sys.stderr)
"""


def _phases(file: str, cache: str, bytecode: bool = True) -> dict:
    """Process CPU [s] of the CLI's phases in a new process on the built cache."""
    import json

    env = _env(cache, bytecode)
    out = tempfile.mkdtemp(prefix="hylaunch-cold-")
    cmd = [sys.executable, "-c", _PHASES, "fly", file, "--out", out, "--json", "--no-plots"]
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    line = [x for x in p.stderr.splitlines() if x.startswith("PHASES ")]
    if p.returncode != 0 or not line:
        raise SystemExit(f"the phase run of {file} failed:\n{p.stderr}")
    return json.loads(line[-1][len("PHASES ") :])


def _print_phases(ph: dict) -> None:
    """The phases of :func:`_phases`, one line each."""
    n, kcpu = ph["kernels"]
    rest = ph["total"] - sum(ph.get(k, 0.0) for k in ("case_load", "flight", "outputs"))
    rest -= ph["cli_imports"]
    print(f"  cache built, by phase (process CPU; total {ph['total']:.1f} s):")
    for label, v in (("CLI imports", ph["cli_imports"]), ("case load", ph.get("case_load", 0.0)),
                     ("flight", ph.get("flight", 0.0)), ("analysis and outputs",
                     ph.get("outputs", 0.0)), ("the rest", rest)):  # fmt: skip
        print(f"    {label:<21} {v:6.2f} s")
    per = f"{kcpu / n * 1e3:.1f} ms per kernel" if n else "none"
    print(f"    kernels loaded from the cache: {n}, {kcpu:.2f} s ({per}), within the phases; "
          f"compiled: {ph.get('compiled', 0)}")  # fmt: skip
    firsts = ", ".join(f"{k} {v:.2f}" for k, v in sorted(ph["imports"].items(), key=lambda x: x[1]))
    print(f"    first import of (process CPU [s] at that moment): {firsts}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("files", nargs="*", default=[str(ROOT / "examples" / "seed_launcher.toml")])
    ap.add_argument("--phases", action="store_true", help="where the cached run's CPU goes")
    ap.add_argument(
        "--source-only", action="store_true", help="keep the caller's PYTHONDONTWRITEBYTECODE"
    )
    args = ap.parse_args()
    bytecode = not args.source_only
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; bytecode "
          + ("written and reused (private PYTHONPYCACHEPREFIX)" if bytecode
             else f"as the caller's (PYTHONDONTWRITEBYTECODE="
                  f"{os.environ.get('PYTHONDONTWRITEBYTECODE', '')!r})"))  # fmt: skip
    for f in args.files:
        cache = tempfile.mkdtemp(prefix="hylaunch-numba-")
        cold = _run(f, cache, bytecode)
        built = _run(f, cache, bytecode)
        index = list(Path(cache).rglob("*.nbi"))
        # the kernels' folder under NUMBA_CACHE_DIR: hylaunch-<digest of their sources>
        where = sorted({p.relative_to(cache).parts[0] for p in index})
        print(f"{Path(f).name}: {len(index)} compiled kernels cached in {', '.join(where)}")
        for label, (cpu, wall, said) in (("cold (empty cache)", cold), ("cache built", built)):
            note = "  [compile notice printed]" if said else ""
            print(f"  {label:<19} CPU {cpu:6.1f} s, wall {wall:6.1f} s{note}")
        print(f"  compiling costs {cold[0] - built[0]:.1f} s CPU once")
        if args.phases:
            _print_phases(_phases(f, cache, bytecode))


if __name__ == "__main__":
    main()
