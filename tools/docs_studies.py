"""Generators of the numbers quoted from studies and comparisons (the RocketPy comparison,
the complete mass model, the .eng round trip, the run bounds, the collocation checks, the
optimal ascent and microgravity, the body-frame equations) and of the timings: each returns
{snippet file name: Markdown}, written to ``docs/gen/`` by tools/docs_numbers.py with what
produced it underneath. All slow: run by ``python tools/docs_numbers.py`` (not ``--fast``);
the timings only by ``--bench``."""

from __future__ import annotations

import csv
import json
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from docs_common import EX, ROOT, command_line, fly, g, run, table


def rocketpy_comparison() -> dict[str, str]:
    """The example sounding rocket flown by hylaunch and by RocketPy with the same inputs
    (the bridge of tests/rocketpy_bridge.py), over our Earth models; then with distinct
    power-on / power-off drag and hollow grains (the cases of
    tests/test_rocketpy_comparison.py)."""
    import sys

    from docs_common import ROOT

    sys.path.insert(0, str(ROOT / "tests"))
    from hylaunch.cases.sounding_rocket import fly as fly_rocket
    from hylaunch.cases.sounding_rocket import load_sounding_rocket, validate_sounding_rocket
    from hylaunch.io.config import read_toml
    from hylaunch.report.summary import event_geodetic
    from rocketpy_bridge import rocketpy_environment, rocketpy_flight, rocketpy_rocket
    from test_rocketpy_comparison import EXAMPLE, powered_case

    def ours(case):
        tr = fly_rocket(case)
        apo = tr.event("apogee")
        h = event_geodetic(apo, case.environment.planet)[2] - case.config.launch.altitude_m
        rail = tr.event("rail_exit")
        return h, apo.time_s, rail.time_s

    def theirs(case):
        rp = rocketpy_flight(case, rocketpy_rocket(case), rocketpy_environment(case),
                             terminate_on_apogee=True)  # fmt: skip
        return float(rp.apogee) - case.config.launch.altitude_m, float(rp.apogee_time), rp

    def variant(env):
        data = read_toml(EXAMPLE)
        data["environment"] = env
        return validate_sounding_rocket(data, EXAMPLE)

    case = load_sounding_rocket(EXAMPLE)
    rp_h, rp_t, rp = theirs(case)
    rp_rail = float(rp.out_of_rail_time)
    rows = []
    earths = [
        ("rotating WGS-84, J2 (the example's)", case),
        ("non-rotating WGS-84, J2", variant({"planet": "wgs84", "rotating": False})),
        ("flat, non-rotating, Somigliana (RocketPy's own)",
         variant({"planet": "flat", "gravity": "somigliana", "atmosphere": "us76"})),
    ]  # fmt: skip
    for label, c in earths:
        h, t, rail = ours(c)
        rows.append(
            [
                label,
                f"{h:.2f} m",
                f"{rp_h:.2f} m",
                f"{h / rp_h - 1:+.1e}",
                f"{t:.3f} s / {rp_t:.3f} s",
                f"{rail:.5f} s / {rp_rail:.5f} s",
            ]
        )
    header = [
        "our Earth",
        "apogee above the pad, hylaunch",
        "RocketPy",
        "difference",
        "apogee time, hylaunch / RocketPy",
        "rail exit, hylaunch / RocketPy",
    ]
    out = {"rocketpy_example.md": table(header, rows)}

    prp_h, _, _ = theirs(powered_case())
    rows = []
    for label, flat in (("rotating WGS-84, J2", False),
                        ("flat, non-rotating, Somigliana", True)):  # fmt: skip
        h, _, _ = ours(powered_case(flat=flat))
        rows.append(
            [
                f"power-on/off drag and grains, {label}",
                f"{h:.2f} m",
                f"{prp_h:.2f} m",
                f"{h / prp_h - 1:+.1e}",
            ]
        )
    pc = powered_case()
    for tab in ("power_off", "power_on"):
        data = pc.config.model_dump(exclude_none=True)
        data["aero"] = {"lift": "barrowman", tab: data["aero"][tab]}
        data["aero"]["power_on" if tab == "power_off" else "power_off"] = data["aero"][tab]
        h, _, _ = ours(validate_sounding_rocket(data, EXAMPLE))
        rows.append(
            [
                f"the {tab.replace('_', '-')} table in both phases (rotating WGS-84)",
                f"{h:.2f} m",
                f"{prp_h:.2f} m",
                f"{h / prp_h - 1:+.1e}",
            ]
        )
    grains = powered_case(flat=True, powered=False)
    h, _, _ = ours(grains)
    g_h, _, _ = theirs(grains)
    rows.append(
        [
            "grains alone, one Cd table, flat (RocketPy: SolidMotor)",
            f"{h:.3f} m",
            f"{g_h:.3f} m",
            f"{h / g_h - 1:+.1e}",
        ]
    )
    h0, _, _ = ours(earths[2][1])
    rows.append(
        [
            "cylinder, one Cd table, flat (RocketPy: GenericMotor)",
            f"{h0:.3f} m",
            f"{rp_h:.3f} m",
            f"{h0 / rp_h - 1:+.1e}",
        ]
    )
    header = ["rocket", "apogee above the pad, hylaunch", "RocketPy", "difference"]
    out["rocketpy_powered.md"] = table(header, rows)
    note = (
        "<small>Produced by tools/docs_numbers.py (rocketpy_comparison): the flights of "
        "`pytest -s tests/test_rocketpy_comparison.py`.</small>\n"
    )
    out["rocketpy_example.md"] += note
    out["rocketpy_powered.md"] += note
    return out


