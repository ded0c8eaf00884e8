"""Propellant trade at vehicle level: the sizing of one mission repeated with every hybrid
stage on each fuel / oxidiser pair; lift-off mass, propellant cost per launch from the
catalog's costs, storability and handling flags, a ranked table and a plot.

Each pair is sized by :func:`hylaunch.studies.sizing.run.size_vehicle` (motors designed for
that pair, complete mass model) with the ascent-loss model calibrated once, on the optimal
ascent of the baseline mission's sized vehicle, and not re-optimised per pair (the losses
depend on the trajectory shape far more than on the propellant); the O/F range of each
hybrid stage is the file's scaled by the pair's stoichiometric O/F over the file's pair.
By default each pair re-optimises the propellant loads and the hybrids' O/F, expansion
ratios and chamber pressures (:data:`TRADE_FREE`) from the baseline's optimum, in at most
:data:`TRADE_ITERATIONS` outer iterations, the burn times held there. Evaluations run
serially, one pair after the other, with a progress line per pair
(the Dask back end of the Monte Carlo is not used: on two shared cores it would not pay).
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

FUELS = ("solid-methane", "paraffin", "htpb")

#: Storage class boundaries [K]: cryogenic below 123.15 K (-150 C, the usual boundary of
#: cryogenics), chilled below 273.15 K, else ambient (as `hylaunch thermo catalog`).
CRYOGENIC_BELOW_K, CHILLED_BELOW_K = 123.15, 273.15

#: Handling flags of the oxidisers (facts from Sutton & Biblarz, *Rocket Propulsion
#: Elements*, 9th ed., ch. 7, liquid propellant properties and hazards; J. D. Clark,
#: *Ignition!*, 1972, for the halogen oxidisers).
HANDLING = {
    "lox": "cryogenic; boil-off and topping; fire hazard with organics; non-toxic",
    "n2o": "self-pressurising; exothermic decomposition hazard; low toxicity",
    "h2o2-90": "decomposes on contamination (material compatibility, venting); corrosive",
    "hno3": "highly corrosive; toxic NO2 fumes",
    "n2o4": "highly toxic; boils at 21 C (pressurised storage)",
    "of2": "extremely toxic and reactive; fluorine handling",
    "clf3": "ignites most materials on contact; extremely toxic; fluorine handling",
    "clo3f": "toxic; strong oxidiser; fluorine handling",
    "solid-methane": "cryogenic grain kept frozen on the pad (LN2 coil)",
    "paraffin": "storable; inert",
    "htpb": "storable; inert",
}


def storage_class(t_K: float) -> str:
    """'cryogenic', 'chilled' or 'ambient' from a storage temperature [K]."""
    if t_K < CRYOGENIC_BELOW_K:
        return "cryogenic"
    return "chilled" if t_K < CHILLED_BELOW_K else "ambient"


@dataclass
class TradeRow:
    """One pair of the trade."""

    fuel: str
    oxidizer: str
    feasible: bool
    liftoff_kg: float = math.nan
    propellant_kg: float = math.nan
    cost_usd: float = math.nan
    cost_estimate: bool = True
    storage: str = ""
    handling: str = ""
    reason: str = ""
    isp_vac_s: tuple = ()
    inert_fraction: tuple = ()
    warnings: list = field(default_factory=list)
    wall_s: float = 0.0


def oxidizers() -> list[str]:
    """Every oxidiser of the propellant catalog, by name."""
    from hylaunch.thermo import get_propellant, propellant_names

    return sorted(n for n in propellant_names() if get_propellant(n).role == "oxidizer")


def propellant_cost(res) -> tuple[float, float, bool]:
    """(loaded propellant [kg], its cost [USD], any cost an estimate) of a sized vehicle:
    fuel and oxidiser loads of each hybrid and the solid's propellant, at the catalog's
    cost_per_kg."""
    from hylaunch.thermo import get_propellant

    kg = usd = 0.0
    est = False
    for s, d in zip(res.mission.stages, res.designs, strict=True):
        b = d.budget
        if s.kind == "solid":
            parts = ((s.propellant, b["propellant_kg"]),)
        else:
            parts = ((s.fuel, b["fuel_kg"]), (s.oxidizer, b["oxidizer_kg"]))
        for name, m in parts:
            p = get_propellant(name)
            kg += m
            usd += m * p.cost_per_kg
            est = est or p.cost_estimate
    return kg, usd, est


#: design variables re-optimised per pair by default (file keys); the others are held at
#: the start (the baseline's optimum)
TRADE_FREE = ("propellant_kg", "of", "expansion_ratio", "pc_bar")
#: outer iterations per pair (the start is the baseline's optimum): the mission's own
#: ``outer_iterations`` (8 by default) is the bound; a pair that needs more is reported
#: with the constraint it misses and the variables held at their bounds
TRADE_ITERATIONS = 12


def trade(mission, pairs, work: Path, losses, log=None, start=None,
          free: tuple[str, ...] = TRADE_FREE) -> list[TradeRow]:  # fmt: skip
    """Size ``mission`` for each (fuel, oxidizer) of ``pairs`` (module docstring) with the
    loss model ``losses``, from the per-stage design values ``start`` (SI; e.g. the
    baseline's optimum; None: the file's starts), re-optimising the variables named in
    ``free`` (file keys; the others held at the start); a pair that fails to size is kept
    with the reason."""
    from hylaunch.errors import InputError, SimulationError
    from hylaunch.studies.sizing.run import size_vehicle
    from hylaunch.thermo import get_propellant

    say = log or (lambda s: None)
    rows = []
    for i, (fu, ox) in enumerate(pairs, start=1):
        t0 = time.perf_counter()
        fp, op = get_propellant(fu), get_propellant(ox)
        storage = f"{ox}: {storage_class(op.storage_temperature_K)}, {fu}: " + storage_class(
            fp.storage_temperature_K
        )
        row = TradeRow(fu, ox, False, storage=storage,
                       handling=f"{HANDLING.get(ox, '')} | {HANDLING.get(fu, '')}")  # fmt: skip
        try:
            m0 = mission if start is None else mission.with_start(start)
            m = m0.holding(free).with_pair(fu, ox)
            sz = m.spec.sizing.model_copy(
                update={"outer_iterations": min(m.spec.sizing.outer_iterations, TRADE_ITERATIONS)}
            )
            m = replace(m, spec=m.spec.model_copy(update={"sizing": sz}))
            res = size_vehicle(m, work / f"{ox}_{fu}", fly=False, losses=losses, prefix="t")
        except (InputError, SimulationError) as exc:
            row.reason = " ".join(str(exc).split())
        else:
            if res.real is not None and res.designs:
                row.liftoff_kg = res.real.liftoff_kg
                row.isp_vac_s = res.real.isp_vac_s
                row.inert_fraction = res.real.inert_fraction
                row.propellant_kg, row.cost_usd, row.cost_estimate = propellant_cost(res)
                row.warnings = sorted({w for d in res.designs for w in d.warnings})
            row.feasible = res.feasible and not res.reason
            if not row.feasible:
                row.reason = res.reason or "no feasible design found"
        row.reason = row.reason.replace(f"{work}/", "")  # the work folder is temporary
        row.wall_s = time.perf_counter() - t0
        rows.append(row)
        say(
            f"[{i}/{len(pairs)}] {ox} / {fu}: "
            + (f"{row.liftoff_kg:.0f} kg, {row.cost_usd:.0f} USD" if row.feasible else
               f"fails: {row.reason}")
            + f" ({row.wall_s:.0f} s)"
        )  # fmt: skip
    return ranked(rows)


def ranked(rows: list[TradeRow]) -> list[TradeRow]:
    """Feasible pairs by lift-off mass, then the failures."""
    return sorted(rows, key=lambda r: (not r.feasible, r.liftoff_kg if r.feasible else 0.0))


COLUMNS = ("rank", "oxidizer", "fuel", "feasible", "liftoff_kg", "propellant_kg", "cost_usd",
           "cost_estimate", "isp_vac_s", "inert_fraction", "storage", "handling", "warnings",
           "reason")  # fmt: skip


def write_csv(rows: list[TradeRow], path: Path) -> Path:
    """The ranked table as CSV."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for k, r in enumerate(rows, start=1):
            w.writerow([
                k if r.feasible else "", r.oxidizer, r.fuel, r.feasible,
                f"{r.liftoff_kg:.1f}", f"{r.propellant_kg:.1f}", f"{r.cost_usd:.0f}",
                r.cost_estimate, " / ".join(f"{v:.1f}" for v in r.isp_vac_s),
                " / ".join(f"{v:.3f}" for v in r.inert_fraction), r.storage, r.handling,
                "; ".join(r.warnings), r.reason,
            ])  # fmt: skip
    return path


