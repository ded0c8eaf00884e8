"""Complete or clearly incomplete outputs: ``fly`` writes ``manifest.json`` last; a folder a
killed run left behind is refused by the reader, and a rerun completes it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.errors import InputError
from hylaunch.io.manifest import MANIFEST, check_outputs

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "sounding_rocket.toml"


def test_manifest_lists_every_file_and_detects_a_truncated_one(tmp_path):
    """Invariant: the manifest names every output with its size; truncating
    trajectory.csv after the run is detected by the reader (exit 2, one line)."""
    out = tmp_path / "run"
    assert main(["fly", str(EXAMPLE), "--out", str(out), "--no-plots"]) == 0
    manifest = check_outputs(out)
    assert manifest["status"] == "ok"
    on_disk = {p.name for p in out.iterdir() if p.name != MANIFEST}
    assert set(manifest["files"]) == on_disk
    for name, entry in manifest["files"].items():
        assert (out / name).stat().st_size == entry["bytes"]
    csv = out / "trajectory.csv"
    csv.write_bytes(csv.read_bytes()[: csv.stat().st_size // 2])
    with pytest.raises(InputError, match=r"trajectory\.csv differs from the manifest"):
        check_outputs(out)
    assert main(["report", str(out)]) == 2


def test_sigkill_while_writing_is_refused_then_a_rerun_completes(tmp_path):
    """Fault test: SIGKILL the CLI once trajectory.csv is on disk (the plots, the report and
    the manifest are still to come); the folder has no manifest and `hylaunch report` refuses
    it with exit 2. The same command run again completes it: the reader accepts it."""
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "hylaunch", "fly", str(EXAMPLE), "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300.0
    try:
        while not (out / "trajectory.csv").exists():
            assert proc.poll() is None, "the run ended before writing its outputs"
            assert time.monotonic() < deadline, "no output within 300 s"
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    assert not (out / MANIFEST).exists()
    with pytest.raises(InputError, match="incomplete outputs"):
        check_outputs(out)
    run = subprocess.run([sys.executable, "-m", "hylaunch", "report", str(out)],
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert run.returncode == 2 and "incomplete outputs" in run.stderr
    assert len(stderr_lines(run.stderr)) == 1
    rerun = subprocess.run([*cmd, "--no-plots"], capture_output=True, timeout=300)
    assert rerun.returncode == 0
    assert json.loads((out / MANIFEST).read_text())["status"] == "ok"
    check_outputs(out)


@pytest.mark.parametrize(
    ("given", "message"),
    [
        ("", "--out = '': must name an output folder"),
        ("{file}", "exists and is not a folder"),
        ("{file}/sub", "is not a folder"),
    ],
)
def test_out_checked_before_any_work(tmp_path, capsys, given, message):
    """Input: an empty --out (which would write into the working folder), an existing file,
    or a folder under a file: one line naming --out, exit 2, nothing written."""
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    before = sorted(p.name for p in tmp_path.iterdir())
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        code = main(["fly", str(EXAMPLE), "--out", given.format(file=blocker)])
    finally:
        os.chdir(cwd)
    err = capsys.readouterr().err.strip()
    assert code == 2 and message in err and "--out" in err and len(stderr_lines(err)) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == before
