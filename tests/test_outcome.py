"""The outcome of a launcher flight against its target (hylaunch.analysis.outcome): one
classification for ``hylaunch fly``, the report and the Monte Carlo."""

from __future__ import annotations

import json
from types import SimpleNamespace

import pytest

from cli_stderr import stderr_lines
from hylaunch.analysis.outcome import (
    ACHIEVED,
    BOUND_CLASSES,
    ORBIT_CLASSES,
    TRANSFER_CLASSES,
    OrbitTarget,
    classify_launcher,
    launcher_outcome_keys,
    target_of,
)
from hylaunch.cli import main
from hylaunch.studies.montecarlo.dispersions import OutcomeConfig
from hylaunch.studies.montecarlo.outcomes import launcher_outcome
from launcher_files import EXAMPLES, ideal_table1_text

# a viable 400 km orbit at 45 deg, within 5 km and 0.05 deg of its target
ON = {
    "viable_orbit": True,
    "osculating_orbit_viable": True,
    "orbit_class": "orbit",
    "perigee_km": 402.7,
    "apogee_km": 404.3,
    "inclination_deg": 45.001,
    "constraint_violations": [],
    "aborted": "",
}
T400 = OrbitTarget(altitude_m=400e3, inclination_deg=45.0)


@pytest.mark.parametrize(
    ("change", "expected", "words"),
    [
        ({}, "orbit", "on target: perigee 402.7 km, apogee 404.3 km, i = 45.001 deg"),
        # the orbit of the defect: viable, 2 + 1918 km off a 400 km target
        ({"perigee_km": 402.0, "apogee_km": 2322.0}, "off_target_orbit",
         "orbit reached, off target: apogee +1922.0 km outside 5 km"),
        ({"perigee_km": 394.0}, "off_target_orbit",
         "orbit reached, off target: perigee -6.0 km outside 5 km"),
        ({"inclination_deg": 45.06}, "off_target_orbit",
         "orbit reached, off target: inclination +0.060 deg outside 0.05 deg"),
        ({"viable_orbit": False, "constraint_violations": ["q alpha 300 kPa deg (limit 200)"]},
         "constraints_violated", "orbit reached, constraints violated: q alpha 300 kPa deg"),
        ({"viable_orbit": False, "osculating_orbit_viable": False, "orbit_class": "low orbit",
          "perigee_km": 120.0}, "low_orbit", "orbit not reached: low orbit"),
        ({"viable_orbit": False, "osculating_orbit_viable": False, "orbit_class": "suborbital",
          "perigee_km": -3000.0}, "suborbital", "orbit not reached: suborbital"),
        ({"aborted": "impact during the stage-1 burn"}, "failure",
         "impact during the stage-1 burn"),
    ],
)  # fmt: skip
def test_each_orbit_class_from_constructed_summaries(change, expected, words):
    """Closed form: each class of a circularising mission from a constructed summary, the
    words naming the error, its sign and the tolerance it is outside; only ``orbit`` (on
    target) is an achieved mission."""
    summary = {**ON, **change}
    cls, text = classify_launcher(summary, T400)
    assert cls == expected
    assert text.startswith(words)
    keys = launcher_outcome_keys(summary, T400)
    assert keys["mission_achieved"] is (cls == "orbit")
    assert keys["outcome_class"] == cls and keys["outcome"] == text
    assert keys["target_altitude_km"] == 400.0 and keys["target_apogee_tolerance_km"] == 5.0


def test_tolerance_edges_are_inclusive():
    """Closed form: an error equal to its tolerance is on target, the next 0.1 km is not."""
    at = {**ON, "perigee_km": 405.0, "apogee_km": 395.0, "inclination_deg": 45.05}
    assert classify_launcher(at, T400)[0] == "orbit"
    assert classify_launcher({**at, "apogee_km": 394.9}, T400)[0] == "off_target_orbit"


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"perigee_km": 160.0, "apogee_km": 400.5}, "transfer_on_target"),
        ({"perigee_km": 160.0, "apogee_km": 420.0}, "off_target_transfer"),
        ({"perigee_km": 160.0, "apogee_km": None}, "off_target_transfer"),
        ({"perigee_km": 100.0, "apogee_km": 400.0}, "low_orbit"),  # below 121.92 km
        ({"perigee_km": -50.0, "apogee_km": 400.0}, "suborbital"),
        ({"perigee_km": 160.0, "apogee_km": 400.0,
          "constraint_violations": ["coast below the entry interface"]}, "constraints_violated"),
    ],
)  # fmt: skip
def test_transfer_classes(change, expected):
    """Closed form: a mission ending at the cutoff is judged on the transfer orbit, its
    apogee against the target, its perigee against the entry interface (121.92 km); the
    perigee's distance from the target does not count."""
    target = OrbitTarget(altitude_m=400e3, inclination_deg=45.0, circularise=False)
    cls, _ = classify_launcher({**ON, "viable_orbit": False, **change}, target)
    assert cls == expected
    assert (cls in ACHIEVED) is (cls == "transfer_on_target")


