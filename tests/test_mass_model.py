"""Complete stage mass model (propulsion.mass_model) and its use in the stack."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from hylaunch.errors import ConfigError
from hylaunch.propulsion import mass_model as mm
from hylaunch.propulsion.design_common import ASSUMPTIONS
from hylaunch.propulsion.tanks import get_alloy

ROOT = Path(__file__).resolve().parents[1]
SEED = ROOT / "examples" / "seed_launcher.toml"
A = mm.MASS_MODEL_ASSUMPTIONS


def test_electric_drive_closed_form():
    """Closed form: the brief's stage-2 pump, 37.5 kW shaft for 180 s (6.75 MJ)."""
    d = mm.electric_drive(37.5e3, 180.0)
    p_e = 37.5e3 / (0.95 * 0.95)
    assert d["energy_J"] == pytest.approx(p_e * 180.0, rel=1e-12)
    # energy-limited: 1.2 x 7.48 MJ / (130 Wh/kg) = 19.2 kg (power alone would need 8.3 kg)
    assert d["battery_kg"] == pytest.approx(1.2 * p_e * 180.0 / (130.0 * 3600.0), rel=1e-12)
    assert d["motor_kg"] == pytest.approx(7.5, rel=1e-12)
    # a 1 s burn is power-limited: 1.2 P_e / 6 kW/kg
    assert mm.electric_drive(37.5e3, 1.0)["battery_kg"] == pytest.approx(1.2 * p_e / 6000.0)


def test_pump_power_is_the_design_relation():
    """Invariant: the shaft power is the motor design's mdot dp / (rho eta), dp from the
    0.5 MPa tank to (1 + 0.2) x 1.25 pc; stage 2 of Table 1 gives the design's 37.5 kW."""
    P = mm.pump_shaft_power_W(6.420127215, 3.0e6, 1141.0)
    dp = (1 + ASSUMPTIONS["injector_dp_fraction"]) * ASSUMPTIONS["meop_factor"] * 3.0e6 - 0.5e6
    assert P == pytest.approx(6.420127215 * dp / (1141.0 * 0.6), rel=1e-12)
    assert P == pytest.approx(37511.7, rel=1e-5)  # regression: design_hybrid's pump_power_W


def test_gas_generator_enthalpy_drop():
    """Closed form: dh = cp T0 (1 - PR^(-(g-1)/g)), cp = g/(g-1) R/M."""
    d = mm.gas_generator_drive(37.5e3, 180.0)
    g = 1.27
    cp = g / (g - 1) * 8.314462618 / 0.022
    dh = cp * 1020.0 * (1 - 20.0 ** (-(g - 1) / g))
    assert d["dh_J_kg"] == pytest.approx(dh, rel=1e-6)
    assert d["propellant_kg"] == pytest.approx(37.5e3 * 180.0 / (0.5 * dh), rel=1e-6)


def test_end_closures_membrane_and_plate():
    """Closed forms: two hemispherical heads are a thin sphere, m = 3/2 rho p V / sigma
    (membrane p R / (2 t)); the injector plate's clamped-edge stress 3 q a^2 / (4 t^2) equals
    the allowable."""
    al = get_alloy("al2219-t87")
    pc, R = 3.0e6, 0.5
    c = mm.end_closures(pc, R, al, min_gauge_m=1e-6)
    p = ASSUMPTIONS["meop_factor"] * pc
    sigma = min(al.ultimate / 1.5, al.yield_ / 1.25)
    V = 4.0 / 3.0 * math.pi * R**3
    assert c["heads_kg"] == pytest.approx(1.5 * al.density * p * V / sigma, rel=1e-12)
    a, q = 0.5 * R, ASSUMPTIONS["injector_dp_fraction"] * p
    assert 3 * q * a * a / (4 * c["plate_m"] ** 2) == pytest.approx(sigma, rel=1e-12)
    # the minimum gauge governs a low pressure
    assert mm.end_closures(1e4, R, al)["head_wall_m"] == 1.5e-3