def plot(rows: list[TradeRow], path: Path, title: str) -> Path:
    """Lift-off mass (bars) and propellant cost per launch (dots, log scale) per pair."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.feasible]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.45 * len(ok) + 2), 4.5))
    colors = {f: f"C{i}" for i, f in enumerate(FUELS)}
    x = range(len(ok))
    ax.bar(x, [r.liftoff_kg for r in ok], color=[colors.get(r.fuel, "C5") for r in ok])
    ax.set_xticks(list(x), [f"{r.oxidizer}/{r.fuel}" for r in ok], rotation=70, fontsize=7)
    ax.set_ylabel("lift-off mass [kg]")
    b = ax.twinx()
    b.semilogy(list(x), [max(r.cost_usd, 1e-3) for r in ok], "kd", ms=4)
    b.set_ylabel("propellant cost per launch [USD] (diamonds)")
    for f, c in colors.items():
        ax.bar([0], [0], color=c, label=f)
    ax.legend(fontsize=7, loc="upper left")
    failed = [f"{r.oxidizer}/{r.fuel}" for r in rows if not r.feasible]
    ax.set_title(title + (f"\nno feasible design: {', '.join(failed)}" if failed else ""),
                 fontsize=8)  # fmt: skip
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


__all__ = ["FUELS", "HANDLING", "TradeRow", "oxidizers", "plot", "propellant_cost", "ranked",
           "storage_class", "trade", "write_csv"]  # fmt: skip
