"""Output options checked before any work (contract checks): a bad ``--out`` or ``--write``
is one line on stderr in the ``key = 'value': why`` form, exit 2, nothing written and no
computation started; the count options say their value and range in one line too."""

from __future__ import annotations

from pathlib import Path

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import EXIT_INPUT, main

EX = Path(__file__).resolve().parents[1] / "examples"
ORBIT = str(EX / "seed_launcher.toml")
SUB = str(EX / "seed_suborbital.toml")
SIZE = str(EX / "missions" / "size_400km.toml")
MOTOR = str(EX / "motors" / "stage3_hybrid.toml")


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, stderr_lines(err)


@pytest.fixture()
def blocker(tmp_path):
    """A plain file where an output folder is asked for."""
    f = tmp_path / "existing.txt"
    f.write_text("keep me\n")
    return f


@pytest.mark.parametrize(
    "argv",
    [
        ["optimize", ORBIT],
        ["size", SIZE],
        ["trade", SIZE],
        ["microgravity", SUB],
        ["sensitivity", ORBIT],
        ["motor", "simulate", MOTOR],
        ["thermo", "sweep"],
    ],
    ids=lambda a: " ".join(a[:2]) if a[0] in ("motor", "thermo") else a[0],
)
def test_out_onto_a_file_is_one_line_in_the_common_form(capsys, blocker, argv):
    code, stdout, err = _run(capsys, *argv, "--out", blocker)
    assert code == EXIT_INPUT
    assert err == [f"error: --out = {str(blocker)!r}: exists and is not a folder"], err
    assert blocker.read_text() == "keep me\n" and stdout == ""


def test_thermo_sweep_checks_out_before_the_cea_sweep(capsys, blocker, monkeypatch):
    # The check precedes the work: the sweep itself must not be reached.
    def no_sweep(*a, **k):
        raise AssertionError("the CEA sweep ran before --out was checked")

    monkeypatch.setattr("hylaunch.cli.thermo.oxidizer_sweep", no_sweep)
    code, _, err = _run(capsys, "thermo", "sweep", "--out", blocker)
    assert code == EXIT_INPUT and len(err) == 1 and "--out = " in err[0], err


def _commands(group, prefix=()):
    for name, cmd in getattr(group, "commands", {}).items():
        yield (*prefix, name), cmd
        yield from _commands(cmd, (*prefix, name))


def test_default_output_folders_are_under_out():
    # Consistency: every command whose --out folder has a default puts it under out/, and
    # thermo sweep is one of them (it used to default to ./thermo-sweep).
    from typer.main import get_command

    from hylaunch.cli import _register, app

    _register()
    defaults = {
        " ".join(name): Path(p.default)
        for name, cmd in _commands(get_command(app))
        for p in getattr(cmd, "params", [])
        if p.name == "out" and p.metavar == "DIR" and p.default is not None
    }
    assert defaults["thermo sweep"] == Path("out/thermo-sweep")
    assert {"optimize", "size", "trade", "microgravity", "sensitivity"} <= set(defaults)
    wrong = {k: str(v) for k, v in defaults.items() if v.parts[0] != "out"}
    assert not wrong, wrong


@pytest.mark.parametrize(
    ("paper", "target", "words"),
    [
        ("all", "existing.txt", "exists and is not a folder"),
        ("stage1_solid", "folder", "is a folder; give a file name"),
        ("stage1_solid", "missing/m.toml", "does not exist"),
    ],
)
def test_motor_design_checks_write_before_designing(
    capsys, tmp_path, blocker, monkeypatch, paper, target, words
):
    (tmp_path / "folder").mkdir()

    def no_design(*a, **k):
        raise AssertionError("a motor was designed before --write was checked")

    monkeypatch.setattr("hylaunch.propulsion.paper.design_paper_motor", no_design)
    path = tmp_path / target
    code, stdout, err = _run(capsys, "motor", "design", "--paper", paper, "--write", path)
    assert code == EXIT_INPUT and stdout == ""
    assert len(err) == 1 and err[0].startswith(f"error: --write = {str(path)!r}: "), err
    assert words in err[0], err
    assert blocker.read_text() == "keep me\n" and not (tmp_path / "missing").exists()


def test_motor_design_of_a_custom_motor_checks_write_first(capsys, tmp_path, monkeypatch):
    def no_design(*a, **k):
        raise AssertionError("the motor was designed before --write was checked")

    monkeypatch.setattr("hylaunch.propulsion.design.design_hybrid", no_design)
    target = tmp_path / "missing" / "m.toml"
    argv = ["motor", "design", "--fuel", "paraffin", "--oxidizer", "n2o", "--thrust", "2 kN",
            "--burn-time", "10 s", "--eps", "8", "--write", target]  # fmt: skip
    code, stdout, err = _run(capsys, *argv)
    assert code == EXIT_INPUT and stdout == "" and len(err) == 1, err
    assert err[0].startswith(f"error: --write = {str(target)!r}: ") and "does not exist" in err[0]


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (["retune", ORBIT, "--evals", "0"], "--evals = 0: must be an integer in [1, 10000]"),
        (
            ["retune", ORBIT, "--evals", "10001"],
            "--evals = 10001: must be an integer in [1, 10000]",
        ),
        (
            ["optimize", ORBIT, "--max-iter", "9"],
            "--max-iter = 9: must be an integer in [10, 20000]",
        ),
    ],
)
def test_count_options_out_of_range_are_one_line(capsys, tmp_path, argv, line):
    out = tmp_path / "out"
    code, stdout, err = _run(capsys, *argv, "--out", out if argv[0] == "optimize" else out / "x")
    assert code == EXIT_INPUT and err == [f"error: {line}"], err
    assert stdout == "" and not out.exists()


def test_retune_out_in_a_missing_folder_names_it(capsys, tmp_path):
    target = tmp_path / "missing" / "tuned.toml"
    code, _, err = _run(capsys, "retune", ORBIT, "--out", target)
    assert code == EXIT_INPUT and len(err) == 1, err
    assert err[0].startswith(f"error: --out = {str(target)!r}: ") and "does not exist" in err[0]
    assert not target.parent.exists()


def test_stderr_lines_drops_the_compile_notice_only():
    # Closed form: the notice line is dropped wherever it comes; every other line is kept,
    # so a two-line message is still two lines.
    from hylaunch.cli.options import COMPILE_NOTICE

    assert stderr_lines(f"{COMPILE_NOTICE}\nerror: x: why\n") == ["error: x: why"]
    assert stderr_lines(f"error: a\n{COMPILE_NOTICE}\nnote: b\n") == ["error: a", "note: b"]
    assert stderr_lines(f"warning: {COMPILE_NOTICE}\n") == [f"warning: {COMPILE_NOTICE}"]
