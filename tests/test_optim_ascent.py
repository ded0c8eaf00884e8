"""Ascent optimisation of a launcher file (studies.optimal.ascent_ocp / ascent_run): the
smoothed motor tables, the phase sequence against the 6-DOF mission's, the TOML writer,
and (slow) the optimum of the seed launcher on its target orbit."""

from __future__ import annotations

import itertools
import math
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from hylaunch.io.config import parse_toml
from hylaunch.io.toml_write import toml_document
from hylaunch.studies.optimal.launcher3dof import burns_from_stack
from hylaunch.studies.optimal.motor_smooth import cumulative, smooth_motor

SEED = Path(__file__).resolve().parents[1] / "examples" / "seed_launcher.toml"


@cache
def _case():
    from hylaunch.cases.launcher import load_launcher

    return load_launcher(SEED)


def test_smooth_motor_integrals_exact_at_grid():
    """Invariant: the smoothed mass flow and vacuum thrust integrate to the table's
    cumulative propellant and impulse at every grid node (the spline interpolates the
    cumulative integral). Quadrature of the C1 rate on 200 points per grid cell: error
    O(h^4) of a quadratic spline, below 1e-7 of the total."""
    burns, _ = burns_from_stack(_case().stack)
    b = burns[2]
    sm = smooth_motor(b, dt_s=2.0)
    t = np.asarray(b.time_s)
    cum_md = cumulative(t, np.asarray(b.mdot_kg_s))
    assert sm.propellant_kg == pytest.approx(cum_md[-1], rel=1e-12)
    for j in (5, 40, len(sm.grid_s) - 1):
        tt = np.linspace(0.0, sm.grid_s[j], 200 * j + 1)
        _, _, md = sm.evaluate(tt)
        got = np.sum(0.5 * (md[1:] + md[:-1]) * np.diff(tt))
        want = np.interp(sm.grid_s[j], t, cum_md)
        assert got == pytest.approx(want, rel=1e-6, abs=1e-6 * sm.propellant_kg)
    # zero outside the record
    fv, ch, md = sm.evaluate([-1.0, sm.end_time_s + 1.0])
    assert np.all(fv == 0) and np.all(md == 0) and np.all(ch == 0)


def test_sequence_times_match_the_6dof_mission():
    """Regression against the runner's sequence: stage-1 burnout at the motor record's end,
    separation and ignition delays from the file, the upper stage burnt to its record end,
    the fairing jettison inside the last stage's burn."""
    from hylaunch.mission.phases import liftoff_time
    from hylaunch.studies.optimal.ascent_ocp import AscentOptions, sequence

    case = _case()
    burns, drops = burns_from_stack(case.stack)
    t_lift = liftoff_time(case.stack.configurations[0], case.environment, case.plan.alt_m)
    segs = sequence(case, burns, drops, t_lift, AscentOptions())
    names = [s.name for s in segs]
    assert names[0] == "s1_vertical" and names[-1] == "s3_circularisation"
    by = {s.name: s for s in segs}
    te1 = burns[0].end_time_s
    assert by["s1_turn"].tf == pytest.approx(te1)
    delays = case.plan.separation_delay_s + case.plan.ignition_delay_s  # the file's (5 + 0)
    assert by["s2_burn"].t0 == pytest.approx(te1 + delays)
    assert by["s2_burn"].tf - by["s2_burn"].t0 == pytest.approx(burns[1].end_time_s)
    assert by["s3_burn"].start == "drop" and by["s3_burn"].drop_kg == pytest.approx(drops[2])
    assert by["s3_coast_to_apoapsis"].coast_alt and by["s3_burn"].heat


_KIND = {
    "_separation_coast": "separation",
    "_ignition_coast": "ignition",
    "_coast_to_apoapsis": "apoapsis",
    "_circularisation": "restart",
}


