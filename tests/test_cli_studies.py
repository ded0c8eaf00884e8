"""``hylaunch microgravity`` and ``hylaunch sensitivity``: their options (units, ranges),
bad input (exit 2, one line, nothing written), the files written and, in slow tests, real
runs of each."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.cli.studies import parse_fractions, parse_payloads
from hylaunch.errors import InputError
from hylaunch.units import LBM

EX = Path(__file__).resolve().parents[1] / "examples"
SUB = str(EX / "seed_suborbital.toml")
ORBIT = str(EX / "seed_launcher.toml")
IDEAL = str(EX / "missions" / "seed_launcher_ideal.toml")


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    ("text", "kg"),
    [
        ("100,200,300", [100.0, 200.0, 300.0]),
        ("100,200 lb", [100.0 * LBM, 200.0 * LBM]),  # the last unit applies to all
        ("100 kg,0.2 t", [100.0, 200.0]),
        ("500 g", [0.5]),
    ],
)
def test_payloads_with_units_are_kg(text, kg):
    # Closed form: exact unit factors (1 lb = 0.45359237 kg, 1 t = 1000 kg).
    assert parse_payloads(text) == pytest.approx(kg, rel=1e-15)


@pytest.mark.parametrize(
    ("text", "lo", "hi", "want"),
    [("-5%,+5%", -0.5, 0.5, (-0.05, 0.05)), ("0.8,90%", 0.1, 1.0, (0.8, 0.9)), ("none", 0, 1, ())],
)
def test_fractions_in_percent_or_plain(text, lo, hi, want):
    # Closed form: a percentage is the fraction x 100.
    assert parse_fractions(text, "--x", lo, hi) == pytest.approx(want, rel=1e-15)


@pytest.mark.parametrize(
    ("argv", "fragments"),
    [
        (["microgravity", ORBIT], ["FILE", "mission.mode", "suborbital"]),
        (["microgravity", SUB, "--payloads", "100,-3"], ["--payloads", "-3 kg", "(0, 100000]"]),
        (["microgravity", SUB, "--payloads", "1e6 kg"], ["--payloads", "(0, 100000] kg"]),
        (["microgravity", SUB, "--payloads", "100,100"], ["--payloads", "repeated"]),
        (["microgravity", SUB, "--payloads", "100,200 lbx"], ["'100,200 lbx'", "unit"]),
        (["microgravity", SUB, "--mesh", "2"], ["--mesh", "4 .. 200"]),
        (["sensitivity", SUB], ["FILE", "orbit mission"]),
        (["sensitivity", ORBIT, "--isp-change", "70%"], ["--isp-change", "70 %", "[-50, 50] %"]),
        (["sensitivity", ORBIT, "--throttle", "1.2"], ["--throttle", "120 %", "[10, 100] %"]),
        (["sensitivity", ORBIT, "--inert-change", "x"], ["--inert-change", "'x'"]),
        (["sensitivity", ORBIT, "--objective", "mass"], ["--objective", "final-mass"]),
        (
            ["sensitivity", ORBIT, "--isp-change", "none", "--inert-change", "none",
             "--throttle", "none"],
            ["nothing to vary"],
        ),
        (["sensitivity", str(EX / "no_such_file.toml")], ["FILE", "no such file"]),
    ],
)  # fmt: skip
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, argv, fragments):
    # Robustness: every option is checked before anything runs; --out is not created.
    out = tmp_path / "out"
    code, stdout, err = _run(capsys, *argv, "--out", str(out))
    assert code == 2, err
    assert len(stderr_lines(err)) == 1 and "Traceback" not in err, err
    for f in fragments:
        assert f in err, (f, err)
    assert not out.exists() and stdout == ""


def test_out_on_a_file_is_exit_2(tmp_path, capsys):
    f = tmp_path / "taken"
    f.write_text("x")
    code, _, err = _run(capsys, "microgravity", SUB, "--out", str(f))
    assert code == 2 and "--out" in err and f.read_text() == "x"


def _mg_records(payloads):
    return [
        {"payload_kg": p, "microgravity_s": 900.0 - p, "apogee_km": 1000.0 - p, "kick_deg": 0.1,
         "converged": p != 200.0, "iterations": 20}
        for p in payloads
    ]  # fmt: skip


def test_microgravity_cli_writes_what_the_study_returns(tmp_path, capsys, monkeypatch):
    # Regression of the wiring (the study itself is run by the slow tests): the payloads
    # reach the study in kg, the CSV holds its records, --json echoes them, and a point that
    # did not converge is exit 4 after everything is written.
    import hylaunch.studies.microgravity_opt as mg

    seen = {}

    def curve(path, payloads_kg, meshes, log=None):
        seen.update(path=Path(path), payloads=list(payloads_kg), meshes=meshes)
        return _mg_records(payloads_kg)

    monkeypatch.setattr(mg, "microgravity_curve", curve)
    out = tmp_path / "mg"
    code, stdout, err = _run(
        capsys, "microgravity", SUB, "--payloads", "0.1,0.2 t", "--mesh", "6", "--no-plots",
        "--out", str(out), "--json",
    )  # fmt: skip
    assert code == 4 and "not converged at 200 kg" in err
    assert seen == {"path": Path(SUB), "payloads": [100.0, 200.0], "meshes": (6,)}
    doc = json.loads(stdout)
    with open(out / "microgravity_vs_payload.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == list(mg.CSV_COLUMNS)
    assert [float(r["microgravity_s"]) for r in rows] == [800.0, 700.0]
    assert [p["payload_kg"] for p in doc["points"]] == [100.0, 200.0]
    assert not (out / "microgravity_vs_payload.png").exists()


def test_sensitivity_cli_passes_the_variants_and_writes_the_table(tmp_path, capsys, monkeypatch):
    # Regression of the wiring: the variants reach the study as fractions, the CSV keeps its
    # columns, the plot is drawn, exit 0 when every variant converged.
    import hylaunch.studies.sensitivity as sens

    seen = {}

    def study(path, isp, inert_rel, throttle, meshes, log, objective):
        seen.update(isp=isp, inert=inert_rel, throttle=throttle, meshes=meshes, obj=objective)
        base = {"payload_kg": 10.0, "final_mass_kg": 100.0, "margin_kg": 5.0, "converged": True}
        return [
            {"variant": "nominal", "parameter": "", "value": 0.0, **base},
            {"variant": "isp", "parameter": "hybrid Isp change [-]", "value": 0.05, **base,
             "margin_kg": 9.0},
        ]  # fmt: skip

    monkeypatch.setattr(sens, "sensitivities", study)
    out = tmp_path / "s"
    code, _, err = _run(
        capsys, "sensitivity", ORBIT, "--isp-change", "+5%", "--inert-change", "none",
        "--throttle", "none", "--mesh", "8", "--out", str(out),
    )  # fmt: skip
    assert code == 0, err
    assert seen == {"isp": (0.05,), "inert": (), "throttle": (), "meshes": (8,),
                    "obj": "final_mass"}  # fmt: skip
    with open(out / "sensitivity.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == list(sens.CSV_COLUMNS)
    assert rows[1]["parameter"] == "hybrid Isp change [-]" and float(rows[1]["margin_kg"]) == 9.0
    assert (out / "sensitivity.png").stat().st_size > 1000


def test_parsers_reject_text_that_is_not_a_list():
    with pytest.raises(InputError, match="--payloads"):
        parse_payloads("")
    with pytest.raises(InputError, match="--x"):
        parse_fractions("5%%", "--x", -1.0, 1.0)


@pytest.mark.slow
def test_microgravity_command_at_the_file_payload(tmp_path, capsys):
    """Published-question check through the command (about 12 s: a 6-DOF flight and one
    solve): at the file's 300 kg the optimum is at least the file's own 6-DOF flight (up to
    the 1 % of model differences between 3-DOF and 6-DOF) and above 100 km."""
    out = tmp_path / "mg"
    code, stdout, err = _run(
        capsys, "microgravity", SUB, "--payloads", "300 kg", "--out", str(out), "--json"
    )
    assert code == 0, err
    rec = json.loads(stdout)["points"][0]
    assert rec["microgravity_s"] >= 0.99 * rec["file_6dof_microgravity_s"]
    assert rec["apogee_km"] > 100.0
    assert (out / "microgravity_vs_payload.png").stat().st_size > 1000


@pytest.mark.slow
def test_sensitivity_command_isp_raises_the_mass_in_orbit(tmp_path, capsys):
    """Invariant through the command (about 75 s: a 6-DOF flight and two solves, on the
    ideal-control file whose optimum converges): 5 % more Isp on the hybrid stages at the
    same propellant puts more mass in orbit than the nominal optimum (observed 92.9 ->
    108.1 kg)."""
    out = tmp_path / "s"
    code, stdout, err = _run(
        capsys, "sensitivity", IDEAL, "--isp-change", "+5%", "--inert-change", "none",
        "--throttle", "none", "--out", str(out), "--json",
    )  # fmt: skip
    assert code == 0, err
    v = {r["variant"]: r for r in json.loads(stdout)["variants"]}
    assert v["isp"]["final_mass_kg"] > v["nominal"]["final_mass_kg"]
    assert (out / "sensitivity.csv").exists() and (out / "sensitivity.png").exists()
