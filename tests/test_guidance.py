"""Guidance laws and the ideal attitude loop (hylaunch.gnc)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hylaunch.analysis.orbit import elements_from_state
from hylaunch.dynamics._kernels import body_rates
from hylaunch.dynamics.model import MassProperties
from hylaunch.errors import InputError
from hylaunch.gnc import IdealAttitudeLoop, LinearTangent, attitude_error, launch_azimuth
from hylaunch.gnc.attitude import body_axes_I, commanded_axes

TOL_ANGLE = 1e-12  # [rad] round-off of closed-form angle relations


@pytest.mark.parametrize("inc_deg, lat_deg", [(45.0, 44.34), (51.6, 28.5), (97.5, 5.2)])
def test_azimuth_gives_inclination(inc_deg, lat_deg):
    """Closed form / invariant: an inertial velocity along the inertial azimuth at the site
    has the target inclination (elements recomputed by the orbit module), and the
    Earth-relative azimuth plus the site's eastward speed gives that inertial velocity."""
    lat, inc = math.radians(lat_deg), math.radians(inc_deg)
    v, v_eq = 7668.6, 465.1
    beta_r = launch_azimuth(inc, lat, v, v_eq)
    # Earth-relative velocity of speed u along beta_r, with u such that the inertial speed is v
    beta_i = math.asin(math.cos(inc) / math.cos(lat))
    north_i, east_i = v * math.cos(beta_i), v * math.sin(beta_i)
    assert math.atan2(east_i - v_eq * math.cos(lat), north_i) % (2 * math.pi) == pytest.approx(
        beta_r, abs=TOL_ANGLE
    )
    r = 6.778e6 * np.array([math.cos(lat), 0.0, math.sin(lat)])
    north = np.array([-math.sin(lat), 0.0, math.cos(lat)])
    east = np.array([0.0, 1.0, 0.0])
    el = elements_from_state(r, north_i * north + east_i * east)
    assert math.degrees(el.i_rad) == pytest.approx(inc_deg, abs=1e-9)


def test_azimuth_no_rotation_and_unreachable():
    """Closed form: without Earth rotation the azimuth is asin(cos i / cos lat); due east
    from the equator for i = 0. An inclination below the latitude is refused."""
    lat, inc = math.radians(30.0), math.radians(60.0)
    az = launch_azimuth(inc, lat, 7800.0, 0.0)
    assert az == pytest.approx(math.asin(math.cos(inc) / math.cos(lat)), abs=TOL_ANGLE)
    assert math.degrees(launch_azimuth(0.0, 0.0, 7800.0)) == pytest.approx(90.0, abs=1e-12)
    with pytest.raises(InputError, match="not reachable"):
        launch_azimuth(math.radians(20.0), math.radians(40.0), 7800.0)


def test_linear_tangent_law():
    """Closed form: tan(theta) is linear in time between t0 and tf; the rate matches the
    derivative of atan(tan theta(t)) (central difference, h = 1e-4 s)."""
    law = LinearTangent(math.radians(40.0), math.radians(-5.0), 100.0, 300.0)
    ts = np.linspace(100.0, 300.0, 11)
    tans = [math.tan(law.pitch(t)[0]) for t in ts]
    assert np.allclose(np.diff(tans, 2), 0.0, atol=1e-12)
    assert law.pitch(100.0)[0] == pytest.approx(math.radians(40.0), abs=TOL_ANGLE)
    assert law.pitch(400.0)[0] == pytest.approx(math.radians(-5.0), abs=TOL_ANGLE)
    t, h = 170.0, 1e-4
    fd = (law.pitch(t + h)[0] - law.pitch(t - h)[0]) / (2 * h)
    assert law.pitch(t)[1] == pytest.approx(fd, rel=1e-7)


def _axes_about_y(angle):
    c, s = math.cos(angle), math.sin(angle)
    # body axes of a rotation by +angle about the commanded y axis (frame = identity)
    return ((c, 0.0, -s), (0.0, 1.0, 0.0), (s, 0.0, c))


