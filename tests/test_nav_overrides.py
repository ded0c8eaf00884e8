"""Numeric sensor overrides of ``[gnc.navigation]`` (hylaunch.gnc.navigation.sensor_keys and
.file_schema): the keys reach the sensors the flight loop builds, an override shows in the
free-inertial error as its closed form says, a file without overrides flies the preset
exactly, and bad keys or values are one-line errors naming the key path."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from hylaunch.cases.launcher import validate_launcher
from hylaunch.earth import WGS84, make_gravity
from hylaunch.errors import ConfigError, InputError
from hylaunch.gnc.navigation import _rot
from hylaunch.gnc.navigation import sensor_keys as sk
from hylaunch.gnc.navigation.imu_presets import DEG_H, G0, imu_preset
from hylaunch.gnc.navigation.ins import integrate
from hylaunch.gnc.navigation.loop import NavigationConfig
from hylaunch.gnc.navigation.sensors import Imu
from hylaunch.gnc.navigation.truth import PadStatic, samples_from_motion

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"
J2 = make_gravity("j2", WGS84)

#: every IMU error term set to zero except those a test sets
ZERO_IMU = {
    k.name: 0.0
    for k in sk.IMU_KEYS
    if not k.low_open  # the strictly positive ones (tau, range) keep the preset's
}


def _case(nav: dict):
    data = tomllib.loads(SEED.read_text())
    data["gnc"]["navigation"] = nav
    return validate_launcher(data, SEED)


def _gyro_ramp(bias_deg_h: float, seed: int = 5):
    """(attitude error [rad] after 60 s free-inertial, drawn gyro bias [rad/s]) of the
    HG1700 preset with every error term overridden to zero but the gyro turn-on bias."""
    cfg = NavigationConfig(
        "ins", "hg1700", ("gps",),
        imu_overrides={**ZERO_IMU, "gyro_bias_turn_on_deg_h": bias_deg_h}.items(),
    )  # fmt: skip
    spec = cfg.sensor_specs()["imu"]
    imu = Imu(spec, J2, seed=seed)
    _, b_g = imu.true_biases()
    pad = PadStatic(math.radians(30.0), 0.0, 0.0, (1.0, 0.2, 0.0), WGS84, J2)
    t_end = 60.0
    s = samples_from_motion(pad, J2, 0.0, t_end, 100.0, imu)
    _, _, _, qs = integrate(pad.r_I(0), pad.v_I(0), pad.q_BI(0), s, J2)
    return _rot.attitude_error_I(pad.q_BI(t_end), qs[-1]), b_g


def test_gyro_bias_override_sets_the_free_inertial_attitude_ramp():
    """Closed form: with every other term zero, the free-inertial attitude error is the
    ramp |b_g| t of the drawn turn-on bias (tolerance 1e-3 relative: second-order terms
    phi^2 of a 3 mrad error, and the Earth-rate coupling over 60 s); the bias is drawn at
    the overridden sigma (seed fixed: the same unit normal draws), so 20 deg/h gives
    exactly twice the 10 deg/h bias and ramp (1e-9: the ramp is linear in the bias to
    the second-order terms, 1e-6 of 3 mrad)."""
    phi10, b10 = _gyro_ramp(10.0)
    phi20, b20 = _gyro_ramp(20.0)
    assert np.array_equal(b20, 2.0 * b10)
    # the drawn bias is that sigma times unit normal draws: of the order of 10 deg/h
    assert 0.1 * 10 * DEG_H < np.linalg.norm(b10) / math.sqrt(3) < 3.0 * 10 * DEG_H
    assert np.linalg.norm(phi10) == pytest.approx(np.linalg.norm(b10) * 60.0, rel=1e-3)
    assert np.linalg.norm(phi20) == pytest.approx(2.0 * np.linalg.norm(phi10), rel=1e-6)


def test_overrides_reach_the_flight_loop_sensors():
    """Invariant: the keys of a launcher file reach the sensors the flight software builds
    (the IMU and its filter, the GPS receiver, the magnetometer and its filter sigma, the
    radio altimeter), in SI: deg/h, mg, ppm, deg/s, nT and percent converted."""
    from hylaunch.gnc.flight_software import FlightSoftware

    nav = {
        "mode": "ins",
        "aids": ["magnetometer", "radio_altimeter"],
        "imu": {"preset": "crossbow", "gyro_bias_instability_deg_h": 5.0,
                "accel_bias_turn_on_mg": 2.0, "accel_scale_factor_ppm": 50.0,
                "gyro_range_deg_s": 400.0, "latency_s": 0.0},
        "magnetometer": {"noise_nT": 400.0, "hard_iron_nT": 300.0},
        "radio_altimeter": {"max_range_m": 3000.0, "sigma_percent": 2.0},
    }  # fmt: skip
    case = _case(nav)
    cfg = case.plan.gnc.navigation
    fsw = FlightSoftware(case.plan.gnc, case.environment)
    lp = fsw.nav_loop
    g, a = lp.spec.gyro, lp.spec.accel
    assert g.bias_instability == 5.0 * DEG_H and a.bias_turn_on == 2.0e-3 * G0
    assert a.scale_factor == pytest.approx(50e-6, rel=1e-15) and g.range == pytest.approx(
        math.radians(400.0), rel=1e-15
    )
    assert lp.spec.latency_s == 0.0 and lp.imu.spec is lp.spec
    # untouched terms keep the preset's
    pre = imu_preset("crossbow-700ca")
    assert g.bias_turn_on == pre.gyro.bias_turn_on and a.random_walk == pre.accel.random_walk
    mag, alt = lp.aids
    assert mag.spec.noise_T == pytest.approx(400e-9) and mag.spec.hard_iron_T == pytest.approx(
        300e-9
    )
    assert alt.spec.max_range_m == 3000.0 and alt.spec.sigma_frac == 0.02
    # the filter's magnetometer sigma: the unmodelled 283 nT and the sensor's terms in
    # quadrature: sqrt(283^2 + 400^2 + 300^2) = 574 nT (closed form)
    assert lp.mag_sigma_T == pytest.approx(math.sqrt(300e-9**2 - 100e-9**2 + 400e-9**2 + 300e-9**2))
    p = cfg.sensor_parameters()
    assert p["imu"]["gyro_bias_instability_deg_h"] == 5.0
    assert p["imu"]["gyro_bias_turn_on_deg_h"] == 20.0  # the preset's
    assert p["magnetometer"]["filter_sigma_nT"] == pytest.approx(574.5, abs=0.1)
    assert p["radio_altimeter"]["sigma_percent"] == 2.0 and "gps" not in p
    assert cfg.label == "ins+ekf (crossbow, magnetometer+radio_altimeter)"


def test_no_override_flies_the_preset_exactly():
    """Regression: without overrides (``imu = "hg1700"`` or the table with the preset
    alone) the flight's sensors are the preset's and the aids' defaults, field for field
    (so every flight of a file without the new keys is the one it was), and the
    magnetometer's filter sigma is the 300 nT it was."""
    for imu in ("hg1700", {"preset": "hg1700"}):
        cfg = _case(
            {"mode": "ins", "imu": imu, "aids": ["gps", "magnetometer"]}
        ).plan.gnc.navigation
        specs = cfg.sensor_specs()
        assert specs["imu"] == imu_preset("hg1700")
        assert cfg.imu_overrides == () and cfg.gps_overrides == ()
        assert cfg.sensor_parameters()["magnetometer"]["filter_sigma_nT"] == pytest.approx(300.0)
    # an override equal to the preset's value builds the same float
    cfg = NavigationConfig("ins", "hg1700", imu_overrides=(("gyro_bias_turn_on_deg_h", 1.0),))
    assert cfg.sensor_specs()["imu"].gyro == imu_preset("hg1700").gyro


