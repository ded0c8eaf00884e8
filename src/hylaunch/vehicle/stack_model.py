"""The launcher stack as the flight reads it: stage layouts, flight configurations (fixed
parts plus the active motor, their mass properties) and the stack of configurations
(docs/launcher_vehicle.md). :mod:`hylaunch.vehicle.stack` builds them from the vehicle
sections.

Stations ``s`` are metres aft of the nose tip of the full stack (the datum, fixed to the
structure in every configuration); body x_B = -s. Configuration 0 is the full stack at
lift-off; event i (stage separation or fairing jettison) turns configuration i into i + 1.
Each configuration is a fixed set of rigid parts plus at most one active motor, whose mass
is the state mass minus the fixed mass (so the mass properties always match the mass the
flight core integrates).
"""

from __future__ import annotations

from dataclasses import dataclass

from hylaunch.dynamics.model import ZERO33, MassProperties
from hylaunch.units import ATM, G0
from hylaunch.vehicle import structures as st
from hylaunch.vehicle.stack_motor import MotorTable


@dataclass(frozen=True, eq=False)
class StageLayout:
    """Where stage k sits: forward interface and base (nozzle exit) stations, radius [m]."""

    index: int
    name: str
    motor: MotorTable
    fwd_m: float
    base_m: float
    radius_m: float
    fins: object | None  # FinsConfig


class Configuration:
    """One flight configuration: fixed parts plus the active motor (see launcher_api.md)."""

    def __init__(self, index, name, parts, stage: StageLayout | None, outline, stack_stages):
        self.index = index
        self.name = name
        self.parts = tuple(parts)
        self.stage = stage.index if stage is not None else None
        self.motor = stage.motor if stage is not None else None
        self.outline = outline  # dict for aero: see aero.launcher.Outline
        self.stages = stack_stages  # StageLayouts still attached, bottom first
        m, _cg, ixx, _iyy = st.combine(self.parts)
        self.fixed_mass_kg = m
        self._S0 = sum(p.mass_kg * p.cg_m for p in self.parts)
        self._J0 = sum(p.iyy_kg_m2 + p.mass_kg * p.cg_m * p.cg_m for p in self.parts)
        self._X0 = ixx
        self._f = stage.fwd_m if stage is not None else 0.0
        if stage is not None:
            self.initial_mass_kg = m + self.motor.initial_mass_kg
            self.final_mass_kg = m + self.motor.final_mass_kg
            self.burn_time_s = self.motor.burn_time_s
            self.motor_end_time_s = self.motor.end_time_s
            self.exit_area_m2 = self.motor.exit_area_m2
            self.base_station_m = stage.base_m
        else:
            self.initial_mass_kg = self.final_mass_kg = m
            self.burn_time_s = self.motor_end_time_s = 0.0
            self.exit_area_m2 = 0.0
            self.base_station_m = max(p.aft_m for p in self.parts)
        self.nozzle_exit_B = (-self.base_station_m, 0.0, 0.0)
        self._cache_key = None
        self._cache_val = None
        self.aero = None  # set by the stack builder (aero.launcher.LauncherAero)

    def thrust_mdot(self, t_motor_s: float, p_amb_Pa: float) -> tuple[float, float]:
        """(thrust along +x_B [N], mdot [kg/s]) of the active motor; (0, 0) without one."""
        if self.motor is None:
            return 0.0, 0.0
        return self.motor.thrust_mdot(t_motor_s, p_amb_Pa)

    def mass_properties(self, t_motor_s: float, mass_kg: float) -> MassProperties:
        """Mass properties for the flight core at state mass ``mass_kg`` [kg].

        The active motor holds ``mass_kg - fixed_mass_kg``; its cg and inertia are
        interpolated against that mass; the stack cg and transverse inertia follow by the
        parallel-axis theorem about the datum: I_yy,cg = sum (I_i + m_i s_i^2) - M s_cg^2.
        dI/dt = (dI/dm_motor) (-mdot), mdot from ``t_motor_s``.
        """
        if self.motor is None:
            mdot = 0.0
        else:
            mdot = self.motor.thrust_mdot(t_motor_s, 0.0)[1]
        key = (mass_kg, mdot)
        if key == self._cache_key:
            return self._cache_val
        if self.motor is None:
            xcg = self._S0 / mass_kg
            iyy = self._J0 - mass_kg * xcg * xcg
            ixx, dixx, diyy = self._X0, 0.0, 0.0
        else:
            mm = mass_kg - self.fixed_mass_kg
            xl, ixm, iym, dx, dix, diy = self.motor.at_mass(mm)
            xm = self._f + xl
            S = self._S0 + mm * xm
            xcg = S / mass_kg
            iyy = self._J0 + iym + mm * xm * xm - S * xcg
            ixx = self._X0 + ixm
            dS = xm + mm * dx
            dI = diy + xm * xm + 2.0 * mm * xm * dx - 2.0 * xcg * dS + xcg * xcg
            dixx, diyy = -mdot * dix, -mdot * dI
        inertia = ((ixx, 0.0, 0.0), (0.0, iyy, 0.0), (0.0, 0.0, iyy))
        rate = (
            ZERO33
            if dixx == 0.0 and diyy == 0.0
            else ((dixx, 0.0, 0.0), (0.0, diyy, 0.0), (0.0, 0.0, diyy))
        )
        mp = MassProperties((-xcg, 0.0, 0.0), inertia, rate, mdot, self.nozzle_exit_B)
        self._cache_key, self._cache_val = key, mp
        return mp

    def mass_at(self, t_motor_s: float) -> float:
        """Configuration mass [kg] with the motor mass of its own record at t (reports)."""
        if self.motor is None:
            return self.fixed_mass_kg
        ms = self.motor.mass_kg
        if t_motor_s <= 0.0:
            return self.initial_mass_kg
        # propellant left = loaded - integral of mdot (trapezoid on the record)
        ts, md = self.motor.time_s, self.motor.mdot_kg_s
        used = 0.0
        for i in range(len(ts) - 1):
            if ts[i] >= t_motor_s:
                break
            t1 = min(ts[i + 1], t_motor_s)
            m1 = md[i] + (md[i + 1] - md[i]) * (t1 - ts[i]) / (ts[i + 1] - ts[i])
            used += 0.5 * (md[i] + m1) * (t1 - ts[i])
        return self.fixed_mass_kg + max(ms[-1] - used, ms[0])

    def aero_loads(self, fc, x_cg_m: float, power_on: bool):
        """Aerodynamic (force_B, moment_B about the cg) from the core's FlightConditions."""
        return self.aero.loads(fc, x_cg_m, power_on)

    def static_margin(self, mach: float, x_cg_m: float) -> float:
        """(x_cp - x_cg) / d [calibres] at small alpha (> 0: statically stable)."""
        return self.aero.static_margin(mach, x_cg_m)

    def with_aero(self, model) -> Configuration:
        """Replace the aerodynamic model of this configuration: a LauncherAero-like model
        (``loads(fc, x_cg_m, power_on)``) or any coefficient model (e.g. a TabulatedAero,
        stations aft of the stack datum), which is wrapped in CoefficientLauncherAero."""
        if not hasattr(model, "loads"):
            from hylaunch.aero.launcher import CoefficientLauncherAero

            model = CoefficientLauncherAero(model, self.exit_area_m2)
        self.aero = model
        return self