def _kinds(segs):
    """The optimiser's sequence in the 6-DOF mission's terms: one (stage, kind) per
    mission phase, kind burn / separation / ignition / apoapsis / restart; the stage-1
    program phases (vertical .. turn) and the fairing split of a burn are one burn there."""
    out = []
    for s in segs:
        kind = next((v for e, v in _KIND.items() if s.name.endswith(e)), "burn")
        if not out or out[-1] != (s.stage, kind):
            out.append((s.stage, kind))
    return out


@pytest.mark.parametrize("delay_s", [0.0, 5.0])
def test_hot_staging_drops_the_ignition_coast(delay_s):
    """Regression against the 6-DOF mission (mission.runner / closed_loop: the ignition
    coast is flown only when ignition_delay_s > 0): with hot staging the sequence has no
    ignition coast, each upper stage's burn starts at its separation and starts the new
    stage itself (motor clock 0, the configuration's loaded mass: link without m and tau,
    a mass event); with a 5 s delay the coast is back and carries that start. The built
    problem has exactly the sequence's phases, each linked to the one before."""
    from dataclasses import replace

    from hylaunch.mission.phases import liftoff_time
    from hylaunch.studies.optimal.ascent_ocp import (
        I_K,
        I_M,
        I_P,
        I_TAU,
        AscentOptions,
        build_problem,
        sequence,
    )
    from hylaunch.studies.optimal.collocation import PhaseGuess

    base = _case()
    case = replace(base, plan=replace(base.plan, ignition_delay_s=delay_s))
    burns, drops = burns_from_stack(case.stack)
    conf0 = case.stack.configurations[0]
    t_lift = liftoff_time(conf0, case.environment, case.plan.alt_m)
    segs = sequence(case, burns, drops, t_lift, AscentOptions())
    hot = delay_s == 0.0
    # the 6-DOF sequence (mission.closed_loop module docstring) for 3 stages with restart
    want = [(1, "burn"), (1, "separation")]
    want += [(2, "burn")] if hot else [(2, "ignition"), (2, "burn")]
    want += [(2, "separation")]
    want += [(3, "burn")] if hot else [(3, "ignition"), (3, "burn")]
    want += [(3, "apoapsis"), (3, "restart")]
    assert _kinds(segs) == want
    names = [s.name for s in segs]
    assert any(n.endswith("_ignition_coast") for n in names) is not hot
    sep_end = {s.stage: s.tf for s in segs if s.name.endswith("_separation_coast")}
    for k in (2, 3):
        first = next(s for s in segs if s.stage == k)
        burn = next(s for s in segs if s.stage == k and s.steering == "free")
        assert first.t0 == pytest.approx(sep_end[k - 1], abs=1e-12)
        assert burn.t0 == pytest.approx(sep_end[k - 1] + delay_s, abs=1e-12)
        starts = [s for s in segs if s.stage == k and s.start == "reset"]
        assert len(starts) == 1 and starts[0] is first
        # hot: the burn (s2_burn, s3_burn_fairing) starts the stage, else the coast
        assert first.steering == ("free" if hot else "coast")
        conf = case.stack.configurations[starts[0].conf]
        assert starts[0].start_mass_kg == pytest.approx(burns[starts[0].conf].initial_mass_kg)
        assert conf.stage == k
    for a, b in itertools.pairwise(segs):  # no gaps, no zero-length phases
        if a.tf is not None and b.t0 is not None:
            assert b.t0 == pytest.approx(a.tf, abs=1e-12)
        if a.t0 is not None and a.tf is not None:
            assert a.tf - a.t0 > 1e-6
    # the problem built on (crude, constant) guesses: its phases and links
    x0 = np.zeros(10)
    x0[:3] = (6.4e6, 0.0, 0.0)
    x0[I_M] = conf0.mass_at(t_lift)
    u0 = np.tile([1.0, 0.0, 0.0], (2, 1))
    guesses = []
    for s in segs:
        a = s.t0 if s.t0 is not None else 0.0
        b = s.tf if s.tf is not None else a + 10.0
        guesses.append(PhaseGuess(np.array([a, b]), np.tile(x0, (2, 1)), u0))
    prob = build_problem(case, segs, guesses, x0, AscentOptions())
    assert [p.name for p in prob.phases] == names
    assert [(lk.phase_a, lk.phase_b) for lk in prob.links] == [
        (i - 1, i) for i in range(1, len(segs))
    ]
    for lk in prob.links:
        if segs[lk.phase_b].start == "reset":
            assert I_M not in lk.states and I_TAU not in lk.states
            assert {0, 1, 2, 3, 4, 5, I_P, I_K} == set(lk.states)
            assert prob.phases[lk.phase_b].x0_lo[I_TAU] == 0.0
    # lift-off mass and one mass event per new stage
    assert len(prob.events) == 1 + 2 + 1
    # the final-mass problem carries the file's payload changed by payload_delta_kg (the
    # added payload is a parameter held at that value in every phase)
    for dm in (0.0, -3.5):
        p2 = build_problem(case, segs, guesses, x0, AscentOptions("final_mass",
                           payload_delta_kg=dm))  # fmt: skip
        assert all(ph.x_lo[I_P] == dm == ph.x_hi[I_P] for ph in p2.phases)


