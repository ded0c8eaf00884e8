"""The optimal ascent's first guess when the 6-DOF guess flight burns its last stage out
without a cutoff (studies.optimal.ascent_run): the two-body coast and the time to the
apoapsis against Kepler's closed forms, and (slow) the guess of a real flight short of the
orbit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hylaunch.studies.optimal.ascent_run import perigee_radius_m, time_to_apoapsis_s, two_body_arc

ROOT = Path(__file__).resolve().parents[1]
MU = 3.986004418e14  # [m^3/s^2]


def _perigee_state(rp_m: float, ra_m: float):
    """(r, v) at the perigee of the orbit rp x ra, in the x-y plane."""
    a = 0.5 * (rp_m + ra_m)
    vp = math.sqrt(MU * (2.0 / rp_m - 1.0 / a))
    return np.array([rp_m, 0.0, 0.0]), np.array([0.0, vp, 0.0]), a


def test_time_to_apoapsis_is_kepler_closed_form():
    """Closed form (Kepler's equation, Curtis 3rd ed. eqs. 3.11, 3.14): just after the
    perigee the apoapsis is half a period away, pi sqrt(a^3 / mu); from the end of the
    semi-minor axis (E = pi / 2) it is (pi / 2 + e) / n; from the mirror state descending
    (E = -pi / 2, M = -pi / 2 + e) the next apoapsis is past the perigee, (3 pi / 2 - e) / n;
    hyperbolic: 0."""
    rp, ra = 6.378e6 + 135e3, 6.378e6 + 400e3
    r, v, a = _perigee_state(rp, ra)
    e = (ra - rp) / (ra + rp)
    n = math.sqrt(MU / a**3)
    # 1 s after the perigee (at the perigee itself the state is not "ascending")
    y = two_body_arc(r, v, MU, np.array([1.0]))[0]
    assert time_to_apoapsis_s(y[:3], y[3:], MU) == pytest.approx(math.pi / n - 1.0, rel=1e-7)
    # eccentric anomaly pi / 2: mean anomaly pi / 2 - e, r = a
    t_b = (math.pi / 2 - e) / n
    y = two_body_arc(r, v, MU, np.array([t_b]))[0]
    assert np.linalg.norm(y[:3]) == pytest.approx(a, rel=1e-8)
    assert time_to_apoapsis_s(y[:3], y[3:], MU) == pytest.approx((math.pi / 2 + e) / n, rel=1e-7)
    t_desc = (1.5 * math.pi - e) / n
    assert time_to_apoapsis_s(y[:3], -y[3:], MU) == pytest.approx(t_desc, rel=1e-7)
    assert time_to_apoapsis_s(r, 2.0 * v, MU) == 0.0


def test_perigee_radius_is_closed_form():
    """Closed form (Curtis 3rd ed. eq. 2.73): the perigee radius a (1 - e) from any state of
    the orbit (1e-9: the integrator's tolerances on the coast to E = pi / 2); an open orbit
    has none (inf)."""
    rp, ra = 6.378e6 + 135e3, 6.378e6 + 400e3
    r, v, a = _perigee_state(rp, ra)
    e = (ra - rp) / (ra + rp)
    assert perigee_radius_m(r, v, MU) == pytest.approx(rp, rel=1e-12)
    y = two_body_arc(r, v, MU, np.array([(math.pi / 2 - e) / math.sqrt(MU / a**3)]))[0]
    assert perigee_radius_m(y[:3], y[3:], MU) == pytest.approx(rp, rel=1e-9)
    assert perigee_radius_m(y[:3], -y[3:], MU) == pytest.approx(rp, rel=1e-9)
    assert perigee_radius_m(r, 2.0 * v, MU) == math.inf


def test_two_body_arc_conserves_energy_and_reaches_the_apoapsis():
    """Invariant: the coast keeps the specific energy and angular momentum (1e-9, the
    integrator's tolerances); after the time to the apoapsis the radial velocity is zero
    (1e-6 of the speed) at r = a (1 + e) (1e-9)."""
    rp, ra = 6.378e6 + 150e3, 6.378e6 + 400e3
    r, v, _ = _perigee_state(rp, ra)
    y0 = two_body_arc(r, v, MU, np.array([20.0]))[0]
    dt = time_to_apoapsis_s(y0[:3], y0[3:], MU)
    t = np.linspace(0.0, dt, 50)
    ys = two_body_arc(y0[:3], y0[3:], MU, t)
    rn = np.linalg.norm(ys[:, :3], axis=1)
    energy = 0.5 * np.sum(ys[:, 3:] ** 2, axis=1) - MU / rn
    h = np.cross(ys[:, :3], ys[:, 3:])[:, 2]
    assert np.allclose(energy, energy[0], rtol=1e-9)
    assert np.allclose(h, h[0], rtol=1e-9)
    end = ys[-1]
    assert abs(end[:3] @ end[3:]) / (rn[-1] * np.linalg.norm(end[3:])) < 1e-6
    assert rn[-1] == pytest.approx(ra, rel=1e-9)


@pytest.mark.slow
def test_guess_of_a_flight_that_burns_out_short_of_its_cutoff(tmp_path):
    """Regression: the shipped 400 km design with 60 kg more payload burns its stage 3 out
    far below the orbit (no cutoff event). 3 % of that burn before the burnout it already
    descends (flight-path angle -2.5 deg) on an orbit whose perigee is inside the Earth, so
    that state has no apoapsis ahead; the guess then moves its cutoff back to the latest
    whole second of the burn whose two-body coast has one, coasts from there to that
    apoapsis and resumes the motor clock in the circularisation, every phase with
    increasing times. (On this design every payload tried that misses the cutoff, 27.5, 28,
    30, 45, 55 and 70 kg, descends there with its perigee below the ground: the flight tops
    out during the burn.)"""
    from hylaunch.cases.launcher import fly_launcher, load_launcher
    from hylaunch.io.config import read_toml
    from hylaunch.io.toml_write import toml_document
    from hylaunch.studies.optimal import ascent_run as AR
    from hylaunch.studies.optimal.ascent_ocp import I_M, I_TAU, AscentOptions, sequence
    from hylaunch.studies.optimal.launcher3dof import burns_from_stack

    src = ROOT / "examples" / "sized" / "400km" / "sized_launcher.toml"
    doc = read_toml(src)
    doc["payload"]["mass_kg"] = 70.0
    for st in doc["stage"]:
        st["motor_file"] = (src.parent / st["motor_file"]).as_posix()
    f = tmp_path / "heavy.toml"
    f.write_text(toml_document(doc, "heavier payload"))
    case = load_launcher(f)
    flight = fly_launcher(case)
    ev = {e.name: e.time_s for e in flight.result.traj.events}
    assert "cutoff" not in ev and "stage3_burnout" in ev
    burns, drops = burns_from_stack(case.stack)
    segs = sequence(case, burns, drops, 0.3, AscentOptions())
    gs = AR.guess_from_flight(case, flight, segs, math.radians(case.plan.liftoff.kick_deg))
    by = {s.name: g for s, g in zip(segs, gs, strict=True)}
    for g in gs:
        assert np.all(np.diff(g.t_s) > 0.0)
    mu, r_surf = case.environment.planet.gm_m3_s2, case.environment.planet.b_m
    conf = next(s.conf for s in segs if s.name == "s3_burn")
    t_ig = AR.ignition_times(segs)[3]
    t_nom = ev["stage3_burnout"] - AR.CUTOFF_GUESS_FRACTION * (ev["stage3_burnout"] - t_ig)

    def state(t):
        return AR._sample(flight.result, conf, np.array([t]))[0][0]

    # the premise: at the nominal guessed cutoff the state descends, perigee below ground
    x = state(t_nom)
    assert x[:3] @ x[3:6] < 0.0 and AR.perigee_radius_m(x[:3], x[3:6], mu) < r_surf
    coast, circ = by["s3_coast_to_apoapsis"], by["s3_circularisation"]
    t_cut = coast.t_s[0]
    k = round(t_nom - t_cut)
    assert k >= 1 and t_cut == pytest.approx(t_nom - k)  # whole seconds back
    assert by["s3_burn"].t_s[-1] == pytest.approx(t_cut)
    x = state(t_cut)
    assert x[:3] @ x[3:6] > 0.0  # ascending: its apoapsis is ahead
    x1 = state(t_cut + 1.0)  # the second after it has none (at least one second on)
    assert not (
        AR.time_to_apoapsis_s(x1[:3], x1[3:6], mu) >= 1.0
        and (x1[:3] @ x1[3:6] > 0.0 or AR.perigee_radius_m(x1[:3], x1[3:6], mu) >= r_surf)
    )
    r, v = coast.x[-1, :3], coast.x[-1, 3:6]
    # at its apoapsis: the radial velocity 1e-6 of the speed (integrator tolerances)
    assert abs(r @ v) / (np.linalg.norm(r) * np.linalg.norm(v)) < 1e-6
    assert np.allclose(coast.x[:, I_M], x[6])  # the mass held on the coast
    assert circ.x[0, I_TAU] == pytest.approx(t_cut - t_ig)
    assert circ.t_s[-1] - circ.t_s[0] == pytest.approx(AR.CIRCULARISATION_GUESS_S)


def _burnout_flight(t_s, r_I, v_I):
    """A stand-in for a 6-DOF flight whose stage 2 burns out at t_s[-1] on the given arc
    (the parts of the result the guess samples), with its case and phase sequence."""
    from types import SimpleNamespace as NS

    from hylaunch.earth.constants import WGS84
    from hylaunch.studies.optimal.ascent_ocp import Seg

    n = len(t_s)
    traj = NS(
        t_s=t_s, r_I=r_I, v_I=v_I, mass_kg=np.full(n, 100.0), q_BI=np.tile([1.0, 0, 0, 0], (n, 1))
    )
    result = NS(phases=[NS(traj=traj, model=NS(config=NS(index=1)))], traj=traj)
    case = NS(environment=NS(planet=WGS84))
    segs = [Seg("s2_burn", 1, None, "free", 2, float(t_s[0]), None)]
    ev = {"stage2_burnout": float(t_s[-1])}
    return case, NS(result=result), segs, ev


def _suborbital(E0_rad: float, dt_s: float):
    """Two-body arc of 120 x -3000 km (perigee far inside the Earth) from eccentric anomaly
    E0 for dt_s, sampled every 0.05 s; its (a, e, n)."""
    rp, ra = 3.0e6, 6.378e6 + 120e3
    a, e = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    n = math.sqrt(MU / a**3)
    r, v, _ = _perigee_state(rp, ra)
    t0 = (E0_rad - e * math.sin(E0_rad)) / n  # from the perigee (Kepler's equation)
    y0 = two_body_arc(r, v, MU, np.array([t0]))[0]
    t = np.arange(0.0, dt_s + 1e-9, 0.05)
    ys = two_body_arc(y0[:3], y0[3:], MU, t)
    return t, ys, (a, e, n)


def test_guessed_cutoff_moves_back_to_a_state_with_an_apoapsis_ahead():
    """Closed form (Kepler's equation, Curtis 3rd ed. eq. 3.14): a stage burning out 40 s
    past the apoapsis of a suborbital arc (perigee inside the Earth): the 3 % cutoff guess
    descends with no apoapsis ahead; the cutoff moves back by whole seconds to the latest
    state at least 1 s before the apoapsis, and the guessed apoapsis time is the arc's own
    (1e-3 s: the states are interpolated on a 0.05 s grid)."""
    from hylaunch.studies.optimal import ascent_run as AR

    _, e, n = _suborbital(0.0, 0.0)[2]
    E0 = math.pi / 2
    t_apo = (math.pi - (E0 - e * math.sin(E0))) / n  # from E0 to the apoapsis
    t, ys, _ = _suborbital(E0, t_apo + 40.0)
    case, flight, segs, ev = _burnout_flight(t, ys[:, :3], ys[:, 3:])
    t_nom = t[-1] * (1.0 - AR.CUTOFF_GUESS_FRACTION)
    assert t_nom > t_apo  # the premise: the nominal guess is past the apoapsis
    t_cut, t_ap, x_cut = AR._coast_guess(case, flight, segs, ev, 2)
    k = math.ceil(t_nom - (t_apo - 1.0))  # seconds back to the first state >= 1 s before
    assert t_cut == pytest.approx(t_nom - k, abs=1e-9)
    assert t_ap == pytest.approx(t_apo, abs=1e-3)
    assert x_cut[:3] @ x_cut[3:6] > 0.0


def test_guess_says_when_no_state_of_the_burn_has_an_apoapsis_ahead():
    """Invariant: a burn wholly past the apoapsis of an arc whose perigee is inside the
    Earth has no state to coast to an apoapsis from: one SimulationError naming the stage's
    burn and the perigee."""
    from hylaunch.errors import SimulationError
    from hylaunch.studies.optimal import ascent_run as AR

    t, ys, _ = _suborbital(math.pi + 0.2, 60.0)
    case, flight, segs, ev = _burnout_flight(t, ys[:, :3], ys[:, 3:])
    with pytest.raises(SimulationError, match=r"no state of stage 2's burn .*perigee radius"):
        AR._coast_guess(case, flight, segs, ev, 2)
