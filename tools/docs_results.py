"""Generators of the measured results quoted in the prose of the navigation, Monte Carlo,
sizing, robustness, thermochemistry and aerodynamics pages: each returns {snippet file
name: Markdown}, written to ``docs/gen/`` by tools/docs_numbers.py with what produced it
underneath. ``RESULTS_FAST`` are checked by the fast docs test; ``RESULTS`` (flights,
campaigns, statistical checks) by ``python tools/docs_numbers.py`` only; ``RESULTS_BENCH``
are timings, written by ``--bench`` and never compared."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Callable

from docs_common import ROOT, table

# ----------------------------------------------------------------------------- robustness

#: the fuzz campaign quoted in docs/robustness.md: inputs, seed, examples damaged
FUZZ = ("-n", "2000", "--seed", "9", "--only", "fast")


def _fuzz_tables(text: str) -> tuple[int, int, list[list[str]], dict[str, dict[str, int]]]:
    """(inputs, seed, breach rows, exit codes per family) from the campaign's printout."""
    head = re.search(r"^(\d+) generated inputs \(seed (\d+)\)", text, flags=re.M)
    if head is None:
        raise RuntimeError(f"fuzz campaign: no summary in its output:\n{text[-2000:]}")
    after = text[head.end() :]
    breaches_part, _, family_part = after.partition("\nfamily")
    rows = []
    for line in breaches_part.splitlines()[2:]:
        m = re.match(r"^(.*\S)\s+(\d+)$", line)
        if m:
            rows.append([m.group(1), m.group(2)])
    families: dict[str, dict[str, int]] = {}
    for line in family_part.split("\n\n", 1)[0].splitlines()[1:]:
        name, _, codes = line.strip().partition(" ")
        families[name] = {
            k.strip(): int(v) for k, v in (c.split(":") for c in codes.split(",") if ":" in c)
        }
    return int(head.group(1)), int(head.group(2)), rows, families


def fuzz_campaign() -> dict[str, str]:
    """The fuzz campaign of the input contract (``tests/fuzz_campaign.py``, the examples
    flown in about a second): the breach table and the exit codes per damage family."""
    r = subprocess.run([sys.executable, "tests/fuzz_campaign.py", *FUZZ], cwd=ROOT,
                       capture_output=True, text=True, check=False)  # fmt: skip
    if r.returncode not in (0, 1):  # 1: some breach, shown in the table
        raise RuntimeError(f"fuzz campaign exited {r.returncode}: {r.stderr[-2000:]}")
    n, seed, rows, families = _fuzz_tables(r.stdout)
    breaches = sum(int(c) for _, c in rows)
    text = (
        f"Outcome of the campaign ({n} inputs, seed {seed}, the examples flown in about a "
        f"second; every row is a breach of the contract, "
        f"{'none found' if breaches == 0 else f'{breaches} found'}):\n\n"
    )
    text += table(["breach of the contract", "count"], rows)
    codes = ["0", "2", "3", "4"]
    codes += sorted({c for f in families.values() for c in f} - set(codes), key=str)
    fam_rows = [
        [name, *(str(f[c]) if c in f else "" for c in codes)]
        for name, f in sorted(families.items())
    ]
    text += "\nExit codes by damage family in that run:\n\n"
    text += table(["family", *(f"exit {c}" for c in codes)], fam_rows)
    text += f"\n<small>Produced by `python tests/fuzz_campaign.py {' '.join(FUZZ)}`.</small>\n"
    return {"fuzz_campaign.md": text}


# ----------------------------------------------------------------------------- thermo


