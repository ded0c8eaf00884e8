"""Tests of the thermo commands' choice of propellants, ambient pressure and figures.

Kinds: output contract (which columns and sentences ``compare`` prints for the paper's case
and for other fuels; JSON stays valid), error path (unknown oxidiser, bad ambient: exit 2, one
line), invariant (Isp at an ambient pressure against the vacuum Isp and CEA's own exit state),
and regression against direct calls of the CEA adapter.
"""

from __future__ import annotations

import csv
import json
import re

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.thermo import rocket_point, stoichiometric_of
from hylaunch.thermo.cea_adapter import pair_model
from hylaunch.thermo.studies import best_of
from hylaunch.units import ATM, BAR, G0

PC = 100.0 * ATM
# The CLI and a direct adapter call run the same CEA solver on the same inputs; the values only
# pass through text (CSV with 10 significant digits), so 1e-9 relative is the round trip.
TOL_TEXT = 1.0e-9


def _run(capsys, *args):
    code = main(["thermo", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


# ----------------------------------------------------------------------------- compare


def test_compare_other_fuel_shows_cea_only(capsys):
    """Output contract: the paper's Table 2 is for solid methane; for paraffin no paper column,
    no LOX-claim sentence and no sentence naming methane; every pair is named oxidiser/fuel."""
    code, out, err = _run(capsys, "compare", "--fuel", "paraffin")
    assert code == 0, err
    assert "methane" not in out.lower()
    assert "paper" not in out.lower()
    assert "of2/paraffin" in out
    code, out, _ = _run(capsys, "compare", "--fuel", "paraffin", "--json")
    rows = json.loads(out)
    assert {r["fuel"] for r in rows} == {"paraffin"}
    assert all(r["paper_isp_s"] is None and r["diff_best_s"] is None for r in rows)


def test_compare_liquid_methane_is_not_the_paper_case(capsys):
    """Output contract: liquid methane is not the paper's fuel either: no paper column."""
    code, out, _ = _run(capsys, "compare", "--fuel", "liquid-methane")
    assert code == 0
    assert "paper" not in out.lower() and "of2/liquid-methane" in out


def test_compare_paper_case_names_the_pair(capsys):
    """Output contract: the paper's case keeps its column and names the pair it found best."""
    code, out, _ = _run(capsys, "compare")
    assert code == 0
    assert "paper Isp" in out
    assert "of2/solid-methane reaches" in out and "lox/solid-methane" in out


def test_compare_takes_catalog_oxidizers(capsys):
    """Regression against the adapter: N2O and 90 % H2O2 rows equal direct CEA calls; the
    paper has no figure for them, so their paper fields are null; repeat and comma forms."""
    code, out, err = _run(
        capsys, "compare", "--oxidizer", "n2o", "--oxidizer", "h2o2-90,lox", "--json"
    )
    assert code == 0, err
    rows = json.loads(out)
    assert [r["oxidizer"] for r in rows] == ["n2o", "h2o2-90", "lox"]
    for r in rows:
        st = stoichiometric_of("solid-methane", r["oxidizer"])
        p_st = rocket_point("solid-methane", r["oxidizer"], st, PC, pe_Pa=ATM)
        p_best = best_of("solid-methane", r["oxidizer"], PC, pe_Pa=ATM)
        assert r["of_stoich"] == pytest.approx(st, rel=1e-12)
        assert r["isp_stoich_s"] == pytest.approx(p_st.isp_s, rel=1e-12)
        assert r["isp_best_s"] == pytest.approx(p_best.isp_s, rel=1e-12)
        assert r["isp_best_s"] >= r["isp_stoich_s"] - 1e-6
    by = {r["oxidizer"]: r for r in rows}
    assert by["n2o"]["paper_isp_s"] is None and by["h2o2-90"]["paper_isp_s"] is None
    assert by["lox"]["paper_isp_s"] == 302.5
    # Physical ordering: N2O and peroxide carry inert N2 / water, so they stay below LOX.
    assert by["n2o"]["isp_best_s"] < by["lox"]["isp_best_s"]
    assert by["h2o2-90"]["isp_best_s"] < by["lox"]["isp_best_s"]
    code, out, _ = _run(capsys, "compare", "--oxidizer", "n2o,h2o2-90")
    assert code == 0 and "n2o/solid-methane" in out
    assert "does NOT hold" not in out and "agrees with the paper" not in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["compare", "--oxidizer", "n2oo"], "did you mean n2o"),
        (["compare", "--oxidizer", "lox,h2o2"], "did you mean h2o2-90"),
        (["compare", "--oxidizer", "paraffin"], "'paraffin' is a fuel"),
        (["compare", "--oxidizer", ","], "--oxidizer"),
        (["sweep", "--oxidizer", "lox", "--oxidizer", "n2o0"], "did you mean n2o"),
        (["sweep", "--ambient", "3 parsec"], "--ambient = '3 parsec': unknown pressure unit"),
        (["sweep", "--ambient", "200 atm"], "below the chamber pressure"),
        (["point", "--ambient", "-1 bar"], "--ambient = '-1 bar': a pressure must be > 0"),
        (["point", "--ambient", "1 bar", "--pamb", "1 bar"], "not both"),
    ],
)
def test_bad_choice_exits_2_with_one_line(capsys, tmp_path, args, message):
    """Error path: exit 2, one line naming the option and the closest names, nothing written."""
    out_dir = tmp_path / "sw"
    extra = ["--out", str(out_dir)] if args[0] == "sweep" else []
    code, out, err = _run(capsys, *args, *extra)
    assert code == 2
    assert len(stderr_lines(err)) == 1 and message in err, err
    assert out == ""
    assert not out_dir.exists()


