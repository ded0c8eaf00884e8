"""Option definitions shared by every ``hylaunch`` command, so that the same quantity has the
same name, the same units and the same help wording everywhere.

Quantity options take text such as ``"2 kN"``, ``"6000 ms"``, ``"30 bar"``, ``"400 km"``,
``"10 kg"`` or ``"85 deg"``; the command body converts them to SI with
:func:`hylaunch.units.parse_quantity` (or the ``parse_*`` helpers), naming the option in the
one-line error of a bad value. Flags are ``--x/--no-x`` pairs or bare ``--x`` switches; the
help shows no type placeholder for them.

Also here: ``--version``, the one-time notice printed when numba compiles the flight
kernels (a cold on-disk cache), and :func:`status`, the stderr line of a step that takes
more than a couple of seconds.
"""

from __future__ import annotations

import math
import os
import re
import sys
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
import typer.core

from hylaunch.errors import InputError
from hylaunch.units import G0, parse_quantity, unit_names

#: Placeholder shown after a quantity option in --help, by kind.
METAVAR = {
    "force": "FORCE",
    "time": "TIME",
    "pressure": "PRESSURE",
    "length": "LENGTH",
    "mass": "MASS",
    "angle": "ANGLE",
}


def units_text(kind: str) -> str:
    """``"N (default), kN, MN, kgf, lbf"``: the accepted units, the bare-number unit first."""
    names = unit_names(kind)
    return f"{names[0]} (default), " + ", ".join(names[1:])


def quantity_help(what: str, kind: str, example: str, default: str | None = None) -> str:
    """Help text of a quantity option: what it is, its units, an example and (for an option
    whose default is not shown by the parser) the default in words."""
    text = f"{what}: {units_text(kind)}, e.g. '{example}'"
    return text + (f" (default: {default})" if default else "")


def quantity_option(
    name: str, what: str, kind: str, example: str, default: str | None = None, **kw
):
    """A ``typer.Option`` for a quantity given as text with a unit."""
    return typer.Option(
        name, metavar=METAVAR[kind], help=quantity_help(what, kind, example, default), **kw
    )


# ---- compound quantities of the ascent limits (q alpha, heat flux, load factor)

#: heat-flux units [W/m^2 per unit] (exact)
HEAT_FLUX_UNITS = {"W/m^2": 1.0, "kW/m^2": 1.0e3, "MW/m^2": 1.0e6, "W/cm^2": 1.0e4}
#: acceleration units [m/s^2 per unit]: standard gravity (CGPM 1901, exact) and SI
ACCELERATION_UNITS = {"g": G0, "m/s^2": 1.0}
_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def _split(text: str, key: str, shown: str) -> tuple[float, str]:
    m = _NUMBER_UNIT.match(str(text))
    if not m:
        raise InputError(f"{key} = {text!r}: expected a number with an optional unit ({shown})")
    return float(m.group(1)), m.group(2)


def _in_range(value: float, text: str, key: str, unit: tuple[str, float], lo, hi) -> float:
    """``value`` [SI] if finite and in [lo, hi]; else an InputError naming the option, the
    text and the range in the display ``unit`` (name, SI per unit)."""
    name, k = unit
    if not math.isfinite(value) or not lo <= value <= hi:
        raise InputError(
            f"{key} = {text!r} ({value / k:.6g} {name}): must be in "
            f"[{lo / k:.6g}, {hi / k:.6g}] {name}"
        )
    return value


