"""Ascent plots of a launcher flight, including the paper's normalised Figs 4 and 5.

- ``velocity_normalised.png``: inertial speed / 7.9 km/s vs time / 8 min (paper Fig. 4);
- ``mass_fraction.png``: mass / lift-off mass vs time / 8 min (paper Fig. 5);
- ``axial_acceleration.png``, ``angle_of_attack.png``, ``thrust.png``,
  ``attitude_error.png``, ``static_margin.png`` (where q > 1 kPa, the summary's threshold);
- ``orbit.png`` and ``delta_v_budget.png`` (:mod:`hylaunch.report.figures_orbit`);
- with ``core``, the flight-core figures (:mod:`hylaunch.report.figures_launcher`).

The ascent and a long coast are on separate time axes; events are numbered, the numbers
placed without overlap, with a table of events beside each figure.

matplotlib's object API on the Agg canvas; nothing in the physics imports this module.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hylaunch.report.figures_common import (
    flight_events,
    interp_at,
    mark_events,
    save,
    strictly_increasing,
    tex_safe,
)
from hylaunch.report.plots import _figure
from hylaunch.units import G0

V_REF_M_S = 7900.0  # [m/s] paper Fig. 4: 1.0 on the velocity axis
T_REF_S = 480.0  # [s] paper Figs 4-5: 1.0 on the time axis (8 minutes)


def _events(ax, traj, scale: float = 1.0) -> None:
    """Numbered event lines, placed without overlap, and the table of events (the x
    limits of ``ax`` must be set; ``scale``: the x unit in seconds)."""
    mark_events(ax, flight_events(traj), scale, launcher=True)


def _save(fig, ax, path: Path, xlabel: str, ylabel: str, title: str) -> Path:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    return save(fig, path)


def downrange_m(traj) -> np.ndarray:
    """Distance from the launch point along the ground track [m]: geodesics between
    consecutive samples on the WGS-84 ellipsoid (:func:`hylaunch.report.summary.along_track_m`)."""
    from hylaunch.report.summary import along_track_m

    return along_track_m(np.degrees(traj.lat_rad), np.degrees(traj.lon_rad))


def plot_launcher(result, samples, t_samples, out_dir, name: str = "launcher",
                  core: bool = True, planet=None, summary=None) -> list[Path]:  # fmt: skip
    """Write the ascent plots to ``out_dir`` (created); returns their paths.

    Parameters
    ----------
    result : :class:`~hylaunch.mission.MissionResult`
    samples, t_samples : post-run histories of the ascent phases and their times
        (:func:`hylaunch.analysis.launcher.analyse_mission`); the times repeat at the
        phase joins
    name : shown verbatim in the titles (a ``$`` is not read as mathtext)
    core : also write the flight-core figures of the trajectory
        (:func:`hylaunch.report.figures_launcher.plot_core`: altitude, speeds, Mach,
        dynamic pressure, thrust axis, flight-path angle, heat flux, altitude against
        downrange, ground track); ``hylaunch fly`` draws those from the trajectory first
    planet : planet constants of the run for ``orbit.png`` (default WGS-84)
    summary : the launcher summary, for ``delta_v_budget.png`` (default: none drawn)
    """
    from hylaunch.earth.constants import WGS84
    from hylaunch.report.figures_launcher import Q_LOADED_PA, ascent_span, plot_core, time_figure
    from hylaunch.report.figures_orbit import plot_budget, plot_orbit

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    nm = tex_safe(name)
    traj = result.traj
    t = np.asarray(traj.t_s)
    paths = plot_core(traj, out, name) if core else []
    speed_I = np.linalg.norm(np.asarray(traj.v_I), axis=1)

    # the paper's Figs 4 and 5: time in units of 8 min, up to twice the insertion time
    t_end_paper = max(1.0, min(t[-1], 2.0 * result.insertion_time_s) / T_REF_S)
    for y, fname, ylabel, title in (
        (speed_I / V_REF_M_S, "velocity_normalised.png", "inertial speed / 7.9 km/s [-]",
         "velocity (paper Fig. 4 axes)"),
        (np.asarray(traj.mass_kg) / traj.mass_kg[0], "mass_fraction.png",
         "mass / lift-off mass [-]", "mass (paper Fig. 5 axes)"),
    ):  # fmt: skip
        fig, ax = _figure()
        ax.plot(t / T_REF_S, y, lw=1.4)
        ax.set_xlim(0.0, t_end_paper)
        ax.set_title(f"{nm}: {title}", fontsize=10)
        ax.set_xlabel("time / 8 min [-]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        _events(ax, traj, T_REF_S)
        paths.append(save(fig, out / fname))

    up = ascent_span(traj)
    alpha = np.degrees(np.hypot(traj.alpha_rad, traj.beta_rad))
    q = np.asarray(traj.qbar_Pa, dtype=float)
    alpha_loaded = np.where(q > Q_LOADED_PA, alpha, np.nan)
    top = float(np.nanmax(alpha_loaded)) if np.isfinite(alpha_loaded).any() else 1.0
    paths += [
        time_figure(traj, [(np.asarray(traj.accel_B)[:, 0] / G0, None, {})],
                    "axial sensed acceleration [g0]", f"{nm}: axial acceleration",
                    out / "axial_acceleration.png"),
        time_figure(traj, [(alpha, "all samples", {"color": "0.7", "lw": 0.9}),
                           (alpha_loaded, "q > 1 kPa (loaded flight)", {})],
                    "total angle of attack [deg]", f"{nm}: angle of attack (ascent)",
                    out / "angle_of_attack.png", spans=up,
                    ylim=(0.0, min(30.0, max(1.0, 1.3 * top)))),
        time_figure(traj, [(np.asarray(traj.thrust_N) / 1e3, None, {})], "thrust [kN]",
                    f"{nm}: thrust", out / "thrust.png"),
    ]  # fmt: skip

    # the post-run samples: strictly increasing times (the phase joins repeat a time)
    ts, sm, err = strictly_increasing(t_samples, samples.static_margin_cal,
                                      np.degrees(samples.attitude_error_rad))  # fmt: skip
    q_s = interp_at(ts, t, q)
    sm_loaded = np.where(q_s > Q_LOADED_PA, sm, np.nan)
    shim = _SampleTraj(traj, ts)
    paths.append(
        time_figure(shim, [(sm_loaded, "q > 1 kPa", {})], "static margin [calibres]",
                    f"{nm}: static margin (x_cp - x_cg) / d where q > 1 kPa",
                    out / "static_margin.png", spans=up, hlines=[(0.0, "neutral stability")])
    )  # fmt: skip
    paths.append(
        time_figure(shim, [(np.maximum(err, 1e-6), None, {"lw": 1.0})],
                    "attitude error [deg]", f"{nm}: attitude loop tracking error",
                    out / "attitude_error.png", logy=True)
    )  # fmt: skip
    paths.append(plot_orbit(result, planet or WGS84, out / "orbit.png", name))
    paths += plot_gnc(result, out, name)
    if summary is not None:
        p = plot_budget(summary, out / "delta_v_budget.png", name)
        if p is not None:
            paths.append(p)
    return paths


class _SampleTraj:
    """The trajectory's events and burn times on another time grid (for the figures of
    the post-run samples)."""

    def __init__(self, traj, t_s):
        self.t_s = np.asarray(t_s, dtype=float)
        self.events = traj.events
        self.thrust_N = interp_at(self.t_s, traj.t_s, traj.thrust_N)


_ROWS = (
    ("outcome", "outcome", "", "{}"),
    ("orbit_class", "orbit", "", "{}"),
    ("perigee_km", "perigee altitude (above equatorial radius)", "km", "{:.1f}"),
    ("apogee_km", "apogee altitude", "km", "{:.1f}"),
    ("route2_perigee_km", "perigee, 2nd route (energy, h)", "km", "{:.1f}"),
    ("route2_apogee_km", "apogee, 2nd route (energy, h)", "km", "{:.1f}"),
    ("inclination_deg", "inclination", "deg", "{:.3f}"),
    ("eccentricity", "eccentricity", "-", "{:.5f}"),
    ("raan_deg", "RAAN", "deg", "{:.2f}"),
    ("argp_deg", "argument of perigee", "deg", "{:.2f}"),
    ("insertion_time_s", "insertion (end of last burn)", "s", "{:.1f}"),
    ("last_burn_end", "last burn ended by", "", "{}"),
    ("insertion_altitude_km", "altitude at insertion", "km", "{:.1f}"),
    ("insertion_inertial_speed_m_s", "inertial speed at insertion", "m/s", "{:.1f}"),
    ("insertion_lat_deg", "latitude at insertion", "deg", "{:.3f}"),
    ("insertion_lon_deg", "longitude at insertion", "deg", "{:.3f}"),
    ("insertion_downrange_km", "downrange at insertion (along track)", "km", "{:.1f}"),
    ("margin_dv_m_s", "margin: delta-v left at insertion", "m/s", "{:.0f}"),
    ("margin_propellant_kg", "margin: propellant left at insertion", "kg", "{:.2f}"),
    ("margin_stages", "", "", "{}"),
    ("payload_kg", "payload", "kg", "{:.1f}"),
    ("liftoff_mass_kg", "lift-off mass", "kg", "{:.0f}"),
    ("liftoff_thrust_to_weight", "thrust / weight at ignition", "-", "{:.3f}"),
    ("liftoff_time_s", "lift-off (thrust > weight)", "s", "{:.2f}"),
    ("max_axial_g", "max axial acceleration", "g0", "{:.2f}"),
    ("max_alpha_deg_q_above_1kPa", "max angle of attack (q > 1 kPa)", "deg", "{:.2f}"),
    ("max_q_alpha_kPa_deg", "max q alpha (limit 150, assumed)", "kPa deg", "{:.1f}"),
    ("coast_min_altitude_km", "lowest near-orbital coast (limit 121.9)", "km", "{:.1f}"),
    ("transfer_perigee_km", "transfer-orbit perigee at cutoff", "km", "{:.1f}"),
    ("fairing_jettison_time_s", "fairing jettison", "s", "{:.1f}"),
    (
        "max_heat_flux_after_jettison_W_m2",
        "max 0.5 rho V^3 on payload (limit 1135)",
        "W/m^2",
        "{:.0f}",
    ),
    ("constraint_violations", "acceptance criteria", "", "{}"),
    ("criteria_not_applicable", "not applicable", "", "{}"),
    ("min_static_margin_cal_q_above_1kPa", "min static margin (q > 1 kPa)", "cal", "{:.2f}"),
    ("max_attitude_error_deg", "max attitude error, powered", "deg", "{:.3f}"),
    ("control", "attitude control", "", "{}"),
    ("insertion_error_perigee_km", "insertion error: perigee", "km", "{:+.2f}"),
    ("insertion_error_apogee_km", "insertion error: apogee", "km", "{:+.2f}"),
    ("insertion_error_inclination_deg", "insertion error: inclination", "deg", "{:+.4f}"),
    ("max_vane_deflection_deg", "max jet-vane deflection", "deg", "{:.2f}"),
    ("actuator_saturation_s", "time with the actuators saturated", "s", "{:.2f}"),
    ("rcs_propellant_kg", "RCS and ullage propellant used", "kg", "{:.3f}"),
    ("suborbital_apogee_km", "ballistic apogee", "km", "{:.1f}"),
    ("time_above_100km_s", "time above 100 km", "s", "{:.1f}"),
    ("microgravity_time_s", "time below 1e-4 g", "s", "{:.1f}"),
    ("aborted", "note", "", "{}"),
)


def launcher_table(summary: dict, title: str = "orbit, ascent and acceptance criteria"):
    """A :class:`rich.table.Table` of the launcher keys of a flight summary."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for key, label, unit, fmt in _ROWS:
        value = summary.get(key)
        if value is None or value == "":
            continue
        if key == "criteria_not_applicable" and not value:
            continue
        if key == "margin_stages":
            for st in value:
                table.add_row(
                    f"  {st['stage']}: propellant left, delta-v left (Isp {st['isp_vac_s']:.0f} s)",
                    f"{st['propellant_left_kg']:.2f}, {st['dv_left_m_s']:.0f}",
                    "kg, m/s",
                )
            continue
        if key == "constraint_violations" and not value:
            value = "all met: " + ", ".join(summary.get("criteria_applied", []))
        elif isinstance(value, list):
            value = "; ".join(value)
        table.add_row(label, fmt.format(value), unit)
    return table


