"""Sizing relations of the attitude-control hardware (:mod:`hylaunch.vehicle.actuators`):
jet vanes sized for a side force in a stage's jet, the RCS sized for the coasts it holds.
The complete mass model (:func:`hylaunch.vehicle.stack.sized_control_hardware`) books the
hardware they give when the flight software does not define its own (docs/mass_model.md).
Pure functions on floats returning the actuators' parameter records.
"""

from __future__ import annotations

import math
from dataclasses import replace

from hylaunch.errors import ConfigError
from hylaunch.vehicle.actuators import (
    COLD_GAS_N2,
    ExitState,
    JetVaneParams,
    RcsParams,
    RcsPropellant,
    lift_slope_per_rad,
    rcs_propellant_for_impulse,
)

#: Assumptions of :func:`size_jet_vanes` (each flagged as such in docs/control.md): the
#: hinge line at mid-chord carries the lift's centre-of-pressure shift of a thick, blunt vane,
#: taken as 10 % of the chord; electromechanical rotary servos at 25 N m of stall torque per
#: kg, at least 0.2 kg each; the mount ring a 25 x 10 mm steel section (7850 kg/m^3,
#: 1.96 kg per metre of exit circumference); the hot vane's allowable bending stress
#: 200 MPa (tungsten above 1500 K, with a factor 1.5).
VANE_SIZING = {
    "hinge_offset_chords": 0.1,
    "servo_N_m_per_kg": 25.0,
    "servo_min_kg": 0.2,
    "ring_kg_per_m": 7850.0 * 0.025 * 0.010,
    "max_span_exit_radii": 0.5,
    "vane_allowable_Pa": 200.0e6,
}


def size_jet_vanes(
    jet: ExitState,
    thrust_vac_N: float,
    exit_radius_m: float,
    side_force_fraction: float,
    base: JetVaneParams | None = None,
) -> JetVaneParams:
    """Jet vanes sized for a side force: one pair at the servo stop gives
    ``side_force_fraction`` x the vacuum thrust.

    2 q_e S C_L_alpha(beta, A) delta_max = f F_vac (the lift of :func:`vane_force`), so
    S = f F_vac / (2 q_e C_L_alpha delta_max); since q_e = mdot v_e / (2 A_e) is about
    F_vac / (2 A_e), the planform S scales with the exit area and the side force with the
    thrust. The planform keeps the aspect ratio and edge-radius ratio of ``base`` (default
    :class:`JetVaneParams`); the span is capped at half the exit radius (vanes rooted on the
    exit ring). Thickness: the root bending of the vane cantilevered from the ring,
    t = sqrt(3 L_max b / (c sigma)) (sigma = 6 M / (c t^2), M = L_max b / 2; Roark,
    rectangular beam), at least the base's thickness ratio up to the base's thickness.
    Servos from the hinge moment L_max x 0.1 c at 25 N m/kg, the mount ring 1.96 kg per
    metre of exit circumference (:data:`VANE_SIZING`, assumptions).

    Parameters
    ----------
    jet : exit state of the stage's jet; thrust_vac_N : its vacuum thrust [N]
    exit_radius_m : nozzle exit radius [m]; side_force_fraction : f [-]
    base : the vane set whose shape and limits are kept
    """
    b = base or JetVaneParams()
    if not (0.0 < side_force_fraction <= 0.3):
        raise ConfigError(
            "structures.vane_side_force_fraction", side_force_fraction, "> 0 and <= 0.3"
        )
    if not (thrust_vac_N > 0.0 and exit_radius_m > 0.0):
        raise ConfigError("vanes.motor", (thrust_vac_N, exit_radius_m), "thrust, exit radius > 0")
    ar, tc, le = (
        b.span_m / b.chord_m,
        b.thickness_m / b.chord_m,
        b.leading_edge_radius_m / b.chord_m,
    )
    # the lift slope depends on the planform only through its aspect ratio
    cla = lift_slope_per_rad(b, jet)
    area = (
        side_force_fraction
        * thrust_vac_N
        / (2.0 * jet.dynamic_pressure_Pa * cla * b.max_deflection_rad)
    )
    chord = math.sqrt(area / ar)
    span = min(ar * chord, VANE_SIZING["max_span_exit_radii"] * exit_radius_m)
    chord = span / ar
    lift_max = jet.dynamic_pressure_Pa * chord * span * cla * b.max_deflection_rad
    hinge = lift_max * VANE_SIZING["hinge_offset_chords"] * chord
    servo = max(VANE_SIZING["servo_min_kg"], hinge / VANE_SIZING["servo_N_m_per_kg"])
    # root bending of the vane cantilevered from the exit ring under its lift at mid-span:
    # sigma = 6 M / (c t^2), M = L_max span / 2 (Roark, beam of rectangular section)
    t_bend = math.sqrt(3.0 * lift_max * span / (chord * VANE_SIZING["vane_allowable_Pa"]))
    thick = max(t_bend, min(b.thickness_m, tc * chord))
    ring = 2.0 * math.pi * exit_radius_m * VANE_SIZING["ring_kg_per_m"]
    return replace(
        b, chord_m=chord, span_m=span, thickness_m=thick, leading_edge_radius_m=le * chord,
        servo_mass_kg=servo, mount_mass_kg=ring,
    )  # fmt: skip


