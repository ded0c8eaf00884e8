"""The flight software's figures (:func:`hylaunch.report.launcher_plots.plot_gnc`): the four
jet vanes are all drawn and a pair's two vanes stay distinguishable when they coincide."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from hylaunch.report import launcher_plots


def _result(n: int = 50):
    """A flight-software log whose vane pairs coincide: no roll demand, so with the
    allocation's modes d0 = c_y + r, d2 = c_y - r (and d1, d3 with c_z) d0 = d2 and d1 = d3."""
    t = np.linspace(0.0, 10.0, n)
    c_y, c_z = np.radians(5.0) * np.sin(t), np.radians(2.0) * np.cos(t)
    log = {"t_s": t, "sat_pitch": np.zeros(n), "sat_yaw": np.zeros(n)}
    for i, c in enumerate((c_y, c_z, c_y, c_z)):
        log[f"vane{i}_deg"] = np.degrees(c)
    for k in ("moment_demanded_y_N_m", "moment_available_y_N_m", "moment_demanded_z_N_m",
              "guidance_tgo_s", "guidance_cutoff_alt_m", "rcs_propellant_used_kg",
              *(f"attitude_error_{a}_deg" for a in "xyz")):  # fmt: skip
        log[k] = np.ones(n)
    traj = SimpleNamespace(t_s=t, thrust_N=np.full(n, 1.0e4), events=[])
    return SimpleNamespace(traj=traj, gnc_log=log)


def test_vanes_drawn_by_pair_and_distinguishable(tmp_path, monkeypatch):
    # Invariant: all four vanes are drawn, each once, labelled with its pair; two series
    # equal at every sample (a pair without roll demand) differ in colour and line style.
    calls = []

    def record(traj, series, ylabel, title, path, **kw):
        calls.append((series, path))
        return path

    monkeypatch.setattr("hylaunch.report.figures_launcher.time_figure", record)
    result = _result()
    launcher_plots.plot_gnc(result, tmp_path, "test")
    series = next(s for s, p in calls if p.name == "gnc_vanes.png")
    log = result.gnc_log
    drawn = [next(i for i in range(4) if y is log[f"vane{i}_deg"]) for y, _, _ in series]
    assert sorted(drawn) == [0, 1, 2, 3]
    by_vane = dict(zip(drawn, series, strict=True))
    for a, b, pair in ((0, 2, "pitch"), (1, 3, "yaw")):
        (ya, la, sa), (yb, lb, sb) = by_vane[a], by_vane[b]
        np.testing.assert_array_equal(ya, yb)  # they coincide in this log
        assert pair in la and pair in lb and f"vane {a}" in la and f"vane {b}" in lb
        assert sa.get("color") != sb.get("color")
        assert sa.get("ls", "-") != sb.get("ls", "-")


def test_vanes_figure_is_written(tmp_path):
    # Regression: the real figure is written (a PNG file) from such a log.
    paths = launcher_plots.plot_gnc(_result(), tmp_path, "test")
    vanes = tmp_path / "gnc_vanes.png"
    assert vanes in [type(vanes)(p) for p in paths]
    assert vanes.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
