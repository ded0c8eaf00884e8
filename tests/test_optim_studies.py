"""Studies on the ascent optimisation: the sensitivity variants (invariants of their
configuration changes) and the suborbital microgravity problem (slow)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

from hylaunch.studies import sensitivity as sens
from hylaunch.studies.optimal.launcher3dof import burns_from_stack
from hylaunch.studies.optimal.motor_smooth import cumulative

EX = Path(__file__).resolve().parents[1] / "examples"


@cache
def _case(name="seed_launcher.toml"):
    from hylaunch.cases.launcher import load_launcher

    return load_launcher(EX / name)


def _integrals(b):
    t = np.asarray(b.time_s)
    return cumulative(t, np.asarray(b.mdot_kg_s))[-1], cumulative(t, np.asarray(b.thrust_vac_N))[-1]


def test_variants_keep_propellant_and_scale_impulse():
    """Invariants: the throttle variant (F_L(t) = L F(L t)) keeps the propellant and the
    vacuum impulse to rounding and stretches the record by 1/L; the Isp variant scales
    the impulse by (1 + d) at the same propellant; the inert variant adds dm to every
    configuration still carrying the stage and to the lift-off mass."""
    case = _case()
    burns, drops = burns_from_stack(case.stack)
    stage_of = [c.stage for c in case.stack.configurations]
    thr, _, dm0 = sens._throttle({2, 3}, 0.8, stage_of)(burns, drops)
    assert dm0 == 0.0
    for b, c in zip(burns, thr, strict=True):
        if not b.time_s:
            continue
        p0, i0 = _integrals(b)
        p1, i1 = _integrals(c)
        assert p1 == pytest.approx(p0, rel=1e-12) and i1 == pytest.approx(i0, rel=1e-12)
    assert thr[1].end_time_s == pytest.approx(burns[1].end_time_s / 0.8, rel=1e-12)
    assert thr[0].end_time_s == burns[0].end_time_s  # the solid stage is not throttled
    isp, _, _ = sens._isp({2, 3}, 1.05, stage_of)(burns, drops)
    assert _integrals(isp[1])[1] == pytest.approx(1.05 * _integrals(burns[1])[1], rel=1e-12)
    assert _integrals(isp[1])[0] == pytest.approx(_integrals(burns[1])[0], rel=1e-12)
    ine, _, dm = sens._inert(2, 7.0, stage_of)(burns, drops)
    assert dm == 7.0
    for k, (b, c) in enumerate(zip(burns, ine, strict=True)):
        want = 7.0 if stage_of[k] <= 2 else 0.0
        assert c.initial_mass_kg - b.initial_mass_kg == pytest.approx(want)
        assert c.final_mass_kg - b.final_mass_kg == pytest.approx(want)


def test_stage_inert_masses_from_the_stack():
    """Regression: inert + propellant of each stage equals its loaded motor and structure
    (the stack summary's own numbers)."""
    case = _case()
    st = case.stack.summary()["stages"]
    inert = sens.stage_inert_kg(case)
    for k, s in enumerate(st, start=1):
        m_i, m_p = inert[k]
        assert m_i + m_p == pytest.approx(s["motor_loaded_kg"] + s["structure_kg"], rel=1e-9)


@pytest.mark.slow
def test_microgravity_optimum_beats_the_file_flight():
    """Published-question check (about 12 s: one 6-DOF flight and one solve): at the file's
    300 kg payload the optimised microgravity time is at least the 6-DOF flight's own (the
    file's near-vertical program is one feasible trajectory, up to the 1 % of model
    differences between the 3-DOF and the 6-DOF)."""
    from hylaunch.studies.microgravity_opt import microgravity_curve

    rec = microgravity_curve(EX / "seed_suborbital.toml", [300.0])[0]
    assert rec["converged"]
    assert rec["microgravity_s"] >= 0.99 * rec["file_6dof_microgravity_s"]
    assert rec["apogee_km"] > 100.0
