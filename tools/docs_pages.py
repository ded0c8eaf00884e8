"""Generators of the numbers quoted on the theory and model pages (launcher vehicle,
launcher, propulsion, thermochemistry): each returns {snippet file name: Markdown}, written
to ``docs/gen/`` by tools/docs_numbers.py, with the command that produced it underneath."""

from __future__ import annotations

import csv
import json
import tempfile
from collections.abc import Callable
from pathlib import Path

from docs_common import EX, command_line, fly, g, python_line, run, table

# ----------------------------------------------------------------------------- fast

STACK_CODE = "from hylaunch.vehicle.stack import table1_stack; print(table1_stack().summary())"


def stack_table1() -> dict[str, str]:
    """The Table-1 stack as built (``table1_stack()``): masses per stage, lift-off figures,
    the stage-1 thrust history, zero-lift axial force and static margins per configuration."""
    from hylaunch.units import ATM, G0
    from hylaunch.vehicle.stack import table1_stack

    stack = table1_stack()
    s = stack.summary()
    st = s["stages"]
    rows = [
        ["Table 1 ideal propellant F t_b / (Isp g0) [kg]",
         *(g(x["ideal_propellant_kg"], 5) for x in st)],
        ["designed motor, expelled [kg]", *(g(x["propellant_expelled_kg"], 5) for x in st)],
        ["motor loaded / burnout [kg]",
         *(f"{g(x['motor_loaded_kg'], 5)} / {g(x['motor_burnout_kg'])}" for x in st)],
        ["stage structure outside the motor [kg]", *(g(x["structure_kg"], 3) for x in st)],
        ["inert fraction [-]", *(g(x["inert_fraction"], 3) for x in st)],
        ["diameter [m]", *(g(x["diameter_m"], 3) for x in st)],
    ]  # fmt: skip
    header = ["", *(x["name"].replace("stage", "stage ") for x in st)]
    m0 = s["liftoff_mass_kg"]
    thrust = {t: stack.liftoff_thrust_N(ATM, t) for t in (0.5, 2.0, 50.0, 98.0)}
    lift = [
        ["lift-off mass", g(m0), "kg"],
        ["length", g(s["length_m"], 3), "m"],
        ["weight at lift-off, m g0", g(m0 * G0 / 1e3, 3), "kN"],
        ["stage-1 thrust at sea level, t = 1 s", g(s["liftoff_thrust_N"] / 1e3, 3), "kN"],
        ["thrust-to-weight at t = 1 s", g(s["liftoff_thrust_to_weight"], 3), "-"],
    ]
    lift += [[f"stage-1 thrust at sea level, t = {t:g} s", g(f / 1e3, 3), "kN"]
             for t, f in thrust.items()]  # fmt: skip
    out = {
        "stack_table1.md": table(header, rows) + "\n" + table(["quantity", "value", "unit"], lift)
        + python_line(STACK_CODE)
    }  # fmt: skip

    machs = (0.3, 0.8, 1.0, 1.2, 2.0, 4.0, 8.0, 15.0)
    ca_rows, sm_rows = [], []
    for c in stack.configurations:
        ca_rows.append([f"{c.index} {c.name}", *(g(c.aero.axial(m, 1e7, False), 3) for m in machs)])
        cg0 = -c.mass_properties(0.0, c.initial_mass_kg).cg_B[0]
        cg1 = -c.mass_properties(c.motor_end_time_s, c.final_mass_kg).cg_B[0]
        sm_rows.append([f"{c.index} {c.name}",
                        *(f"{c.static_margin(m, cg0):.2f} / {c.static_margin(m, cg1):.2f}"
                          for m in (0.5, 1.5, 3.0, 6.0))])  # fmt: skip
    ca = table(["configuration", *(f"M {m:g}" for m in machs)], ca_rows)
    sm = table(["configuration", *(f"M {m:g}" for m in (0.5, 1.5, 3.0, 6.0))], sm_rows)
    out["aero_table1.md"] = (
        "Zero-lift axial-force coefficient CA (power off, unit Reynolds number 1e7 per m):\n\n"
        + ca + "\nStatic margin [calibres] at the ignition / burnout cg of the configuration:\n\n"
        + sm + "<small>Produced by tools/docs_numbers.py (stack_table1): "
        "`table1_stack().configurations[i].aero.axial(mach, 1e7, False)` and "
        "`.static_margin(mach, x_cg)`.</small>\n"
    )  # fmt: skip
    return out