def test_attitude_error_single_axis():
    """Closed form: a body turned by eps about the commanded y axis has the error
    (0, sin eps, 0) (the skew part of C_BC)."""
    ident = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    for eps in (1e-4, 0.05, 0.5):
        e = attitude_error(_axes_about_y(eps), ident)
        assert e == pytest.approx((0.0, math.sin(eps), 0.0), abs=1e-15)


def test_ideal_loop_inverts_the_core_euler_equation():
    """Invariant: the moment of the ideal loop fed to the core's variable-mass Euler
    equation (compiled kernel) gives exactly the demanded angular acceleration
    -wn^2 phi - 2 zeta wn (omega - omega_cmd), with a full inertia tensor, an inertia rate
    and jet damping."""
    loop = IdealAttitudeLoop(6.0, 0.7)
    q = np.array([0.9, 0.1, -0.3, 0.2])
    q = q / np.linalg.norm(q)
    x = np.zeros(14)
    x[6:10] = q
    x[10:13] = (0.02, -0.05, 0.03)
    inertia = ((30.0, 0.4, -0.2), (0.4, 900.0, 1.5), (-0.2, 1.5, 880.0))
    rate = ((-0.3, 0.0, 0.0), (0.0, -9.0, 0.0), (0.0, 0.0, -8.5))
    mp = MassProperties((-3.0, 0.01, 0.0), inertia, rate, 12.0, (-6.5, 0.0, 0.02))
    d = (0.3, 0.9, 0.1)
    d = tuple(np.array(d) / np.linalg.norm(d))
    s = (0.0, 0.0, 1.0)
    w_cmd = (0.001, -0.002, 0.0005)
    moment, err = loop.total_moment(x, mp, d, s, w_cmd)
    b = body_axes_I(*q)
    wc_b = np.array(b) @ np.array(w_cmd)
    assert err == pytest.approx(attitude_error(b, commanded_axes(d, s)), abs=1e-15)
    want = -36.0 * np.array(err) - 2 * 0.7 * 6.0 * (x[10:13] - wc_b)
    flat_i = [v for row in inertia for v in row]
    flat_d = [v for row in rate for v in row]
    e = np.array(mp.nozzle_exit_B) - np.array(mp.cg_B)
    got = body_rates(*x[10:13], *flat_i, *flat_d, mp.mdot_kg_s, *e, *moment)
    assert np.array(got[:3]) == pytest.approx(want, rel=1e-10, abs=1e-13)


def test_loop_rejects_bad_gains():
    """Input: a non-positive natural frequency is an InputError naming the key."""
    with pytest.raises(InputError, match="natural_frequency"):
        IdealAttitudeLoop(0.0, 0.9)


def test_pitch_table_interpolates_and_holds():
    """Closed form: linear interpolation between the nodes, the slope as the rate, held
    (rate 0) outside the table; a non-increasing time column is an InputError."""
    from hylaunch.gnc import PitchTable

    tab = PitchTable((0.0, 10.0, 30.0), (0.5, 0.3, 0.1))
    assert tab.pitch(5.0) == pytest.approx((0.4, -0.02), abs=1e-15)
    assert tab.pitch(20.0) == pytest.approx((0.2, -0.01), abs=1e-15)
    assert tab.pitch(-1.0) == (0.5, 0.0) and tab.pitch(40.0) == (0.1, 0.0)
    with pytest.raises(InputError, match="must increase"):
        PitchTable((0.0, 0.0), (0.1, 0.2))