def _script(script: str, *args: str) -> str:
    """stdout of ``python benchmarks/SCRIPT ARGS`` run from the repository root."""
    import subprocess
    import sys

    from docs_common import ROOT

    r = subprocess.run([sys.executable, f"benchmarks/{script}", *args], cwd=ROOT,
                       capture_output=True, text=True, check=True)  # fmt: skip
    return r.stdout


def mass_complete() -> dict[str, str]:
    """The added lines of the complete mass model on the Table-1 file, with and without the
    growth allowance (``benchmarks/mass_model_table1.py --no-fly``)."""
    out = {}
    for maturity, name in (
        ("estimated", "mass_complete.md"),
        ("actual", "mass_complete_actual.md"),
    ):
        args = ("--maturity", maturity, "--no-fly")
        text = _script("mass_model_table1.py", *args)
        body = "\n".join(line for line in text.splitlines() if not line.startswith("## "))
        note = (
            f"<small>Produced by `python benchmarks/mass_model_table1.py {' '.join(args)}`.</small>"
        )
        out[name] = body.strip() + "\n\n" + note + "\n"
    return out


def eng_round_trip() -> dict[str, str]:
    """The stage-3 hybrid's RASP .eng export read back by hylaunch's reader and by
    RocketPy's GenericMotor: total impulse against the simulated one."""
    import numpy as np
    from rocketpy import GenericMotor

    from hylaunch.io.thrustcurve import read_eng

    file = f"{EX}/motors/stage3_hybrid.toml"
    with tempfile.TemporaryDirectory() as tmp:
        eng = Path(tmp) / "stage3.eng"
        summary = json.loads(run("motor", "simulate", file, "--eng", str(eng), "--json"))
        curve = read_eng(eng)
        ours = float(np.trapezoid(curve.thrust_N, curve.time_s))
        rp = GenericMotor.load_from_eng_file(
            str(eng), coordinate_system_orientation="nozzle_to_combustion_chamber"
        )
        theirs = float(rp.total_impulse)
    sim = summary["total_impulse_Ns"]
    rows = [
        ["simulated (motor simulate)", f"{sim:,.0f}", "-"],
        [
            "the .eng read by hylaunch.io.thrustcurve.read_eng",
            f"{ours:,.0f}",
            f"{ours / sim - 1:+.1e}",
        ],
        ["the .eng read by RocketPy's GenericMotor", f"{theirs:,.0f}", f"{theirs / sim - 1:+.1e}"],
    ]
    return {"eng_round_trip.md": table(["total impulse", "N s", "difference"], rows)
            + command_line("motor", "simulate", file, "--eng", "stage3.eng", "--json")}  # fmt: skip


def run_bounds() -> dict[str, str]:
    """Steps per simulated second and the smallest step asked for, on the shipped flights
    (``benchmarks/bench_run_bounds.py``: every simulate() call of every example)."""
    text = _script("bench_run_bounds.py").rstrip()
    return {"run_bounds.md": f"```text\n$ python benchmarks/bench_run_bounds.py\n{text}\n```\n"}


