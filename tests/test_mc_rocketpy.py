"""Published case (independent simulator): RocketPy's MonteCarlo and hylaunch's campaign on
the same sounding rocket with the same dispersions; the mean and the spread of the apogee
agree within their sampling errors.

The rocket is examples/sounding_rocket.toml over RocketPy's flat, non-rotating Earth with
Somigliana gravity (``planet = "flat"``, ``gravity = "somigliana"``; there the two codes'
nominal apogees agree to 1e-4, tests/test_rocketpy_comparison.py), with the example's Cd
table given as both power-on and power-off drag so that each can be scaled by its own
factor, as RocketPy's ``power_on_drag_factor`` and ``power_off_drag_factor`` are. The
dispersions are the ones both codes can express, all normal and independent: rocket dry
mass, motor dry mass, total impulse (thrust scale, propellant mass kept), the two drag
factors, rail elevation and azimuth.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "sounding_rocket.toml"

#: (hylaunch key, apply, std) of the shared dispersions; RocketPy's in rocketpy_monte_carlo
SPREADS = (
    ("mass.dry_mass_kg", "value", 0.3),
    ("motor.dry_mass_kg", "value", 0.05),
    ("motor.thrust_curve:thrust_scale", "value", 0.02),
    ("aero.power_on.cd_mach[*][1]", "scale", 0.05),
    ("aero.power_off.cd_mach[*][1]", "scale", 0.05),
    ("launch.inclination_deg", "value", 0.5),
    ("launch.heading_deg", "value", 2.0),
)


def comparison_files(folder: Path) -> tuple[Path, Path]:
    """Write the comparison's flight file and dispersion file into ``folder``."""
    from hylaunch.io.config import read_toml
    from hylaunch.studies.montecarlo.dispersions import toml_text

    data = read_toml(EXAMPLE)
    cd = data["aero"].pop("cd_mach")
    data["aero"].pop("drag", None)
    data["aero"]["power_on"] = {"cd_mach": cd}
    data["aero"]["power_off"] = {"cd_mach": cd}
    data["environment"] = {"planet": "flat", "gravity": "somigliana", "atmosphere": "us76"}
    data["motor"]["thrust_curve"] = str(EXAMPLE.parent / data["motor"]["thrust_curve"])
    data["simulation"]["stop_at_apogee"] = True
    flight = folder / "rocket_flat.toml"
    flight.write_text(toml_text(data), encoding="utf-8")
    disp = folder / "dispersions.toml"
    disp.write_text(
        "".join(
            f'[[dispersion]]\nkey = "{k}"\ndistribution = "normal"\napply = "{a}"\nstd = {s}\n\n'
            for k, a, s in SPREADS
        ),
        encoding="utf-8",
    )
    return flight, disp