# term of the budget, label; the inertial key is dv_<term>_m_s, the Earth-relative dv_E_<term>_m_s
_BUDGET = (
    ("ideal", "ideal (int F_vac/m dt)"),
    ("gravity_loss", "- gravity loss"),
    ("gravity_loss_coast", "    of which in the coasts"),
    ("drag_loss", "- drag loss"),
    ("steering_loss", "- steering loss"),
    ("pressure_loss", "- back-pressure loss"),
    ("achieved", "= achieved speed gain"),
    ("residual", "budget residual (quadrature)"),
)


def budget_table(summary: dict, title: str = "delta-v budget, lift-off to insertion [m/s]"):
    """A :class:`rich.table.Table` of the delta-v budget, inertial beside Earth-relative."""
    from rich.table import Table

    table = Table(title=title)
    table.add_column("term")
    table.add_column("inertial |v_I|", justify="right")
    table.add_column("Earth-relative |v_E|", justify="right")
    for term, label in _BUDGET:
        vals = [summary.get(f"dv_{term}_m_s"), summary.get(f"dv_E_{term}_m_s")]
        if all(v is None for v in vals):
            continue
        fmt = "{:.3f}" if term == "residual" else "{:.0f}"
        table.add_row(label, *("" if v is None else fmt.format(v) for v in vals))
    table.add_row("+ speed on the pad", f"{summary.get('dv_earth_rotation_gain_m_s', 0):.0f}", "0")
    speeds = (summary.get("insertion_inertial_speed_m_s"),
              summary.get("insertion_earth_relative_speed_m_s"))  # fmt: skip
    table.add_row("= speed at insertion", *("" if v is None else f"{v:.0f}" for v in speeds))
    return table