def collocation_checks() -> dict[str, str]:
    """The collocation against the linear-tangent closed form (errors per mesh) and the
    Delta III published case (final mass per mesh), as tests/test_optimal_collocation.py and
    tests/test_optimal_delta3.py solve them."""
    import sys

    import numpy as np
    from docs_common import ROOT

    sys.path.insert(0, str(ROOT / "tests"))
    import test_optimal_collocation as lt
    from hylaunch.studies.optimal.collocation import solve
    from hylaunch.studies.optimal.delta3 import PUBLISHED_FINAL_MASS_KG, solve_delta3

    rows, prev = [], None
    for n in (4, 8, 16, 32, 64):
        sol = solve(lt._single(n), tol=1e-14)
        ps = sol.phases[0]
        e_tf = abs(sol.objective - lt.TF)
        e_u = float(np.max(np.abs(ps.u[:, 0] - np.arctan(lt.P0 - lt.C * ps.t_s))))
        ratio = "-" if prev is None else f"{prev / e_tf:.1f}"
        rows.append([str(n), f"{e_tf:.1e}", f"{e_u:.1e}", ratio])
        prev = e_tf
    out = {"collocation_linear_tangent.md": table(
        ["intervals", "tf error [s]", "pitch error [rad]", "tf error ratio to the coarser mesh"],
        rows) + f"\nExact optimum: tf = {lt.TF:.4f} s.\n\n"
        "<small>Produced by tools/docs_numbers.py (collocation_checks): the solves of "
        "tests/test_optimal_collocation.py.</small>\n"}  # fmt: skip
    rows = []
    for k in (3, 4, 8, 16, 32):
        mesh = {3: (3, 3, 4, 8), 4: (4, 4, 5, 12)}.get(k, (k, k, round(1.25 * k), 3 * k))
        r = solve_delta3(mesh)
        sol = r.solution
        rows.append([", ".join(map(str, mesh)) + (" (default)" if mesh == (8, 8, 10, 24) else ""),
                     f"{r.final_mass_kg:.4f}", f"{r.relative_error:+.1e}",
                     str(getattr(sol, "iterations", "-")),
                     f"{float(sol.phases[-1].t_s[-1]):.3f}"])  # fmt: skip
    out["collocation_delta3.md"] = table(
        ["intervals per phase", "final mass [kg]", f"vs {PUBLISHED_FINAL_MASS_KG}",
         "IPOPT iterations", "final time [s]"], rows) + (
        "<small>Produced by tools/docs_numbers.py (collocation_checks): "
        "`hylaunch.studies.optimal.delta3.solve_delta3(mesh)`.</small>\n")  # fmt: skip
    return out


OPT_FILE = f"{EX}/missions/seed_launcher_ideal.toml"


def optimize_ideal() -> dict[str, str]:
    """The optimal ascent of the ideal-loop Table-1 file, flown in 6-DOF, at the payload
    heating criterion and with a margin on it (``hylaunch optimize FILE --json``)."""
    rows = []
    file_mass = None
    cases = (("heating limit 1135 W/m^2 (the criterion)", ()),
             ("heating limit 800 W/m^2 (a margin)", ("--heat-flux-max", "800 W/m^2")))  # fmt: skip
    for label, extra in cases:
        with tempfile.TemporaryDirectory() as tmp:
            r = json.loads(run("optimize", OPT_FILE, "--out", tmp, *extra, "--json", ok=(0, 4)))
        f = r.get("flown_6dof") or {}
        file_mass = r.get("file_6dof_insertion_mass_kg")
        diff = f.get("relative_difference_final_mass")
        viol = f.get("constraint_violations")
        rows.append([
            label, "converged" if r["converged"] else f"not converged ({r['status']})",
            f"{r['final_mass_kg']:.3f} kg (stage-3 margin {r['margin_kg']:.2f} kg, kick "
            f"{r['kick_deg']:.3f} deg, {r['iterations']} iterations)",
            "-" if f.get("insertion_mass_kg") is None else
            f"{f['insertion_mass_kg']:.3f} kg ({100 * diff:+.2f} %), {f['perigee_km']:.1f} x "
            f"{f['apogee_km']:.1f} km; violations: {'; '.join(viol) if viol else 'none'}",
        ])  # fmt: skip
    head = f"The file's own programs flown in 6-DOF: {g(file_mass, 5)} kg in orbit.\n\n"
    return {"optimize_ideal.md": head + table(
        ["optimum", "IPOPT", "3-DOF mass in orbit", "6-DOF flying the optimum (vs 3-DOF)"],
        rows) + command_line("optimize", OPT_FILE, "--out", "DIR", "--json").replace(
            "`.</small>", "` (second row: `--heat-flux-max '800 W/m^2'`).</small>")}  # fmt: skip


MICROGRAVITY = ("microgravity", f"{EX}/seed_suborbital.toml",
                "--payloads", "100,200,300,400,500")  # fmt: skip