class Stack:
    """Stages, payload and fairing as a sequence of configurations (launcher_api.md)."""

    def __init__(self, stages, fairing_parts, payload_parts, parts_by_group, events, configs, info):
        self.stages = tuple(stages)
        self.fairing_parts = tuple(fairing_parts)
        self.payload_parts = tuple(payload_parts)
        self.parts_by_group = parts_by_group
        self.events = tuple(events)
        self.configurations = tuple(configs)
        self.info = info

    def config_after(self, event: str) -> int:
        """Index of the configuration that follows ``event``."""
        return self.events.index(event) + 1

    def separate(self, i: int, mass_kg: float) -> float:
        """State mass after event i, given the state mass ``mass_kg`` just before it [kg].

        Fairing jettison: mass_kg minus the fairing parts. Stage separation: the separated
        stage's parts and its motor (current mass mass_kg - fixed_mass_i) leave, i.e. the
        new mass is the fixed mass of the next configuration plus its loaded motor.
        """
        a, b = self.configurations[i], self.configurations[i + 1]
        if a.stage != b.stage:
            return b.initial_mass_kg
        keep = set(b.parts)
        return mass_kg - sum(p.mass_kg for p in a.parts if p not in keep)

    @property
    def liftoff_mass_kg(self) -> float:
        """Full-stack mass at ignition of stage 1 [kg]."""
        return self.configurations[0].initial_mass_kg

    def liftoff_thrust_N(self, p_amb_Pa: float = ATM, t_s: float = 1.0) -> float:
        """Stage-1 thrust at ``t_s`` after ignition and ambient pressure [N]."""
        return self.configurations[0].thrust_mdot(t_s, p_amb_Pa)[0]

    def liftoff_thrust_to_weight(self, p_amb_Pa: float = ATM, t_s: float = 1.0) -> float:
        """Lift-off thrust / (m g0) [-]."""
        return self.liftoff_thrust_N(p_amb_Pa, t_s) / (self.liftoff_mass_kg * G0)

    def summary(self) -> dict:
        """Mass breakdown [kg], lengths [m], lift-off figures."""
        out = {
            "liftoff_mass_kg": self.liftoff_mass_kg,
            "liftoff_thrust_N": self.liftoff_thrust_N(),
            "liftoff_thrust_to_weight": self.liftoff_thrust_to_weight(),
            "length_m": self.configurations[0].base_station_m,
            "groups_kg": {g: sum(p.mass_kg for p in ps) for g, ps in self.parts_by_group.items()},
            "parts_kg": {
                f"{p.group}/{p.name}": p.mass_kg for ps in self.parts_by_group.values() for p in ps
            },
            "stages": [],
            "events": list(self.events),
        }
        for s in self.stages:
            out["stages"].append(
                {
                    "name": s.name,
                    "motor_loaded_kg": s.motor.initial_mass_kg,
                    "motor_burnout_kg": s.motor.final_mass_kg,
                    "propellant_expelled_kg": s.motor.propellant_kg,
                    "ideal_propellant_kg": self.info.get("ideal", {}).get(s.name),
                    "structure_kg": sum(p.mass_kg for p in self.parts_by_group[s.name]),
                    "inert_fraction": _inert_fraction(self.parts_by_group[s.name], s.motor),
                    "diameter_m": 2 * s.radius_m,
                    "fwd_m": s.fwd_m,
                    "base_m": s.base_m,
                }
            )
        return out


def _inert_fraction(parts, motor: MotorTable) -> float:
    """Stage dry / (dry + expelled) [-]: structure (without the oxidiser vented from the stage
    above, whose parts are named "vented: ...") plus the motor at burnout."""
    dry = sum(p.mass_kg for p in parts if not p.name.startswith("vented:")) + motor.final_mass_kg
    return dry / (dry + motor.propellant_kg)


__all__ = ["Configuration", "Stack", "StageLayout"]
