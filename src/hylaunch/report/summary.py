"""Flight summary: key numbers of a Trajectory as a dict, and as a rich table."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hylaunch.io.export import events_list
from hylaunch.report.figures_common import interp_at

#: radius of the spherical Earth of the report's ground distances [m] (mean radius, 6371 km)
SPHERE_RADIUS_M = 6_371_000.0


def event_geodetic(event, planet) -> tuple[float, float, float]:
    """Geodetic (lat [deg], lon [deg], altitude [m]) of an event's state (ECI position)."""
    return state_geodetic(event.time_s, event.state, planet)


def state_geodetic(time_s: float, x, planet) -> tuple[float, float, float]:
    """Geodetic (lat [deg], lon [deg], altitude [m]) of a state (ECI position) at
    ``time_s`` [s]: the ECI position rotated by the Earth's turn omega t into ECEF, then
    the closed-form geodetic conversion of Heikkinen (1982)
    (:func:`hylaunch.earth.frames.ecef_to_geodetic_s`)."""
    from hylaunch.earth.frames import ecef_to_geodetic_s

    if getattr(planet, "flat", False):
        from hylaunch.earth.flat import flat_geodetic_s

        lat, lon, h = flat_geodetic_s(float(x[0]), float(x[1]), float(x[2]), planet)
        return math.degrees(lat), math.degrees(lon), h
    th = planet.omega_eff * time_s
    ct, st = math.cos(th), math.sin(th)
    ex, ey = ct * x[0] + st * x[1], -st * x[0] + ct * x[1]
    lat, lon, h = ecef_to_geodetic_s(ex, ey, float(x[2]), planet.a_m, planet.f)
    return math.degrees(lat), math.degrees(lon), h


