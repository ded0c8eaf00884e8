"""Monte Carlo of the navigation sensors (hylaunch.studies.montecarlo with the sensor keys of
``[gnc.navigation]``): keys absent from the flight file take the preset's nominal, the
draws reach the flight's sensors, a per-run navigation seed is reproducible, bad keys are
named, and (slow) a small campaign writes the drawn sensor values and the navigation
errors to its Parquet table."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hylaunch.cases.launcher import validate_launcher
from hylaunch.errors import ConfigError
from hylaunch.gnc.navigation.imu_presets import DEG_H, G0
from hylaunch.studies.montecarlo.dispersions import (
    NAV_SEED_MAX,
    dispersed_flight,
    draw,
    load_campaign,
)
from hylaunch.studies.montecarlo.flights import NAV_OUTPUTS, output_columns

ROOT = Path(__file__).resolve().parents[1]
NAV_FLIGHT = ROOT / "examples" / "dispersions" / "seed_launcher_nav.toml"
NAV_DISP = ROOT / "examples" / "dispersions" / "seed_launcher_nav_sensors.toml"
SEED_FLIGHT = ROOT / "examples" / "seed_launcher.toml"


def _disp(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "d.toml"
    p.write_text(text)
    return p


def test_absent_sensor_keys_take_the_preset_nominal(tmp_path):
    """Invariant: a sensor key the flight file leaves out has the value the flight flies
    as its nominal (the HG1700 preset's 1 deg/h and 1 mg, the receiver's 2.5 m), written
    into the campaign's copy in the key's unit (``imu = "hg1700"`` becomes the table);
    ``apply = "scale"`` then multiplies that nominal."""
    c = load_campaign(NAV_FLIGHT, NAV_DISP)
    means = {d.key: d.mean for d in c.dispersed}
    assert means["gnc.navigation.imu.gyro_bias_turn_on_deg_h"] == 1.0
    assert means["gnc.navigation.imu.accel_bias_turn_on_mg"] == 1.0
    nav = c.flight["gnc"]["navigation"]
    assert nav["imu"]["preset"] == "hg1700" and nav["gps"] == {"sigma_horizontal_m": 2.5}
    d = _disp(tmp_path, """
[[dispersion]]
key = "gnc.navigation.imu.accel_bias_instability_mg"
distribution = "normal"
apply = "scale"
std = 0.1
""")  # fmt: skip
    c = load_campaign(NAV_FLIGHT, d)
    # the preset's 0.1 mg in-run bias, to the 12 digits of the conversion
    assert c.flight["gnc"]["navigation"]["imu"]["accel_bias_instability_mg"] == 0.1
    flight = dispersed_flight(c, draw(c, 3), tmp_path)
    x = draw(c, 3)[0]
    cfg = validate_launcher(flight, NAV_FLIGHT).plan.gnc.navigation
    spec = cfg.sensor_specs()["imu"]
    assert spec.accel.bias_instability == pytest.approx(0.1 * x * 1e-3 * G0, rel=1e-12)


def test_draws_reach_the_sensors_and_the_seed_is_per_run(tmp_path):
    """Invariant: the drawn values are the flight's sensor parameters (SI, the unit of each
    key converted), and with ``[navigation] seed = "per_run"`` each run flies its own seed,
    the same on every call (a pure function of the campaign seed and the run index), an
    integer inside the flight file's range; the other draws are those of the same file
    without the per-run seed (it is drawn last)."""
    c = load_campaign(NAV_FLIGHT, NAV_DISP)
    assert c.columns[-1] == "in.gnc.navigation.seed" and len(c.columns) == 5
    seeds = []
    for i in range(4):
        v = draw(c, i)
        assert np.array_equal(v, draw(c, i))
        flight = dispersed_flight(c, v, tmp_path)
        cfg = validate_launcher(flight, NAV_FLIGHT).plan.gnc.navigation
        imu, gps = cfg.sensor_specs()["imu"], cfg.sensor_specs()["gps"]
        assert imu.gyro.bias_turn_on == pytest.approx(v[0] * DEG_H, rel=1e-15)
        assert imu.accel.bias_turn_on == pytest.approx(v[1] * 1e-3 * G0, rel=1e-15)
        assert imu.gyro.random_walk == pytest.approx(v[2] * math.pi / 180 / 60, rel=1e-15)
        assert gps.sigma_h_m == v[3] and gps.cocom == "or"
        assert cfg.seed == v[4] and 0 <= cfg.seed <= NAV_SEED_MAX
        seeds.append(cfg.seed)
    assert len(set(seeds)) == 4
    text = NAV_DISP.read_text().replace('seed = "per_run"', 'seed = "file"')
    c_file = load_campaign(NAV_FLIGHT, _disp(tmp_path, text))
    assert np.array_equal(draw(c_file, 2), draw(c, 2)[:4])
    flight = dispersed_flight(c_file, draw(c_file, 2), tmp_path)
    assert flight["gnc"]["navigation"]["seed"] == 1  # the file's


def test_navigation_outputs_are_columns_of_a_navigated_launcher():
    """Regression: a launcher on the INS adds the navigation errors at insertion to its
    outputs; a true-state launcher's columns are what they were."""
    c = load_campaign(NAV_FLIGHT, NAV_DISP)
    cols = output_columns(c.kind, c.flight)
    assert cols[-len(NAV_OUTPUTS) :] == NAV_OUTPUTS
    import tomllib

    plain = tomllib.loads(SEED_FLIGHT.read_text())
    assert not set(NAV_OUTPUTS) & set(output_columns("launcher", plain))


