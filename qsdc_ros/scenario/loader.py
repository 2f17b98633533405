"""Finding, reading and overriding scenario files.

A scenario file is YAML with ``name``, ``title``, ``paper``, ``kind``,
``controllers``, ``settings`` (run settings, each overridable by ``--set``) and
the kind's own keys. Built-in scenarios live in ``qsdc_ros/data/scenarios/``; any
path to a ``.yaml`` file works too. The settings load once, into the kind's
settings class (:class:`~qsdc_ros.schema.settings.RunSettings`, or a subclass
with the kind's own), which every reader takes as attributes.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import yaml

from ..control.registry import names as controller_names
from ..link.scenario_links import link_model, lossy, scenario_attempts
from ..schema.errors import ScenarioError, located
from ..schema.eve import EveSettings
from ..schema.quantities import QuantityError
from ..schema.reader import Section, load_yaml
from ..schema.settings import AUTO, RunSettings, Settings, help_lines, markdown_rows

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "data" / "scenarios"

#: the most DERs a scenario may have: the largest shipped and benchmarked network has 1500 (``ac-ring``,
#: M = 500); the AC plant is dense in the buses (10 000 buses: 1.6 GB per complex matrix)
MAX_DERS = 10_000


class Kind(NamedTuple):
    """A kind of scenario file: its settings' class, the parser of its own keys, its plant model."""

    settings: type[RunSettings] | type[EveSettings]
    parser: Callable[[Section, Any], Any]
    model: str


#: kind -> what loads and runs it (:func:`register_kind`)
KINDS: dict[str, Kind] = {}


def register_kind(kind: str, settings: type[RunSettings] | type[EveSettings], parser: Callable[[Section, Any], Any],
                  model: str | None = None) -> None:
    """Make scenario files of ``kind`` loadable.

    Parameters
    ----------
    kind : str
        The value of a scenario file's ``kind`` key.
    settings : type
        The kind's settings: :class:`~qsdc_ros.schema.settings.RunSettings` for a time-stepped kind, or a subclass
        that adds the kind's own (a family's size), or :class:`~qsdc_ros.schema.eve.EveSettings` for the
        experiment that is not time-stepped (``eve``).
    parser : callable
        ``parser(top, settings)`` reads the kind's own keys; ``settings`` are the run's settings (an instance of
        ``settings``), ``--set`` overrides applied (a family such as ``ac-ring`` builds its network from them).
    model : str, optional
        The plant model the kind's spec runs on (``phase``, ``ac``, ``dc``, ``eve``);
        ``kind`` itself when omitted. Plants, metrics and plots dispatch on it.
    """
    KINDS[kind] = Kind(settings, parser, model or kind)


