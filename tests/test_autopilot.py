"""Autopilot (gnc.autopilot), its linear model and margins (gnc.linear) and the control
allocation (gnc.allocation) at three flight points of the Table-1 launcher."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hylaunch.gnc import allocation as al
from hylaunch.gnc import autopilot as ap
from hylaunch.gnc import linear as lin
from hylaunch.vehicle.actuators import JetVaneParams, RcsParams, vane_loads

VANES = JetVaneParams()
DESIGN = ap.AutopilotDesign()
GM_REQ_DB, PM_REQ_DEG = 6.0, 30.0  # design requirement (docs/control.md)


@pytest.fixture(scope="module")
def points() -> dict[str, lin.FlightPoint]:
    """Lift-off, max q and the upper stage of Table 1 (gnc.linear.TABLE1_CONDITIONS)."""
    return lin.table1_flight_points(VANES)


def _loop(fp):
    g = ap.design_gains(fp, DESIGN, VANES.servo_natural_frequency_rad_s)
    return g, ap.loop_model(g, DESIGN, VANES.servo_natural_frequency_rad_s, VANES.servo_damping)


def test_flight_points_are_the_airframe_of_the_docs(points):
    """Regression (Table-1 stack, vehicle.stack and aero.launcher): stage 1 is stable with
    its fins (+1.5 calibres at lift-off, +3.2 at max q), the finless upper stage unstable
    (-6.4 calibres) with a time to double of 0.57 s."""
    assert points["lift-off"].static_margin_cal == pytest.approx(1.465, abs=0.01)
    assert points["max q"].static_margin_cal == pytest.approx(3.207, abs=0.01)
    up = points["upper stage"]
    assert up.static_margin_cal == pytest.approx(-6.384, abs=0.01)
    assert up.time_to_double_s == pytest.approx(0.569, abs=0.005)
    assert points["lift-off"].unstable_root_rad_s == 0.0


def test_margin_of_pd_on_a_double_integrator_closed_form():
    """Closed form: L = (Kp + Kd s) / (I s^2), no lag, no delay: crossover where
    Kp^2 + Kd^2 w^2 = I^2 w^4, phase margin atan(Kd w_c / Kp), no phase crossover."""
    fp = lin.FlightPoint("pad", 1000.0, 2000.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0,
                         0.0, 5.0, 5.0, 10.0, 0.0, 5.0, 1.0, 1.0)  # fmt: skip
    kp, kd, i = 8000.0, 5600.0, 2000.0
    loop = lin.LoopModel(kp, kd, 0.0, 1e7, 0.7, 0.0)
    m = lin.loop_margins(fp, loop, lin.frequency_grid(1e-2, 1e2, 20000))
    w2 = (kd * kd + math.sqrt(kd**4 + 4 * i * i * kp * kp)) / (2 * i * i)
    wc = math.sqrt(w2)
    assert m.crossover_rad_s == pytest.approx(wc, rel=1e-4)
    assert m.phase_margin_deg == pytest.approx(math.degrees(math.atan(kd * wc / kp)), abs=0.02)
    assert math.isinf(m.gain_margin_db) and math.isinf(m.gain_reduction_margin_db)


def test_margins_meet_the_requirement_at_three_points(points):
    """Design requirement: gain margin > 6 dB (both ways where the airframe is unstable),
    phase margin > 30 deg, with the servo and the exact 20 ms delay; the crossover of the
    unstable upper stage is above 3 times its unstable root (time to double 0.57 s)."""
    for name, fp in points.items():
        g, loop = _loop(fp)
        m = lin.loop_margins(fp, loop)
        assert g.feasible, name
        assert m.gain_margin_db > GM_REQ_DB and m.gain_reduction_margin_db > GM_REQ_DB, name
        assert m.phase_margin_deg > PM_REQ_DEG, name
    up = points["upper stage"]
    m = lin.loop_margins(up, _loop(up)[1])
    assert m.crossover_rad_s > 3.0 * up.unstable_root_rad_s


def test_roll_loop_margins(points):
    """Design requirement in roll (PD through the differential vanes, same servo and
    delay, no aerodynamic roll damping assumed: conservative): GM > 6 dB, PM > 30 deg."""
    w = lin.frequency_grid()
    for name, fp in points.items():
        g, loop = _loop(fp)
        m = lin.margins(lin.roll_open_loop(fp, g.kp_roll, g.kd_roll, loop, 0.0, w), w)
        assert m.gain_margin_db > GM_REQ_DB and m.phase_margin_deg > PM_REQ_DEG, name


def test_scheduled_gains_hold_the_margins_over_the_burn(points):
    """Scheduling: the upper stage with its dynamic pressure swept from 0.2 to 1.5 times
    the design value (the stage-2 burn spans 4.3-7.5 kPa; aero slopes and cg frozen)
    keeps GM > 6 dB both ways and PM > 30 deg with gains rescheduled at each q, and the
    placed bandwidth stays 3 times the unstable root while it can."""
    from dataclasses import replace

    up = points["upper stage"]
    for f in (0.2, 0.5, 0.8, 1.0, 1.2, 1.5):
        fp = replace(up, qbar_Pa=f * up.qbar_Pa)
        g, loop = _loop(fp)
        m = lin.loop_margins(fp, loop)
        assert m.gain_margin_db > GM_REQ_DB and m.gain_reduction_margin_db > GM_REQ_DB, f
        assert m.phase_margin_deg > PM_REQ_DEG, f
        assert g.natural_frequency_rad_s >= min(3 * fp.unstable_root_rad_s, 12.5) - 1e-9


def test_margins_are_where_the_closed_loop_goes_unstable(points):
    """Invariant (independent route): scaling the loop gain by the gain margin (up) or the
    reduction margin (down) puts the closed-loop eigenvalues (Pade(6) delay) on the
    imaginary axis; nominal is stable. Tolerance 0.05 1/s: the Pade and the frequency
    grid (6000 points per 6 decades) errors."""
    up = points["upper stage"]
    _, loop = _loop(up)
    m = lin.loop_margins(up, loop)

    def worst(gain):
        return np.linalg.eigvals(lin.closed_loop_matrix(up, loop, gain, order=6)).real.max()

    assert worst(1.0) < -0.02
    assert abs(worst(10 ** (m.gain_margin_db / 20))) < 0.05
    assert abs(worst(10 ** (-m.gain_reduction_margin_db / 20))) < 0.05
    # phase margin: the extra delay PM / w_c makes the loop marginal
    late = lin.LoopModel(loop.kp, loop.kd, loop.ki, loop.servo_wn_rad_s, loop.servo_zeta,
                         loop.delay_s + m.delay_margin_s)  # fmt: skip
    assert abs(np.linalg.eigvals(lin.closed_loop_matrix(up, late, 1.0, 6)).real.max()) < 0.05


def test_pole_placement_puts_the_poles_where_designed(points):
    """Closed form: without servo lag and delay, the closed loop of the design model has
    the poles -zeta wn +- j wn sqrt(1 - zeta^2), -a (and -c in flight), to 1e-4 relative
    (the stand-in servo at 1e6 rad/s lags by 1.4 us, which moves the poles by ~1e-5)."""
    for fp in points.values():
        g, loop = _loop(fp)
        ideal = lin.LoopModel(loop.kp, loop.kd, loop.ki, 1e6, 0.7, 0.0)
        a_cl = lin.closed_loop_matrix(fp, ideal)
        ev = np.linalg.eigvals(a_cl)
        ev = ev[np.abs(ev) < 1e4]  # drop the (ideal) servo's own fast pair
        wn, z = g.natural_frequency_rad_s, DESIGN.damping
        wd = wn * math.sqrt(1 - z * z)
        want = [complex(-z * wn, wd), complex(-z * wn, -wd), -DESIGN.integral_ratio * wn]
        if fp.speed_m_s > lin.V_MIN_M_S:
            want.append(-g.fourth_pole_rad_s)
        for w in want:
            assert np.min(np.abs(ev - w)) < 1e-4 * max(1.0, abs(w)), fp.name


def test_step_responses_at_three_points(points):
    """Closed-loop 0.5 deg attitude steps of the sampled loop (50 Hz, 10 ms computation
    delay, servo with limits): overshoot below 10 % (the design model gives 4.6 %),
    settling to 2 % within 4 s; the servo never passes its stop or its rate limit."""
    for name, fp in points.items():
        g, _ = _loop(fp)
        r = ap.simulate_step(fp, g, DESIGN, VANES, duration_s=6.0)
        assert r.overshoot < 0.10, name
        assert r.settling_s < 4.0, name
        assert r.max_delta_rad <= VANES.max_deflection_rad
        assert r.max_rate_rad_s <= VANES.max_rate_rad_s * (1 + 1e-12)
        assert np.all(np.abs(r.delta_cmd_rad) <= VANES.max_deflection_rad)


def test_large_step_saturates_but_converges(points):
    """Limits: a 5 deg step at the unstable upper stage drives the vanes to the stop (the
    command is clipped, the integral held), and the loop still settles (no wind-up): the
    saturation costs overshoot (28 % seen against 4 % unsaturated), bound 40 %."""
    up = points["upper stage"]
    g, _ = _loop(up)
    r = ap.simulate_step(up, g, DESIGN, VANES, step_rad=math.radians(5.0), duration_s=8.0)
    assert r.max_delta_rad == pytest.approx(VANES.max_deflection_rad, rel=1e-9)
    assert np.all(np.abs(r.delta_cmd_rad) <= VANES.max_deflection_rad)
    assert r.settling_s < 6.0 and r.overshoot < 0.40


def test_prefilter_cancels_the_integral_zero():
    """Closed form: F(s) = b + (1 - b) Ki / (Kp s + Ki) on a held unit command: the output
    is 1 - (1 - b) exp(-t Ki / Kp) (pad gains, no in-flight factor)."""
    g = ap.Gains(2.0, 1.0, 0.5, 0.0, 0.0, 1.0, 0.0, True, 0.6, math.nan, math.nan)
    state, out = (0.0, 0.0), 0.0
    for _ in range(100):
        out, state = ap.prefilter_step(g, 1.0, state, 0.01)
    assert out == pytest.approx(1 - 0.4 * math.exp(-1.0 * 0.5 / 2.0), rel=1e-12)


def test_gains_follow_the_flight_condition(points):
    """Scheduling: Kp grows with the aerodynamic stiffness (Kp - M_alpha is the rigid-body
    I (wn^2 + 2 zeta wn a) on the pad); the bandwidth rises with the unstable root; roll
    gains scale with the roll inertia."""
    pad = points["lift-off"]
    g = ap.design_gains(pad, DESIGN, VANES.servo_natural_frequency_rad_s)
    wn, z, a = g.natural_frequency_rad_s, DESIGN.damping, DESIGN.integral_ratio * 2.0
    assert g.kp == pytest.approx(pad.inertia_kg_m2 * (wn * wn + 2 * z * wn * a), rel=1e-12)
    up = ap.design_gains(points["upper stage"], DESIGN, VANES.servo_natural_frequency_rad_s)
    assert up.natural_frequency_rad_s == pytest.approx(
        DESIGN.bandwidth_per_unstable_root * points["upper stage"].unstable_root_rad_s
    )
    assert g.kp_roll == pytest.approx(pad.roll_inertia_kg_m2 * 9.0)
    slow = ap.AutopilotDesign(computation_delay_s=0.2)
    assert not ap.design_gains(points["upper stage"], slow, 75.0).feasible


# ----------------------------------------------------------------------------- allocation


def test_allocation_exact_inside_limits():
    """Invariant: inside the limits the vane deflections reproduce the demand exactly
    through the first-order effectiveness (no RCS used), and the physical vane loads
    agree to the drag cross-coupling (below 1 % of the demand at these deflections)."""
    from hylaunch.vehicle.actuators import exit_mach, exit_state, vane_effectiveness

    jet = exit_state(27138.4, 9.0375, 0.05024, 1.17285, exit_mach(10.2488, 1.17285))
    lever, r_e = 5.38, math.sqrt(0.05024 / math.pi)
    kp, kr = vane_effectiveness(VANES, jet, lever, r_e)
    box = al.vane_box(VANES.max_deflection_rad)
    demand = (30.0, 900.0, -600.0)
    res = al.allocate(demand, (kp, kr), box, RcsParams().max_torque_N_m)
    assert res.rcs_torque_N_m == (0.0, 0.0, 0.0) and not any(res.saturated)
    for a, b in zip(res.achieved_N_m, demand, strict=True):
        assert a == pytest.approx(b, rel=1e-12)
    _, m = vane_loads(VANES, jet, res.deflections_rad, lever, r_e)
    for a, b in zip(m, demand, strict=True):
        assert abs(a - b) < 0.01 * max(abs(x) for x in demand)


def test_allocation_never_exceeds_limits_and_reports_saturation():
    """Limits (randomised demands, seeded): every deflection in its box (stop and rate
    over one period from the current deflections), RCS within its torque; pitch and yaw
    served before roll; saturated exactly when achieved differs from demanded; the
    available moment bounds what was achieved."""
    rng = np.random.default_rng(7)
    kp, kr = 2000.0, 40.0
    rcs = RcsParams().max_torque_N_m
    current = [0.0, 0.0, 0.0, 0.0]
    for _ in range(2000):
        demand = tuple(rng.normal(0.0, [40.0, 600.0, 600.0]))
        box = al.vane_box(VANES.max_deflection_rad, VANES.max_rate_rad_s, current, 0.02)
        res = al.allocate(demand, (kp, kr), box, rcs)
        for d, (lo, hi) in zip(res.deflections_rad, box, strict=True):
            assert lo - 1e-12 <= d <= hi + 1e-12
        for t, tm in zip(res.rcs_torque_N_m, rcs, strict=True):
            assert abs(t) <= tm + 1e-12
        for ax in range(3):
            short = abs(res.achieved_N_m[ax] - demand[ax]) > 1e-9 * max(abs(demand[ax]), 1.0)
            assert short == res.saturated[ax]
            assert abs(res.achieved_N_m[ax]) <= abs(res.available_N_m[ax]) + 1e-9
        current = list(res.deflections_rad)
    # priority: a roll demand beyond the vanes leaves pitch exact, RCS takes the rest
    box = al.vane_box(VANES.max_deflection_rad)
    res = al.allocate((1e4, 500.0, 0.0), (kp, kr), box, rcs, rcs_pitch_yaw=False)
    assert res.achieved_N_m[1] == pytest.approx(500.0) and res.saturated == (True, False, False)
    assert res.rcs_torque_N_m[0] == pytest.approx(rcs[0])


def test_allocation_reports_clipped_vanes_covered_by_rcs():
    """Closed form: a pitch demand M_y over a pair of effectiveness k_p needs the common
    mode M_y / k_p; beyond the 20 deg stop the vanes are clipped there, the RCS makes up
    M_y - k_p lim within its torque, so the moment is achieved (not saturated) but the
    pitch axis is reported clipped; inside the stop, or with the vanes handed off (k_p =
    0, everything to the RCS), nothing is clipped."""
    rcs = RcsParams().max_torque_N_m
    lim = math.radians(20.0)
    kp, kr = 500.0, 40.0
    box = al.vane_box(lim)
    m_y = kp * lim + 0.5 * rcs[1]  # the stop's moment plus half the RCS couple
    res = al.allocate((0.0, m_y, 0.0), (kp, kr), box, rcs)
    assert res.deflections_rad[0] == pytest.approx(lim, rel=1e-12)
    assert res.rcs_torque_N_m[1] == pytest.approx(0.5 * rcs[1], rel=1e-9)
    assert res.saturated == (False, False, False)
    assert res.clipped == (False, True, False)
    inside = al.allocate((0.0, 0.5 * kp * lim, 0.0), (kp, kr), box, rcs)
    assert inside.clipped == (False, False, False)
    # roll beyond the differential range: clipped on x
    roll = al.allocate((4.0 * kr * lim + 1.0, 0.0, 0.0), (kp, kr), box, rcs)
    assert roll.clipped == (True, False, False) and roll.saturated == (False, False, False)
    handed = al.allocate((0.0, 0.5 * rcs[1], 0.0), (0.0, 0.0), box, rcs)
    assert handed.deflections_rad == (0.0, 0.0, 0.0, 0.0)
    assert handed.clipped == (False, False, False) and handed.saturated == (False,) * 3


def test_coast_goes_to_rcs():
    """Without a jet (coast) the RCS takes the whole demand within its torque."""
    rcs = RcsParams().max_torque_N_m
    res = al.allocate((1.0, -50.0, 500.0), (0.0, 0.0), al.vane_box(0.35), rcs)
    assert res.deflections_rad == (0.0, 0.0, 0.0, 0.0)
    assert res.achieved_N_m == pytest.approx((1.0, -50.0, rcs[2]))
    assert res.saturated == (False, False, True)


def test_rcs_attitude_hold_in_a_coast_with_pwm():
    """Closed loop without a jet (coast of the burnt-out stage 3, pitch inertia 116 kg m^2
    from vehicle.stack, no air): PD autopilot -> allocation (everything to the RCS) ->
    PWM of the cold-gas couples, the rigid body integrated exactly over each pulse.
    A 2 deg step settles (overshoot < 15 %, 4.9 % seen); the residual limit cycle stays
    below dw / wn, dw = T_max t_min / I the rate quantum of one minimum pulse (0.10 deg/s),
    wn = 0.8 rad/s: 0.12 deg (0.045 deg seen over the last 5 s); and invariants:
    the rate change equals the fired angular impulse / I, and the propellant equals the
    impulse / (Isp g0)."""
    from hylaunch.units import G0
    from hylaunch.vehicle.actuators import pwm_step

    inertia = 116.3
    fp = lin.FlightPoint("coast", 64.6, inertia, 2.44, 0.0, 0.0, 0.0, 0.0, 0.0, 0.19, 0.49,
                         0.0, 2.9, 2.9, 5.19, 0.0, 2.3, 0.0, 0.0)  # fmt: skip
    design = ap.AutopilotDesign(min_natural_frequency_rad_s=0.8, integral_ratio=0.0)
    g = ap.design_gains(fp, design, VANES.servo_natural_frequency_rad_s)
    rcs = RcsParams(pitch_arm_m=2.0, control_period_s=0.05)
    ts, tmax = rcs.control_period_s, rcs.max_torque_N_m
    box = al.vane_box(VANES.max_deflection_rad)
    theta = omega = 0.0
    target = math.radians(2.0)
    carry, used, h_fired, fired_s = (0.0, 0.0, 0.0), 0.0, 0.0, 0.0
    hist = []
    for _ in range(int(20.0 / ts)):
        m, _ = ap.autopilot_step(g, (0.0, theta - target, 0.0), (0.0, omega, 0.0),
                                 (0.0, 0.0, 0.0), ts)  # fmt: skip
        res = al.allocate(m, (0.0, 0.0), box, tmax)
        on, _, carry, dm = pwm_step(rcs, res.rcs_torque_N_m, carry)
        torque = math.copysign(tmax[1], on[1])
        t_on = abs(on[1])
        # exact: constant torque for t_on from the period start, then free
        theta += omega * ts + torque / inertia * (0.5 * t_on * t_on + t_on * (ts - t_on))
        omega += torque * t_on / inertia
        used += dm
        h_fired += torque * t_on
        fired_s += sum(abs(t) for t in on)
        hist.append(theta)
    hist = np.array(hist)
    assert hist.max() < 1.15 * target
    quantum = tmax[1] * rcs.propellant.min_on_time_s / inertia  # [rad/s]
    assert np.max(np.abs(hist[-100:] - target)) < quantum / g.natural_frequency_rad_s
    assert omega == pytest.approx(h_fired / inertia, rel=1e-12, abs=1e-15)
    impulse = 2.0 * rcs.thrust_N * fired_s  # two thrusters per firing couple
    assert used == pytest.approx(impulse / (rcs.propellant.isp_s * G0), rel=1e-12)
    assert used > 0.0