def parse_q_alpha(text: str, *, key: str, lo: float, hi: float) -> float:
    """A q alpha limit such as ``"150 kPa deg"`` in [Pa rad]: a pressure (any unit of
    :func:`hylaunch.units.parse_quantity`) times an angle (``deg``, ``rad``, ...); a bare
    number is in kPa deg. ``lo`` / ``hi``: the valid range [Pa rad]."""
    shown = f"a pressure unit ({units_text('pressure')}) and an angle unit (deg, rad)"
    value, unit = _split(text, key, shown)
    parts = unit.split() if unit else ["kPa", "deg"]
    if len(parts) == 1 and parts[0].lower().endswith(("deg", "rad")):
        raise InputError(f"{key} = {text!r}: put a space between the pressure and the angle unit")
    if len(parts) != 2:
        raise InputError(f"{key} = {text!r}: expected e.g. '150 kPa deg' ({shown})")
    try:
        p = parse_quantity(f"1 {parts[0]}", "pressure", key=key)
        a = parse_quantity(f"1 {parts[1]}", "angle", key=key)
    except InputError:
        raise InputError(
            f"{key} = {text!r}: unknown unit; expected a pressure unit and an angle unit "
            f"({shown}), e.g. '150 kPa deg'"
        ) from None
    return _in_range(value * p * a, text, key, ("kPa deg", 1e3 * math.pi / 180.0), lo, hi)


def parse_heat_flux(text: str, *, key: str, lo: float, hi: float) -> float:
    """A heat flux such as ``"800 W/m^2"`` in [W/m^2] (a bare number is in W/m^2)."""
    shown = ", ".join(HEAT_FLUX_UNITS)
    value, unit = _split(text, key, shown)
    factor = HEAT_FLUX_UNITS.get(unit.replace("m2", "m^2") or "W/m^2")
    if factor is None:
        raise InputError(f"{key} = {text!r}: unknown heat-flux unit {unit!r}; use one of {shown}")
    return _in_range(value * factor, text, key, ("W/m^2", 1.0), lo, hi)


def parse_load_factor(text: str, *, key: str, lo: float, hi: float) -> float:
    """An acceleration limit such as ``"6 g"`` or ``"60 m/s^2"`` in [m/s^2] (a bare number
    is in g, standard gravity)."""
    shown = ", ".join(ACCELERATION_UNITS)
    value, unit = _split(text, key, shown)
    factor = ACCELERATION_UNITS.get(unit or "g")
    if factor is None:
        raise InputError(
            f"{key} = {text!r}: unknown acceleration unit {unit!r}; use one of {shown}"
        )
    return _in_range(value * factor, text, key, ("g", G0), lo, hi)


#: temperature units: name -> (K per unit, offset [K]); T [K] = value * factor + offset
#: (degC: ITS-90, 0 degC = 273.15 K, exact)
TEMPERATURE_UNITS = {"K": (1.0, 0.0), "degC": (1.0, 273.15), "C": (1.0, 273.15)}
#: specific-impulse units [s per unit]: seconds, or an effective exhaust velocity in m/s
#: (N s/kg) divided by standard gravity, Isp = c / g0 (Sutton & Biblarz, ch. 2)
ISP_UNITS = {"s": 1.0, "m/s": 1.0 / G0, "N s/kg": 1.0 / G0, "Ns/kg": 1.0 / G0}


def parse_temperature(text: str, *, key: str, lo: float, hi: float) -> float:
    """A temperature such as ``"290 K"`` or ``"17 degC"`` in [K] (a bare number is in K).
    ``lo`` / ``hi``: the valid range [K]."""
    shown = "K (default), degC"
    value, unit = _split(text, key, f"{lo:g} to {hi:g} K; {shown}")
    factor_offset = TEMPERATURE_UNITS.get(unit or "K")
    if factor_offset is None:
        raise InputError(f"{key} = {text!r}: unknown temperature unit {unit!r}; use {shown}")
    factor, offset = factor_offset
    return _in_range(value * factor + offset, text, key, ("K", 1.0), lo, hi)