def test_ablative_nozzle_closed_forms():
    """Closed forms: at zero burn time the liner is t_min over the annulus pi (R^2 - R_t^2)
    plus the cone pi (R_e^2 - R_t^2) / sin(alpha); the burn-time term is
    k r t_b 2 pi R_t^1.8 [r^0.2 / 0.2] per section (/ sin alpha on the cone), so the mass
    is linear in t_b. The midpoint rule on 200 rings is within 1e-4 of the integral."""
    Rc, Rt, Re, al = 0.32, 0.04, 0.13, math.radians(15.0)
    rho, t_min = A["ablative_density_kg_m3"], A["ablative_min_m"]
    rho_h = get_alloy("al2219-t87").density * A["nozzle_housing_m"]
    area = math.pi * (Rc**2 - Rt**2) + math.pi * (Re**2 - Rt**2) / math.sin(al)
    m0 = mm.ablative_nozzle_mass(Rc, Rt, Re, al, 0.0)
    assert m0 == pytest.approx((rho * t_min + rho_h) * area, rel=1e-9)
    t_b = 180.0
    depth = A["char_design_factor"] * A["char_rate_m_s"] * t_b

    def F(r):
        return r**0.2 / 0.2

    graded = 2 * math.pi * Rt**1.8 * ((F(Rc) - F(Rt)) + (F(Re) - F(Rt)) / math.sin(al))
    m1 = mm.ablative_nozzle_mass(Rc, Rt, Re, al, t_b)
    assert m1 - m0 == pytest.approx(rho * depth * graded, rel=1e-4)
    m2 = mm.ablative_nozzle_mass(Rc, Rt, Re, al, 2 * t_b)
    assert m2 - m1 == pytest.approx(m1 - m0, rel=1e-9)


def test_boil_off_and_published_latent_heat():
    """Published case: the latent heat of O2 at 1 atm is 6.82 kJ/mol (NIST Webbook), i.e.
    213.1 kJ/kg; tolerance 0.5 % (the Webbook's rounding and the equation of state).
    Closed form: boil-off = k dT / delta x A t / L."""
    L = mm.latent_heat_J_kg("Oxygen")
    assert L == pytest.approx(6820.0 / 0.0319988, rel=5e-3)
    m = mm.boil_off(7.0, 90.17, 1.0, 800.0, L)
    q = 0.025 * (300.0 - 90.17) / (1.0 / 32.0)
    assert m == pytest.approx(q * 7.0 * 800.0 / L, rel=1e-12)
    with pytest.raises(ConfigError, match="cryo_insulation_kg_m2"):
        mm.boil_off(7.0, 90.17, 0.0, 800.0, L)


def test_mga_table_ordering_and_ranges():
    """Invariant: the MGA falls with maturity in every category, is zero for measured
    hardware and for propellant; the estimated-maturity values sit in the standard's
    ranges (structure 18-25 %, harness 50-100 %)."""
    for cat, row in mm.MGA_PERCENT.items():
        assert list(row) == sorted(row, reverse=True), cat
        assert row[-1] == 0.0
    assert 18.0 <= mm.mga_percent("structure", "estimated") <= 25.0
    assert 50.0 <= mm.mga_percent("harness", "estimated") <= 100.0
    assert mm.mga_percent("propellant", "estimated") == 0.0
    with pytest.raises(ConfigError, match=r"structures\.maturity"):
        mm.mga_percent("structure", "guessed")


def _stage(kind="hybrid", **kw):
    base = dict(burn_time_s=180.0, pc_Pa=3e6, case_radius_m=0.32, throat_radius_m=0.04,
                exit_radius_m=0.126, half_angle_rad=math.radians(15), length_m=6.9,
                feed="pump", mdot_ox_kg_s=6.42, oxidizer="lox", oxidizer_T_K=90.17,
                fuel_T_K=90.69, tank_radius_m=0.32, tank_length_m=3.48, case_length_m=2.94,
                basic_dry_kg=178.0, basic_avionics_kg=8.0)  # fmt: skip
    base.update(kw)
    return mm.StageMassInputs("s", kind, **base)


