"""Attitude-control hardware of the launcher: jet vanes, micro-thrusters (RCS), throttle.

Parameters are frozen dataclasses (SI) that also carry the hardware mass for the stack
budget; the physics are pure functions on floats that return new states (nothing is stored
on the parameter objects). The control law is :mod:`hylaunch.gnc.autopilot`, the split of a
moment demand among these actuators :mod:`hylaunch.gnc.allocation`.

Jet vanes
---------
Four vanes at the nozzle exit, in a "+" (cruciform) layout: vane k sits at azimuth
k 90 deg about x_B (k = 0 on +y_B, 1 on +z_B, 2 on -y_B, 3 on -z_B), hinged on a radial
axis, rooted on the exit ring. A positive deflection turns the vane's lift towards
+z_B (vanes 0, 2) or -y_B (vanes 1, 3), so that the pair (0, 2) deflected together gives
a pitch moment, the pair (1, 3) a yaw moment, and opposite deflections of a pair a roll
moment (see :func:`vane_loads`).

- Jet state at the exit: from the motor's vacuum thrust, mass flow, exit area, ratio of
  specific heats and exit Mach number, F_vac = mdot v_e + p_e A_e with
  p_e A_e = mdot v_e / (k M_e^2) (since p = rho a^2 / k), so v_e = F_vac / (mdot (1 +
  1 / (k M_e^2))), rho_e = mdot / (v_e A_e) and the jet dynamic pressure
  q_e = rho_e v_e^2 / 2 = mdot v_e / (2 A_e) (:func:`exit_state`).
- Lift: supersonic linear (Ackeret) theory, C_L = 4 delta / beta, beta = sqrt(M_e^2 - 1),
  with the tip-Mach-cone loss of a rectangular planform of aspect ratio A = span / chord
  (both edges free), C_L_alpha = (4 / beta) (1 - 1 / (2 beta A)) for beta A >= 1
  (H. Ashley & M. Landahl, *Aerodynamics of Wings and Bodies*, 1965, on rectangular wings
  in supersonic flow; R. T. Jones
  & D. Cohen, *High Speed Wing Theory*, 1960), times an empirical effectiveness factor for
  the non-uniform, boundary-layer-laden jet and the vane-to-vane interference (default
  0.8, an assumption; see docs/control.md for what it was and was not checked against).
  The exact two-dimensional flat-plate result of oblique-shock / Prandtl-Meyer theory
  (J. D. Anderson, *Modern Compressible Flow*, 3rd ed., ch. 4) is available as
  :func:`flat_plate_shock_expansion` to bound the error of the linear theory at large
  deflection.
- Drag (the thrust loss): wave drag of the lifting plate 4 delta^2 / beta (same factors as
  the lift) plus the thickness wave drag of a double wedge 4 (t/c)^2 / beta (Ackeret), the
  blunt leading edge (cylinder of radius r_le: modified-Newtonian pressure, Cp_max times
  the 2/3 of a cylinder's projected area, on 2 r_le / c), and friction 2 Cf (turbulent flat
  plate, both faces, Schultz-Grunow). At zero deflection this is a loss of a few percent of
  thrust for a typical blunt vane, growing as delta^2.
- Erosion (aluminised solid exhaust, option): the chord shrinks at ``chord_loss_m_s`` while
  the jet runs (:func:`eroded_chord`); the lift falls with the planform.
- Servo: second-order lag (natural frequency, damping) with rate and position limits
  (:func:`servo_step`).

Micro-thrusters (RCS)
---------------------
On-off valves of thrust F and minimum on-time t_min (minimum impulse bit F t_min). A
continuous torque demand is turned into pulse widths per control period
(:func:`pwm_step`) with the impulse that could not be delivered carried to the next period
(error feedback), so that the mean torque equals the demand to within one minimum impulse
bit. Propellant from the impulse, m = I / (Isp g0); the tank is sized for the load
(:func:`rcs_tank`). Presets: cold-gas nitrogen, Isp 73 s (measured; 80 s theoretical) and
monopropellant hydrazine, Isp 220 s (steady state, vacuum) (G. P. Sutton & O. Biblarz,
*Rocket Propulsion Elements*, 9th ed.: its cold-gas performance table and its section on
hydrazine monopropellant). Pulse-mode Isp losses are not modelled.

Throttle
--------
The commanded oxidiser-flow fraction of the hybrid stage through a first-order actuator
with slew-rate and range limits (:func:`throttle_step`, solved exactly over a step); the
motor's chamber dynamics respond downstream of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hylaunch.errors import ConfigError
from hylaunch.units import G0

# ----------------------------------------------------------------------------- jet state


@dataclass(frozen=True)
class ExitState:
    """Static state of the jet at the nozzle exit (SI).

    Attributes
    ----------
    velocity_m_s : v_e; density_kg_m3 : rho_e; pressure_Pa : p_e; mach : M_e;
    gamma : ratio of specific heats [-]
    """

    velocity_m_s: float
    density_kg_m3: float
    pressure_Pa: float
    mach: float
    gamma: float

    @property
    def dynamic_pressure_Pa(self) -> float:
        """q_e = rho_e v_e^2 / 2 [Pa]."""
        return 0.5 * self.density_kg_m3 * self.velocity_m_s**2

    @property
    def beta(self) -> float:
        """Prandtl-Glauert factor sqrt(M_e^2 - 1) [-]."""
        return math.sqrt(self.mach * self.mach - 1.0)


def exit_mach(area_ratio: float, gamma: float) -> float:
    """Supersonic exit Mach number of an ideal nozzle of area ratio A_e/A_t [-]: the exit
    pressure ratio of :func:`hylaunch.propulsion.nozzle.exit_pressure_ratio` (isentropic),
    then M^2 = 2/(k-1) (pr^(-(k-1)/k) - 1)."""
    from hylaunch.propulsion.nozzle import exit_pressure_ratio

    if not area_ratio > 1.0:
        raise ConfigError("vanes.area_ratio", area_ratio, "> 1 (supersonic exit)")
    pr = exit_pressure_ratio(area_ratio, gamma)
    return math.sqrt(2.0 / (gamma - 1.0) * (pr ** (-(gamma - 1.0) / gamma) - 1.0))


def exit_state(
    thrust_vac_N: float, mdot_kg_s: float, exit_area_m2: float, gamma: float, mach: float
) -> ExitState:
    """Exit state from the motor's vacuum thrust [N], nozzle flow [kg/s], exit area [m^2],
    ratio of specific heats [-] and exit Mach number [-] (module docstring)."""
    if not (thrust_vac_N > 0.0 and mdot_kg_s > 0.0 and exit_area_m2 > 0.0):
        raise ConfigError(
            "vanes.motor", (thrust_vac_N, mdot_kg_s, exit_area_m2), "thrust, flow, area > 0"
        )
    if not mach > 1.0:
        raise ConfigError("vanes.exit_mach", mach, "> 1 (vanes need a supersonic jet)")
    v = thrust_vac_N / (mdot_kg_s * (1.0 + 1.0 / (gamma * mach * mach)))
    rho = mdot_kg_s / (v * exit_area_m2)
    p = rho * (v / mach) ** 2 / gamma
    return ExitState(v, rho, p, mach, gamma)


# ----------------------------------------------------------------------------- jet vanes


@dataclass(frozen=True)
class JetVaneParams:
    """Four jet vanes at the nozzle exit and their servos.

    Parameters
    ----------
    chord_m, span_m, thickness_m : vane planform and maximum thickness [m]
    leading_edge_radius_m : bluntness of the leading edge [m]
    effectiveness : empirical factor on the linear-theory lift and lift-dependent drag [-]
    max_deflection_rad, max_rate_rad_s : servo position and rate limits
    servo_natural_frequency_rad_s, servo_damping : second-order servo [rad/s], [-]
    hinge_aft_of_exit_m : hinge line (mid-chord, where the vane's lift acts) aft of the
        nozzle exit plane [m]
    chord_loss_m_s : erosion of the chord while the jet runs [m/s] (0: no erosion)
    density_kg_m3 : vane material (default tungsten, 19250 kg/m^3)
    servo_mass_kg : one servo with its linkage [kg]; mount_mass_kg : the ring [kg]
    cp_max : stagnation pressure coefficient of the leading edge (modified Newtonian;
        1.8 is the Rayleigh-pitot value for gamma 1.2 at M 3) [-]
    """

    chord_m: float = 0.08
    span_m: float = 0.06
    thickness_m: float = 0.008
    leading_edge_radius_m: float = 0.002
    effectiveness: float = 0.8
    max_deflection_rad: float = math.radians(20.0)
    max_rate_rad_s: float = math.radians(300.0)
    servo_natural_frequency_rad_s: float = 2.0 * math.pi * 12.0
    servo_damping: float = 0.7
    hinge_aft_of_exit_m: float = 0.06
    chord_loss_m_s: float = 0.0
    density_kg_m3: float = 19250.0
    servo_mass_kg: float = 0.6
    mount_mass_kg: float = 1.5
    cp_max: float = 1.8

    def __post_init__(self) -> None:
        positive = ("chord_m", "span_m", "thickness_m", "effectiveness",
                    "max_deflection_rad", "max_rate_rad_s", "servo_natural_frequency_rad_s",
                    "servo_damping")  # fmt: skip
        for key in positive:
            v = getattr(self, key)
            if not v > 0.0:
                raise ConfigError(f"vanes.{key}", v, "> 0")
        if not self.max_deflection_rad < math.radians(35.0):
            raise ConfigError(
                "vanes.max_deflection_rad", self.max_deflection_rad, "< 0.61 (35 deg, stall)"
            )
        if self.chord_loss_m_s < 0.0 or self.leading_edge_radius_m < 0.0:
            raise ConfigError(
                "vanes.chord_loss_m_s", self.chord_loss_m_s, ">= 0 (and leading edge >= 0)"
            )

    @property
    def mass_kg(self) -> float:
        """Four vanes (a double wedge has half its chord x span x thickness volume), four
        servos and the mount ring [kg]."""
        vane = 0.5 * self.chord_m * self.span_m * self.thickness_m * self.density_kg_m3
        return 4.0 * (vane + self.servo_mass_kg) + self.mount_mass_kg


def eroded_chord(p: JetVaneParams, exposure_s: float) -> float:
    """Chord after ``exposure_s`` seconds in the jet [m] (linear recession, floored at the
    thickness: the vane is gone as a lifting surface when its chord reaches it)."""
    return max(p.chord_m - p.chord_loss_m_s * max(exposure_s, 0.0), p.thickness_m)


def lift_slope_per_rad(p: JetVaneParams, jet: ExitState, chord_m: float | None = None) -> float:
    """Vane lift-curve slope on its planform, effectiveness included [1/rad] (module doc)."""
    c = p.chord_m if chord_m is None else chord_m
    b = jet.beta
    ar = p.span_m / c
    tip = 1.0 - 1.0 / (2.0 * b * ar) if b * ar >= 1.0 else 0.5 * b * ar
    return p.effectiveness * 4.0 / b * tip


def _cf_turbulent(re: float) -> float:
    """Schultz-Grunow mean turbulent flat-plate friction, Re floored at 1e5."""
    re = max(re, 1.0e5)
    return 0.427 / (math.log10(re) - 0.407) ** 2.64


def vane_coefficients(
    p: JetVaneParams,
    jet: ExitState,
    delta_rad: float,
    chord_m: float | None = None,
    reynolds: float = 1.0e6,
) -> tuple[float, float]:
    """(C_L, C_D) of one vane on its planform at deflection delta [rad] (module docstring).

    ``reynolds`` is the chord Reynolds number of the jet (friction only; weak influence).
    """
    c = p.chord_m if chord_m is None else chord_m
    b = jet.beta
    cla = lift_slope_per_rad(p, jet, c)
    cl = cla * delta_rad
    tc = p.thickness_m / c
    cd0 = 4.0 * tc * tc / b + 2.0 * _cf_turbulent(reynolds)
    cd0 += p.cp_max * (2.0 / 3.0) * 2.0 * p.leading_edge_radius_m / c
    cd = cd0 + cla * delta_rad * delta_rad
    return cl, cd


def vane_force(
    p: JetVaneParams, jet: ExitState, delta_rad: float, chord_m: float | None = None
) -> tuple[float, float]:
    """(lift [N], drag [N]) of one vane: coefficients times q_e times chord x span."""
    c = p.chord_m if chord_m is None else chord_m
    cl, cd = vane_coefficients(p, jet, delta_rad, c)
    qs = jet.dynamic_pressure_Pa * c * p.span_m
    return qs * cl, qs * cd


def vane_loads(
    p: JetVaneParams,
    jet: ExitState,
    deltas_rad,
    lever_m: float,
    exit_radius_m: float,
    chord_m: float | None = None,
) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Force [N] and moment about the cg [N m] (body axes) of the four vanes.

    Parameters
    ----------
    deltas_rad : the four deflections (layout in the module docstring) [rad]
    lever_m : distance from the cg aft to the vanes' hinge line (positive) [m]
    exit_radius_m : nozzle exit radius [m]; the vanes' lift acts at mid-span,
        r = exit radius - span / 2
    chord_m : eroded chord [m] (default: the new chord)

    Vane k sits at azimuth k 90 deg, r = (-lever, r_v cos phi_k, r_v sin phi_k); a
    positive deflection lifts vanes 0 and 2 along +z_B and vanes 1 and 3 along -y_B, and
    every vane's drag acts along -x_B; the moment is the sum of r x F. To first order the
    pair (0, 2) gives M_y = 2 lever L, the pair (1, 3) M_z = 2 lever L, and
    delta_0 - delta_2 + delta_1 - delta_3 the roll moment r_v L per vane.
    """
    r_v = exit_radius_m - 0.5 * p.span_m
    fx = fy = fz = mx = my = mz = 0.0
    for k, d in enumerate(deltas_rad):
        lift, drag = vane_force(p, jet, d, chord_m)
        phi = 0.5 * math.pi * k
        ry, rz = r_v * math.cos(phi), r_v * math.sin(phi)
        # lift direction: +z for the y-vanes (k = 0, 2), -y for the z-vanes (k = 1, 3)
        ny, nz = (0.0, 1.0) if k % 2 == 0 else (-1.0, 0.0)
        f = (-drag, lift * ny, lift * nz)
        r = (-lever_m, ry, rz)
        fx, fy, fz = fx + f[0], fy + f[1], fz + f[2]
        mx += r[1] * f[2] - r[2] * f[1]
        my += r[2] * f[0] - r[0] * f[2]
        mz += r[0] * f[1] - r[1] * f[0]
    return (fx, fy, fz), (mx, my, mz)


def vane_effectiveness(
    p: JetVaneParams,
    jet: ExitState,
    lever_m: float,
    exit_radius_m: float,
    chord_m: float | None = None,
) -> tuple[float, float]:
    """(pitch/yaw moment per rad of a pair deflected together, roll moment per rad of one
    vane) at small deflection [N m/rad]: 2 q_e S C_L_alpha lever and q_e S C_L_alpha r_v."""
    c = p.chord_m if chord_m is None else chord_m
    k = jet.dynamic_pressure_Pa * c * p.span_m * lift_slope_per_rad(p, jet, c)
    return 2.0 * k * lever_m, k * (exit_radius_m - 0.5 * p.span_m)


def flat_plate_shock_expansion(mach: float, delta_rad: float, gamma: float) -> tuple[float, float]:
    """Exact inviscid (C_L, C_D) of a 2-D flat plate at incidence delta in a supersonic
    stream: oblique shock on the windward face (theta-beta-M relation), Prandtl-Meyer
    expansion on the leeward face (Anderson, *Modern Compressible Flow*, ch. 4: the
    theta-beta-M relation and the Prandtl-Meyer function).
    Raises ConfigError when the shock detaches."""
    from scipy.optimize import brentq

    g, m, d = gamma, mach, abs(delta_rad)
    if d == 0.0:
        return 0.0, 0.0

    def tan_theta(beta_s: float) -> float:
        s2 = (m * math.sin(beta_s)) ** 2
        return 2.0 / math.tan(beta_s) * (s2 - 1.0) / (m * m * (g + math.cos(2 * beta_s)) + 2.0)

    mu = math.asin(1.0 / m)
    # weak-shock root: theta rises from 0 at the Mach angle to its maximum
    grid = [mu + (0.5 * math.pi - mu) * i / 400 for i in range(1, 400)]
    i_max = max(range(len(grid)), key=lambda i: tan_theta(grid[i]))
    if math.atan(tan_theta(grid[i_max])) < d:
        raise ConfigError("vanes.max_deflection_rad", delta_rad, "below shock detachment")
    bs = brentq(lambda b: math.atan(tan_theta(b)) - d, mu + 1e-12, grid[i_max])
    mn2 = (m * math.sin(bs)) ** 2
    p_low = 1.0 + 2.0 * g / (g + 1.0) * (mn2 - 1.0)

    def nu(mm: float) -> float:
        a = math.sqrt((g + 1.0) / (g - 1.0))
        return a * math.atan(math.sqrt((mm * mm - 1.0) / (a * a))) - math.atan(
            math.sqrt(mm * mm - 1.0)
        )

    target = nu(m) + d
    m2 = brentq(lambda mm: nu(mm) - target, m, 200.0)
    k = (g - 1.0) / 2.0
    p_up = ((1.0 + k * m * m) / (1.0 + k * m2 * m2)) ** (g / (g - 1.0))
    cn = (p_low - p_up) / (0.5 * g * m * m)
    cl, cd = cn * math.cos(d), cn * math.sin(d)
    return math.copysign(cl, delta_rad), cd


# ----------------------------------------------------------------------------- servo


def servo_step(
    p: JetVaneParams, delta: float, rate: float, command: float, dt: float
) -> tuple[float, float]:
    """Advance one servo by dt [s]: delta'' = wn^2 (clip(command) - delta) - 2 zeta wn
    delta', with |delta'| <= max rate and |delta| <= max deflection (a hard stop zeroes the
    rate). Semi-implicit Euler on sub-steps of at most 0.02 / wn. Returns (delta, rate)."""
    lim, rlim = p.max_deflection_rad, p.max_rate_rad_s
    wn, z = p.servo_natural_frequency_rad_s, p.servo_damping
    u = min(max(command, -lim), lim)
    n = max(1, math.ceil(dt * wn / 0.02))
    h = dt / n
    for _ in range(n):
        acc = wn * wn * (u - delta) - 2.0 * z * wn * rate
        rate = min(max(rate + h * acc, -rlim), rlim)
        delta += h * rate
        if delta > lim or delta < -lim:
            delta, rate = min(max(delta, -lim), lim), 0.0
    return delta, rate


# ----------------------------------------------------------------------------- RCS


@dataclass(frozen=True)
class RcsPropellant:
    """Propellant preset: vacuum specific impulse [s], storage and valve data."""

    name: str
    isp_s: float
    min_on_time_s: float
    source: str


COLD_GAS_N2 = RcsPropellant(
    "nitrogen", 73.0, 0.005, "Sutton & Biblarz, cold-gas performance table (N2: 73 s measured)"
)
HYDRAZINE = RcsPropellant(
    "hydrazine", 220.0, 0.015, "Sutton & Biblarz, monopropellant hydrazine (catalytic, vacuum)"
)
RCS_PRESETS = {"nitrogen": COLD_GAS_N2, "hydrazine": HYDRAZINE}


@dataclass(frozen=True)
class RcsParams:
    """Micro-thruster set: two thrusters per torque direction per axis (couples).

    Parameters
    ----------
    propellant : :data:`COLD_GAS_N2` or :data:`HYDRAZINE` (or a custom RcsPropellant)
    thrust_N : one thruster [N]
    roll_arm_m : radius of the roll thrusters [m]; pitch_arm_m : lever of the pitch/yaw
        thrusters from the cg [m]
    control_period_s : PWM frame [s]; valve_resolution_s : valve clock [s]
    thruster_mass_kg : one thruster with valve [kg] (12 thrusters)
    """

    propellant: RcsPropellant = COLD_GAS_N2
    thrust_N: float = 10.0
    roll_arm_m: float = 0.3
    pitch_arm_m: float = 3.0
    control_period_s: float = 0.05
    valve_resolution_s: float = 0.001
    thruster_mass_kg: float = 0.15

    def __post_init__(self) -> None:
        for key in ("thrust_N", "roll_arm_m", "pitch_arm_m", "control_period_s"):
            v = getattr(self, key)
            if not v > 0.0:
                raise ConfigError(f"rcs.{key}", v, "> 0")
        if not 0.0 < self.propellant.min_on_time_s < self.control_period_s:
            raise ConfigError(
                "rcs.min_on_time_s", self.propellant.min_on_time_s,
                f"> 0 and < control period {self.control_period_s} s", "s",
            )  # fmt: skip

    @property
    def max_torque_N_m(self) -> tuple[float, float, float]:
        """Torque of one couple (two thrusters) per axis [N m]."""
        return (
            2.0 * self.thrust_N * self.roll_arm_m,
            2.0 * self.thrust_N * self.pitch_arm_m,
            2.0 * self.thrust_N * self.pitch_arm_m,
        )

    @property
    def min_impulse_bit_Ns(self) -> float:
        """Minimum impulse bit of one thruster F t_min [N s]."""
        return self.thrust_N * self.propellant.min_on_time_s

    @property
    def dry_mass_kg(self) -> float:
        """Twelve thrusters (2 per direction per axis) [kg]; the tank is in :func:`rcs_tank`."""
        return 12.0 * self.thruster_mass_kg


def pwm_step(p: RcsParams, torque_cmd_N_m, carry_Nms=(0.0, 0.0, 0.0)):
    """Pulse widths for one control period from a continuous torque demand (body axes).

    The angular impulse demanded this period plus the carried remainder is delivered as an
    on-time t = |H| / T_max, quantised down to the valve clock, capped at the period,
    and zero below the minimum on-time; what was not delivered is carried (error feedback).

    Returns
    -------
    on_s : signed on-time per axis [s] (sign = torque direction; one couple fires)
    torque_mean : mean torque over the period [N m]
    carry : angular impulse carried to the next period [N m s]
    propellant_kg : propellant used this period (two thrusters per firing axis)
    """
    period, q = p.control_period_s, p.valve_resolution_s
    tmin = p.propellant.min_on_time_s
    on, mean, carry, fired = [], [], [], 0.0
    for cmd, c, tmax in zip(torque_cmd_N_m, carry_Nms, p.max_torque_N_m, strict=True):
        want = cmd * period + c
        t = min(abs(want) / tmax, period)
        t = math.floor(t / q + 1e-9) * q if q > 0.0 else t
        if t < tmin - 1e-12:
            t = 0.0
        h = math.copysign(t * tmax, want)
        on.append(math.copysign(t, want))
        mean.append(h / period)
        # the carry is bounded: beyond saturation the excess is dropped, not stored
        carry.append(max(min(want - h, tmax * tmin), -tmax * tmin) if t < period else 0.0)
        fired += 2.0 * t
    propellant = p.thrust_N * fired / (p.propellant.isp_s * G0)
    return tuple(on), tuple(mean), tuple(carry), propellant


def rcs_propellant_for_impulse(p: RcsParams, impulse_Ns: float) -> float:
    """Propellant for a total thruster impulse [N s]: m = I / (Isp g0) [kg]."""
    return impulse_Ns / (p.propellant.isp_s * G0)


@dataclass(frozen=True)
class RcsTank:
    """Sized RCS storage: propellant, pressurant, tank shell [kg], volume [m^3], pressure."""

    propellant_kg: float
    pressurant_kg: float
    tank_mass_kg: float
    volume_m3: float
    pressure_Pa: float

    @property
    def loaded_mass_kg(self) -> float:
        """Propellant + pressurant + shell [kg] (for the stack budget)."""
        return self.propellant_kg + self.pressurant_kg + self.tank_mass_kg


N2H4_DENSITY = 1008.0  # [kg/m^3] at 293 K (specific gravity 1.01, Sutton & Biblarz's table)


def _n2_density_coolprop(p_Pa: float, T_K: float) -> float:
    """Real-gas nitrogen density [kg/m^3] from CoolProp (Span et al. 2000 equation of state)."""
    from CoolProp.CoolProp import PropsSI

    return float(PropsSI("D", "P", p_Pa, "T", T_K, "Nitrogen"))


def _n2_density(p_Pa: float, T_K: float) -> float:
    """Real-gas nitrogen density [kg/m^3] at p [Pa], T [K]: CoolProp's value (Span et al.
    2000 equation of state), kept in the on-disk value cache (:mod:`hylaunch._value_cache`,
    keyed by CoolProp's version) so a later process need not import CoolProp."""
    from hylaunch._value_cache import cached_floats, library_version

    (rho,) = cached_floats(
        "coolprop",
        library_version("CoolProp"),
        ("D", "P", float(p_Pa), "T", float(T_K), "Nitrogen"),
        1,
        lambda: (_n2_density_coolprop(p_Pa, T_K),),
    )
    return rho


def rcs_tank(
    p: RcsParams,
    propellant_kg: float,
    pressure_Pa: float | None = None,
    end_pressure_Pa: float | None = None,
    T_K: float = 293.15,
    margin: float = 0.1,
    material: str = "al7075-t6",
) -> RcsTank:
    """Size the RCS tank for a propellant load [kg] (plus ``margin``, fraction).

    Cold gas: nitrogen stored at ``pressure_Pa`` (default 30 MPa), isothermal blowdown to
    ``end_pressure_Pa`` (default 2 MPa, regulator inlet); the gas left at the end is
    carried as residual ("pressurant"): V = m / (rho(p0) - rho(p1)).
    Hydrazine: blowdown tank (default 2.4 MPa to 0.6 MPa, blowdown ratio 4) with nitrogen
    pressurant: V_gas,0 = V_liq p1 / (p0 - p1). The shell is a sphere sized by
    :func:`hylaunch.propulsion.tanks.size_vessel` (safety factor 1.5).
    """
    from hylaunch.propulsion.tanks import get_alloy, size_vessel

    if not propellant_kg >= 0.0:
        raise ConfigError("rcs.propellant_kg", propellant_kg, ">= 0", "kg")
    m = propellant_kg * (1.0 + margin)
    cold = p.propellant.name == "nitrogen"
    p0 = pressure_Pa if pressure_Pa is not None else (30e6 if cold else 2.4e6)
    p1 = end_pressure_Pa if end_pressure_Pa is not None else (2e6 if cold else 0.6e6)
    if not p0 > p1 > 0.0:
        raise ConfigError("rcs.end_pressure_Pa", p1, f"> 0 and < storage {p0:.4g} Pa", "Pa")
    if m == 0.0:
        return RcsTank(0.0, 0.0, 0.0, 0.0, p0)
    if cold:
        r0, r1 = _n2_density(p0, T_K), _n2_density(p1, T_K)
        vol = m / (r0 - r1)
        gas = r1 * vol
    else:
        v_liq = m / N2H4_DENSITY
        v_gas = v_liq * p1 / (p0 - p1)
        vol = v_liq + v_gas
        gas = _n2_density(p0, T_K) * v_gas
    vessel = size_vessel(vol, 10.0, p0, get_alloy(material), min_gauge=0.5e-3)
    return RcsTank(m, gas, vessel.mass, vol, p0)


# ----------------------------------------------------------------------------- throttle


@dataclass(frozen=True)
class ThrottleParams:
    """Oxidiser-flow throttle of a hybrid stage (fraction of the nominal flow).

    Parameters
    ----------
    min_fraction, max_fraction : range [-]; slew_per_s : rate limit [1/s];
    time_constant_s : first-order lag of the valve and feed [s]; mass_kg : valve and drive
    """

    min_fraction: float = 0.4
    max_fraction: float = 1.0
    slew_per_s: float = 0.5
    time_constant_s: float = 0.1
    mass_kg: float = 1.2

    def __post_init__(self) -> None:
        if not 0.0 <= self.min_fraction < self.max_fraction:
            raise ConfigError(
                "throttle.min_fraction", self.min_fraction,
                f">= 0 and < max_fraction {self.max_fraction}",
            )  # fmt: skip
        for key in ("slew_per_s", "time_constant_s"):
            if not getattr(self, key) > 0.0:
                raise ConfigError(f"throttle.{key}", getattr(self, key), "> 0")


def throttle_step(p: ThrottleParams, fraction: float, command: float, dt: float) -> float:
    """Exact solution over dt [s] of f' = clip((u - f) / tau, +-slew), u = command clipped
    to the range: a ramp at the slew rate while |u - f| > slew tau, then the exponential
    approach u + (f - u) exp(-t / tau)."""
    u = min(max(command, p.min_fraction), p.max_fraction)
    tau, s = p.time_constant_s, p.slew_per_s
    e = fraction - u
    band = s * tau
    t = dt
    if abs(e) > band:
        t_ramp = (abs(e) - band) / s
        if t_ramp >= t:
            return fraction - math.copysign(s * t, e)
        e = math.copysign(band, e)
        t -= t_ramp
    return u + e * math.exp(-t / tau)


__all__ = [
    "COLD_GAS_N2",
    "HYDRAZINE",
    "RCS_PRESETS",
    "ExitState",
    "JetVaneParams",
    "RcsParams",
    "RcsPropellant",
    "RcsTank",
    "ThrottleParams",
    "eroded_chord",
    "exit_mach",
    "exit_state",
    "flat_plate_shock_expansion",
    "lift_slope_per_rad",
    "pwm_step",
    "rcs_propellant_for_impulse",
    "rcs_tank",
    "servo_step",
    "throttle_step",
    "vane_coefficients",
    "vane_effectiveness",
    "vane_force",
    "vane_loads",
]
