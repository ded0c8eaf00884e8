"""`hylaunch fly` on launcher files: one command, orbit and budget in the JSON summary."""

from __future__ import annotations

import json
from pathlib import Path

from cli_stderr import stderr_lines
from hylaunch.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

KEYS = (
    "perigee_km", "apogee_km", "inclination_deg", "insertion_time_s", "payload_kg",
    "liftoff_mass_kg", "max_q_Pa", "max_axial_g", "dv_ideal_m_s", "dv_gravity_loss_m_s",
    "dv_drag_loss_m_s", "dv_steering_loss_m_s",
    # the flight-core summary keys of an orbital flight (no impact point, no apogee_m)
    "flight_kind", "max_speed_m_s", "max_inertial_speed_m_s", "max_mach", "flight_time_s",
    "tower_clear_speed_m_s", "downrange_km", "final_mass_kg", "events",
    # insertion and margin
    "insertion_downrange_km", "margin_dv_m_s", "margin_propellant_kg", "margin_stages",
)  # fmt: skip
PLOTS = (
    "velocity_normalised.png", "mass_fraction.png", "altitude_downrange.png",
    "dynamic_pressure.png", "axial_acceleration.png", "angle_of_attack.png", "thrust.png",
    "ground_track.png", "static_margin.png", "attitude_error.png",
)  # fmt: skip


def test_fly_seed_launcher_json(tmp_path, capsys):
    """End to end (published case, paper Table 1): one command writes the figures and the
    summary; --json prints the launcher keys beside the flight-core keys; the orbit is
    viable and the budget adds up (residual below 1 m/s)."""
    out = tmp_path / "seed"
    # the file's ideal-loop form (fast; the closed-loop flight: tests/test_gnc_loop.py)
    src = (EXAMPLES / "seed_launcher.toml").read_text()
    ideal = tmp_path / "seed_ideal.toml"
    fins2 = src[src.index("[stage.fins]                   # stability") :]
    fins2 = fins2[: fins2.index("\n\n") + 1]  # the stage-2 fins: not in the ideal-loop form
    ideal.write_text(
        src.replace('control = "actuators"', 'control = "ideal"')
        .replace("kick_deg = 0.3\n", "kick_deg = 0.4132\n")
        .replace("ignition_delay_s = 0.0 ", "ignition_delay_s = 5.0 ")  # no hot staging
        .replace(fins2, "")
    )
    (tmp_path / "motors").symlink_to(EXAMPLES / "motors")
    code = main(["fly", str(ideal), "--out", str(out), "--json"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    for key in KEYS:
        assert key in printed, key
    assert "impact_lat_deg" not in printed and "apogee_m" not in printed
    assert printed == json.loads((out / "summary.json").read_text())
    for name in PLOTS:
        assert (out / name).stat().st_size > 1000, name
    assert printed["viable_orbit"] and printed["perigee_km"] > 150.0
    assert abs(printed["dv_residual_m_s"]) < 1.0
    assert {e["name"] for e in printed["events"]} >= {"stage1_separation", "circularised"}
    assert printed["control"] == "ideal" and printed["rcs_propellant_kg"] is None
    assert abs(printed["insertion_error_inclination_deg"]) < 0.05


def test_bad_launcher_file_exits_2(tmp_path, capsys):
    """Input: an out-of-range value is one line on stderr naming the key, exit 2."""
    text = (EXAMPLES / "seed_launcher.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("inclination_deg = 45.0", "inclination_deg = 245.0"))
    (tmp_path / "motors").symlink_to(EXAMPLES / "motors")
    assert main(["fly", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "inclination_deg" in err and len(stderr_lines(err)) == 1


def test_impact_in_stage1_is_not_an_achieved_mission(tmp_path, capsys):
    """Outcome: a launch that impacts during the stage-1 burn (a 45 deg pitch kick) writes
    its outputs, names the outcome in the summary and stderr, and exits 4, not 0."""
    text = (EXAMPLES / "seed_launcher.toml").read_text()
    bad = tmp_path / "kick.toml"
    bad.write_text(
        text.replace("kick_deg = 0.3\n", "kick_deg = 45.0\n").replace(
            'control = "actuators"', 'control = "ideal"'
        )
    )
    (tmp_path / "motors").symlink_to(EXAMPLES / "motors")
    out = tmp_path / "o"
    assert main(["fly", str(bad), "--out", str(out), "--json"]) == 4
    summary = json.loads((out / "summary.json").read_text())
    assert summary["mission_achieved"] is False
    assert summary["outcome"].startswith("impact during the stage-1 burn")
    assert "mission not achieved: impact during the stage-1 burn" in capsys.readouterr().err


def test_suborbital_mission_judged_by_its_own_criteria(tmp_path, capsys):
    """Outcome: the suborbital example is achieved as a suborbital flight; the orbital
    criterion (near-orbital coast) is named as not applicable instead of reported as met."""
    out = tmp_path / "sub"
    assert main(["fly", str(EXAMPLES / "seed_suborbital.toml"), "--out", str(out), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["mission_mode"] == "suborbital" and s["mission_achieved"] is True
    assert s["outcome"] == "suborbital flight as planned"
    assert s["criteria_not_applicable"] == ["near-orbital coast altitude (suborbital mission)"]
    assert "near-orbital coast altitude" not in s["criteria_applied"]
    assert s["coast_min_altitude_km"] is None


def test_copied_file_with_relative_motor_path_names_the_key(tmp_path, capsys):
    """Input: a launcher file copied away from its motors names stage[0].motor_file, the
    path it looked for and how relative paths resolve; exit 2, nothing written."""
    bad = tmp_path / "copy.toml"
    bad.write_text((EXAMPLES / "seed_launcher.toml").read_text())
    out = tmp_path / "o"
    assert main(["fly", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(stderr_lines(err)) == 1
    assert "stage[0].motor_file = 'motors/stage1_solid.toml': no such file" in err
    assert str(tmp_path / "motors" / "stage1_solid.toml") in err
    assert not out.exists()