def flight_summary(
    traj, ground_alt_m: float | None = None, planet=None, kind: str | None = None
) -> dict[str, Any]:
    """Apogee, maxima, impact point, final mass and events of a flight (SI, degrees).

    Parameters
    ----------
    traj : the Trajectory
    ground_alt_m : launch-site altitude [m] for ``apogee_agl_m`` (default: first sample)
    planet : planet constants of the run, to place the located events (default WGS-84)
    kind : ``"launcher"`` for the flight-core keys of an orbital flight
        (:func:`launcher_flight_summary`); otherwise (a sounding rocket, a rigid body) the
        keys below

    Returns
    -------
    dict with ``apogee_m`` (geodetic altitude above the ellipsoid), ``apogee_agl_m``,
    ``apogee_time_s``, ``max_speed_m_s`` (Earth-relative), ``max_mach``, ``max_q_Pa``,
    ``flight_time_s``, ``end`` (what ended the run: ``"impact"``, the name of the located
    terminal event, or ``"end time"``), ``impact_lat_deg`` / ``impact_lon_deg`` (only with
    an impact), ``end_lat_deg`` / ``end_lon_deg`` (the last state), ``final_mass_kg``,
    ``rail_exit_speed_m_s`` (None without a rail), ``downrange_m`` (great-circle distance
    launch to end, spherical Earth of radius 6371 km; over a flat Earth the distance in the
    tangent plane) and ``events`` as
    ``[{"name", "time_s"}]``. The apogee comes from the located event when present, else from
    the highest sample if it is a turning point; a flight that never climbs (a drop) has no
    apogee (None). The impact point comes from the located impact event. A rail launch also
    has ``mission_achieved``, ``outcome_class`` (``"nominal"`` or ``"failure"``, the classes
    of :mod:`hylaunch.analysis.outcome`) and ``outcome`` (``"flight"``, or ``"never leaves
    the rail: ..."`` when no ``rail_exit`` event was located).
    """
    from hylaunch.earth.constants import WGS84

    if kind == "launcher":
        return launcher_flight_summary(traj, planet)
    planet = planet or WGS84
    t = np.asarray(traj.t_s)
    alt = np.asarray(traj.alt_m)
    lat = np.degrees(np.asarray(traj.lat_rad))
    lon = np.degrees(np.asarray(traj.lon_rad))
    ground = float(alt[0]) if ground_alt_m is None else float(ground_alt_m)
    apo = traj.event("apogee")
    apogee_t = apogee_h = None
    if apo is not None:
        apogee_t, apogee_h = float(apo.time_s), event_geodetic(apo, planet)[2]
    else:
        k = int(np.argmax(alt))
        if 0 < k < alt.size - 1:  # a turning point, not the start or the end of the run
            apogee_t, apogee_h = float(t[k]), float(alt[k])
    speed = np.linalg.norm(np.asarray(traj.v_E), axis=1)
    imp = traj.event("impact")
    impact_lat = impact_lon = None
    if imp is not None:
        t_end, end = float(imp.time_s), "impact"
        impact_lat, impact_lon, _ = event_geodetic(imp, planet)
    else:
        t_end = float(t[-1])
        last = traj.events[-1] if traj.events else None
        end = last.name if last is not None and last.time_s >= t_end else "end time"
    rail = traj.event("rail_exit")
    rail_speed = None
    if rail is not None:
        rail_speed = float(interp_at(rail.time_s, t, speed))
    outcome = {}
    if np.any(np.asarray(traj.phase) == "rail"):  # a rail launch: did it leave the rail?
        left = rail is not None
        end = end if left else "never left the rail"
        outcome = {
            "mission_achieved": left,
            "outcome_class": "nominal" if left else "failure",
            "outcome": "flight"
            if left
            else "never leaves the rail: the thrust never lifts "
            "the vehicle off its rail (thrust below weight along the rail)",
        }
    return {
        **outcome,
        "apogee_m": apogee_h,
        "apogee_agl_m": None if apogee_h is None else apogee_h - ground,
        "apogee_time_s": apogee_t,
        "max_speed_m_s": float(speed.max()),
        "max_mach": float(np.max(traj.mach)),
        "max_q_Pa": float(np.max(traj.qbar_Pa)),
        "flight_time_s": t_end - float(t[0]),
        "end": end,
        "impact_lat_deg": impact_lat,
        "impact_lon_deg": impact_lon,
        "end_lat_deg": float(lat[-1]),
        "end_lon_deg": float(lon[-1]),
        "final_mass_kg": float(np.asarray(traj.mass_kg)[-1]),
        "rail_exit_speed_m_s": rail_speed,
        "downrange_m": _downrange_m(traj, planet, lat, lon),
        "events": events_list(traj),
    }


#: segments longer than this chord [m] are measured by geographiclib's exact inverse
#: (sparse samples of a coast); shorter ones by the closed form of :func:`_segments_m`
EXACT_SEGMENT_M = 100_000.0


def along_track_m(lat_deg, lon_deg, planet=None) -> np.ndarray:
    """Distance flown over the ground from the first sample, along the ground track [m].

    The sum of the geodesics between consecutive sub-vehicle points on the planet's
    ellipsoid, so that a track that runs past half the globe keeps growing instead of
    folding back as a launch-to-point great circle does. Segments up to
    :data:`EXACT_SEGMENT_M` (nearly all of them: the samples of a flight are dense) are
    measured in one vectorised pass by :func:`_segments_m`, which agrees with the exact
    geodesic to better than 1 um per segment; the few longer ones by geographiclib's
    inverse (Karney 2013, J. Geodesy 87: 43-55). Over a flat Earth (``planet.flat``) the
    ground is the tangent plane and the caller uses :func:`_downrange_m` instead.

    Parameters
    ----------
    lat_deg, lon_deg : (n,) geodetic latitude and longitude of the samples [deg]
    planet : planet constants (``a_m``, ``f``); default WGS-84
    """
    from hylaunch.earth.constants import WGS84

    planet = planet or WGS84
    lat = np.asarray(lat_deg, dtype=float)
    lon = np.asarray(lon_deg, dtype=float)
    step = np.zeros(lat.size)
    if lat.size < 2:
        return step
    step[1:], chord = _segments_m(lat, lon, planet.a_m, planet.f)
    long = np.flatnonzero(chord > EXACT_SEGMENT_M)
    if long.size:
        from geographiclib.geodesic import Geodesic

        geod = Geodesic(planet.a_m, planet.f)
        for k in long:
            r = geod.Inverse(lat[k], lon[k], lat[k + 1], lon[k + 1], Geodesic.DISTANCE)
            step[k + 1] = r["s12"]
    return np.cumsum(step)


