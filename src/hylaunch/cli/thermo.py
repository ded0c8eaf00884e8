"""``hylaunch thermo``: propellant performance through NASA CEA.

Thin: parse and validate the arguments, call :mod:`hylaunch.thermo`, print. Every bad input is
an :class:`~hylaunch.errors.InputError` (one line, exit 2), raised before anything is written.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Annotated

import typer

from hylaunch.cli.options import (
    Json,
    OutDir,
    ambient_option,
    hidden_alias,
    output_folder,
    quantity_option,
    status,
)
from hylaunch.errors import InputError, SimulationError
from hylaunch.thermo.catalog import load_user_catalog
from hylaunch.thermo.cea_adapter import check_of, resolve_pair, rocket_point
from hylaunch.thermo.studies import (
    PAPER_FUEL,
    PAPER_OXIDIZERS,
    compare_table2,
    lox_claim_holds,
    of_values,
    oxidizer_sweep,
    resolve_oxidizers,
)
from hylaunch.units import ATM, parse_ambient, parse_pressure

app = typer.Typer(help="Propellant thermochemistry through NASA CEA.", no_args_is_help=True)


@app.callback()
def _group(
    catalog: Annotated[
        Path | None,
        typer.Option(
            "--catalog",
            metavar="FILE",
            help="TOML file of extra propellants (same schema as the catalog; default: none)",
        ),
    ] = None,
) -> None:
    """Propellant thermochemistry through NASA CEA."""
    if catalog is not None:
        load_user_catalog(catalog)


POINT_JSON_KEYS = (
    "tc_K",
    "molar_mass_kg_mol",
    "gamma",
    "cstar_m_s",
    "cf",
    "isp_s",
    "isp_vac_s",
    "pe_Pa",
    "eps",
)
SWEEP_COLUMNS = (
    "pc_Pa",
    "of",
    "tc_K",
    "isp_s",
    "isp_vac_s",
    "cstar_m_s",
    "cf",
    "eps",
    "pe_Pa",
    "pamb_Pa",
    "te_K",
    "mach_exit",
    "molar_mass_kg_mol",
    "gamma",
    "cp_J_kgK",
)

Fuel = Annotated[
    str, typer.Option("--fuel", metavar="NAME", help="fuel name from the catalog (thermo catalog)")
]
Oxidizer = Annotated[
    str, typer.Option("--oxidizer", metavar="NAME", help="oxidiser name from the catalog")
]


def _oxidizers_option(default: str):
    return Annotated[
        list[str] | None,
        typer.Option(
            "--oxidizer",
            metavar="NAME",
            help="oxidiser name(s) from the catalog, repeatable or a comma list "
            f"(default: {default})",
            show_default=False,
        ),
    ]


Frozen = Annotated[
    bool,
    typer.Option(
        "--frozen/--equilibrium",
        help="frozen flow from the chamber on, or shifting equilibrium",
    ),
]
Pc = Annotated[str, quantity_option("--pc", "chamber pressure", "pressure", "30 bar")]
Pe = Annotated[
    str | None,
    quantity_option(
        "--pe", "nozzle exit pressure", "pressure", "0.5 atm", default="1 atm unless --eps"
    ),
]
Eps = Annotated[
    float | None,
    typer.Option(
        "--eps",
        metavar="RATIO",
        help="nozzle area ratio Ae/At [-] instead of --pe (default: set by --pe)",
    ),
]
Ambient = Annotated[
    str | None, ambient_option("the exit pressure, an adapted nozzle; Isp and Cf at it")
]
# The earlier spelling of --ambient on `point`, kept working but out of the help.
PambAlias = Annotated[str | None, hidden_alias("--pamb")]
Of = Annotated[float | None, typer.Option("--of", metavar="RATIO", help="O/F mass ratio [-]")]


def _oxidizer_or_none(oxidizer: str) -> str | None:
    return None if oxidizer.lower() in ("none", "-", "") else oxidizer


def _exit(pe: str | None, eps: float | None) -> tuple[float | None, float | None]:
    if pe is not None and eps is not None:
        raise InputError("give either --pe or --eps, not both")
    if eps is not None:
        if not (math.isfinite(eps) and eps > 1.0):
            raise InputError(f"--eps = {eps!r}: area ratio must be > 1")
        return None, eps
    return parse_pressure(pe if pe is not None else "1 atm", key="--pe"), None


def _ambient(ambient: str | None, alias: str | None, pcs_Pa: list[float]) -> float | None:
    """Ambient pressure [Pa] from --ambient or its alias, below every chamber pressure [Pa];
    None (ambient = exit pressure) when neither is given."""
    if ambient is not None and alias is not None:
        raise InputError("give either --ambient or --pamb (its earlier spelling), not both")
    key, text = ("--pamb", alias) if alias is not None else ("--ambient", ambient)
    if text is None:
        return None
    pa = parse_ambient(text, key=key)
    pc_min = min(pcs_Pa)
    if pa >= pc_min:
        raise InputError(
            f"{key} = {text!r} ({pa:.6g} Pa): must be below the chamber pressure "
            f"--pc = {pc_min:.6g} Pa"
        )
    return pa


def _separation_note(pa: float | None, pe_Pa: float) -> str | None:
    """A note when the nozzle would separate: p_e below about 0.4 p_a (Summerfield criterion,
    Sutton & Biblarz, Rocket Propulsion Elements, ch. 3); the Isp assumes a full-flowing nozzle.

    Parameters: ambient pressure ``pa`` [Pa] (None: ambient = exit), exit pressure [Pa].
    """
    if pa is None or pa <= 0.0 or pe_Pa >= 0.4 * pa:
        return None
    return (
        f"note: exit pressure {pe_Pa / 1e3:.4g} kPa < 0.4 x ambient {pa / 1e3:.4g} kPa: a real "
        "nozzle would separate (Summerfield criterion); Isp here assumes full flow"
    )


@app.command()
def point(
    fuel: Fuel = "solid-methane",
    oxidizer: Oxidizer = "lox",
    of: Of = 3.2,
    pc: Pc = "100 atm",
    pe: Pe = None,
    eps: Eps = None,
    ambient: Ambient = None,
    pamb: PambAlias = None,
    frozen: Frozen = False,
    as_json: Json = False,
) -> None:
    """One operating point (use --oxidizer none for a solid propellant)."""
    ox = _oxidizer_or_none(oxidizer)
    resolve_pair(fuel, ox)
    of_v = check_of(None if ox is None else of, ox, key="--of")
    pc_v = parse_pressure(pc, key="--pc")
    pe_v, eps_v = _exit(pe, eps)
    pamb_v = _ambient(ambient, pamb, [pc_v])
    r = rocket_point(fuel, ox, of_v, pc_v, pe_Pa=pe_v, eps=eps_v, pamb_Pa=pamb_v, frozen=frozen)
    if as_json:
        print(json.dumps(_finite({k: getattr(r, k) for k in POINT_JSON_KEYS}), indent=2))
        return
    _print_point(r)
    note = _separation_note(pamb_v, r.pe_Pa)
    if note:
        _console().print(note)


def _finite(obj):
    """JSON-ready copy: a non-finite float becomes None (JSON has no NaN or Infinity)."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _console():
    import sys

    from rich.console import Console

    return Console(width=None if sys.stdout.isatty() else 132)


