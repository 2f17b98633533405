"""Physical quantities written as "<number> <unit>" in scenario and parameter files.

Each dimension has one canonical unit, the one the core computes in:
s, rad, Hz, W, var, V, A, Ohm, H, Hz/kW (AC droop), rad/Hz (AC pinner gain),
rad/V (DC pinner gain), 1/s, km (fiber); fractions are written in % and computed as
fractions (10 % -> 0.1). Bare numbers within bounds (the command line's) are read by :func:`parse_number`.
"""

from __future__ import annotations

import math
import re

#: unit text -> (dimension, factor to the canonical unit)
UNITS: dict[str, tuple[str, float]] = {
    "s": ("time", 1.0), "ms": ("time", 1e-3), "min": ("time", 60.0),
    "rad": ("angle", 1.0), "deg": ("angle", math.pi / 180.0),
    "Hz": ("frequency", 1.0), "mHz": ("frequency", 1e-3),
    "W": ("power", 1.0), "kW": ("power", 1e3), "MW": ("power", 1e6),
    "var": ("reactive_power", 1.0), "kvar": ("reactive_power", 1e3),
    "V": ("voltage", 1.0), "kV": ("voltage", 1e3),
    "A": ("current", 1.0),
    "Ohm": ("resistance", 1.0), "ohm": ("resistance", 1.0), "mOhm": ("resistance", 1e-3),
    "V/A": ("resistance", 1.0),
    "H": ("inductance", 1.0), "mH": ("inductance", 1e-3), "uH": ("inductance", 1e-6),
    "F": ("capacitance", 1.0), "mF": ("capacitance", 1e-3), "uF": ("capacitance", 1e-6),
    "Hz/kW": ("droop_ac", 1.0), "Hz/W": ("droop_ac", 1e3),
    "V/kvar": ("droop_q", 1e-3), "V/var": ("droop_q", 1.0),
    "rad/Hz": ("gain_ac", 1.0), "rad/V": ("gain_dc", 1.0),
    "1/s": ("rate", 1.0), "rad/s": ("angular_frequency", 1.0),
    "%": ("fraction", 0.01),
    "km": ("length", 1.0), "m": ("length", 1e-3),
}

CANONICAL = {dim: unit for unit, (dim, factor) in UNITS.items() if factor == 1.0 and unit not in ("ohm", "V/A")}
CANONICAL["fraction"] = "%"  # written in per cent, computed as a fraction (1 = 100 %)

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/%]+)?\s*$")


class QuantityError(ValueError):
    """A value is not a number with a unit of the expected dimension."""


def parse_quantity(value, dimension: str, *, bare_ok: bool = False) -> float:
    """Read ``value`` as a finite quantity of ``dimension`` and return it in the canonical unit.

    Parameters
    ----------
    value : str or float
        ``"10 ms"``, ``"60 deg"``, or a bare number.
    dimension : str
        Expected dimension (a value of :data:`UNITS`), or ``"dimensionless"``.
    bare_ok : bool
        Accept a bare number as already in the canonical unit (command-line ``--set``).

    Raises
    ------
    QuantityError
        With a message saying what was expected (also for NaN, an infinity, or a number beyond the floats).
    """
    try:
        out = _parse(value, dimension, bare_ok)
    except OverflowError:  # an integer beyond the floats
        out = math.inf
    if not math.isfinite(out):
        raise QuantityError(f"must be a finite number, got {value!r}")
    return out


def parse_number(text: str, *, whole: bool = False, low: float | None = None, high: float | None = None,
                 above: float | None = None, below: float | None = None) -> float | int:
    """``text`` (a bare number, as a command line gives it) as a finite number within the bounds given.

    Parameters
    ----------
    text : str
        E.g. ``"0.5"``, or ``"3"`` for a whole number.
    whole : bool
        A whole number (returned as int); else a float.
    low, high : float, optional
        Inclusive bounds (None: none).
    above, below : float, optional
        Exclusive bounds (None: none).

    Raises
    ------
    ValueError
        Saying what was expected and what was given (``expected a number > 0 and <= 1, got 'nan'``), also for
        NaN, an infinity, or a number beyond the floats.
    """
    try:
        value = int(text) if whole else float(text)
    except (TypeError, ValueError):
        value = None
    if value is not None and (whole or math.isfinite(value)) and (low is None or value >= low) \
            and (high is None or value <= high) and (above is None or value > above) \
            and (below is None or value < below):
        return value
    bounds = " and ".join(f"{op} {v:g}" if isinstance(v, float) else f"{op} {v}"
                          for op, v in ((">=", low), ("<=", high), (">", above), ("<", below)) if v is not None)
    if whole and low is not None and high is not None and above is None and below is None:
        what = f"a whole number from {low} to {high}"
    elif whole:
        what = f"a whole number {bounds}".rstrip()
    else:
        what = f"a number {bounds}" if bounds else "a finite number"
    raise ValueError(f"expected {what}, got {text!r}")


def _parse(value, dimension: str, bare_ok: bool) -> float:
    if dimension == "dimensionless":
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise QuantityError(f"expected a number, got {value!r}")
        try:
            return float(value)
        except ValueError:
            raise QuantityError(f"expected a number, got {value!r}") from None
    canonical = CANONICAL[dimension]
    if isinstance(value, bool):
        raise QuantityError(f"expected a {dimension} like '1 {canonical}', got {value!r}")
    if isinstance(value, (int, float)):
        if bare_ok:
            return float(value)
        raise QuantityError(f"{value!r} has no unit; write it as '{value} {canonical}' (a {dimension})")
    match = _QUANTITY.match(str(value))
    if not match:
        raise QuantityError(f"expected a {dimension} like '1 {canonical}', got {value!r}")
    number, unit = float(match.group(1)), match.group(2)
    if unit is None:
        if bare_ok:
            return number
        raise QuantityError(f"{value!r} has no unit; write it as '{value} {canonical}' (a {dimension})")
    if unit not in UNITS:
        raise QuantityError(f"unknown unit {unit!r} in {value!r}; a {dimension} takes e.g. '{canonical}'")
    dim, factor = UNITS[unit]
    if dim != dimension:
        raise QuantityError(f"wrong unit: {value!r} is a {dim}, expected a {dimension} (e.g. '{canonical}')")
    return number * factor
