"""``hylaunch motor``: simulate a motor file, size a motor (the paper's Table 1 motors too)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import typer

from hylaunch.cli.options import (
    BURN_RATE_A_SI,
    Json,
    Plots,
    ambient_option,
    hidden_alias,
    output_file,
    output_folder,
    parse_burn_rate_a,
    parse_burn_rate_at,
    parse_isp,
    parse_temperature,
    pick,
    quantity_option,
    status,
)
from hylaunch.errors import ConfigError, InputError
from hylaunch.units import parse_ambient as _parse_ambient
from hylaunch.units import parse_force, parse_pressure, parse_time

#: valid --isp [s]: at least 1 s; a chemical Isp above 1000 s is not possible (the design
#: inputs' range)
ISP_RANGE_S = (1.0, 1000.0)
#: valid --tank-temperature [K]: the N2O saturation table's range,
#: hylaunch.propulsion.feed.N2O_TABLE_T_K (equal by a test; not imported, so that --help does
#: not load the propulsion package)
N2O_TABLE_T_K = (185.0, 305.0)

app = typer.Typer(help="Motor internal ballistics and preliminary design.", no_args_is_help=True)

SUMMARY_KEYS = (
    "total_impulse_Ns",
    "burn_time_s",
    "isp_avg_s",
    "thrust_avg_N",
    "thrust_max_N",
    "pc_max_Pa",
    "fuel_mass_kg",
    "oxidizer_mass_kg",
    "of_avg",
)


def parse_ambient(text: str | None, key: str = "--ambient") -> float | None:
    """'vacuum' -> 0, 'sea-level' -> 101325 Pa, else a pressure with a unit (Pa default) [Pa];
    None for None."""
    return None if text is None else _parse_ambient(text, key=key)


def _plain(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def summary_json(summary: dict[str, Any]) -> dict[str, Any]:
    """The summary as JSON-ready data: the documented keys first, then the rest."""
    out = {k: summary.get(k) for k in SUMMARY_KEYS}
    out.update({k: v for k, v in summary.items() if k not in out})
    return _plain(out)


def _plots(hist, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hylaunch.report.figures_common import tex_safe

    c, t = hist.columns, hist.time
    name = tex_safe(hist.name)  # shown verbatim, never as mathtext
    files = []
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    ax[0].plot(t, c["pc_Pa"] / 1e6)
    ax[0].set_ylabel("chamber pressure [MPa]")
    ax[1].plot(t, c["thrust_N"] / 1e3, label=f"p_a = {hist.ambient_pressure / 1e3:.4g} kPa")
    ax[1].plot(t, c["thrust_vac_N"] / 1e3, "--", label="vacuum")
    ax[1].set_ylabel("thrust [kN]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend()
    ax[0].set_title("chamber pressure", fontsize=9)
    ax[1].set_title("thrust at the ambient pressure and in vacuum", fontsize=9)
    fig.suptitle(f"{name}: pressure and thrust")
    files.append(out / "pressure_thrust.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    if hist.kind == "hybrid":
        ax[0].plot(t, c["mdot_ox_kg_s"], label="oxidiser")
    ax[0].plot(t, c["mdot_fuel_kg_s"], label="fuel" if hist.kind == "hybrid" else "propellant")
    ax[0].plot(t, c["mdot_nozzle_kg_s"], ":", label="nozzle")
    ax[0].set_ylabel("mass flow [kg/s]")
    ax[0].legend()
    ax[1].plot(t, c["isp_s"], label="Isp (at the ambient pressure)")
    ax[1].set_ylabel("Isp [s]")
    if hist.kind == "hybrid":
        a2 = ax[1].twinx()
        a2.plot(t, c["of"], color="C3", label="O/F")
        a2.set_ylabel("O/F [-]", color="C3")
        a2.legend(fontsize=8, loc="lower right")
    ax[1].legend(fontsize=8, loc="lower left")
    ax[1].set_xlabel("time [s]")
    ax[0].set_title("mass flows", fontsize=9)
    ax[1].set_title("specific impulse" + (" and mixture ratio" if hist.kind == "hybrid" else ""),
                    fontsize=9)  # fmt: skip
    fig.suptitle(f"{name}: mass flows and Isp")
    files.append(out / "flows_isp.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    geo = "port_radius_m" if hist.kind == "hybrid" else "web_burnt_m"
    ax[0].plot(t, c[geo] * 1e3)
    ax[0].set_ylabel(("port radius" if hist.kind == "hybrid" else "web burnt") + " [mm]")
    ax[1].plot(t, c["mass_kg"], label="motor")
    ax[1].plot(t, c["fuel_mass_kg"], label="fuel / grain")
    if hist.kind == "hybrid":
        ax[1].plot(t, c["oxidizer_mass_kg"], label="oxidiser")
    ax[1].set_ylabel("mass [kg]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend()
    ax[0].set_title("port radius" if hist.kind == "hybrid" else "web burnt", fontsize=9)
    ax[1].set_title("masses", fontsize=9)
    fig.suptitle(f"{name}: grain geometry and masses")
    files.append(out / "geometry_mass.png")
    fig.savefig(files[-1], dpi=110)
    plt.close(fig)
    return files


def _print_summary(hist) -> None:
    from rich.console import Console
    from rich.table import Table

    s = hist.summary
    tab = Table(title=f"{hist.name} ({hist.kind}), p_a = {hist.ambient_pressure / 1e3:.4g} kPa")
    tab.add_column("quantity")
    tab.add_column("value", justify="right")
    for k in (
        *SUMMARY_KEYS,
        "isp_vac_avg_s",
        "propellant_mass_kg",
        "fuel_left_kg",
        "oxidizer_left_kg",
        "end_time_s",
        "steps",
    ):
        v = s.get(k)
        tab.add_row(
            k, "-" if v is None else f"{v:.6g}" if isinstance(v, float | np.floating) else str(v)
        )
    con = Console()
    con.print(tab)
    colour = {"warning": "yellow", "info": "cyan"}
    for f in hist.flags:
        con.print(f"[{colour.get(f['severity'], 'red')}]{f['severity']}[/]: {f['message']}")


@app.command("simulate")
def simulate(
    file: Annotated[Path, typer.Argument(metavar="FILE", help="motor file (TOML)")],
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            metavar="DIR",
            help="directory for history.csv, summary.json and the figures (default: none, "
            "print only)",
        ),
    ] = None,
    as_json: Json = False,
    ambient: Annotated[
        str | None,
        ambient_option(
            "the file's, else sea level for a solid (stage 1) and vacuum for a hybrid (upper stage)"
        ),
    ] = None,
    ambient_pressure: Annotated[str | None, hidden_alias("--ambient-pressure")] = None,
    plots: Plots = True,
    eng: Annotated[
        Path | None,
        typer.Option(
            "--eng",
            metavar="FILE",
            help="also write the thrust curve as a RASP .eng file (default: none)",
        ),
    ] = None,
) -> None:
    """Simulate ignition, burn and tail-off of a motor file."""
    from hylaunch.cli import EXIT_NOT_ACHIEVED
    from hylaunch.propulsion.config import load_motor, regression_warnings
    from hylaunch.propulsion.history import burn_outcome

    motor, p_amb, cfg = load_motor(file)  # validates before anything is written
    key, text = pick(ambient, "--ambient", ambient_pressure, "--ambient-pressure")
    pa = parse_ambient(text, key)
    if pa is not None:
        p_amb = pa
    if out is not None:
        output_folder(out)
    if eng is not None:
        output_file(eng, "--eng")
    for w in regression_warnings(cfg):
        typer.echo(f"warning: {w}", err=True)
    hist = motor.simulate(
        p_amb,
        rtol=cfg.simulation.rtol,
        **({"t_max": cfg.simulation.t_max_s} if cfg.simulation.t_max_s else {}),
    )
    data = summary_json(hist.summary)
    data["burn_as_designed"], data["outcome"] = burn_outcome(hist.summary, hist.flags)
    if eng is not None:
        from hylaunch.io.eng import write_history_eng

        write_history_eng(hist, cfg, eng)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        hist.write_csv(out / "history.csv")
        (out / "summary.json").write_text(json.dumps(data, indent=2) + "\n")
        if plots:
            _plots(hist, out)
    if as_json:
        typer.echo(json.dumps(data, indent=2))
    else:
        _print_summary(hist)
    if not data["burn_as_designed"]:
        typer.echo(f"mission not achieved: {data['outcome']}", err=True)
        raise typer.Exit(EXIT_NOT_ACHIEVED)


#: Design-function parameter -> the CLI option that sets it (errors name the option).
_OPTION_OF = {
    "thrust_N": "--thrust",
    "burn_time_s": "--burn-time",
    "pc_Pa": "--pc",
    "of": "--of",
    "expansion_ratio": "--eps",
    "isp_target_s": "--isp",
    "p_amb_Pa": "--ambient",
    "safety_factor": "--safety-factor",
    "material": "--material",
    "fuel": "--fuel",
    "oxidizer": "--oxidizer",
    "burn_rate.a": "--burn-rate-a",
    "burn_rate.n": "--burn-rate-n",
    "feed": "--feed",
    "blowdown_temperature_K": "--tank-temperature",
    "tank_pressure_Pa": "--tank-pressure",
}


def _as_option(exc: ConfigError) -> ConfigError:
    """The same error with the design parameter renamed to its CLI option."""
    key = _OPTION_OF.get(exc.key)
    if key is None:
        return exc
    return ConfigError(key, exc.value, exc.expected, exc.unit)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _burn_rate_law(a_text: str | None, rate_text: str | None, n: float):
    """(the option that set it, the solid's BurnRateLaw) from --burn-rate-a or --burn-rate
    and --burn-rate-n; one of the two is required, not both."""
    from hylaunch.propulsion.regression import BurnRateLaw

    if a_text is not None and rate_text is not None:
        raise InputError("give either --burn-rate-a or --burn-rate, not both")
    if not 0.0 <= n < 1.0:
        raise InputError(f"--burn-rate-n = {n:g}: must lie in [0, 1) for a stable motor")
    if a_text is None and rate_text is None:
        raise InputError(
            "a solid needs its burn-rate law: --burn-rate-a (a of r = a pc^n, e.g. "
            "'1.33 mm/(s*MPa^n)') or --burn-rate (e.g. '7 mm/s at 70 bar')"
        )
    if a_text is not None:
        return "--burn-rate-a", BurnRateLaw(parse_burn_rate_a(a_text, n), n)
    return "--burn-rate", BurnRateLaw(parse_burn_rate_at(rate_text, n), n)


@app.command("design")
def design(
    paper: str | None = typer.Option(
        None,
        "--paper",
        metavar="MOTOR",
        help="design the paper's Table 1 motors and compare them with Table 1: "
        "stage1_solid | stage2_hybrid | stage3_hybrid | all (default: your own motor)",
    ),
    fuel: str | None = typer.Option(
        None, "--fuel", metavar="NAME", help="hybrid fuel (catalog name; default: none)"
    ),
    oxidizer: str | None = typer.Option(
        None, "--oxidizer", metavar="NAME", help="hybrid oxidiser (catalog name; default: none)"
    ),
    propellant: str | None = typer.Option(
        None,
        "--propellant",
        metavar="NAME",
        help="composite solid (solid motor; catalog name; default: none, a hybrid)",
    ),
    thrust: Annotated[
        str | None,
        quantity_option(
            "--thrust",
            "average thrust at the ambient",
            "force",
            "2 kN",
            default="none, required without --paper",
        ),
    ] = None,
    burn_time: Annotated[
        str | None,
        quantity_option(
            "--burn-time", "burn time", "time", "6000 ms", default="none, required without --paper"
        ),
    ] = None,
    pc: Annotated[str, quantity_option("--pc", "chamber pressure", "pressure", "30 bar")] = "3 MPa",
    of: float = typer.Option(3.2, "--of", metavar="RATIO", help="average O/F (hybrid) [-]"),
    eps: float | None = typer.Option(
        None,
        "--eps",
        metavar="RATIO",
        help="expansion ratio A_e/A_t [-], in (1, 500] (default: set by --isp)",
    ),
    isp: str | None = typer.Option(
        None,
        "--isp",
        metavar="ISP",
        help="Isp target at the ambient, chooses the expansion ratio: s (default), m/s "
        f"(effective exhaust velocity, Isp = c / g0), e.g. '250 s'; {ISP_RANGE_S[0]:g} to "
        f"{ISP_RANGE_S[1]:g} s (default: set by --eps)",
    ),
    ambient: Annotated[str, ambient_option(None)] = "vacuum",
    feed: str = typer.Option(
        "pump",
        "--feed",
        metavar="KIND",
        help="hybrid oxidiser feed: pump (turbopump) | pressure (regulated helium bottle) | "
        "blowdown (self-pressurised N2O)",
    ),
    tank_pressure: Annotated[
        str | None,
        quantity_option(
            "--tank-pressure",
            "oxidiser tank pressure, the pump inlet or a regulated pressure-fed tank "
            "(at least 1.2 pc)",
            "pressure",
            "20 bar",
            default="0.5 MPa at a pump inlet, 1.5 pc pressure-fed",
        ),
    ] = None,
    tank_temperature: str = typer.Option(
        "293.15 K",
        "--tank-temperature",
        metavar="TEMPERATURE",
        help="N2O run-tank temperature at ignition (blowdown): K (default), degC, e.g. "
        f"'280 K'; {N2O_TABLE_T_K[0]:g} to {N2O_TABLE_T_K[1]:g} K (the saturation table)",
    ),
    burn_rate_a: str | None = typer.Option(
        None,
        "--burn-rate-a",
        metavar="A",
        help="solid burn-rate coefficient a of r = a pc^n: m/(s*Pa^n) (default, as "
        "openMotor), or any length/(s*pressure^n), e.g. '1.33 mm/(s*MPa^n)', "
        "'0.03 in/(s*psi^n)' (default: none; a solid needs it or --burn-rate)",
    ),
    burn_rate: str | None = typer.Option(
        None,
        "--burn-rate",
        metavar="RATE@PRESSURE",
        help="solid burn rate at a reference pressure, sets a = r / p^n: m/s, cm/s, mm/s or "
        "in/s 'at' (or @) a pressure, e.g. '7 mm/s at 70 bar' (default: none; instead of "
        "--burn-rate-a)",
    ),
    burn_rate_n: float = typer.Option(
        0.35, "--burn-rate-n", metavar="N", help="solid burn-rate exponent n [-], in [0, 1)"
    ),
    material: str = typer.Option(
        "al2219-t87",
        "--material",
        metavar="ALLOY",
        help="tank and case alloy: al2219-t87 | al7075-t6",
    ),
    safety_factor: float = typer.Option(
        1.5, "--safety-factor", metavar="FACTOR", help="on ultimate strength [-], in [1, 10]"
    ),
    name: str = typer.Option(
        "motor", "--name", metavar="NAME", help="motor name (written to the file)"
    ),
    write: Annotated[
        Path | None,
        typer.Option(
            "--write",
            metavar="PATH",
            help="write the motor file (TOML); a directory with --paper all (default: none)",
        ),
    ] = None,
    as_json: Json = False,
) -> None:
    """Size a motor (ports, grain, throat/exit, tanks, mass budget) and verify it by simulation."""
    from hylaunch.propulsion.config import design_to_toml
    from hylaunch.propulsion.design import FEEDS, design_hybrid
    from hylaunch.propulsion.design_inputs import design_report
    from hylaunch.propulsion.paper import (
        PAPER_TABLE1,
        compare_targets,
        design_paper_motor,
        example_file_text,
    )
    from hylaunch.propulsion.solid_design import design_solid

    if write is not None:  # checked before the designs, which take seconds
        if paper == "all":
            output_folder(write, "--write")
        else:
            output_file(write, "--write")
    results = []
    if paper is not None:
        given = [
            o
            for o, v in (
                ("--fuel", fuel),
                ("--oxidizer", oxidizer),
                ("--propellant", propellant),
                ("--thrust", thrust),
                ("--burn-time", burn_time),
                ("--feed", None if feed == "pump" else feed),
                ("--burn-rate-a", burn_rate_a),
                ("--burn-rate", burn_rate),
            )
            if v is not None
        ]
        if given:
            raise InputError(
                f"--paper = {paper!r} designs the paper's motors from Table 1; drop "
                f"{', '.join(given)} (or drop --paper to design your own motor)"
            )
        keys = list(PAPER_TABLE1) if paper == "all" else [paper]
        for k in keys:
            if k not in PAPER_TABLE1:
                raise InputError(f"--paper = {paper!r}: one of {', '.join(PAPER_TABLE1)}, all")
        with status(f"designing and simulating {len(keys)} motor(s) of Table 1", len(keys) > 1):
            for k in keys:
                d = design_paper_motor(k)
                results.append((k, d, compare_targets(d, PAPER_TABLE1[k]), example_file_text(k, d)))
    else:
        if thrust is None or burn_time is None:
            raise InputError("--thrust and --burn-time are required without --paper")
        thrust_N = parse_force(thrust, key="--thrust")
        burn_time_s = parse_time(burn_time, key="--burn-time")
        p_c = parse_pressure(pc, key="--pc")
        pa = parse_ambient(ambient, "--ambient")
        isp_s = None if isp is None else parse_isp(isp, key="--isp", lo=ISP_RANGE_S[0],
                                                    hi=ISP_RANGE_S[1])  # fmt: skip
        tank_T_K = parse_temperature(
            tank_temperature, key="--tank-temperature", lo=N2O_TABLE_T_K[0], hi=N2O_TABLE_T_K[1]
        )
        if eps is None and isp is None:
            raise InputError("give --eps (expansion ratio, in (1, 500]) or --isp (Isp target [s])")
        opts = {
            "expansion_ratio": eps,
            "isp_target_s": isp_s,
            "p_amb_Pa": pa,
            "safety_factor": safety_factor,
            "material": material,
            "name": name,
        }
        try:
            if propellant:
                rate_key, law = _burn_rate_law(burn_rate_a, burn_rate, burn_rate_n)
                try:
                    d = design_solid(propellant, thrust_N, burn_time_s, p_c, law, **opts)
                except ConfigError as exc:
                    if exc.key != "burn_rate.a":
                        raise
                    text = burn_rate_a if rate_key == "--burn-rate-a" else burn_rate
                    bare = rate_key == "--burn-rate-a" and _is_number(text)
                    unit = BURN_RATE_A_SI if bare else ""
                    raise ConfigError(rate_key, text, exc.expected, unit) from None
                text = design_to_toml(d, "designed solid motor")
            else:
                if burn_rate_a is not None or burn_rate is not None:
                    raise InputError(
                        "--burn-rate-a / --burn-rate: a burn-rate law is for a solid "
                        "(--propellant); a hybrid's regression law comes with its fuel"
                    )
                if not fuel or not oxidizer:
                    raise InputError("a hybrid needs --fuel and --oxidizer (a solid: --propellant)")
                if feed not in FEEDS:
                    raise InputError(f"--feed = {feed!r}: one of {', '.join(FEEDS)}")
                if feed == "blowdown" and oxidizer != "n2o":
                    raise InputError(
                        f"--feed blowdown with --oxidizer {oxidizer}: a self-pressurised "
                        "blowdown is modelled for --oxidizer n2o only; use --feed pump or "
                        "--feed pressure"
                    )
                p_tank = (
                    None
                    if tank_pressure is None
                    else parse_pressure(tank_pressure, key="--tank-pressure")
                )
                d = design_hybrid(
                    fuel, oxidizer, thrust_N, burn_time_s, p_c, of, feed=feed,
                    blowdown_temperature_K=tank_T_K, tank_pressure_Pa=p_tank, **opts,
                )  # fmt: skip
                text = design_to_toml(d, f"designed {feed}-fed hybrid motor")
        except ConfigError as exc:
            raise _as_option(exc) from None
        results.append((name, d, design_report(d), text))
    for k, d, _, _ in results:
        for w in d.warnings:
            typer.echo(f"warning: {k}: {w}", err=True)
    if write is not None:
        if len(results) > 1:
            write.mkdir(parents=True, exist_ok=True)
            for k, _, _, text in results:
                (write / f"{k}.toml").write_text(text)
        else:
            write.write_text(results[0][3])
    if as_json:
        typer.echo(
            json.dumps(
                _plain(
                    [
                        {
                            "name": k,
                            "compared_with": "paper Table 1" if paper is not None else "inputs",
                            "geometry": d.geometry,
                            "budget": d.budget,
                            "performance": d.performance,
                            "summary": summary_json(d.history.summary),
                            "feed": d.targets.get("feed"),
                            "regression": None
                            if d.regression is None
                            else {
                                "name": d.regression.name,
                                "measured_fuel": d.regression.fuel,
                                "measured_oxidizer": d.regression.oxidizer,
                                "source": d.regression.source,
                                "a_SI": d.regression.law.a,
                                "n": d.regression.law.n,
                            },
                            "targets": rows,
                            "notes": d.notes,
                            "warnings": d.warnings,
                        }
                        for k, d, rows, _ in results
                    ]
                ),
                indent=2,
            )
        )
        return
    _print_designs(results)


def _print_designs(results) -> None:
    from rich.console import Console
    from rich.table import Table

    con = Console()
    for k, d, rows, _ in results:
        t = Table(title=f"{k}: geometry and mass budget")
        t.add_column("item")
        t.add_column("value", justify="right")
        for name, v in {**d.geometry, **d.budget, **d.performance}.items():
            t.add_row(name, f"{float(v):.5g}")
        con.print(t)
        c = Table(title=f"{k}: targets vs simulated")
        for col in ("quantity", "target", "delivered", "error", "met"):
            c.add_column(col)
        for r in rows:
            met = "-" if r["met"] is None else ("yes" if r["met"] else "NO")
            c.add_row(
                r["quantity"],
                "-" if r["target"] is None else f"{r['target']:.5g}",
                f"{r['delivered']:.5g}",
                "-" if r["error"] is None else f"{100 * r['error']:+.2f} %",
                met,
            )
        con.print(c)
        for r in rows:
            if r["note"] and r["met"] is False:
                con.print(f"[yellow]{r['quantity']}[/]: {r['note']}")
        for n in d.notes:
            con.print(f"note: {n}")
        for f in d.history.flags:
            con.print(f"{f['severity']}: {f['message']}")
