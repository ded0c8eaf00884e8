"""`hylaunch mc` refuses out-of-range counts and an --out that is a file before any work: one
line naming the option, the value and its range, exit 2, nothing written (input checks)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hylaunch.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SR = EXAMPLES / "sounding_rocket.toml"
DISP = EXAMPLES / "dispersions" / "sounding_rocket.toml"


def _error_lines(err: str) -> list[str]:
    """stderr without the kernels' first-run compile notice."""
    return [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("compiling")]


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--n", "0"], "--n = 0: must be an integer in [1, 10000000]"),
        (["--n", "10000001"], "--n = 10000001: must be an integer in [1, 10000000]"),
        (["--n", "4", "--workers", "0"], "--workers = 0: must be an integer in [1, 1024]"),
        (["--n", "4", "--seed", "-1"], "--seed = -1: must be an integer >= 0"),
        (["--n", "4", "--batch-size", "0"], "--batch-size = 0: must be an integer >= 1"),
    ],
)
def test_counts_out_of_range(tmp_path, capsys, extra, words):
    """Input: each integer option outside its range is one line with the value and the
    range, exit 2, and the campaign folder is not created."""
    out = tmp_path / "campaign"
    assert main(["mc", str(SR), str(DISP), *extra, "--out", str(out)]) == 2
    assert _error_lines(capsys.readouterr().err) == [f"error: {words}"]
    assert not out.exists()


def test_out_onto_a_file(tmp_path, capsys):
    """Input: --out naming an existing file is refused in the words of `hylaunch fly`; the
    file is left as it was."""
    f = tmp_path / "notes.txt"
    f.write_text("keep\n")
    assert main(["mc", str(SR), str(DISP), "--n", "4", "--out", str(f)]) == 2
    (line,) = _error_lines(capsys.readouterr().err)
    assert line == f"error: --out = {str(f)!r}: exists and is not a folder"
    assert f.read_text() == "keep\n"