def _print_point(r) -> None:
    from rich.table import Table

    flow = "frozen" if r.frozen else "shifting equilibrium"
    pair = r.fuel if r.oxidizer is None else f"{r.oxidizer}/{r.fuel}, O/F {r.of:g}"
    t = Table(title=f"{pair}, pc {r.pc_Pa / ATM:.4g} atm, {flow} (NASA CEA)")
    t.add_column("quantity")
    t.add_column("value", justify="right")
    t.add_column("unit")
    rows = [
        ("chamber temperature Tc", f"{r.tc_K:.1f}", "K"),
        ("chamber molar mass", f"{r.molar_mass_kg_mol * 1e3:.4f}", "g/mol"),
        ("gamma (chamber, flow model)", f"{r.gamma:.5f}", "-"),
        ("gamma frozen cp/cv (chamber)", f"{r.gamma_frozen:.5f}", "-"),
        ("cp (chamber, flow model)", f"{r.cp_J_kgK:.1f}", "J/(kg K)"),
        ("c*", f"{r.cstar_m_s:.2f}", "m/s"),
        ("Cf at ambient", f"{r.cf:.5f}", "-"),
        ("Isp at ambient", f"{r.isp_s:.2f}", "s"),
        ("Cf vacuum", f"{r.cf_vac:.5f}", "-"),
        ("Isp vacuum", f"{r.isp_vac_s:.2f}", "s"),
        ("area ratio Ae/At", f"{r.eps:.4f}", "-"),
        ("exit pressure", f"{r.pe_Pa:.6g}", "Pa"),
        ("exit temperature", f"{r.te_K:.1f}", "K"),
        ("exit Mach number", f"{r.mach_exit:.4f}", "-"),
        ("ambient pressure", f"{r.pamb_Pa:.6g}", "Pa"),
    ]
    for row in rows:
        t.add_row(*row)
    _console().print(t)


