"""Tests of ``hylaunch thermo`` through ``hylaunch.cli.main``.

Kinds: error paths (exit code 2, one line on stderr, nothing written), output contract (JSON
keys of point and compare), and published case (the paper's Table 2 against CEA: the figures
NASA CEA gives, and the paper's LOX claim not holding).
"""

from __future__ import annotations

import csv
import json

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.thermo import rocket_point
from hylaunch.units import ATM


def _run(capsys, *args):
    code = main(["thermo", *args])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["point", "--fuel", "metane"], "did you mean"),
        (["point", "--oxidizer", "lox2"], "did you mean lox"),
        (["point", "--of", "0"], "O/F must be a finite number > 0"),
        (["point", "--of", "-2"], "O/F must be a finite number > 0"),
        (["point", "--of", "5000"], "O/F must be within (0, 1000]"),
        (["point", "--pc", "100furlongs"], "unknown pressure unit 'furlongs'"),
        (["point", "--pc", "-5 bar"], "a pressure must be > 0"),
        (["point", "--pe", "200 atm"], "must be within"),
        (["compare", "--fuel", "metane"], "did you mean"),
        (["compare", "--pc", "abc"], "expected a number with an optional unit"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, args, message):
    """Error path: one line on stderr naming the problem, exit code 2, nothing on stdout."""
    code, out, err = _run(capsys, *args)
    assert code == 2
    assert len(stderr_lines(err)) == 1 and message in err
    assert out == ""


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--fuel", "paraffinn"], "did you mean paraffin"),
        (["--of-min", "0"], "of-min = 0.0: must be a finite number > 0"),
        (["--of-min", "3", "--of-max", "2"], "must be > of-min"),
        (["--pc", "10 bar", "--pc", "7 parsec"], "unknown pressure unit 'parsec'"),
    ],
)
def test_bad_sweep_writes_nothing(capsys, tmp_path, args, message):
    """Error path: a bad sweep exits 2 before anything is written to the output directory."""
    out_dir = tmp_path / "sweep"
    code, _, err = _run(capsys, "sweep", *args, "--out", str(out_dir))
    assert code == 2 and len(stderr_lines(err)) == 1 and message in err
    assert not out_dir.exists()


def test_point_json_keys_and_values(capsys):
    """Output contract: the JSON object has the required keys, equal to the API result."""
    code, out, _ = _run(capsys, "point", "--fuel", "liquid-methane", "--of", "3", "--json")
    assert code == 0
    data = json.loads(out)
    keys = ["tc_K", "molar_mass_kg_mol", "gamma", "cstar_m_s", "cf", "isp_s", "isp_vac_s"]
    assert set(data) == {*keys, "pe_Pa", "eps"}
    ref = rocket_point("liquid-methane", "lox", 3.0, 100 * ATM, pe_Pa=ATM)
    for k in keys:
        assert data[k] == pytest.approx(getattr(ref, k), rel=1e-12)
    assert data["pe_Pa"] == pytest.approx(ATM, rel=1e-6)


def test_compare_json_reproduces_table2_per_cea(capsys):
    """Published case: CEA figures for Table 2 (LOX/methane within 295-310 s at the
    stoichiometric O/F, nitric acid about 275 s, OF2 about 360 s) and paper column intact."""
    code, out, _ = _run(capsys, "compare", "--json")
    assert code == 0
    rows = {r["oxidizer"]: r for r in json.loads(out)}
    assert set(rows) == {"lox", "hno3", "clf3", "clo3f", "of2"}
    required = {"fuel", "oxidizer", "of_stoich", "isp_stoich_s", "tc_stoich_K", "of_best"}
    for r in rows.values():
        assert required | {"isp_best_s", "paper_isp_s"} <= set(r)
        assert r["fuel"] == "solid-methane"
        assert r["isp_best_s"] >= r["isp_stoich_s"] - 1e-6
    assert rows["lox"]["of_stoich"] == pytest.approx(3.989, abs=5e-4)
    assert 295.0 <= rows["lox"]["isp_stoich_s"] <= 315.0
    assert rows["hno3"]["isp_stoich_s"] == pytest.approx(275.0, abs=5.0)
    assert rows["of2"]["isp_stoich_s"] == pytest.approx(360.0, abs=5.0)
    assert [rows[k]["paper_isp_s"] for k in ("lox", "hno3", "clo3f", "of2")] == [
        302.5,
        215.0,
        206.0,
        254.0,
    ]
    assert rows["of2"]["isp_best_s"] > rows["lox"]["isp_best_s"]  # the paper's claim fails


def test_compare_table_states_claim(capsys):
    """Output contract: the paper's case (solid methane) states the claim for its pairs."""
    code, out, _ = _run(capsys, "compare")
    assert code == 0
    assert "does NOT hold per CEA" in out and "lox/solid-methane" in out


def test_sweep_writes_csv_and_figures(capsys, tmp_path):
    """Output contract: CSV rows for every (pc, O/F) plus the two figures."""
    out_dir = tmp_path / "sw"
    args = ["--pc", "100 atm", "--pc", "20bar", "--of-min", "2", "--of-max", "3", "--of-step"]
    code, _, _ = _run(capsys, "sweep", *args, "0.5", "--out", str(out_dir))
    assert code == 0
    with (out_dir / "sweep.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6
    assert [float(r["of"]) for r in rows[:3]] == [2.0, 2.5, 3.0]
    assert (out_dir / "isp_vs_of.png").stat().st_size > 0
    assert (out_dir / "tc_vs_of.png").stat().st_size > 0