def rocketpy_monte_carlo(flight_path: Path, n: int, folder: Path, seed: int = 1,
                         n_workers: int = 1):  # fmt: skip
    """RocketPy MonteCarlo of the comparison rocket -> apogees above the site [m].

    ``n_workers`` >= 2 runs RocketPy's own parallel mode (``simulate(parallel=True,
    n_workers=...)``, processes of the ``multiprocess`` package); each of its workers then
    reseeds the models from a fresh ``numpy.random.SeedSequence()`` (RocketPy 1.13), so a
    parallel campaign is not reproducible and ``seed`` only fixes a serial one."""
    from rocketpy import MonteCarlo, StochasticEnvironment, StochasticFlight, StochasticRocket
    from rocketpy.stochastic import (
        StochasticGenericMotor,
        StochasticNoseCone,
        StochasticTrapezoidalFins,
    )

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from hylaunch.cases.sounding_rocket import load_sounding_rocket
    from rocketpy_bridge import rocketpy_environment, rocketpy_flight, rocketpy_rocket

    case = load_sounding_rocket(flight_path)
    cfg = case.config
    env = rocketpy_environment(case)
    rocket = rocketpy_rocket(case)
    nominal = rocketpy_flight(case, rocket, env, terminate_on_apogee=True)
    impulse = case.model.motor.curve.total_impulse_Ns
    s_motor = StochasticGenericMotor(
        rocket.motor,
        dry_mass=(cfg.motor.dry_mass_kg, 0.05),
        total_impulse=(impulse, 0.02 * impulse),
    )
    s_rocket = StochasticRocket(
        rocket, mass=(cfg.mass.dry_mass_kg, 0.3),
        power_off_drag_factor=(1.0, 0.05), power_on_drag_factor=(1.0, 0.05),
    )  # fmt: skip
    # positions as one-item lists: a bare number is read by RocketPy as a standard deviation
    s_rocket.add_motor(s_motor, position=[cfg.motor.nozzle_exit_station_m])
    for surface, position in rocket.aerodynamic_surfaces:  # fixed geometry, wrapped
        if type(surface).__name__ == "NoseCone":
            s_rocket.add_nose(StochasticNoseCone(surface), position=[position.z])
        else:
            s_rocket.add_trapezoidal_fins(StochasticTrapezoidalFins(surface), position=[position.z])
    s_env = StochasticEnvironment(env)
    s_flight = StochasticFlight(
        nominal, inclination=(cfg.launch.inclination_deg, 0.5),
        heading=(cfg.launch.heading_deg, 2.0), terminate_on_apogee=True,
    )  # fmt: skip
    for k, model in enumerate((s_env, s_rocket, s_flight)):
        model._set_stochastic(seed + k)
    mc = MonteCarlo(str(folder / "rocketpy_mc"), s_env, s_rocket, s_flight,
                    export_list=["apogee", "apogee_time"])  # fmt: skip
    parallel = {"parallel": True, "n_workers": n_workers} if n_workers > 1 else {}
    mc.simulate(number_of_simulations=n, append=False, include_function_data=False, **parallel)
    return np.asarray(mc.results["apogee"], dtype=float) - env.elevation


def hylaunch_monte_carlo(flight_path: Path, disp: Path, n: int, folder: Path, seed: int = 1):
    """hylaunch's campaign of the comparison rocket -> apogees above the site [m]."""
    import pyarrow.parquet as pq

    from hylaunch.studies.montecarlo.runner import run_campaign

    res = run_campaign(flight_path, disp, n, folder / "hylaunch_mc", seed=seed, workers=2,
                       progress=False)  # fmt: skip
    t = pq.read_table(res.table_path).to_pandas()
    assert (t["outcome"] == "nominal").all()
    return t["apogee_agl_m"].to_numpy()


@pytest.mark.slow
def test_apogee_mean_and_spread_agree_with_rocketpy_monte_carlo(tmp_path):
    """N = 150 flights each. Tolerance 4.5 standard errors of the difference: means
    sqrt(s1^2 / n1 + s2^2 / n2); standard deviations sqrt(s1^2 / 2n1 + s2^2 / 2n2) (normal
    samples). The nominal apogees differ by 1e-4 (0.3 m), far inside these bounds (tens of
    metres at this N)."""
    pytest.importorskip("rocketpy")
    n = 150
    flight, disp = comparison_files(tmp_path)
    ours = hylaunch_monte_carlo(flight, disp, n, tmp_path)
    theirs = rocketpy_monte_carlo(flight, n, tmp_path)
    assert theirs.size == n
    m1, m2, s1, s2 = ours.mean(), theirs.mean(), ours.std(ddof=1), theirs.std(ddof=1)
    print(f"apogee AGL: hylaunch {m1:.1f} +- {s1:.1f} m, RocketPy {m2:.1f} +- {s2:.1f} m (n={n})")
    se_mean = math.sqrt(s1**2 / n + s2**2 / n)
    se_std = math.sqrt(s1**2 / (2 * n) + s2**2 / (2 * n))
    assert abs(m1 - m2) < 4.5 * se_mean
    assert abs(s1 - s2) < 4.5 * se_std
    assert s1 > 0.02 * m1  # the dispersions do spread the apogee (a few per cent)