@dataclass
class Scenario:
    """A loaded scenario: run settings (canonical units) and the kind's spec."""

    name: str
    title: str
    paper: str
    kind: str
    controllers: tuple[str, ...]
    #: built once from the file and ``--set``, read as attributes (``settings.dt``); an EveSettings for kind eve
    settings: RunSettings | EveSettings
    spec: Any
    source: str
    #: the ``--set`` overrides as parsed values, in the order given
    overrides: dict[str, Any] = field(default_factory=dict)
    #: fiber length (km) of the communication links the file's ``fiber_km`` table names, by undirected (i, j), i < j
    link_lengths: dict[tuple[int, int], float] = field(default_factory=dict)
    #: one line per setting given that changes nothing under the others (:func:`settings_without_effect`)
    notes: list[str] = field(default_factory=list)

    @property
    def model(self) -> str:
        """The plant model of the kind: ``phase``, ``ac``, ``dc`` or ``eve`` (``ac-ring`` runs on ``ac``)."""
        return KINDS[self.kind].model

    def culprit(self, name: str) -> tuple[str, str]:
        """(source, key) of setting ``name`` for an error: its ``--set`` override, or its key in the file."""
        return ("--set", name) if name in self.overrides else (self.source, f"settings.{name}")

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(t_end / dt) (1 to :data:`~qsdc_ros.schema.settings.MAX_STEPS`, as the
        loader checks); ValueError for a scenario that is not time-stepped."""
        if not isinstance(self.settings, RunSettings):
            raise ValueError(f"{self.name} is not time-stepped: it has no control steps")
        return self.settings.n_steps

    @property
    def run_settings(self) -> RunSettings:
        """:attr:`settings` of a time-stepped scenario (``dt``, ``t_end``, ...); ValueError for one that is not."""
        if not isinstance(self.settings, RunSettings):
            raise ValueError(f"{self.name} is not time-stepped: it has no run settings")
        return self.settings

    @property
    def eve_settings(self) -> EveSettings:
        """:attr:`settings` of an ``eve`` scenario (``phase``, ``shots``, ...); ValueError for another kind."""
        if not isinstance(self.settings, EveSettings):
            raise ValueError(f"{self.name} is not of kind eve: it has no eavesdropper-experiment settings")
        return self.settings

    @property
    def der_ids(self) -> list[int]:
        """The DER ids, 1-based."""
        spec = self.spec
        return spec.params.ids if hasattr(spec, "params") else spec.ids

    @property
    def communication_edges(self) -> tuple[tuple[int, int], ...]:
        """The communication graph: undirected (i, j) DER pairs."""
        spec = self.spec
        return spec.params.communication if hasattr(spec, "params") else spec.edges


def settings_groups() -> list[tuple[str, type[Settings], tuple[str, ...]]]:
    """The settings by the kinds that take them, as (kinds, class, names): every time-stepped kind's, then each
    registered kind's own (a family's size), then those of a kind that has other settings (``eve``)."""
    out: list[tuple[str, type[Settings], tuple[str, ...]]] = [("every time-stepped kind", RunSettings,
                                                              RunSettings.names())]
    others = []
    for kind, k in KINDS.items():
        if issubclass(k.settings, RunSettings):
            own = tuple(n for n in k.settings.names() if n not in RunSettings.names())
            if own:
                out.append((kind, k.settings, own))
        else:
            others.append((kind, k.settings, k.settings.names()))
    return out + others


def settings_help() -> str:
    """``qsdc run --help``'s list of the settings ``--set`` takes, by kind, with units and defaults."""
    lines = ["Settings for --set KEY=VALUE: a bare number is in the unit shown, or give one (dt='5 ms'). Every "
             "time-stepped scenario takes:"]
    for kinds, cls, names in settings_groups():
        if cls is not RunSettings:
            lines.append(f"{kinds} scenarios also take:" if issubclass(cls, RunSettings)
                         else f"{kinds} scenarios take only:")
        lines += help_lines(cls, names)
    return "\n".join(lines)


def settings_table() -> str:
    """The settings as Markdown: a table of the time-stepped kinds' settings (a kind's own marked), then one per
    kind with other settings (docs/cli.md holds it; tests/cli/test_cli.py checks that it is this)."""
    head = ["| key | unit | takes | default | meaning |", "|---|---|---|---|---|"]
    lines = list(head)
    for kinds, cls, names in settings_groups():
        if issubclass(cls, RunSettings):
            lines += markdown_rows(cls, names, "" if cls is RunSettings else f"{kinds} only: ")
        else:
            lines += ["", f"A scenario of kind `{kinds}` takes only these:", "", *head, *markdown_rows(cls, names)]
    return "\n".join(lines) + "\n"


def parse_assignments(items) -> dict[str, str]:
    """``["t_end=2", "dt=5 ms"]`` (``--set`` values) -> ``{"t_end": "2", "dt": "5 ms"}``."""
    out = {}
    for item in items or []:
        key, eq, value = str(item).partition("=")
        if not eq or not key.strip():
            raise ScenarioError("--set", "", f"a setting is KEY=VALUE, e.g. t_end=20, got {item!r}")
        out[key.strip()] = value.strip()
    return out


