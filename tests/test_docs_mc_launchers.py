"""Checks of the helpers of the launcher-campaign docs generator (tools/docs_studies.py,
``mc_launchers``) on synthetic runs tables: no flight is flown."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import docs_studies as ds  # noqa: E402


def _table(rows):
    cols = ["run", "perigee_km", "apogee_km", "inclination_deg", "outcome", "outcome_detail",
            "error_class", "error_message"]  # fmt: skip
    return pd.DataFrame(rows, columns=cols)


def _synthetic():
    nan = float("nan")
    return _table([
        [3, 395.0, 405.0, 45.0, "orbit", "", "", ""],
        [0, 398.0, 402.0, 45.2, "orbit", "", "", ""],
        [1, nan, nan, nan, "failure", "", "SimulationError", "step below the minimum"],
        [2, 380.0, 401.0, 45.1, "off_target_orbit", "perigee 380.0 km: 20 km below", "", ""],
        [4, 401.0, 399.0, 44.9, "orbit", "", "", ""],
        [5, nan, nan, nan, "suborbital", "apogee 90 km", "", ""],
    ])  # fmt: skip


def test_spread_is_over_the_runs_on_target_only():
    """Closed form: the mean and the sample standard deviation (ddof = 1) of the three
    runs classed ``orbit``, by hand; the off-target and failed runs are left out."""
    s = ds.launcher_campaign_summary(_synthetic(), ("orbit",))
    assert s["n"] == 6 and s["successes"] == 3
    pe = [395.0, 398.0, 401.0]
    m = sum(pe) / 3
    sd = math.sqrt(sum((x - m) ** 2 for x in pe) / 2)  # 3.0 km
    m_p, sd_p, k_p = s["spread"]["perigee_km"]
    # rounding of a three-term sum and a square root: a few ulp
    assert (
        k_p == 3 and math.isclose(m_p, m, rel_tol=1e-15) and math.isclose(sd_p, sd, rel_tol=1e-14)
    )
    m_i, sd_i, k = s["spread"]["inclination_deg"]
    assert k == 3 and math.isclose(m_i, 45.033333333333333, rel_tol=1e-15)
    assert math.isclose(sd_i, float(np.std([45.0, 45.2, 44.9], ddof=1)), rel_tol=1e-14)
    assert s["outcomes"] == {"orbit": 3, "failure": 1, "off_target_orbit": 1, "suborbital": 1}


def test_misses_in_run_order_with_message_or_detail():
    """Regression: the runs off target come in run order, a failure with its error class
    and message, any other class with its detail, at most ``first`` of them."""
    s = ds.launcher_campaign_summary(_synthetic(), ("orbit",), first=2)
    assert s["misses"] == [
        (1, "failure", "SimulationError", "step below the minimum"),
        (2, "off_target_orbit", "-", "perigee 380.0 km: 20 km below"),
    ]


def test_no_run_on_target_gives_nan_spread():
    """Invariant: with no run on target the spread is NaN with a count of 0 (never an
    error): the table still shows the campaign."""
    s = ds.launcher_campaign_summary(_synthetic(), ("transfer_on_target",))
    assert s["successes"] == 0
    m, sd, k = s["spread"]["apogee_km"]
    assert k == 0 and math.isnan(m) and math.isnan(sd)
    assert len(s["misses"]) == 3


def test_insertion_plot_is_written(tmp_path):
    """Regression: the scatter of two synthetic campaigns is a PNG file."""
    path = tmp_path / "scatter.png"
    ds._insertion_plot([_synthetic(), _synthetic()], ["a", "b"], path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_campaign_size_is_the_constant_quoted():
    """Regression: the generator's N is the issue's 1000 flights per launcher campaign,
    over the two shipped launcher files and their dispersion files."""
    assert ds.MC_LAUNCHERS_N == 1000
    for file, disp, _ in ds.MC_LAUNCHERS:
        assert (ROOT / file).is_file() and (ROOT / disp).is_file()