@app.command()
def sweep(
    fuel: Fuel = "solid-methane",
    oxidizer: _oxidizers_option("lox") = None,
    pc: Annotated[
        list[str] | None,
        quantity_option(
            "--pc",
            "chamber pressure, repeatable",
            "pressure",
            "30 bar",
            default="100 atm",
            show_default=False,
        ),
    ] = None,
    of_min: Annotated[
        float, typer.Option("--of-min", metavar="RATIO", help="first O/F of the sweep [-]")
    ] = 1.0,
    of_max: Annotated[
        float, typer.Option("--of-max", metavar="RATIO", help="last O/F of the sweep [-]")
    ] = 6.0,
    of_step: Annotated[
        float, typer.Option("--of-step", metavar="RATIO", help="O/F step [-]")
    ] = 0.1,
    pe: Pe = None,
    eps: Eps = None,
    ambient: Ambient = None,
    frozen: Frozen = False,
    out: OutDir = Path("out/thermo-sweep"),
) -> None:
    """O/F sweep of a fuel with one or more oxidisers and chamber pressures: CSV and figures.

    Figures: Isp vs O/F and c*, Tc vs O/F, one curve per oxidiser and chamber pressure.
    """
    oxidizers = resolve_oxidizers(oxidizer or ["lox"], key="--oxidizer")
    for ox in oxidizers:
        resolve_pair(fuel, ox)
    pcs = [parse_pressure(p, key="--pc") for p in (pc or ["100 atm"])]
    ofs = of_values(of_min, of_max, of_step)
    pe_v, eps_v = _exit(pe, eps)
    pamb_v = _ambient(ambient, None, pcs)
    output_folder(out)
    n_points = len(oxidizers) * len(pcs) * len(ofs)
    with status(f"computing {n_points} operating points with NASA CEA", n_points > 40):
        curves = oxidizer_sweep(
            fuel, oxidizers, ofs, pcs, pe_Pa=pe_v, eps=eps_v, pamb_Pa=pamb_v, frozen=frozen
        )
    if not any(c.points for c in curves):
        raise SimulationError(
            f"CEA converged at no point of the sweep of {', '.join(oxidizers)} with {fuel}"
        )
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "sweep.csv"
    with csv_path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(("oxidizer", *SWEEP_COLUMNS))
        for c in curves:
            for p in c.points:
                w.writerow([c.oxidizer, *(f"{getattr(p, k):.10g}" for k in SWEEP_COLUMNS)])
    from hylaunch.thermo.plots import pressure_label, sweep_figures

    flow = "frozen" if frozen else "shifting equilibrium"
    exit_txt = f"eps {eps_v:g}" if eps_v is not None else f"pe {pressure_label(pe_v)}"
    amb_txt = _ambient_text(pamb_v)
    title = f"{fuel} with {', '.join(oxidizers)}; {exit_txt}, {amb_txt}, {flow} (NASA CEA)"
    figs = sweep_figures(curves, out, title)
    isp_txt = "Isp" if pamb_v is None else f"Isp at {amb_txt}"
    for c in curves:
        head = f"{c.pair}, pc {pressure_label(c.pc_Pa)}"
        if c.failed_of:
            print(
                f"{head}: CEA did not converge at {len(c.failed_of)} O/F value(s) "
                f"({_of_list(c.failed_of)}); left out"
            )
        if not c.points:
            continue
        best = max(c.points, key=lambda p: p.isp_s)
        edge = best.of in (c.points[0].of, c.points[-1].of)
        print(
            f"{head}: best {isp_txt} on the sweep {best.isp_s:.2f} s at O/F {best.of:.3g} "
            f"(Tc {best.tc_K:.0f} K, c* {best.cstar_m_s:.0f} m/s)"
            + ("; at the end of the sweep, the peak may lie outside it" if edge else "")
        )
        note = _separation_note(pamb_v, min(p.pe_Pa for p in c.points))
        if note:
            print(f"{head}: {note}")
    print(f"wrote {csv_path}, " + ", ".join(str(f) for f in figs))