def microgravity_opt() -> dict[str, str]:
    """Optimal microgravity time against payload (the suborbital form of the 3-DOF
    collocation), and the file's own 6-DOF flight at its payload for comparison."""
    import subprocess
    import sys

    from docs_common import ROOT

    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "hylaunch", *MICROGRAVITY, "--out", tmp],
                       cwd=ROOT, check=True, capture_output=True, text=True)  # fmt: skip
        with open(Path(tmp) / "microgravity_vs_payload.csv", newline="") as f:
            points = list(csv.DictReader(f))
    rows = [[f"{float(p['payload_kg']):.0f}", f"{float(p['microgravity_s']):.1f}",
             f"{float(p['apogee_km']):.1f}", f"{float(p['kick_deg']):.3f}",
             p["iterations"] + ("" if p["converged"] == "True" else " (not converged)")]
            for p in points]  # fmt: skip
    s, _ = fly(f"{EX}/seed_suborbital.toml")
    text = table(["payload [kg]", "optimal microgravity [s]", "apogee [km]", "kick [deg]",
                  "IPOPT iterations"], rows)  # fmt: skip
    text += (f"\nThe file's own 6-DOF flight at {g(s['payload_kg'])} kg: "
             f"{g(s['microgravity_time_s'])} s of microgravity, apogee "
             f"{g(s['suborbital_apogee_km'])} km.\n\n")  # fmt: skip
    shown = " ".join(f"'{a}'" if " " in a else a for a in MICROGRAVITY)
    return {
        "microgravity_opt.md": text + f"<small>Produced by `hylaunch {shown} --out DIR` "
        f"and `hylaunch fly {EX}/seed_suborbital.toml --out DIR --json`.</small>\n"
    }


def body_frame() -> dict[str, str]:
    """The paper's flat body-frame equations (with and without the cross products) against
    the ECI flight core: largest horizontal and altitude differences, on the flights of
    tests/test_dynamics_body_frame.py."""
    import math
    import sys

    from docs_common import ROOT

    sys.path.insert(0, str(ROOT / "tests"))
    import test_dynamics_body_frame as bf
    from hylaunch.dynamics import make_environment
    from hylaunch.earth.constants import NESC_WGS84

    def fmt(d):
        return f"{d * 1e3:.1f} mm" if d < 0.1 else f"{d:.3g} m"

    still = bf._round_still_earth()
    hop = ([0.0, 10.0, -30.0], [math.pi / 2, 1.2, 0.0])
    spin = [math.radians(v) for v in (10.0, 20.0, 30.0)]
    shot = ([0.0, 304.8, -304.8], [math.pi / 2, 0.0, 0.0], [0, 0, 0], 30.0)
    fast = ([0.0, 1414.2, -1414.2], [math.pi / 2, math.pi / 4, 0.0], [0, 0, 0], 120.0)
    flights = [
        ("6 s hop, 30 m/s up, 10 m/s east, still round Earth, no body rotation",
         (still, *hop, [0, 0, 0], 6.0), {}),
        ("same hop, body spinning 10/20/30 deg/s", (still, *hop, spin, 6.0), {}),
        ("NESC case 9 shot (304.8 m/s east + up, 30 s), still round Earth", (still, *shot),
         {"step_s": 0.02, "only": True}),
        ("same shot over the rotating WGS-84 Earth",
         (make_environment(NESC_WGS84, "j2", "us76"), *shot), {"step_s": 0.02, "only": True}),
        ("2 km/s at 45 deg, 120 s, still round Earth", (still, *fast),
         {"step_s": 0.05, "only": True}),
    ]  # fmt: skip
    rows = []
    for label, args, kw in flights:
        step = kw.get("step_s", 0.005)
        h, a = bf._fly_both(*args, True, step_s=step)
        with_cross = f"{fmt(h)} horiz., {fmt(a)} alt."
        if kw.get("only"):
            without = ""
        else:
            h2, a2 = bf._fly_both(*args, False, step_s=step)
            without = f"{fmt(h2)} horiz., {fmt(a2)} alt."
        rows.append([label, with_cross, without])
    return {"body_frame.md": table(["flight", "eqs 37-39 vs ECI", "eqs 51-53 vs ECI"], rows)
            + "<small>Produced by tools/docs_numbers.py (body_frame): the flights of "
            "tests/test_dynamics_body_frame.py.</small>\n"}  # fmt: skip


# ----------------------------------------------------------------------------- Monte Carlo


def mc_dropped_bodies() -> dict[str, str]:
    """The bodies the Table-1 flight drops and where they come down (``dropped_bodies`` of
    ``hylaunch fly examples/seed_launcher.toml --json``), with the distance and bearing of
    each impact from the pad on the WGS-84 ellipsoid (geographiclib)."""
    import tomllib

    from geographiclib.geodesic import Geodesic

    file = f"{EX}/seed_launcher.toml"
    site = tomllib.loads((ROOT / file).read_text())["site"]
    lat0, lon0 = site["latitude_deg"], site["longitude_deg"]
    s, args = fly(file)
    rows = []
    for b in s.get("dropped_bodies") or []:
        if b["impact_lat_deg"] is None:
            impact = ["does not come down", "-", "-"]
        else:
            geo = Geodesic.WGS84.Inverse(lat0, lon0, b["impact_lat_deg"], b["impact_lon_deg"])
            impact = [f"{b['impact_time_s']:.1f}",
                      f"{b['impact_lat_deg']:.4f}, {b['impact_lon_deg']:.4f}",
                      f"{geo['s12'] / 1e3:.0f} km, {geo['azi1'] % 360:.0f} deg"]  # fmt: skip
        rows.append([b["body"], f"{b['mass_kg']:.1f}", f"{b['ballistic_coefficient_kg_m2']:.1f}",
                     f"{b['release_time_s']:.1f}", *impact])  # fmt: skip
    header = ["body", "mass [kg]", "beta [kg/m^2]", "released [s]", "impact [s]",
              "impact lat, lon [deg]", "from the pad (distance, azimuth)"]  # fmt: skip
    return {"mc_dropped_bodies.md": table(header, rows) + command_line(*args)}