def thermo_checks() -> dict[str, str]:
    """The sea-level Isp drop of the adapter (eps c*/pc) against CEA's own exit state, and
    the vacuum Isp against the exit-plane momentum balance, computed as
    tests/test_thermo_cli_faults.py::test_sea_level_isp_drop_matches_cea_exit_state does,
    beside the bound it asserts."""
    from hylaunch.thermo import rocket_point
    from hylaunch.thermo.cea_adapter import pair_model
    from hylaunch.units import ATM, BAR, G0

    pc, eps, of = 100.0 * ATM, 10.0, 3.2
    vac = rocket_point("solid-methane", "lox", of, pc, eps=eps, pamb_Pa=0.0)
    sl = rocket_point("solid-methane", "lox", of, pc, eps=eps, pamb_Pa=ATM)
    sol = pair_model("solid-methane", "lox").solve(of, pc, supar=[eps])
    rho_e, u_e = float(sol.density[2]), float(sol.Mach[2] * sol.sonic_velocity[2])
    drop_s = ATM / (rho_e * u_e) / G0  # p_a A_e / (mdot g0), A_e / mdot = 1 / (rho_e u_e)
    pe = float(sol.P[2]) * BAR
    balance_s = (u_e + pe / (rho_e * u_e)) / G0
    rows = [
        ["Isp drop vacuum to 1 atm: adapter (eps c*/pc) / exit state (1 / rho_e u_e)",
         f"{vac.isp_s - sl.isp_s:.6f} s / {drop_s:.6f} s",
         f"{abs((vac.isp_s - sl.isp_s) / drop_s - 1):.1e}", "1e-6"],
        ["vacuum Isp: CEA / u_e + p_e / (rho_e u_e)", f"{vac.isp_s:.4f} s / {balance_s:.4f} s",
         f"{abs(vac.isp_s / balance_s - 1):.1e}", "1e-6"],
    ]  # fmt: skip
    text = table(["LOX / solid methane, O/F 3.2, 100 atm, eps 10", "value", "relative "
                  "difference", "test bound"], rows)  # fmt: skip
    text += ("<small>Produced by tools/docs_numbers.py (thermo_checks): the computation of "
             "tests/test_thermo_cli_faults.py::test_sea_level_isp_drop_matches_cea_exit_state"
             ".</small>\n")  # fmt: skip
    return {"thermo_checks.md": text}


#: the fuel-rich pairs whose default table drops leading O/F rows (CEA's nozzle expansion
#: not converged with condensed carbon)
FUEL_RICH = (("htpb", "lox"), ("paraffin", "lox"), ("htpb", "n2o"), ("solid-methane", "lox"))


def thermo_of_range() -> dict[str, str]:
    """Where the default tables of some fuel-rich pairs start (``build_table(...).of_range``):
    the first fully converged O/F row of the default grid."""
    from hylaunch.thermo import stoichiometric_of
    from hylaunch.thermo.tables import build_table

    rows = []
    for fuel, ox in FUEL_RICH:
        tab = build_table(fuel, ox)
        lo, hi = tab.of_range
        st = stoichiometric_of(fuel, ox)
        rows.append([f"{ox} / {fuel}", f"{st / 8:.3g}", f"{lo:.3g}", f"{hi:.3g}"])
    text = table(["pair", "grid start (O/F st / 8)", "table starts at O/F", "table ends at O/F"],
                 rows)  # fmt: skip
    text += ("<small>Produced by tools/docs_numbers.py (thermo_of_range): "
             "`hylaunch.thermo.tables.build_table(fuel, oxidizer).of_range` on the default "
             "grid.</small>\n")  # fmt: skip
    return {"thermo_of_range.md": text}


def thermo_findings() -> dict[str, str]:
    """The paper's Table 2 claims against CEA (``hylaunch thermo compare``): its LOX / solid
    methane Isp (295-310 s) against CEA's best Isp in shifting equilibrium and frozen flow,
    the pair of highest Isp among the paper's oxidisers, and the paper's figures against
    CEA's."""
    import json

    from docs_common import run

    lo, hi = 295.0, 310.0  # the paper's Table 2 range for LOX / solid methane [s]
    args = ("thermo", "compare", "--json")  # the paper's oxidisers, 100 atm to 1 atm
    rows = json.loads(run(*args))
    frozen = json.loads(run(*args, "--frozen"))
    eq = next(r for r in rows if r["oxidizer"] == "lox")
    fr = next(r for r in frozen if r["oxidizer"] == "lox")
    a, b = sorted((fr["isp_best_s"], eq["isp_best_s"]))
    where = ("lies between them" if a <= lo and hi <= b else
             "overlaps that span" if lo <= b and a <= hi else "lies outside that span")  # fmt: skip
    best = max(rows, key=lambda r: r["isp_best_s"])
    paper = [r for r in rows if r["paper_isp_s"] is not None and r["oxidizer"] != "lox"]
    diffs = sorted(r["diff_best_s"] for r in paper)
    text = (
        f"At the best O/F CEA gives {fr['isp_best_s']:.1f} s in frozen flow and "
        f"{eq['isp_best_s']:.1f} s in shifting equilibrium for LOX / solid methane "
        f"(100 atm to 1 atm); the paper's {lo:.0f}-{hi:.0f} s {where}. "
    )
    text += (
        f"Its other figures ({', '.join(r['oxidizer'] for r in paper)}) are "
        f"{diffs[0]:.0f} to {diffs[-1]:.0f} s below CEA's best Isp. "
    )
    if best is eq:
        text += "LOX has the highest Isp of the paper's oxidisers per CEA, as the paper says.\n\n"
    else:
        text += (
            f"Per CEA {best['oxidizer']} / solid methane has the highest Isp of them "
            f"({best['isp_best_s']:.1f} s), so **the paper's claim that LOX gives the "
            "highest Isp does not hold**.\n\n"
        )
    text += "<small>Produced by `hylaunch thermo compare --json` (and with `--frozen`).</small>\n"
    return {"thermo_findings.md": text}


