"""Launcher file (``kind = "launcher"``): site, mission, guidance, simulation and the stack.

Top-level TOML schema; the vehicle sections (``[[stage]]``, ``[fairing]``, ``[payload]``,
``[structures]``) are the stack's (:mod:`hylaunch.vehicle.stage_config`), the
``[environment]`` section the flight files' (:mod:`hylaunch.cases.common`). Units
are in the key names; angles in degrees at this boundary only.

```toml
kind = "launcher"
name = "..."
[site]        latitude_deg, longitude_deg, altitude_m, rail_length_m
[mission]     target_altitude_m, inclination_deg | azimuth_deg, ascending, circularise,
              separation_delay_s, ignition_delay_s, fairing_heat_flux_W_m2 | fairing_qbar_Pa,
              coast_after_s, to_impact
[guidance]    vertical_s, kick_deg, kick_s, hold_s, blend_s,
              attitude_natural_frequency_rad_s, attitude_damping,
              coast_attitude_natural_frequency_rad_s, upper_q_blend_Pa
[[guidance.upper]]  law = "linear_tangent" | "table" | "prograde", thetaf_deg,
              theta0_deg, duration_s, table_time_s, table_pitch_deg, steer_to_target_plane
[simulation]  rtol, atol, max_step_s, max_coast_step_s, t_end_s, aerodynamics
[gnc]         control = "ideal" | "actuators", guidance_rate_hz, peg_period_s,
              guidance_delay_s, autopilot_rate_hz, computation_delay_s,
              coast_autopilot_rate_hz, coast_natural_frequency_rad_s, cutoff_altitude_m,
              q_blend_Pa, q_alpha_limit_kPa_deg, ullage_thrust_N, ullage_s,
              path_time_constant_s
[gnc.rcs]     propellant = "nitrogen" | "hydrazine", thrust_N, roll_arm_m, propellant_kg
[[gnc.stage]] vanes, vane_chord_m, vane_span_m, vane_thickness_m, vane_effectiveness,
              max_deflection_deg, max_rate_deg_s, jet_gamma, area_ratio, throttle
[gnc.navigation]  mode = "true" | "ins", imu = "hg1700" | "crossbow" | "sbg",
              aids = ["gps"] | ["gps_cots"] | ["magnetometer", "radio_altimeter"], seed
[gnc.navigation.imu | gps | magnetometer | radio_altimeter]  preset and sensor error
              terms (hylaunch.gnc.navigation.file_schema)
```

Without a ``[gnc]`` section (or with ``control = "ideal"``) the flight is the open-loop
programs held by the ideal torque; ``control = "actuators"`` flies the flight software
with the jet vanes, RCS and throttle (:mod:`hylaunch.gnc.flight_software`) and adds their
hardware to the stack: the vanes and servos at each stage's nozzle exit, the RCS module
(thrusters, ullage thrusters and the loaded tank, :func:`~hylaunch.vehicle.actuators.rcs_tank`)
at the top stage's forward end, a throttle valve where one is given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from hylaunch.analysis.launcher import gnc_summary, navigation_summary, suborbital_summary
from hylaunch.analysis.orbit import circular_speed
from hylaunch.analysis.outcome import (
    DEFAULT_APOGEE_TOLERANCE_KM,
    DEFAULT_INCLINATION_TOLERANCE_DEG,
    DEFAULT_PERIGEE_TOLERANCE_KM,
    target_of,
)
from hylaunch.cases.common import EnvironmentConfig, build_environment
from hylaunch.dynamics.environment import Environment
from hylaunch.errors import ConfigError
from hylaunch.gnc.attitude import IdealAttitudeLoop
from hylaunch.gnc.guidance import LiftoffProgram, launch_azimuth
from hylaunch.gnc.navigation.file_schema import NavigationFileConfig, overrides_of
from hylaunch.io.config import Schema, read_toml, validate
from hylaunch.mission import MissionPlan, UpperGuidance
from hylaunch.vehicle.stage_config import (
    FairingConfig,
    PayloadConfig,
    StageConfig,
    StructuresConfig,
    VehicleSections,
)


class SiteConfig(Schema):
    """Launch site (geodetic) and tower."""

    latitude_deg: float = Field(ge=-90.0, le=90.0)
    longitude_deg: float = Field(ge=-180.0, le=360.0)
    altitude_m: float = Field(0.0, ge=-400.0, le=5000.0)
    rail_length_m: float = Field(20.0, ge=0.0, le=200.0)


class MissionConfig(Schema):
    """Target and sequence options. ``mode = "suborbital"`` burns every stage to depletion
    and flies the ballistic arc to impact (no target, no circularisation)."""

    mode: Literal["orbit", "suborbital"] = "orbit"
    target_altitude_m: float | None = Field(400e3, ge=100e3, le=5.0e6)
    inclination_deg: float | None = Field(None, ge=0.0, le=180.0)
    azimuth_deg: float | None = Field(None, ge=0.0, lt=360.0)
    ascending: bool = True
    circularise: bool = True
    separation_delay_s: float = Field(5.0, ge=0.0, le=600.0)
    ignition_delay_s: float = Field(5.0, ge=0.0, le=600.0)
    fairing_heat_flux_W_m2: float = Field(1135.0, gt=0.0, le=1.0e6)
    fairing_qbar_Pa: float | None = Field(None, gt=0.0, le=1.0e5)
    coast_after_s: float = Field(0.0, ge=0.0, le=1.0e6)
    to_impact: bool = False
    # an orbit on target: |perigee - target|, |apogee - target| [km] and |i - target| [deg]
    # within these (hylaunch.analysis.outcome, where the defaults come from)
    perigee_tolerance_km: float = Field(DEFAULT_PERIGEE_TOLERANCE_KM, gt=0.0, le=1.0e4)
    apogee_tolerance_km: float = Field(DEFAULT_APOGEE_TOLERANCE_KM, gt=0.0, le=1.0e4)
    inclination_tolerance_deg: float = Field(DEFAULT_INCLINATION_TOLERANCE_DEG, gt=0.0, le=180.0)

    @model_validator(mode="after")
    def _one_direction(self):
        if (self.inclination_deg is None) == (self.azimuth_deg is None):
            raise ConfigError(
                "mission.inclination_deg",
                self.inclination_deg,
                "exactly one of mission.inclination_deg, mission.azimuth_deg",
            )
        return self


class UpperGuidanceConfig(Schema):
    """Steering of one upper stage (stage 2 first)."""

    law: Literal["linear_tangent", "table", "prograde"] = "linear_tangent"
    thetaf_deg: float = Field(0.0, gt=-89.0, lt=89.0)
    theta0_deg: float | None = Field(None, gt=-89.0, lt=89.0)
    duration_s: float | None = Field(None, gt=0.0, le=5000.0)
    table_time_s: list[float] = Field(default_factory=list)
    table_pitch_deg: list[float] = Field(default_factory=list)
    steer_to_target_plane: bool = False

    @model_validator(mode="after")
    def _table(self):
        if self.law == "table" and (
            len(self.table_time_s) < 2 or len(self.table_time_s) != len(self.table_pitch_deg)
        ):
            raise ConfigError(
                "guidance.upper.table_time_s",
                self.table_time_s,
                "law = 'table' needs table_time_s and table_pitch_deg of the same length >= 2",
            )
        return self


class GuidanceConfig(Schema):
    """Stage-1 program, upper-stage steering and the ideal attitude loop."""

    vertical_s: float = Field(8.0, ge=0.0, le=120.0)
    kick_deg: float = Field(3.0, ge=0.0, lt=60.0)
    kick_s: float = Field(4.0, ge=0.0, le=120.0)
    hold_s: float = Field(4.0, ge=0.0, le=120.0)
    blend_s: float = Field(10.0, ge=0.0, le=120.0)
    attitude_natural_frequency_rad_s: float = Field(4.0, gt=0.0, le=200.0)
    attitude_damping: float = Field(0.9, gt=0.0, le=5.0)
    coast_attitude_natural_frequency_rad_s: float = Field(0.5, gt=0.0, le=200.0)
    upper_q_blend_Pa: float = Field(0.0, ge=0.0, le=1.0e6)
    upper: list[UpperGuidanceConfig] = Field(default_factory=list)


class LauncherSimConfig(Schema):
    """Integrator settings of the phases."""

    rtol: float = Field(1e-8, gt=0.0, le=1e-2)
    atol: float = Field(1e-6, gt=0.0, le=1.0)
    max_step_s: float = Field(5.0, gt=0.0, le=600.0)
    max_coast_step_s: float = Field(60.0, gt=0.0, le=3600.0)
    t_end_s: float = Field(20_000.0, gt=0.0, le=1.0e7)
    aerodynamics: bool = True


DEG = math.pi / 180.0  # [rad/deg]


class RcsConfig(Schema):
    """Micro-thrusters of the top stage (``[gnc.rcs]``)."""

    propellant: Literal["nitrogen", "hydrazine"] = "nitrogen"
    thrust_N: float = Field(10.0, gt=0.0, le=1000.0)
    roll_arm_m: float = Field(0.3, gt=0.0, le=5.0)
    propellant_kg: float = Field(2.0, ge=0.0, le=500.0)


class StageGncConfig(Schema):
    """Attitude-control hardware of one stage (``[[gnc.stage]]``, stage 1 first)."""

    vanes: bool = True
    vane_chord_m: float = Field(0.08, gt=0.0, le=1.0)
    vane_span_m: float = Field(0.06, gt=0.0, le=1.0)
    vane_thickness_m: float = Field(0.008, gt=0.0, le=0.2)
    vane_effectiveness: float = Field(0.8, gt=0.0, le=1.0)
    vane_leading_edge_radius_m: float = Field(0.002, ge=0.0, le=0.05)
    vane_servo_mass_kg: float = Field(0.6, ge=0.0, le=50.0)
    vane_mount_mass_kg: float = Field(1.5, ge=0.0, le=100.0)
    max_deflection_deg: float = Field(20.0, gt=0.0, lt=35.0)
    max_rate_deg_s: float = Field(300.0, gt=0.0, le=2000.0)
    jet_gamma: float = Field(1.2, gt=1.0, le=1.67)
    area_ratio: float = Field(10.0, gt=1.0, le=400.0)
    throttle: bool = False
    q_alpha_limit_kPa_deg: float | None = Field(None, gt=0.0, le=1000.0)


class GncFileConfig(Schema):
    """Flight software and actuators (``[gnc]``)."""

    control: Literal["ideal", "actuators"] = "ideal"
    guidance_rate_hz: float = Field(10.0, ge=1.0, le=10.0)
    guidance_delay_s: float = Field(0.02, ge=0.0, le=0.5)
    peg_period_s: float = Field(1.0, ge=0.1, le=10.0)
    autopilot_rate_hz: float = Field(50.0, ge=50.0, le=100.0)
    computation_delay_s: float = Field(0.01, ge=0.0, le=0.02)
    coast_autopilot_rate_hz: float = Field(2.0, ge=0.5, le=100.0)
    coast_natural_frequency_rad_s: float = Field(0.5, gt=0.0, le=5.0)
    cutoff_altitude_m: float = Field(150e3, ge=100e3, le=5.0e6)
    q_blend_Pa: float = Field(1000.0, ge=0.0, le=1.0e5)
    q_alpha_limit_kPa_deg: float = Field(150.0, gt=0.0, le=1000.0)
    ullage_thrust_N: float = Field(20.0, ge=0.0, le=1000.0)
    ullage_s: float = Field(10.0, ge=0.0, le=120.0)
    path_time_constant_s: float = Field(0.0, ge=0.0, le=100.0)
    rcs: RcsConfig = RcsConfig()
    stage: list[StageGncConfig] = Field(default_factory=list)
    navigation: NavigationFileConfig = NavigationFileConfig()


class LauncherConfig(Schema):
    """A launcher file."""

    kind: Literal["launcher"] = "launcher"
    name: str = "launcher"
    description: str = ""
    site: SiteConfig
    mission: MissionConfig
    guidance: GuidanceConfig = GuidanceConfig()
    simulation: LauncherSimConfig = LauncherSimConfig()
    environment: EnvironmentConfig = EnvironmentConfig()
    stage: list[StageConfig] = Field(min_length=1, max_length=9)
    fairing: FairingConfig
    payload: PayloadConfig
    structures: StructuresConfig = StructuresConfig()
    gnc: GncFileConfig = GncFileConfig()


@dataclass(frozen=True)
class LauncherCase:
    """A validated, built launcher flight: config, stack, environment and plan."""

    config: LauncherConfig
    stack: object
    environment: Environment
    plan: MissionPlan
    source: str = ""


def build_plan(cfg: LauncherConfig, env: Environment, n_stages: int) -> MissionPlan:
    """The :class:`MissionPlan` of a launcher config (azimuth from the inclination)."""
    s, m, g, sim = cfg.site, cfg.mission, cfg.guidance, cfg.simulation
    sub = m.mode == "suborbital"
    lat, lon = math.radians(s.latitude_deg), math.radians(s.longitude_deg)
    if m.azimuth_deg is not None:
        az = math.radians(m.azimuth_deg)
    else:
        r = env.planet.a_m + (m.target_altitude_m or 400e3)
        try:
            az = launch_azimuth(
                math.radians(m.inclination_deg),
                lat,
                circular_speed(r, env.planet.gm_m3_s2),
                env.planet.omega_eff * env.planet.a_m,
                m.ascending,
            )
        except Exception as exc:
            raise ConfigError("mission.inclination_deg", m.inclination_deg, str(exc)) from None
    if len(g.upper) != n_stages - 1:
        raise ConfigError(
            "guidance.upper",
            len(g.upper),
            f"one [[guidance.upper]] per upper stage ({n_stages - 1})",
        )
    upper = tuple(
        UpperGuidance(
            law=u.law,
            thetaf_rad=math.radians(u.thetaf_deg),
            theta0_rad=None if u.theta0_deg is None else math.radians(u.theta0_deg),
            duration_s=u.duration_s,
            table_time_s=tuple(u.table_time_s),
            table_pitch_rad=tuple(math.radians(v) for v in u.table_pitch_deg),
            plane_inclination_rad=_plane_inclination(u, m),
        )
        for u in g.upper
    )
    return MissionPlan(
        lat_rad=lat,
        lon_rad=lon,
        alt_m=s.altitude_m,
        azimuth_rad=az,
        liftoff=LiftoffProgram(
            lat, lon, az, g.vertical_s, g.kick_deg, g.kick_s, g.hold_s, g.blend_s
        ),
        upper=upper,
        loop=IdealAttitudeLoop(g.attitude_natural_frequency_rad_s, g.attitude_damping),
        coast_loop=IdealAttitudeLoop(g.coast_attitude_natural_frequency_rad_s, g.attitude_damping),
        rail_length_m=s.rail_length_m,
        q_blend_Pa=g.upper_q_blend_Pa,
        separation_delay_s=m.separation_delay_s,
        ignition_delay_s=m.ignition_delay_s,
        fairing_heat_flux_W_m2=m.fairing_heat_flux_W_m2,
        fairing_qbar_Pa=m.fairing_qbar_Pa,
        target_alt_m=None if sub else m.target_altitude_m,
        circularise=m.circularise and not sub,
        coast_after_s=0.0 if sub else m.coast_after_s,
        to_impact=m.to_impact or sub,
        rtol=sim.rtol,
        atol=sim.atol,
        max_step_s=sim.max_step_s,
        max_coast_step_s=sim.max_coast_step_s,
        aero=sim.aerodynamics,
        t_end_s=sim.t_end_s,
        gnc=build_gnc(cfg.gnc, n_stages, cfg.site.altitude_m),
        inclination_rad=None if m.inclination_deg is None else math.radians(m.inclination_deg),
    )


def build_gnc(g: GncFileConfig, n_stages: int, ground_alt_m: float = 0.0):
    """:class:`~hylaunch.gnc.flight_software.GncParams` of a ``[gnc]`` section (SI);
    ``ground_alt_m``: the pad's height, the flat ground of the radio altimeter [m]."""
    from hylaunch.gnc.flight_software import GncParams, StageHardware
    from hylaunch.gnc.navigation.loop import NavigationConfig
    from hylaunch.vehicle import actuators as act

    if g.stage and len(g.stage) != n_stages:
        raise ConfigError("gnc.stage", len(g.stage), f"one [[gnc.stage]] per stage ({n_stages})")
    if g.coast_autopilot_rate_hz > g.autopilot_rate_hz:
        raise ConfigError("gnc.coast_autopilot_rate_hz", g.coast_autopilot_rate_hz,
                          f"<= gnc.autopilot_rate_hz ({g.autopilot_rate_hz})", "Hz")  # fmt: skip
    if g.computation_delay_s >= 1.0 / g.autopilot_rate_hz:
        period = 1.0 / g.autopilot_rate_hz
        raise ConfigError(
            "gnc.computation_delay_s", g.computation_delay_s, f"< one period ({period:.4g} s)", "s"
        )
    nv = g.navigation
    if nv.mode == "ins" and g.control != "actuators":
        raise ConfigError("gnc.navigation.mode", nv.mode, "'true' unless gnc.control = 'actuators'")
    if "gps" in nv.aids and "gps_cots" in nv.aids:
        raise ConfigError("gnc.navigation.aids", nv.aids, "one GPS receiver: 'gps' or 'gps_cots'")
    nav = NavigationConfig(nv.mode, nv.imu.preset, tuple(dict.fromkeys(nv.aids)), nv.seed,
                           ground_alt_m=ground_alt_m, alignment=nv.alignment,
                           align_time_s=nv.align_time_s, heading=nv.heading,
                           heading_sigma_rad=math.radians(nv.heading_sigma_deg),
                           filter_states=nv.filter_states,
                           imu_overrides=overrides_of(nv.imu),
                           gps_overrides=overrides_of(nv.gps),
                           magnetometer_overrides=overrides_of(nv.magnetometer),
                           radio_altimeter_overrides=overrides_of(nv.radio_altimeter))  # fmt: skip
    stages = []
    for i, s in enumerate(g.stage or [StageGncConfig()] * n_stages):
        vanes = None
        if s.vanes:
            try:
                vanes = act.JetVaneParams(
                    chord_m=s.vane_chord_m, span_m=s.vane_span_m, thickness_m=s.vane_thickness_m,
                    effectiveness=s.vane_effectiveness,
                    max_deflection_rad=math.radians(s.max_deflection_deg),
                    max_rate_rad_s=math.radians(s.max_rate_deg_s),
                    leading_edge_radius_m=s.vane_leading_edge_radius_m,
                    servo_mass_kg=s.vane_servo_mass_kg, mount_mass_kg=s.vane_mount_mass_kg,
                )  # fmt: skip
            except ConfigError as exc:
                raise ConfigError(f"gnc.stage[{i}].{exc.key}", exc.value, exc.expected) from None
        qa = None if s.q_alpha_limit_kPa_deg is None else s.q_alpha_limit_kPa_deg * 1e3 * DEG
        stages.append(StageHardware(vanes, s.jet_gamma, s.area_ratio,
                                    act.ThrottleParams() if s.throttle else None, qa))  # fmt: skip
    rcs = act.RcsParams(propellant=act.RCS_PRESETS[g.rcs.propellant], thrust_N=g.rcs.thrust_N,
                        roll_arm_m=g.rcs.roll_arm_m)  # fmt: skip
    return GncParams(
        control=g.control, guidance_rate_hz=g.guidance_rate_hz,
        guidance_delay_s=g.guidance_delay_s, peg_period_s=g.peg_period_s,
        autopilot_rate_hz=g.autopilot_rate_hz, computation_delay_s=g.computation_delay_s,
        coast_autopilot_rate_hz=g.coast_autopilot_rate_hz,
        coast_natural_frequency_rad_s=g.coast_natural_frequency_rad_s,
        q_alpha_limit_Pa_rad=g.q_alpha_limit_kPa_deg * 1e3 * DEG,
        q_blend_Pa=g.q_blend_Pa, cutoff_altitude_m=g.cutoff_altitude_m, rcs=rcs,
        rcs_propellant_kg=g.rcs.propellant_kg, ullage_thrust_N=g.ullage_thrust_N,
        ullage_s=g.ullage_s, stages=tuple(stages), navigation=nav,
        path_time_constant_s=g.path_time_constant_s,
    )  # fmt: skip