PAPER_MOTORS = ("stage1_solid", "stage2_hybrid", "stage3_hybrid")


def motor_files_paper() -> dict[str, str]:
    """The three Table-1 motor files simulated (``hylaunch motor simulate FILE --json``)."""
    runs = [json.loads(run("motor", "simulate", f"{EX}/motors/{n}.toml", "--json"))
            for n in PAPER_MOTORS]  # fmt: skip

    def amb(r):
        return "sea level" if r["ambient_pressure_Pa"] > 0 else "vacuum"

    rows = [
        ["ambient", *(amb(r) for r in runs)],
        ["mean thrust [kN]", *(g(r["thrust_avg_N"] / 1e3) for r in runs)],
        ["largest thrust [kN]", *(g(r["thrust_max_N"] / 1e3) for r in runs)],
        ["burn time [s]", *(g(r["burn_time_s"]) for r in runs)],
        ["mean Isp at that ambient [s]", *(g(r["isp_avg_s"]) for r in runs)],
        ["mean Isp in vacuum [s]", *(g(r.get("isp_vac_avg_s", r["isp_avg_s"])) for r in runs)],
        ["propellant expelled [kg]", *(g(r["expelled_mass_kg"]) for r in runs)],
        ["peak chamber pressure [MPa]", *(g(r["pc_max_Pa"] / 1e6, 3) for r in runs)],
        ["mean O/F [-]", *(g(r["of_avg"], 3) for r in runs)],
    ]
    text = table(["", *PAPER_MOTORS], rows)
    return {
        "motor_files_paper.md": text
        + command_line("motor", "simulate", f"{EX}/motors/NAME.toml", "--json")
    }


def motor_stage1_thrust() -> dict[str, str]:
    """The sea-level thrust history of the Table-1 solid booster (its shape: near-neutral)."""
    import numpy as np

    file = f"{EX}/motors/stage1_solid.toml"
    with tempfile.TemporaryDirectory() as tmp:
        summary = json.loads(run("motor", "simulate", file, "--out", tmp, "--no-plots", "--json"))
        with open(Path(tmp) / "history.csv", newline="") as f:
            rows = list(csv.DictReader(f))
    t = np.array([float(r["time_s"]) for r in rows])
    thrust = np.array([float(r["thrust_N"]) for r in rows])
    pc = np.array([float(r["pc_Pa"]) for r in rows])
    avg = summary["thrust_avg_N"]
    out = []
    for ti in (0.5, 1.0, 2.0, 30.0, 50.0, 90.0, 98.0):
        f = float(np.interp(ti, t, thrust))
        out.append([f"{ti:g}", g(f / 1e3, 3), g(f / avg, 3)])
    text = table(["t [s]", "thrust at sea level [kN]", "thrust / mean thrust"], out)
    text += (
        f"\nMean thrust {g(avg / 1e3, 4)} kN, largest {g(summary['thrust_max_N'] / 1e3, 3)} kN "
        f"({g(summary['thrust_max_N'] / avg, 3)} x mean), peak chamber pressure "
        f"{g(float(pc.max()) / 1e6, 3)} MPa.\n\n"
    )
    return {"motor_stage1_thrust.md": text + command_line("motor", "simulate", file, "--out",
                                                          "DIR", "--json")}  # fmt: skip


def thermo_methane() -> dict[str, str]:
    """Liquid against solid methane with LOX, 100 atm to 1 atm, shifting equilibrium."""
    rows = []
    for of in ("2.0", "2.5", "3.0", "3.2", "3.5"):
        r = {}
        for fuel in ("liquid-methane", "solid-methane"):
            r[fuel] = json.loads(
                run(
                    "thermo",
                    "point",
                    "--fuel",
                    fuel,
                    "--oxidizer",
                    "lox",
                    "--of",
                    of,
                    "--pc",
                    "100 atm",
                    "--pe",
                    "1 atm",
                    "--json",
                )
            )
        rows.append(
            [
                of,
                f"{r['liquid-methane']['isp_s']:.2f}",
                f"{r['solid-methane']['isp_s']:.2f}",
                f"{r['liquid-methane']['tc_K']:.1f}",
                f"{r['solid-methane']['tc_K']:.1f}",
            ]
        )
    header = ["O/F", "Isp liquid [s]", "Isp solid [s]", "Tc liquid [K]", "Tc solid [K]"]
    return {"thermo_methane.md": table(header, rows) + command_line(
        "thermo", "point", "--fuel", "liquid-methane|solid-methane", "--oxidizer", "lox",
        "--of", "OF", "--pc", "100 atm", "--pe", "1 atm", "--json")}  # fmt: skip