def available_scenarios() -> dict[str, str]:
    """Built-in scenario names and their one-line titles."""
    out = {}
    for path in sorted(SCENARIO_DIR.glob("*.yaml")):
        with open(path) as fh:
            data = yaml.safe_load(fh) or {}
        controllers = ", ".join(data.get("controllers", []))
        out[path.stem] = f"{data.get('title', '')} [{data.get('paper', '')}; {controllers}]"
    return out


def resolve_scenario_path(name_or_path: str) -> Path:
    """The file of a built-in scenario name, or ``name_or_path`` itself when it is a .yaml path."""
    candidate = Path(name_or_path)
    if candidate.suffix in (".yaml", ".yml"):
        return candidate  # load_yaml says what is wrong with it, if anything
    path = SCENARIO_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        known = ", ".join(available_scenarios())
        raise ScenarioError(name_or_path, "",
                            f"unknown scenario; built-in scenarios are: {known} (or give a .yaml path)")
    return path


def load_scenario(name_or_path: str, overrides: Mapping[str, str] | None = None) -> Scenario:
    """Load a built-in scenario by name, or a scenario file by path.

    Parameters
    ----------
    name_or_path : str
        ``three-node`` etc. (see ``qsdc scenarios``) or a path ending in ``.yaml``.
    overrides : mapping of str to str, optional
        ``--set`` values, e.g. ``{"t_end": "20", "dt": "5 ms"}``; bare numbers are
        in the canonical unit (s, rad, ...).

    Raises
    ------
    ScenarioError
        Naming the file and the key, for every defect found.
    """
    path = resolve_scenario_path(name_or_path)
    source = str(path)
    data = load_yaml(path, "scenario file")
    top = Section(data if data is not None else {}, source)
    kind = top.text("kind", tuple(KINDS))
    settings_of, parser, _model = KINDS[kind]
    settings, applied = settings_of.load(top.section("settings"), overrides or {},
                                         f"{'an' if kind[0] in 'aeiou' else 'a'} {kind} scenario")
    controllers = _controllers(top)
    spec = parser(top, settings)
    n_ders = len(getattr(spec, "ids", ()))
    if n_ders > MAX_DERS:
        size = settings_of.size_setting()
        where = (source, "") if size is None else ("--set", size) if size in applied else (source, f"settings.{size}")
        raise ScenarioError(*where, f"{n_ders} DERs; a scenario has at most {MAX_DERS}")
    scenario = Scenario(
        name=top.text("name"), title=top.text("title"), paper=top.text("paper", default=""), kind=kind,
        controllers=controllers, settings=settings, spec=spec, source=source, overrides=applied)
    if "fiber_km" in top.data:
        scenario.link_lengths = _link_lengths(top, scenario.communication_edges)
    scenario.notes = settings_without_effect(scenario)
    capped = attempts_capped(scenario)
    # warned from this line, not the caller's: Python shows a warning once per line and text, so a command that
    # loads the scenario again (a sweep, a ROS run's plan) says it once
    for note in scenario.notes:
        warnings.warn(note, SettingWithoutEffect, stacklevel=1)
    for note in capped:
        warnings.warn(note, AttemptsCapped, stacklevel=1)
    scenario.notes += capped
    return scenario


class SettingWithoutEffect(UserWarning):
    """A setting given that changes nothing under the scenario's other settings: the run goes on without it."""


class AttemptsCapped(UserWarning):
    """``copy_attempts=auto`` on a link where even the most attempts miss ``copy_miss_target``: the run goes on
    with the most."""


def attempts_capped(scenario: Scenario) -> list[str]:
    """One line per link on which ``copy_attempts=auto`` took the most attempts and still misses the target."""
    if not isinstance(scenario.settings, RunSettings):
        return []
    chosen = scenario_attempts(scenario.settings, scenario.communication_edges, scenario.link_lengths)
    return chosen.warnings() if chosen is not None else []