def test_suborbital_mode_and_no_target():
    """Closed form: a suborbital mission is nominal with its criteria met, a failure with one
    violated; an orbit without target altitude or inclination is achieved when viable."""
    sub = OrbitTarget(altitude_m=None, inclination_deg=None, mode="suborbital")
    assert classify_launcher({**ON, "viable_orbit": False}, sub)[0] == "nominal"
    bad = {**ON, "constraint_violations": ["q alpha"]}
    assert classify_launcher(bad, sub)[0] == "failure"
    free = OrbitTarget(altitude_m=None, inclination_deg=None)
    assert classify_launcher({**ON, "apogee_km": 2322.0}, free)[0] == "orbit"


def test_target_of_mission_and_dispersion_tolerances():
    """Invariant: the target comes from [mission]; a dispersion file's [outcome] replaces
    only the tolerances; a suborbital mission has no altitude to reach."""
    mission = SimpleNamespace(target_altitude_m=400e3, inclination_deg=45.0, mode="orbit",
                              circularise=True, perigee_tolerance_km=5.0,
                              apogee_tolerance_km=5.0, inclination_tolerance_deg=0.05)  # fmt: skip
    t = target_of(mission)
    assert (t.altitude_m, t.inclination_deg, t.apogee_tolerance_km) == (400e3, 45.0, 5.0)
    t = target_of(mission, OutcomeConfig())
    assert (t.perigee_tolerance_km, t.inclination_tolerance_deg) == (20.0, 0.5)
    assert target_of(SimpleNamespace(**{**vars(mission), "mode": "suborbital"})).altitude_m is None


def test_monte_carlo_classes_unchanged_with_its_tolerances():
    """Regression: the Monte Carlo judges with its [outcome] tolerances (20 km, 0.5 deg by
    default) through the same classification: a 12 km apogee error is on target for the
    campaign and off target for ``hylaunch fly`` (5 km); the class sets are the campaign's."""
    mission = SimpleNamespace(target_altitude_m=400e3, inclination_deg=45.0, mode="orbit",
                              circularise=True)  # fmt: skip
    s = {**ON, "apogee_km": 412.0}
    assert launcher_outcome(s, mission, OutcomeConfig())[0] == "orbit"
    assert classify_launcher(s, target_of(mission))[0] == "off_target_orbit"
    assert ORBIT_CLASSES == ("orbit", "off_target_orbit", "constraints_violated", "low_orbit",
                             "suborbital")  # fmt: skip
    assert TRANSFER_CLASSES == ("transfer_on_target", "off_target_transfer")
    assert set(BOUND_CLASSES) == set(ORBIT_CLASSES[:4]) | set(TRANSFER_CLASSES)


def test_tolerance_key_out_of_range_names_it(tmp_path, capsys):
    """Input: a tolerance of zero is one line naming mission.apogee_tolerance_km, exit 2,
    nothing written."""
    (tmp_path / "motors").symlink_to(EXAMPLES / "motors")
    bad = tmp_path / "bad.toml"
    bad.write_text(_with_mission_keys(ideal_table1_text(), "apogee_tolerance_km = 0.0"))
    out = tmp_path / "o"
    assert main(["fly", str(bad), "--out", str(out)]) == 2
    err = stderr_lines(capsys.readouterr().err)
    assert len(err) == 1 and "mission.apogee_tolerance_km = 0.0 km: must be in (0" in err[0]
    assert not out.exists()


@pytest.mark.slow
def test_fly_off_target_exits_4_and_names_it(tmp_path, capsys):
    """CLI: the ideal-loop Table-1 flight reaches its usual 403.3 x 403.6 km orbit, which a
    copy of the file asking for 1 km tolerances does not accept: the outputs are written,
    the summary says off target with the class, stderr names the perigee error and the
    tolerance, exit 4 (the same flight under the default 5 km is on target, exit 0:
    tests/test_launcher_cli.py)."""
    (tmp_path / "motors").symlink_to(EXAMPLES / "motors")
    f = tmp_path / "tight.toml"
    keys = "perigee_tolerance_km = 1.0\napogee_tolerance_km = 1.0"
    f.write_text(_with_mission_keys(ideal_table1_text(), keys))
    out = tmp_path / "o"
    assert main(["fly", str(f), "--out", str(out), "--no-plots"]) == 4
    s = json.loads((out / "summary.json").read_text())
    assert s["viable_orbit"] is True and s["mission_achieved"] is False
    assert s["outcome_class"] == "off_target_orbit"
    err = capsys.readouterr().err
    assert "mission not achieved: orbit reached, off target: perigee +3." in err
    assert "outside 1 km" in err
    assert (out / "manifest.json").exists()


def _with_mission_keys(text: str, keys: str) -> str:
    """``text`` with ``keys`` added at the top of its [mission] table."""
    head = "[mission]\n"
    assert text.count(head) == 1
    return text.replace(head, head + keys + "\n")
