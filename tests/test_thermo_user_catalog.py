"""User propellant files: same schema as the built-in catalog, validated, usable through CEA.

Kinds: closed form (a user ethanol entry gives the stoichiometric O/F of C2H5OH + 3 O2, and
runs through CEA) and error paths (bad value, name clash, malformed file: exit 2, one line).
"""

from __future__ import annotations

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.thermo import catalog, rocket_point, stoichiometric_of
from hylaunch.units import ATM

ENTRY = """
[propellants.{name}]
role = "fuel"
phase = "liquid"
description = "ethanol, user entry"
storage_temperature_K = 298.15
storage_temperature_source = "room temperature"
density_kg_m3 = {density}
density_source = "789 kg/m3 at 20 C (CRC Handbook)"
cost_per_kg = 1.0
cost_estimate = true
cost_source = "estimate"
[[propellants.{name}.components]]
species = "C2H5OH(L)"
formula = {{ C = 2.0, H = 6.0, O = 1.0 }}
mass_fraction = 1.0
"""


@pytest.fixture(autouse=True)
def _fresh_user_catalog(monkeypatch):
    monkeypatch.setattr(catalog, "_user", {})
    monkeypatch.setattr(catalog, "_user_sources", set())
    monkeypatch.delenv(catalog.USER_CATALOG_ENV, raising=False)


def _write(tmp_path, name="my-ethanol", density=789.0):
    p = tmp_path / "extra.toml"
    p.write_text(ENTRY.format(name=name, density=density))
    return p


def test_user_entry_through_env_and_cli(tmp_path, monkeypatch, capsys):
    path = _write(tmp_path)
    monkeypatch.setenv(catalog.USER_CATALOG_ENV, str(path))
    assert "my-ethanol" in catalog.propellant_names("fuel")
    w = catalog.ATOMIC_WEIGHT_G_MOL
    of_st = 3 * 2 * w["O"] / (2 * w["C"] + 6 * w["H"] + w["O"])  # C2H5OH + 3 O2 -> 2 CO2 + 3 H2O
    assert stoichiometric_of("my-ethanol", "lox") == pytest.approx(of_st, rel=1e-12)
    r = rocket_point("my-ethanol", "lox", 1.5, 50 * ATM)
    assert r.fuel == "my-ethanol" and r.tc_K > 3000.0  # LOX/ethanol near O/F 1.5: about 3.3 kK
    monkeypatch.setattr(catalog, "_user", {})
    monkeypatch.setattr(catalog, "_user_sources", set())
    monkeypatch.delenv(catalog.USER_CATALOG_ENV)
    code = main(
        [
            "thermo",
            "--catalog",
            str(path),
            "point",
            "--fuel",
            "my-ethanol",
            "--of",
            "1.5",
            "--pc",
            "50 atm",
            "--json",
        ]
    )
    assert code == 0 and '"tc_K"' in capsys.readouterr().out


@pytest.mark.parametrize(
    ("name", "density", "message"),
    [
        ("my-ethanol", -5.0, "propellants.my-ethanol.density_kg_m3 = -5.0 kg/m^3: must be > 0"),
        ("lox", 789.0, "propellants.lox = 'lox': name already in the built-in catalog"),
    ],
)
def test_bad_user_file_exits_2(tmp_path, capsys, name, density, message):
    path = _write(tmp_path, name, density)
    code = main(["thermo", "--catalog", str(path), "point"])
    err = capsys.readouterr().err
    assert code == 2 and len(stderr_lines(err)) == 1 and message in err


def test_malformed_user_file(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text("[propellants.x\nrole = ")
    assert main(["thermo", "--catalog", str(p), "point"]) == 2
    assert "malformed TOML" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("species", "message"),
    [
        ("XYZ(L)", "components[0].species = 'XYZ(L)': not a species of NASA CEA's thermo library"),
        ("", "components[0].species = '': string should have at least 1 character"),
    ],
)
def test_user_species_checked_before_cea(tmp_path, capsys, species, message):
    """Input: a species CEA does not know, or an empty one, is one line naming the key
    (before: CEA's CEA_INVALID_SIZE / 'Reactant name must be a non-empty str' traceback)."""
    p = tmp_path / "user.toml"
    p.write_text(ENTRY.format(name="my-ethanol", density=789.0).replace("C2H5OH(L)", species))
    code = main(["thermo", "--catalog", str(p), "point"])
    err = capsys.readouterr().err
    assert code == 2 and len(stderr_lines(err)) == 1 and message in err
