"""Layout of the HTML report (:mod:`hylaunch.report.html`): the figure order and captions,
the summary keys of each section with their labels and units, and the inline style sheet."""

from __future__ import annotations

from hylaunch.report.launcher_plots import _ROWS as _LAUNCHER_ROWS
from hylaunch.report.summary import _ROWS as _FLIGHT_ROWS

FLIGHT_KEYS = tuple(k for k, *_ in _FLIGHT_ROWS)

# figure file -> caption, in the order of the page; other PNG files follow alphabetically
FIGURES = (
    ("altitude.png", "Altitude above the ellipsoid"),
    ("altitude_downrange.png", "Altitude against downrange along the ground track"),
    ("orbit.png", "Orbit at insertion, in its plane, and altitude around it"),
    ("speed.png", "Speed (a launcher's: inertial and Earth-relative)"),
    ("flight_path_angle.png", "Flight-path angle, inertial and Earth-relative"),
    ("velocity_normalised.png", "Inertial speed (paper Fig. 4 axes)"),
    ("mass_fraction.png", "Mass fraction (paper Fig. 5 axes)"),
    ("mach.png", "Mach number"),
    ("dynamic_pressure.png", "Dynamic pressure"),
    ("heat_flux.png", "Free-molecular heat flux 0.5 rho V^3 and the payload limit"),
    ("axial_acceleration.png", "Axial sensed acceleration"),
    ("thrust.png", "Thrust"),
    ("angle_of_attack.png", "Total angle of attack"),
    ("static_margin.png", "Static margin"),
    ("attitude.png", "Attitude (3-2-1 Euler angles from NED)"),
    ("thrust_axis.png", "Thrust-axis elevation and out-of-plane angle"),
    ("attitude_error.png", "Attitude tracking error"),
    ("ground_track.png", "Ground track"),
    ("delta_v_budget.png", "Delta-v budget, inertial and Earth-relative"),
    ("gnc_vanes.png", "Jet-vane deflections of the burning stage"),
    ("gnc_moment.png", "Control moment demanded and available, saturated ticks marked"),
    ("gnc_attitude.png", "Attitude error seen by the autopilot, per body axis"),
    ("gnc_guidance.png", "Closed-loop guidance: time to go and predicted cutoff altitude"),
    ("gnc_rcs.png", "Micro-thruster (RCS and ullage) propellant used"),
    ("nav_errors.png", "Navigation error norms against truth with the filter's 3-sigma bounds"),
)

# output files of fly listed in the report (links relative to the report)
FILES = (
    ("trajectory.csv", "trajectory, one row per sample (unit-suffixed columns)"),
    ("trajectory.parquet", "the same as Parquet, events in the file metadata"),
    ("gnc.csv", "flight software, one row per autopilot tick (vanes, moments, RCS, guidance)"),
    ("nav.csv", "navigation error against truth (ECI) with the filter's 3-sigma"),
    ("nav_imu.csv", "raw IMU increments (delta-theta, delta-v in body axes)"),
    ("nav_gps.csv", "raw GPS fixes (ECEF)"),
    ("nav_mag.csv", "raw magnetometer field (body axes)"),
    ("nav_radalt.csv", "raw radio-altimeter heights"),
    ("summary.json", "the flight summary"),
    ("vehicle.json", "masses and motors"),
    ("flight.kml", "flight path and event points (KML)"),
    ("orbit.oem", "orbit after insertion, CCSDS OEM in GCRF"),
    ("input.toml", "copy of the input file"),
)

