"""The flight software's per-tick record.

One row per autopilot tick of :class:`~hylaunch.gnc.flight_software.FlightSoftware` (vanes,
saturation, moments, attitude error, RCS, throttle, the guidance's cutoff prediction, air
data) and its named columns for the outputs. :class:`TickLog` holds these methods of
``FlightSoftware``.
"""

from __future__ import annotations

import math

import numpy as np


class TickLog:
    """The per-tick log of :class:`~hylaunch.gnc.flight_software.FlightSoftware` (a part of
    that class): the rows it appends and the columns it returns."""

    COLUMNS = (
        "t_s", "stage", "mode",
        "vane0_deg", "vane1_deg", "vane2_deg", "vane3_deg",
        "vane0_cmd_deg", "vane1_cmd_deg", "vane2_cmd_deg", "vane3_cmd_deg",
        "vane0_rate_deg_s", "vane1_rate_deg_s", "vane2_rate_deg_s", "vane3_rate_deg_s",
        "sat_roll", "sat_pitch", "sat_yaw",
        "moment_demanded_x_N_m", "moment_demanded_y_N_m", "moment_demanded_z_N_m",
        "moment_achieved_x_N_m", "moment_achieved_y_N_m", "moment_achieved_z_N_m",
        "moment_available_x_N_m", "moment_available_y_N_m", "moment_available_z_N_m",
        "attitude_error_x_deg", "attitude_error_y_deg", "attitude_error_z_deg",
        "rcs_on_x_s", "rcs_on_y_s", "rcs_on_z_s", "rcs_propellant_used_kg", "throttle",
        "guidance_tgo_s", "guidance_t_cutoff_s", "guidance_cutoff_alt_m",
        "guidance_cutoff_speed_m_s", "ullage_N", "qbar_Pa", "alpha_total_deg", "rcs_empty",
    )  # fmt: skip

    def _predicted_cutoff(self, sol) -> tuple[float, float]:
        """Altitude above the equatorial radius [m] and speed [m/s] of the cutoff predicted
        by the guidance solution ``sol`` (NaN without one), computed once per solution."""
        if not sol:
            return (math.nan, math.nan)
        hit = getattr(self, "_cut_log", None)
        if hit is None or hit[0] is not sol:
            hit = (sol, (np.linalg.norm(sol.r_cut_I) - self.env.planet.a_m,
                         float(np.linalg.norm(sol.v_cut_I))))  # fmt: skip
            self._cut_log = hit
        return hit[1]

    def _log_tick(self, t, cfg, sp, deltas, new_cmd, al, m_cmd, err, on, thr0, ull, fc, empty):
        """Append the autopilot tick's row (:attr:`COLUMNS`, SI and radians) to ``log``,
        its phase kind (the ``mode`` column) to ``log_mode``;
        ``sat_*`` flags an axis whose moment fell short of the demand or whose vane
        command was clipped to its stop or rate limit (the RCS making up the rest)."""
        sol = self.peg_sol if sp.kind == "peg" else None
        cut = self._predicted_cutoff(sol)
        sat, clip, sv = al.saturated, al.clipped, self.servo
        self.log_mode.append(sp.kind)
        self.log.append((
            t, cfg.stage or 0, *deltas[0], *new_cmd,
            sv[0][1], sv[1][1], sv[2][1], sv[3][1],
            sat[0] or clip[0], sat[1] or clip[1], sat[2] or clip[2], *m_cmd,
            *al.achieved_N_m, *al.available_N_m, *err, *on, self.rcs_used_kg, thr0,
            sol.tgo_s - (t - sol.t_ref_s) if sol else math.nan,
            sol.t_cutoff_s if sol else math.nan, cut[0], cut[1],
            ull, fc.qbar_Pa, math.degrees(math.hypot(fc.alpha_rad, fc.beta_rad)), float(empty),
        ))  # fmt: skip

    def navigation_record(self) -> dict | None:
        """The INS/EKF's record (:meth:`~hylaunch.gnc.navigation.loop.NavigationLoop.record`);
        None when the flight software reads the true state."""
        return None if self.nav_loop is None else self.nav_loop.record()

    def history(self) -> dict[str, np.ndarray]:
        """The per-tick log of the autopilot as named columns (angles in degrees where the
        name says so, SI otherwise); ``mode`` is the phase kind."""
        if not self.log:
            return {k: np.zeros(0) for k in self.COLUMNS}
        rows = np.array(self.log, dtype=float)  # every column but the mode, one per row
        out = {}
        j = 0
        for k in self.COLUMNS:
            if k == "mode":
                out[k] = np.array(self.log_mode, dtype=object)
                continue
            a = rows[:, j].copy()
            j += 1
            if k.startswith(("vane", "attitude_error")):
                a = np.degrees(a)
            out[k] = a
        return out


__all__ = ["TickLog"]
