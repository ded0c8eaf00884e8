"""The compiled strapdown step (hylaunch.gnc.navigation._kernels) against its Python
reference (hylaunch.gnc.navigation.ins.strapdown_step), and the filter's use of it."""

from __future__ import annotations

import numpy as np

from hylaunch.earth import WGS84, make_gravity
from hylaunch.gnc.navigation._kernels import strapdown_zonal
from hylaunch.gnc.navigation._rot import qnormalize
from hylaunch.gnc.navigation.ins import strapdown_step


def test_compiled_strapdown_is_the_python_step_bit_for_bit():
    """Invariant (reference implementation): on 2000 random states, increments and
    intervals (positions 6300-7000 km, speeds to km/s, rotation increments from 1e-10 rad,
    below the series switch of the rotation vector, to 0.1 rad) under the J2 and the
    point-mass models, the compiled step returns exactly the Python step's position,
    velocity, attitude and velocity increment, and exactly the gravitation at the new
    position (the same operations in the same order: no tolerance)."""
    rng = np.random.default_rng(7)
    for name in ("j2", "point-mass"):
        g = make_gravity(name, WGS84)
        for _ in range(1000):
            r = rng.standard_normal(3)
            r *= rng.uniform(6.3e6, 7.0e6) / np.linalg.norm(r)
            v = 3000.0 * rng.standard_normal(3)
            q = qnormalize(rng.standard_normal(4))
            dth = rng.standard_normal(3) * 10.0 ** rng.uniform(-10.0, -1.0)
            dv = rng.uniform(0.0, 1.0) * rng.standard_normal(3)
            dt = float(rng.choice([0.01, 0.1, 0.0123]))
            r1, v1, q1, dv_i = strapdown_step(r, v, q, dth, dv, dt, g)
            o = strapdown_zonal(*r.tolist(), *v.tolist(), *q.tolist(), *dth.tolist(),
                                *dv.tolist(), dt, g.gm, g.a, g.j2, g.j3, g.j4)  # fmt: skip
            assert o[0:3] == tuple(r1.tolist()) and o[3:6] == tuple(v1.tolist())
            assert o[6:10] == tuple(q1.tolist()) and o[10:13] == tuple(dv_i.tolist())
            assert o[13:16] == tuple(g.accel_s(*r1.tolist()))


def test_filter_propagation_uses_the_compiled_step_for_zonal_gravity():
    """Invariant: the filter takes the compiled path for a zonal model and its nominal
    state after 200 samples is the Python reference's exactly (the reference forced by
    hiding the model's zonal type)."""
    from hylaunch.gnc.navigation.ekf import ErrorStateEKF, FilterSpec
    from hylaunch.gnc.navigation.imu_presets import hg1700
    from hylaunch.gnc.navigation.sensors import ImuSample

    g = make_gravity("j2", WGS84)

    class _Other:  # the same field, not a ZonalGravity: the Python path
        gm = g.gm

        def accel_s(self, x, y, z):
            return g.accel_s(x, y, z)

    fs = FilterSpec.from_imu(hg1700(), cov_every=10)
    r0, v0 = np.array([6.778e6, 0.0, 0.0]), np.array([0.0, 7668.0, 0.0])
    q0 = qnormalize(np.array([0.9, 0.1, -0.2, 0.3]))
    filters = [ErrorStateEKF(fs, m, 0.0, r0, v0, q0, fs.initial_variances()) for m in (g, _Other())]
    assert filters[0]._zonal is not None and filters[1]._zonal is None
    rng = np.random.default_rng(3)
    for k in range(1, 201):
        s = ImuSample(0.01 * k, 0.01, 1e-3 * rng.standard_normal(3), 0.1 * rng.standard_normal(3))
        for f in filters:
            f.propagate(s)
    a, b = filters
    assert np.array_equal(a.r, b.r) and np.array_equal(a.v, b.v) and np.array_equal(a.q, b.q)
    assert np.array_equal(a.a_I, b.a_I) and np.array_equal(a.P, b.P)


def test_compiled_triad_measurement_is_the_reference_bit_for_bit():
    """Invariant (reference implementation): for every preset (all error terms: range,
    scale factor and non-linearity, misalignment, g-sensitivity, turn-on and Gauss-Markov
    bias, random walk, quantisation), 3000 increments from 1e-8 to 3 rad and to 30 m/s,
    at two intervals: the compiled measurement equals the Python reference's output, in-run
    bias and quantisation remainder exactly (two units of the same seed, one measured each
    way)."""
    from hylaunch.gnc.navigation.imu_presets import IMU_PRESETS
    from hylaunch.gnc.navigation.sensors import Imu

    g = make_gravity("j2", WGS84)
    for fn in IMU_PRESETS.values():
        spec = fn(100.0)
        a, b = Imu(spec, g, seed=3), Imu(spec, g, seed=3)
        rng = np.random.default_rng(5)
        for k in range(3000):
            dt = 0.01 if k % 7 else 0.1
            dth = rng.standard_normal(3) * 10.0 ** rng.uniform(-8.0, 0.5)
            dv = rng.standard_normal(3) * 10.0 ** rng.uniform(-4.0, 1.5)
            s = a.measure(0.01 * k, dt, dth, dv)
            dv_ref = b._accel.measure_reference(dv, dt)
            dth_ref = b._gyro.measure_reference(dth, dt, b.g_matrix @ dv)
            assert np.array_equal(s.dv_B, dv_ref) and np.array_equal(s.dtheta_B, dth_ref)
            for ta, tb in ((a._gyro, b._gyro), (a._accel, b._accel)):
                assert np.array_equal(ta.b_run, tb.b_run) and np.array_equal(ta.carry, tb.carry)


def test_compiled_increments_are_the_reference_bit_for_bit():
    """Invariant (reference implementation): on 3000 random pairs of plant states (rotation
    increments from 1e-13 rad, below the small-angle switch, to 0.3 rad; either sign of the
    quaternion) the compiled increments equal :func:`.sensors.ideal_increments` exactly, and
    an IMU on a zonal model takes the compiled path."""
    from hylaunch.gnc.navigation._kernels import increments_zonal
    from hylaunch.gnc.navigation._rot import qmul, rotvec_quat
    from hylaunch.gnc.navigation.imu_presets import hg1700
    from hylaunch.gnc.navigation.sensors import Imu, ideal_increments

    g = make_gravity("j2", WGS84)
    assert Imu(hg1700(), g, seed=1)._zonal is not None
    rng = np.random.default_rng(2)
    for _ in range(3000):
        r = rng.standard_normal(3)
        r *= rng.uniform(6.3e6, 7.0e6) / np.linalg.norm(r)
        v = 3000.0 * rng.standard_normal(3)
        q = qnormalize(rng.standard_normal(4))
        dt = float(rng.choice([0.01, 0.1]))
        q1 = qnormalize(
            qmul(q, rotvec_quat(rng.standard_normal(3) * 10.0 ** rng.uniform(-13, -0.5)))
        )
        q1 = -q1 if rng.uniform() < 0.3 else q1
        x0 = np.concatenate([r, v, q, rng.standard_normal(3), [100.0]])
        x1 = np.concatenate([r + v * dt, v + rng.standard_normal(3), q1, np.zeros(3), [99.0]])
        a = ideal_increments(0.0, x0, dt, x1, g)
        b = increments_zonal(x0, x1, dt, g.gm, g.a, g.j2, g.j3, g.j4)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
