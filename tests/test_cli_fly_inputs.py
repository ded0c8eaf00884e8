"""`hylaunch fly` names its file argument as the other commands do (input checks: one line,
exit 2, nothing written)."""

from __future__ import annotations

import pytest

from hylaunch.cli import main


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda d: d / "missing.toml", "no such file"),
        (lambda d: d, "is a directory, not a file"),
    ],
)
def test_file_argument_named(tmp_path, capsys, make, words):
    """Input: a missing FILE or a folder given as FILE is one line starting with
    ``FILE = '...'``, exit 2, and --out is not created."""
    path = make(tmp_path)
    out = tmp_path / "o"
    assert main(["fly", str(path), "--out", str(out)]) == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if not ln.startswith("compiling")]
    assert err == [f"error: FILE = {str(path)!r}: {words}"]
    assert not out.exists()
