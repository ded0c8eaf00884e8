"""The launcher's flight software as discrete-time components of the flight core: navigation,
guidance and the autopilot with its allocation, ticking at their own rates with a
computation delay and a zero-order hold (:class:`hylaunch.dynamics.simulate.Component`).

One :class:`FlightSoftware` flies a whole mission; the mission runner
(:mod:`hylaunch.mission.runner`) tells it at each phase what the phase is
(:meth:`FlightSoftware.start_phase`) and passes its components to ``simulate()``:

- navigation: :class:`~hylaunch.gnc.navigation.TrueStateNavigation` at the autopilot rate
  (publishes ``commands["nav"]``), or with ``GncParams.navigation`` in mode ``"ins"`` the
  sensors and the INS/EKF of :mod:`hylaunch.gnc.navigation.loop` (one for the whole
  mission, at the IMU rate). The guidance and the autopilot read the state only through
  it. The air data (air-relative velocity, dynamic pressure, Mach) are the core's flight
  conditions at the navigated state with the wind model (perfect air data); the mass is
  the plant's (no mass estimator is modelled).
- guidance (``guidance_rate_hz``, default 10 Hz): stage 1 flies its pitch program closed on
  attitude (its gravity turn on the air-relative velocity), with load relief: the
  commanded thrust direction is turned towards the air-relative velocity so that the
  commanded q alpha stays below the limit (so a wind is flown through at bounded load);
  the upper stages fly closed-loop PEG (:mod:`hylaunch.gnc.peg`), re-solved every
  ``peg_period_s`` (1 s) and blended into the stage's program (or zero angle of attack)
  while the dynamic pressure is high; the circularisation is a PEG
  velocity-only burn. The burn is cut on the guidance's frozen time to go. The output
  (a steering, a function of time with its rate) becomes valid ``guidance_delay_s`` after
  the tick.
- autopilot (``autopilot_rate_hz``, default 50 Hz; ``coast_autopilot_rate_hz`` in the long
  exo-atmospheric coasts): the gain-scheduled PID of :mod:`hylaunch.gnc.autopilot`
  (gains from the flight point of the configuration, rescheduled every tick), the moment
  allocated by :func:`hylaunch.gnc.allocation.allocate` among the four jet vanes of the
  burning stage and the RCS couples, the RCS by PWM (:func:`~hylaunch.vehicle.actuators.pwm_step`),
  the vane servos advanced by :func:`~hylaunch.vehicle.actuators.servo_step` over the
  period with the new command applied ``computation_delay_s`` after the tick (the servo is
  a plant element driven by a held command, so solving it over the period at the tick is
  its exact response to that command, to the servo sub-step). Anti-windup: the integral is
  held on an axis that saturates.

The vehicle model (:class:`hylaunch.vehicle.launcher.LauncherModel`) sees only the held
:class:`ActuatorCommand`: vane deflections (piecewise linear over the period from the
servo solution), the RCS mean torque of each PWM frame (duty x couple torque), the ullage
thrust and the propellant flow of the thrusters.

This module holds the parameters, the phase hand-over and the component wiring; the ticks
are in :mod:`hylaunch.gnc.fsw_guidance` (guidance, PEG phases),
:mod:`hylaunch.gnc.fsw_autopilot` (autopilot, command shaping; the held command itself is
:class:`~hylaunch.vehicle.actuator_command.ActuatorCommand`) and
:mod:`hylaunch.gnc.fsw_record` (the per-tick record).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Any

import numpy as np

from hylaunch.dynamics.eom import conditions
from hylaunch.gnc.autopilot import AutopilotDesign
from hylaunch.gnc.fsw_autopilot import AutopilotTick
from hylaunch.gnc.fsw_guidance import FAR, GuidanceTick, Steering, Vec
from hylaunch.gnc.fsw_record import TickLog
from hylaunch.gnc.fsw_tickloop import TickLoop
from hylaunch.gnc.navigation import TrueStateNavigation
from hylaunch.vehicle import actuators as act
from hylaunch.vehicle.actuator_command import NO_ACTUATION, ActuatorCommand

# ----------------------------------------------------------------------------- parameters


@dataclass(frozen=True)
class StageHardware:
    """Attitude-control hardware of one stage.

    Parameters
    ----------
    vanes : jet vanes in the stage's nozzle (None: none)
    jet_gamma : ratio of specific heats of the exhaust at the exit [-]
    area_ratio : nozzle exit-to-throat area ratio [-] (gives the exit Mach number)
    throttle : oxidiser-flow throttle of a hybrid (None: not throttleable)
    q_alpha_limit_Pa_rad : load-relief limit of this stage's commanded q alpha [Pa rad]
        (None: :attr:`GncParams.q_alpha_limit_Pa_rad`); for a statically unstable stage
        it is the angle of attack its vanes can trim with room left to control
    """

    vanes: act.JetVaneParams | None = field(default_factory=act.JetVaneParams)
    jet_gamma: float = 1.2
    area_ratio: float = 10.0
    throttle: act.ThrottleParams | None = None
    q_alpha_limit_Pa_rad: float | None = None

    @property
    def exit_mach(self) -> float:
        """Exit Mach number of the ideal nozzle (:func:`~hylaunch.vehicle.actuators.exit_mach`)."""
        return act.exit_mach(self.area_ratio, self.jet_gamma)


@dataclass(frozen=True)
class GncParams:
    """Flight-software rates, delays, limits and hardware (SI).

    Parameters
    ----------
    control : ``"actuators"`` (this module) or ``"ideal"`` (the ideal torque of
        :class:`~hylaunch.gnc.attitude.IdealAttitudeLoop`)
    guidance_rate_hz, guidance_delay_s : guidance tick rate [Hz] and its computation delay [s]
    peg_period_s : PEG re-solution period [s] (a multiple of the guidance period)
    autopilot_rate_hz, computation_delay_s : autopilot rate [Hz] and delay [s]
    coast_autopilot_rate_hz : autopilot rate in the long vacuum coasts [Hz]
    coast_natural_frequency_rad_s : attitude-hold bandwidth without a jet [rad/s]
    command_rate_limit_rad_s : largest turn rate of the commanded direction the autopilot
        follows [rad/s] (command shaping)
    ignition_hold_s, ignition_ramp_s, ignition_accel_limit_rad_s2 : command shaping after
        a stage's ignition (a stage's burn after an unpowered phase, not the restart;
        :meth:`FlightSoftware._ramp_in`):
        the previous command is continued for the hold [s] while the jet builds up, then
        pursued by a reference of bounded angular acceleration [rad/s^2], the roll
        reference turned over the ramp [s], so that the moment demanded stays within what
        the vanes of the new jet can give (ramp 0: no shaping)
    vane_min_thrust_fraction : the vanes steer only while the burning stage's vacuum thrust
        is at least this fraction of its peak [-]. Their force is the jet's dynamic
        pressure times the vane area and lift slope, and at the nozzle exit
        q_e = F_vac / (2 A_e (1 + 1 / (gamma M_e^2))) (from the exit state of
        :func:`~hylaunch.vehicle.actuators.exit_state`), so the effectiveness falls in
        proportion to the thrust at a tail-off or an ignition; below the fraction the
        vanes are commanded to zero and the attitude is held by the RCS with the PD hold
        without a jet (a quarter: the deflection for a given moment is then at most four
        times the full-thrust one, instead of growing to the stop as the jet vanishes)
    coast_deadband_rad, coast_rate_band_rad_s : attitude dead band of the RCS-only hold in
        the long vacuum coasts [rad] (inside it only rates above the rate band [rad/s] are
        damped; none in the ullage burn, so that the restart starts on its attitude)
    q_alpha_limit_Pa_rad : load-relief limit of the commanded q alpha [Pa rad]
    q_blend_Pa : above this dynamic pressure an upper stage flies its open-loop program
        (or zero angle of attack without one), below it the steering blends linearly in q
        into PEG [Pa]
    cutoff_altitude_m : altitude of the horizontal cutoff of the last burn [m]
    path_time_constant_s : stage 1 closed on the trajectory
        (:class:`~hylaunch.gnc.guidance.PathTracking`): time constant of its flight-path
        error [s]; 0: stage 1 flies its open-loop program
    rcs : micro-thrusters (their arms are set per configuration from the cg)
    rcs_station_m : station of the RCS module (aft of the nose) [m]; None: the top stage's
        forward end
    rcs_propellant_kg : RCS propellant loaded [kg]
    ullage_thrust_N, ullage_s : the ullage burn before the restart (two aft-facing
        thrusters of the RCS supply) [N total], [s]
    stages : hardware of each stage (stage 1 first)
    navigation : what the guidance and the autopilot read
        (:class:`~hylaunch.gnc.navigation.loop.NavigationConfig`; None or ``mode = "true"``:
        the plant state, :class:`~hylaunch.gnc.navigation.TrueStateNavigation`)
    """

    control: str = "actuators"
    guidance_rate_hz: float = 10.0
    guidance_delay_s: float = 0.02
    peg_period_s: float = 1.0
    autopilot_rate_hz: float = 50.0
    computation_delay_s: float = 0.01
    coast_autopilot_rate_hz: float = 2.0
    coast_natural_frequency_rad_s: float = 0.5
    command_rate_limit_rad_s: float = math.radians(5.0)
    ignition_hold_s: float = 0.2
    ignition_ramp_s: float = 1.0
    ignition_accel_limit_rad_s2: float = math.radians(5.0)
    vane_min_thrust_fraction: float = 0.25
    coast_deadband_rad: float = math.radians(1.5)
    coast_rate_band_rad_s: float = math.radians(0.02)
    q_alpha_limit_Pa_rad: float = 150e3 * math.pi / 180.0
    q_blend_Pa: float = 1000.0
    cutoff_altitude_m: float = 150e3
    path_time_constant_s: float = 0.0
    rcs: act.RcsParams = field(default_factory=act.RcsParams)
    rcs_station_m: float | None = None
    rcs_propellant_kg: float = 2.0
    ullage_thrust_N: float = 20.0
    ullage_s: float = 10.0
    stages: tuple[StageHardware, ...] = ()
    navigation: Any = None

    @property
    def design(self) -> AutopilotDesign:
        """Autopilot design rules at this rate and delay."""
        return AutopilotDesign(
            control_period_s=1.0 / self.autopilot_rate_hz,
            computation_delay_s=self.computation_delay_s,
        )

    def q_alpha_limit(self, stage: int | None) -> float:
        """Load-relief limit of stage ``stage`` [Pa rad]."""
        hw = self.hardware(stage)
        if hw is None or hw.q_alpha_limit_Pa_rad is None:
            return self.q_alpha_limit_Pa_rad
        return hw.q_alpha_limit_Pa_rad

    def hardware(self, stage: int | None) -> StageHardware | None:
        """Hardware of stage ``stage`` (1-based; None or beyond the list: none)."""
        if stage is None or stage < 1 or stage > len(self.stages):
            return None
        return self.stages[stage - 1]


# ----------------------------------------------------------------------------- phases


@dataclass
class PhaseSpec:
    """What the runner tells the flight software at the start of a phase.

    kind : ``"program"`` (a :class:`GuidanceLaw` ``law``), ``"peg"`` (closed-loop burn),
        ``"hold"`` (the law, attitude hold without a jet); cfg : the flight software's
        knowledge of the configuration; burning; t_start_s, t_motor_start_s;
    slow : a long vacuum coast (coast autopilot rate); ullage : fire the ullage thrusters;
    peg : (Peg, stage index, motor end time of the burn) for ``kind = "peg"``
    """

    kind: str
    cfg: Any
    burning: bool
    t_start_s: float
    t_motor_start_s: float
    law: Any = None
    slow: bool = False
    ullage: bool = False
    peg: Any = None
    ignition_at_s: float | None = None


class _Component:
    """A discrete component bound to a method of the flight software."""

    def __init__(self, name: str, rate_hz: float, fn, init) -> None:
        self.name, self.rate_hz, self._fn, self._init = name, float(rate_hz), fn, init
        self.compiled_ticks = None  # factory of the compiled stretches (simulate())

    def initial_output(self):
        return self._init()

    def update(self, t, x, commands):
        return self._fn(t, x, commands)


class FlightSoftware(GuidanceTick, AutopilotTick, TickLog):
    """Guidance and control of one mission (see the module docstring).

    Parameters
    ----------
    params : :class:`GncParams`
    env : the environment the air data are computed in (atmosphere, wind, planet)
    """

    def __init__(self, params: GncParams, env) -> None:
        self.p = params
        self.env = env
        self.omega = env.planet.omega_eff
        self.spec: PhaseSpec | None = None
        self.integral = (0.0, 0.0, 0.0)
        self.servo = [(0.0, 0.0)] * 4  # (deflection, rate) per vane at self.t_servo
        self.t_servo = 0.0
        self.delta_cmd = (0.0, 0.0, 0.0, 0.0)
        self.rcs_carry = (0.0, 0.0, 0.0)
        self.rcs_cmd: Vec = (0.0, 0.0, 0.0)
        self.ullage_cmd = 0.0
        self.rcs_used_kg = 0.0  # at t_rcs, plus the flow of the current period
        self.rcs_flow_kg_s = 0.0
        self.t_rcs = 0.0
        self.throttle = 1.0
        self.steer: Steering | None = None
        self._ramp_from: Steering | None = None
        self._t_ramp, self._ref, self._t_ref = -FAR, None, -FAR
        self._est = None
        self._est_m0 = self._est_rcs0 = 0.0
        self._stage_used: dict[int, tuple] = {}  # stage: (propellant used [kg], MotorScale)
        self.steer_prev: Steering | None = None
        self.t_steer = -FAR
        self.peg_sol = None
        self.t_peg_next = -FAR
        self.t_cutoff_s = FAR
        self.last_act = NO_ACTUATION
        self.log: list[tuple] = []  # one row per autopilot tick (see :meth:`history`)
        self.log_mode: list[str] = []  # the phase kind of each row
        self.act_t: list[float] = []  # tick times and held commands (post-run samples)
        self.act_cmds: list[ActuatorCommand] = []
        self.peg_log: list = []  # PegSolution per PEG cycle
        nv = params.navigation
        if nv is not None and nv.mode == "ins":
            from hylaunch.gnc.navigation.loop import NavigationLoop

            self.nav_loop = NavigationLoop(nv, env)  # sensors + INS/EKF for the mission
        else:
            self.nav_loop = None

    # ------------------------------------------------------------------ phase hand-over

    def rcs_used_at(self, t: float) -> float:
        """RCS + ullage propellant used up to t [kg]."""
        return self.rcs_used_kg + self.rcs_flow_kg_s * max(0.0, t - self.t_rcs)

    def start_phase(self, spec: PhaseSpec) -> list:
        """Set the phase and return its components (navigation, guidance, autopilot).

        The actuator states are brought to the phase start (a phase may start inside an
        autopilot period, at an event)."""
        t = spec.t_start_s
        if self.last_act is not NO_ACTUATION:
            d_now = self.last_act.deflections(t)
            d_next = self.last_act.deflections(t + 1e-3)
            self.servo = [(d_now[i], (d_next[i] - d_now[i]) / 1e-3) for i in range(4)]
            self.throttle = self.last_act.throttle_at(t)
        self.rcs_used_kg = self.rcs_used_at(t)
        self.t_rcs = t
        if spec.peg is not None and (self.spec is None or self.spec.peg is None
                                     or self.spec.peg[0] is not spec.peg[0]):  # fmt: skip
            self.peg_sol, self.t_peg_next = None, -FAR  # a new target: cold start
        # a stage's ignition, not a restart (the circularisation burns a second or two,
        # from the ullage burn's attitude, and a held or shaped start would bend its cutoff)
        ignition = (spec.burning and (self.spec is None or not self.spec.burning)
                    and spec.t_motor_start_s <= 0.0)  # fmt: skip
        self._ramp_from = self.steer if ignition and self.p.ignition_ramp_s > 0.0 else None
        self._t_ramp, self._ref = t, None
        self._est = None  # the burn estimator of this phase (created at its first tick)
        self.spec = spec
        if spec.kind != "peg":
            self.t_cutoff_s = FAR
        rate = self.p.coast_autopilot_rate_hz if spec.slow else self.p.autopilot_rate_hz
        self._period = 1.0 / rate
        self._rcs = self._rcs_for(spec.cfg, self._period)
        motor = spec.cfg.motor
        self._f_vac_peak = float(np.max(motor.thrust_vac_N)) if motor is not None else 0.0
        if self.nav_loop is None:
            navs = [TrueStateNavigation(rate_hz=rate)]
        else:
            navs = self.nav_loop.components(spec.slow)
        # in a long coast the navigation publishes at the coast rate: a faster guidance
        # would re-read the same estimate (and cut the integration at every tick)
        g_rate = min(self.p.guidance_rate_hz, rate) if spec.slow else self.p.guidance_rate_hz
        ap = _Component("autopilot", rate, self._autopilot, lambda: {"act": NO_ACTUATION})
        # the autopilot ticks between two guidance ticks in one compiled call
        ap.compiled_ticks = partial(TickLoop.make, self)
        return [*navs, _Component("guidance", g_rate, self._guidance, dict), ap]

    def _rcs_for(self, cfg, period: float) -> act.RcsParams:
        """The RCS with its pitch/yaw arm from the configuration's cg at its initial mass."""
        x_rcs = self.rcs_station(cfg)
        mp = cfg.mass_properties(0.0, cfg.initial_mass_kg)
        arm = max(abs(x_rcs + mp.cg_B[0]), 0.1)
        return replace(self.p.rcs, pitch_arm_m=arm, control_period_s=period)

    def rcs_station(self, cfg) -> float:
        """Station of the RCS module [m aft of the nose]."""
        if self.p.rcs_station_m is not None:
            return self.p.rcs_station_m
        return cfg.stages[-1].fwd_m

    # ------------------------------------------------------------------ guidance

    def _air_data(self, t: float, x: np.ndarray, phase: str):
        # guidance and autopilot ticking at the same t on the same state share one
        # evaluation (the conditions are a function of t, x and the phase only)
        key = (t, phase, x.tobytes())
        if key == getattr(self, "_fc_key", None):
            return self._fc
        fc, _ = conditions(t, x, self.env, phase)
        self._fc_key, self._fc = key, fc
        return fc

    def _nav_state(self, commands, x) -> np.ndarray:
        nav = commands["nav"]
        # mass: the plant's (no mass estimator)
        return np.array((*nav.r_I, *nav.v_I, *nav.q_BI, *nav.omega_B, x.item(13)), dtype=float)


__all__ = ["FlightSoftware", "GncParams", "PhaseSpec", "StageHardware"]