@pytest.mark.parametrize(
    ("nav", "key", "text"),
    [
        ({"imu": {"gyro_arw_deg_sqrt_h": -0.1}}, "gnc.navigation.imu.gyro_arw_deg_sqrt_h",
         "[0, 100]"),
        ({"imu": {"gyro_bias_turnon_deg_h": 1.0}}, "gnc.navigation.imu.gyro_bias_turnon_deg_h",
         "did you mean gyro_bias_turn_on_deg_h"),
        ({"imu": {"preset": "ln200"}}, "gnc.navigation.imu.preset", "hg1700"),
        ({"imu": "ln200"}, "gnc.navigation.imu", "hg1700"),
        ({"imu": {"accel_bias_tau_s": 0.0}}, "gnc.navigation.imu.accel_bias_tau_s", "(0, 1e+07]"),
        ({"gps": {"sigma_horizontal_m": 0.0}}, "gnc.navigation.gps.sigma_horizontal_m",
         "(0, 10000]"),
        ({"gps": {"sigma_velocity_m_s": "0.1"}}, "gnc.navigation.gps.sigma_velocity_m_s", ""),
        ({"magnetometer": {"noise_nT": -5.0}}, "gnc.navigation.magnetometer.noise_nT",
         "[0, 100000]"),
        ({"radio_altimeter": {"beam_half_angle_deg": 95.0}},
         "gnc.navigation.radio_altimeter.beam_half_angle_deg", "(0, 89]"),
        ({"radio_altimeter": {"range_m": 10.0}}, "gnc.navigation.radio_altimeter.range_m",
         "max_range_m"),
    ],
)  # fmt: skip
def test_bad_sensor_keys_are_one_line_errors(nav, key, text):
    """Bad input: one line naming the key path, the value and the valid range (or the
    closest valid key)."""
    with pytest.raises(ConfigError) as exc:
        _case({"mode": "ins", **nav})
    msg = str(exc.value)
    assert key in msg and text in msg and "\n" not in msg


def test_python_config_checks_the_same_keys():
    """Bad input, Python API: :class:`NavigationConfig` refuses what the file refuses, with
    the key path and the range."""
    with pytest.raises(InputError, match=r"gnc\.navigation\.imu\.accel_vrw_m_s_sqrt_h = -1"):
        NavigationConfig("ins", imu_overrides=(("accel_vrw_m_s_sqrt_h", -1.0),))
    with pytest.raises(InputError, match="unknown key; did you mean noise_nT"):
        NavigationConfig("ins", magnetometer_overrides=(("noise_nt", 1.0),))
    with pytest.raises(InputError, match=r"gnc\.navigation\.gps\.rate_hz = 0.0: must be in \(0"):
        NavigationConfig("ins", gps_overrides=(("rate_hz", 0.0),))
