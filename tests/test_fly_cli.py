"""``hylaunch fly``: outputs, JSON summary, bad-file behaviour, partial output on failure."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "sounding_rocket.toml"
KEYS = (
    "apogee_m",
    "apogee_time_s",
    "max_speed_m_s",
    "max_mach",
    "max_q_Pa",
    "flight_time_s",
    "impact_lat_deg",
    "impact_lon_deg",
    "final_mass_kg",
    "events",
)
PLOTS = ("altitude", "speed", "mach", "dynamic_pressure", "attitude", "ground_track")


def test_fly_json_and_files(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["fly", str(EXAMPLE), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    for key in KEYS:
        assert key in summary
    names = [e["name"] for e in summary["events"]]
    assert names == ["rail_exit", "burnout", "apogee", "impact"]
    assert all(set(e) == {"name", "time_s"} for e in summary["events"])
    for p in PLOTS:
        assert (out / f"{p}.png").stat().st_size > 1000
    table = pq.read_table(out / "trajectory.parquet")
    assert {"time_s", "alt_m", "mach", "qbar_Pa", "thrust_N", "pitch_deg"} <= set(
        table.column_names
    )
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == table.column_names
    assert json.loads((out / "summary.json").read_text())["apogee_m"] == summary["apogee_m"]


def test_bad_file_exit_2_nothing_written(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace("dry_mass_kg = 14.0", "dry_mass_kg = -14.0"))
    out = tmp_path / "never"
    assert main(["fly", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "mass.dry_mass_kg = -14.0 kg: must be > 0" in err
    assert len(stderr_lines(err)) == 1
    assert not out.exists()
    unknown = tmp_path / "what.toml"
    unknown.write_text('kind = "balloon"\n')
    assert main(["fly", str(unknown), "--out", str(out)]) == 2
    assert "kind" in capsys.readouterr().err
    assert not out.exists()


def test_simulation_failure_writes_partial(tmp_path, capsys):
    # A step budget far too small for the flight: the core raises SimulationError with the
    # partial trajectory; the CLI writes it and exits 3 with time and phase in the message.
    text = EXAMPLE.read_text().replace("max_time_s = 400.0", "max_time_s = 400.0\nmax_steps = 300")
    curve = EXAMPLE.parent / "thrust_curves"
    text = text.replace('"thrust_curves/', f'"{curve.as_posix()}/')
    bad = tmp_path / "fragile.toml"
    bad.write_text(text)
    out = tmp_path / "partial"
    assert main(["fly", str(bad), "--out", str(out)]) == 3
    err = capsys.readouterr().err
    assert "simulation failed" in err and "t = " in err and "phase" in err
    assert len((out / "trajectory.csv").read_text().splitlines()) > 2


@pytest.mark.parametrize("case", ["nesc_case01.toml"])
def test_fly_rigid_body_case(tmp_path, capsys, case):
    path = ROOT / "examples" / "verification" / case
    if not path.exists():
        pytest.skip("verification case not present")
    out = tmp_path / "nesc"
    assert main(["fly", str(path), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["flight_time_s"] == pytest.approx(30.0, abs=1e-9)
    assert (out / "altitude.png").exists()


def test_export_columns_carry_units(tmp_path):
    # Invariant: every exported column is the Trajectory field converted to the unit its
    # name states; the summary's apogee is the located event's sample.
    import numpy as np

    from hylaunch.cases.sounding_rocket import fly, load_sounding_rocket
    from hylaunch.io.export import trajectory_columns
    from hylaunch.report.summary import flight_summary

    case = load_sounding_rocket(EXAMPLE)
    traj = fly(case)
    cols = trajectory_columns(traj)
    assert all(len(v) == len(traj) for v in cols.values())
    np.testing.assert_array_equal(cols["alt_m"], traj.alt_m)
    np.testing.assert_allclose(cols["pitch_deg"], np.degrees(traj.euler_rad[:, 1]))
    np.testing.assert_allclose(cols["alpha_deg"], np.degrees(traj.alpha_rad))
    np.testing.assert_array_equal(cols["moment_B_y_N_m"], traj.moment_B[:, 1])
    s = flight_summary(traj, case.config.launch.altitude_m, case.environment.planet)
    # The located apogee lies at or above every output sample, and within the altitude
    # change of half an output step (v ~ 0 there: g dt^2 / 8 ~ 3 mm for 0.05 s).
    assert s["apogee_m"] >= traj.alt_m.max() - 1e-9
    assert s["apogee_m"] - traj.alt_m.max() < 5e-3
    assert s["impact_lat_deg"] == pytest.approx(np.degrees(traj.lat_rad[-1]), abs=1e-9)
    assert s["apogee_agl_m"] == pytest.approx(s["apogee_m"] - 160.0)
    assert s["final_mass_kg"] == traj.mass_kg[-1]


def test_physics_never_imports_plotting():
    # Invariant of the design: building and flying a vehicle loads neither hylaunch.report
    # nor matplotlib (checked in a fresh interpreter).
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from hylaunch.cases.sounding_rocket import load_sounding_rocket, fly\n"
        f"fly(load_sounding_rocket({str(EXAMPLE)!r}))\n"
        "bad = [m for m in sys.modules if m.startswith(('hylaunch.report', 'matplotlib'))]\n"
        "print(bad)\n"
        "sys.exit(1 if bad else 0)\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_clamped_cd_table_is_reported(tmp_path, capsys):
    # Never a silent extrapolation: a Cd table that stops at Mach 0.6 is clamped above it
    # and the CLI says so (the example flies to Mach 0.82).
    text = EXAMPLE.read_text()
    start = text.index("cd_mach = [")
    end = text.index("]\n", text.index("[3.0, 0.30]")) + 2
    text = text[:start] + "cd_mach = [[0.0, 0.48], [0.3, 0.43], [0.6, 0.42]]\n" + text[end:]
    curve = EXAMPLE.parent / "thrust_curves"
    text = text.replace('"thrust_curves/', f'"{curve.as_posix()}/')
    short = tmp_path / "short_cd.toml"
    short.write_text(text)
    assert main(["fly", str(short), "--out", str(tmp_path / "o"), "--json"]) == 0
    err = capsys.readouterr().err
    assert "warning: Cd table: mach high of table" in err


def test_drop_summary_names_what_was_reached(tmp_path, capsys):
    """Summary: NESC case 1 (a sphere dropped from 9144 m, run to t = 30 s) never climbs and
    never lands. It has no apogee (not its start altitude at t = 0), no impact point, and
    says the run ended at its end time; the last position is given as the end point."""
    case = ROOT / "examples" / "verification" / "nesc_case01.toml"
    out = tmp_path / "drop"
    assert main(["fly", str(case), "--out", str(out), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["apogee_m"] is None and s["apogee_time_s"] is None and s["apogee_agl_m"] is None
    assert s["impact_lat_deg"] is None and s["impact_lon_deg"] is None
    assert s["end"] == "end time" and s["flight_time_s"] == pytest.approx(30.0)
    assert s["end_lat_deg"] == pytest.approx(0.0, abs=1e-9)
    # the sounding rocket reaches the ground: its end is the located impact
    assert main(["fly", str(EXAMPLE), "--out", str(tmp_path / "sr"), "--json"]) == 0
    sr = json.loads(capsys.readouterr().out)
    assert sr["end"] == "impact" and sr["impact_lat_deg"] is not None


def test_no_plots_writes_the_data_only(tmp_path):
    """Output contract: --no-plots writes the trajectory and summary, and no figure."""
    out = tmp_path / "np"
    assert main(["fly", str(EXAMPLE), "--out", str(out), "--no-plots"]) == 0
    assert (out / "trajectory.csv").is_file() and (out / "summary.json").is_file()
    assert not list(out.glob("*.png"))


def test_rocket_heavier_than_its_thrust_never_leaves_the_rail(tmp_path, capsys):
    """Outcome: a 900 kg rocket on the example's small motor is held by its rail until
    burnout: the named outcome 'never leaves the rail', exit 4 with the outputs written (it
    used to end as an 'impact' at burnout with exit 0)."""
    heavy = tmp_path / "heavy.toml"
    text = EXAMPLE.read_text().replace("dry_mass_kg = 14.0", "dry_mass_kg = 900.0")
    heavy.write_text(text)
    (tmp_path / "thrust_curves").symlink_to(ROOT / "examples" / "thrust_curves")
    out = tmp_path / "o"
    assert main(["fly", str(heavy), "--out", str(out), "--json", "--no-plots"]) == 4
    s = json.loads((out / "summary.json").read_text())
    assert s["mission_achieved"] is False and s["outcome"].startswith("never leaves the rail")
    assert s["end"] == "never left the rail"
    assert "mission not achieved: never leaves the rail" in capsys.readouterr().err