def mc_impact_check() -> dict[str, str]:
    """The vacuum fall over a non-rotating sphere against the range equation and Kepler's
    time of flight, as tests/test_impact.py::test_vacuum_range_equation_on_a_sphere computes
    it, beside the bounds it asserts."""
    import math

    import numpy as np

    sys.path.insert(0, str(ROOT / "tests"))
    import test_impact as ti

    env = ti.make_environment(ti.sphere(ti.R), "point-mass", "vacuum")
    h0, v0, g0 = 100e3, 3000.0, math.radians(30.0)
    r0 = ti.R + h0
    arc = ti.propagate_ballistic(0.0, np.array([r0, 0.0, 0.0]),
                                 v0 * np.array([math.sin(g0), math.cos(g0), 0.0]),
                                 ti.BallisticBody("b", 100.0, 1.0), env)  # fmt: skip
    psi, tof = ti._kepler_range(r0, v0, g0, ti.R)
    psi_sim = math.atan2(arc.impact_r_I[1], arc.impact_r_I[0])
    rows = [
        ["range on the sphere", f"{psi * ti.R / 1e3:.1f} km",
         f"{abs(psi_sim - psi) * ti.R:.1e} m", "1 m"],
        ["time of flight", f"{tof:.2f} s", f"{abs(arc.impact_time_s - tof):.1e} s", "1e-3 s"],
    ]  # fmt: skip
    text = table(["from 100 km at 3 km/s and 30 deg", "closed form", "simulated - closed form",
                  "test bound"], rows)  # fmt: skip
    text += (
        "<small>Produced by tools/docs_numbers.py (mc_impact_check): the case of "
        "tests/test_impact.py::test_vacuum_range_equation_on_a_sphere.</small>\n"
    )
    return {"mc_impact_check.md": text}


def mc_rocketpy() -> dict[str, str]:
    """hylaunch's campaign and RocketPy's MonteCarlo on the same rocket and dispersions (the
    files and the statistics of tests/test_mc_rocketpy.py, N = 150 each; hylaunch on one
    worker: its table does not depend on the number of workers)."""
    import math
    import tempfile

    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.runner import run_campaign

    sys.path.insert(0, str(ROOT / "tests"))
    import test_mc_rocketpy as tm

    n = 150
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        flight, disp = tm.comparison_files(folder)
        res = run_campaign(flight, disp, n, folder / "hylaunch_mc", seed=1, workers=1,
                           progress=False)  # fmt: skip
        ours = pq.read_table(res.table_path).to_pandas()["apogee_agl_m"].to_numpy()
        theirs = tm.rocketpy_monte_carlo(flight, n, folder)
    m1, m2, s1, s2 = ours.mean(), theirs.mean(), ours.std(ddof=1), theirs.std(ddof=1)
    se_mean = math.sqrt(s1**2 / n + s2**2 / n)
    se_std = math.sqrt(s1**2 / (2 * n) + s2**2 / (2 * n))
    rows = [
        ["mean", f"{m1:.1f}", f"{m2:.1f}", f"{m1 - m2:+.1f}", f"{se_mean:.1f}",
         f"{4.5 * se_mean:.1f}"],
        ["standard deviation", f"{s1:.1f}", f"{s2:.1f}", f"{s1 - s2:+.1f}", f"{se_std:.1f}",
         f"{4.5 * se_std:.1f}"],
    ]  # fmt: skip
    text = table([f"apogee above the pad, N = {n} each [m]", "hylaunch", "RocketPy",
                  "difference", "standard error of the difference", "test bound (4.5 se)"],
                 rows)  # fmt: skip
    text += (
        "<small>Produced by tools/docs_numbers.py (mc_rocketpy): the campaigns of "
        "tests/test_mc_rocketpy.py.</small>\n"
    )
    return {"mc_rocketpy.md": text}