def parse_isp(text: str, *, key: str, lo: float, hi: float) -> float:
    """A specific impulse such as ``"250 s"`` or ``"2450 m/s"`` (effective exhaust velocity,
    Isp = c / g0) in [s] (a bare number is in s). ``lo`` / ``hi``: the valid range [s]."""
    shown = "s (default), m/s (effective exhaust velocity)"
    value, unit = _split(text, key, f"{lo:g} to {hi:g} s; {shown}")
    factor = ISP_UNITS.get(unit or "s")
    if factor is None:
        raise InputError(f"{key} = {text!r}: unknown specific-impulse unit {unit!r}; use {shown}")
    return _in_range(value * factor, text, key, ("s", 1.0), lo, hi)


#: length units of a burn rate [m per unit] (exact; the international inch)
BURN_RATE_LENGTHS = {"m": 1.0, "cm": 1.0e-2, "mm": 1.0e-3, "in": 0.0254}
#: the SI unit of the coefficient a of r = a p^n (openMotor's convention)
BURN_RATE_A_SI = "m/(s*Pa^n)"
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
# "mm/(s*MPa^n)", "mm/(s MPa^0.35)", "mm/s/MPa^n", "m s^-1 Pa^-n"
_A_UNIT = (
    re.compile(r"^(?P<L>[a-z]+)\s*/\s*\(\s*s\s*[*. ]?\s*(?P<P>[A-Za-z]+)\s*\^\s*(?P<e>\S+?)\s*\)$"),
    re.compile(r"^(?P<L>[a-z]+)\s*/\s*s\s*/\s*(?P<P>[A-Za-z]+)\s*\^\s*(?P<e>\S+)$"),
    re.compile(r"^(?P<L>[a-z]+)\s+s\^-1\s+(?P<P>[A-Za-z]+)\^-(?P<e>\S+)$"),
)
_RATE_AT = re.compile(rf"^\s*({_NUM})\s*([a-z]+)\s*/\s*s\s*(?:at|@)\s*(.+?)\s*$")


def _burn_rate_length(name: str, text: str, key: str) -> float:
    factor = BURN_RATE_LENGTHS.get(name)
    if factor is None:
        raise InputError(
            f"{key} = {text!r}: unknown length unit {name!r} of the burn rate; use one of "
            f"{', '.join(BURN_RATE_LENGTHS)}"
        )
    return factor


def parse_burn_rate_a(text: str, n: float, *, key: str = "--burn-rate-a") -> float:
    """The coefficient a of Saint Robert's law r = a p^n (Sutton & Biblarz, eq. 12-5) in
    [m/(s*Pa^n)] from ``"3.7e-5"`` (a bare number is in m/(s*Pa^n), as openMotor writes it)
    or a number with a unit length/(s*pressure^n): ``"1.33 mm/(s*MPa^n)"``,
    ``"0.03 in/(s*psi^n)"``, ``"1.33 mm/s/MPa^0.35"`` (a numeric exponent must be ``n``).

    A coefficient in L/(s*P^n) gives r [L/s] with p in P, so a_SI = a * L / P^n with L in
    [m] and P in [Pa]. ``n``: the pressure exponent [-].
    """
    m = _NUMBER_UNIT.match(str(text))
    if not m:
        raise InputError(
            f"{key} = {text!r}: expected a number with an optional unit, e.g. "
            f"'1.33 mm/(s*MPa^n)' (a bare number is in {BURN_RATE_A_SI})"
        )
    value, unit = float(m.group(1)), m.group(2)
    if not math.isfinite(value) or not value > 0.0:
        raise InputError(f"{key} = {text!r}: the coefficient must be finite and > 0")
    if not unit or unit.replace(" ", "") in (BURN_RATE_A_SI, "m/s/Pa^n"):
        return value
    parts = next((r.match(unit) for r in _A_UNIT if r.match(unit)), None)
    if parts is None:
        raise InputError(
            f"{key} = {text!r}: unit {unit!r} is not a length/(s*pressure^n), e.g. "
            f"{BURN_RATE_A_SI} (default), mm/(s*MPa^n), in/(s*psi^n)"
        )
    length = _burn_rate_length(parts["L"], text, key)
    try:
        pressure = parse_quantity(f"1 {parts['P']}", "pressure", key=key)
    except InputError:
        raise InputError(
            f"{key} = {text!r}: unknown pressure unit {parts['P']!r}; use one of "
            f"{', '.join(unit_names('pressure'))}"
        ) from None
    e = parts["e"]
    if e != "n":
        try:
            exponent = float(e)
        except ValueError:
            exponent = math.nan
        if not abs(exponent - n) <= 1e-9:
            raise InputError(
                f"{key} = {text!r}: the unit's exponent {e} is not --burn-rate-n = {n:g}; "
                "write the exponent as n or give the same value"
            )
    return value * length / pressure**n


