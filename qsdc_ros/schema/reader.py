"""A typed, path-tracking view of a parsed YAML mapping.

Every accessor raises :class:`ScenarioError` naming the file and the dotted key,
so a broken file always gives one clear message.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import yaml

from .errors import ScenarioError
from .quantities import CANONICAL, QuantityError, parse_quantity

MISSING = _MISSING = object()  # "no default": the key is required
#: libyaml's loader where PyYAML has it: the same documents, parsed ~10x faster
YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def yaml_problem(exc: yaml.YAMLError) -> str:
    """What a YAML parser found wrong, on one line, with the line and column (1-based) where it did."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        what = ", ".join(part for part in (exc.context, exc.problem) if part) or "malformed"
        return f"{what} at line {mark.line + 1}, column {mark.column + 1}" if mark else what
    if isinstance(exc, yaml.reader.ReaderError):  # libyaml gives the character as a number, PyYAML as text
        code = exc.character if isinstance(exc.character, int) else ord(exc.character)
        return f"character U+{code:04X} at position {exc.position} is not allowed in YAML"
    return " ".join(str(exc).split())


def load_yaml(path, what: str = "file") -> Any:
    """The parsed YAML document of the file ``path`` (None when it is empty).

    Parameters
    ----------
    path : path-like
    what : str
        What the file should be, for messages ("scenario file", "plan", ...).

    Raises
    ------
    ScenarioError
        Naming the file, on one line: it is missing, a directory, unreadable, not UTF-8 text or not YAML.
    """
    path, source = Path(path), str(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise ScenarioError(source, "", f"cannot read the {what}: no such file") from None
    except IsADirectoryError:
        raise ScenarioError(source, "", f"cannot read the {what}: it is a directory") from None
    except OSError as exc:
        raise ScenarioError(source, "", f"cannot read the {what}: {exc.strerror or exc}") from None
    try:
        return _copy(_parse(raw))
    except UnicodeDecodeError as exc:
        raise ScenarioError(source, "", f"not UTF-8 text (byte {exc.start} is 0x{raw[exc.start]:02x}); a {what} "
                                        f"is YAML text") from None
    except yaml.YAMLError as exc:
        raise ScenarioError(source, "", f"not valid YAML: {yaml_problem(exc)}") from None
    except RecursionError:
        raise ScenarioError(source, "", "not valid YAML: nested too deeply") from None


@functools.lru_cache(maxsize=32)
def _parse(raw: bytes) -> Any:
    """The YAML document of the UTF-8 bytes ``raw``: a function of the bytes alone, so the same file (a built-in
    scenario, the parameter file of every size of a sweep) is parsed once; callers get copies (:func:`_copy`)."""
    return yaml.load(raw.decode("utf-8"), Loader=YAML_LOADER)


def _copy(node: Any) -> Any:
    """A copy of a parsed YAML document (mappings, lists, scalars), several times faster than copy.deepcopy."""
    if isinstance(node, dict):
        return {k: _copy(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_copy(v) for v in node]
    return node


def id_ranges(ids: Iterable[int]) -> str:
    """Ids for a one-line message, runs of consecutive ids shortened: [1, 2, 3, 7] -> '1-3, 7'."""
    out, ids = [], sorted(ids)
    start = prev = None
    for i in [*ids, None]:
        if start is not None and prev is not None and i == prev + 1:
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

    def quantity(self, name, dimension: str, default: Any = _MISSING, above: float | None = None,
                 at_least: float | None = None) -> float:
        """The value of ``name`` as a quantity of ``dimension`` in its canonical unit, > ``above`` and >=
        ``at_least`` (canonical unit) when given."""
        if name not in self.data and default is not _MISSING:
            return default
        try:
            out = parse_quantity(self.raw(name), dimension)
        except QuantityError as exc:
            raise self.error(name, str(exc)) from None
        unit = CANONICAL.get(dimension, "")
        if above is not None and not out > above:
            raise self.error(name, f"must be > {above:g} {unit}, got {self.raw(name)!r}")
        if at_least is not None and not out >= at_least:
            raise self.error(name, f"must be >= {at_least:g} {unit}, got {self.raw(name)!r}")
        return out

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

    def section(self, name, default: Any = _MISSING) -> Section:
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

    def sections(self, name) -> list[Section]:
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