def thermo_ambient() -> dict[str, str]:
    """The Isp at sea level of a fixed nozzle against its vacuum value (eps 10), and the
    adapted area ratio at sea level."""
    base = ("thermo", "point", "--fuel", "solid-methane", "--oxidizer", "lox", "--of", "3.2",
            "--pc", "100 atm")  # fmt: skip
    fixed = json.loads(run(*base, "--eps", "10", "--ambient", "sea-level", "--json"))
    adapted = json.loads(run(*base, "--pe", "1 atm", "--json"))
    rows = [
        ["Isp in vacuum, eps 10", f"{fixed['isp_vac_s']:.2f}", "s"],
        ["Isp at sea level, eps 10", f"{fixed['isp_s']:.2f}", "s"],
        ["drop, vacuum to sea level", f"{fixed['isp_vac_s'] - fixed['isp_s']:.3f}", "s"],
        ["area ratio adapted to 1 atm (largest sea-level Isp)", f"{adapted['eps']:.2f}", "-"],
    ]
    return {"thermo_ambient.md": table(["quantity", "value", "unit"], rows)
            + command_line(*base, "--eps", "10", "--ambient", "sea-level", "--json")}  # fmt: skip


SWEEP = ("thermo", "sweep", "--fuel", "paraffin", "--oxidizer", "lox,n2o,h2o2-90", "--pc",
         "30 bar", "--eps", "10", "--ambient", "sea-level", "--of-min", "1", "--of-max", "10",
         "--of-step", "0.25")  # fmt: skip


def thermo_sweep() -> dict[str, str]:
    """Best Isp of paraffin with three oxidisers at 30 bar, eps 10, sea level."""
    with tempfile.TemporaryDirectory() as tmp:
        run(*SWEEP, "--out", tmp)
        with open(Path(tmp) / "sweep.csv", newline="") as f:
            points = list(csv.DictReader(f))
    best: dict[str, dict] = {}
    for p in points:
        ox = p["oxidizer"]
        if ox not in best or float(p["isp_s"]) > float(best[ox]["isp_s"]):
            best[ox] = p
    rows = [[ox, g(float(b["isp_s"])), g(float(b["of"]), 3), g(float(b["pe_Pa"]) / 1e5, 2)]
            for ox, b in sorted(best.items(), key=lambda kv: -float(kv[1]["isp_s"]))]  # fmt: skip
    header = ["oxidiser", "best Isp at sea level [s]", "at O/F", "exit pressure [bar]"]
    return {"thermo_sweep.md": table(header, rows) + command_line(*SWEEP, "--out", "DIR")}


TABLE2_OX = "lox,hno3,clf3,clo3f,of2,n2o,h2o2-90"