def _segments_m(lat_deg, lon_deg, a_m: float, f: float) -> tuple[np.ndarray, np.ndarray]:
    """Geodesic lengths [m] and straight chords [m] between consecutive points of the
    ellipsoid's surface, for short segments, vectorised.

    A short geodesic is closely an arc of the normal section in its direction, whose radius
    of curvature follows Euler's theorem on the normal sections of a surface,
    1 / R = cos^2(alpha) / M + sin^2(alpha) / N, with M = a (1 - e^2) / W^3 and N = a / W
    (W = sqrt(1 - e^2 sin^2 phi)) the meridian and prime-vertical radii at the mid
    latitude and alpha the azimuth (e.g. Torge & Mueller, Geodesy, 4th ed., 2012, ch. 4).
    From the chord c of the surface points (ECEF, h = 0), the arc is s = 2 R asin(c / 2 R),
    with the correction s - c = c^3 / (24 R^2) + ... (1 m at c = 100 km). What remains,
    the change of the radius along the segment and the normal section against the
    geodesic, grows as c^5: against geographiclib's exact inverse over random segments on
    WGS-84 the difference is below 1 um up to c = 100 km (tests/test_report_summary.py),
    about 30 um at 200 km and 2.5 mm at 500 km (measured), hence :data:`EXACT_SEGMENT_M`.

    Parameters
    ----------
    lat_deg, lon_deg : (n,) geodetic latitude and longitude [deg]
    a_m : equatorial radius [m]
    f : flattening [-]

    Returns
    -------
    (arc, chord): (n - 1,) arrays [m]
    """
    e2 = f * (2.0 - f)
    p = np.radians(lat_deg)
    lam = np.radians(lon_deg)
    sp, cp = np.sin(p), np.cos(p)
    n_rad = a_m / np.sqrt(1.0 - e2 * sp * sp)
    xyz = np.column_stack(
        (n_rad * cp * np.cos(lam), n_rad * cp * np.sin(lam), n_rad * (1.0 - e2) * sp)
    )
    d = np.diff(xyz, axis=0)
    chord = np.sqrt(np.einsum("ij,ij->i", d, d))
    # local north and east at the middle of each segment
    pm = 0.5 * (p[1:] + p[:-1])
    dlam = (np.diff(lam) + np.pi) % (2.0 * np.pi) - np.pi  # wrapped to [-pi, pi)
    lm = lam[:-1] + 0.5 * dlam
    spm, cpm, slm, clm = np.sin(pm), np.cos(pm), np.sin(lm), np.cos(lm)
    d_n = -spm * clm * d[:, 0] - spm * slm * d[:, 1] + cpm * d[:, 2]
    d_e = -slm * d[:, 0] + clm * d[:, 1]
    w = 1.0 - e2 * spm * spm
    m_rad = a_m * (1.0 - e2) / w**1.5
    n_mid = a_m / np.sqrt(w)
    h2 = d_n * d_n + d_e * d_e
    with np.errstate(invalid="ignore", divide="ignore"):
        cos2 = np.where(h2 > 0.0, d_n * d_n / h2, 1.0)
    radius = 1.0 / (cos2 / m_rad + (1.0 - cos2) / n_mid)
    arc = 2.0 * radius * np.arcsin(np.minimum(1.0, chord / (2.0 * radius)))
    return arc, chord


