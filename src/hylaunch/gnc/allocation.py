"""Control allocation: the autopilot's moment demand split among the four jet vanes
(pitch, yaw, differential roll) and the RCS micro-thrusters, within every actuator's
limits, with the saturation and the moment available reported.

Vane layout and signs as in :mod:`hylaunch.vehicle.actuators`: to first order

    M_x = k_r (d0 + d1 - d2 - d3),   M_y = (k_p / 2) (d0 + d2),   M_z = (k_p / 2) (d1 + d3)

with k_p the moment of a pair per rad and k_r the roll moment of one vane per rad
(:func:`~hylaunch.vehicle.actuators.vane_effectiveness`). Written in modes, d0 = c_y + r,
d2 = c_y - r_y, d1 = c_z + r_z, d3 = c_z - r_z: the common modes c_y = M_y / k_p and
c_z = M_z / k_p and the differential modes with r_y + r_z = M_x / (2 k_r).

Priorities (a daisy chain with exact inversion inside each stage; J. M. Buffington &
D. F. Enns, J. Guidance Control Dyn. 19(6), 1996; W. C. Durham, K. A. Bordignon &
R. Beck, *Aircraft Control Allocation*, Wiley, 2017): pitch and yaw
first, from the common modes within the reachable deflection box of both vanes of each
pair (position stop, and the rate limit over one control period when the current
deflections are given); roll from the differential mode within what the common modes
left; what the vanes could not deliver goes to the RCS, clipped to its torque per axis
(roll always, pitch and yaw when ``rcs_pitch_yaw``). Without vanes in a jet (coast,
``vane_gains`` zero) everything goes to the RCS. An axis whose vane command was clipped
to the reachable box (stop or rate limit) is reported as clipped, even when the RCS made
up the difference.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class AllocationResult:
    """One allocation (body axes, SI).

    Attributes
    ----------
    deflections_rad : the four vane commands; rcs_torque_N_m : RCS per axis;
    demanded_N_m, achieved_N_m : moment asked and delivered (first-order model);
    available_N_m : largest moment per axis in the demanded direction, given the stage
        priorities and the limits; saturated : per axis, achieved short of demanded;
    clipped : per axis, the vanes' share of the demand was clipped to their reachable
        box (the unconstrained deflection lay beyond the stop or the rate limit)
    """

    deflections_rad: tuple[float, float, float, float]
    rcs_torque_N_m: tuple[float, float, float]
    demanded_N_m: tuple[float, float, float]
    achieved_N_m: tuple[float, float, float]
    available_N_m: tuple[float, float, float]
    saturated: tuple[bool, bool, bool]
    clipped: tuple[bool, bool, bool] = (False, False, False)


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else (hi if x > hi else x)


def vane_box(max_deflection_rad, max_rate_rad_s=None, current_rad=None, dt_s=None):
    """Reachable deflection interval per vane: the position stop, intersected with
    current +- rate dt when the current deflections and the period are given."""
    lim = max_deflection_rad
    if current_rad is None or dt_s is None or max_rate_rad_s is None:
        return [(-lim, lim)] * 4
    out = []
    for d in current_rad:
        lo, hi = max(-lim, d - max_rate_rad_s * dt_s), min(lim, d + max_rate_rad_s * dt_s)
        out.append((lo, hi) if lo <= hi else (hi, hi))
    return out


def allocate(
    moment_B,
    vane_gains: tuple[float, float],
    box,
    rcs_max_N_m=(0.0, 0.0, 0.0),
    rcs_pitch_yaw: bool = True,
    tol: float = 1e-9,
) -> AllocationResult:
    """Split a moment demand [N m] (body axes) among vanes and RCS (module docstring).

    Parameters
    ----------
    vane_gains : (k_p pair pitch/yaw moment per rad, k_r roll moment per vane per rad)
        [N m/rad]; (0, 0) when the vanes have no jet
    box : reachable (lo, hi) per vane [rad] (:func:`vane_box`)
    rcs_max_N_m : RCS torque per axis [N m] (zeros: no RCS)
    rcs_pitch_yaw : let the RCS help in pitch and yaw (otherwise roll only)
    tol : relative tolerance of the saturation flags
    """
    mx, my, mz = moment_B
    kp, kr = vane_gains
    # pair (0, 2) pitch, pair (1, 3) yaw: common mode c = (d_a + d_b) / 2 ranges over
    # half the sum of the two boxes (never empty, even with rate limits)
    pairs = ((box[0], box[2], my), (box[1], box[3], mz))
    common, avail_c, clip_c = [], [], []
    for (a_lo, a_hi), (b_lo, b_hi), m in pairs:
        lo, hi = 0.5 * (a_lo + b_lo), 0.5 * (a_hi + b_hi)
        if kp > 0.0:
            common.append(_clip(m / kp, lo, hi))
            avail_c.append(kp * (hi if m >= 0 else lo))
            clip_c.append(common[-1] != m / kp)
        else:
            common.append(0.0)
            avail_c.append(0.0)
            clip_c.append(False)
    cy, cz = common
    avail_y, avail_z = avail_c
    # differential mode of each pair, r = (d_a - d_b) / 2, given its common mode
    r_rng = []
    for ((a_lo, a_hi), (b_lo, b_hi), _), c in zip(pairs, common, strict=True):
        r_rng.append((max(a_lo - c, c - b_hi, -1e300), min(a_hi - c, c - b_lo, 1e300)))
    r0 = r1 = avail_x = 0.0
    clip_x = False
    if kr > 0.0:
        # roll = 2 k_r (r0 + r1): the total within the sum of the ranges, split evenly
        lo, hi = r_rng[0][0] + r_rng[1][0], r_rng[0][1] + r_rng[1][1]
        total = _clip(mx / (2.0 * kr), lo, hi)
        clip_x = total != mx / (2.0 * kr)
        r0 = _clip(0.5 * total, *r_rng[0])
        r1 = _clip(total - r0, *r_rng[1])
        r0 = _clip(total - r1, *r_rng[0])
        avail_x = 2.0 * kr * (hi if mx >= 0 else lo)
    d = (cy + r0, cz + r1, cy - r0, cz - r1)
    r = 0.5 * (r0 + r1)
    vx, vy, vz = 4.0 * kr * r, kp * cy, kp * cz

    def rest(m: float, v: float, cap: float) -> float:
        """What the RCS adds: the remainder, clipped; round-off remainders fire nothing."""
        e = m - v
        return 0.0 if abs(e) <= tol * max(abs(m), 1.0) else _clip(e, -cap, cap)

    tx = rest(mx, vx, rcs_max_N_m[0])
    if rcs_pitch_yaw:
        ty = rest(my, vy, rcs_max_N_m[1])
        tz = rest(mz, vz, rcs_max_N_m[2])
        ry, rz = rcs_max_N_m[1], rcs_max_N_m[2]
    else:
        ty = tz = ry = rz = 0.0
    ach = (vx + tx, vy + ty, vz + tz)
    sgn = [1.0 if m >= 0 else -1.0 for m in (mx, my, mz)]
    avail = (avail_x + sgn[0] * rcs_max_N_m[0], avail_y + sgn[1] * ry, avail_z + sgn[2] * rz)
    sat = tuple(abs(a - m) > tol * max(abs(m), 1.0) for a, m in zip(ach, (mx, my, mz), strict=True))
    clipped = (clip_x, clip_c[0], clip_c[1])
    return AllocationResult(d, (tx, ty, tz), (mx, my, mz), ach, avail, sat, clipped)


__all__ = ["AllocationResult", "allocate", "vane_box"]
