"""Outcome of one dispersed flight, by class.

A launcher file is classified by :func:`hylaunch.analysis.outcome.classify_launcher`, the
same classification ``hylaunch fly`` reports (``orbit`` on target, ``off_target_orbit``,
``constraints_violated``, ``low_orbit``, ``suborbital``; for a mission that ends at the
cutoff, ``transfer_on_target`` and ``off_target_transfer``; for a suborbital mission
``nominal`` or ``failure``), judged against the tolerances of the dispersion file's
``[outcome]`` instead of the flight file's ``mission.*_tolerance_*``.

The success of a campaign that ends at the cutoff is ``transfer_on_target``
(:func:`success_classes`).

A sounding rocket and a rigid body: ``nominal`` when the flight ran its course, else
``failure``. Any flight whose input is out of range (a draw the flight file's validation
refuses) or whose integration fails is ``failure`` with the error class and message.
"""

from __future__ import annotations

from hylaunch.analysis.outcome import (
    BOUND_CLASSES,
    ORBIT_CLASSES,
    TRANSFER_CLASSES,
    classify_launcher,
    target_of,
)
from hylaunch.studies.montecarlo.dispersions import OutcomeConfig

SUCCESS = {"launcher": ("orbit",), "sounding_rocket": ("nominal",), "rigid_body": ("nominal",)}


def success_classes(kind: str, mode: str = "orbit", circularise: bool = True) -> tuple[str, ...]:
    """The outcome classes counted as a success for a file kind (and launcher mode; a launcher
    mission without circularisation ends at cutoff: ``transfer_on_target``)."""
    if kind == "launcher" and mode == "suborbital":
        return ("nominal",)
    if kind == "launcher" and not circularise:
        return ("transfer_on_target",)
    return SUCCESS[kind]


def launcher_outcome(summary: dict, mission, tol: OutcomeConfig) -> tuple[str, str]:
    """(class, detail) of a flown launcher from its summary and mission config.

    Parameters
    ----------
    summary : the flight's summary (``perigee_km``, ``apogee_km``, ``inclination_deg``,
        ``viable_orbit``, ``osculating_orbit_viable``, ``orbit_class``, ``aborted``, ...)
    mission : the validated ``[mission]`` section (target altitude [m], inclination [deg])
    tol : tolerances of an orbit on target (the dispersion file's ``[outcome]``)
    """
    return classify_launcher(summary, target_of(mission, tol))


__all__ = [
    "BOUND_CLASSES",
    "ORBIT_CLASSES",
    "SUCCESS",
    "TRANSFER_CLASSES",
    "launcher_outcome",
    "success_classes",
]
