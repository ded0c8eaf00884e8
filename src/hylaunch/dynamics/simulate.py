"""The simulation loop: integrate the plant from one discrete-component tick to the next,
locate events inside steps, and return an immutable :class:`Trajectory`.

Guidance, control, navigation and the sequencer are discrete-time components with their own
rates (DESIGN.md, "The simulation loop"). At every tick the due components read (t, x,
commands) and return outputs that are merged into the held ``commands`` mapping; between
ticks the right-hand side f(t, x, commands) is a pure function of its arguments.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from hylaunch.dynamics.environment import Environment
from hylaunch.dynamics.eom import Rail, RangeError, make_rhs
from hylaunch.dynamics.events import Event, EventRecord, crossed, locate
from hylaunch.dynamics.fastloop import FINISHED, FULL, LoopState, make_loop
from hylaunch.dynamics.fastpath import make_fastpath
from hylaunch.dynamics.integrators import INTEGRATORS, ErrorScale, Step, new_step_size
from hylaunch.dynamics.model import VehicleModel
from hylaunch.dynamics.state import N_STATE, STATE_NAMES
from hylaunch.dynamics.trajectory import Trajectory, build_trajectory
from hylaunch.earth.frames import dcm_ei, quat_to_dcm
from hylaunch.errors import InputError, SimulationError


@dataclass(frozen=True)
class SimOptions:
    """Run options.

    Parameters
    ----------
    t_end_s : end time [s] (a terminal event may stop earlier)
    t0_s : start time [s]
    integrator : ``"dopri54"`` (adaptive, default) or ``"rk4"`` (fixed step)
    rtol, atol : relative and absolute local error tolerances of the adaptive method
        (one absolute tolerance for every component, in the component's SI unit)
    step_s : fixed step of RK4 [s]
    first_step_s : first step of the adaptive method [s] (None: estimated)
    max_step_s : largest step [s]
    output_step_s : None records every accepted step; otherwise a uniform grid [s] from
        the dense output (event points are always added)
    phase : initial phase name (``"rail"`` is used instead when a rail is given)
    max_steps : largest step budget (steps tried, accepted or rejected); the run's own budget
        is the smaller of this and :func:`step_budget`
    compiled : use the compiled fast path (:mod:`hylaunch.dynamics.fastpath`) when the
        vehicle provides ``compiled()`` arrays and the environment has compiled models
        (``dopri54`` only), and for a flight without discrete components whose events all
        have a compiled form, the compiled loop that takes whole stretches of steps in one
        call (:mod:`hylaunch.dynamics.fastloop`), and for a flight with discrete components
        one of which offers ``compiled_ticks`` (the launcher's flight software,
        :mod:`hylaunch.gnc.fsw_tickloop`), its ticks between the Python ones in one call;
        False forces the general Python path. Same results either way.
    """

    t_end_s: float
    t0_s: float = 0.0
    integrator: str = "dopri54"
    rtol: float = 1e-10
    atol: float = 1e-9
    step_s: float = 0.01
    first_step_s: float | None = None
    max_step_s: float = math.inf
    output_step_s: float | None = None
    phase: str = "flight"
    max_steps: int = 10_000_000
    compiled: bool = True

    def __post_init__(self) -> None:
        if self.integrator not in INTEGRATORS:
            raise InputError(
                f"integrator = {self.integrator!r}: must be one of {', '.join(INTEGRATORS)}"
            )
        if not (math.isfinite(self.t0_s) and math.isfinite(self.t_end_s)):
            raise InputError(
                f"t0_s = {self.t0_s!r} s, t_end_s = {self.t_end_s!r} s: must be finite"
            )
        if not self.t_end_s > self.t0_s:
            raise InputError(f"t_end_s = {self.t_end_s!r} s: must be > t0_s = {self.t0_s} s")
        if not (self.rtol > 0 and self.atol > 0 and self.step_s > 0 and self.max_step_s > 0):
            raise InputError("rtol, atol, step_s and max_step_s must be > 0")
        if self.integrator == "rk4":
            need = (self.t_end_s - self.t0_s) / self.step_s
            if need > self.max_steps:
                raise InputError(
                    f"step_s = {self.step_s!r} s: {need:.3g} fixed steps to reach t_end_s = "
                    f"{self.t_end_s!r} s, more than max_steps = {self.max_steps}"
                )


# Run bounds (see docs/robustness.md). Every step size the integrator's error control asks
# for must stay above H_FLOOR_REL times the time scale max(1 s, |t|, t_end - t0): below it a
# step resolves nothing that double precision can represent over the run. A run may take
# STEPS_GRACE steps plus STEPS_PER_S steps per second of simulated time achieved: a run that
# cannot make progress fails instead of hanging. benchmarks/bench_run_bounds.py measures the
# margins on the shipped flights (at most 13 steps per simulated second; smallest rejected
# step 1.7e-9 of the span, 1700 times the floor).
H_FLOOR_REL = 1e-12
STEPS_GRACE = 20_000
STEPS_PER_S = 1_000.0


class _EventValues:
    """g(t, x) of every event of a run: those with a compiled form (``Event.compiled``) in
    one call of :func:`hylaunch.dynamics._loop_kernels.event_values` (the operations of
    their Python functions, as in the compiled loop), the others by their function. The
    kernel is used only where its values at the run's start equal the functions' bit for
    bit (as :meth:`hylaunch.dynamics.fastloop.CompiledLoop.agrees`), over a round planet,
    on the compiled path (``SimOptions.compiled``)."""

    def __init__(self, events: Sequence[Event], env: Environment, compiled: bool) -> None:
        self._evs, self._env = list(events), env
        self._py = [i for i, e in enumerate(self._evs) if e.compiled is None]
        self._ep = None
        if not compiled or len(self._py) == len(self._evs):
            return
        from hylaunch.dynamics import _loop_kernels as lk
        from hylaunch.dynamics._fast_kernels import E_FLAT
        from hylaunch.dynamics.eom import _cached_environment_arrays
        from hylaunch.dynamics.fastloop import _KINDS

        ea = _cached_environment_arrays(env)
        if ea is None or ea[0][E_FLAT] != 0.0:
            return
        self._kind = np.array([_KINDS[e.compiled[0]] if e.compiled is not None
                               else lk.EV_CONSTANT for e in self._evs], dtype=np.int64)  # fmt: skip
        self._p = np.zeros((len(self._evs), 8))
        for i, e in enumerate(self._evs):
            if e.compiled is not None:
                vals = e.compiled[1:]
                self._p[i, : len(vals)] = vals
        self._out = np.empty(len(self._evs))
        self._kernel, self._ep = lk.event_values, ea[0]

    def check(self, t: float, x: np.ndarray, g_python: list) -> None:
        """Keep the kernel only if it gives the functions' values ``g_python`` at (t, x)."""
        if self._ep is not None:
            g = self(t, x)
            if any(float(a) != float(b) for a, b in zip(g, g_python, strict=True)):
                self._ep = None

    def __call__(self, t: float, x: np.ndarray) -> list:
        evs, env = self._evs, self._env
        if self._ep is None:
            return [ev.function(t, x, env) for ev in evs]
        self._kernel(self._kind, self._p, float(t), x, self._ep, self._out)
        g = self._out.tolist()
        for i in self._py:
            g[i] = evs[i].function(t, x, env)
        return g


def step_budget(options: SimOptions) -> tuple[int, float]:
    """(total budget, steps allowed per simulated second) of a run.

    The total is sized to the span: ``STEPS_GRACE + rate * (t_end_s - t0_s)``, capped by
    ``options.max_steps``; the rate is ``STEPS_PER_S``, or twice the fixed-step rate of RK4 if
    higher.
    """
    rate = STEPS_PER_S
    if options.integrator == "rk4":
        rate = max(rate, 2.0 / options.step_s)
    span = options.t_end_s - options.t0_s
    total = STEPS_GRACE + rate * span
    return int(min(options.max_steps, total)), rate


class Component(Protocol):
    """A discrete-time component (guidance, control, navigation, sequencer)."""

    name: str
    rate_hz: float

    def initial_output(self) -> Mapping[str, Any]: ...

    def update(self, t: float, x: np.ndarray, commands: Mapping[str, Any]) -> Mapping[str, Any]: ...


@dataclass(frozen=True)
class ZeroCommand:
    """Stand-in controller: commands zero control moment at its rate."""

    rate_hz: float = 50.0
    name: str = "zero-command"

    def initial_output(self) -> Mapping[str, Any]:
        """Zero control moment [N m]."""
        return {"control_moment_B": (0.0, 0.0, 0.0)}

    def update(self, t, x, commands) -> Mapping[str, Any]:
        """Zero control moment [N m] at every tick."""
        return {"control_moment_B": (0.0, 0.0, 0.0)}


def _rail_setup(x0: np.ndarray, t0: float, env: Environment, rail: Rail):
    c_bi = quat_to_dcm(x0[6:10])
    c_ei = dcm_ei(t0, env.planet)
    u = c_ei @ c_bi[0, :]
    u0, u1, u2 = (u / np.linalg.norm(u)).tolist()
    r00, r01, r02 = (c_ei @ x0[0:3]).tolist()
    w = env.planet.omega_eff
    length = float(rail.length_m)

    def g(t, x, env_):
        th = w * t
        ct, st = math.cos(th), math.sin(th)
        x0_, x1_ = x.item(0), x.item(1)
        ex = ct * x0_ + st * x1_ - r00
        ey = -st * x0_ + ct * x1_ - r01
        ez = x.item(2) - r02
        return ex * u0 + ey * u1 + ez * u2 - length

    compiled = ("rail", w, u0, u1, u2, r00, r01, r02, length)
    return (u0, u1, u2), Event("rail_exit", g, direction=1, next_phase="flight", compiled=compiled)


def simulate(
    vehicle: VehicleModel,
    x0: np.ndarray,
    environment: Environment,
    options: SimOptions,
    events: Sequence[Event] = (),
    components: Sequence[Component] = (),
    rail: Rail | None = None,
) -> Trajectory:
    """Fly ``vehicle`` from state ``x0`` in ``environment`` and return the Trajectory.

    Raises :class:`~hylaunch.errors.SimulationError` (with ``partial=`` the trajectory up to
    the last accepted step, and the time and state quantity) on a non-finite state or
    derivative at the step where it appears, a step size below the floor, a state outside a
    model's range, an exhausted step budget or a run that stops making progress
    (:func:`step_budget`). The vehicle object is not modified.
    """
    env = environment
    opt = options
    x = np.array(x0, dtype=float)
    if x.shape != (N_STATE,):
        raise InputError(f"x0 has shape {x.shape}: expected ({N_STATE},)")
    if not np.all(np.isfinite(x)):
        bad = int(np.flatnonzero(~np.isfinite(x))[0])
        raise SimulationError(
            "non-finite initial state", time=opt.t0_s, phase=opt.phase, quantity=STATE_NAMES[bad]
        )
    n_budget, steps_per_s = step_budget(opt)
    span = opt.t_end_s - opt.t0_s
    method = INTEGRATORS[opt.integrator]
    t = float(opt.t0_s)
    evs = list(events)
    rail_dir = None
    phase0 = opt.phase
    if rail is not None:
        rail_dir, rail_ev = _rail_setup(x, t, env, rail)
        evs.append(rail_ev)
        phase0 = "rail"
    holder: dict[str, Any] = {"phase": phase0}
    for c in components:
        holder.update(c.initial_output())
        holder.update(c.update(t, x, holder))
    state = {"cmd": dict(holder)}
    rhs = make_rhs(vehicle, env, rail_dir)
    fast = None
    if opt.compiled and method.name == "dopri54":
        fast = make_fastpath(vehicle, env, rail_dir)

    def fun_py(tt: float, y: np.ndarray) -> np.ndarray:
        return rhs(tt, y, state["cmd"])

    def fun(tt: float, y: np.ndarray) -> np.ndarray:
        if fast is not None:
            f = fast.rhs(tt, y, state["cmd"])
            if f is not None:
                return f
        return rhs(tt, y, state["cmd"])

    ts: list[float] = [t]
    xs: list[np.ndarray] = [x.copy()]  # states (14,), or (k, 14) blocks of k >= 2 samples
    cmds: list[Mapping[str, Any]] = [state["cmd"]]
    records: list[EventRecord] = []

    def partial() -> Trajectory | None:
        try:
            return build_trajectory(vehicle, env, ts, xs, cmds, records, fast=fast)
        except Exception:  # the partial result is best effort
            return None

    def fail(msg: str, quantity: str, at: float) -> SimulationError:
        return SimulationError(
            msg, time=at, phase=state["cmd"].get("phase"), quantity=quantity, partial=partial()
        )

    rates = [(c, 1.0 / c.rate_hz) for c in components]
    next_tick = [t + dt for _, dt in rates]
    atol, rtol = opt.atol, opt.rtol

    scale = ErrorScale(atol, rtol)
    # the compiled loop (hylaunch.dynamics.fastloop) when the whole flight can use it
    loop = make_loop(fast, evs, opt, components, n_budget, steps_per_s, STEPS_GRACE, H_FLOOR_REL)

    try:
        f0 = fun(t, x)
        _check_finite(f0, "non-finite derivative", t, fail)
        g_prev = [ev.function(t, x, env) for ev in evs]
        g_of = _EventValues(evs, env, opt.compiled)
        g_of.check(t, x, g_prev)
        if loop is not None and not loop.agrees(t, x, g_prev):
            loop = None  # an event's compiled form is not its function
        # a component that flies the stretches between its Python ticks compiled
        ticks = _compiled_ticks(components, fast, evs, g_of, env, opt, rail_dir, n_budget,
                                steps_per_s) if loop is None and opt.compiled else None  # fmt: skip
        # arming (Event.armed_after_phase / arm_time_s): crossings count only once armed
        phase_ok = [ev.armed_after_phase != phase0 for ev in evs]
        time_ok = [ev.arm_time_s is None or ev.arm_time_s <= t for ev in evs]
        arm_times = sorted({ev.arm_time_s for ev, ok in zip(evs, time_ok, strict=True) if not ok})
        armed = [p and q for p, q in zip(phase_ok, time_ok, strict=True)]
        if method.adaptive:
            h = opt.first_step_s or _first_step(fun, t, x, f0, scale(x, x))
        else:
            h = opt.step_s
        h = min(h, opt.max_step_s)
        out_dt = opt.output_step_s
        next_out = t + out_dt if out_dt else math.inf
        n_steps = 0
        err_prev = 1.0
        rejected = False
        done = False
        while not done and t < opt.t_end_s:
            step = None
            if loop is not None:
                ls = LoopState(t, x, f0, h, err_prev, rejected, n_steps, next_out, ts[-1],
                               g_prev, armed, time_ok, phase_ok, arm_times)  # fmt: skip
                code, t_out, x_out, step = loop.advance(ls, state["cmd"])
                t, x, f0, h, err_prev = ls.t, ls.x, ls.f0, ls.h, ls.err_prev
                rejected, n_steps, next_out = ls.rejected, ls.n_steps, ls.next_out
                g_prev, armed, time_ok = ls.g_prev, ls.armed, ls.time_ok
                if len(t_out):
                    ts.extend(t_out.tolist())
                    xs.append(x_out if len(t_out) > 1 else x_out[0])  # a block of samples
                    cmds.extend([state["cmd"]] * len(t_out))
                if code == FINISHED or code == FULL:
                    continue
                if step is not None:  # an event changed sign in it: handled below
                    h_try = step.h
            elif ticks is not None:
                ls = LoopState(t, x, f0, h, err_prev, rejected, n_steps, next_out, ts[-1],
                               g_prev, armed, time_ok, phase_ok, arm_times)  # fmt: skip
                tail = ticks.advance(ls, next_tick, state, ts, xs, cmds)
                if tail is not None:
                    t, x, f0, h, err_prev = ls.t, ls.x, ls.f0, ls.h, ls.err_prev
                    rejected, n_steps, g_prev = ls.rejected, ls.n_steps, ls.g_prev
                if tail:  # its last step ends at a guidance tick: the ticks, as below
                    h_try, err_t = tail
                    tol_t = 1e-12 * max(1.0, abs(t))
                    for k, (c, dt) in enumerate(rates):
                        if t >= next_tick[k] - tol_t:
                            state["cmd"] = {**state["cmd"], **c.update(t, x, state["cmd"])}
                            next_tick[k] += dt
                    cmds[-1] = state["cmd"]
                    f0 = fun(t, x)
                    _check_finite(f0, "non-finite derivative after a component update", t, fail)
                    h_new = new_step_size(h_try, err_t, err_prev, rejected)
                    err_prev = max(err_t, 1e-4)
                    rejected = False
                    h = max(h_new, h) if h_try < h else h_new
                    continue
            if step is None:  # the Python loop's step (also after the compiled loop's PYTHON)
                while arm_times and arm_times[0] <= t + 1e-12 * max(1.0, abs(t)):
                    arm_times.pop(0)
                t_stop = min([opt.t_end_s, *next_tick, *arm_times[:1]])
                h_try = min(h, opt.max_step_s, t_stop - t)
                if t_stop - t - h_try < 1e-10 * max(1.0, abs(t)):
                    h_try = t_stop - t
                try:
                    step = None
                    if fast is not None:
                        step = fast.step(t, x, f0, h_try, atol, rtol, state["cmd"])
                    if step is None:  # general path, or an irregular stage: redo it in Python
                        step = method.step(fun_py, t, x, f0, h_try, scale)
                except RangeError as exc:
                    # a trial stage outside a model's range: retry shorter, fail only when the
                    # accepted trajectory itself gets there
                    if h_try <= 1e-9 * max(1.0, abs(t)):
                        raise fail(str(exc), exc.quantity, t + h_try) from None
                    h = 0.25 * h_try
                    continue
                n_steps += 1
                if n_steps > n_budget:
                    raise fail(f"step budget of {n_budget} steps exhausted", "n_steps", t)
                if n_steps > STEPS_GRACE + steps_per_s * (t - opt.t0_s):
                    raise fail(
                        f"no progress: {n_steps} steps for {t - opt.t0_s:.6g} s of flight (at most "
                        f"{STEPS_GRACE} + {steps_per_s:g} per simulated second)",
                        "n_steps",
                        t,
                    )
                # the DOPRI error norm is NaN for a non-finite end state; RK4 checks the state
                if not math.isfinite(step.error) or (
                    not method.adaptive and not math.isfinite(float(step.y1.sum()))
                ):
                    bad = np.flatnonzero(~np.isfinite(step.y1))
                    name = STATE_NAMES[int(bad[0])] if bad.size else "local error estimate"
                    raise fail("non-finite state", name, t + h_try)
                if method.adaptive and step.error > 1.0:
                    h = new_step_size(h_try, step.error, err_prev)
                    rejected = True
                    if h < H_FLOOR_REL * max(1.0, abs(t), span):
                        raise fail(f"step size collapsed to {h:.3g} s", "step_s", t)
                    continue
            # accepted step: events
            t1 = step.t1
            g_new = g_of(t1, step.y1)
            hits = []
            for i, ev in enumerate(evs):
                g0, g1 = g_prev[i], g_new[i]
                # crossed() is False for g0 == 0 or g0 g1 > 0: tested here without the call
                if armed[i] and g0 != 0.0 and not g0 * g1 > 0.0 and crossed(ev, g0, g1):
                    te = locate(
                        lambda tau, ev=ev, st=step: ev.function(tau, st.interpolate(tau), env),
                        t,
                        t1,
                        g_new[i],
                    )
                    hits.append((te, i))
            hits.sort()
            cut = next(((te, i) for te, i in hits if evs[i].terminal or evs[i].next_phase), None)
            t_end_step = cut[0] if cut else t1
            y_end = step.interpolate(t_end_step) if cut else step.y1
            if out_dt:
                force_end = cut is not None or t_end_step >= opt.t_end_s
                _record_outputs(
                    step, t_end_step, y_end, out_dt, next_out, force_end, ts, xs, cmds, state
                )
            else:  # every step end (_record_outputs without a grid)
                ts.append(t_end_step)
                xs.append(np.array(y_end))
                cmds.append(state["cmd"])
            if out_dt:
                while next_out <= t_end_step + 1e-9 * max(1.0, abs(t_end_step)):
                    next_out += out_dt
            for te, i in hits:
                if te <= t_end_step:
                    records.append(EventRecord(evs[i].name, te, step.interpolate(te)))
            x = np.array(y_end, dtype=float)
            q0, q1, q2, q3 = x[6:10].tolist()
            qn = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
            x[6:10] = (q0 / qn, q1 / qn, q2 / qn, q3 / qn)
            t = t_end_step
            if cut is not None:
                ev = evs[cut[1]]
                if ev.terminal:
                    done = True
                    break
                for i, e in enumerate(evs):
                    if e.armed_after_phase != ev.next_phase:
                        phase_ok[i] = True  # the flight has left that phase
                state["cmd"] = {**state["cmd"], "phase": ev.next_phase}
                cmds[-1] = state["cmd"]
                f0 = fun(t, x)
                _check_finite(f0, "non-finite derivative", t, fail)
                g_prev = [e.function(t, x, env) for e in evs]
                g_prev[cut[1]] = 0.0
            else:
                f0 = step.f1 if step.f1 is not None else fun(t, x)
                g_prev = g_new
            tol_t = 1e-12 * max(1.0, abs(t))
            if not all(armed):
                for i, ev in enumerate(evs):
                    if not armed[i]:
                        if not time_ok[i] and t >= ev.arm_time_s - tol_t:
                            time_ok[i] = True
                        # armed from here on: the current g_prev starts the sign test
                        armed[i] = phase_ok[i] and time_ok[i]
            ticked = False
            for k, (c, dt) in enumerate(rates):
                if t >= next_tick[k] - tol_t:
                    state["cmd"] = {**state["cmd"], **c.update(t, x, state["cmd"])}
                    next_tick[k] += dt
                    ticked = True
            if ticked:
                cmds[-1] = state["cmd"]
                f0 = fun(t, x)
                _check_finite(f0, "non-finite derivative after a component update", t, fail)
            if method.adaptive:
                h_new = new_step_size(h_try, step.error, err_prev, rejected)
                err_prev = max(step.error, 1e-4)
                rejected = False
                # a step cut short by a tick or an event says nothing against the longer one
                h = max(h_new, h) if h_try < h else h_new
            else:
                h = opt.step_s  # back to the fixed step after a shortened retry
    except RangeError as exc:
        raise fail(str(exc), exc.quantity, t) from None
    return build_trajectory(vehicle, env, ts, xs, cmds, records, fast=fast)


def _compiled_ticks(components, fast, evs, g_of, env, opt, rail_dir, n_budget, steps_per_s):
    """The object that flies whole stretches between the components' Python ticks in one
    compiled call (a component's ``compiled_ticks`` factory; the flight software's
    :class:`hylaunch.gnc.fsw_tickloop.TickLoop`), or None. Same flight either way."""
    if fast is None:
        return None
    for c in components:
        make = getattr(c, "compiled_ticks", None)
        if make is not None:
            return make(components, fast, evs, g_of, env, opt, rail_dir, n_budget,
                        steps_per_s, STEPS_GRACE, H_FLOOR_REL)  # fmt: skip
    return None


def _check_finite(f: np.ndarray, msg: str, t: float, fail) -> None:
    """Raise ``fail(msg, state name, t)`` if the derivative ``f`` has a non-finite component."""
    if not math.isfinite(sum(f.tolist())) and not np.all(np.isfinite(f)):
        bad = np.flatnonzero(~np.isfinite(f))
        name = STATE_NAMES[int(bad[0])] if bad.size else "derivative"
        raise fail(msg, name, t)


def _record_outputs(step: Step, t_end, y_end, out_dt, next_out, force_end, ts, xs, cmds, state):
    """Append output samples of one accepted step: every step end (``out_dt`` None) or the
    grid points inside it, plus the end point when ``force_end`` (event or final time)."""
    if out_dt:
        tk = next_out
        tol = 1e-9 * max(1.0, abs(t_end))
        while tk <= t_end + tol:
            ts.append(min(tk, t_end))
            xs.append(step.interpolate(min(tk, t_end)))
            cmds.append(state["cmd"])
            tk += out_dt
        if not force_end or abs(ts[-1] - t_end) <= tol:
            return
    ts.append(t_end)
    xs.append(np.array(y_end))
    cmds.append(state["cmd"])


def _first_step(fun, t, y, f0, sc) -> float:
    """Initial step of the adaptive method (Hairer, Norsett & Wanner, II.4)."""
    d0 = float(np.sqrt(np.mean((y / sc) ** 2)))
    d1 = float(np.sqrt(np.mean((f0 / sc) ** 2)))
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    try:
        f1 = fun(t + h0, y + h0 * f0)
    except RangeError:  # the trial point left a model's range: start small instead
        return 1e-3 * h0
    d2 = float(np.sqrt(np.mean(((f1 - f0) / sc) ** 2))) / h0
    if max(d1, d2) <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
    return min(100 * h0, h1)