# ----------------------------------------------------------------------------- ambient


def test_sea_level_isp_drop_matches_cea_exit_state():
    """Invariant (momentum balance at the exit plane): Isp_vac - Isp(p_a) = p_a A_e/(mdot g0)
    with A_e/mdot = 1/(rho_e u_e) from CEA's own exit density and velocity (Mach x sonic
    speed), independent of the adapter's eps c*/pc. The two routes differ only by CEA's
    convergence of the exit state (area ratio met to 1e-10) and its single-precision copy of pc
    (3e-8 relative); 1e-6 of the 19 s drop is 20 microseconds of Isp (seen: 1.3e-7)."""
    eps = 10.0
    vac = rocket_point("solid-methane", "lox", 3.2, PC, eps=eps, pamb_Pa=0.0)
    sl = rocket_point("solid-methane", "lox", 3.2, PC, eps=eps, pamb_Pa=ATM)
    sol = pair_model("solid-methane", "lox").solve(3.2, PC, supar=[eps])
    rho_e, u_e = float(sol.density[2]), float(sol.Mach[2] * sol.sonic_velocity[2])
    drop_s = ATM / (rho_e * u_e) / G0
    assert sl.isp_s < vac.isp_s
    assert vac.isp_s - sl.isp_s == pytest.approx(drop_s, rel=1e-6)
    # Same balance closes the vacuum Isp itself: u_e + p_e/(rho_e u_e) (seen: 1.3e-8).
    pe = float(sol.P[2]) * BAR
    assert vac.isp_s == pytest.approx((u_e + pe / (rho_e * u_e)) / G0, rel=1e-6)


def test_point_ambient_words_and_alias(capsys):
    """Regression against the adapter: --ambient vacuum / sea-level / a pressure; the old
    --pamb spelling still works (hidden)."""
    base = ["point", "--eps", "10", "--json"]
    got = {}
    for word in ("vacuum", "sea-level", "0.5 bar"):
        code, out, err = _run(capsys, *base, "--ambient", word)
        assert code == 0, err
        got[word] = json.loads(out)
    for word, pa in (("vacuum", 0.0), ("sea-level", ATM), ("0.5 bar", 0.5 * BAR)):
        ref = rocket_point("solid-methane", "lox", 3.2, PC, eps=10.0, pamb_Pa=pa)
        assert got[word]["isp_s"] == pytest.approx(ref.isp_s, rel=1e-12)
    assert got["vacuum"]["isp_s"] == pytest.approx(got["vacuum"]["isp_vac_s"], rel=1e-12)
    assert got["sea-level"]["isp_s"] < got["0.5 bar"]["isp_s"] < got["vacuum"]["isp_s"]
    code, out, _ = _run(capsys, *base, "--pamb", "sea-level")
    assert code == 0 and json.loads(out) == got["sea-level"]


