"""Outcome of a launcher flight against its target: the one classification used by
``hylaunch fly`` (summary, exit code), the report and the Monte Carlo.

An orbital mission (``mission.mode = "orbit"``) that circularises is judged on the orbit at
insertion (:func:`hylaunch.analysis.launcher.analyse_mission`):

- ``orbit``: a viable orbit (osculating perigee above 150 km, every acceptance criterion met)
  whose perigee and apogee are within their tolerances of the target altitude and whose
  inclination is within its tolerance of the target: the orbit is on target;
- ``off_target_orbit``: a viable orbit outside those tolerances;
- ``constraints_violated``: an osculating orbit above 150 km with an acceptance criterion
  violated (near-orbital coast below the entry interface, payload heating, q alpha);
- ``low_orbit``: bound, perigee above the surface but below 150 km;
- ``suborbital``: perigee below the surface (or unbound and falling back).

A mission that ends at the last stage's cutoff (``mission.circularise = false``: the flight
stops on the transfer orbit, without the coast to apoapsis and the circularisation) is judged
on the transfer orbit that cutoff was aiming for: the guidance targets a cutoff on an orbit
whose apoapsis is ``mission.target_altitude_m`` (:mod:`hylaunch.mission.runner`,
:mod:`hylaunch.mission.closed_loop`):

- ``transfer_on_target``: apogee within its tolerance of the target altitude, perigee above
  the entry interface (121.92 km, 400,000 ft:
  :data:`hylaunch.analysis.constraints.ENTRY_INTERFACE_ALT_M`; the coast to apoapsis stays at
  or above the perigee), inclination within its tolerance, and no criterion violated;
- ``off_target_transfer``: perigee above the entry interface, criteria met, but the apogee
  (or an unbound orbit) or the inclination outside its tolerance;
- ``constraints_violated``, ``low_orbit`` and ``suborbital`` as above, with the perigee
  judged against the entry interface instead of 150 km.

A suborbital mission (``mode = "suborbital"``): ``nominal`` when the flight ran its planned
sequence with its criteria met, else ``failure``; a flight that ended early (no lift-off, an
impact during a burn or a coast) is ``failure`` for every mode.

The mission is achieved for the classes of :data:`ACHIEVED` only. The tolerances come from
the flight file (``mission.perigee_tolerance_km``, ``mission.apogee_tolerance_km``,
``mission.inclination_tolerance_deg``) for ``hylaunch fly`` and from the dispersion file's
``[outcome]`` for a Monte Carlo campaign.
"""

from __future__ import annotations

from dataclasses import dataclass

from hylaunch.analysis.constraints import ENTRY_INTERFACE_ALT_M

ORBIT_CLASSES = ("orbit", "off_target_orbit", "constraints_violated", "low_orbit", "suborbital")
#: classes of a mission that ends at the cutoff on the transfer orbit (module docstring)
TRANSFER_CLASSES = ("transfer_on_target", "off_target_transfer")
#: classes of a flight that reached a bound orbit
BOUND_CLASSES = (*ORBIT_CLASSES[:4], *TRANSFER_CLASSES)
#: classes in which a launcher did what its mission asks
ACHIEVED = ("orbit", "transfer_on_target", "nominal")

#: default tolerances of an orbit on target [km, km, deg]: the acceptance of the closed-loop
#: guidance's tests and robustness table (docs/guidance.md, docs/gnc_loop.md)
DEFAULT_PERIGEE_TOLERANCE_KM = 5.0
DEFAULT_APOGEE_TOLERANCE_KM = 5.0
DEFAULT_INCLINATION_TOLERANCE_DEG = 0.05


@dataclass(frozen=True)
class OrbitTarget:
    """What a launcher mission asks for and how close is on target.

    Parameters
    ----------
    altitude_m : target altitude [m] (circular orbit, or the transfer apoapsis); None: no
        altitude to check
    inclination_deg : target inclination [deg]; None (a mission given by azimuth): not checked
    perigee_tolerance_km, apogee_tolerance_km : allowed |perigee - target|, |apogee - target|
        [km]
    inclination_tolerance_deg : allowed |inclination - target| [deg]
    mode : ``"orbit"`` or ``"suborbital"``
    circularise : False: the mission ends at the cutoff on the transfer orbit
    """

    altitude_m: float | None
    inclination_deg: float | None
    perigee_tolerance_km: float = DEFAULT_PERIGEE_TOLERANCE_KM
    apogee_tolerance_km: float = DEFAULT_APOGEE_TOLERANCE_KM
    inclination_tolerance_deg: float = DEFAULT_INCLINATION_TOLERANCE_DEG
    mode: str = "orbit"
    circularise: bool = True


def target_of(mission, tolerances=None) -> OrbitTarget:
    """The :class:`OrbitTarget` of a validated ``[mission]`` section; ``tolerances`` (an
    object with ``perigee_tolerance_km``, ``apogee_tolerance_km`` and
    ``inclination_tolerance_deg``, e.g. a dispersion file's ``[outcome]``) replaces the
    mission's own tolerances."""
    tol = mission if tolerances is None else tolerances
    mode = getattr(mission, "mode", "orbit")
    return OrbitTarget(
        altitude_m=None if mode == "suborbital" else getattr(mission, "target_altitude_m", None),
        inclination_deg=getattr(mission, "inclination_deg", None),
        perigee_tolerance_km=getattr(tol, "perigee_tolerance_km", DEFAULT_PERIGEE_TOLERANCE_KM),
        apogee_tolerance_km=getattr(tol, "apogee_tolerance_km", DEFAULT_APOGEE_TOLERANCE_KM),
        inclination_tolerance_deg=getattr(
            tol, "inclination_tolerance_deg", DEFAULT_INCLINATION_TOLERANCE_DEG
        ),
        mode=mode,
        circularise=bool(getattr(mission, "circularise", True)),
    )


