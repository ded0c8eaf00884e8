"""`hylaunch report DIR --out FILE`: --out is checked before anything is written; it can never
overwrite one of the flight's outputs (input checks, one line naming --out, exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sounding_rocket.toml"


@pytest.fixture(scope="module")
def flown(tmp_path_factory) -> Path:
    """The output folder of the sounding-rocket example (no figures: about a second)."""
    out = tmp_path_factory.mktemp("report") / "sr"
    assert main(["fly", str(EXAMPLE), "--out", str(out), "--no-plots"]) == 0
    return out


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("summary.json", "must name an .html file"),
        ("trajectory.csv", "must name an .html file"),
        (".", "is a folder"),
        ("missing/report.html", "does not exist"),
    ],
)
def test_bad_out_is_refused_and_nothing_changes(flown, capsys, name, words):
    """Input: --out onto summary.json (which the page is built from), another output, a
    folder or a file in a missing folder: one line naming --out, exit 2, the folder's files
    byte for byte as they were."""
    before = _snapshot(flown)
    target = flown / name
    assert main(["report", str(flown), "--out", str(target)]) == 2
    err = stderr_lines(capsys.readouterr().err)
    assert len(err) == 1 and err[0].startswith("error: --out = ") and words in err[0], err
    assert _snapshot(flown) == before


def test_rebuild_in_place_and_elsewhere(flown, tmp_path):
    """Regression: the default rebuilds DIR/report.html; an .html elsewhere leaves the folder
    as it was and holds the same page."""
    assert main(["report", str(flown)]) == 0
    before = _snapshot(flown)
    other = tmp_path / "copy.html"
    assert main(["report", str(flown), "--out", str(other)]) == 0
    assert _snapshot(flown) == before
    assert other.read_bytes() == (flown / "report.html").read_bytes()