@pytest.mark.parametrize("lat_deg, inc_deg", [(44.3, 45.0), (10.0, 51.6), (-30.0, 97.0)])
def test_target_plane_contains_r_with_the_inclination(lat_deg, inc_deg):
    """Closed form: the target-plane normal is perpendicular to the position, has
    cos(i) as its z component, and of the two nodes the one along the motion is kept."""
    from hylaunch.gnc.guidance import TargetPlane

    lat = math.radians(lat_deg)
    x = np.zeros(14)
    x[0:3] = 6.8e6 * np.array([math.cos(lat) * math.cos(0.7), math.cos(lat) * math.sin(0.7),
                               math.sin(lat)])  # fmt: skip
    east = np.array([-math.sin(0.7), math.cos(0.7), 0.0])
    north = np.array([-math.sin(lat) * math.cos(0.7), -math.sin(lat) * math.sin(0.7),
                      math.cos(lat)])  # fmt: skip
    x[3:6] = 7000.0 * (east if inc_deg < 90.0 else north)  # a retrograde plane moves west
    n = np.array(TargetPlane(math.radians(inc_deg)).normal(x))
    assert abs(n @ x[0:3]) < 1e-6 * 6.8e6
    assert n[2] == pytest.approx(math.cos(math.radians(inc_deg)), abs=1e-12)
    assert np.cross(n, x[0:3]) @ x[3:6] > 0.0


def _fc(v_ned, alt_m=1000.0, wind_ned=(0.0, 0.0, 0.0), lat=0.7, lon=0.5, phase="stage1"):
    """The flight conditions PathTracking reads (a stand-in for dynamics.model.FlightConditions)."""
    from types import SimpleNamespace

    return SimpleNamespace(v_ned=v_ned, wind_ned=wind_ned, alt_m=alt_m, lat_rad=lat, lon_rad=lon,
                           phase=phase)  # fmt: skip


def _tracking(tau=5.0, cap_deg=10.0, gamma_deg=(90.0, 60.0)):
    from hylaunch.gnc.guidance import LiftoffProgram, PathTracking, ReferencePath

    prog = LiftoffProgram(0.7, 0.5, math.radians(80.0), vertical_s=10.0, kick_s=4.0)
    path = ReferencePath((0.0, 2000.0), tuple(math.radians(g) for g in gamma_deg))
    return PathTracking(prog, path, tau, math.radians(cap_deg))


def _launch_plane_angles(law, t, d, fc, omega):
    """(angle above the horizontal in the launch plane, cross-range angle) of d_I [rad]."""
    from hylaunch.gnc.guidance import local_axes

    up, fwd, stb = local_axes(t, fc.lat_rad, fc.lon_rad, law.program.azimuth_rad, omega)
    a, b, c = (sum(d[i] * e[i] for i in range(3)) for e in (fwd, stb, up))
    return math.atan2(c, a), math.asin(b)


def test_reference_path_from_samples_and_interpolation():
    """Closed form: the flight-path angle of an NED velocity in the launch plane (azimuth
    80 deg), past the vertical when it leans up-range; slow and non-climbing samples are left
    out; linear interpolation in altitude, the first value below, None above the end."""
    from hylaunch.gnc.guidance import ReferencePath, path_from_samples

    az = math.radians(80.0)
    g = np.radians([90.0, 89.0, 95.0, 70.0])
    fwd = np.cos(g) * 100.0
    up = np.sin(g) * 100.0
    v_ned = [(f * math.cos(az), f * math.sin(az), -u) for f, u in zip(fwd, up, strict=True)]
    alts = [10.0, 100.0, 90.0, 500.0]  # the third sample does not climb above the second
    v_ned = [(0.0, 0.0, -0.5), *v_ned[1:]]  # the first one is too slow
    path = path_from_samples(alts, v_ned, az)
    assert path.alt_m == (100.0, 500.0)
    assert path.gamma_rad == pytest.approx((g[1], g[3]), abs=TOL_ANGLE)
    assert path.gamma(300.0) == pytest.approx(0.5 * (g[1] + g[3]), abs=TOL_ANGLE)
    assert path.gamma(0.0) == pytest.approx(g[1], abs=TOL_ANGLE)
    assert path.gamma(501.0) is None
    g_back = path_from_samples([1.0, 2.0], [(-1.0 * math.cos(az), -math.sin(az), -10.0)] * 2, az)
    assert math.degrees(g_back.gamma_rad[0]) > 90.0
    with pytest.raises(InputError, match="increase"):
        ReferencePath((0.0, 0.0), (1.0, 1.0))
    # the thrust axis: its angle in the launch plane (a kick leads the velocity); none given:
    # along the velocity
    assert path.pitch(300.0) == path.gamma(300.0)
    th = np.radians([90.0, 88.0, 93.0, 69.0])
    body = [(math.cos(a) * math.cos(az), math.cos(a) * math.sin(az), -math.sin(a)) for a in th]
    led = path_from_samples(alts, v_ned, az, body)
    assert led.pitch(300.0) == pytest.approx(0.5 * (th[1] + th[3]), abs=TOL_ANGLE)
    assert led.gamma(300.0) == pytest.approx(path.gamma(300.0), abs=TOL_ANGLE)