# ----------------------------------------------------------------------------- aero


def aero_checks() -> dict[str, str]:
    """The Barrowman build-up against RocketPy's implementation (the geometry and Mach
    numbers of tests/test_aero.py::test_whole_rocket_against_rocketpy_barrowman) and the
    total-CP difference to OpenRocket's published Estes Alpha III value, each beside the
    bound its test asserts."""
    import sys
    from importlib.metadata import version

    import rocketpy

    sys.path.insert(0, str(ROOT / "tests"))
    import test_aero as ta

    rk = rocketpy.Rocket(radius=ta.D / 2, mass=10.0, inertia=(5.0, 5.0, 0.05),
                         power_off_drag=0.5, power_on_drag=0.5, center_of_mass_without_motor=1.4,
                         coordinate_system_orientation="nose_to_tail")  # fmt: skip
    rk.add_nose(length=0.55, kind="von karman", position=0.0)
    rk.add_trapezoidal_fins(n=4, root_chord=0.12, tip_chord=0.05, span=0.08, position=2.825,
                            sweep_length=0.06)  # fmt: skip
    g = ta._rocket()
    machs = (0.0, 0.3, 0.8)
    d_cna = max(abs(g.cn_alpha(m) / rk.total_lift_coeff_der(m) - 1) for m in machs)
    d_cp = max(abs(g.cp_station_m(m) - rk.cp_position(m)) for m in machs)
    d = 0.024
    fins = ta.TrapezoidalFins(3, 0.05, 0.03, 0.05, 0.02, 0.22, d, 0.0032)
    alpha3 = ta.RocketGeometry(ta.NoseCone("ogive", 0.07, d), 0.20, (), (fins,))
    share = ta.ALPHA_III_CNA_FINS / ta.ALPHA_III_CNA
    # the test's bound: the fins' share of CN_alpha times the fin-CP difference between
    # Barrowman's quarter-MAC formula (0.019375 m aft of the root LE) and OpenRocket's
    # (0.0193484 m), plus 1e-6 m
    tol = share * abs(0.019375 - 0.0193484) + 1e-6
    rows = [
        [f"CN_alpha against RocketPy {version('rocketpy')}, M = 0, 0.3, 0.8 (largest)",
         f"{d_cna:.1e} relative", "1e-9 relative"],
        ["CP station against RocketPy, same Mach numbers (largest)", f"{d_cp:.1e} m", "1e-9 m"],
        ["Estes Alpha III total CP against OpenRocket (M = 0.3)",
         f"{alpha3.cp_station_m(0.3) - ta.ALPHA_III_CP_M:+.2e} m", f"{tol:.2e} m"],
    ]  # fmt: skip
    text = table(["check", "difference", "test bound"], rows)
    text += ("<small>Produced by tools/docs_numbers.py (aero_checks): the cases of "
             "tests/test_aero.py (test_whole_rocket_against_rocketpy_barrowman, "
             "test_estes_alpha_iii_against_openrocket).</small>\n")  # fmt: skip
    return {"aero_checks.md": text}


# ----------------------------------------------------------------------------- registries

RESULTS_FAST: dict[str, Callable[[], dict[str, str]]] = {
    "thermo_checks": thermo_checks,
}

RESULTS: dict[str, Callable[[], dict[str, str]]] = {
    "fuzz_campaign": fuzz_campaign,
    "thermo_of_range": thermo_of_range,
    "thermo_findings": thermo_findings,
    "aero_checks": aero_checks,
}

RESULTS_BENCH: dict[str, Callable[[], dict[str, str]]] = {}