def parse_burn_rate_at(text: str, n: float, *, key: str = "--burn-rate") -> float:
    """The coefficient a [m/(s*Pa^n)] of r = a p^n from a burn rate at a reference pressure,
    ``"7 mm/s at 70 bar"`` (or ``@``): a = r_ref / p_ref^n (Sutton & Biblarz, eq. 12-5).
    The rate in m, cm, mm or in per second; the pressure in any unit of
    :func:`hylaunch.units.parse_quantity`. ``n``: the pressure exponent [-]."""
    m = _RATE_AT.match(str(text))
    if not m:
        raise InputError(
            f"{key} = {text!r}: expected a burn rate at a pressure, e.g. '7 mm/s at 70 bar'"
        )
    rate = float(m.group(1)) * _burn_rate_length(m.group(2), text, key)
    if not math.isfinite(rate) or not rate > 0.0:
        raise InputError(f"{key} = {text!r}: the burn rate must be finite and > 0")
    try:
        p_ref = parse_quantity(m.group(3), "pressure", key=key, positive=True)
    except InputError as exc:  # name the whole text as given, not its pressure part
        raise InputError(str(exc).replace(repr(m.group(3)), repr(str(text)), 1)) from None
    return rate / p_ref**n


def parse_meshes(text: str, key: str = "--mesh") -> tuple[int, ...]:
    """Interval counts per burn phase of the collocation, coarse to fine, from ``"8,24"``;
    each in [4, 200]."""
    try:
        m = tuple(int(v) for v in str(text).split(","))
    except ValueError:
        m = ()
    if not m or any(not 4 <= v <= 200 for v in m):
        raise InputError(f"{key} = {text!r}: need comma-separated interval counts in 4 .. 200")
    return m


AMBIENT_WORDS = "'vacuum', 'sea-level' (1 atm)"


def ambient_option(default: str | None):
    """``--ambient``: ambient pressure, the same name and units in every command; ``default``
    says in words what an absent option means (None when the parser shows the default)."""
    text = (
        f"ambient pressure: {AMBIENT_WORDS} or a pressure, {units_text('pressure')}, e.g. '20 kPa'"
    )
    if default:
        text += f" (default: {default})"
    return typer.Option("--ambient", metavar="PRESSURE", help=text)


def hidden_alias(name: str):
    """An earlier spelling of an option, still accepted but left out of --help."""
    return typer.Option(name, hidden=True)


def pick(value, key: str, alias_value, alias_key: str):
    """(option name, value) from an option and its hidden earlier spelling; both given is an
    :class:`InputError`."""
    if value is not None and alias_value is not None:
        raise InputError(f"give either {key} or {alias_key} (its earlier spelling), not both")
    if alias_value is not None:
        return alias_key, alias_value
    return key, value


def _argument_type_shown(self, ctx):
    """An argument with a metavar (FILE, DIR) is shown by its metavar alone in --help, with
    no ``<path>`` type placeholder after it (typer adds one to every argument)."""
    if self.metavar is not None:
        return None
    return self.display_type(ctx)


typer.core.TyperArgument.display_type_rich = _argument_type_shown


Json = Annotated[bool, typer.Option("--json", help="print the result as JSON on stdout")]
Plots = Annotated[bool, typer.Option("--plots/--no-plots", help="write the PNG figures")]
OutDir = Annotated[Path, typer.Option("--out", metavar="DIR", help="output directory (created)")]