def thermo_study() -> dict[str, str]:
    """The paper's Table 2 against CEA with every oxidiser, and the same study with liquid
    methane, with frozen flow and with paraffin (``hylaunch thermo compare --json``)."""
    args = ("thermo", "compare", "--oxidizer", TABLE2_OX, "--json")
    data = json.loads(run(*args))
    rows = []
    for r in data:
        paper = "-"
        if r["paper_isp_s"] is not None:
            lo_hi = r.get("paper_isp_range_s")
            paper = (f"{g(lo_hi[0])}-{g(lo_hi[1])} ({g(r['paper_isp_s'])})"
                     if lo_hi and lo_hi[0] != lo_hi[1] else g(r["paper_isp_s"]))  # fmt: skip
        diff = "-" if r["diff_best_s"] is None else f"{r['diff_best_s']:+.1f}"
        cost = (
            "-"
            if r["cost_per_kg"] is None
            else f"{g(r['cost_per_kg'], 2)} / {g(r['cost_per_kNs'], 2)}"
        )
        rows.append([r["oxidizer"], f"{r['of_stoich']:.3f}", f"{r['isp_stoich_s']:.1f}",
                     f"{r['tc_stoich_K']:.0f}", f"{r['of_best']:.3f}", f"{r['isp_best_s']:.1f}",
                     paper, diff, cost])  # fmt: skip
    header = [
        "oxidiser / solid methane",
        "O/F st",
        "Isp st [s]",
        "Tc st [K]",
        "O/F best",
        "Isp best [s]",
        "paper [s]",
        "best - paper [s]",
        "cost USD/kg / USD per kN s",
    ]
    out = {"thermo_table2.md": table(header, rows) + command_line(*args)}
    studies = [
        ("liquid methane", ("--fuel", "liquid-methane", "--oxidizer", "lox")),
        ("solid methane, frozen flow", ("--oxidizer", "lox,of2", "--frozen")),
        ("paraffin", ("--fuel", "paraffin", "--oxidizer", "lox,n2o,h2o2-90,of2")),
    ]
    rows = []
    for label, extra in studies:
        for r in json.loads(run("thermo", "compare", *extra, "--json")):
            rows.append([label, r["oxidizer"], f"{r['isp_stoich_s']:.1f}",
                         f"{r['of_best']:.3f}", f"{r['isp_best_s']:.1f}"])  # fmt: skip
    header = ["fuel", "oxidiser", "Isp at O/F st [s]", "O/F best", "Isp best [s]"]
    out["thermo_variants.md"] = table(header, rows) + command_line(
        "thermo", "compare", "--fuel", "FUEL", "--oxidizer", "OXIDIZERS", "[--frozen]", "--json"
    )
    return out


NOZZLE_POINTS = (("solid-methane", "lox", 3.2, 3e6, 10.25),
                 ("solid-methane", "lox", 3.2, 2e6, 12.7),
                 ("ap-htpb-al", None, 0.0, 5e6, 8.0))  # fmt: skip


def nozzle_vs_cea() -> dict[str, str]:
    """The motor kernel's constant-gamma_s nozzle (eta = 1, no divergence) against CEA's
    shifting-equilibrium vacuum Isp at the paper motors' design points (the points of
    tests/test_propulsion_hybrid.py::test_ideal_nozzle_model_against_cea_rocket_point)."""
    from hylaunch.propulsion import hybrid_grid, solid_grid
    from hylaunch.propulsion.design_common import design_isp
    from hylaunch.thermo import rocket_point

    rows = []
    for fuel, ox, of, pc, eps in NOZZLE_POINTS:
        gas = hybrid_grid(fuel, ox) if ox else solid_grid(fuel)
        ref = rocket_point(fuel, ox, of=of if ox else None, pc_Pa=pc, eps=eps).isp_vac_s
        ours = design_isp(gas, of, pc, eps, 1.0, 1.0, 0.0)
        pair = f"{ox}/{fuel}, O/F {of:g}" if ox else fuel
        rows.append([pair, f"{pc / 1e6:g} MPa", f"{eps:g}", f"{ours:.1f}", f"{ref:.1f}",
                     f"{ours / ref - 1:+.1e}"])  # fmt: skip
    header = ["propellant", "pc", "eps", "constant-gamma nozzle [s]", "CEA [s]", "difference"]
    note = ("<small>Produced by tools/docs_numbers.py (nozzle_vs_cea): "
            "`hylaunch.propulsion.design_common.design_isp` against "
            "`hylaunch.thermo.rocket_point(...).isp_vac_s`.</small>\n")  # fmt: skip
    return {"nozzle_vs_cea.md": table(header, rows) + note}