def launcher_flight_summary(traj, planet=None) -> dict[str, Any]:
    """The flight-core keys of a launcher, in the terms of an orbital flight (SI, degrees).

    Returns
    -------
    dict with ``flight_kind`` (``"launcher"``), ``max_speed_m_s`` (Earth-relative),
    ``max_inertial_speed_m_s``, ``max_mach``, ``max_q_Pa``, ``flight_time_s``, ``end``
    (what ended the run), ``end_lat_deg`` / ``end_lon_deg`` / ``end_altitude_km`` (the last
    state), ``final_mass_kg``, ``tower_clear_time_s`` / ``tower_clear_speed_m_s`` (the
    vehicle leaves the launch tower: the ``rail_exit`` event; None without a tower),
    ``downrange_km`` (along the ground track on the ellipsoid, launch to the end of the
    run, :func:`along_track_m`; over a flat Earth the tangent-plane distance) and
    ``events``. Only a flight that hits the ground has ``impact_lat_deg`` /
    ``impact_lon_deg``: there is no impact point for an orbit. There is no ``apogee_m``: a
    launcher's apogee is that of its orbit (``apogee_km`` of the launcher summary) or, for
    a suborbital flight, ``suborbital_apogee_km``.
    """
    from hylaunch.earth.constants import WGS84

    planet = planet or WGS84
    t = np.asarray(traj.t_s, dtype=float)
    lat = np.degrees(np.asarray(traj.lat_rad))
    lon = np.degrees(np.asarray(traj.lon_rad))
    speed_E = np.linalg.norm(np.asarray(traj.v_E), axis=1)
    speed_I = np.linalg.norm(np.asarray(traj.v_I), axis=1)
    imp = traj.event("impact")
    if imp is not None:
        t_end, end = float(imp.time_s), "impact"
    else:
        t_end = float(t[-1])
        last = traj.events[-1] if traj.events else None
        end = last.name if last is not None and last.time_s >= t_end else "end time"
    tower = traj.event("rail_exit")
    if getattr(planet, "flat", False):
        downrange = _downrange_m(traj, planet, lat, lon)
    else:
        downrange = float(along_track_m(lat, lon, planet)[-1])
    out: dict[str, Any] = {
        "flight_kind": "launcher",
        "max_speed_m_s": float(speed_E.max()),
        "max_inertial_speed_m_s": float(speed_I.max()),
        "max_mach": float(np.max(traj.mach)),
        "max_q_Pa": float(np.max(traj.qbar_Pa)),
        "flight_time_s": t_end - float(t[0]),
        "end": end,
        "end_lat_deg": float(lat[-1]),
        "end_lon_deg": float(lon[-1]),
        "end_altitude_km": float(np.asarray(traj.alt_m)[-1]) / 1e3,
        "final_mass_kg": float(np.asarray(traj.mass_kg)[-1]),
        "tower_clear_time_s": None if tower is None else float(tower.time_s),
        "tower_clear_speed_m_s": (
            None if tower is None else float(interp_at(tower.time_s, t, speed_E))
        ),
        "downrange_km": downrange / 1e3,
        "events": events_list(traj),
    }
    if imp is not None:
        out["impact_lat_deg"], out["impact_lon_deg"], _ = event_geodetic(imp, planet)
    return out