def with_gnc_hardware(stack, gnc):
    """The stack with the actuator hardware of ``gnc`` as parts (module docstring); the
    stack itself when the control is ideal."""
    from hylaunch.vehicle.actuators import rcs_tank
    from hylaunch.vehicle.structures import Part, solid_cylinder_inertia

    if gnc is None or gnc.control != "actuators" or stack.info.get("control_hardware") == "[gnc]":
        return stack  # ideal control, or the complete mass model booked the hardware
    extra: dict[str, list] = {}
    for lay in stack.stages:
        hw = gnc.hardware(lay.index)
        if hw is None:
            continue
        parts = []
        if hw.vanes is not None:
            m = hw.vanes.mass_kg
            ix, iy = solid_cylinder_inertia(m, lay.radius_m * 0.5, 0.1)
            s = lay.base_m - 0.05
            parts.append(Part("jet vanes and servos", lay.name, m, s, ix, iy, s - 0.1, s + 0.05))
        if hw.throttle is not None:
            m = hw.throttle.mass_kg
            s = lay.base_m - 0.3
            parts.append(Part("throttle valve", lay.name, m, s, 0.0, 0.0, s - 0.05, s + 0.05))
        extra[lay.name] = parts
    top = stack.stages[-1]
    tank = rcs_tank(gnc.rcs, gnc.rcs_propellant_kg, margin=0.0)
    m_rcs = tank.loaded_mass_kg + gnc.rcs.dry_mass_kg + 2.0 * gnc.rcs.thruster_mass_kg
    s = top.fwd_m + 0.15
    ix, iy = solid_cylinder_inertia(m_rcs, top.radius_m * 0.6, 0.3)
    extra.setdefault(top.name, []).append(
        Part("rcs (thrusters, ullage, loaded tank)", top.name, m_rcs, s, ix, iy, s - 0.15, s + 0.15)
    )
    return add_parts(stack, extra)