def size_rcs(
    coasts: list[tuple[float, float, float]],
    roll_arm_m: float,
    propellant: RcsPropellant = COLD_GAS_N2,
    bandwidth_rad_s: float = 0.5,
    hold_error_rad: float = math.radians(5.0),
    tipoff_rad_s: float = math.radians(2.0),
    slew_rate_rad_s: float = math.radians(3.0),
    budget_factor: float = 3.0,
    base: RcsParams | None = None,
) -> tuple[RcsParams, float]:
    """RCS thrust and propellant load for the coasts the thrusters hold without a jet.

    Thrust: in each coast the couple gives the torque of a PD attitude hold of bandwidth
    w_n at an error theta, T = I w_n^2 theta (the coast autopilot's stiffness), so
    F = I w_n^2 theta / (2 arm) on the pitch arm of that coast and on the roll radius; the
    largest over the coasts, at least 1 N. Propellant: per coast and per pitch/yaw axis,
    the angular impulse that removes the separation tip-off rate and makes the coast's
    slews (start and stop), H = I (w_tip + 2 n_slew w_slew); a couple fires the impulse H / arm, so
    m = 2 H / (arm Isp g0) for the two axes (:func:`rcs_propellant_for_impulse`), summed
    over the coasts, times ``budget_factor`` for the hold and the roll control the budget
    leaves out (an assumption).

    Parameters
    ----------
    coasts : (pitch inertia [kg m^2], roll inertia [kg m^2], pitch arm [m], slews [-]) of
        each stack the RCS holds; roll_arm_m : roll radius of the thrusters [m]
    propellant : preset; bandwidth_rad_s [rad/s]; hold_error_rad [rad]
    tipoff_rad_s, slew_rate_rad_s : rates to remove and to slew at [rad/s]
    budget_factor : margin on the propellant budget [-]; base : other fields kept
    Returns (RcsParams with the thrust and the arms of the most demanding coast, propellant
    [kg]).
    """
    if not coasts or not roll_arm_m > 0.0 or min(c[2] for c in coasts) <= 0.0:
        raise ConfigError("rcs.pitch_arm_m", coasts, "> 0 for one coast at least", "m")
    k = bandwidth_rad_s**2 * hold_error_rad
    need = [max(k * c[0] / (2.0 * c[2]), k * c[1] / (2.0 * roll_arm_m)) for c in coasts]
    j = max(range(len(coasts)), key=need.__getitem__)
    p = replace(base or RcsParams(), propellant=propellant, thrust_N=max(1.0, need[j]),
                pitch_arm_m=coasts[j][2], roll_arm_m=roll_arm_m)  # fmt: skip
    h_over_arm = sum(
        2.0 * c[0] * (tipoff_rad_s + 2.0 * c[3] * slew_rate_rad_s) / c[2] for c in coasts
    )
    return p, budget_factor * rcs_propellant_for_impulse(p, h_over_arm)


__all__ = ["VANE_SIZING", "size_jet_vanes", "size_rcs"]