def insertion_summary(result, stack, planet=None) -> dict[str, Any]:
    """Where the launcher is at insertion and what it has left (SI, degrees, km).

    Parameters
    ----------
    result : :class:`~hylaunch.mission.MissionResult`
    stack : the flown :class:`~hylaunch.vehicle.stack.Stack`
    planet : planet constants of the run (default WGS-84)

    Returns
    -------
    dict with ``insertion_lat_deg``, ``insertion_lon_deg``, ``insertion_downrange_km``
    (along the ground track on the ellipsoid, launch to insertion), and the margin:
    ``margin_propellant_kg`` and ``margin_dv_m_s`` (sums over the stages still attached)
    and ``margin_stages``, one ``{"stage", "propellant_left_kg", "isp_vac_s",
    "dv_left_m_s"}`` per remaining stage, the one burning at insertion first. The
    delta-v left of a stage is the rocket equation on its vacuum specific impulse,
    Isp g0 ln(m / m_burnout) (Tsiolkovsky; Sutton & Biblarz, Rocket Propulsion Elements,
    9th ed., eq. 4-7): for the stage flying at insertion with the mass at insertion, for an
    upper stage not yet lit with its configuration's loaded and burnt-out masses. This is
    the ``dv_left`` of the ascent re-tuner's margin (:mod:`hylaunch.studies.ascent`),
    before it subtracts the circularisation burn still due.
    """
    from hylaunch.analysis.budget import stage_isp_vac_s
    from hylaunch.earth.constants import WGS84
    from hylaunch.units import G0

    planet = planet or WGS84
    traj = result.traj
    t_ins = float(result.insertion_time_s)
    x = np.asarray(result.insertion_state, dtype=float)
    lat_i, lon_i, _ = state_geodetic(t_ins, x, planet)
    t = np.asarray(traj.t_s, dtype=float)
    up = t <= t_ins
    lat = np.append(np.degrees(np.asarray(traj.lat_rad))[up], lat_i)
    lon = np.append(np.degrees(np.asarray(traj.lon_rad))[up], lon_i)
    if getattr(planet, "flat", False):
        r = np.asarray(traj.r_E)[up]
        n, e, _ = planet.c_ne() @ (r[-1] - r[0])
        downrange = float(math.hypot(n, e))
    else:
        downrange = float(along_track_m(lat, lon, planet)[-1])
    out: dict[str, Any] = {
        "insertion_lat_deg": lat_i,
        "insertion_lon_deg": lon_i,
        "insertion_downrange_km": downrange / 1e3,
    }
    burning = [ph.model.config for ph in result.phases if ph.name.startswith("stage")]
    if not burning:
        return out
    cfg = burning[-1]
    m = float(x[13])
    stages = []
    isp = stage_isp_vac_s(cfg)
    mf = cfg.final_mass_kg
    stages.append(_stage_margin(_stage_name(cfg), max(m, mf), mf, isp, G0))
    seen = {cfg.stage}
    for later in stack.configurations:
        if later.stage is None or later.stage in seen or later.index <= cfg.index:
            continue
        seen.add(later.stage)
        isp_k = stage_isp_vac_s(later)
        stages.append(
            _stage_margin(_stage_name(later), later.initial_mass_kg, later.final_mass_kg, isp_k, G0)
        )
    out["margin_propellant_kg"] = sum(s["propellant_left_kg"] for s in stages)
    out["margin_dv_m_s"] = sum(s["dv_left_m_s"] for s in stages)
    out["margin_stages"] = stages
    return out


def _stage_name(cfg) -> str:
    return next((s.name for s in cfg.stages if s.index == cfg.stage), f"stage {cfg.stage}")


def _stage_margin(name: str, m0_kg: float, mf_kg: float, isp_s: float, g0: float) -> dict:
    return {
        "stage": name,
        "propellant_left_kg": float(m0_kg - mf_kg),
        "isp_vac_s": float(isp_s),
        "dv_left_m_s": float(isp_s * g0 * math.log(m0_kg / mf_kg)),
    }


def _downrange_m(traj, planet, lat, lon) -> float:
    """Launch to end: great circle on the report's sphere, or the horizontal distance in the
    tangent plane over a flat Earth."""
    if getattr(planet, "flat", False):
        r = np.asarray(traj.r_E)
        n, e, _ = planet.c_ne() @ (r[-1] - r[0])
        return float(math.hypot(n, e))
    return _great_circle_m(lat[0], lon[0], lat[-1], lon[-1])