def thermo_table_accuracy() -> dict[str, str]:
    """Largest relative error of the interpolated LOX/solid-methane table against direct
    CEA at every cell centre: on the motor region (O/F 1.8-4.2 step 0.1, 10-150 bar, 16
    pressures, the grid of tests/test_thermo_tables.py) and, on the default grid, in the
    fuel-rich O/F 0.9-1.5 where solid carbon starts to form."""
    import numpy as np

    from hylaunch.thermo import FIELDS, TableGrid, build_table, rocket_point

    def worst(tab, of_nodes, pc_nodes, of_lo, of_hi):
        err = dict.fromkeys(FIELDS, 0.0)
        for i in range(len(of_nodes) - 1):
            of = 0.5 * (of_nodes[i] + of_nodes[i + 1])
            if not of_lo <= of <= of_hi:
                continue
            for j in range(len(pc_nodes) - 1):
                pc = float(np.sqrt(pc_nodes[j] * pc_nodes[j + 1]))
                s = tab.lookup(float(of), pc)
                r = rocket_point("solid-methane", "lox", float(of), pc, eps=tab.eps_ref)
                ref = {"tc_K": r.tc_K, "molar_mass_kg_mol": r.molar_mass_kg_mol,
                       "gamma": r.gamma, "gamma_frozen": r.gamma_frozen, "cp_J_kgK": r.cp_J_kgK,
                       "cstar_m_s": r.cstar_m_s, "isp_vac_ref_s": r.isp_vac_s,
                       "cf_vac_ref": r.cf_vac}  # fmt: skip
                for f in FIELDS:
                    err[f] = max(err[f], abs(getattr(s, f) / ref[f] - 1.0))
        return err

    of_m = np.round(np.arange(1.8, 4.2001, 0.1), 10)
    pc_m = np.geomspace(10e5, 150e5, 16)
    motor = worst(build_table("solid-methane", "lox", TableGrid(of_m, pc_m), eps_ref=40.0),
                  of_m, pc_m, 0.0, 99.0)  # fmt: skip
    dflt = build_table("solid-methane", "lox", eps_ref=40.0)
    rich = worst(dflt, dflt.grid.of, dflt.grid.pc_Pa, 0.9, 1.5)
    rows = [[f"`{f}`", f"{motor[f]:.1e}", f"{rich[f]:.1e}"] for f in FIELDS]
    header = ["field", "O/F 1.8-4.2, 10-150 bar (25 x 16 nodes)",
              "O/F 0.9-1.5, default grid (carbon forming)"]  # fmt: skip
    note = ("<small>Produced by tools/docs_numbers.py (thermo_table_accuracy): "
            "`build_table(...).lookup(of, pc)` against `rocket_point(...)` at every cell "
            "centre.</small>\n")  # fmt: skip
    return {"thermo_table_accuracy.md": table(header, rows) + note}


def barrowman_openrocket() -> dict[str, str]:
    """The Estes Alpha III fixture of OpenRocket's Barrowman test at Mach 0.3: hylaunch's
    values against the expected ones published there (as in tests/test_aero.py)."""
    import sys

    from docs_common import ROOT

    sys.path.insert(0, str(ROOT / "tests"))
    import test_aero as ta

    d = 0.024
    nose = ta.NoseCone("ogive", 0.07, d)
    fins = ta.TrapezoidalFins(3, 0.05, 0.03, 0.05, 0.02, 0.22, d, 0.0032)
    rocket = ta.RocketGeometry(nose, 0.20, (), (fins,))
    rows = [
        ["fin-set CN_alpha [1/rad]", f"{fins.cn_alpha(0.3, d):.7f}", f"{ta.ALPHA_III_CNA_FINS}"],
        ["total CN_alpha [1/rad]", f"{rocket.cn_alpha(0.3):.7f}", f"{ta.ALPHA_III_CNA}"],
        ["nose CP [m]", f"{nose.cp_station_m():.6f}", f"{ta.ALPHA_III_CP_NOSE_M}"],
        ["total CP [m]", f"{rocket.cp_station_m(0.3):.7f}", f"{ta.ALPHA_III_CP_M}"],
    ]
    note = ("<small>Produced by tools/docs_numbers.py (barrowman_openrocket): the fixture of "
            "tests/test_aero.py::test_estes_alpha_iii_against_openrocket.</small>\n")  # fmt: skip
    return {"barrowman_openrocket.md": table(["quantity", "hylaunch", "OpenRocket (published)"],
                                             rows) + note}  # fmt: skip


PAGES_FAST: dict[str, Callable[[], dict[str, str]]] = {
    "stack_table1": stack_table1,
    "motor_files_paper": motor_files_paper,
    "motor_stage1_thrust": motor_stage1_thrust,
    "thermo_methane": thermo_methane,
    "thermo_ambient": thermo_ambient,
    "nozzle_vs_cea": nozzle_vs_cea,
    "barrowman_openrocket": barrowman_openrocket,
}

