"""Complete stage mass model: the items the basic motor budget leaves out, each a relation
with its source, and the mass growth allowance (MGA) by design maturity.

The basic budget (:func:`hylaunch.propulsion.design.design_hybrid`,
:func:`hylaunch.propulsion.solid_design.design_solid` and the stack's structures) counts the
tank, case, insulation, a 10 kg/m^2 nozzle wall, the pump at 10 kW/kg, the pressurant and a
5 % misc allowance. :func:`stage_mass_items` adds, per stage, as separate lines
(docs/mass_model.md):

- pump drive (electric: motor, inverter and battery from the shaft power and the burn time;
  or a hydrogen-peroxide gas generator with its propellant),
- the hybrid chamber's end closures (hemispherical heads) and injector plate,
- the nozzle's increment for a long burn (ablative liner graded with the convective heat
  flux, plus its housing, less the basic nozzle wall),
- the attitude-control hardware, passed in by the caller as lines (jet vanes and servos,
  throttle valve, the RCS with its propellant: the ``[gnc]`` hardware, else the defaults
  sized with the stage, :func:`hylaunch.vehicle.stack.control_items`), with its own MGA line,
- restart and settling hardware of a stage that burns more than once,
- harness, flight termination system,
- LOX boil-off between the end of topping and the stage's ignition (heat leak through the
  tank foam), the solid-methane grain's cooling coil,
- the mass growth allowance of every dry item by subsystem and maturity (AIAA S-120A-2015).

Pure functions on floats; every number is in :data:`MASS_MODEL_ASSUMPTIONS` or
:data:`MGA_PERCENT` with its source, or flagged there as an assumption.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from hylaunch.errors import ConfigError
from hylaunch.propulsion.design_common import ASSUMPTIONS
from hylaunch.propulsion.tanks import Alloy, get_alloy, wall_thickness
from hylaunch.units import G0

MATURITIES = ("estimated", "layout", "pre-release", "released", "existing", "actual")

#: MGA [%] by subsystem category and design maturity, the midpoints of the ranges of the
#: AIAA S-120A-2015 table (Mass Properties Control for Space Systems, table of MGA by
#: maturity code E/L/P/C/X/A) AS REPRODUCED IN SECONDARY SOURCES (the table inherited from
#: AIAA R-020A-1999); the standard's own text was not available here. Ranges used:
#: structure, propulsion, thermal and mechanisms E 18-25, L 10-20, P 4-8, C 2-4, X 1-2, A 0;
#: batteries E 20-25, L 15-20, P 5-10, C 3-5, X 1-3; wire harness E 50-100, L 25-50,
#: P 10-25, C 3-5, X 1-3; electronic boxes (5-15 kg class) E 20-30, L 10-20, P 5-10, C 3-5,
#: X 1-3. Propellants, pressurant and vented oxidiser carry no MGA.
MGA_PERCENT: dict[str, tuple[float, ...]] = {
    "structure": (21.5, 15.0, 6.0, 3.0, 1.5, 0.0),
    "propulsion": (21.5, 15.0, 6.0, 3.0, 1.5, 0.0),
    "thermal": (21.5, 15.0, 6.0, 3.0, 1.5, 0.0),
    "mechanisms": (21.5, 15.0, 6.0, 3.0, 1.5, 0.0),
    "battery": (22.5, 17.5, 7.5, 4.0, 2.0, 0.0),
    "harness": (75.0, 37.5, 17.5, 4.0, 2.0, 0.0),
    "avionics": (25.0, 15.0, 7.5, 4.0, 2.0, 0.0),
}
NO_MGA = ("propellant", "vented")

MASS_MODEL_ASSUMPTIONS = {
    # electric pump drive (the cycle of Soldà & Lentini, J. Propul. Power 24(6), 2008,
    # doi:10.2514/1.35074; Rachov, Tacca & Lentini, J. Propul. Power 29(5), 2013,
    # doi:10.2514/1.B34714). Li-Po cells 6.0 kW/kg and 130 Wh/kg with a 1.2 battery sizing
    # margin: the Li-Po row and margin of a published comparison of feed systems built on
    # those papers (values of marketed cells). Motor 5 kW/kg, inverter 60 kW/kg, efficiencies
    # 0.95 / 0.95: ASSUMPTIONS of the order used in those studies.
    "battery_W_per_kg": 6000.0,
    "battery_J_per_kg": 130.0 * 3600.0,
    "battery_margin": 1.2,
    "e_motor_W_per_kg": 5000.0,
    "inverter_W_per_kg": 60000.0,
    "e_motor_efficiency": 0.95,
    "inverter_efficiency": 0.95,
    # gas generator: 90 % hydrogen peroxide decomposed on a catalyst, ~1020 K, molar mass
    # 22 g/mol, gamma 1.27 (ASSUMPTIONS, decomposition values of the order of Sutton &
    # Biblarz, Rocket Propulsion Elements, 9th ed., monopropellant table); turbine pressure
    # ratio 20, efficiency 0.5 (small turbines: Humble, Henry & Larson, Space Propulsion
    # Analysis and Design, 1995, ch. 5-6 give 0.4-0.7); tank + GG + turbine hardware 0.5 x
    # the GG propellant (ASSUMPTION)
    "gg_T_K": 1020.0,
    "gg_molar_mass_kg_mol": 0.022,
    "gg_gamma": 1.27,
    "turbine_pressure_ratio": 20.0,
    "turbine_efficiency": 0.5,
    "gg_hardware_factor": 0.5,
    # hybrid end closures: hemispherical heads of the case alloy at MEOP (membrane
    # p R / (2 t), Roark table 13.1); injector face: a flat plate of radius
    # injector_radius_fraction x R_case, edge clamped, uniform injector drop (Roark,
    # table 11.2: sigma = 3 q a^2 / (4 t^2) at the edge); forward-dome insulation at the
    # case insulation's areal density (the aft end is the nozzle's annulus)
    "injector_radius_fraction": 0.5,
    # ablative nozzle: liner thickness t = t_min + k_char r_char t_b (R_t / r)^1.8 (the
    # convective flux falls as (A_t / A)^0.9, Bartz; Sutton & Biblarz, ch. 8), silica-phenolic
    # 1750 kg/m^3; throat char rate 0.1 mm/s and design factor 2 on the char depth:
    # ASSUMPTIONS (order of magnitude for phenolic ablatives); t_min 3 mm; aluminium housing
    # 1.5 mm over the liner
    "char_rate_m_s": 1.0e-4,
    "char_design_factor": 2.0,
    "ablative_min_m": 3.0e-3,
    "ablative_density_kg_m3": 1750.0,
    "nozzle_housing_m": 1.5e-3,
    # restart (per extra burn): igniter 1.0 kg, oxidiser shut-off / restart valve 0.5 kg
    # (ASSUMPTIONS); settling: ullage thrust 20 N for 10 s on the cold-gas RCS (the flight
    # software's defaults, [gnc] ullage_thrust_N, ullage_s), Isp 73 s (Sutton & Biblarz)
    "restart_igniter_kg": 1.0,
    "restart_valve_kg": 0.5,
    "ullage_thrust_N": 20.0,
    "ullage_s": 10.0,
    "ullage_isp_s": 73.0,
    # harness: 1.0 kg per metre of stage length, at least 2 kg; flight termination: 4.0 kg
    # per stage (two command receivers, antennas, safe-and-arm, battery, linear shaped
    # charge): ASSUMPTIONS (no published per-stage figure for this class was found)
    "harness_kg_per_m": 1.0,
    "harness_min_kg": 2.0,
    "fts_kg": 4.0,
    # LOX boil-off: conduction through the tank foam, q = k dT / delta; polyurethane-class
    # foam k = 0.025 W/(m K), 32 kg/m^3 (so delta = areal density / 32); ambient 300 K;
    # 600 s from the end of topping to lift-off and 10 s per staging (ASSUMPTIONS; the file's
    # separation + ignition delays); latent heat from CoolProp
    "foam_k_W_mK": 0.025,
    "foam_density_kg_m3": 32.0,
    "ambient_T_K": 300.0,
    "pad_hold_s": 600.0,
    "staging_s": 10.0,
    # solid-methane grain cooling (ASSUMPTION): an LN2 coil on the case wall fed from the pad,
    # 8 mm x 0.7 mm aluminium tube at 100 mm pitch (10 m of tube per m^2) with its LN2 left
    # in the tube after the umbilical disconnects
    "coil_tube_od_m": 8.0e-3,
    "coil_tube_wall_m": 0.7e-3,
    "coil_tube_m_per_m2": 10.0,
    "ln2_density_kg_m3": 808.0,
}


@dataclass(frozen=True)
class MassItem:
    """One line of a stage's mass model.

    Attributes
    ----------
    name : label; category : MGA category (:data:`MGA_PERCENT` keys) or "propellant" /
        "vented" (no MGA); mass_kg : [kg]
    where : "aft" (case aft end), "fwd" (forward end), "mid" or "below" (carried by the
        stage below and gone at its separation: vented oxidiser)
    relation : the relation and its source, one line
    """

    name: str
    category: str
    mass_kg: float
    where: str
    relation: str


@dataclass(frozen=True)
class StageMassInputs:
    """What the mass model needs of one stage (SI).

    Attributes
    ----------
    name; kind : "solid", "hybrid" or "curve" (thrust-curve file: no propulsion items)
    burn_time_s; pc_Pa : nominal chamber pressure; case_radius_m, throat_radius_m,
    exit_radius_m, half_angle_rad, length_m (stage: forward interface to base)
    feed : "pump", "pressure", "blowdown" or ""; mdot_ox_kg_s; oxidizer_density_kg_m3
    oxidizer : catalog name; oxidizer_T_K, fuel_T_K : storage temperatures [K]
    tank_radius_m, tank_length_m : oxidiser tank [m]; case_length_m : [m]
    basic_dry_kg : dry mass of the basic budget (motor inert + stage structure) [kg]
    basic_avionics_kg : its avionics part [kg]; burns : number of ignitions
    ignition_after_liftoff_s : lift-off to this stage's ignition [s]
    """

    name: str
    kind: str
    burn_time_s: float
    pc_Pa: float = 0.0
    case_radius_m: float = 0.0
    throat_radius_m: float = 0.0
    exit_radius_m: float = 0.0
    half_angle_rad: float = 0.0
    length_m: float = 0.0
    feed: str = ""
    mdot_ox_kg_s: float = 0.0
    oxidizer_density_kg_m3: float = 1141.0
    oxidizer: str = ""
    oxidizer_T_K: float = 300.0
    fuel_T_K: float = 300.0
    tank_radius_m: float = 0.0
    tank_length_m: float = 0.0
    case_length_m: float = 0.0
    basic_dry_kg: float = 0.0
    basic_avionics_kg: float = 0.0
    burns: int = 1
    ignition_after_liftoff_s: float = 0.0


# ----------------------------------------------------------------------------- relations


def pump_shaft_power_W(mdot_ox_kg_s: float, pc_Pa: float, rho_kg_m3: float,
                       tank_pressure_Pa: float = 0.5e6) -> float:  # fmt: skip
    """Pump shaft power [W] of the design's pump feed: P = mdot dp / (rho eta_p), dp from the
    tank to (1 + injector drop) x MEOP x pc (:func:`hylaunch.propulsion.design.design_hybrid`)."""
    A = ASSUMPTIONS
    dp = (1.0 + A["injector_dp_fraction"]) * A["meop_factor"] * pc_Pa - tank_pressure_Pa
    return mdot_ox_kg_s * max(dp, 0.0) / (rho_kg_m3 * A["pump_efficiency"])


def electric_drive(shaft_W: float, burn_s: float) -> dict[str, float]:
    """Electric pump drive [kg]: motor P / p_m, inverter P_e / p_i and battery
    k_b max(E_e / e_b, P_e / p_b), P_e = P / (eta_m eta_i), E_e = P_e t_b
    (Rachov, Tacca & Lentini, J. Propul. Power 29(5), 2013; numbers in
    :data:`MASS_MODEL_ASSUMPTIONS`)."""
    a = MASS_MODEL_ASSUMPTIONS
    p_e = shaft_W / (a["e_motor_efficiency"] * a["inverter_efficiency"])
    energy = p_e * burn_s
    battery = a["battery_margin"] * max(energy / a["battery_J_per_kg"], p_e / a["battery_W_per_kg"])
    return {
        "motor_kg": shaft_W / a["e_motor_W_per_kg"],
        "inverter_kg": p_e / a["inverter_W_per_kg"],
        "battery_kg": battery,
        "energy_J": energy,
    }


def gas_generator_drive(shaft_W: float, burn_s: float) -> dict[str, float]:
    """Gas-generator drive [kg]: propellant E / (eta_T dh), dh = cp T0 (1 - PR^(-(g-1)/g))
    the isentropic turbine enthalpy drop (Humble, Henry & Larson 1995, ch. 5), plus the
    hardware factor of :data:`MASS_MODEL_ASSUMPTIONS`."""
    from hylaunch.units import R_UNIVERSAL

    a = MASS_MODEL_ASSUMPTIONS
    g = a["gg_gamma"]
    cp = g / (g - 1.0) * R_UNIVERSAL / a["gg_molar_mass_kg_mol"]
    dh = cp * a["gg_T_K"] * (1.0 - a["turbine_pressure_ratio"] ** (-(g - 1.0) / g))
    prop = shaft_W * burn_s / (a["turbine_efficiency"] * dh)
    return {"propellant_kg": prop, "hardware_kg": a["gg_hardware_factor"] * prop, "dh_J_kg": dh}


def end_closures(pc_Pa: float, radius_m: float, alloy: Alloy, safety_factor: float = 1.5,
                 min_gauge_m: float = 1.5e-3) -> dict[str, float]:  # fmt: skip
    """Two hemispherical heads, the injector plate and the forward-dome insulation [kg] of a
    hybrid case of radius R [m] at MEOP = meop_factor x pc.

    Heads: t = max(p R / (2 sigma), gauge), m = rho 2 pi R^2 t each (Roark table 13.1);
    plate: clamped circular plate of radius a under q = injector drop x MEOP,
    t = a sqrt(3 q / (4 sigma)) (Roark table 11.2), sigma = the allowable of
    :func:`hylaunch.propulsion.tanks.wall_thickness`.
    """
    A, a_ = ASSUMPTIONS, MASS_MODEL_ASSUMPTIONS
    p = A["meop_factor"] * pc_Pa
    t_cyl = wall_thickness(p, radius_m, alloy, safety_factor, min_gauge=0.0)
    sigma = p * radius_m / t_cyl if t_cyl > 0 else alloy.ultimate / safety_factor
    t_head = max(0.5 * t_cyl, min_gauge_m)
    head = alloy.density * 2.0 * math.pi * radius_m**2 * t_head
    a = a_["injector_radius_fraction"] * radius_m
    t_plate = max(a * math.sqrt(3.0 * A["injector_dp_fraction"] * p / (4.0 * sigma)), min_gauge_m)
    plate = alloy.density * math.pi * a * a * t_plate
    insul = A["insulation_kg_m2"] * 2.0 * math.pi * radius_m**2
    return {"heads_kg": 2.0 * head, "injector_kg": plate, "dome_insulation_kg": insul,
            "head_wall_m": t_head, "plate_m": t_plate}  # fmt: skip


def ablative_nozzle_mass(case_radius_m: float, throat_radius_m: float, exit_radius_m: float,
                         half_angle_rad: float, burn_s: float, n: int = 200) -> float:  # fmt: skip
    """Ablative liner plus housing [kg] of a conical nozzle with its convergent closing annulus
    (R_case to R_t, flat) and divergent cone (R_t to R_e), for a burn of ``burn_s`` [s].

    t(r) = t_min + k r_char t_b (R_t / r)^1.8 (midpoint rule on ``n`` rings per section;
    :data:`MASS_MODEL_ASSUMPTIONS`); housing of uniform thickness over the same area.
    """
    a = MASS_MODEL_ASSUMPTIONS
    depth = a["char_design_factor"] * a["char_rate_m_s"] * burn_s
    rho, t_min, t_h = a["ablative_density_kg_m3"], a["ablative_min_m"], a["nozzle_housing_m"]
    rho_h = get_alloy("al2219-t87").density
    sin_a = math.sin(half_angle_rad) if half_angle_rad > 0 else 1.0
    m = 0.0
    for r0, r1, slant in ((throat_radius_m, case_radius_m, 1.0),
                          (throat_radius_m, exit_radius_m, 1.0 / sin_a)):  # fmt: skip
        if r1 <= r0:
            continue
        dr = (r1 - r0) / n
        for i in range(n):
            r = r0 + (i + 0.5) * dr
            dA = 2.0 * math.pi * r * dr * slant
            t = t_min + depth * (throat_radius_m / r) ** 1.8
            m += (rho * t + rho_h * t_h) * dA
    return m


@functools.lru_cache(maxsize=8)
def latent_heat_J_kg(fluid: str = "Oxygen", p_Pa: float = 101325.0) -> float:
    """Latent heat of vaporisation [J/kg] at p (CoolProp reference equation of state)."""
    from CoolProp.CoolProp import PropsSI

    return float(PropsSI("H", "P", p_Pa, "Q", 1, fluid) - PropsSI("H", "P", p_Pa, "Q", 0, fluid))


def boil_off(area_m2: float, T_liquid_K: float, foam_kg_m2: float, duration_s: float,
             latent_J_kg: float) -> float:  # fmt: skip
    """Oxidiser boiled off [kg]: q A t / L, q = k (T_amb - T) / delta, delta = foam areal
    density / foam density (steady conduction through the foam; Incropera & DeWitt,
    *Fundamentals of Heat and Mass Transfer*, ch. 3)."""
    a = MASS_MODEL_ASSUMPTIONS
    if foam_kg_m2 <= 0:
        raise ConfigError("cryo_insulation_kg_m2", foam_kg_m2, "> 0 for a cryogenic tank", "kg/m^2")
    delta = foam_kg_m2 / a["foam_density_kg_m3"]
    q = a["foam_k_W_mK"] * (a["ambient_T_K"] - T_liquid_K) / delta
    return q * area_m2 * duration_s / latent_J_kg


def cooling_coil_kg_m2() -> float:
    """Flight mass of the grain's LN2 cooling coil per m^2 of case wall [kg/m^2]: tube wall
    plus the LN2 left in it (:data:`MASS_MODEL_ASSUMPTIONS`, an assumption)."""
    a = MASS_MODEL_ASSUMPTIONS
    od, w = a["coil_tube_od_m"], a["coil_tube_wall_m"]
    tube = math.pi * (od - w) * w * get_alloy("al2219-t87").density
    ln2 = 0.25 * math.pi * (od - 2.0 * w) ** 2 * a["ln2_density_kg_m3"]
    return (tube + ln2) * a["coil_tube_m_per_m2"]


def mga_percent(category: str, maturity: str) -> float:
    """MGA [%] of a category at a maturity (:data:`MGA_PERCENT`); 0 for propellant/vented."""
    if maturity not in MATURITIES:
        raise ConfigError("structures.maturity", maturity, f"one of {', '.join(MATURITIES)}")
    if category in NO_MGA:
        return 0.0
    return MGA_PERCENT[category][MATURITIES.index(maturity)]


# ----------------------------------------------------------------------------- the stage


def stage_mass_items(s: StageMassInputs, maturity: str = "estimated", pump_drive: str = "electric",
                     control: tuple[MassItem, ...] = (), alloy: Alloy | None = None,
                     safety_factor: float = 1.5,
                     min_gauge_m: float = 1.5e-3) -> list[MassItem]:  # fmt: skip
    """The complete model's added lines of one stage (module docstring), the MGA of the
    stage and then, as its own line, the MGA of its control hardware.

    Parameters
    ----------
    s : the stage; maturity : a :data:`MATURITIES` class; pump_drive : "electric" or
        "gas-generator"; control : the stage's attitude-control hardware lines (jet vanes,
        throttle valve, RCS and its propellant: :func:`hylaunch.vehicle.stack.control_items`),
        booked as given, in their MGA categories; alloy, safety_factor, min_gauge_m : the
        case rules
    """
    A, a = ASSUMPTIONS, MASS_MODEL_ASSUMPTIONS
    alloy = alloy or get_alloy("al2219-t87")
    out: list[MassItem] = []

    def add(name, cat, m, where, rel):
        out.append(MassItem(name, cat, float(m), where, rel))

    if s.kind == "hybrid" and s.feed == "pump":
        shaft = pump_shaft_power_W(s.mdot_ox_kg_s, s.pc_Pa, s.oxidizer_density_kg_m3)
        if pump_drive == "electric":
            d = electric_drive(shaft, s.burn_time_s)
            add(
                "pump drive: electric motor + inverter",
                "propulsion",
                d["motor_kg"] + d["inverter_kg"],
                "aft",
                f"{shaft / 1e3:.1f} kW shaft / 5 kW/kg, / 60 kW/kg (Rachov et al. 2013)",
            )
            add(
                "pump drive: battery",
                "battery",
                d["battery_kg"],
                "aft",
                f"{d['energy_J'] / 1e6:.2f} MJ electric / 130 Wh/kg x 1.2 (Li-Po)",
            )
        elif pump_drive == "gas-generator":
            d = gas_generator_drive(shaft, s.burn_time_s)
            add(
                "pump drive: gas-generator hardware",
                "propulsion",
                d["hardware_kg"],
                "aft",
                "0.5 x GG propellant (assumption)",
            )
            add("pump drive: gas-generator propellant (H2O2)", "propellant", d["propellant_kg"],
                "aft", f"{shaft * s.burn_time_s / 1e6:.2f} MJ / (0.5 x {d['dh_J_kg'] / 1e3:.0f} "
                "kJ/kg) (Humble et al. 1995)")  # fmt: skip
        else:
            raise ConfigError("structures.pump_drive", pump_drive, "electric or gas-generator")
    if s.kind == "hybrid":
        c = end_closures(s.pc_Pa, s.case_radius_m, alloy, safety_factor, min_gauge_m)
        add(
            "chamber end closures (2 hemispherical heads)",
            "structure",
            c["heads_kg"],
            "aft",
            f"t = pR/(2 sigma) = {c['head_wall_m'] * 1e3:.1f} mm at MEOP (Roark 13.1)",
        )
        add(
            "injector plate + forward-dome insulation",
            "propulsion",
            c["injector_kg"] + c["dome_insulation_kg"],
            "aft",
            f"clamped plate {c['plate_m'] * 1e3:.1f} mm (Roark 11.2); 4 kg/m^2 EPDM",
        )
    if s.kind in ("hybrid", "solid") and s.throat_radius_m > 0:
        basic = A["nozzle_kg_m2"] * _nozzle_wall_area(s)
        full = ablative_nozzle_mass(s.case_radius_m, s.throat_radius_m, s.exit_radius_m,
                                    s.half_angle_rad, s.burn_time_s)  # fmt: skip
        add(
            "nozzle for the burn time (less the basic wall)",
            "propulsion",
            full - basic,
            "aft",
            f"ablative {full:.1f} kg for {s.burn_time_s:.0f} s - basic {basic:.1f} kg",
        )
    out.extend(control)
    if s.burns > 1 and s.kind != "curve":
        n = s.burns - 1
        ull = n * a["ullage_thrust_N"] * a["ullage_s"] / (a["ullage_isp_s"] * G0)
        add(
            "restart igniter + valve",
            "propulsion",
            n * (a["restart_igniter_kg"] + a["restart_valve_kg"]),
            "aft",
            f"{n} restart(s) x (1.0 + 0.5) kg (assumption)",
        )
        add(
            "settling gas (ullage burn)", "propellant", ull, "fwd", f"{n} x 20 N x 10 s / (73 s g0)"
        )
    harness = max(a["harness_min_kg"], a["harness_kg_per_m"] * s.length_m)
    add("harness", "harness", harness, "mid", f"1.0 kg/m x {s.length_m:.2f} m (assumption)")
    add("flight termination system", "avionics", a["fts_kg"], "fwd", "4 kg per stage (assumption)")
    if s.kind == "hybrid" and s.oxidizer_T_K < 150.0 and s.tank_radius_m > 0:
        r, L = s.tank_radius_m, s.tank_length_m
        area = 2.0 * math.pi * r * max(L - 2.0 * r, 0.0) + 4.0 * math.pi * r * r
        t_wait = a["pad_hold_s"] + s.ignition_after_liftoff_s
        fluid = {"lox": "Oxygen", "n2o": "NitrousOxide"}.get(s.oxidizer, "Oxygen")
        m = boil_off(area, s.oxidizer_T_K, A["cryo_insulation_kg_m2"], t_wait,
                     latent_heat_J_kg(fluid))  # fmt: skip
        add(
            "oxidiser boil-off before ignition (carried by the stage below)",
            "vented",
            m,
            "below",
            f"foam conduction on {area:.2f} m^2 for {t_wait:.0f} s",
        )
    if s.kind == "hybrid" and s.fuel_T_K < 150.0:
        area = 2.0 * math.pi * s.case_radius_m * s.case_length_m
        add(
            "grain cooling coil (LN2, flight part)",
            "thermal",
            cooling_coil_kg_m2() * area,
            "mid",
            f"{cooling_coil_kg_m2():.2f} kg/m^2 x {area:.2f} m^2 (assumption)",
        )
    ctrl = {id(i) for i in control}
    out.append(mga_item(s, [i for i in out if id(i) not in ctrl], maturity))
    if control:
        out.append(control_mga_item(control, maturity))
    return out


def mga_item(s: StageMassInputs, items: list[MassItem], maturity: str) -> MassItem:
    """MGA line [kg]: sum of MGA% x mass over the basic dry mass (propulsion category for the
    motor and structure, avionics for the avionics part) and the added dry items."""
    basic = s.basic_dry_kg - s.basic_avionics_kg
    m = mga_percent("structure", maturity) * basic + mga_percent("avionics", maturity) * (
        s.basic_avionics_kg
    )
    m += sum(mga_percent(i.category, maturity) * i.mass_kg for i in items)
    return MassItem(f"mass growth allowance ({maturity})", "growth", m / 100.0, "mid",
                    "AIAA S-120A-2015 MGA table midpoints (secondary source)")  # fmt: skip


def control_mga_item(control, maturity: str) -> MassItem:
    """MGA line of the attitude-control hardware [kg]: sum of MGA% x mass over its dry lines
    (vanes and servos "mechanisms", thrusters and tank "propulsion"; propellant and
    pressurant none), the stage's maturity class (AIAA S-120A-2015, as :func:`mga_item`)."""
    m = sum(mga_percent(i.category, maturity) * i.mass_kg for i in control)
    return MassItem(f"mass growth allowance, control hardware ({maturity})", "growth",
                    m / 100.0, "mid", "AIAA S-120A-2015 MGA table midpoints on the lines "
                    "above marked control")  # fmt: skip


