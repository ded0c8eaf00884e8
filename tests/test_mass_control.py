"""The attitude-control hardware in the complete mass model: its sizing relations
(vehicle.actuator_sizing), booked once whether [gnc] or the defaults define it, with its
own growth-allowance line."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pytest

from hylaunch.errors import ConfigError
from hylaunch.propulsion import mass_model as mm
from hylaunch.units import G0
from hylaunch.vehicle import actuators as act
from hylaunch.vehicle.actuator_sizing import VANE_SIZING, size_jet_vanes, size_rcs

ROOT = Path(__file__).resolve().parents[1]
SIZED = ROOT / "examples" / "sized" / "400km" / "sized_launcher.toml"


def _jet(thrust_N=25.0e3, mdot=9.0, exit_area=0.05, gamma=1.2, area_ratio=10.0):
    return act.exit_state(thrust_N, mdot, exit_area, gamma, act.exit_mach(area_ratio, gamma))


def test_vanes_give_the_side_force_they_are_sized_for():
    """Closed form: one pair at the servo stop gives f x F_vac of side force (the lift of
    vane_force, linear theory), the aspect ratio of the base set is kept, and a jet of the
    same exit state through a nozzle of k times the exit area (k times the thrust and flow)
    gets vanes of sqrt(k) times the chord: S scales with A_e."""
    jet = _jet()
    r_e = math.sqrt(0.05 / math.pi)
    v = size_jet_vanes(jet, 25.0e3, r_e, 0.02)
    lift, _ = act.vane_force(v, jet, v.max_deflection_rad)
    assert 2.0 * lift == pytest.approx(0.02 * 25.0e3, rel=1e-12)
    base = act.JetVaneParams()
    assert v.span_m / v.chord_m == pytest.approx(base.span_m / base.chord_m, rel=1e-12)
    assert v.span_m < VANE_SIZING["max_span_exit_radii"] * r_e  # not capped here
    big = size_jet_vanes(_jet(4 * 25.0e3, 4 * 9.0, 4 * 0.05), 4 * 25.0e3, 2 * r_e, 0.02)
    assert big.chord_m == pytest.approx(2.0 * v.chord_m, rel=1e-12)
    # the ring is the exit circumference at 1.96 kg/m
    assert v.mount_mass_kg == pytest.approx(2 * math.pi * r_e * 7850 * 0.025 * 0.010, rel=1e-12)


def test_vane_thickness_servo_and_span_cap():
    """Closed forms: where bending governs, the root stress 6 M / (c t^2) with
    M = L_max b / 2 equals the allowable; the servo carries the hinge moment L_max x 0.1 c
    at 25 N m/kg; a span beyond half the exit radius is capped there."""
    jet = _jet(thrust_N=60.0e3, mdot=21.0, exit_area=0.4, area_ratio=28.0)
    r_e = math.sqrt(0.4 / math.pi)
    v = size_jet_vanes(jet, 60.0e3, r_e, 0.05)
    lift = jet.dynamic_pressure_Pa * v.chord_m * v.span_m * act.lift_slope_per_rad(v, jet)
    lift *= v.max_deflection_rad
    t_bend = math.sqrt(3.0 * lift * v.span_m / (v.chord_m * VANE_SIZING["vane_allowable_Pa"]))
    assert v.thickness_m == pytest.approx(max(t_bend, act.JetVaneParams().thickness_m), 1e-12)
    if t_bend > act.JetVaneParams().thickness_m:
        stress = 6.0 * (0.5 * lift * v.span_m) / (v.chord_m * v.thickness_m**2)
        assert stress == pytest.approx(VANE_SIZING["vane_allowable_Pa"], rel=1e-12)
    hinge = lift * 0.1 * v.chord_m
    assert v.servo_mass_kg == pytest.approx(max(0.2, hinge / 25.0), rel=1e-12)
    tiny_exit = size_jet_vanes(jet, 60.0e3, 0.05, 0.05)
    assert tiny_exit.span_m == pytest.approx(0.5 * 0.05, rel=1e-12)
    with pytest.raises(ConfigError, match="vane_side_force_fraction"):
        size_jet_vanes(jet, 60.0e3, r_e, 0.5)


def test_rcs_sizing_closed_form():
    """Closed form: F = I w_n^2 theta / (2 arm) for the most demanding coast;
    m = k sum 2 I (w_tip + 2 n w_slew) / (arm Isp g0)."""
    coasts = [(20000.0, 150.0, 5.0, 0), (400.0, 20.0, 1.5, 1)]
    p, m = size_rcs(coasts, 0.22, act.HYDRAZINE)
    wn, th = 0.5, math.radians(5.0)
    assert p.thrust_N == pytest.approx(20000.0 * wn**2 * th / (2 * 5.0), rel=1e-12)
    assert p.pitch_arm_m == 5.0 and p.roll_arm_m == 0.22 and p.propellant is act.HYDRAZINE
    w_t, w_s = math.radians(2.0), math.radians(3.0)
    h = 2 * 20000.0 * w_t / 5.0 + 2 * 400.0 * (w_t + 2 * w_s) / 1.5
    assert m == pytest.approx(3.0 * h / (220.0 * G0), rel=1e-12)
    # a small stack asks less than the 1 N floor
    assert size_rcs([(10.0, 1.0, 1.0, 1)], 0.2)[0].thrust_N == 1.0


def _sections(path: Path, **structures):
    from hylaunch.vehicle.stage_config import VehicleSections

    d = tomllib.loads(path.read_text())
    d["structures"] = {**d.get("structures", {}), **structures}
    return VehicleSections.model_validate(
        {k: d[k] for k in ("stage", "fairing", "payload", "structures")}
    )


@pytest.fixture(scope="module")
def sized_stacks():
    """The sized 400 km vehicle with its sized default hardware, and the same vehicle told
    by a [gnc] section to fly exactly that hardware."""
    from hylaunch.gnc.flight_software import GncParams, StageHardware
    from hylaunch.vehicle.stack import build_stack

    sec = _sections(SIZED, control_hardware=True)
    default = build_stack(sec, SIZED.parent, aero=False)
    hw = _sized_hardware(sec)
    vanes = [hw[k][0] for k in sorted(hw)]
    rcs, load = hw[len(hw) - 1][1], hw[len(hw) - 1][2]
    gnc = GncParams(control="actuators", stages=tuple(StageHardware(v) for v in vanes), rcs=rcs,
                    rcs_propellant_kg=load)  # fmt: skip
    from_gnc = build_stack(_sections(SIZED, control_hardware=False), SIZED.parent, aero=False,
                           gnc=gnc)  # fmt: skip
    return default, from_gnc


def _sized_hardware(sec):
    """{stage index: [vanes, rcs, rcs propellant]} the stack sizes for ``sec`` (the stack's
    own sized_control_hardware, recorded while it builds)."""
    from hylaunch.vehicle import stack as stk

    captured = {}
    real = stk.sized_control_hardware

    def record(*a, **k):
        captured.update(real(*a, **k))
        return captured

    stk.sized_control_hardware = record
    try:
        stk.build_stack(sec, SIZED.parent, aero=False)
    finally:
        stk.sized_control_hardware = real
    return captured


def test_same_hardware_booked_once_from_gnc_or_defaults(sized_stacks):
    """Invariant: the sized default hardware and a [gnc] section flying exactly that
    hardware give the same lines (masses, MGA) and the same lift-off mass; each stage holds
    one vane set and the top stage one RCS, whichever defines them."""
    default, from_gnc = sized_stacks
    assert default.info["control_hardware"] == "sized"
    assert from_gnc.info["control_hardware"] == "[gnc]"
    for name, items in default.info["mass_model"].items():
        other = from_gnc.info["mass_model"][name]
        # the same lines, each naming where its hardware came from
        assert [i.name.replace("(sized)", "([gnc])") for i in items] == [i.name for i in other]
        assert [i.mass_kg for i in items] == pytest.approx([i.mass_kg for i in other], rel=1e-12)
    assert from_gnc.liftoff_mass_kg == pytest.approx(default.liftoff_mass_kg, rel=1e-12)
    for st in (default, from_gnc):
        for g, parts in st.parts_by_group.items():
            n_vanes = sum(p.name.startswith("jet vanes and servos") for p in parts)
            n_rcs = sum(p.name.startswith("RCS thrusters") for p in parts)
            if g.startswith("stage"):
                assert n_vanes == 1
                assert n_rcs == (1 if g == "stage3" else 0)


def test_control_hardware_has_its_own_growth_line(sized_stacks):
    """Invariant: the stage's MGA line is the same with and without the control lines, and
    the control MGA line is sum MGA% x mass over them (propellant and pressurant none)."""
    default, _ = sized_stacks
    for items in default.info["mass_model"].values():
        ctrl = [i for i in items if i.relation.startswith("sized:")]
        assert ctrl
        line = [i for i in items if i.name.startswith("mass growth allowance, control")]
        assert len(line) == 1
        expect = sum(mm.mga_percent(i.category, "estimated") * i.mass_kg for i in ctrl) / 100
        assert line[0].mass_kg == pytest.approx(expect, rel=1e-12)
    s = mm.StageMassInputs("s", "curve", 10.0, length_m=3.0, basic_dry_kg=50.0)
    vanes = act.JetVaneParams()
    from hylaunch.vehicle.stack import control_items

    c = tuple(control_items(vanes, None, act.RcsParams(), 1.0, "test"))
    with_c, without = mm.stage_mass_items(s, control=c), mm.stage_mass_items(s)
    assert with_c[-2] == without[-1]  # the stage's own MGA line, unchanged
    assert with_c[-1].mass_kg == pytest.approx(
        (21.5 * vanes.mass_kg + 21.5 * c[1].mass_kg) / 100, rel=1e-12
    )


def test_gnc_file_books_its_hardware_once():
    """Invariant: a launcher file with [gnc] control = "actuators" and the complete model
    carries each piece of its [gnc] hardware once (as mass-model lines: with_gnc_hardware
    adds no parts on top), whatever control_hardware says."""
    from hylaunch.cases.launcher import load_launcher

    case = load_launcher(ROOT / "examples" / "sized" / "400km" / "sized_launcher_gnc.toml")
    st = case.stack
    assert st.info["control_hardware"] == "[gnc]"
    names = [p.name for ps in st.parts_by_group.values() for p in ps]
    assert names.count("jet vanes and servos ([gnc])") == 3
    assert names.count("RCS thrusters and tank ([gnc])") == 1
    assert "rcs (thrusters, ullage, loaded tank)" not in names
    g = case.plan.gnc
    booked = {n: next(i for i in v if i.name == "jet vanes and servos ([gnc])").mass_kg
              for n, v in st.info["mass_model"].items()}  # fmt: skip
    assert list(booked.values()) == pytest.approx([hw.vanes.mass_kg for hw in g.stages], 1e-12)


def test_sized_defaults_regression():
    """Regression: the sized default hardware of the Table-1 launcher with the complete
    model (its motors without a [gnc] section, so that the defaults apply): vanes per stage,
    the stage-3 RCS and the stage masses; and the invariant that the smallest jet gets the
    lightest vanes."""
    from hylaunch.vehicle.stack import build_stack, table1_motors, table1_sections
    from hylaunch.vehicle.stage_config import StructuresConfig

    sec = table1_sections().model_copy(
        update={"structures": StructuresConfig(mass_model="complete")}
    )
    st = build_stack(sec, motors=list(table1_motors()), aero=False)
    lines = st.info["mass_model"]
    name = "jet vanes and servos (sized)"
    vane = [next(i.mass_kg for i in lines[n] if i.name == name) for n in lines]
    assert vane[2] < vane[1] and vane[2] < vane[0]
    assert vane == pytest.approx(REGRESSION_VANES_KG, rel=1e-6)
    rcs = [i.mass_kg for i in lines["stage3"] if i.name.startswith("RCS")]
    assert rcs == pytest.approx(REGRESSION_RCS_KG, rel=1e-6)
    # the stage masses they end up in (structure and added lines; lift-off)
    summ = st.summary()
    assert [s["structure_kg"] for s in summ["stages"]] == pytest.approx(
        [137.31814, 78.89205, 41.98001], rel=1e-6
    )
    assert summ["liftoff_mass_kg"] == pytest.approx(4609.1453, rel=1e-7)


# sized on this code: 78 x 59, 80 x 60 and 48 x 36 mm vanes; 31.8 N thrusters and 1.05 kg
# of nitrogen (+ 0.09 kg left in the tank at 2 MPa)
REGRESSION_VANES_KG = [3.706150, 3.840931, 2.061543]
REGRESSION_RCS_KG = [3.343312, 1.133975]


def test_bad_sizing_keys_name_their_path(tmp_path):
    """Bad input: the sizing keys are validated with their key path and range; the CLI
    exits 2 with a one-line error and writes nothing."""
    import subprocess
    import sys

    from hylaunch.cases.launcher import load_launcher

    text = SIZED.read_text().replace('motor_file = "', f'motor_file = "{SIZED.parent.as_posix()}/')
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("[structures]\n", "[structures]\nvane_side_force_fraction = 0.5\n"))
    with pytest.raises(ConfigError, match="vane_side_force_fraction"):
        load_launcher(bad)
    bad.write_text(text.replace("[structures]\n", '[structures]\nrcs_propellant = "steam"\n'))
    with pytest.raises(ConfigError, match="rcs_propellant"):
        load_launcher(bad)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "hylaunch", "fly", str(bad), "--out", str(out)],
                       capture_output=True, text=True)  # fmt: skip
    assert r.returncode == 2 and "rcs_propellant" in r.stderr and "Traceback" not in r.stderr
    assert not out.exists()
