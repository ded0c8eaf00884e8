"""The stderr lines of a command as the tests count them: every line but the one-time notice
printed when numba compiles the flight kernels (:data:`hylaunch.cli.options.COMPILE_NOTICE`),
which comes first on a cold kernel cache and is not part of the command's message."""

from __future__ import annotations

from hylaunch.cli.options import COMPILE_NOTICE


def stderr_lines(err: str) -> list[str]:
    """The lines of ``err`` (a captured stderr, stripped) without :data:`COMPILE_NOTICE`."""
    return [line for line in err.strip().splitlines() if line != COMPILE_NOTICE]