def test_path_tracking_command_is_the_first_order_law():
    """Closed form: on the reference the command is the reference direction; with a
    flight-path error dg (in the launch plane, or cross-range) the command leans from the
    reference by atan(K sin dg ...) with K = V / (g0 tau), i.e. K dg to first order; the
    lean is capped at the largest correction; the air-relative velocity is the one tracked;
    before the end of the vertical rise (and on the rail) the program's command."""
    from hylaunch.gnc.guidance import G0

    law = _tracking()
    omega, t, az = 7.292e-5, 30.0, math.radians(80.0)
    g_ref = math.radians(75.0)  # at 1000 m on the path (90 -> 60 deg over 2000 m)
    v = 150.0
    k = v / (G0 * 5.0)

    def ned(gam, cross=0.0, speed=v):
        """NED velocity at gam in the launch plane, tilted by ``cross`` out of it."""
        c = speed * math.cos(cross)
        f, s, u = c * math.cos(gam), speed * math.sin(cross), c * math.sin(gam)
        return (f * math.cos(az) - s * math.sin(az), f * math.sin(az) + s * math.cos(az), -u)

    fc = _fc(ned(g_ref))
    d, _, w = law.command(t, None, fc, omega)
    th, cr = _launch_plane_angles(law, t, d, fc, omega)
    assert th == pytest.approx(g_ref, abs=1e-12) and cr == pytest.approx(0.0, abs=1e-12)
    assert w == (0.0, 0.0, 0.0)
    dg = math.radians(0.5)
    fc = _fc(ned(g_ref - dg))
    th, cr = _launch_plane_angles(law, t, law.command(t, None, fc, omega)[0], fc, omega)
    # u_ref + K (u_ref - v_hat): the lean from u_ref is atan(K sin dg / (1 + K (1 - cos dg)))
    lean = math.atan(k * math.sin(dg) / (1.0 + k * (1.0 - math.cos(dg))))
    assert th - g_ref == pytest.approx(lean, abs=1e-12)
    assert lean == pytest.approx(k * dg, rel=0.01)  # first order
    fc = _fc(ned(g_ref, cross=dg))
    th, cr = _launch_plane_angles(law, t, law.command(t, None, fc, omega)[0], fc, omega)
    assert th == pytest.approx(g_ref, abs=1e-12)
    assert cr == pytest.approx(-math.atan(k * math.sin(dg) / (1.0 + k * (1.0 - math.cos(dg)))),
                               abs=1e-12)  # fmt: skip
    fc = _fc(ned(g_ref - math.radians(5.0)))  # K * 5 deg > 10 deg: capped
    th, _ = _launch_plane_angles(law, t, law.command(t, None, fc, omega)[0], fc, omega)
    assert th - g_ref == pytest.approx(math.radians(10.0), abs=1e-12)
    # a wind: the air-relative velocity on the reference gives no correction
    wind = (5.0, -3.0, 0.0)
    v_air = ned(g_ref)
    fc = _fc(tuple(v_air[i] + wind[i] for i in range(3)), wind_ned=wind)
    th, cr = _launch_plane_angles(law, t, law.command(t, None, fc, omega)[0], fc, omega)
    assert th == pytest.approx(g_ref, abs=1e-12) and cr == pytest.approx(0.0, abs=1e-12)
    # the vertical rise and the rail: the program
    for tt, phase in ((5.0, "stage1"), (30.0, "rail")):
        fc = _fc(ned(g_ref - dg), phase=phase)
        assert law.command(tt, None, fc, omega) == law.program.command(tt, None, fc, omega)


