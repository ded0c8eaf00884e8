"""The 400 km variant family's writer (hylaunch.studies.variant.ship)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hylaunch.cases.launcher import load_launcher
from hylaunch.studies.variant import VariantSpec, ship

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
IDEAL = EXAMPLES / "missions" / "seed_launcher_400km_scaled_ideal.toml"


def _body(text: str) -> str:
    """The file from its ``kind`` line on (the provenance header dropped)."""
    return text[text.index('kind = "launcher"') :]


def test_ship_writes_the_shipped_ideal_loop_file(tmp_path):
    """Regression: ship() of the s = 0.39 member with the shipped ideal-loop file's program
    writes ``missions/seed_launcher_400km_scaled_ideal.toml`` whose body (site, sequence, program,
    fins scaled by s^(1/3), stages) is the shipped file's byte for byte, its motors
    ``motors/seed400_s039_stageK.toml`` beside ``missions/`` (the family's actuator file's
    ``seed400_stageK`` are not touched); the stage-1 solid motor is the shipped file's and
    the loaded stacks weigh the same (1e-9 kg: the same numbers, read twice)."""
    path = ship(VariantSpec(0.39), IDEAL.read_text(encoding="utf-8"), tmp_path, 68.0, 1665.0)
    assert path == tmp_path / "missions" / "seed_launcher_400km_scaled_ideal.toml"
    assert _body(path.read_text(encoding="utf-8")) == _body(IDEAL.read_text(encoding="utf-8"))
    written = sorted(p.name for p in (tmp_path / "motors").iterdir())
    assert written == [f"seed400_s039_stage{k}.toml" for k in (1, 2, 3)]
    stage1 = "seed400_s039_stage1.toml"
    assert (tmp_path / "motors" / stage1).read_text() == (EXAMPLES / "motors" / stage1).read_text()
    mass = load_launcher(path).stack.liftoff_mass_kg
    assert mass == pytest.approx(load_launcher(IDEAL).stack.liftoff_mass_kg, abs=1e-9)