def test_toml_writer_round_trip():
    """Round trip: dumps then the project's TOML reader gives the same dictionary."""
    d = {
        "a": 1,
        "b": 2.5,
        "s": 'x "y"',
        "t": True,
        "arr": [1.0, 2.0],
        "tab": {"k": -1e-9, "sub": {"z": "w"}},
        "stage": [{"n": 1, "fins": {"c": 4}}, {"n": 2}],
    }
    assert parse_toml(toml_document(d, "header"), "test") == d


@pytest.mark.slow
def test_seed_launcher_optimum_on_target_orbit():
    """Closed-loop check of the optimum (about 20 s): IPOPT converges from the 6-DOF
    guess and the final state is the 400 km circular orbit at 45 deg (two-body elements of
    the final state, to the NLP tolerance); the phases are continuous in time. The shipped
    file hot-stages (no ignition coasts); on 8 intervals per burn IPOPT reaches its
    iteration limit on it, on 12 it converges (49 iterations)."""
    from hylaunch.analysis.orbit import elements_from_state
    from hylaunch.studies.optimal.ascent_ocp import AscentOptions
    from hylaunch.studies.optimal.ascent_run import optimise_ascent

    case = _case()
    res = optimise_ascent(case, None, AscentOptions(objective="final_mass"), meshes=(12,))
    assert res.success
    xf = res.phases[-1].x[-1]
    el = elements_from_state(xf[0:3], xf[3:6], case.environment.planet.gm_m3_s2)
    a_t = case.environment.planet.a_m + 400e3
    assert el.a_m == pytest.approx(a_t, abs=1.0)
    assert el.e < 1e-6
    assert math.degrees(el.i_rad) == pytest.approx(45.0, abs=1e-4)
    for p, q in zip(res.phases, res.phases[1:], strict=False):
        assert q.t_s[0] == pytest.approx(p.t_s[-1], abs=1e-6)
    assert 0.0 < res.margin_kg < 100.0


def test_aero_tables_match_the_6dof_aerodynamics():
    """Cross-check: the optimiser's CA(Mach, Re) and normal force N(Mach, sin alpha) sin
    alpha against the configuration's own LauncherAero at off-grid points. Cubic B-splines
    through the samples: measured within 1 % (CA) and 2 % (CN); bounds 2 % and 4 %."""
    from hylaunch.studies.optimal.ascent_ocp import aero_tables

    aero = _case().stack.configurations[1].aero
    f_ca, f_nn = aero_tables(aero, True, "t")
    for mach, re, al_deg in ((0.7, 3e6, 3.0), (1.7, 8e5, 12.0), (2.6, 2e5, 18.0), (4.5, 5e4, 7.0)):
        al = math.radians(al_deg)
        c = aero.coefficients(mach, al, 0.0, 0.0, True, re)
        ca_opt = float(f_ca([mach, math.log10(re)]))
        cn_opt = float(f_nn([mach, math.sin(al)])) * math.sin(al)
        assert ca_opt == pytest.approx(c.CA, rel=0.02)
        assert cn_opt == pytest.approx(c.CN, rel=0.04)


