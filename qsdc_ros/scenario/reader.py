"""A typed, path-tracking view of a parsed YAML mapping.

Every accessor raises :class:`ScenarioError` naming the file and the dotted key,
so a broken file always gives one clear message.
"""

from __future__ import annotations

from typing import Any, Iterable

from .errors import ScenarioError
from .quantities import QuantityError, parse_quantity

MISSING = _MISSING = object()  # "no default": the key is required


def id_ranges(ids: Iterable[int]) -> str:
    """Ids for a one-line message, runs of consecutive ids shortened: [1, 2, 3, 7] -> '1-3, 7'."""
    out, ids = [], sorted(ids)
    start = prev = None
    for i in ids + [None]:
        if start is not None and i == prev + 1:
            prev = i
            continue
        if start is not None:
            out.append(str(start) if start == prev else f"{start}-{prev}")
        start = prev = i
    return ", ".join(out)


class Section:
    """One mapping of a scenario or parameter file.

    Parameters
    ----------
    data : dict
        The parsed mapping.
    source : str
        File name, for messages.
    path : str
        Dotted key path of this mapping inside the file ("" at top level).
    """

    def __init__(self, data: Any, source: str, path: str = ""):
        if not isinstance(data, dict):
            raise ScenarioError(source, path, f"expected a mapping of keys, got {type(data).__name__}")
        self.data, self.source, self.path = data, source, path

    def key(self, name) -> str:
        """The dotted path of ``name`` inside this section (for error messages)."""
        return f"{self.path}.{name}" if self.path else str(name)

    def error(self, name, problem: str) -> ScenarioError:
        """A ScenarioError naming the file, the key ``name`` and the ``problem``."""
        return ScenarioError(self.source, self.key(name), problem)

    def has(self, name) -> bool:
        """True when the section sets ``name``."""
        return name in self.data

    def raw(self, name, default: Any = _MISSING) -> Any:
        """The value of ``name`` as written; ``default`` when absent, a ScenarioError when required and absent."""
        if name in self.data:
            return self.data[name]
        if default is _MISSING:
            raise self.error(name, "missing key")
        return default

    def quantity(self, name, dimension: str, default: Any = _MISSING) -> float:
        """The value of ``name`` as a quantity of ``dimension`` in its canonical unit."""
        if name not in self.data and default is not _MISSING:
            return default
        try:
            return parse_quantity(self.raw(name), dimension)
        except QuantityError as exc:
            raise self.error(name, str(exc)) from None

    def integer(self, name, default: Any = _MISSING, minimum: int | None = None) -> int:
        """``name`` as an int (booleans refused), at least ``minimum`` when given."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(name, f"expected a whole number, got {value!r}")
        if minimum is not None and value < minimum:
            raise self.error(name, f"must be >= {minimum}, got {value}")
        return value

    def number(self, name, default: Any = _MISSING, low: float | None = None, high: float | None = None) -> float:
        """``name`` as a dimensionless number, within [``low``, ``high``] when given."""
        value = self.raw(name, default)
        try:
            out = parse_quantity(value, "dimensionless")
        except QuantityError as exc:
            raise self.error(name, str(exc)) from None
        if (low is not None and out < low) or (high is not None and out > high):
            raise self.error(name, f"must lie in [{low}, {high}], got {out}")
        return out

    def text(self, name, choices: Iterable[str] | None = None, default: Any = _MISSING) -> str:
        """``name`` as a string, one of ``choices`` when given."""
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise self.error(name, f"expected text, got {value!r}")
        if choices is not None and value not in choices:
            raise self.error(name, f"{value!r} is not one of {', '.join(choices)}")
        return value

    def section(self, name, default: Any = _MISSING) -> "Section":
        """The mapping ``name`` as a Section of its own."""
        return Section(self.raw(name, default), self.source, self.key(name))

    def items(self, name) -> list:
        """The list ``name`` (empty when absent)."""
        value = self.raw(name, [])
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.error(name, f"expected a list, got {type(value).__name__}")
        return value

    def sections(self, name) -> list["Section"]:
        """Each mapping of the list ``name`` as a Section."""
        return [Section(item, self.source, f"{self.key(name)}[{k}]") for k, item in enumerate(self.items(name))]

    def id_list(self, name, known_ids: Iterable[int]) -> list[int]:
        """A list of DER ids, each checked against ``known_ids``."""
        known = set(known_ids)
        ids = self.items(name)
        for der in ids:
            if isinstance(der, bool) or not isinstance(der, int):
                raise self.error(name, f"DER id {der!r} is not a whole number")
            if der not in known:
                raise self.error(name, f"unknown DER id {der}; the DERs are {id_ranges(known)}")
        return list(ids)

    def unknown_keys(self, allowed: Iterable[str]) -> None:
        """Refuse keys that are not in ``allowed`` (a typo should not pass silently)."""
        allowed = set(allowed)
        for name in self.data:
            if name not in allowed:
                raise self.error(name, f"unknown key; expected one of {', '.join(sorted(allowed))}")