#: the settings of key_mode=otp, and of the BB84 blocks that refill its pools
OTP_SETTINGS = ("key_pool_bits", "key_blocks", "key_block_pulses", "key_pool_intercept", "key_relay")


def settings_without_effect(scenario: Scenario) -> list[str]:
    """One line for each setting given a value other than its default that changes nothing under the scenario's
    other settings, naming where it was given and why.

    Those are: the fiber length (``fiber_km``) on a profile without fiber loss (``link=ideal``), and when the
    file's ``fiber_km`` table gives every link its length; ``copy_attempts`` over links that deliver every copy
    (``link=ideal``) with ``key_mode=stream`` (with ``otp`` it sizes the pads); ``copy_miss_target`` without
    ``copy_attempts=auto``; the settings of ``key_mode=otp``
    with ``stream``, and with ``otp`` those of the BB84 blocks over links that make none (``link=ideal``: the pools
    hold their pre-shared bits only).
    """
    s, lengths = scenario.settings, scenario.link_lengths
    if not isinstance(s, RunSettings):  # eve-single-qubit: no links
        return []
    link, stream = f"link={s.link}", s.key_mode == "stream"
    lossless = link_model(s, 0, 0).attenuation_db_per_km == 0
    ideal = not lossy(s, lengths)
    why = {}
    if lossless:
        why["fiber_km"] = f"has no effect with {link}: it loses nothing at any length"
    elif {tuple(sorted(e)) for e in scenario.communication_edges} <= set(lengths):
        why["fiber_km"] = f"has no effect: the fiber_km table of {scenario.source} gives every link its length"
    if ideal and stream:
        why["copy_attempts"] = f"has no effect with {link} and key_mode=stream: every copy arrives at its first attempt"
    if s.copy_attempts != AUTO:
        why["copy_miss_target"] = "has no effect: it is a setting of copy_attempts=auto"
    for name in OTP_SETTINGS:
        if stream:
            why[name] = "has no effect with key_mode=stream: it is a setting of key_mode=otp"
        elif ideal and name not in ("key_pool_bits", "key_relay"):
            why[name] = f"has no effect with {link}: no BB84 block refills the key pools (they hold the pre-shared " \
                        f"bits only)"
    # (a file's fiber_km table is not named: it is the grid's data, which takes effect with a lossy profile)
    changed = s.changed()
    return [located(*scenario.culprit(name), problem) for name, problem in why.items() if name in changed]


def _link_lengths(top: Section, edges) -> dict[tuple[int, int], float]:
    """The file's ``fiber_km`` table: ``"i-j": length`` per communication link (km), e.g. ``{"1-2": 12 km}``."""
    table = top.section("fiber_km")
    known = {tuple(sorted(e)) for e in edges}
    out = {}
    for name, value in table.data.items():
        parts = str(name).split("-")
        if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
            raise table.error(name, "a link is written 'i-j' with two DER ids, e.g. '1-2'")
        low, high = sorted(int(p) for p in parts)
        link = (low, high)
        if link not in known:
            raise table.error(name, f"DERs {link[0]} and {link[1]} have no communication link")
        try:
            out[link] = RunSettings.setting("fiber_km").parse(value, False)
        except QuantityError as exc:
            raise table.error(name, str(exc)) from None
    return out


def _controllers(top: Section) -> tuple[str, ...]:
    """The ``controllers`` list of a scenario file: at least one, each a registered controller."""
    known = controller_names()
    value = top.raw("controllers")
    if not isinstance(value, list) or not value:
        raise top.error("controllers", f"expected a list of controller names, e.g. [{', '.join(known[:2])}], got "
                                       f"{value!r}")
    for c in value:
        if not isinstance(c, str) or c not in known:
            raise top.error("controllers", f"unknown controller {c!r}; known: {', '.join(known)}")
    return tuple(value)
