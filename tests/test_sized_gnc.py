"""The sized 10 kg / 400 km design (examples/sized/400km) flown with the flight software
and the physical actuators: the file validates, keeps the sizer's vehicle, and books each
piece of control hardware once (fast); it reaches the target orbit (slow)."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

SIZED = Path(__file__).resolve().parents[1] / "examples" / "sized" / "400km"
GNC_FILE = SIZED / "sized_launcher_gnc.toml"
IDEAL_FILE = SIZED / "sized_launcher.toml"
CONTROL = ("vane", "rcs")


def _is_control(name: str) -> bool:
    return any(k in name.lower() for k in CONTROL)


def test_sized_gnc_file_validates_and_keeps_the_sized_vehicle():
    """Invariant (fast, no flight): the actuator file validates with control = "actuators",
    flies the sizer's motor files, steering, payload, fairing and structures unchanged, and
    books the control hardware once, from [gnc]: every control line of its complete mass
    model is a "([gnc])" line (the sized file's are "(sized)"), one vane set on every stage
    and the RCS on the top stage only, each stage with one control-hardware growth line.
    Every other part of the stack (structures, motors, complete-model items other than the
    growth allowances, which are taken on the booked items) weighs the same as in the sized
    file, to round-off (1e-9 kg), the interstages (sized on the mass they carry) within
    0.5 %, and the only new part is the stage-2 fins."""
    from hylaunch.cases.launcher import load_launcher

    g, i = (tomllib.loads(f.read_text()) for f in (GNC_FILE, IDEAL_FILE))
    assert g["gnc"]["control"] == "actuators" and "gnc" not in i
    assert [s["motor_file"] for s in g["stage"]] == [s["motor_file"] for s in i["stage"]]
    for key in ("guidance", "payload", "fairing", "site", "environment"):
        assert g[key] == i[key], key
    assert {k: v for k, v in g["structures"].items() if k != "control_hardware"} == {
        k: v for k, v in i["structures"].items() if k != "control_hardware"
    }

    case_g, case_i = load_launcher(GNC_FILE), load_launcher(IDEAL_FILE)
    assert case_g.plan.gnc.control == "actuators"
    assert case_g.stack.info["control_hardware"] == "[gnc]"
    assert case_i.stack.info["control_hardware"] == "sized"
    names = [lay.name for lay in case_g.stack.stages]
    for case, source in ((case_g, "([gnc])"), (case_i, "(sized)")):
        for k, stage in enumerate(names):
            ctl = [p.name for p in case.stack.parts_by_group[stage] if _is_control(p.name)]
            assert all(n.endswith(source) for n in ctl), ctl
            assert sum(n.startswith("jet vanes") for n in ctl) == 1, ctl
            assert any(n.startswith("RCS") for n in ctl) == (k == len(names) - 1), ctl
            growth = [p.name for p in case.stack.parts_by_group[stage]
                      if p.name.startswith("mass growth allowance, control hardware")]  # fmt: skip
            assert len(growth) == 1, (stage, growth)

    def others(case):
        return {
            (g_, p.name): p.mass_kg
            for g_, ps in case.stack.parts_by_group.items()
            for p in ps
            if not _is_control(p.name) and "growth" not in p.name
        }

    og, oi = others(case_g), others(case_i)
    del og[("stage2", "fins")]
    assert og.keys() == oi.keys()
    for key, m in oi.items():
        # the interstage is sized on the mass it carries, which the hardware changes by
        # under 0.5 %; its mass follows within that
        tol = 5e-3 * m if key[1] == "interstage" else 1e-9
        assert og[key] == pytest.approx(m, abs=tol), key


@pytest.mark.slow
def test_sized_design_reaches_orbit_with_gnc_in_the_loop():
    """Closed loop end to end (regression on the 6-DOF flight): the sized design flown by
    the flight software on its jet vanes and hydrazine RCS (no ideal torque) reaches the
    400 km, 45 deg target, perigee and apogee within 5 km and the inclination within
    0.05 deg. The delta-v left covers the worst case of the robustness table, stage-3 dry
    mass +10 %, whose cost is the rocket equation's on the stages' loaded and burnt-out masses
    (Tsiolkovsky; Sutton & Biblarz eq. 4-7; flown, the table's case keeps the difference).
    No actuator is asked for more than it has beyond transients: saturated under 2 s in all
    (the stage-1 kick onset, the hot-staging ignitions, the RCS alone in the 5 s coast after
    the stage-2 burnout), the vanes within their 20 deg limit, the RCS not emptied."""
    from hylaunch.cases.launcher import fly_launcher, load_launcher
    from hylaunch.report.summary import insertion_summary

    fl = fly_launcher(load_launcher(GNC_FILE))
    s = {**fl.summary, **insertion_summary(fl.result, fl.case.stack, fl.case.environment.planet)}
    keys = ("perigee_km", "apogee_km", "inclination_deg", "max_vane_deflection_deg",
            "actuator_saturation_s", "rcs_propellant_kg", "margin_dv_m_s",
            "liftoff_mass_kg", "actuator_saturation_worst")  # fmt: skip
    print({k: s[k] for k in keys})
    assert s["control"] == "actuators" and s["mission_achieved"]
    assert abs(s["insertion_error_perigee_km"]) < 5.0
    assert abs(s["insertion_error_apogee_km"]) < 5.0
    assert abs(s["insertion_error_inclination_deg"]) < 0.05
    assert s["actuator_saturation_s"] < 2.0
    stack = fl.case.stack
    last = {c.stage: c for c in stack.configurations}  # stage 3 after the fairing jettison
    lay = stack.stages[-1]
    extra = 0.1 * (sum(p.mass_kg for p in stack.parts_by_group[lay.name]) + lay.motor.final_mass_kg)

    def dv(d3):
        total = 0.0
        for c in last.values():
            t, f, m = (
                np.asarray(a) for a in (c.motor.time_s, c.motor.thrust_vac_N, c.motor.mdot_kg_s)
            )
            c_eff = np.trapezoid(f, t) / np.trapezoid(m, t)
            total += c_eff * math.log((c.initial_mass_kg + d3) / (c.final_mass_kg + d3))
        return total

    assert s["margin_dv_m_s"] > dv(0.0) - dv(extra)
    assert s["max_vane_deflection_deg"] <= 20.0 + 1e-9
    assert s["rcs_depleted_at_s"] is None
    assert s["rcs_propellant_kg"] < fl.case.plan.gnc.rcs_propellant_kg
    assert s["margin_dv_m_s"] > 0.0


EXAMPLES = SIZED.parents[1]
SHIPPED = EXAMPLES / "seed_launcher_400km.toml"
SHIPPED_IDEAL = EXAMPLES / "missions" / "seed_launcher_400km_ideal.toml"


def _body(path: Path, motor_dir: str) -> str:
    """The launcher file from its ``kind`` line on, its motor paths reduced to the name."""
    text = path.read_text(encoding="utf-8")
    text = text[text.index('kind = "launcher"') :]
    return text.replace(f'motor_file = "{motor_dir}', 'motor_file = "')


def test_shipped_400km_files_are_the_sized_design():
    """Invariant (fast, no flight): the shipped 400 km example is the sized design flown with
    the flight software, sized/400km/sized_launcher_gnc.toml, and its ideal-loop form the
    sizer's own sized_launcher.toml: the same text from the ``kind`` line on, the motor
    paths aside (the files in ``motors/sized400_stageK.toml`` beside them, byte-identical
    to the sizer's ``sized_stageK.toml``), so that a re-sizing not carried into them fails
    here; the loaded stacks weigh the same (1e-9 kg)."""
    from hylaunch.cases.launcher import load_launcher

    for k in (1, 2, 3):
        shipped = EXAMPLES / "motors" / f"sized400_stage{k}.toml"
        assert shipped.read_bytes() == (SIZED / "motors" / f"sized_stage{k}.toml").read_bytes()
    for ship, sized, rel in (
        (SHIPPED, GNC_FILE, "motors/"),
        (SHIPPED_IDEAL, IDEAL_FILE, "../motors/"),
    ):
        got = _body(ship, rel).replace('motor_file = "sized400_stage', 'motor_file = "sized_stage')
        assert got == _body(sized, "motors/"), ship.name
        m_ship = load_launcher(ship).stack.liftoff_mass_kg
        assert m_ship == pytest.approx(load_launcher(sized).stack.liftoff_mass_kg, abs=1e-9)