def add_parts(stack, extra: dict):
    """A new stack with ``extra`` parts (group name -> list of Part) in every configuration
    that carries that group (the configurations rebuilt, their aerodynamics kept)."""
    from hylaunch.vehicle.stack import Configuration, Stack

    groups = {g: list(ps) + extra.get(g, []) for g, ps in stack.parts_by_group.items()}
    configs = []
    for c in stack.configurations:
        names = {p.group for p in c.parts}
        parts = list(c.parts) + [p for g in names for p in extra.get(g, [])]
        lay = c.stages[0] if c.stage is not None else None
        new = Configuration(c.index, c.name, parts, lay, c.outline, c.stages)
        new.aero = c.aero
        configs.append(new)
    return Stack(stack.stages, stack.fairing_parts, stack.payload_parts, groups, stack.events,
                 configs, stack.info)  # fmt: skip


def _plane_inclination(u: UpperGuidanceConfig, m: MissionConfig) -> float | None:
    if not u.steer_to_target_plane:
        return None
    if m.inclination_deg is None:
        raise ConfigError(
            "guidance.upper.steer_to_target_plane", True, "needs mission.inclination_deg"
        )
    return math.radians(m.inclination_deg)


def validate_launcher(data: dict, path: str | Path) -> LauncherCase:
    """Validate a launcher file's contents and build the stack, environment and plan."""
    from hylaunch.vehicle.stack import build_stack

    cfg = validate(LauncherConfig, data, str(path))
    sections = VehicleSections(
        stage=cfg.stage, fairing=cfg.fairing, payload=cfg.payload, structures=cfg.structures
    )
    env = build_environment(cfg.environment, (cfg.site.latitude_deg, cfg.site.longitude_deg))
    plan = build_plan(cfg, env, len(cfg.stage))
    try:
        stack = build_stack(sections, Path(path).parent, gnc=plan.gnc)
    except ConfigError as exc:
        if exc.source is not None:
            raise
        raise ConfigError(exc.key, exc.value, exc.expected, exc.unit, source=str(path)) from None
    stack = with_gnc_hardware(stack, plan.gnc)
    return LauncherCase(cfg, stack, env, plan, str(path))