#: flights of each launcher campaign the docs quote (the issue's N); the environment variable
#: MC_LAUNCHERS_N overrides it for a trial of the generator (never committed at another N)
MC_LAUNCHERS_N = 1000
#: (flight file, its dispersion file, label) of the launcher campaigns
MC_LAUNCHERS = (
    (f"{EX}/seed_launcher.toml", f"{EX}/dispersions/seed_launcher.toml", "Table-1 launcher"),
    (f"{EX}/seed_launcher_400km.toml", f"{EX}/dispersions/seed_launcher_400km.toml",
     "400 km variant"),
)  # fmt: skip
#: the insertion scatter of both campaigns, written to docs/img (docs/gen is not part of the
#: built site: the pages include its snippets, they do not link to it)
MC_LAUNCHERS_PLOT = "mc_launchers_insertion.png"


def launcher_campaign_summary(table, success: tuple[str, ...], first: int = 3) -> dict:
    """What the docs quote of a launcher campaign's runs table (a pandas DataFrame).

    Returns the outcome counts, the success count, the mean and sample standard deviation
    (ddof = 1) of perigee [km], apogee [km] and inclination [deg] over the runs whose
    outcome is in ``success`` (the runs on target), and the first ``first`` runs that are
    not on target: (run, outcome, error class, message or outcome detail).
    """
    import numpy as np

    on = table[table["outcome"].isin(success)]
    spread = {}
    for c in ("perigee_km", "apogee_km", "inclination_deg"):
        v = np.asarray(on[c], dtype=float)
        v = v[np.isfinite(v)]
        spread[c] = (float(v.mean()) if v.size else float("nan"),
                     float(v.std(ddof=1)) if v.size > 1 else float("nan"), int(v.size))  # fmt: skip
    off = table[~table["outcome"].isin(success)].sort_values("run").head(first)
    misses = []
    for _, r in off.iterrows():
        text = r["error_message"] if r["outcome"] == "failure" else r["outcome_detail"]
        misses.append((int(r["run"]), str(r["outcome"]), str(r["error_class"] or "-"),
                       str(text or "-")))  # fmt: skip
    counts = table["outcome"].value_counts()
    return {"n": len(table), "outcomes": {str(k): int(v) for k, v in counts.items()},
            "successes": len(on), "spread": spread, "misses": misses}  # fmt: skip


