"""Analysis of a flown launcher mission: the derived columns of each phase (loads, flow
angles, static margin, heating) and the mission summary (orbit by two routes, delta-v
budget, separations, acceptance criteria).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hylaunch.analysis.outcome import OrbitTarget, launcher_outcome_keys
from hylaunch.dynamics.eom import conditions
from hylaunch.vehicle.launcher import LauncherModel


@dataclass(frozen=True)
class PhaseSamples:
    """Post-run histories of one phase (n samples), ECI vectors where marked _I."""

    thrust_vac_I: np.ndarray  # (n, 3) [N]
    thrust_N: np.ndarray  # (n,) delivered [N]
    aero_force_I: np.ndarray  # (n, 3) [N]
    aero_force_B: np.ndarray  # (n, 3) [N]
    gravity_I: np.ndarray  # (n, 3) [m/s^2]
    p_amb_Pa: np.ndarray  # (n,)
    exit_area_m2: np.ndarray  # (n,)
    control_moment_B: np.ndarray  # (n, 3) [N m]
    attitude_error_rad: np.ndarray  # (n,) magnitude
    cg_station_m: np.ndarray  # (n,)
    static_margin_cal: np.ndarray  # (n,) (x_cp - x_cg) / d, nan where the air is negligible


def evaluate_phase(model: LauncherModel, traj, env) -> PhaseSamples:
    """Re-evaluate the model along a phase trajectory (for the budget and the plots)."""
    n = len(traj)
    out = {
        k: np.zeros((n, 3))
        for k in ("thrust_vac_I", "aero_force_I", "aero_force_B", "gravity_I", "mc")
    }
    sc = {k: np.zeros(n) for k in ("thrust", "pa", "ae", "err", "cg", "sm")}
    st = np.array(traj.state)
    for k in range(n):
        t, x = float(traj.t_s[k]), st[k]
        fc, aux = conditions(t, x, env, str(traj.phase[k]))
        c = np.array(aux[0:9]).reshape(3, 3)
        s = model.sample(t, x, fc)
        out["thrust_vac_I"][k] = c.T @ np.array([s["thrust_vac_N"], 0.0, 0.0])
        out["aero_force_B"][k] = s["aero_force_B"]
        out["aero_force_I"][k] = c.T @ np.asarray(s["aero_force_B"], dtype=float)
        out["gravity_I"][k] = aux[9:12]
        out["mc"][k] = s["control_moment_B"]
        sc["thrust"][k] = s["thrust_N"]
        sc["pa"][k] = s["p_amb_Pa"]
        sc["ae"][k] = s["exit_area_m2"]
        sc["err"][k] = float(np.linalg.norm(s["attitude_error_rad"]))
        sc["cg"][k] = s["cg_station_m"]
        sc["sm"][k] = (
            model.config.static_margin(fc.mach, s["cg_station_m"])
            if model.aero and fc.qbar_Pa > 1.0
            else np.nan
        )
    return PhaseSamples(
        out["thrust_vac_I"],
        sc["thrust"],
        out["aero_force_I"],
        out["aero_force_B"],
        out["gravity_I"],
        sc["pa"],
        sc["ae"],
        out["mc"],
        sc["err"],
        sc["cg"],
        sc["sm"],
    )


def concat_samples(parts: list[PhaseSamples]) -> PhaseSamples:
    """Concatenate the post-run histories of consecutive phases."""
    return PhaseSamples(
        *(np.concatenate([getattr(p, f) for p in parts]) for f in PhaseSamples.__dataclass_fields__)
    )


def analyse_mission(
    result, env, stack, payload_kg: float, mode: str = "orbit", target=None
) -> dict[str, Any]:
    """Orbit at insertion (two routes), inertial delta-v budget and key numbers (SI; km and
    degrees where the key says so).

    Maxima (dynamic pressure, axial acceleration, angle of attack) are over the ascent,
    lift-off to insertion (a suborbital re-entry is not included).

    The acceptance criteria (:mod:`hylaunch.analysis.constraints`: near-orbital coasting
    above the entry interface, payload heating after fairing jettison, q alpha) are in
    the summary; ``viable_orbit`` is True only for an osculating perigee above 150 km AND
    no violated criterion (``osculating_orbit_viable`` is the first part alone), and
    ``orbit_class`` names the violations. A suborbital mission (``mode = "suborbital"``) is
    judged by the criteria that apply to it (q alpha, payload heating after jettison); the
    orbital ones are listed under ``criteria_not_applicable``. ``mission_achieved``,
    ``outcome_class`` and ``outcome`` say whether the flight did what its mission asks:
    for an orbit, whether it is on ``target`` (an
    :class:`hylaunch.analysis.outcome.OrbitTarget`; None: any viable orbit, no target to
    judge it against), classified by :func:`hylaunch.analysis.outcome.classify_launcher`.

    The budget (:mod:`hylaunch.analysis.budget`) is written twice, in inertial velocity
    (``dv_*``) and in Earth-relative velocity (``dv_E_*``), over the phases from lift-off to
    insertion, with the thrust, aerodynamic force and gravity re-evaluated from the phase
    models at every trajectory sample; the gravity loss of the unpowered samples (the coasts)
    is given apart (``*_gravity_loss_coast_m_s``).
    """
    from hylaunch.analysis.budget import delta_v_budget, earth_relative_budget
    from hylaunch.analysis.constraints import flight_constraints
    from hylaunch.analysis.orbit import apsides_from_energy, elements_from_state
    from hylaunch.units import G0

    planet = env.planet
    ascent = [ph for ph in result.phases if ph.traj.t_s[0] < result.insertion_time_s or
              ph is result.phases[0]]  # fmt: skip
    ascent = [ph for ph in ascent if ph.name not in ("orbit", "ballistic")]
    samples = concat_samples([evaluate_phase(ph.model, ph.traj, env) for ph in ascent])
    t = np.concatenate([ph.traj.t_s for ph in ascent])
    v = np.concatenate([ph.traj.v_I for ph in ascent])
    m = np.concatenate([ph.traj.mass_kg for ph in ascent])
    loads = (samples.thrust_vac_I, samples.aero_force_I, samples.gravity_I,
             samples.p_amb_Pa, samples.exit_area_m2)  # fmt: skip
    budget = delta_v_budget(t, v, m, *loads)
    r = np.concatenate([ph.traj.r_I for ph in ascent])
    budget_E = earth_relative_budget(t, r, v, m, *loads, omega_rad_s=planet.omega_eff)
    names = np.concatenate([[ph.name] * len(ph.traj) for ph in ascent])
    q_s = np.concatenate([np.asarray(ph.traj.qbar_Pa) for ph in ascent])
    burn = np.char.startswith(names.astype(str), "stage")
    x = result.insertion_state
    el = elements_from_state(x[0:3], x[3:6], planet.gm_m3_s2, planet.a_m)
    _, e2, (rp2, ra2) = apsides_from_energy(x[0:3], x[3:6], planet.gm_m3_s2)
    traj = result.traj
    up = np.asarray(traj.t_s) <= result.insertion_time_s  # the ascent, up to insertion
    ax_g = np.asarray(traj.accel_B)[up, 0] / G0
    qbar = np.asarray(traj.qbar_Pa)[up]
    alpha_t = np.hypot(np.asarray(traj.alpha_rad)[up], np.asarray(traj.beta_rad)[up])
    loaded = qbar > 1e3
    tw = stack.liftoff_thrust_to_weight(t_s=1.0)
    b = budget.as_dict()
    crit = flight_constraints(result, env, stack, orbital=mode == "orbit")
    bad = crit["constraint_violations"]
    cls = "orbit" if el.viable else ("low orbit" if el.bound and el.perigee_alt_m > 0 else
                                     "suborbital")  # fmt: skip
    if bad and cls != "suborbital":
        cls += f" (constraints violated: {'; '.join(bad)})"
    out = {
        "orbit_class": cls,
        "viable_orbit": bool(el.viable) and not bad,
        "osculating_orbit_viable": bool(el.viable),
        "perigee_km": el.perigee_alt_m / 1e3,
        "apogee_km": el.apogee_alt_m / 1e3 if math.isfinite(el.apogee_alt_m) else None,
        "inclination_deg": math.degrees(el.i_rad),
        "eccentricity": el.e,
        "raan_deg": math.degrees(el.raan_rad),
        "argp_deg": math.degrees(el.argp_rad),
        "semi_major_axis_km": el.a_m / 1e3,
        "route2_perigee_km": (rp2 - planet.a_m) / 1e3,
        "route2_apogee_km": (ra2 - planet.a_m) / 1e3 if math.isfinite(ra2) else None,
        "route2_eccentricity": e2,
        "insertion_time_s": result.insertion_time_s,
        "insertion_altitude_km": float(np.interp(result.insertion_time_s, traj.t_s, traj.alt_m))
        / 1e3,
        "insertion_inertial_speed_m_s": float(np.linalg.norm(x[3:6])),
        "insertion_mass_kg": float(x[13]),
        "payload_kg": payload_kg,
        "liftoff_mass_kg": stack.liftoff_mass_kg,
        "liftoff_thrust_to_weight": tw,
        # dry / (dry + expelled) per stage, bottom first (docs/mass_model.md)
        "stage_inert_fraction": [st["inert_fraction"] for st in stack.summary()["stages"]],
        "max_q_Pa": float(np.nanmax(qbar)),
        "max_axial_g": float(np.nanmax(ax_g)),
        "max_alpha_deg_q_above_1kPa": float(np.degrees(np.max(alpha_t[loaded], initial=0.0))),
        "max_attitude_error_deg": float(np.degrees(np.nanmax(samples.attitude_error_rad[burn]))),
        "min_static_margin_cal_q_above_1kPa": _nanmin(samples.static_margin_cal[q_s > 1e3]),
        "max_attitude_error_all_deg": float(np.degrees(np.nanmax(samples.attitude_error_rad))),
        "max_control_moment_N_m": float(
            np.nanmax(np.linalg.norm(samples.control_moment_B, axis=1))
        ),
        "budget_frames": ["inertial", "earth-relative"],
        **crit,
        "aborted": result.aborted,
    }
    for key in ("dv_ideal_m_s", "dv_gravity_loss_m_s", "dv_drag_loss_m_s",
                "dv_steering_loss_m_s", "dv_pressure_loss_m_s"):  # fmt: skip
        out[key] = b[key]
    out["dv_gravity_loss_coast_m_s"] = b["dv_gravity_loss_coast_m_s"]
    out["dv_earth_rotation_gain_m_s"] = b["earth_rotation_gain_m_s"]
    out["dv_achieved_m_s"] = b["achieved_m_s"]
    out["dv_residual_m_s"] = b["residual_m_s"]
    bE = budget_E.as_dict()
    for key in ("ideal", "gravity_loss", "gravity_loss_coast", "drag_loss", "steering_loss",
                "pressure_loss"):  # fmt: skip
        out[f"dv_E_{key}_m_s"] = bE[f"dv_{key}_m_s"]
    out["dv_E_achieved_m_s"] = bE["achieved_m_s"]
    out["dv_E_residual_m_s"] = bE["residual_m_s"]
    out["insertion_earth_relative_speed_m_s"] = bE["final_inertial_speed_m_s"]
    out["mission_mode"] = mode
    if target is None:
        target = OrbitTarget(altitude_m=None, inclination_deg=None, mode=mode)
    out.update(launcher_outcome_keys(out, target))
    return out, samples, t


def _nanmin(a) -> float | None:
    """Smallest finite value, or None."""
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.min()) if a.size else None


def suborbital_summary(traj, env) -> dict:
    """Apogee (located event), time above 100 km and microgravity time (specific force
    below 1e-4 g) of a ballistic flight (:mod:`hylaunch.analysis.microgravity`)."""
    from hylaunch.analysis.microgravity import microgravity_time
    from hylaunch.dynamics.events import altitude_of

    apo = traj.event("apogee")
    h = altitude_of(apo.time_s, apo.state, env) if apo is not None else float(max(traj.alt_m))
    mg = microgravity_time(traj.t_s, traj.alt_m, traj.accel_B)
    return {
        "suborbital_apogee_km": h / 1e3,
        "suborbital_apogee_time_s": apo.time_s if apo is not None else None,
        "time_above_100km_s": mg.above_karman_s,
        "microgravity_time_s": mg.microgravity_s,
        "longest_microgravity_s": mg.longest_microgravity_s,
        "microgravity_window_s": list(mg.longest_window_s),
    }


def gnc_summary(result, summary: dict, target_alt_km: float | None, inclination_deg):
    """The flight-software keys of the summary (SI; km and degrees where the key says so).

    ``control`` ("ideal" or "actuators"); the insertion errors of the osculating perigee,
    apogee [km] and inclination [deg] from the target (None without one);
    ``max_vane_deflection_deg`` (largest of the four vanes over the flight),
    ``actuator_saturation_s`` (time with any axis of the allocation saturated: the moment
    achieved short of the moment demanded; autopilot ticks times their periods),
    ``rcs_propellant_kg`` (RCS and ullage propellant used), ``rcs_depleted_at_s`` (when
    the RCS load ran out; None if it did not), and where it is
    ``actuator_saturation_worst`` (the phase, time [s], axis and the shortfall demanded -
    available [N m] of the largest saturation). The ideal loop has no actuators: those are
    None.
    """
    out: dict[str, Any] = {"control": getattr(result, "control", "ideal")}
    for key, ref in (("perigee", target_alt_km), ("apogee", target_alt_km)):
        v = summary.get(f"{key}_km")
        out[f"insertion_error_{key}_km"] = None if v is None or ref is None else v - ref
    inc = summary.get("inclination_deg")
    out["insertion_error_inclination_deg"] = (
        None if inclination_deg is None or inc is None else inc - inclination_deg
    )
    log = getattr(result, "gnc_log", None)
    if not log or len(log["t_s"]) == 0:
        out.update(max_vane_deflection_deg=None, actuator_saturation_s=None,
                   rcs_propellant_kg=None, actuator_saturation_worst=None,
                   rcs_depleted_at_s=None)  # fmt: skip
        return out
    t = np.asarray(log["t_s"])
    dt = np.diff(np.append(t, t[-1]))
    vanes = np.abs(np.column_stack([log[f"vane{i}_deg"] for i in range(4)]))
    sat = np.column_stack([log[k] for k in ("sat_roll", "sat_pitch", "sat_yaw")]) > 0.5
    short = np.column_stack([
        np.abs(log[f"moment_demanded_{a}_N_m"]) - np.abs(log[f"moment_available_{a}_N_m"])
        for a in "xyz"
    ])  # fmt: skip
    short = np.where(sat, short, -np.inf)
    worst = None
    if sat.any():
        k, j = np.unravel_index(int(np.argmax(short)), short.shape)
        worst = {
            "time_s": float(t[k]),
            "stage": int(log["stage"][k]),
            "mode": str(log["mode"][k]),
            "axis": "xyz"[j],
            "demanded_N_m": float(log[f"moment_demanded_{'xyz'[j]}_N_m"][k]),
            "available_N_m": float(log[f"moment_available_{'xyz'[j]}_N_m"][k]),
        }
    empty = np.asarray(log.get("rcs_empty", np.zeros(len(t)))) > 0.5
    out["rcs_depleted_at_s"] = float(t[empty][0]) if empty.any() else None
    out.update(
        max_vane_deflection_deg=float(np.max(vanes)),
        actuator_saturation_s=float(np.sum(dt[sat.any(axis=1)])),
        rcs_propellant_kg=float(log["rcs_propellant_used_kg"][-1]),
        actuator_saturation_worst=worst,
    )
    return out


def write_gnc_columns(result, path) -> bool:
    """Write the flight software's per-tick columns (``MissionResult.gnc_log``: vane
    deflections, commands and rates [deg, deg/s], saturation flags, moment demanded /
    achieved / available [N m], attitude error [deg], RCS on-times [s] and propellant used
    [kg], throttle, guidance time to go and predicted cutoff per cycle, q, alpha) as CSV;
    False (nothing written) for the ideal loop."""
    import csv

    log = getattr(result, "gnc_log", None)
    if not log or len(log["t_s"]) == 0:
        return False
    keys = list(log)
    cols, text = [], [keys]
    for k in keys:  # formatted a column at a time: numbers as f"{float(v):.9g}", text as is
        col = log[k]
        if isinstance(col, np.ndarray) and col.dtype.kind in "fiub":
            cols.append([f"{v:.9g}" for v in col.astype(float).tolist()])
        else:
            cols.append([v if isinstance(v, str) else f"{float(v):.9g}" for v in col])
            text.append(cols[-1])
    rows = zip(*cols, strict=True)
    with open(path, "w", newline="") as fh:
        if any(c in v for t in text for v in set(t) for c in ',"\r\n') or len(keys) == 1:
            w = csv.writer(fh)
            w.writerow(keys)
            w.writerows(rows)
        else:  # no field to quote: csv.writer's excel dialect (",", "\r\n") written directly
            fh.write(",".join(keys) + "\r\n")
            fh.write("".join([",".join(r) + "\r\n" for r in rows]))
    return True


def navigation_summary(result, nav_cfg) -> dict[str, Any]:
    """What navigated the flight software and its error at insertion.

    ``navigation`` (``"true-state"`` or ``"ins+ekf (<imu>, <aids>)"``), ``nav_imu`` (the
    preset's name, None for the true state), ``nav_aids`` (list), and at the last
    navigation record at or before the insertion time the norms of the estimate's error
    against the truth, ``nav_position_error_m``, ``nav_velocity_error_m_s``,
    ``nav_attitude_error_deg``, with the filter's 3-sigma norms
    (``nav_position_3sigma_m`` ...), the GPS fixes taken (``nav_gps_fixes``) and the time
    of the last fix (``nav_last_gps_fix_s``), and the effective sensor parameters in the
    file's units (``nav_sensors``, per sensor: :mod:`hylaunch.gnc.navigation.sensor_keys`).
    The true state has zero error: those are 0.
    """
    from hylaunch.gnc.navigation.loop import insertion_errors

    rec = getattr(result, "nav_log", None)
    if rec is None:
        label = "true-state" if nav_cfg is None else nav_cfg.label
        zero = 0.0 if getattr(result, "control", "ideal") == "actuators" else None
        return {"navigation": label, "nav_imu": None, "nav_aids": [],
                "nav_position_error_m": zero, "nav_velocity_error_m_s": zero,
                "nav_attitude_error_deg": zero}  # fmt: skip
    out: dict[str, Any] = {"navigation": rec["label"], "nav_imu": rec["imu"],
                           "nav_aids": list(rec["aids"])}  # fmt: skip
    out.update(insertion_errors(rec, float(result.insertion_time_s)))
    gps_t = rec["sensors"]["gps"]["t_s"]
    out["nav_gps_fixes"] = len(gps_t)
    out["nav_last_gps_fix_s"] = float(gps_t[-1]) if len(gps_t) else None
    out["nav_rejected_updates"] = int(rec.get("rejected_updates", 0))
    out["nav_sensors"] = rec.get("sensor_parameters")
    return out


def _write_columns(cols: dict, path) -> None:
    import csv

    keys = list(cols)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        for row in zip(*(cols[k] for k in keys), strict=True):
            w.writerow([f"{float(v):.10g}" for v in row])


def write_nav_columns(result, out_dir) -> list:
    """Write the INS/EKF record of a flight with navigation in the loop: ``nav.csv`` (the
    estimate minus the truth in ECI, position [m], velocity [m/s], attitude [deg], each per
    axis and as a norm, with the filter's 3-sigma alongside) and the raw sensor samples,
    ``nav_imu.csv`` (increments dtheta_B [rad], dv_B [m/s] over dt_s), ``nav_gps.csv``
    (ECEF fixes), ``nav_mag.csv`` (field in body axes [T]), ``nav_radalt.csv`` (height
    [m] and its sigma). Returns the paths written (none for the true state)."""
    from pathlib import Path

    rec = getattr(result, "nav_log", None)
    if rec is None:
        return []
    out = Path(out_dir)
    paths = [out / "nav.csv"]
    _write_columns(rec["errors"], paths[0])
    for name, cols in rec["sensors"].items():
        if len(cols["t_s"]):
            paths.append(out / f"nav_{name}.csv")
            _write_columns(cols, paths[-1])
    return paths


def plot_nav_errors(result, path, title: str = "") -> bool:
    """Figure of the navigation error norms (position, velocity, attitude) against time
    with the filter's 3-sigma bound, log scale; False (nothing drawn) for the true state."""
    rec = getattr(result, "nav_log", None)
    if rec is None:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    e = rec["errors"]
    t = np.asarray(e["t_s"])
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, (q, unit, lab) in zip(
        axes,
        (("position", "m", "m"), ("velocity", "m_s", "m/s"), ("attitude", "deg", "deg")),
        strict=True,
    ):
        ax.semilogy(t, np.maximum(e[f"{q}_error_{unit}"], 1e-9), label="|error|")
        ax.semilogy(t, np.maximum(e[f"{q}_3sigma_{unit}"], 1e-9), "--", label="3 sigma (filter)")
        ax.set_ylabel(f"{q} [{lab}]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    axes[0].set_title(title or rec["label"])
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