def off_target(summary: dict, target: OrbitTarget, perigee: bool = True) -> list[str]:
    """The insertion errors outside their tolerances, in words (``"apogee +1918.4 km outside
    5 km"``; the perigee only if ``perigee``); empty when on target."""
    off = []
    if target.altitude_m is not None:
        target_km = target.altitude_m / 1e3
        if perigee:
            dp = summary["perigee_km"] - target_km
            if abs(dp) > target.perigee_tolerance_km:
                off.append(f"perigee {dp:+.1f} km outside {target.perigee_tolerance_km:g} km")
        apo = summary.get("apogee_km")
        if apo is None:
            off.append("apogee unbound (hyperbolic orbit)")
        else:
            da = apo - target_km
            if abs(da) > target.apogee_tolerance_km:
                off.append(f"apogee {da:+.1f} km outside {target.apogee_tolerance_km:g} km")
    if target.inclination_deg is not None:
        di = summary["inclination_deg"] - target.inclination_deg
        if abs(di) > target.inclination_tolerance_deg:
            off.append(
                f"inclination {di:+.3f} deg outside {target.inclination_tolerance_deg:g} deg"
            )
    return off


def _orbit_words(summary: dict) -> str:
    """``perigee 402.7 km, apogee 404.3 km, i = 45.001 deg`` (the parts the summary has)."""
    words = []
    if summary.get("perigee_km") is not None:
        words.append(f"perigee {summary['perigee_km']:.1f} km")
        apo = summary.get("apogee_km")
        words.append("apogee unbound" if apo is None else f"apogee {apo:.1f} km")
    if summary.get("inclination_deg") is not None:
        words.append(f"i = {summary['inclination_deg']:.3f} deg")
    return ", ".join(words) or str(summary.get("orbit_class", ""))


def transfer_outcome(summary: dict, target: OrbitTarget) -> tuple[str, str]:
    """(class, words) of a mission that ends at the cutoff on the transfer orbit (module
    docstring): the osculating orbit at cutoff against the target apoapsis."""
    perigee_km = summary.get("perigee_km")
    if perigee_km is None or perigee_km <= 0.0:
        return (
            "suborbital",
            "suborbital: the transfer orbit at cutoff has its perigee below the surface",
        )
    words = f"transfer orbit at cutoff: {_orbit_words(summary)}"
    ei_km = ENTRY_INTERFACE_ALT_M / 1e3
    if perigee_km <= ei_km:
        return "low_orbit", f"{words} (perigee below the entry interface {ei_km:.2f} km)"
    bad = summary.get("constraint_violations") or []
    if bad:
        return "constraints_violated", f"{words}; constraints violated: {'; '.join(bad)}"
    off = off_target(summary, target, perigee=False)
    if off:
        return "off_target_transfer", f"{words}; off target: " + ", ".join(off)
    return "transfer_on_target", f"{words}; on target"


def classify_launcher(summary: dict, target: OrbitTarget) -> tuple[str, str]:
    """(class, words) of a flown launcher from its analysed summary (module docstring).

    Parameters
    ----------
    summary : the flight's analysis (``perigee_km``, ``apogee_km``, ``inclination_deg``,
        ``viable_orbit``, ``osculating_orbit_viable``, ``orbit_class``,
        ``constraint_violations``, ``aborted``)
    target : the mission's target and tolerances
    """
    bad = summary.get("constraint_violations") or []
    if summary.get("aborted"):
        return "failure", str(summary["aborted"])
    if target.mode == "suborbital":
        if bad:
            return "failure", f"suborbital flight, criteria violated: {'; '.join(bad)}"
        return "nominal", "suborbital flight as planned"
    if not target.circularise:
        return transfer_outcome(summary, target)
    cls = str(summary.get("orbit_class", ""))
    if summary.get("viable_orbit"):
        off = off_target(summary, target, perigee=True)
        if off:
            return "off_target_orbit", "orbit reached, off target: " + ", ".join(off)
        if target.altitude_m is None and target.inclination_deg is None:
            return "orbit", f"orbit reached (no target given): {_orbit_words(summary)}"
        return "orbit", f"on target: {_orbit_words(summary)}"
    if summary.get("osculating_orbit_viable"):
        return "constraints_violated", (
            f"orbit reached, constraints violated: {'; '.join(bad)} ({_orbit_words(summary)})"
        )
    if cls.startswith("low orbit"):
        return "low_orbit", f"orbit not reached: low orbit ({_orbit_words(summary)})"
    return "suborbital", "orbit not reached: suborbital"


def launcher_outcome_keys(summary: dict, target: OrbitTarget) -> dict:
    """The summary keys of the outcome: ``mission_achieved`` (the class is in
    :data:`ACHIEVED`: for an orbit, on target), ``outcome_class`` and ``outcome`` (words),
    and the ``target_*`` tolerances the orbit was judged against."""
    cls, words = classify_launcher(summary, target)
    return {
        "mission_achieved": cls in ACHIEVED,
        "outcome_class": cls,
        "outcome": words,
        "target_altitude_km": None if target.altitude_m is None else target.altitude_m / 1e3,
        "target_inclination_deg": target.inclination_deg,
        "target_perigee_tolerance_km": target.perigee_tolerance_km,
        "target_apogee_tolerance_km": target.apogee_tolerance_km,
        "target_inclination_tolerance_deg": target.inclination_tolerance_deg,
    }