def test_sweep_overlays_oxidizers_at_sea_level(capsys, tmp_path):
    """Regression against the adapter: two oxidisers at a finite expansion and sea-level
    ambient; every CSV row equals the direct CEA point, and Isp is below the vacuum Isp by
    p_a eps c*/pc."""
    out_dir = tmp_path / "sw"
    args = ["--oxidizer", "lox", "--oxidizer", "n2o", "--eps", "10", "--ambient", "sea-level"]
    rng = ["--of-min", "3", "--of-max", "7", "--of-step", "2"]
    code, out, err = _run(capsys, "sweep", *args, *rng, "--out", str(out_dir))
    assert code == 0, err
    with (out_dir / "sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["oxidizer"], float(r["of"])) for r in rows] == [
        (ox, of) for ox in ("lox", "n2o") for of in (3.0, 5.0, 7.0)
    ]
    for r in rows:
        ref = rocket_point(
            "solid-methane", r["oxidizer"], float(r["of"]), PC, eps=10.0, pamb_Pa=ATM
        )
        assert float(r["isp_s"]) == pytest.approx(ref.isp_s, rel=TOL_TEXT)
        assert float(r["pamb_Pa"]) == ATM
        drop = ATM * float(r["eps"]) * float(r["cstar_m_s"]) / PC / G0
        assert float(r["isp_vac_s"]) - float(r["isp_s"]) == pytest.approx(drop, rel=1e-6)
    assert "lox/solid-methane" in out and "n2o/solid-methane" in out
    for name in ("isp_vs_of.png", "tc_vs_of.png"):
        assert (out_dir / name).stat().st_size > 0


def test_sweep_figures_one_curve_per_oxidizer_and_pressure():
    """Output contract: one line per (oxidiser, pc) with a legend entry, units on every axis."""
    from hylaunch.thermo.plots import build_figures
    from hylaunch.thermo.studies import of_values, oxidizer_sweep

    curves = oxidizer_sweep(
        "paraffin",
        ["lox", "n2o", "h2o2-90"],
        of_values(2.0, 8.0, 2.0),
        [PC, 20 * BAR],
        eps=10.0,
        pamb_Pa=ATM,
    )
    figs = build_figures(curves, "test")
    try:
        isp_ax = figs["isp_vs_of.png"].axes
        assert len(isp_ax) == 1
        labels = [t.get_text() for t in isp_ax[0].get_legend().get_texts()]
        assert len(labels) == len(isp_ax[0].lines) == 6
        assert "n2o, 100 atm" in labels and "h2o2-90, 20 bar" in labels
        tc_axes = figs["tc_vs_of.png"].axes
        ylabels = [a.get_ylabel() for a in tc_axes]
        assert any("c*" in y and "[m/s]" in y for y in ylabels)
        assert any("Tc" in y and "[K]" in y for y in ylabels)
        for fig in figs.values():
            for ax in fig.axes:
                assert "[-]" in ax.get_xlabel() and "[" in ax.get_ylabel()
                assert len(ax.lines) == 6
            assert fig.texts or any(ax.get_title() for ax in fig.axes)
    finally:
        import matplotlib.pyplot as plt

        for fig in figs.values():
            plt.close(fig)


# ----------------------------------------------------------------------------- help


QUANTITY_UNITS = {
    "--pc": ("atm", "bar", "Pa"),
    "--pe": ("atm", "bar", "Pa"),
    "--ambient": ("atm", "bar", "Pa"),
    "--eps": ("[-]",),
    "--of": ("[-]",),
    "--of-min": ("[-]",),
    "--of-max": ("[-]",),
    "--of-step": ("[-]",),
}