def _nozzle_wall_area(s: StageMassInputs) -> float:
    """Wall area [m^2] the basic budget's nozzle_kg_m2 applies to (design_common.nozzle_cone)."""
    Re, Rt, al = s.exit_radius_m, s.throat_radius_m, s.half_angle_rad
    L = (Re - Rt) / math.tan(al) if al > 0 else 0.0
    cone = math.pi * (Re + Rt) * L / math.cos(al) if al > 0 else 0.0
    return cone + math.pi * (s.case_radius_m**2 - Rt**2)


@functools.lru_cache(maxsize=16)
def motor_file_inputs(path: str) -> dict:
    """The motor-side fields of :class:`StageMassInputs` from a hylaunch motor file (cached):
    kind, burn time, design pc (the heat-loss reference pressure, else the simulated maximum),
    case, throat and exit radii, half angle, feed, oxidiser flow and properties, tank and case
    geometry, motor inert mass [kg] (SI)."""
    from hylaunch.propulsion import load_motor
    from hylaunch.propulsion.feed import PumpFeed
    from hylaunch.propulsion.motor import HybridMotor
    from hylaunch.thermo import get_propellant

    motor, p_amb, cfg = load_motor(path)
    hist = motor.simulate(p_amb)
    hl = motor.chamber.heat_loss
    pc = hl.p_ref if hl is not None and hl.p_ref else hist.summary["pc_max_Pa"]
    nz, g = motor.nozzle, motor.grain
    out = {
        "burn_time_s": float(hist.summary["burn_time_s"]),
        "pc_Pa": float(pc),
        "case_radius_m": g.outer_radius + 0.005,
        "throat_radius_m": 0.5 * nz.throat_diameter,
        "exit_radius_m": 0.5 * nz.exit_diameter,
        "half_angle_rad": nz.half_angle,
        "inert_kg": motor.layout.inert_mass if motor.layout is not None else 0.0,
    }
    if isinstance(motor, HybridMotor):
        ox, fu = get_propellant(cfg.propellant.oxidizer), get_propellant(cfg.propellant.fuel)
        pump = isinstance(motor.feed, PumpFeed)
        d = 2.0 * g.outer_radius
        lay = motor.layout
        out.update(
            kind="hybrid",
            feed="pump" if pump else "blowdown",
            mdot_ox_kg_s=max(motor.feed.mass_flow) if pump else 0.0,
            oxidizer_density_kg_m3=motor.oxidizer_density,
            oxidizer=ox.name,
            oxidizer_T_K=ox.storage_temperature_K,
            fuel_T_K=fu.storage_temperature_K,
            tank_radius_m=lay.tank_radius if lay is not None else 0.0,
            tank_length_m=lay.tank_length if lay is not None else 0.0,
            case_length_m=g.length
            + (ASSUMPTIONS["pre_chamber_L_over_D"] + ASSUMPTIONS["post_chamber_L_over_D"]) * d,
        )
    else:
        out.update(kind="solid", case_radius_m=g.outer_radius + 0.005)
    return out


def item_table(items: list[MassItem]) -> dict[str, float]:
    """{name: mass [kg]} of a stage's lines (reports)."""
    return {i.name: i.mass_kg for i in items}


__all__ = [
    "MASS_MODEL_ASSUMPTIONS",
    "MATURITIES",
    "MGA_PERCENT",
    "MassItem",
    "StageMassInputs",
    "ablative_nozzle_mass",
    "boil_off",
    "control_mga_item",
    "cooling_coil_kg_m2",
    "electric_drive",
    "end_closures",
    "gas_generator_drive",
    "item_table",
    "latent_heat_J_kg",
    "mga_item",
    "mga_percent",
    "motor_file_inputs",
    "pump_shaft_power_W",
    "stage_mass_items",
]
