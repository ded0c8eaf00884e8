"""Inertial measurement unit (3-axis accelerometer and gyro) as a discrete component.

Output: **increments**, not rates. Each :class:`ImuSample` carries, for the sample interval
[t - dt, t], the attitude increment ``dtheta_B`` [rad] (the rotation vector of the body
attitude change, i.e. coning-compensated) and the velocity increment ``dv_B`` [m/s] of the
specific force integrated over the interval and resolved in the body axes at the start of
the interval (sculling- and rotation-compensated). This is what strapdown IMUs with
internal high-rate processing deliver at their output rate (e.g. the ``delta_angle``,
"coning output", and ``delta_vel``, "sculling output", fields of the SBG Ellipse's ROS
driver message); the two-sample algorithms that produce it from raw high-rate increments
are in :func:`hylaunch.gnc.navigation.truth.compensate`.

Error model, per triad (accelerometer: a, gyro: g), applied in this order to the true
increment u over dt (Titterton & Weston, *Strapdown Inertial Navigation Technology*, 2nd
ed., chs. 4 and 8; IEEE Std 952-1997 for the random-walk and bias-instability terms):

1. saturation: the rate u / dt clipped to the measurement range, axis by axis;
2. y = M (I + diag(s)) u + k_nl u |u| / (range dt): scale factor s, its non-linearity
   k_nl (fraction of full scale), misalignment and non-orthogonality in M = I + [mu x] + N
   (mu the small rotation of the triad, N symmetric with zero diagonal);
3. gyro only: g-sensitivity, + G dv (G [rad/s per m/s^2]);
4. bias: (b_turn_on + b_in_run(t)) dt, b_in_run a first-order Gauss-Markov process with
   correlation time tau and steady-state sigma, discretised exactly:
   b_k = e^(-dt/tau) b_(k-1) + sigma sqrt(1 - e^(-2 dt/tau)) w_k;
5. white noise of the increment: N sqrt(dt) w_k, N the angle (velocity) random walk;
6. quantisation to the LSB with the remainder carried to the next sample (the count of a
   pulse-integrating IMU: the quantisation error does not accumulate).

Every random quantity comes from one ``numpy.random.Generator`` seeded at construction, so
a run is reproducible from its seed. The component is fed the plant state by
``simulate()`` at its own rate; the true increments come from consecutive states
(:func:`ideal_increments`) and the output is released ``latency_s`` after its time of
validity.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from hylaunch.errors import InputError
from hylaunch.gnc.navigation._kernels import increments_zonal, triad_measure
from hylaunch.gnc.navigation._rot import dcm, skew

_ZERO3 = np.zeros(3)
_ZERO6 = np.zeros(6)


@dataclass(frozen=True)
class TriadSpec:
    """Error parameters of one sensor triad (1-sigma values, SI).

    Parameters
    ----------
    bias_turn_on : turn-on to turn-on bias [rad/s or m/s^2]
    bias_instability : steady-state sigma of the in-run Gauss-Markov bias [rad/s or m/s^2]
    bias_tau_s : correlation time of the in-run bias [s]
    random_walk : angle random walk [rad/sqrt(s)] or velocity random walk [m/s/sqrt(s)]
    scale_factor : scale-factor error [-]
    scale_nonlinearity : scale-factor non-linearity, fraction of full scale [-]
    misalignment_rad : misalignment of the triad (small rotation about each axis) [rad]
    nonorthogonality_rad : non-orthogonality of the axes [rad]
    quantum : increment LSB [rad or m/s] (0: no quantisation)
    range : measurement range [rad/s or m/s^2] (inf: none)
    """

    bias_turn_on: float = 0.0
    bias_instability: float = 0.0
    bias_tau_s: float = 3600.0
    random_walk: float = 0.0
    scale_factor: float = 0.0
    scale_nonlinearity: float = 0.0
    misalignment_rad: float = 0.0
    nonorthogonality_rad: float = 0.0
    quantum: float = 0.0
    range: float = math.inf

    def __post_init__(self) -> None:
        for k in (
            "bias_turn_on",
            "bias_instability",
            "random_walk",
            "scale_factor",
            "scale_nonlinearity",
            "misalignment_rad",
            "nonorthogonality_rad",
            "quantum",
        ):
            v = getattr(self, k)
            if not (v >= 0.0 and math.isfinite(v)):
                raise InputError(f"imu {k} = {v!r}: must be finite and >= 0")
        if not self.bias_tau_s > 0.0:
            raise InputError(f"imu bias_tau_s = {self.bias_tau_s!r} s: must be > 0")
        if not self.range > 0.0:
            raise InputError(f"imu range = {self.range!r}: must be > 0")


@dataclass(frozen=True)
class ImuSpec:
    """An IMU: its two triads, gyro g-sensitivity, output rate and latency.

    Parameters
    ----------
    name : label
    gyro, accel : triad error parameters (:class:`TriadSpec`)
    g_sensitivity : 1-sigma of each element of the gyro g-sensitivity matrix
        [rad/s per m/s^2]
    rate_hz : output rate [Hz]
    latency_s : delay from the time of validity to the output [s]
    source : where the numbers come from
    """

    name: str
    gyro: TriadSpec
    accel: TriadSpec
    g_sensitivity: float = 0.0
    rate_hz: float = 100.0
    latency_s: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        if not self.rate_hz > 0.0:
            raise InputError(f"imu rate_hz = {self.rate_hz!r} Hz: must be > 0")
        if not self.latency_s >= 0.0:
            raise InputError(f"imu latency_s = {self.latency_s!r} s: must be >= 0")
        if not self.g_sensitivity >= 0.0:
            raise InputError(f"imu g_sensitivity = {self.g_sensitivity!r}: must be >= 0")


@dataclass(frozen=True)
class ImuSample:
    """One IMU output: increments over (t_s - dt_s, t_s].

    Parameters
    ----------
    t_s : time of validity (end of the interval) [s]
    dt_s : interval [s]
    dtheta_B : attitude increment, rotation vector in the start-of-interval body axes [rad]
    dv_B : specific-force velocity increment in the start-of-interval body axes [m/s]
    """

    t_s: float
    dt_s: float
    dtheta_B: np.ndarray
    dv_B: np.ndarray


def ideal_increments(t0, x0, t1, x1, gravity) -> tuple[np.ndarray, np.ndarray]:
    """Error-free increments (dtheta_B [rad], dv_B [m/s]) between two plant states.

    dtheta is the rotation vector of q_B1B0 = q_B0I^-1 q_B1I (exact). dv is
    C_B0I (v1 - v0 - int g dt), the gravitation integrated by the trapezoidal rule (error
    O(dt^3) per sample, the same rule the strapdown integrator uses). State layout of
    :mod:`hylaunch.dynamics.state` (r_I, v_I, q_BI, ...).
    """
    dt = t1 - t0
    a0, a1, a2, a3 = x0[6:10].tolist()
    b0, b1, b2, b3 = x1[6:10].tolist()
    # q_B1B0 = conj(q_B0I) * q_B1I
    w = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3
    x = a0 * b1 - a1 * b0 - a2 * b3 + a3 * b2
    y = a0 * b2 + a1 * b3 - a2 * b0 - a3 * b1
    z = a0 * b3 - a1 * b2 + a2 * b1 - a3 * b0
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    sn = math.sqrt(x * x + y * y + z * z)
    k = 2.0 * math.atan2(sn, w) / sn if sn > 1e-12 else 2.0 / max(w, 1e-300)
    dth = np.array([k * x, k * y, k * z])
    r0 = x0[0:3].tolist()
    r1 = x1[0:3].tolist()
    g0 = gravity.accel_s(*r0)
    g1 = gravity.accel_s(*r1)
    h = 0.5 * dt
    dv_I = x1[3:6] - x0[3:6] - h * np.array([g0[0] + g1[0], g0[1] + g1[1], g0[2] + g1[2]])
    return dth, dcm(x0[6:10]) @ dv_I


@dataclass(frozen=True)
class TriadErrors:
    """The constant errors of one triad drawn at turn-on (SI)."""

    bias: np.ndarray
    matrix: np.ndarray  # M (I + diag(s))
    nonlinearity: np.ndarray


def _draw_triad(spec: TriadSpec, rng: np.random.Generator) -> TriadErrors:
    mu = spec.misalignment_rad * rng.standard_normal(3)
    no = spec.nonorthogonality_rad * rng.standard_normal(3)
    n_mat = np.array([[0.0, no[2], no[1]], [no[2], 0.0, no[0]], [no[1], no[0], 0.0]])
    m = np.eye(3) + skew(mu) + n_mat
    s = spec.scale_factor * rng.standard_normal(3)
    return TriadErrors(
        bias=spec.bias_turn_on * rng.standard_normal(3),
        matrix=m @ np.diag(1.0 + s),
        nonlinearity=spec.scale_nonlinearity * rng.standard_normal(3),
    )


class _Triad:
    """Run-time state of one triad: in-run bias, quantisation remainder."""

    def __init__(self, spec: TriadSpec, rng: np.random.Generator):
        self.spec = spec
        self.rng = rng
        self.errors = _draw_triad(spec, rng)
        self.b_run = spec.bias_instability * rng.standard_normal(3)
        self.carry = np.zeros(3)
        self._dt = -1.0
        self._gm = (1.0, 0.0)

    def bias(self) -> np.ndarray:
        return self.errors.bias + self.b_run

    def measure(self, u: np.ndarray, dt: float, extra: np.ndarray | None = None) -> np.ndarray:
        """The measured increment of the true increment u over dt [s] (``extra``: the gyro's
        g-sensitivity term), by the compiled :func:`._kernels.triad_measure`: the same
        operations and draws as :meth:`measure_reference`, bit for bit (test)."""
        sp = self.spec
        gm = sp.bias_instability > 0.0
        rw = sp.random_walk > 0.0
        w6 = self.rng.standard_normal(6) if gm or rw else _ZERO6
        if gm and dt != self._dt:  # exact Gauss-Markov discretisation for this interval
            a = math.exp(-dt / sp.bias_tau_s)
            self._gm = (a, sp.bias_instability * math.sqrt(1.0 - a * a))
            self._dt = dt
        lim = sp.range * dt if sp.range < math.inf else math.inf
        rw_coef = sp.random_walk * math.sqrt(dt) if rw else 0.0
        e = self.errors
        y, self.b_run, self.carry = triad_measure(
            np.asarray(u, dtype=float), dt, e.matrix, e.nonlinearity, lim,
            sp.scale_nonlinearity > 0.0, _ZERO3 if extra is None else extra,
            extra is not None, e.bias, self.b_run, self._gm[0], self._gm[1], gm, w6, rw_coef,
            rw, sp.quantum, self.carry,
        )  # fmt: skip
        return y

    def measure_reference(
        self, u: np.ndarray, dt: float, extra: np.ndarray | None = None
    ) -> np.ndarray:
        """The Python reference of :meth:`measure` (the error model of the module
        docstring, term by term)."""
        sp = self.spec
        finite_range = sp.range < math.inf
        if finite_range:
            lim = sp.range * dt
            u = np.minimum(np.maximum(u, -lim), lim)
        y = self.errors.matrix @ u
        if finite_range and sp.scale_nonlinearity > 0.0:
            y = y + self.errors.nonlinearity * u * np.abs(u) / lim
        if extra is not None:
            y = y + extra
        gm = sp.bias_instability > 0.0
        rw = sp.random_walk > 0.0
        if gm or rw:
            w6 = self.rng.standard_normal(6)
        if gm:
            if dt != self._dt:  # exact Gauss-Markov discretisation for this interval
                a = math.exp(-dt / sp.bias_tau_s)
                self._gm = (a, sp.bias_instability * math.sqrt(1.0 - a * a))
                self._dt = dt
            a, w = self._gm
            self.b_run = a * self.b_run + w * w6[0:3]
        y = y + (self.errors.bias + self.b_run) * dt
        if rw:
            y = y + (sp.random_walk * math.sqrt(dt)) * w6[3:6]
        if sp.quantum > 0.0:
            acc = y + self.carry
            y = np.rint(acc / sp.quantum) * sp.quantum
            self.carry = acc - y
        return y


class Imu:
    """IMU component: reads the plant state at ``spec.rate_hz`` and outputs
    ``{"imu": (ImuSample, ...)}``, the samples released at this tick (usually one; none
    before the first interval is complete or while the latency holds them).

    Parameters
    ----------
    spec : the IMU (:class:`ImuSpec`, presets in :mod:`.imu_presets`)
    gravity : the plant's gravity model (``Environment.gravity``)
    seed : seed of the generator of every random error
    name : component name
    """

    def __init__(self, spec: ImuSpec, gravity, seed: int, name: str = "imu"):
        self.spec = spec
        self.name = name
        self.rate_hz = spec.rate_hz
        self.gravity = gravity
        rng = np.random.default_rng(seed)
        self._gyro = _Triad(spec.gyro, rng)
        self._accel = _Triad(spec.accel, rng)
        self.g_matrix = spec.g_sensitivity * rng.standard_normal((3, 3))
        from hylaunch.earth.gravity import ZonalGravity

        g = gravity
        self._zonal = (g.gm, g.a, g.j2, g.j3, g.j4) if isinstance(g, ZonalGravity) else None
        self._prev: tuple[float, np.ndarray] | None = None
        self._queue: deque[ImuSample] = deque()

    def initial_output(self) -> Mapping[str, Any]:
        """No sample yet."""
        return {"imu": ()}

    def true_biases(self) -> tuple[np.ndarray, np.ndarray]:
        """Current total biases (accelerometer [m/s^2], gyro [rad/s]), for analysis only."""
        return self._accel.bias(), self._gyro.bias()

    def errors(self) -> tuple[TriadErrors, TriadErrors, np.ndarray]:
        """The turn-on errors drawn (accelerometer, gyro, g-sensitivity), for analysis."""
        return self._accel.errors, self._gyro.errors, self.g_matrix

    def restart(self) -> None:
        """Forget the previous state and the unreleased samples (the turn-on errors and
        the random state are kept): the next update starts a new sample chain."""
        self._prev = None
        self._queue.clear()

    def flush(self) -> tuple[ImuSample, ...]:
        """Release every sample the latency still holds."""
        out = tuple(self._queue)
        self._queue.clear()
        return out

    def measure(self, t: float, dt: float, dtheta, dv) -> ImuSample:
        """Corrupt true increments (dtheta [rad], dv [m/s]) over dt [s] ending at t [s]."""
        dv = np.asarray(dv, dtype=float)
        dv_m = self._accel.measure(dv, dt)
        extra = self.g_matrix @ dv if self.spec.g_sensitivity > 0.0 else None
        dth_m = self._gyro.measure(np.asarray(dtheta, dtype=float), dt, extra)
        return ImuSample(t, dt, dth_m, dv_m)

    def update(self, t: float, x: np.ndarray, commands: Mapping[str, Any]) -> Mapping[str, Any]:
        """Take the increment since the previous tick and release what the latency frees."""
        x = np.asarray(x, dtype=float)
        if self._prev is not None and t > self._prev[0]:
            t0, x0 = self._prev
            if self._zonal is not None:  # compiled, bit-identical to ideal_increments
                dth, dv = increments_zonal(x0, x, t - t0, *self._zonal)
            else:
                dth, dv = ideal_increments(t0, x0, t, x, self.gravity)
            self._queue.append(self.measure(t, t - t0, dth, dv))
        self._prev = (t, x.copy())
        out = []
        eps = 1e-9 * max(1.0, abs(t))
        while self._queue and self._queue[0].t_s + self.spec.latency_s <= t + eps:
            out.append(self._queue.popleft())
        return {"imu": tuple(out)}
