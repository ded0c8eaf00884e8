"""The CLI's exit-code scheme (contract checks, docs/robustness.md): 2 for bad input with one
line naming the key and nothing written, 3 for a failed run with the partial trajectory
written, and one-line errors for paths that are directories, FIFOs or not writable."""

from __future__ import annotations

import csv
import os
import shutil
from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import EXIT_INPUT, EXIT_RUN_FAILED, main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture()
def ws(tmp_path):
    shutil.copytree(EXAMPLES, tmp_path / "examples")
    return tmp_path / "examples"


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    err = capsys.readouterr().err
    return code, err


def test_unknown_key_exit_2_names_it_and_writes_nothing(ws, tmp_path, capsys):
    f = ws / "bad.toml"
    text = (ws / "sounding_rocket.toml").read_text()
    f.write_text(text.replace("rail_length_m = 5.2", "rail_lenght_m = 5.2"))
    out = tmp_path / "out"
    code, err = _run(capsys, "fly", f, "--out", out)
    assert code == EXIT_INPUT
    lines = stderr_lines(err)
    assert lines == [f"error: {f}: launch.rail_lenght_m: unknown key; did you mean rail_length_m?"]
    assert not out.exists()


def test_nan_in_a_motor_file_flown_by_a_launcher(ws, tmp_path, capsys):
    motor = ws / "motors" / "stage3_hybrid.toml"
    motor.write_text(motor.read_text().replace("expansion_ratio = ", "expansion_ratio = nan #"))
    out = tmp_path / "out"
    code, err = _run(capsys, "fly", ws / "seed_launcher.toml", "--out", out)
    assert code == EXIT_INPUT
    assert "nozzle.expansion_ratio = nan" in err and "finite" in err
    assert len(stderr_lines(err)) == 1 and not out.exists()


def test_failed_run_exit_3_writes_the_partial_trajectory(ws, tmp_path, capsys):
    f = ws / "short.toml"
    text = (ws / "sounding_rocket.toml").read_text()
    f.write_text(text.replace("[simulation]\n", "[simulation]\nmax_steps = 50\n"))
    out = tmp_path / "out"
    code, err = _run(capsys, "fly", f, "--out", out, "--json")
    assert code == EXIT_RUN_FAILED
    assert "simulation failed: step budget of 50 steps exhausted" in err and "t = " in err
    with (out / "trajectory.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert len(rows) > 2  # header and the samples flown before the failure


def test_file_arguments_that_are_not_files(ws, tmp_path, capsys):
    code, err = _run(capsys, "fly", ws, "--out", tmp_path / "o")
    assert code == EXIT_INPUT and "is a directory" in err
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    code, err = _run(capsys, "fly", fifo, "--out", tmp_path / "o")
    assert code == EXIT_INPUT and "not a regular file" in err
    code, err = _run(capsys, "motor", "simulate", tmp_path / "none.toml")
    assert code == EXIT_INPUT and "no such file" in err
    assert not (tmp_path / "o").exists()


def test_motor_file_named_by_a_launcher_is_a_directory(ws, tmp_path, capsys):
    f = ws / "dir.toml"
    f.write_text((ws / "seed_launcher.toml").read_text().replace("motors/stage2_hybrid.toml", "."))
    code, err = _run(capsys, "fly", f, "--out", tmp_path / "o")
    assert code == EXIT_INPUT
    assert "stage[1].motor_file" in err and "directory" in err


def test_out_path_that_is_a_file_is_one_line_exit_2(ws, tmp_path, capsys):
    blocker = tmp_path / "out"
    blocker.write_text("not a directory\n")
    motor = ws / "motors" / "star_solid.toml"
    code, err = _run(capsys, "motor", "simulate", motor, "--out", blocker)
    assert code == EXIT_INPUT
    assert len(stderr_lines(err)) == 1 and str(blocker) in err