@pytest.mark.parametrize(
    ("flight", "text", "match"),
    [
        (NAV_FLIGHT, 'key = "gnc.navigation.imu.gyro_bias_turnon_deg_h"',
         "did you mean gnc.navigation.imu.gyro_bias_turn_on_deg_h"),
        (SEED_FLIGHT, 'key = "gnc.navigation.imu.gyro_bias_turn_on_deg_h"',
         "navigates on the true state"),
        (NAV_FLIGHT, 'key = "gnc.navigation.magnetometer.noise_nt"',
         "did you mean gnc.navigation.magnetometer.noise_nT"),
    ],
)  # fmt: skip
def test_bad_navigation_dispersions_are_named(tmp_path, flight, text, match):
    """Bad input: a misspelt sensor key is named with the closest valid one; a sensor key
    of a flight that navigates on the true state is refused (it would change nothing)."""
    d = _disp(tmp_path, f'[[dispersion]]\n{text}\ndistribution = "normal"\nstd = 0.1\n')
    with pytest.raises(ConfigError, match=match) as exc:
        load_campaign(flight, d)
    assert "dispersion[0].key" in str(exc.value)


def test_per_run_seed_needs_the_ins(tmp_path):
    """Bad input: ``[navigation] seed = "per_run"`` on a true-state flight is an error
    naming the key; an unknown value is refused by the schema."""
    d = _disp(tmp_path, '[navigation]\nseed = "per_run"\n')
    with pytest.raises(ConfigError, match=r"navigation\.seed = 'per_run': needs a launcher"):
        load_campaign(SEED_FLIGHT, d)
    d = _disp(tmp_path, '[navigation]\nseed = "random"\n')
    with pytest.raises(ConfigError, match=r"navigation\.seed"):
        load_campaign(NAV_FLIGHT, d)
    # the per-run seed alone is a campaign (independent units of the same datasheet)
    d = _disp(tmp_path, '[navigation]\nseed = "per_run"\n')
    assert load_campaign(NAV_FLIGHT, d).columns == ("in.gnc.navigation.seed",)


@pytest.mark.slow
def test_small_navigation_campaign_writes_sensor_draws_and_errors(tmp_path):
    """Regression, slow (two Table-1 ascents on the HG1700 + COTS GPS, about 40 s of CPU):
    the Parquet table has the drawn sensor values and the per-run seed as inputs and the
    navigation errors at insertion as outputs; the two units' errors differ (independent
    seeds) and each is inside its filter's 3-sigma norm."""
    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.runner import run_campaign

    res = run_campaign(NAV_FLIGHT, NAV_DISP, 2, tmp_path / "mc", workers=1, progress=False)
    t = pq.read_table(res.table_path).to_pydict()
    assert t["run"] == [0, 1]
    c = load_campaign(NAV_FLIGHT, NAV_DISP)
    for i in range(2):
        assert [t[col][i] for col in c.columns] == draw(c, i).tolist()
    e, s3 = t["nav_position_error_m"], t["nav_position_3sigma_m"]
    assert all(0.0 < a <= b for a, b in zip(e, s3, strict=True))
    assert e[0] != e[1]