def _help_rows(capsys, command: str) -> dict[str, str]:
    """Option -> its help text as rendered by ``--help`` (wrapped lines joined)."""
    code, out, _ = _run(capsys, command, "--help")
    assert code == 0
    rows: dict[str, str] = {}
    name = None
    for line in out.splitlines():
        if re.match(r"^  --[a-z]", line):  # an option row: "  --pc PRESSURE   help..."
            spec, _, text = line.strip().partition("  ")
            name = spec.split()[0]
            rows[name] = text.strip()
        elif name and line.startswith("   "):  # its help, continued
            rows[name] = f"{rows[name]} {line.strip()}".strip()
        else:
            name = None
    return rows


@pytest.mark.parametrize("command", ["point", "sweep", "compare"])
def test_quantity_help_shows_unit_and_default(capsys, command):
    """Output contract: every quantity option's rendered help names its unit and default."""
    rows = _help_rows(capsys, command)
    quantities = {k: v for k, v in rows.items() if k in QUANTITY_UNITS}
    assert "--pc" in quantities and "--pe" in quantities
    if command in ("point", "sweep"):
        assert "--ambient" in quantities and "vacuum" in quantities["--ambient"]
    for opt, text in quantities.items():
        assert any(u in text for u in QUANTITY_UNITS[opt]), (opt, text)
        assert "default" in text, (opt, text)
    assert "default" in rows["--oxidizer"]
    assert "--pamb" not in rows


def test_sea_level_isp_peaks_at_the_adapted_area_ratio(capsys):
    """Closed form (Sutton & Biblarz, eq. 3-30: dCf/d eps = 0 where p_e = p_a): at a fixed
    ambient, Isp over the area ratio peaks at the adapted nozzle. The ambient option shows the
    expansion effect that 'ambient = exit pressure' hides (there Isp only grows with eps)."""
    from hylaunch.thermo import optimum_eps

    eps_opt = optimum_eps("solid-methane", "lox", 3.2, PC, ATM)
    isp_sl, isp_adapted = [], []
    for eps in (0.6 * eps_opt, eps_opt, 1.6 * eps_opt):
        base = ["point", "--eps", f"{eps:.9g}", "--json"]
        code, out, err = _run(capsys, *base, "--ambient", "sea-level")
        assert code == 0, err
        isp_sl.append(json.loads(out)["isp_s"])
        code, out, _ = _run(capsys, *base)
        isp_adapted.append(json.loads(out)["isp_s"])
    assert isp_sl[1] > isp_sl[0] and isp_sl[1] > isp_sl[2]
    assert isp_adapted[0] < isp_adapted[1] < isp_adapted[2]
    # At the adapted area ratio both readings agree: CEA meets p_e = p_a there to 5e-7
    # (seen: 1.3e-5 s apart); 1e-3 s is far below any Isp resolution that matters.
    assert isp_sl[1] == pytest.approx(isp_adapted[1], abs=1e-3)


def test_failed_expansion_is_a_simulation_error_and_left_out_of_a_sweep(capsys, tmp_path):
    """Error path: HTPB/N2O at O/F 1 (sooting) expanded to eps 40 gets no exit state from CEA
    (flagged converged, values NaN). That is a solver failure (exit 3), not a bad input, and
    a sweep leaves the point out, says so, and keeps the converged ones."""
    from hylaunch.errors import InputError, SimulationError

    with pytest.raises(SimulationError, match="no nozzle exit state") as info:
        rocket_point("htpb", "n2o", 1.0, PC, eps=40.0)
    assert not isinstance(info.value, InputError)
    code, out, err = _run(
        capsys, "point", "--fuel", "htpb", "--oxidizer", "n2o", "--of", "1", "--eps", "40"
    )
    assert code == 3 and "no nozzle exit state" in err and out == ""
    out_dir = tmp_path / "sw"
    rng = ["--of-min", "1", "--of-max", "3", "--of-step", "1", "--eps", "40"]
    code, out, err = _run(
        capsys, "sweep", "--fuel", "htpb", "--oxidizer", "n2o", *rng, "--out", str(out_dir)
    )
    assert code == 0, err
    assert "did not converge at 1 O/F value(s) (1)" in out
    with (out_dir / "sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["of"]) for r in rows] == [2.0, 3.0]
    assert all(float(r["isp_s"]) > 0 for r in rows)