def check_int(key: str, value: int | None, lo: int, hi: int | None = None) -> None:
    """An integer option in [lo, hi] (``hi`` None: no upper bound), checked before any work:
    one line naming the option, the value and the range (:class:`InputError`)."""
    if value is None or (value >= lo and (hi is None or value <= hi)):
        return
    span = f"in [{lo}, {hi}]" if hi is not None else f">= {lo}"
    raise InputError(f"{key} = {value}: must be an integer {span}")


def output_folder(out: str | Path, key: str = "--out") -> Path:
    """The output folder of option ``key``, checked before any work: a name is given, and it
    is (or can be created as) a writable folder. Errors are one line, ``key = 'text': why``."""
    text = str(out)
    if not text.strip():
        raise InputError(f"{key} = '': must name an output folder")
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise InputError(f"{key} = {text!r}: exists and is not a folder")
    parent = next((p for p in (path, *path.parents) if p.exists()), Path("."))
    if not parent.is_dir():
        raise InputError(f"{key} = {text!r}: {parent} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{key} = {text!r}: {parent} is not writable")
    return path


def output_file(out: str | Path, key: str) -> Path:
    """The output file of option ``key``, checked before any work: a name that is not a
    folder, in an existing writable folder (an existing file is replaced). Errors are one
    line, ``key = 'text': why``."""
    text = str(out)
    if not text.strip():
        raise InputError(f"{key} = '': must name an output file")
    path = Path(text)
    if path.is_dir():
        raise InputError(f"{key} = {text!r}: is a folder; give a file name")
    if not path.parent.is_dir():
        raise InputError(f"{key} = {text!r}: the folder {str(path.parent)!r} does not exist")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise InputError(f"{key} = {text!r}: the folder {str(path.parent)!r} is not writable")
    return path


def _version(value: bool) -> None:
    if value:
        from importlib.metadata import PackageNotFoundError, version

        try:
            v = version("hylaunch")
        except PackageNotFoundError:  # running from a source tree that is not installed
            v = "unknown (not installed)"
        typer.echo(f"hylaunch {v}")
        raise typer.Exit()


Version = Annotated[
    bool,
    typer.Option("--version", callback=_version, is_eager=True, help="print the version and exit"),
]

COMPILE_NOTICE = "compiling the simulation kernels (first run, cached afterwards)..."
_notice_lock = threading.Lock()
_notice = {"installed": False, "said": False}


def announce_kernel_compilation() -> None:
    """Print :data:`COMPILE_NOTICE` on stderr, once per process, when numba starts compiling
    one of hylaunch's kernels (its on-disk cache is cold or stale).

    A numba event listener on ``numba:compile``: numba fires that event only for a real
    compilation, never for a kernel loaded from its cache or already compiled in the
    process, so the flight loop does not pay for it. Idempotent.
    """
    with _notice_lock:
        if _notice["installed"]:
            return
        _notice["installed"] = True
    from numba.core import event

    class _Notice(event.Listener):
        def on_start(self, ev) -> None:
            if _notice["said"]:
                return
            disp = (ev.data or {}).get("dispatcher")
            module = getattr(getattr(disp, "py_func", None), "__module__", "") or ""
            if module.startswith("hylaunch"):
                _notice["said"] = True
                print(COMPILE_NOTICE, file=sys.stderr, flush=True)

        def on_end(self, ev) -> None:
            pass

    event.register("numba:compile", _Notice())


@contextmanager
def status(message: str, enabled: bool = True):
    """Say on stderr what a step that may take more than about 2 s is doing (``message``,
    then ``done in N s``); stdout stays clean for ``--json``."""
    import time

    if not enabled:
        yield
        return
    print(f"{message}...", file=sys.stderr, flush=True)
    t0 = time.perf_counter()
    yield
    print(f"  done in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