# ----------------------------------------------------------------------------- slow


def _launcher_rows(s: dict) -> list[list[str]]:
    """The result rows of a launcher flight's summary (``hylaunch fly FILE --json``); a row
    whose keys the summary lacks (a flight that ends early) is left out."""
    ev = {e["name"]: e["time_s"] for e in s.get("events", [])}
    lim = s.get("constraint_limits", {})

    def t(name):
        return f"{ev[name]:.1f} s" if name in ev else "-"

    seq = ("stage1_burnout", "stage2_burnout", "fairing_jettison", "cutoff", "apoapsis",
           "circularised")  # fmt: skip
    rows = [
        ("outcome", lambda: s["outcome"]),
        ("lift-off mass",
         lambda: f"{g(s['liftoff_mass_kg'])} kg (payload {g(s['payload_kg'])} kg)"),
        ("thrust / weight at ignition", lambda: g(s["liftoff_thrust_to_weight"], 3)),
        ("lift-off, tower clear",
         lambda: f"{s['liftoff_time_s']:.1f} s, {g(s['rail_exit_time_s'], 3)} s"),
        ("orbit at insertion (perigee x apogee)",
         lambda: f"{g(s['perigee_km'])} x {g(s['apogee_km'])} km, i = "
         f"{s['inclination_deg']:.2f} deg, e = {s['eccentricity']:.1e}"),
        ("second route (energy, angular momentum)",
         lambda: f"{g(s['route2_perigee_km'])} x {g(s['route2_apogee_km'])} km"),
        ("sequence", lambda: "; ".join(f"{n.replace('_', ' ')} {t(n)}" for n in seq if n in ev)),
        ("lowest near-orbital coast", lambda: f"{g(s['coast_min_altitude_km'])} km (limit "
         f"{g(lim['coast_min_altitude_km'])} km)"),
        ("payload heat flux after jettison, largest",
         lambda: f"{g(s['max_heat_flux_after_jettison_W_m2'])} W/m^2 (limit "
         f"{g(lim['payload_heat_flux_W_m2'])})"),
        ("q alpha, largest", lambda: f"{g(s['max_q_alpha_kPa_deg'])} kPa deg (limit "
         f"{g(lim['q_alpha_kPa_deg'])}, assumed)"),
        ("transfer-orbit perigee at cutoff", lambda: f"{g(s['transfer_perigee_km'])} km"),
        ("inertial budget",
         lambda: f"ideal {s['dv_ideal_m_s']:.0f} - gravity {s['dv_gravity_loss_m_s']:.0f} (coasts "
         f"{s['dv_gravity_loss_coast_m_s']:.0f}) - drag {s['dv_drag_loss_m_s']:.0f} - steering "
         f"{s['dv_steering_loss_m_s']:.0f} - back-pressure {s['dv_pressure_loss_m_s']:.0f} = "
         f"achieved {s['dv_achieved_m_s']:.0f} m/s; Earth rotation "
         f"{s['dv_earth_rotation_gain_m_s']:.0f} m/s; residual {s['dv_residual_m_s']:.2f} m/s"),
        ("Earth-relative budget",
         lambda: f"ideal {s['dv_E_ideal_m_s']:.0f} - gravity {s['dv_E_gravity_loss_m_s']:.0f} "
         f"(coasts {s['dv_E_gravity_loss_coast_m_s']:.0f}) - drag {s['dv_E_drag_loss_m_s']:.0f} - "
         f"steering {s['dv_E_steering_loss_m_s']:.0f} - back-pressure "
         f"{s['dv_E_pressure_loss_m_s']:.0f} = achieved {s['dv_E_achieved_m_s']:.0f} m/s; "
         f"residual {s['dv_E_residual_m_s']:.2f} m/s"),
        ("margin at insertion", lambda: f"{g(s['margin_dv_m_s'])} m/s of delta-v, "
         f"{g(s['margin_propellant_kg'], 3)} kg of propellant left"),
        ("loads", lambda: f"max axial {g(s['max_axial_g'], 3)} g; max q "
         f"{g(s['max_q_Pa'] / 1e3, 3)} kPa; max angle of attack "
         f"{g(s['max_alpha_deg_q_above_1kPa'], 3)} deg (q > 1 kPa)"),
        ("attitude tracking, powered flight",
         lambda: f"{g(s['max_attitude_error_deg'], 2)} deg (control: {s['control']})"),
    ]  # fmt: skip
    out = []
    for label, value in rows:
        try:
            text = value()
        except (KeyError, TypeError, ValueError):  # absent or None in this summary
            continue
        if "None" not in text:
            out.append([label, text])
    return out


