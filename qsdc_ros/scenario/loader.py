"""Finding, reading and overriding scenario files.

A scenario file is YAML with ``name``, ``title``, ``paper``, ``kind``,
``controllers``, ``settings`` (run settings, each overridable by ``--set``) and
the kind's own keys. Built-in scenarios live in ``qsdc_ros/scenarios/``; any
path to a ``.yaml`` file works too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import yaml

from ..quantum.register import INTEGRATORS
from .errors import ScenarioError
from .quantities import QuantityError, parse_quantity
from .reader import MISSING, Section

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"

INTEGRATORS = ("first-order", "exact")
LINK_KEY_SOURCES = ("pre-shared", "bb84")

#: setting kinds that take one of a few words
CHOICES = {"integrator": INTEGRATORS, "link_keys": LINK_KEY_SOURCES}

#: settings every time-stepped scenario has: name -> (dimension or type, help)
COMMON_SETTINGS: dict[str, tuple[str, str]] = {
    "dt": ("time", "control step (s)"),
    "t_end": ("time", "simulated duration (s)"),
    "shots": ("count", "measurement shots per twin and step; 0 = exact expectations"),
    "seed": ("integer", "seed of every random stream of the run"),
    "integrator": ("integrator", "Lindblad step: first-order (the paper's) or exact"),
    "key_seed": ("integer", "pre-shared secret from which the per-link keys of qsdc-keyed derive"),
    "link_keys": ("link_keys", "qsdc-keyed's link keys: pre-shared (from key_seed) or bb84 (exchanged first)"),
    "bb84_qubits": ("count", "qubits each BB84 exchange sends per directed link"),
    "check_fraction": ("fraction", "fraction of steps per link that are check pairs, in [0, 1) (qsdc-keyed)"),
    "channel_noise": ("probability", "depolarizing probability per transmitted qubit, in [0, 1]"),
}

#: settings a scenario file may leave out
SETTING_DEFAULTS = {"key_seed": 20261213, "link_keys": "pre-shared", "bb84_qubits": 32768,
                    "check_fraction": 0.0, "channel_noise": 0.0}

#: kind -> (extra settings, spec parser, plant model)
KINDS: dict[str, tuple[dict[str, tuple[str, str]], Callable[[Section, dict], Any], str]] = {}


def register_kind(kind: str, settings: dict[str, tuple[str, str]], parser: Callable[[Section, dict], Any],
                  model: str | None = None) -> None:
    """Make scenario files of ``kind`` loadable.

    Parameters
    ----------
    kind : str
        The value of a scenario file's ``kind`` key.
    settings : dict
        The kind's settings beyond the common ones: name -> (dimension or type, help).
    parser : callable
        ``parser(top, settings)`` reads the kind's own keys; ``settings`` are the run
        settings in canonical units, ``--set`` overrides applied (a family such as
        ``ac-ring`` builds its network from them).
    model : str, optional
        The plant model the kind's spec runs on (``phase``, ``ac``, ``dc``, ``eve``);
        ``kind`` itself when omitted. Plants, metrics and plots dispatch on it.
    """
    KINDS[kind] = (settings, parser, model or kind)


@dataclass
class Scenario:
    """A loaded scenario: run settings (canonical units) and the kind's spec."""

    name: str
    title: str
    paper: str
    kind: str
    controllers: tuple[str, ...]
    settings: dict[str, Any]
    spec: Any
    source: str
    overrides: dict[str, Any] = field(default_factory=dict)

    @property
    def model(self) -> str:
        """The plant model of the kind: ``phase``, ``ac``, ``dc`` or ``eve`` (``ac-ring`` runs on ``ac``)."""
        return KINDS[self.kind][2]

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(t_end / dt)."""
        return int(round(self.settings["t_end"] / self.settings["dt"]))


def _parse_setting(kind: str, value: Any, source: str, key: str, from_cli: bool) -> Any:
    try:
        if kind in ("count", "integer"):
            if isinstance(value, str):
                value = int(value) if value.strip().lstrip("-").isdigit() else value
            if isinstance(value, bool) or not isinstance(value, int):
                raise QuantityError(f"expected a whole number, got {value!r}")
            if kind == "count" and value < 0:
                raise QuantityError(f"must be >= 0, got {value}")
            return value
        if kind == "ring_size":
            value = _parse_setting("count", value, source, key, from_cli)
            if value < 3:
                raise QuantityError(f"a ring needs at least 3 members, got {value}")
            return value
        if kind in CHOICES:
            if value not in CHOICES[kind]:
                raise QuantityError(f"{value!r} is not one of {', '.join(CHOICES[kind])}")
            return value
        if kind in ("dimensionless", "fraction", "probability"):
            out = parse_quantity(value, "dimensionless")
            if kind == "fraction" and not 0.0 <= out < 1.0:
                raise QuantityError(f"must lie in [0, 1), got {value!r}")
            if kind == "probability" and not 0.0 <= out <= 1.0:
                raise QuantityError(f"must lie in [0, 1], got {value!r}")
            return out
        out = parse_quantity(value, kind, bare_ok=from_cli)
        if not math.isfinite(out):
            raise QuantityError(f"must be finite, got {value!r}")
        return out
    except QuantityError as exc:
        raise ScenarioError(source, key, str(exc)) from None


def parse_assignments(items) -> dict[str, str]:
    """``["t_end=2", "dt=5 ms"]`` (``--set`` values) -> ``{"t_end": "2", "dt": "5 ms"}``."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise ScenarioError("--set", str(item), "a setting is KEY=VALUE")
        key, value = item.split("=", 1)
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
        if not candidate.is_file():
            raise ScenarioError(str(candidate), "", "no such scenario file")
        return candidate
    path = SCENARIO_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        known = ", ".join(available_scenarios())
        raise ScenarioError(name_or_path, "", f"unknown scenario; built-in scenarios are: {known} (or give a .yaml path)")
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
    # make sure the built-in kinds are registered
    from . import kinds  # noqa: F401

    path = resolve_scenario_path(name_or_path)
    source = str(path)
    try:
        with open(path) as fh:
            data = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise ScenarioError(source, "", f"not valid YAML: {exc}") from None
    top = Section(data if data is not None else {}, source)
    kind = top.text("kind", tuple(KINDS))
    extra_settings, parser, _model = KINDS[kind]
    schema = {**COMMON_SETTINGS, **extra_settings} if kind not in ("eve",) else extra_settings
    settings_section = top.section("settings")
    settings_section.unknown_keys(schema)
    settings = {}
    for name, (dimension, _help) in schema.items():
        raw = settings_section.raw(name, SETTING_DEFAULTS.get(name, MISSING))
        settings[name] = _parse_setting(dimension, raw, source, f"settings.{name}", False)
    applied = {}
    for name, value in (overrides or {}).items():
        if name not in schema:
            raise ScenarioError("--set", name, f"unknown setting for a {kind} scenario; known: {', '.join(schema)}")
        settings[name] = applied[name] = _parse_setting(schema[name][0], value, "--set", name, True)
    if "dt" in settings and settings["dt"] <= 0:
        raise ScenarioError(source, "settings.dt", f"must be > 0, got {settings['dt']}")
    if "t_end" in settings and settings["t_end"] <= 0:
        raise ScenarioError(source, "settings.t_end", f"must be > 0, got {settings['t_end']}")
    from ..control.registry import names as controller_names

    controllers = tuple(top.raw("controllers"))
    for c in controllers:
        if c not in controller_names():
            raise top.error("controllers", f"unknown controller {c!r}; known: {', '.join(controller_names())}")
    return Scenario(
        name=top.text("name"), title=top.text("title"), paper=top.text("paper", default=""), kind=kind,
        controllers=controllers, settings=settings, spec=parser(top, settings), source=source, overrides=applied)
