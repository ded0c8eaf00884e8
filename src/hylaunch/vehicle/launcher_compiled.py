"""Compiled fast path of the launcher plant: one flight phase of a stack configuration as
arrays for :mod:`hylaunch.vehicle._launcher_kernels`.

A :class:`~hylaunch.vehicle.launcher.LauncherModel` without a Python guidance law (the
flight software flies it through the held actuator commands, or it coasts free) describes
itself by :func:`launcher_arrays`: the configuration's fixed-part sums, the active motor's
thrust record and mass tables, the Mach rows of its :class:`~hylaunch.aero.launcher.
LauncherAero`, the jet-vane constants of the stage and the phase's clocks. The flight
loop (:func:`hylaunch.dynamics.simulate.simulate`) then takes each Dormand-Prince step in
one compiled call (:class:`LauncherFastPath`); the flight software's
held output (``commands["act"]``, ``commands["mass_flow_kg_s"]``) enters the kernels as a
command vector rebuilt once per tick.

Same equations and order of operations as the Python path, so the same flight to
round-off (tests/test_launcher_fastpath.py). An irregular evaluation (status 1: below the
atmosphere, non-finite loads, mass or inertia not positive) makes the loop redo that step
in Python, so errors and partial trajectories are those of the general path. Not
compiled (general path): a model flown by a Python guidance law and the ideal attitude
loop, aerodynamics other than :class:`~hylaunch.aero.launcher.LauncherAero` (e.g. a
table wrapped in :class:`~hylaunch.aero.launcher.CoefficientLauncherAero`), an actuator
command of another type.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np

from hylaunch.dynamics.integrators import Step
from hylaunch.dynamics.model import AERO_MIN_SPEED_M_S
from hylaunch.vehicle import _launcher_kernels as lk
from hylaunch.vehicle.actuator_command import ActuatorCommand

N_STATE = 14
_CDC = None  # cross-flow drag table (2, n), built on first use
_AERO_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_MOTOR_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class LauncherArrays(NamedTuple):
    """One launcher phase as arrays (SI; layouts ``P_*`` of
    :mod:`hylaunch.vehicle._launcher_kernels`).

    Fields
    ------
    params : (N_LP,) scalars of the configuration, motor clock, aerodynamics and vanes
    motor : (4, n) time [s], vacuum thrust [N], choked fraction [-], mass flow [kg/s]
    mass : (4, k) motor mass [kg] (ascending), cg from its forward interface [m], Ixx,
        Iyy [kg m^2]
    grid : (g,) Mach grid of the aerodynamic rows
    rows : (g, 7) LauncherAero rows (wave + fin drag, base coefficient, fin CN_alpha sums
        s0, s1 [m], s2 [m^2], Clp, Cl0)
    vd : (121, 11) van Driest II compressibility ratios
    fins : (f, 2) fin mean aerodynamic chord [m] and skin-friction area factor [-]
    cdc : (2, 11) cross-flow Mach and cylinder cross-flow drag coefficient
    hardware : the actuators are flown from ``commands["act"]``
    """

    params: np.ndarray
    motor: np.ndarray
    mass: np.ndarray
    grid: np.ndarray
    rows: np.ndarray
    vd: np.ndarray
    fins: np.ndarray
    cdc: np.ndarray
    hardware: bool

    def fastpath(self, env_arrays, rail_dir_E=None) -> LauncherFastPath:
        """The compiled flight loop's path for this phase in an environment
        (:func:`hylaunch.dynamics.fastpath.make_fastpath` calls it)."""
        return LauncherFastPath(env_arrays, self, rail_dir_E)


def _cdc() -> np.ndarray:
    global _CDC
    if _CDC is None:
        from hylaunch.aero.launcher import _CDC as CDC
        from hylaunch.aero.launcher import _CDC_M as CDC_M

        _CDC = np.ascontiguousarray(np.array([CDC_M, CDC], dtype=float))
    return _CDC


def _aero_tables(aero):
    """(scalars, grid, rows, vd, fins) of a LauncherAero (cached per model object)."""
    hit = _AERO_CACHE.get(aero)
    if hit is not None:
        return hit
    ref = aero.reference
    scal = (
        aero.body_cna, aero.body_cna_s, aero.body_cna_s2, aero._k_body, aero._k_visc,
        aero.planform_station_m, aero._base_on, aero._base_off, aero.length_m,
        ref.area_m2, ref.length_m,
    )  # fmt: skip
    grid = np.ascontiguousarray(np.array(aero._grid, dtype=float))
    rows = np.ascontiguousarray(np.array(aero._rows, dtype=float).reshape(len(aero._grid), 7))
    vd = np.ascontiguousarray(np.array(aero._vd, dtype=float))
    fins = np.zeros((len(aero._k_fin), 2))
    for i, (mac, kf, _tc) in enumerate(aero._k_fin):
        fins[i] = (mac, kf)
    out = (tuple(float(v) for v in scal), grid, rows, vd, fins)
    _AERO_CACHE[aero] = out
    return out


def _motor_tables(motor):
    """(record (4, n), mass tables (4, k)) of a MotorTable (cached per table object)."""
    hit = _MOTOR_CACHE.get(motor)
    if hit is not None:
        return hit
    rec = np.ascontiguousarray(
        np.array([motor.time_s, motor.thrust_vac_N, motor.choked, motor.mdot_kg_s], dtype=float)
    )
    mas = np.ascontiguousarray(
        np.array([motor.mass_kg, motor.x_cg_m, motor.ixx_kg_m2, motor.iyy_kg_m2], dtype=float)
    )
    _MOTOR_CACHE[motor] = (rec, mas)
    return rec, mas


_NO_MOTOR = (np.zeros((4, 2)), np.zeros((4, 1)))
_NO_AERO = (
    (0.0,) * 11,
    np.array([0.0, 1.0]),
    np.zeros((2, 7)),
    np.zeros((121, 11)),
    np.zeros((0, 2)),
)


def launcher_arrays(model) -> LauncherArrays | None:
    """:class:`LauncherArrays` of a LauncherModel, or None when its phase has no compiled
    form (a Python guidance law, or aerodynamics that are not a LauncherAero)."""
    from hylaunch.aero.launcher import LauncherAero

    if model.law is not None:
        return None
    cfg = model.config
    aero_on = bool(model.aero)
    if aero_on:
        if type(cfg.aero) is not LauncherAero:
            return None
        scal, grid, rows, vd, fins = _aero_tables(cfg.aero)
    else:
        scal, grid, rows, vd, fins = _NO_AERO
    motor = cfg.motor
    rec, mas = _motor_tables(motor) if motor is not None else _NO_MOTOR
    p = np.zeros(lk.N_LP)
    p[lk.P_FIXED] = cfg.fixed_mass_kg
    p[lk.P_S0], p[lk.P_J0], p[lk.P_X0], p[lk.P_FWD] = cfg._S0, cfg._J0, cfg._X0, cfg._f
    p[lk.P_BASE] = cfg.base_station_m
    p[lk.P_BURN] = 1.0 if model.burning else 0.0
    p[lk.P_TSTART], p[lk.P_TMSTART] = model.t_start_s, model.t_motor_start_s
    p[lk.P_RCS] = model.rcs_used_kg
    p[lk.P_MOTOR] = 0.0 if motor is None else 1.0
    p[lk.P_AE] = 0.0 if motor is None else motor.exit_area_m2
    p[lk.P_AERO] = 1.0 if aero_on else 0.0
    p[lk.P_HW] = 0.0 if model.hardware is None else 1.0
    jet = model._jet
    if jet is not None:
        p[lk.P_JET] = 1.0
        p[lk.P_QPF], p[lk.P_SCLA], p[lk.P_SCD0], p[lk.P_RV], p[lk.P_HINGE] = jet
    p[lk.P_CNA : lk.P_D + 1] = scal
    p[lk.P_VMIN] = AERO_MIN_SPEED_M_S
    return LauncherArrays(p, rec, mas, grid, rows, vd, fins, _cdc(), model.hardware is not None)


class LauncherFastPath:
    """Compiled right-hand side, DOPRI step and derived columns of one launcher phase."""

    def __init__(self, env_arrays, arrays: LauncherArrays, rail_dir_E=None) -> None:
        a = arrays
        self._args = (*env_arrays, a.params, a.motor, a.mass, a.grid, a.rows, a.vd, a.fins,
                      a.cdc)  # fmt: skip
        self._hardware = a.hardware
        self._rail = (0.0, 0.0, 0.0) if rail_dir_E is None else tuple(rail_dir_E)
        self._has_rail = rail_dir_E is not None
        self._cmd_key = None
        self._cmd_sig = None
        self._cmd = None

    def commands(self, commands: Mapping[str, Any]):
        """(command vector, vane sample times, deflections) for a commands mapping (cached
        per mapping object), or None when the held command has no compiled form."""
        if commands is self._cmd_key:
            return self._cmd
        # a new mapping with the same plant inputs (a guidance tick): the same arrays
        get = commands.get
        phase = get("phase", "flight") if self._has_rail else None
        sig = (get("act"), get("mass_flow_kg_s", 0.0), get("control_force_B"),
               get("control_moment_B"), phase)  # fmt: skip
        last = self._cmd_sig
        if (last is not None and sig[0] is last[0] and sig[1] == last[1] and sig[2] is last[2]
                and sig[3] is last[3] and sig[4] == last[4]):  # fmt: skip
            self._cmd_key = commands
            return self._cmd
        self._cmd_key, self._cmd_sig, self._cmd = (
            commands,
            sig,
            _command_arrays(commands, self._hardware, self._rail if self._has_rail else None),
        )
        return self._cmd

    def rhs(self, t: float, x: np.ndarray, commands: Mapping[str, Any]) -> np.ndarray | None:
        """x' at (t, x), or None when the Python path must evaluate it."""
        cmd = self.commands(commands)
        if cmd is None:
            return None
        out = np.empty(N_STATE)
        st = lk.rhs_kernel(float(t), x, out, *self._args, *cmd)
        return out if st == 0 else None

    def step(self, t, y, f0, h, atol, rtol, commands) -> Step | None:
        """One Dormand-Prince 5(4) step as :func:`~hylaunch.dynamics.integrators.dopri_step`,
        or None when the Python path must take it."""
        cmd = self.commands(commands)
        if cmd is None:
            return None
        k = np.empty((7, N_STATE))
        y1 = np.empty(N_STATE)
        err, st = lk.dopri_kernel(float(t), y, f0, float(h), atol, rtol, k, y1, *self._args, *cmd)
        if st != 0:
            return None
        return Step(t, h, y, y1, f0, k[6], err, k)

    def derive(self, t_s: np.ndarray, x: np.ndarray, commands=None):
        """Derived trajectory columns (n, 30) and the indices of rows left to Python
        (all of them without ``commands``, the per-sample commands mappings), in one
        compiled call."""
        n = len(t_s)
        if commands is None:
            return np.full((n, 30), np.nan), np.arange(n)
        cvs, taus, dls, offs, skip = [], [], [], [0], []
        rail = self._rail if self._has_rail else None
        last, arr = None, None
        for k, c in enumerate(commands):
            if c is not last:
                last, arr = c, _command_arrays(c, self._hardware, rail)
            if arr is None:
                skip.append(k)
                arr_k = (np.zeros(lk.N_CV), *_NO_VANES)
            else:
                arr_k = arr
            cvs.append(arr_k[0])
            taus.append(arr_k[1])
            dls.append(arr_k[2])
            offs.append(offs[-1] + arr_k[1].shape[0])
        cols = np.zeros((n, 30))
        lk.derive_kernel(
            np.ascontiguousarray(t_s, dtype=float),
            np.array(x, dtype=float, order="C"),
            cols,
            *self._args,
            np.array(cvs).reshape(n, lk.N_CV),
            np.concatenate(taus) if n else np.zeros(0),
            np.concatenate(dls).reshape(-1, 4) if n else np.zeros((0, 4)),
            np.array(offs, dtype=np.int64),
        )
        cols[skip] = np.nan
        return cols, np.flatnonzero(np.isnan(cols[:, 0]))


