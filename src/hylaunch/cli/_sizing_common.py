"""Helpers shared by ``hylaunch size`` and ``hylaunch trade``: the --out check and the
reading of a previous sizing's summary.toml (its design and calibrated ascent losses), kept
apart so that neither command imports the other."""

from __future__ import annotations

from pathlib import Path


def check_out(out: Path) -> None:
    """--out must be a writable folder or creatable as one
    (:func:`hylaunch.cli.options.output_folder`)."""
    from hylaunch.cli.options import output_folder

    output_folder(out)


def read_start(path: Path) -> list[dict] | None:
    """Per-stage design values (SI) of a ``hylaunch size`` summary.toml ([[stage]]), or None."""
    from hylaunch.io.config import read_toml

    st = read_toml(path, "--losses").get("stage")
    if not isinstance(st, list):
        return None
    out = []
    for d in st:
        if not isinstance(d, dict):
            return None
        v = {k: float(d[k]) for k in ("propellant_kg", "burn_time_s", "expansion_ratio", "of")
             if isinstance(d.get(k), int | float)}  # fmt: skip
        if isinstance(d.get("pc_bar"), int | float):
            v["pc_Pa"] = float(d["pc_bar"]) * 1e5
        out.append(v)
    return out


def read_losses(path: Path):
    """The [losses] table of a ``hylaunch size`` summary.toml as a LossModel."""
    from hylaunch.errors import ConfigError
    from hylaunch.io.config import read_toml
    from hylaunch.studies.sizing.model import LossModel

    d = read_toml(path, "--losses")
    t = d.get("losses")
    keys = ("gravity_m_s2", "other_m_s", "stage1_p_amb_eff_Pa")
    if not isinstance(t, dict) or any(k not in t for k in keys):
        raise ConfigError("--losses", str(path), "a summary.toml of hylaunch size ([losses])")
    g = t["gravity_m_s2"]
    if not isinstance(g, list) or not all(isinstance(v, int | float) for v in g):
        raise ConfigError("--losses: losses.gravity_m_s2", g, "a list of numbers", "m/s^2")
    upper = {}
    keys_up = ("upper_p_amb_eff_Pa", "upper_ignition_s", "upper_ignition_alt_m",
               "upper_ignition_v_m_s")  # fmt: skip
    for k in keys_up:  # absent in older summaries
        u = t.get(k, [])
        if not isinstance(u, list) or not all(isinstance(v, int | float) for v in u):
            raise ConfigError(f"--losses: losses.{k}", u, "a list of numbers")
        upper[k] = tuple(float(v) for v in u)
    for k in keys_up[1:]:
        if len(upper[k]) not in (0, len(upper["upper_p_amb_eff_Pa"])):
            raise ConfigError(f"--losses: losses.{k}", list(upper[k]),
                              "one value per entry of upper_p_amb_eff_Pa")  # fmt: skip
    return LossModel(
        tuple(float(v) for v in g),
        float(t["other_m_s"]),
        float(t["stage1_p_amb_eff_Pa"]),
        f"{t.get('calibrated_on', 'calibration')} of {path.parent.name or path.name}",
        **upper,
    )


def read_guidance(path: Path) -> dict | None:
    """The ascent program of a previous sizing: the ``[guidance]`` table its summary.toml
    records, else that of the single ``*_launcher.toml`` beside it; None without one."""
    from hylaunch.io.config import read_toml

    g = read_toml(path, "--losses").get("guidance")
    if isinstance(g, dict):
        return g
    files = sorted(Path(path).parent.glob("*_launcher.toml"))
    if len(files) != 1:
        return None
    g = read_toml(files[0], "--losses").get("guidance")
    return g if isinstance(g, dict) else None