def test_stage_items_kinds_and_mga_sum():
    """Invariant: a solid gets no pump, closures or boil-off lines; a curve stage only the
    generic ones; the MGA line is the sum of MGA% x mass over the basic and added dry lines;
    a restart adds its lines only with burns > 1."""
    hy = mm.stage_mass_items(_stage())
    names = {i.name for i in hy}
    assert any(n.startswith("pump drive: battery") for n in names)
    assert any("boil-off" in n for n in names)
    mga = hy[-1]
    assert mga.category == "growth"
    expect = 21.5 * (178.0 - 8.0) + 25.0 * 8.0
    expect += sum(mm.mga_percent(i.category, "estimated") * i.mass_kg for i in hy[:-1])
    assert mga.mass_kg == pytest.approx(expect / 100.0, rel=1e-12)
    so = {i.name for i in mm.stage_mass_items(_stage("solid", feed=""))}
    assert not any("pump" in n or "closures" in n or "boil-off" in n for n in so)
    cu = {i.name for i in mm.stage_mass_items(_stage("curve", throat_radius_m=0.0))}
    assert cu == {"harness", "flight termination system", "mass growth allowance (estimated)"}
    assert not any("restart" in i.name for i in hy)
    assert any("restart" in i.name for i in mm.stage_mass_items(_stage(burns=2)))
    gg = {i.name for i in mm.stage_mass_items(_stage(), pump_drive="gas-generator")}
    assert "pump drive: gas-generator propellant (H2O2)" in gg
    with pytest.raises(ConfigError, match="pump_drive"):
        mm.stage_mass_items(_stage(), pump_drive="steam")


@pytest.fixture(scope="module")
def seed_cases(tmp_path_factory):
    """The seed launcher as shipped and a copy with the complete model and stage 3 restarting."""
    import sys

    from hylaunch.cases.launcher import load_launcher

    sys.path.insert(0, str(ROOT / "benchmarks"))
    from mass_model_table1 import complete_copy

    p = tmp_path_factory.mktemp("mm") / "seed_complete.toml"
    p.write_text(complete_copy(SEED.read_text(), "estimated", SEED.parent))
    return load_launcher(SEED), load_launcher(p)


def test_seed_basic_unchanged_and_complete_adds_every_line(seed_cases):
    """Regression: the shipped file keeps its inert fractions (15.6 / 11.1 / 14.2 %, the
    basic model with the attitude-control hardware of the closed-loop flight: stage-2 fins,
    jet vanes, RCS). Conservation: the complete model's lift-off mass is the basic one plus
    every added line (the stage-1 boil-off would be the only one dropped; stage 1 is solid);
    the boil-off rides in the stage below and is not in any stage's inert fraction."""
    basic, full = seed_cases
    fb = [s["inert_fraction"] for s in basic.stack.summary()["stages"]]
    assert fb == pytest.approx([0.1556, 0.1114, 0.1420], abs=5e-4)
    lines = full.stack.info["mass_model"]
    added = sum(i.mass_kg for v in lines.values() for i in v)
    # the file flies [gnc] actuators: the basic stack carries their hardware as parts, the
    # complete one books the same hardware as its lines instead (once, plus its MGA)
    gnc_parts = ("jet vanes and servos", "throttle valve", "rcs (thrusters, ullage, loaded tank)")
    hw = sum(p.mass_kg for ps in basic.stack.parts_by_group.values() for p in ps
             if p.name in gnc_parts)  # fmt: skip
    assert hw > 0.0 and full.stack.info["control_hardware"] == "[gnc]"
    assert full.stack.liftoff_mass_kg - basic.stack.liftoff_mass_kg == pytest.approx(
        added - hw, rel=1e-9
    )
    ff = [s["inert_fraction"] for s in full.stack.summary()["stages"]]
    assert all(a > b for a, b in zip(ff, fb, strict=True))
    g2 = full.stack.parts_by_group["stage2"]
    vented = [p for p in g2 if p.name.startswith("vented:")]
    assert len(vented) == 1 and "stage3" in vented[0].name
    assert basic.stack.info["mass_model"] == {}
    assert any("restart" in i.name for i in lines["stage3"])