def _great_circle_m(lat0, lon0, lat1, lon1, radius_m: float = SPHERE_RADIUS_M) -> float:
    p0, p1 = math.radians(lat0), math.radians(lat1)
    dl = math.radians(lon1 - lon0)
    h = math.sin((p1 - p0) / 2) ** 2 + math.cos(p0) * math.cos(p1) * math.sin(dl / 2) ** 2
    return 2.0 * radius_m * math.asin(min(1.0, math.sqrt(h)))


_ROWS = (
    ("apogee_m", "apogee (above ellipsoid)", "m", "{:.1f}"),
    ("apogee_agl_m", "apogee above launch site", "m", "{:.1f}"),
    ("apogee_time_s", "time of apogee", "s", "{:.2f}"),
    ("max_speed_m_s", "max speed (Earth-relative)", "m/s", "{:.1f}"),
    ("max_mach", "max Mach", "-", "{:.3f}"),
    ("max_q_Pa", "max dynamic pressure", "kPa", "{:.2f}"),
    ("rail_exit_speed_m_s", "rail exit speed", "m/s", "{:.1f}"),
    ("flight_time_s", "flight time", "s", "{:.2f}"),
    ("end", "run ended by", "", "{}"),
    ("impact_lat_deg", "impact latitude", "deg", "{:.6f}"),
    ("impact_lon_deg", "impact longitude", "deg", "{:.6f}"),
    ("end_lat_deg", "latitude at the end", "deg", "{:.6f}"),
    ("end_lon_deg", "longitude at the end", "deg", "{:.6f}"),
    ("downrange_m", "downrange", "m", "{:.0f}"),
    ("final_mass_kg", "final mass", "kg", "{:.3f}"),
    ("min_static_margin_cal", "min static margin", "cal", "{:.2f}"),
    ("rail_exit_static_margin_cal", "static margin at rail exit", "cal", "{:.2f}"),
)


# the flight-core rows of a launcher (an orbital flight): km, tower, no impact for an orbit
_LAUNCHER_ROWS = (
    ("max_speed_m_s", "max speed (Earth-relative)", "m/s", "{:.1f}"),
    ("max_inertial_speed_m_s", "max speed (inertial)", "m/s", "{:.1f}"),
    ("max_mach", "max Mach", "-", "{:.3f}"),
    ("max_q_Pa", "max dynamic pressure", "kPa", "{:.2f}"),
    ("tower_clear_time_s", "tower clear", "s", "{:.2f}"),
    ("tower_clear_speed_m_s", "speed at tower clear", "m/s", "{:.1f}"),
    ("flight_time_s", "flight time", "s", "{:.1f}"),
    ("end", "run ended by", "", "{}"),
    ("impact_lat_deg", "impact latitude", "deg", "{:.4f}"),
    ("impact_lon_deg", "impact longitude", "deg", "{:.4f}"),
    ("end_lat_deg", "latitude at the end", "deg", "{:.4f}"),
    ("end_lon_deg", "longitude at the end", "deg", "{:.4f}"),
    ("end_altitude_km", "altitude at the end", "km", "{:.1f}"),
    ("downrange_km", "downrange along the ground track", "km", "{:.1f}"),
    ("final_mass_kg", "final mass", "kg", "{:.2f}"),
)


def summary_table(summary: dict[str, Any], title: str = "flight summary"):
    """A :class:`rich.table.Table` of the summary and its events (a launcher's summary,
    ``flight_kind == "launcher"``, in the terms of an orbital flight)."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    launcher = summary.get("flight_kind") == "launcher"
    for key, label, unit, fmt in _LAUNCHER_ROWS if launcher else _ROWS:
        value = summary.get(key)
        if value is None:
            continue
        if key == "max_q_Pa":
            value = value / 1000.0
        table.add_row(label, fmt.format(value), unit)
    for ev in summary.get("events", []):
        name = "tower clear" if launcher and ev["name"] == "rail_exit" else ev["name"]
        table.add_row(f"event: {name}", f"{ev['time_s']:.3f}", "s")
    return table