def _ambient_text(pamb_Pa: float | None) -> str:
    if pamb_Pa is None:
        return "ambient = exit pressure"
    if pamb_Pa == 0.0:
        return "vacuum"
    from hylaunch.thermo.plots import pressure_label

    return f"ambient {pressure_label(pamb_Pa)}"


def _of_list(ofs: tuple[float, ...]) -> str:
    shown = ", ".join(f"{v:.4g}" for v in ofs[:6])
    return shown + (f", ... {ofs[-1]:.4g}" if len(ofs) > 6 else "")


@app.command()
def compare(
    fuel: Annotated[
        str,
        typer.Option(
            "--fuel",
            metavar="NAME",
            help="fuel name from the catalog (the paper's Table 2 is for solid-methane)",
        ),
    ] = PAPER_FUEL,
    oxidizer: _oxidizers_option("the paper's " + ", ".join(PAPER_OXIDIZERS)) = None,
    pc: Pc = "100 atm",
    pe: Annotated[
        str,
        quantity_option(
            "--pe", "nozzle exit pressure (Isp at ambient = exit pressure)", "pressure", "1 atm"
        ),
    ] = "1 atm",
    frozen: Frozen = False,
    as_json: Json = False,
) -> None:
    """Isp and cost of a fuel with several oxidisers per CEA (the paper's Table 2 recomputed).

    The paper's figures are shown beside CEA's only for its case: solid methane, 100 atm ->
    1 atm.
    """
    oxidizers = resolve_oxidizers(oxidizer or PAPER_OXIDIZERS, key="--oxidizer")
    for ox in oxidizers:
        resolve_pair(fuel, ox)
    pc_v = parse_pressure(pc, key="--pc")
    pe_v = parse_pressure(pe, key="--pe")
    with status(f"searching the best O/F of {len(oxidizers)} pair(s) with NASA CEA"):
        rows = compare_table2(fuel, pc_v, pe_v, frozen, oxidizers=oxidizers)
    if as_json:
        print(json.dumps(_finite(rows), indent=2, allow_nan=False))
        return
    _print_compare(rows, fuel, pc_v, pe_v, frozen)