_NO_VANES = (np.zeros(1), np.zeros((1, 4)))


def _command_arrays(commands: Mapping[str, Any], hardware: bool, rail):
    """(command vector (N_CV,), vane sample times (n,), deflections (n, 4)) of a commands
    mapping (layout ``C_*`` of :mod:`hylaunch.vehicle._launcher_kernels`), or None when
    its actuator command is not an ActuatorCommand."""
    c = [0.0] * lk.N_CV
    get = commands.get
    if rail is not None and get("phase", "flight") == "rail":
        c[lk.C_RAIL] = 1.0
        c[lk.C_U], c[lk.C_U + 1], c[lk.C_U + 2] = rail
    cf = get("control_force_B")
    if cf is not None:
        c[lk.C_CF], c[lk.C_CF + 1], c[lk.C_CF + 2] = (float(v) for v in cf)
    cm = get("control_moment_B")
    if cm is not None:
        c[lk.C_CM], c[lk.C_CM + 1], c[lk.C_CM + 2] = (float(v) for v in cm)
    c[lk.C_MFLOW] = float(get("mass_flow_kg_s", 0.0))
    act = get("act") if hardware else None
    if act is None:
        return np.array(c), *_NO_VANES
    if type(act) is not ActuatorCommand:
        return None
    c[lk.C_ACT] = 1.0
    c[lk.C_T0], c[lk.C_TSW] = act.t0_s, act.t_switch_s
    c[lk.C_RP], c[lk.C_RP + 1], c[lk.C_RP + 2] = act.rcs_prev_N_m
    c[lk.C_RN], c[lk.C_RN + 1], c[lk.C_RN + 2] = act.rcs_new_N_m
    c[lk.C_UP], c[lk.C_UN] = act.ullage_prev_N, act.ullage_new_N
    c[lk.C_TH0], c[lk.C_TH1] = act.throttle
    c[lk.C_PER] = act.period_s
    global _LAST_ACT
    hit = _LAST_ACT
    if hit[0] is act:  # the same held command under a new mapping (a guidance tick)
        tau, dl = hit[1], hit[2]
    else:
        tau = np.array(act.tau_s, dtype=float)
        dl = np.array(act.delta_rad, dtype=float)
        if dl.shape != (tau.shape[0], 4):
            return None
        _LAST_ACT = (act, tau, dl)
    return np.array(c, dtype=float), tau, dl


#: the vane arrays of the last held command converted (it outlives several mappings)
_LAST_ACT: tuple = (None, None, None)