def load_launcher(path: str | Path) -> LauncherCase:
    """Read and build a launcher file."""
    return validate_launcher(read_toml(path), path)


@dataclass(frozen=True)
class LauncherFlight:
    """A flown launcher case: the mission result and its analysis."""

    case: LauncherCase
    result: object  # MissionResult
    summary: dict  # orbit, budget and key numbers (analyse_mission)
    samples: object  # PhaseSamples of the ascent
    t_samples: object  # their times [s]


def fly_launcher(case: LauncherCase, knowledge=None) -> LauncherFlight:
    """Fly a launcher case from the pad and analyse the insertion (orbit and budget).
    ``knowledge``: the stack the flight software believes in (a dispersed case flies its
    own stack with the nominal one's knowledge; default the case's stack)."""
    from hylaunch.analysis.launcher import analyse_mission
    from hylaunch.mission import fly_mission

    result = fly_mission(case.stack, case.environment, case.plan, knowledge)
    summary, samples, t = analyse_mission(
        result, case.environment, case.stack, case.config.payload.mass_kg,
        mode=case.config.mission.mode, target=target_of(case.config.mission),
    )  # fmt: skip
    summary["name"] = case.config.name
    summary["launch_azimuth_deg"] = math.degrees(case.plan.azimuth_rad)
    summary["liftoff_time_s"] = result.liftoff_time_s
    summary["rail_exit_time_s"] = next(
        (e.time_s for e in result.traj.events if e.name == "rail_exit"), None
    )
    summary["last_burn_end"] = result.last_burn_end
    if case.config.mission.mode == "suborbital":
        summary.update(suborbital_summary(result.traj, case.environment))
    m = case.config.mission
    target = None if case.plan.target_alt_m is None else case.plan.target_alt_m / 1e3
    summary.update(gnc_summary(result, summary, target, m.inclination_deg))
    summary.update(navigation_summary(result, case.plan.gnc.navigation))
    from hylaunch.analysis.impact import impact_summary  # the dropped bodies' fall

    summary.update(impact_summary(result, case.stack, case.environment, case.config.fairing))
    return LauncherFlight(case, result, summary, samples, t)