def launcher_table1() -> dict[str, str]:
    s, args = fly(f"{EX}/seed_launcher.toml")
    return {"launcher_table1.md": table(["Table 1 as flown", ""], _launcher_rows(s))
            + command_line(*args)}  # fmt: skip


def launcher_400km() -> dict[str, str]:
    s, args = fly(f"{EX}/missions/seed_launcher_400km_scaled_ideal.toml")
    return {"launcher_400km.md": table(["400 km variant", ""], _launcher_rows(s))
            + command_line(*args)}  # fmt: skip


FEED_ARGS = ("motor", "design", "--fuel", "paraffin", "--oxidizer", "n2o", "--thrust", "2 kN",
             "--burn-time", "6 s", "--pc", "30 bar", "--of", "7", "--eps", "5", "--ambient",
             "sea-level")  # fmt: skip


def motor_feeds() -> dict[str, str]:
    """The 2 kN N2O / paraffin motor designed with each feed system."""
    rows = []
    for feed in ("pump", "pressure", "blowdown"):
        d = json.loads(run(*FEED_ARGS, "--feed", feed, "--json"))[0]
        b, p, s = d["budget"], d["performance"], d["summary"]
        pump = (
            f"{b['pump_kg']:.3f} kg ({p['pump_power_W'] / 1e3:.2f} kW)" if b.get("pump_kg") else "-"
        )
        gas = "-"
        if b.get("pressurant_kg"):
            gas = f"{b['pressurant_kg']:.3f} + {b['pressurant_bottle_kg']:.3f} kg"
            if feed == "pressure":
                gas += f" ({p['tank_pressure_Pa'] / 1e6:.2g} MPa tank)"
        rows.append(
            [
                feed,
                pump,
                gas,
                f"{b['tank_kg']:.3f} kg",
                f"{b['inert_kg']:.3f} kg",
                f"{b['total_kg']:.3f} kg",
                f"{s['thrust_avg_N']:.0f} N / {s['burn_time_s']:.2f} s / {s['isp_avg_s']:.1f} s",
            ]
        )
    header = ["feed", "pump", "pressurant + bottle", "tank", "inert", "total",
              "thrust / burn / Isp (sea level)"]  # fmt: skip
    out = {
        "motor_feeds.md": table(header, rows) + command_line(*FEED_ARGS, "--feed", "FEED", "--json")
    }
    big = list(FEED_ARGS)
    big[big.index("2 kN")], big[big.index("6 s")] = "20 kN", "10 s"
    rows = []
    for feed in ("pump", "pressure", "blowdown"):
        d = json.loads(run(*big, "--feed", feed, "--json"))[0]
        b, p, geo = d["budget"], d["performance"], d["geometry"]
        bottle = f"{b['pressurant_bottle_kg']:.1f} kg" if b.get("pressurant_bottle_kg") else "-"
        rows.append(
            [
                feed,
                f"{p.get('tank_pressure_Pa', float('nan')) / 1e6:.2f} MPa",
                f"{geo['tank_wall_m'] * 1e3:.2f} mm",
                f"{b['tank_kg']:.1f} kg",
                bottle,
            ]
        )
    header = ["feed", "tank pressure", "tank wall", "tank", "pressurant bottle"]
    out["motor_feeds_20kN.md"] = table(header, rows) + command_line(
        *big, "--feed", "FEED", "--json"
    )
    return out


PAGES_SLOW: dict[str, Callable[[], dict[str, str]]] = {
    "thermo_table_accuracy": thermo_table_accuracy,
    "thermo_sweep": thermo_sweep,  # about 3 s each: out of the fast test
    "thermo_study": thermo_study,
    "launcher_table1": launcher_table1,
    "launcher_400km": launcher_400km,
    "motor_feeds": motor_feeds,
}