def _print_compare(rows, fuel, pc_v, pe_v, frozen) -> None:
    from rich.markup import escape
    from rich.table import Table

    from hylaunch.thermo.plots import pressure_label

    flow = "frozen" if frozen else "shifting equilibrium"
    paper_case = any(r["paper_isp_s"] is not None for r in rows)
    head = "Paper Table 2 vs NASA CEA" if paper_case else "NASA CEA"
    t = Table(
        title=(
            f"{head}: {fuel} with {len(rows)} oxidiser(s), {pressure_label(pc_v)} -> "
            f"{pressure_label(pe_v)}, {flow}"
        )
    )
    cols = ["pair", "O/F st", "Isp st [s]", "Tc st [K]", "O/F best", "Isp best [s]"]
    if paper_case:
        cols += ["paper Isp [s]", "st - paper [s]", "best - paper [s]"]
    cols += ["USD/kg*", "USD/(kN s)*"]
    for col in cols:
        # escape: "[s]" would otherwise be read as rich markup (strike-through), not a unit
        t.add_column(escape(col), justify="right", no_wrap=col in ("pair", "paper Isp [s]"))
    for r in rows:
        cells = [
            f"{r['oxidizer']}/{fuel}",
            f"{r['of_stoich']:.3f}",
            f"{r['isp_stoich_s']:.1f}",
            f"{r['tc_stoich_K']:.0f}",
            f"{r['of_best']:.3f}",
            f"{r['isp_best_s']:.1f}",
        ]
        if paper_case:
            if r["paper_isp_s"] is None:
                cells += ["-", "-", "-"]
            else:
                lo, hi = r["paper_isp_range_s"]
                paper = f"{r['paper_isp_s']:.1f}" + (f" ({lo:g}-{hi:g})" if hi > lo else "")
                cells += [paper, f"{r['diff_stoich_s']:+.1f}", f"{r['diff_best_s']:+.1f}"]
        cells += [f"{r['cost_per_kg']:.3g}", f"{r['cost_per_kNs']:.3g}"]
        t.add_row(*cells)
    con = _console()
    con.print(t)
    if any(r["cost_estimate"] for r in rows):
        con.print("* costs are order-of-magnitude estimates from the catalog (cost_estimate).")
    if paper_case and {"clf3", "clo3f"} & {r["oxidizer"] for r in rows if r["paper_isp_s"]}:
        con.print(
            "The paper's 'oxychlorine trifluoride' is not a CEA species; it is shown as ClF3 "
            "(clf3) and as ClO3F (clo3f)."
        )
    best = max(rows, key=lambda r: r["isp_best_s"])
    claim = lox_claim_holds(rows)
    if claim is None:
        con.print(
            f"Per CEA, {best['oxidizer']}/{fuel} has the highest Isp of these pairs: "
            f"{best['isp_best_s']:.1f} s at O/F {best['of_best']:.3g}."
        )
        return
    lox = next(r for r in rows if r["oxidizer"] == "lox")
    in_paper = [r for r in rows if r["paper_isp_s"] is not None]
    best_paper = max(in_paper, key=lambda r: r["isp_best_s"])
    if claim:
        con.print(
            f"CEA agrees with the paper: lox/{fuel} has the highest Isp of the paper's pairs "
            f"({lox['isp_best_s']:.1f} s)."
        )
    else:
        con.print(
            f"The paper's claim that lox/{fuel} has the highest Isp does NOT hold per CEA: "
            f"{best_paper['oxidizer']}/{fuel} reaches {best_paper['isp_best_s']:.1f} s "
            f"(lox/{fuel} {lox['isp_best_s']:.1f} s)."
        )
    if best is not best_paper:
        con.print(
            f"Of all the pairs shown, {best['oxidizer']}/{fuel} has the highest Isp per CEA: "
            f"{best['isp_best_s']:.1f} s at O/F {best['of_best']:.3g}."
        )


#: Storage class of a catalog entry from the temperature at which it enters CEA: cryogenic
#: below 123.15 K (-150 C, the usual boundary of cryogenics), chilled below 273.15 K, else
#: ambient.
CRYOGENIC_BELOW_K = 123.15
CHILLED_BELOW_K = 273.15


def storage_class(storage_temperature_K: float) -> str:
    """'cryogenic', 'chilled' or 'ambient' from the storage temperature [K]."""
    if storage_temperature_K < CRYOGENIC_BELOW_K:
        return "cryogenic"
    return "chilled" if storage_temperature_K < CHILLED_BELOW_K else "ambient"


def _formula_text(formula) -> str:
    return "".join(f"{el.capitalize()}{'' if k == 1 else f'{k:g}'}" for el, k in formula)


