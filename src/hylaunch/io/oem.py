"""CCSDS Orbit Ephemeris Message (OEM, KVN form, version 2.0) of the orbit after insertion.

The frame, stated honestly
--------------------------
The simulator's ECI (:mod:`hylaunch.earth.frames`) is the Earth-fixed frame frozen at the
simulation's t = 0: its axes coincide with ECEF at t = 0 and stay fixed while ECEF turns
about +z. It is an inertial frame, but it is *not* EME2000 or GCRF: it differs from them by
the Earth's orientation at the launch epoch (Earth rotation angle, precession-nutation and
polar motion), a rotation of up to 180 deg about the pole. To state the ephemeris in GCRF
this module takes the launch epoch (UTC of t = 0) and the IAU 2006/2000A celestial-to-
terrestrial matrix ``Q`` at that epoch (SOFA/ERFA ``c2t06a``, IERS Conventions 2010 ch. 5),
with UT1-UTC and the pole coordinates from the IERS Bulletin B table that astropy ships
(offline): ``r_GCRF = Q^T r_I``, ``v_GCRF = Q^T v_I``. The matrix is held constant over the
ephemeris: the frozen frame and GCRF then differ by the precession of the equator over the
span (50 arcsec a year, under 1 m over a day at 7000 km). Without a table entry for the
epoch (a date past the bundled table) UT1 = UTC is taken (|UT1-UTC| < 0.9 s, an error of up
to 0.45 km along the equator at LEO radius) and the file's COMMENT says so.
``frame="native"`` writes the simulator's frame unconverted; the OEM then needs a REF_FRAME
the standard does not define, so this module refuses it unless asked
(``ref_frame_name``), and names it in a COMMENT.

The orbit after insertion is propagated from the insertion state with the flight's own
gravity model (two-body + J2 for ``gravity = "j2"``; zonal J2-J4 where chosen), no drag:
``d2r/dt2 = g(r)`` in the inertial frame, integrated by DOP853 (Hairer, Norsett & Wanner,
*Solving ODEs I*, sec. II.10) at rtol 1e-12.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from hylaunch.errors import InputError


@dataclass(frozen=True)
class FrameRotation:
    """The rotation from the simulator's ECI to GCRF at a launch epoch.

    Attributes
    ----------
    C_GI : 3x3 matrix, ``r_GCRF = C_GI @ r_I``
    epoch_utc : ISO UTC of the simulation's t = 0
    dut1_s : UT1 - UTC used [s]
    xp_rad, yp_rad : pole coordinates used [rad]
    from_table : False when the epoch was past the IERS table (UT1 = UTC, no polar motion)
    """

    C_GI: np.ndarray
    epoch_utc: str
    dut1_s: float
    xp_rad: float
    yp_rad: float
    from_table: bool


def _parse_epoch(epoch_utc: str) -> datetime:
    try:
        dt = datetime.fromisoformat(str(epoch_utc).replace("Z", "+00:00"))
    except ValueError:
        raise InputError(
            f"epoch = {epoch_utc!r}: must be an ISO UTC date-time, e.g. 2026-03-20T12:00:00"
        ) from None
    if dt.tzinfo is not None:
        dt = dt.astimezone(UTC).replace(tzinfo=None)
    if not 1960 <= dt.year <= 2100:
        raise InputError(f"epoch = {epoch_utc!r}: year must be in [1960, 2100]")
    return dt


def _jd_utc(dt: datetime) -> tuple[float, float]:
    import erfa

    sec = dt.second + dt.microsecond * 1e-6
    return erfa.dtf2d("UTC", dt.year, dt.month, dt.day, dt.hour, dt.minute, sec)


def eci_to_gcrf(epoch_utc: str) -> FrameRotation:
    """The constant rotation from the simulator's ECI (ECEF frozen at t = 0) to GCRF.

    Parameters
    ----------
    epoch_utc : ISO UTC date-time of the simulation's t = 0 (the launch epoch)

    Returns
    -------
    :class:`FrameRotation` with ``C_GI = Q(t0)^T``, ``Q`` the IAU 2006/2000A GCRS-to-ITRS
    matrix (ERFA ``c2t06a``; IERS Conventions 2010, eq. 5.1), taking the simulator's ECEF at
    t = 0 as the ITRS.
    """
    import erfa

    from hylaunch._value_cache import cached_floats, library_version

    dt = _parse_epoch(epoch_utc)
    u1, u2 = _jd_utc(dt)
    version = f"{library_version('astropy')}, {library_version('astropy-iers-data')}"
    found, dut1_s, xp, yp = cached_floats(
        "iers_b", version, (u1, u2), 4, lambda: _iers_b_values(u1, u2)
    )
    from_table = found == 1.0
    tai1, tai2 = erfa.utctai(u1, u2)
    tt1, tt2 = erfa.taitt(tai1, tai2)
    ut1, ut2 = erfa.utcut1(u1, u2, dut1_s)
    q = erfa.c2t06a(tt1, tt2, ut1, ut2, xp, yp)  # r_ITRS = Q r_GCRS
    return FrameRotation(np.asarray(q).T.copy(), dt.isoformat(), dut1_s, xp, yp, from_table)


def _iers_b_values(u1: float, u2: float) -> tuple[float, float, float, float]:
    """(1 if the epoch is in the table else 0, UT1-UTC [s], x_p [rad], y_p [rad]) at the
    two-part UTC Julian date ``u1 + u2`` from the IERS Bulletin B table astropy ships
    (zeros past the table). :func:`eci_to_gcrf` keeps them in the value cache
    (:mod:`hylaunch._value_cache`, keyed by the astropy and IERS-data versions)."""
    from astropy.utils import iers

    iers.conf.auto_download = False  # the bundled table only: nothing reaches for the network
    table = iers.IERS_B.open()
    dut1, status = table.ut1_utc(u1, u2, return_status=True)
    if int(status) != 0:
        return 0.0, 0.0, 0.0, 0.0
    xp, yp = (float(v.to_value("rad")) for v in table.pm_xy(u1, u2))
    return 1.0, float(dut1.to_value("s")), xp, yp


def propagate(r0_I, v0_I, gravity, t_s) -> tuple[np.ndarray, np.ndarray]:
    """Coast from a state under a gravity model alone (no drag, no thrust).

    Parameters
    ----------
    r0_I, v0_I : initial position [m] and velocity [m/s], inertial
    gravity : a model with ``accel_s(x, y, z)`` [m/s^2] in the same inertial axes
        (:mod:`hylaunch.earth.gravity`; a zonal field about +z)
    t_s : output times after the initial state [s], increasing, the first one 0

    Returns
    -------
    (r_I, v_I) arrays (n, 3) [m], [m/s]
    """
    from scipy.integrate import solve_ivp

    t = np.asarray(t_s, dtype=float)

    def rhs(_t, y):
        ax, ay, az = gravity.accel_s(y[0], y[1], y[2])
        return [y[3], y[4], y[5], ax, ay, az]

    y0 = np.concatenate([np.asarray(r0_I, float), np.asarray(v0_I, float)])
    if t.size == 1:
        return y0[None, :3].copy(), y0[None, 3:].copy()
    # rtol 1e-12 with atol 1e-6 m (1e-9 m/s): a position error well under a millimetre per
    # orbit, far below the metre the ephemeris is quoted to
    sol = solve_ivp(
        rhs, (t[0], t[-1]), y0, method="DOP853", t_eval=t, rtol=1e-12,
        atol=[1e-6] * 3 + [1e-9] * 3,
    )  # fmt: skip
    if not sol.success:
        from hylaunch.errors import SimulationError

        raise SimulationError(f"orbit propagation failed: {sol.message}", phase="orbit")
    return sol.y[:3].T.copy(), sol.y[3:].T.copy()


def _fmt_epoch(dt: datetime) -> str:
    return dt.strftime("%Y-%m-%dT%H:%M:%S.%f")


def format_oem(
    t0_utc: str,
    t_s,
    r_m,
    v_m_s,
    *,
    object_name: str,
    object_id: str = "SIMULATED",
    ref_frame: str = "GCRF",
    comments: tuple[str, ...] = (),
    creation_utc: str | None = None,
) -> str:
    """KVN text of an OEM (CCSDS 502.0-B-2) with one segment, TIME_SYSTEM UTC.

    Parameters
    ----------
    t0_utc : ISO UTC of t = 0
    t_s : epochs after t0 [s]
    r_m, v_m_s : states (n, 3) [m], [m/s] in ``ref_frame``; written in km and km/s
    object_name, object_id : the OEM's OBJECT_NAME / OBJECT_ID (one line each)
    ref_frame : REF_FRAME value
    comments : COMMENT lines of the metadata
    """
    from datetime import timedelta

    t0 = _parse_epoch(t0_utc)
    t = np.asarray(t_s, dtype=float)
    r = np.asarray(r_m, dtype=float) / 1e3
    v = np.asarray(v_m_s, dtype=float) / 1e3
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(v))):
        raise InputError("OEM states: non-finite position or velocity")
    epochs = [_fmt_epoch(t0 + timedelta(seconds=float(x))) for x in t]
    created = creation_utc or _fmt_epoch(datetime.now(UTC).replace(tzinfo=None))

    def one_line(s: str) -> str:
        return " ".join(str(s).split()) or "UNNAMED"

    lines = [
        "CCSDS_OEM_VERS = 2.0",
        f"CREATION_DATE = {created}",
        "ORIGINATOR = hylaunch",
        "",
        "META_START",
        *(f"COMMENT {one_line(c)}" for c in comments),
        f"OBJECT_NAME = {one_line(object_name)}",
        f"OBJECT_ID = {one_line(object_id)}",
        "CENTER_NAME = EARTH",
        f"REF_FRAME = {ref_frame}",
        "TIME_SYSTEM = UTC",
        f"START_TIME = {epochs[0]}",
        f"STOP_TIME = {epochs[-1]}",
        "META_STOP",
        "",
    ]
    for k, ep in enumerate(epochs):
        # 1e-9 km = 1 micrometre, 1e-12 km/s = 1 nm/s: no rounding at the metre
        lines.append(
            f"{ep} {r[k, 0]:.9f} {r[k, 1]:.9f} {r[k, 2]:.9f} "
            f"{v[k, 0]:.12f} {v[k, 1]:.12f} {v[k, 2]:.12f}"
        )
    return "\n".join(lines) + "\n"


def orbit_oem(
    r0_I,
    v0_I,
    t_insertion_s: float,
    gravity,
    gm_m3_s2: float,
    epoch_utc: str,
    *,
    object_name: str,
    periods: float = 1.0,
    step_s: float = 60.0,
    frame: str = "GCRF",
    ref_frame_name: str | None = None,
) -> tuple[str, dict]:
    """The OEM text of the orbit after insertion, and what was written (for tests).

    Parameters
    ----------
    r0_I, v0_I : insertion state in the simulator's ECI [m], [m/s]
    t_insertion_s : simulation time of insertion [s] (epoch = ``epoch_utc`` + this)
    gravity : the flight's gravity model (``accel_s``)
    gm_m3_s2 : gravitational parameter [m^3/s^2], for the period 2 pi sqrt(a^3 / GM)
    epoch_utc : ISO UTC of the simulation's t = 0
    periods : span [orbital periods], in (0, 100]
    step_s : output step [s], in [1, 3600]
    frame : ``"GCRF"`` (converted, see the module) or ``"native"`` (the simulator's frame,
        written under ``ref_frame_name``)

    Returns
    -------
    (text, info) with info holding ``t_s`` (after insertion), ``r_m``, ``v_m_s`` (as
    written, in the file's frame), ``rotation`` (:class:`FrameRotation` or None) and
    ``period_s``.
    """
    if not 0.0 < periods <= 100.0:
        raise InputError(f"periods = {periods!r}: must be in (0, 100]")
    if not 1.0 <= step_s <= 3600.0:
        raise InputError(f"step = {step_s!r} s: must be in [1, 3600] s")
    r0 = np.asarray(r0_I, dtype=float)
    v0 = np.asarray(v0_I, dtype=float)
    energy = 0.5 * float(v0 @ v0) - gm_m3_s2 / float(np.linalg.norm(r0))
    if not energy < 0.0:
        raise InputError("OEM: the insertion state is not a bound orbit (specific energy >= 0)")
    a = -gm_m3_s2 / (2.0 * energy)
    period = 2.0 * math.pi * math.sqrt(a**3 / gm_m3_s2)  # Kepler's third law
    span = periods * period
    t = np.arange(0.0, span + 0.5 * step_s, step_s)
    t[-1] = min(t[-1], span)
    r, v = propagate(r0, v0, gravity, t)
    comments = [
        "Orbit after insertion simulated by hylaunch: propagated from the insertion state",
        "with the flight's gravity model alone (no drag, no thrust).",
    ]
    rotation = None
    if frame == "GCRF":
        rotation = eci_to_gcrf(epoch_utc)
        r = r @ rotation.C_GI.T
        v = v @ rotation.C_GI.T
        ref = "GCRF"
        comments += [
            "GCRF from the simulator's ECI (ECEF frozen at the launch epoch) by the",
            f"IAU 2006/2000A matrix at the launch epoch {rotation.epoch_utc} UTC.",
        ]
        if not rotation.from_table:
            comments.append(
                "Launch epoch past the IERS table: UT1 = UTC and no polar motion taken "
                "(up to 0.45 km error along the equator)."
            )
    elif frame == "native":
        if not ref_frame_name:
            raise InputError(
                "frame = 'native': give ref_frame_name (the simulator's ECI is not a "
                "standard OEM frame)"
            )
        ref = " ".join(ref_frame_name.split()).upper()
        comments += [
            f"REF_FRAME {ref}: the simulator's ECI, Earth-fixed axes frozen at the launch",
            f"epoch {epoch_utc} UTC; not EME2000 or GCRF.",
        ]
    else:
        raise InputError(f"frame = {frame!r}: must be 'GCRF' or 'native'")
    text = format_oem(
        _fmt_epoch(_parse_epoch(epoch_utc)),
        t + t_insertion_s,
        r,
        v,
        object_name=object_name,
        ref_frame=ref,
        comments=tuple(comments),
    )
    return text, {"t_s": t, "r_m": r, "v_m_s": v, "rotation": rotation, "period_s": period}


def write_launcher_oem(traj, summary: dict, case, path: str | Path, **kwargs) -> Path | None:
    """Write the OEM of a flown launcher that reached a viable orbit; None otherwise.

    Parameters
    ----------
    traj : the flight's Trajectory (holding the insertion state at ``insertion_time_s``)
    summary : the flight summary (``orbit_class``, ``viable_orbit``, ``insertion_time_s``)
    case : the :class:`~hylaunch.cases.launcher.LauncherCase` (gravity, planet, name and the
        launch epoch: ``environment.msis_date``, the date the flight's atmosphere is taken at)
    path : file to write
    kwargs : passed to :func:`orbit_oem` (``periods``, ``step_s``, ``frame``)
    """
    if summary.get("orbit_class") != "orbit" or not summary.get("viable_orbit", False):
        return None
    t_ins = summary.get("insertion_time_s")
    if t_ins is None:
        return None
    t = np.asarray(traj.t_s)
    k = int(np.argmin(np.abs(t - float(t_ins))))
    if abs(float(t[k]) - float(t_ins)) > 1e-6:
        return None
    env = case.environment
    text, _ = orbit_oem(
        np.asarray(traj.r_I)[k],
        np.asarray(traj.v_I)[k],
        float(t[k]),
        env.gravity,
        env.planet.gm_m3_s2,
        case.config.environment.msis_date,
        object_name=case.config.name,
        **kwargs,
    )
    p = Path(path)
    p.write_text(text)
    return p