# The vanes by pair (hylaunch.gnc.allocation): vanes 0 and 2 share the pitch command, 1 and 3
# the yaw command, d = c +- r, so the two of a pair differ only by the roll command and lie on
# top of each other when the roll demand is small; the second of a pair is drawn dashed.
_VANES = (
    (0, "vane 0 (pitch pair)", {"lw": 1.6, "color": "C0"}),
    (2, "vane 2 (pitch pair)", {"lw": 0.9, "color": "C1", "ls": "--"}),
    (1, "vane 1 (yaw pair)", {"lw": 1.6, "color": "C2"}),
    (3, "vane 3 (yaw pair)", {"lw": 0.9, "color": "C3", "ls": "--"}),
)


def plot_gnc(result, out_dir, name: str = "launcher") -> list[Path]:
    """The flight software's figures from its per-tick log (none for the ideal loop):
    ``gnc_vanes.png`` (the four vane deflections by pair), ``gnc_moment.png`` (pitch and yaw
    control moment demanded and available, saturated ticks marked), ``gnc_attitude.png``
    (attitude error per axis), ``gnc_guidance.png`` (time to go and predicted cutoff
    altitude of each guidance cycle) and ``gnc_rcs.png`` (thruster propellant used)."""
    from hylaunch.report.figures_launcher import time_figure

    log = getattr(result, "gnc_log", None)
    if not log or len(log["t_s"]) < 2:
        return []
    out = Path(out_dir)
    nm = tex_safe(name)
    shim = _SampleTraj(result.traj, log["t_s"])
    sat = (log["sat_pitch"] + log["sat_yaw"]) > 0.5
    paths = [
        time_figure(shim, [(log[f"vane{i}_deg"], label, style) for i, label, style in _VANES],
                    "vane deflection [deg]", f"{nm}: jet vanes (a pair differs by its roll "
                    "share)", out / "gnc_vanes.png"),
        time_figure(shim, [
            (np.abs(log["moment_demanded_y_N_m"]), "pitch demanded", {"lw": 0.8}),
            (np.abs(log["moment_available_y_N_m"]), "pitch available", {"lw": 0.8}),
            (np.abs(log["moment_demanded_z_N_m"]), "yaw demanded", {"lw": 0.8}),
            (np.where(sat, np.abs(log["moment_demanded_y_N_m"]), np.nan), "saturated",
             {"ls": "none", "marker": ".", "ms": 2}),
        ], "control moment [N m]", f"{nm}: moment demanded and available",
            out / "gnc_moment.png", logy=True),
        time_figure(shim, [(log[f"attitude_error_{a}_deg"], a, {"lw": 0.8}) for a in "xyz"],
                    "attitude error [deg]", f"{nm}: attitude error (autopilot)",
                    out / "gnc_attitude.png"),
        time_figure(shim, [(log["guidance_tgo_s"], "time to go [s]", {}),
                           (log["guidance_cutoff_alt_m"] / 1e3, "predicted cutoff altitude [km]",
                            {})],
                    "time to go [s] / altitude [km]", f"{nm}: closed-loop guidance",
                    out / "gnc_guidance.png"),
        time_figure(shim, [(log["rcs_propellant_used_kg"], None, {})],
                    "thruster propellant used [kg]", f"{nm}: RCS and ullage propellant",
                    out / "gnc_rcs.png"),
    ]  # fmt: skip
    return paths
