"""Command line: ``hylaunch <group> <command>``.

Thin by design: each command parses its arguments, calls the public API and prints.

Exit codes (docs/robustness.md):

- 0: done; every number written is finite.
- 2: bad input (a config key, a CLI option, a file that is missing, not a regular file or not
  UTF-8): one line on stderr naming the key or option, the value with its unit and the valid
  range; no traceback, nothing written.
- 3: the run failed (:class:`~hylaunch.errors.SimulationError`: non-finite state, step size
  below its floor, step budget exhausted or no progress, state outside a model's range): one
  line with the time, phase and quantity; the partial trajectory is written where the
  command writes outputs.
- 4: the input is valid and the run completed, but the design does not do what it was asked
  (a launcher that does not achieve its mission): every output written, one line saying why.
- 130: interrupted (Ctrl-C).

Anything else (exit 1 with a traceback) is a defect of hylaunch, not of the input.
"""

from __future__ import annotations

import sys

import typer

from hylaunch.cli import options
from hylaunch.errors import InputError, SimulationError

app = typer.Typer(
    name="hylaunch",
    help="Small launchers with hybrid rocket motors: thermochemistry, motors, 6-DOF flight.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    # plain help: no type placeholders on flags; units and defaults read in every line
    rich_markup_mode=None,
)


@app.callback()
def _root(version: options.Version = False) -> None:
    """Small launchers with hybrid rocket motors: thermochemistry, motors, 6-DOF flight."""


EXIT_OK = 0
EXIT_INPUT = 2
EXIT_RUN_FAILED = 3
EXIT_NOT_ACHIEVED = 4
EXIT_INTERRUPTED = 130


def _register() -> None:
    """Attach the command groups once. Each module defines ``app`` (a Typer group) or
    ``register``."""
    if getattr(app, "_hylaunch_registered", False):
        return
    from hylaunch.cli import thermo

    app.add_typer(thermo.app, name="thermo")
    from hylaunch.cli import fly as fly_cli

    fly_cli.register(app)
    from hylaunch.cli import motor as motor_cli

    app.add_typer(motor_cli.app, name="motor")
    from hylaunch.cli import report as report_cli

    report_cli.register(app)
    from hylaunch.cli import mc as mc_cli

    mc_cli.register(app)
    from hylaunch.cli import retune as retune_cli

    retune_cli.register(app)
    from hylaunch.cli import optimize as optimize_cli

    optimize_cli.register(app)
    from hylaunch.cli import size as size_cli
    from hylaunch.cli import trade as trade_cli

    size_cli.register(app)
    trade_cli.register(app)
    from hylaunch.cli import studies as studies_cli

    studies_cli.register(app)
    app._hylaunch_registered = True


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code (see the module docstring).

    Usage errors (unknown command, bad option) exit 2, as does any :class:`InputError` or an
    operating-system error on a file the user named; a :class:`SimulationError` exits 3.
    """
    _register()
    options.announce_kernel_compilation()
    try:
        app(args=argv, prog_name="hylaunch")
    except SystemExit as exc:
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    except InputError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
    except SimulationError as exc:
        print(f"simulation failed: {_one_line(exc)}", file=sys.stderr)
        return EXIT_RUN_FAILED
    except OSError as exc:
        # a path the user gave (--out on a file, a full disk, no permission)
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"error: {where}{exc.strerror or _one_line(exc)}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