def test_path_tracking_error_decays_with_its_time_constant():
    """Closed form: point mass over a flat Earth in uniform gravity, thrust acceleration a
    constant, V dgamma/dt = a sin(theta - gamma) - g cos(gamma), dV/dt = a cos(theta - gamma)
    - g sin(gamma) (Wiesel, ch. 9), theta from the law. The reference is the gravity turn
    (theta = gamma) from gamma = 80 deg at 50 m/s; the vehicle starts 2 deg low. To first
    order the error decays as de/dt = -(a / (g0 tau) + (a - g sin gamma) / V) e (the law's
    docstring): over two time constants g0 tau / a the flown error is that exponential
    integrated along the flight within 5 % (second order in e, and the reference read at
    the flown altitude), it stays of one sign, and without the law (a gravity turn) the
    error does not decay as fast (it is 3 times larger at the end)."""
    from scipy.integrate import solve_ivp

    from hylaunch.gnc.guidance import G0, ReferencePath

    a, g, tau = 1.5 * G0, G0, 4.0

    def turn(t, y):
        gam, v, _ = y
        return [-g * math.cos(gam) / v, a - g * math.sin(gam), v * math.sin(gam)]

    ref = solve_ivp(turn, (0.0, 60.0), [math.radians(80.0), 50.0, 0.0], rtol=1e-10, atol=1e-10,
                    dense_output=True)  # fmt: skip
    ts = np.linspace(0.0, 60.0, 6001)
    gam_r, _, h_r = ref.sol(ts)
    climbing = gam_r > 0.05  # the path while it climbs (h increasing)
    path = ReferencePath(tuple(h_r[climbing][1:]), tuple(gam_r[climbing][1:]))

    def flown(k_on):
        def rhs(t, y):
            gam, v, h, _ = y
            gr = path.gamma(max(h, path.alt_m[0]))
            k = k_on * v / (G0 * tau)
            # the law's command in the plane: u_ref + K (u_ref - v_hat)
            cx = math.cos(gr) + k * (math.cos(gr) - math.cos(gam))
            cz = math.sin(gr) + k * (math.sin(gr) - math.sin(gam))
            th = math.atan2(cz, cx) if k_on else gam
            rate = a / (G0 * tau) + (a - g * math.sin(gam)) / v  # the first-order decay
            dgam = (a * math.sin(th - gam) - g * math.cos(gam)) / v
            return [dgam, a * math.cos(th - gam) - g * math.sin(gam), v * math.sin(gam), -rate]

        return rhs

    e0 = math.radians(2.0)
    t_end = 2.0 * G0 * tau / a
    tt = np.linspace(0.0, t_end, 200)
    out = []
    for k_on in (1.0, 0.0):
        sol = solve_ivp(flown(k_on), (0.0, t_end), [math.radians(80.0) - e0, 50.0, 0.0, 0.0],
                        rtol=1e-10, atol=1e-12, dense_output=True)  # fmt: skip
        gam, _, h, log_e = sol.sol(tt)
        g_ref = [path.gamma(max(x, path.alt_m[0])) for x in h]
        out.append((np.array(g_ref) - gam, e0 * np.exp(log_e)))
    (err, linear), (err_open, _) = out
    assert err[-1] == pytest.approx(linear[-1], rel=0.05)
    assert (err > 0.0).all()
    assert err_open[-1] > 3.0 * err[-1]
