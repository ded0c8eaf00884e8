"""A small on-disk cache of exact results of slow-to-load libraries (CoolProp, astropy's IERS).

Importing CoolProp loads its whole fluid library (seconds of CPU) and astropy's Bulletin B
table is parsed from text at each first use, while a flight file needs a handful of their
values. This module keeps those values, keyed by the function's arguments, in one JSON
file per namespace beside numba's kernel cache (``<base>/hylaunch-values/<namespace>.json``,
``<base>`` from :func:`hylaunch._numba_cache.cache_base`), so a later process gets the same
floats without importing the library. The library stays the source of truth:

- each file records the version string of what computed it (e.g. ``CoolProp 8.1.0``); a
  file of another version is ignored and rewritten, never used;
- floats are stored by ``repr`` (JSON), which reads back to the identical double;
- an entry that is not a list of the expected number of finite floats, or a file that does
  not parse, is recomputed by the library and the file rewritten;
- the file is replaced atomically (write to a temporary file, then ``os.replace``), so a
  concurrent reader sees the old or the new file, never half of one; a folder that cannot be
  written only costs the recomputation.

``HYLAUNCH_VALUE_CACHE=0`` in the environment turns the cache off (every value computed).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

FOLDER = "hylaunch-values"
#: per process: {path: (version, entries)} of the files read or written
_MEMORY: dict[Path, tuple[str, dict[str, list[float]]]] = {}


def cache_file(namespace: str, environ=os.environ) -> Path:
    """The JSON file of a namespace (under the numba cache's base directory)."""
    from hylaunch._numba_cache import cache_base

    return cache_base(environ) / FOLDER / f"{namespace}.json"


def _read(path: Path, version: str) -> dict[str, list[float]]:
    """The entries of a file written by ``version``; empty when absent, corrupt or stale."""
    held = _MEMORY.get(path)
    if held is not None and held[0] == version:
        return held[1]
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        data = None
    entries = {}
    if isinstance(data, dict) and data.get("version") == version:
        raw = data.get("entries")
        if isinstance(raw, dict):
            entries = raw
    _MEMORY[path] = (version, entries)
    return entries


def _write(path: Path, version: str, entries: dict[str, list[float]]) -> None:
    """Replace the file atomically; an unwritable folder is ignored."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            json.dump({"version": version, "entries": entries}, fh, sort_keys=True)
        os.replace(tmp, path)
    except OSError:
        return


def _valid(entry, n: int) -> bool:
    return (
        isinstance(entry, list)
        and len(entry) == n
        and all(type(v) is float and math.isfinite(v) for v in entry)
    )


def cached_floats(
    namespace: str,
    version: str,
    key: Sequence[float | str],
    n: int,
    compute: Callable[[], Sequence[float]],
    environ=os.environ,
) -> tuple[float, ...]:
    """``n`` floats for ``key``: from the namespace's file when it holds a valid entry of
    ``version``, else ``compute()`` (stored for the next process).

    Parameters
    ----------
    namespace : file name (e.g. ``"coolprop"``); version : what computes the values (a
    library and its version), a file of another version is not used;
    key : the arguments (floats by ``repr``, strings as they are); n : number of values;
    compute : the library call, returning ``n`` finite floats
    """
    if environ.get("HYLAUNCH_VALUE_CACHE", "1") == "0":
        return tuple(float(v) for v in compute())
    path = cache_file(namespace, environ)
    name = json.dumps([repr(float(k)) if not isinstance(k, str) else k for k in key])
    entries = _read(path, version)
    hit = entries.get(name)
    if _valid(hit, n):
        return tuple(hit)
    values = [float(v) for v in compute()]
    if not _valid(values, n):  # not stored: the caller gets the library's answer as it is
        return tuple(values)
    # merge with what another process may have written meanwhile, then replace the file
    _MEMORY.pop(path, None)
    merged = {
        k: v
        for k, v in _read(path, version).items()
        if isinstance(v, list) and v and _valid(v, len(v))
    }
    merged[name] = values
    _write(path, version, merged)
    _MEMORY[path] = (version, merged)
    return tuple(values)


def library_version(distribution: str) -> str:
    """``"<distribution> <version>"`` of an installed distribution, without importing it."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return f"{distribution} {version(distribution)}"
    except PackageNotFoundError:
        return f"{distribution} unknown"