@pytest.mark.parametrize(
    "args, word",
    [
        (["--objective", "fastest"], "--objective"),
        (["--mesh", "3"], "--mesh"),
        (["--hessian", "bfgs"], "--hessian"),
    ],
)
def test_optimize_cli_bad_input_exits_2(tmp_path, capsys, args, word):
    """Bad input: one line naming the option, exit 2, nothing written."""
    from hylaunch.cli import main

    out = tmp_path / "o"
    assert main(["optimize", str(SEED), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err
    assert not out.exists()


def test_optimize_cli_default_mesh_is_12(tmp_path, monkeypatch):
    """Regression of the default: without --mesh the command solves one mesh of 12
    intervals per burn (the hot-staged shipped file converges on 12, not on 8: the slow
    ``test_seed_launcher_optimum_on_target_orbit``). The 6-DOF guess flight and the solve
    are replaced by stand-ins that record their arguments (no physics is checked here)."""
    import hylaunch.cases.launcher as launcher_mod
    import hylaunch.studies.optimal.ascent_run as run_mod
    from hylaunch.cli import main
    from hylaunch.cli.optimize import DEFAULT_MESH

    seen = {}

    class _Stop(Exception):
        pass

    def fake_optimise(case, flight, opts, meshes, **kw):
        seen["meshes"] = meshes
        raise _Stop

    monkeypatch.setattr(launcher_mod, "fly_launcher", lambda case: None)
    monkeypatch.setattr(run_mod, "optimise_ascent", fake_optimise)
    with pytest.raises(_Stop):
        main(["optimize", str(SEED), "--out", str(tmp_path / "o")])
    assert DEFAULT_MESH == 12
    assert seen["meshes"] == (12,)


def test_retimed_guesses_follow_the_new_sequence():
    """Invariant of the re-timing of another vehicle's guesses: each phase spans its fixed
    start and end (a free start follows the previous end, a free end keeps the duration),
    the motor clock of a burning phase runs with the time from its start value (d tau /
    dt = 1) while a coast's is held, the masses scale by the lift-off ratio."""
    from types import SimpleNamespace

    from hylaunch.studies.optimal.ascent_ocp import I_M, I_TAU
    from hylaunch.studies.optimal.ascent_run import retimed
    from hylaunch.studies.optimal.collocation import PhaseGuess

    def guess(t0, t1, tau0, burning, m0):
        t = np.linspace(t0, t1, 11)
        x = np.zeros((11, 10))
        x[:, I_TAU] = tau0 + (t - t0) if burning else tau0
        x[:, I_M] = m0 - (t - t0)
        return PhaseGuess(t, x, np.zeros((11, 3)))

    old = [guess(0.0, 40.0, 0.0, True, 1000.0), guess(40.0, 45.0, 40.0, False, 900.0),
           guess(45.0, 145.0, 0.0, True, 500.0)]  # fmt: skip
    segs = [SimpleNamespace(t0=0.0, tf=50.0), SimpleNamespace(t0=None, tf=None),
            SimpleNamespace(t0=None, tf=180.0)]  # fmt: skip
    new = retimed(old, segs, 1100.0)
    assert new[0].t_s[0] == 0.0 and new[0].t_s[-1] == pytest.approx(50.0, abs=1e-12)
    assert new[1].t_s[0] == pytest.approx(50.0) and new[1].t_s[-1] == pytest.approx(55.0)
    assert new[2].t_s[0] == pytest.approx(55.0) and new[2].t_s[-1] == pytest.approx(180.0)
    for g in (new[0], new[2]):
        assert np.allclose(np.diff(g.x[:, I_TAU]), np.diff(g.t_s))
    assert np.all(new[1].x[:, I_TAU] == 40.0)
    assert new[2].x[0, I_TAU] == 0.0  # the stage's ignition keeps its clock at 0
    assert new[0].x[0, I_M] == pytest.approx(1100.0)
    assert new[2].x[0, I_M] == pytest.approx(500.0 * 1.1)