def _insertion_plot(tables: list, labels: list[str], path: Path, boxes=None) -> None:
    """Perigee against apogee of every run that reached a bound orbit, one panel per
    campaign, coloured by outcome class; ``boxes``: per campaign, (target altitude [km],
    perigee tolerance [km], apogee tolerance [km]) drawn as the on-target box, or None."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, len(tables), figsize=(6 * len(tables), 5), squeeze=False)
    boxes = boxes or [None] * len(tables)
    for ax, t, label, box in zip(axes[0], tables, labels, boxes, strict=True):
        for cls in sorted(t["outcome"].unique()):
            sub = t[t["outcome"] == cls]
            pe, ap = (np.asarray(sub[c], dtype=float) for c in ("perigee_km", "apogee_km"))
            ok = np.isfinite(pe) & np.isfinite(ap)
            if ok.any():
                ax.plot(ap[ok], pe[ok], ".", ms=3, label=f"{cls} ({int(ok.sum())})")
        title = f"{label}: {len(t)} dispersed flights"
        if box is not None:  # the axes keep the points' range: an edge off it is not drawn
            h, dp, da = box
            ax.relim()
            ax.autoscale_view()
            ax.autoscale(False)
            ax.plot([h - da, h + da, h + da, h - da, h - da], [h - dp, h - dp, h + dp, h + dp,
                    h - dp], "k--", lw=0.8, label="on-target box")  # fmt: skip
            title += f"\non target: perigee {h:g} +- {dp:g} km, apogee {h:g} +- {da:g} km"
        ax.ticklabel_format(useOffset=False)
        ax.set_xlabel("apogee [km]")
        ax.set_ylabel("perigee [km]")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def mc_launchers(n: int | None = None, img_dir: Path | None = None) -> dict[str, str]:
    """The launcher campaigns at N flights each (``MC_LAUNCHERS_N``): ``hylaunch mc FILE
    DISPERSIONS --n N --out DIR`` in a child process on the machine's cores, for the
    Table-1 launcher and the 400 km variant; outcomes, success probability with its 95 %
    Wilson interval, insertion spread on target, the first runs off target, wall time and
    CPU (the hylaunch process and its worker processes, from the rusage of waited-for
    children), the load average, and one warm flight of each flown in this process for the
    cost of a flight alone. Writes the insertion scatter to ``img_dir`` (docs/img)."""
    import os
    import resource
    import subprocess
    import time

    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.dispersions import load_campaign
    from hylaunch.studies.montecarlo.outcomes import success_classes
    from hylaunch.studies.montecarlo.report import mission_circularise, mission_mode
    from hylaunch.studies.montecarlo.runner import run_batch

    n = n or int(os.environ.get("MC_LAUNCHERS_N", MC_LAUNCHERS_N))
    img_dir = img_dir or ROOT / "docs" / "img"
    img_dir.mkdir(parents=True, exist_ok=True)
    cores = os.cpu_count() or 1

    def children_cpu() -> float:
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)
        return ru.ru_utime + ru.ru_stime

    rows, miss_rows, tables, labels, timing, boxes = [], [], [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (file, disp, label) in enumerate(MC_LAUNCHERS):
            out = Path(tmp) / f"mc{k}"
            args = ["mc", file, disp, "--n", str(n), "--out", str(out), "--no-progress"]
            load0 = os.getloadavg()
            t0, c0 = time.perf_counter(), children_cpu()
            subprocess.run([sys.executable, "-m", "hylaunch", *args], cwd=ROOT, check=True,
                           capture_output=True, text=True)  # fmt: skip
            wall, cpu = time.perf_counter() - t0, children_cpu() - c0
            load1 = os.getloadavg()
            stats = json.loads((out / "statistics.json").read_text())
            t = pq.read_table(out / "runs.parquet").to_pandas()
            camp = load_campaign(ROOT / file, ROOT / disp)
            success = success_classes("launcher", mission_mode(camp), mission_circularise(camp))
            run_batch(camp, 0, 1)  # warm: kernels, tables, the flight software's caches
            c1 = time.process_time()
            run_batch(camp, 1, 2)
            warm = time.process_time() - c1
            summ = launcher_campaign_summary(t, success)
            tol = camp.outcome
            boxes.append((camp.flight["mission"]["target_altitude_m"] / 1e3,
                          tol.perigee_tolerance_km, tol.apogee_tolerance_km))  # fmt: skip
            tables.append(t)
            labels.append(label)
            lo, hi = stats["success_ci95"]
            outcomes = ", ".join(f"{c} {m}" for c, m in summ["outcomes"].items())
            sp = summ["spread"]

            def ms(c, d=2, sp=sp):
                m, s, _ = sp[c]
                return f"{m:.{d}f} +- {s:.3g}"

            rows.append([f"{label} (`{Path(file).name}`)", outcomes,
                         f"{stats['success_probability']:.3f} [{lo:.3f}, {hi:.3f}]",
                         ms("perigee_km"), ms("apogee_km"), ms("inclination_deg", 4)])  # fmt: skip
            for run_i, cls, err, msg in summ["misses"]:
                miss_rows.append([label, str(run_i), cls, err, msg.replace("|", "/")])
            timing.append([label, f"{wall:.0f} s ({n / wall:.2f} flights/s)",
                           f"{cpu:.0f} s = {cpu / n * 1e3:.0f} ms per flight",
                           f"{cpu / cores:.0f} s", f"{warm * 1e3:.0f} ms",
                           f"{load0[0]:.1f} -> {load1[0]:.1f}"])  # fmt: skip
        _insertion_plot(tables, labels, img_dir / MC_LAUNCHERS_PLOT, boxes)
    what = (f"{n} dispersed flights each, on a local cluster of {cores} worker processes "
            f"(the machine's cores)")  # fmt: skip
    text = f"{what}; the spreads are the mean +- the standard deviation of the runs on target.\n\n"
    text += table(["campaign", "outcomes", "success probability [95 % interval]",
                   "perigee [km]", "apogee [km]", "inclination [deg]"], rows)  # fmt: skip
    text += "\nThe first runs off target in each campaign (run, class, error, message):\n\n"
    text += (table(["campaign", "run", "outcome", "error class", "message or detail"], miss_rows)
             if miss_rows else "none: every run reached the orbit on target.\n")  # fmt: skip
    text += (f"\nTime of the whole command (cluster start, each worker's imports and kernel "
             f"loading, the flights, the merge and the report), on a machine with {cores} "
             f"cores:\n\n")  # fmt: skip
    text += table(["campaign", "wall", "CPU of hylaunch and its workers",
                   f"CPU / {cores} (wall on idle cores, at least)",
                   "CPU of one warm flight in one process", "load average before -> after"],
                  timing)  # fmt: skip
    shown = " ".join(["mc", MC_LAUNCHERS[0][0], MC_LAUNCHERS[0][1], "--n", str(n),
                      "--out", "DIR", "--no-progress"])  # fmt: skip
    text += (f"\n<small>Produced by tools/docs_numbers.py (mc_launchers): `hylaunch {shown}` "
             f"and the same for {MC_LAUNCHERS[1][0]} with {MC_LAUNCHERS[1][1]}; figure "
             f"docs/img/{MC_LAUNCHERS_PLOT}.</small>\n")  # fmt: skip
    return {"mc_launchers.md": text}


#: the Monte Carlo benchmark as the docs run it: its default 10,000 sounding-rocket flights on
#: the machine's cores, no launcher campaign; RocketPy's MonteCarlo is its own generator
BENCH_MC = ("--skip-launcher", "--skip-rocketpy")
#: RocketPy's MonteCarlo costs about 0.27 s of CPU per flight: the benchmark's default (the
#: sounding-rocket campaign's 10,000) is some 45 minutes of CPU, which a shared 2-core
#: machine does not give in an hour; the docs quote both codes at 2000 flights each
BENCH_MC_ROCKETPY = ("--only-rocketpy", "--n-rocketpy", "2000")


#: RocketPy's own progress and file messages, and the closing JSON of bench_mc.py: left out
_RP_NOISE = ("Iterations completed", "The following", "A total of", "Starting Monte Carlo",
             "Completed ", "Total wall time", "Results saved", "Running Monte Carlo",
             "Current iteration", "Simulation ")  # fmt: skip


def _bench_mc_text(text: str) -> str:
    """bench_mc.py's measurement lines (the output of ``_bench``), without RocketPy's
    progress messages and the JSON summary that repeats them."""
    lines = text.splitlines()
    if "{" in lines:
        end = lines.index("{")
        lines = [*lines[:end], "```"]
    return "\n".join(x for x in lines if not x.lstrip().startswith(_RP_NOISE)) + "\n"


def bench_mc() -> dict[str, str]:
    """Monte Carlo throughput (``benchmarks/bench_mc.py``), timed."""
    return {"bench_mc.md": _bench_mc_text(_bench("bench_mc.py", *BENCH_MC))}


def bench_mc_rocketpy() -> dict[str, str]:
    """RocketPy's MonteCarlo and hylaunch's campaign on the comparison rocket at the
    sounding-rocket campaign's N, on the same workers (``benchmarks/bench_mc.py
    --only-rocketpy``), timed."""
    return {"bench_mc_rocketpy.md": _bench_mc_text(_bench("bench_mc.py", *BENCH_MC_ROCKETPY))}


STUDIES: dict[str, Callable[[], dict[str, str]]] = {
    "rocketpy_comparison": rocketpy_comparison,
    "mass_complete": mass_complete,
    "eng_round_trip": eng_round_trip,
    "run_bounds": run_bounds,
    "collocation_checks": collocation_checks,
    "optimize_ideal": optimize_ideal,
    "microgravity_opt": microgravity_opt,
    "body_frame": body_frame,
    "mc_dropped_bodies": mc_dropped_bodies,
    "mc_impact_check": mc_impact_check,
    "mc_rocketpy": mc_rocketpy,
    "mc_launchers": mc_launchers,
}

# ----------------------------------------------------------------------------- timings


def _bench(script: str, *args: str) -> str:
    """The output of ``python benchmarks/SCRIPT ARGS`` as a text block, with the command."""
    shown = " ".join(["python", f"benchmarks/{script}", *args])
    return f"```text\n$ {shown}\n{_script(script, *args).rstrip()}\n```\n"


def bench_vs_rocketpy() -> dict[str, str]:
    return {"bench_vs_rocketpy.md": _bench("bench_vs_rocketpy.py", "--repeat", "9")}


def bench_along_track() -> dict[str, str]:
    return {"bench_along_track.md": _bench("bench_along_track.py")}


def bench_sizing() -> dict[str, str]:
    """One sizing of the 400 km mission without the 6-DOF checks, timed."""
    return {"bench_sizing.md": _bench("bench_sizing.py")}


def bench_navigation() -> dict[str, str]:
    """CPU time of the navigation components per simulated second, timed."""
    return {"bench_navigation.md": _bench("bench_navigation.py")}


def bench_nav_loop() -> dict[str, str]:
    """CPU time of a Table-1 flight with the navigation in the loop, timed."""
    return {"bench_nav_loop.md": _bench("bench_nav_loop.py", "--profile", "--configs",
                                        "hg1700:gps", "hg1700:gps:biases")}  # fmt: skip


#: timings: written by ``--bench`` on the machine that runs it, never compared by ``--check``
#: (they vary with the machine and its load)
BENCH: dict[str, Callable[[], dict[str, str]]] = {
    "bench_vs_rocketpy": bench_vs_rocketpy,
    "bench_along_track": bench_along_track,
    "bench_mc": bench_mc,
    "bench_mc_rocketpy": bench_mc_rocketpy,
    "bench_sizing": bench_sizing,
    "bench_navigation": bench_navigation,
    "bench_nav_loop": bench_nav_loop,
}