ORBIT_KEYS = (
    "orbit_class",
    "perigee_km",
    "apogee_km",
    "semi_major_axis_km",
    "eccentricity",
    "inclination_deg",
    "raan_deg",
    "argp_deg",
    "route2_perigee_km",
    "route2_apogee_km",
    "route2_eccentricity",
    "insertion_time_s",
    "insertion_altitude_km",
    "insertion_inertial_speed_m_s",
    "insertion_earth_relative_speed_m_s",
    "insertion_mass_kg",
    "last_burn_end",
    "launch_azimuth_deg",
    "suborbital_apogee_km",
    "time_above_100km_s",
    "microgravity_time_s",
)
CRITERIA_KEYS = (
    "outcome",
    "outcome_class",
    "mission_mode",
    "mission_achieved",
    "target_altitude_km",
    "target_inclination_deg",
    "target_perigee_tolerance_km",
    "target_apogee_tolerance_km",
    "target_inclination_tolerance_deg",
    "viable_orbit",
    "osculating_orbit_viable",
    "constraint_violations",
    "criteria_applied",
    "criteria_not_applicable",
    "constraint_limits",
    "constraint_penalty_m_s",
    "coast_min_altitude_km",
    "transfer_perigee_km",
    "fairing_jettison_time_s",
    "fairing_jettison_in_coast",
    "max_heat_flux_after_jettison_W_m2",
    "max_q_alpha_kPa_deg",
    "aborted",
)
# GNC performance: every summary key holding one of these words
GNC_WORDS = (
    "attitude",
    "control",
    "actuator",
    "vane",
    "gimbal",
    "rcs",
    "thruster",
    "nav",
    "static_margin",
    "alpha",
    "pointing",
    "rate",
)
_EXTRA_LABELS = {
    "semi_major_axis_km": ("semi-major axis", "km", "{:.1f}"),
    "route2_eccentricity": ("eccentricity, 2nd route", "-", "{:.5f}"),
    "insertion_altitude_km": ("altitude at insertion", "km", "{:.1f}"),
    "insertion_inertial_speed_m_s": ("inertial speed at insertion", "m/s", "{:.1f}"),
    "insertion_earth_relative_speed_m_s": ("Earth-relative speed at insertion", "m/s", "{:.1f}"),
    "insertion_mass_kg": ("mass at insertion", "kg", "{:.2f}"),
    "launch_azimuth_deg": ("launch azimuth", "deg", "{:.3f}"),
    "mission_mode": ("mission mode", "", "{}"),
    "mission_achieved": ("mission achieved (for an orbit: on target)", "", "{}"),
    "outcome_class": ("outcome class", "", "{}"),
    "target_altitude_km": ("target altitude", "km", "{:.1f}"),
    "target_inclination_deg": ("target inclination", "deg", "{:.3f}"),
    "target_perigee_tolerance_km": ("perigee tolerance on target", "km", "{:g}"),
    "target_apogee_tolerance_km": ("apogee tolerance on target", "km", "{:g}"),
    "target_inclination_tolerance_deg": ("inclination tolerance on target", "deg", "{:g}"),
    "viable_orbit": ("viable orbit", "", "{}"),
    "osculating_orbit_viable": ("osculating orbit viable", "", "{}"),
    "criteria_applied": ("criteria applied", "", "{}"),
    "constraint_limits": ("limits of the criteria", "", "{}"),
    "constraint_penalty_m_s": ("constraint penalty", "m/s", "{:.1f}"),
    "fairing_jettison_in_coast": ("fairing jettisoned in a coast", "", "{}"),
    "max_attitude_error_all_deg": ("max attitude error, whole flight", "deg", "{:.3f}"),
    "max_control_moment_N_m": ("max control moment", "N m", "{:.0f}"),
    "liftoff_thrust_N": ("lift-off thrust", "kN", "{:.2f}"),
    "rail_exit_time_s": ("rail exit", "s", "{:.2f}"),
}
LABELS: dict[str, tuple[str, str, str]] = {
    **{k: (lab, u, f) for k, lab, u, f in _FLIGHT_ROWS},
    **{k: (lab, u, f) for k, lab, u, f in _LAUNCHER_ROWS},
    **_EXTRA_LABELS,
}
LABELS["constraint_violations"] = ("criteria violated", "", "{}")

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0;
color:#1b1f24;background:#f4f5f7;line-height:1.4}
header{background:#1d3557;color:#fff;padding:18px 28px}
header h1{margin:0 0 4px 0;font-size:1.5em}
header p{margin:2px 0;opacity:.9}
main{max-width:1180px;margin:0 auto;padding:12px 24px 40px}
section{background:#fff;border:1px solid #d8dbe0;border-radius:6px;margin:16px 0;
padding:10px 18px 14px}
h2{font-size:1.15em;margin:6px 0 10px;color:#1d3557;border-bottom:1px solid #e3e6ea;
padding-bottom:4px}
table{border-collapse:collapse;font-size:.92em;margin:4px 0}
th,td{padding:3px 10px;border-bottom:1px solid #eceef1;text-align:left;vertical-align:top}
th{background:#f0f2f5;font-weight:600}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:14px}
figure{margin:0;border:1px solid #e3e6ea;border-radius:4px;padding:6px;background:#fff}
figure img{width:100%;height:auto;display:block}
figcaption{font-size:.85em;color:#555;margin-top:4px}
pre{background:#f6f8fa;border:1px solid #e3e6ea;border-radius:4px;padding:10px;
overflow:auto;font-size:.82em;max-height:900px}
.badge{display:inline-block;padding:2px 10px;border-radius:10px;font-weight:600}
.ok{background:#d8f3dc;color:#1b4332}.bad{background:#ffd6d6;color:#7a0010}
.failed{border-left:5px solid #c1121f;background:#fff0f0;padding:4px 14px;margin:14px 0}
.note{color:#555;font-size:.88em}
nav a{color:#fff;margin-right:12px;font-size:.9em}
.cards{display:flex;flex-wrap:wrap;gap:10px;margin:14px 0 4px}
.card{background:#fff;border:1px solid #d8dbe0;border-radius:6px;padding:8px 14px;min-width:130px}
.card .v{font-size:1.35em;font-weight:600;color:#1d3557;font-variant-numeric:tabular-nums}
.card .l{font-size:.8em;color:#555}
.cols{display:grid;grid-template-columns:repeat(auto-fit,minmax(540px,1fr));gap:0 16px}
"""

# key numbers at the top of the page: summary key (or vehicle key), label, unit, scale, format
CARDS = (
    ("perigee_km", "perigee altitude", "km", 1.0, "{:.1f}"),
    ("apogee_km", "apogee altitude", "km", 1.0, "{:.1f}"),
    ("inclination_deg", "inclination", "deg", 1.0, "{:.2f}"),
    ("apogee_agl_m", "apogee above the site", "m", 1.0, "{:.0f}"),
    ("suborbital_apogee_km", "ballistic apogee", "km", 1.0, "{:.1f}"),
    ("max_speed_m_s", "max speed (Earth-rel.)", "m/s", 1.0, "{:.0f}"),
    ("max_mach", "max Mach", "", 1.0, "{:.2f}"),
    ("liftoff_mass_kg", "lift-off mass", "kg", 1.0, "{:.1f}"),
    ("payload_kg", "payload", "kg", 1.0, "{:.1f}"),
    ("flight_time_s", "flight time", "s", 1.0, "{:.1f}"),
)