def catalog_rows() -> list[dict]:
    """The propellant catalog (built-in and user entries) as JSON-ready rows, SI units."""
    import tomllib
    from importlib import resources

    from hylaunch.io.config import read_toml
    from hylaunch.thermo import catalog as cat
    from hylaunch.thermo.catalog import get_propellant, propellant_names

    raw_path = resources.files("hylaunch").joinpath("data", "propellants.toml")
    raw = tomllib.loads(raw_path.read_text(encoding="utf-8"))["propellants"]
    for source in sorted(getattr(cat, "_user_sources", ())):  # user files: their own sources
        raw.update(read_toml(source).get("propellants", {}))
    rows = []
    for name in propellant_names():
        p = get_propellant(name)
        spec = raw.get(name, {})
        comps = []
        for i, c in enumerate(p.components):
            cspec = spec.get("components", [{}] * len(p.components))[i]
            if not c.custom:
                source = f"NASA CEA thermo.lib species {c.cea_name}"
            elif "enthalpy_source" in cspec:
                source = cspec["enthalpy_source"]
            elif "enthalpy_base_species" in cspec:
                source = f"CEA species {cspec['enthalpy_base_species']} plus offsets: " + "; ".join(
                    cspec.get("enthalpy_offsets_source", [])
                )
            else:
                source = "user catalog" if not spec else "catalog"
            comps.append(
                {
                    "name": c.cea_name,
                    "cea_species": not c.custom,
                    "formula": _formula_text(c.formula),
                    "mass_fraction": c.mass_fraction,
                    "enthalpy_J_mol": c.enthalpy_J_mol,
                    "enthalpy_source": source,
                }
            )
        law = p.regression
        rows.append(
            {
                "name": name,
                "role": p.role,
                "phase": p.phase,
                "description": p.description,
                "storage_temperature_K": p.storage_temperature_K,
                "storage": storage_class(p.storage_temperature_K),
                "cryogenic": p.storage_temperature_K < CRYOGENIC_BELOW_K,
                "density_kg_m3": p.density_kg_m3,
                "density_source": spec.get("density_source", "user catalog"),
                "cost_per_kg": p.cost_per_kg,
                "cost_estimate": p.cost_estimate,
                "cost_source": spec.get("cost_source", "user catalog"),
                "regression": None
                if law is None
                else {"a_SI": law.a, "n": law.n, "oxidizer": law.oxidizer, "source": law.source},
                "components": comps,
            }
        )
    return rows


@app.command()
def catalog(as_json: Json = False) -> None:
    """List the propellant catalog: name, role, formula and enthalpy source, density, cost,
    storage (cryogenic below 123 K) and the regression law of a hybrid fuel."""
    rows = catalog_rows()
    if as_json:
        print(json.dumps(_finite(rows), indent=2))
        return
    from rich.markup import escape
    from rich.table import Table

    t = Table(title=f"propellant catalog ({len(rows)} entries); sources in --json")
    for col in ("name", "role", "formula (mass fraction)", "enthalpy", "density [kg/m3]",
                "USD/kg", "storage", "regression law"):  # fmt: skip
        t.add_column(escape(col))
    for r in rows:
        comps = r["components"]
        formula = " + ".join(
            c["formula"] + ("" if len(comps) == 1 else f" ({c['mass_fraction']:.3g})")
            for c in comps
        )
        enth = ", ".join(
            "CEA" if c["cea_species"] else f"custom {c['enthalpy_J_mol'] / 1e3:.1f} kJ/mol"
            for c in comps
        )
        cost = f"{r['cost_per_kg']:.3g}" + ("*" if r["cost_estimate"] else "")
        storage = f"{r['storage']} ({r['storage_temperature_K']:.0f} K, {r['phase']})"
        law = r["regression"]
        law_txt = "-" if law is None else f"n = {law['n']:g}, with {law['oxidizer']}"
        t.add_row(r["name"], r["role"], formula, enth, f"{r['density_kg_m3']:.4g}", cost,
                  storage, law_txt)  # fmt: skip
    con = _console()
    con.print(t)
    con.print("* cost is an order-of-magnitude estimate (cost_estimate in the catalog).")
