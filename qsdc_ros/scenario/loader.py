"""Finding, reading and overriding scenario files.

A scenario file is YAML with ``name``, ``title``, ``paper``, ``kind``,
``controllers``, ``settings`` (run settings, each overridable by ``--set``) and
the kind's own keys. Built-in scenarios live in ``qsdc_ros/scenarios/``; any
path to a ``.yaml`` file works too.
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import yaml

from ..control.registry import names as controller_names
from ..link.scenario_links import link_model, lossy
from ..quantum.register import INTEGRATORS
from ..spec.errors import ScenarioError, located
from ..spec.params import PARAMS_DIR
from ..spec.quantities import QuantityError, parse_quantity
from ..spec.reader import MISSING, Section, load_yaml

SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"

LINK_KEY_SOURCES = ("pre-shared", "bb84")
#: how qsdc-keyed spends its keys: a stream expanded from the link secret, or one-time pads from a key pool
KEY_MODES = ("stream", "otp")
#: what refills a key pool: block-level decoy-state BB84 blocks, or the project's per-pulse BB84
KEY_BLOCKS = ("block-level", "per-pulse")

#: setting kinds that take one of a few words
CHOICES = {"integrator": INTEGRATORS, "link_keys": LINK_KEY_SOURCES, "key_mode": KEY_MODES, "key_blocks": KEY_BLOCKS}

#: the longest run a scenario may ask for: round(t_end / dt) steps. The longest shipped run is 30 000 steps
#: (``qsdc bench memory``: 300 s of the 1500-DER ring at dt = 10 ms); 10^7 steps of 10 ms are 28 simulated hours
MAX_STEPS = 10 ** 7
#: the most DERs a scenario may have: the largest shipped and benchmarked network has 1500 (``ac-ring``,
#: M = 500); the AC plant is dense in the buses (10 000 buses: 1.6 GB per complex matrix)
MAX_DERS = 10_000

#: the range of a seed: the seeds are packed as signed 64-bit integers into what is hashed (link secrets, check
#: outcomes, an eavesdropper's choices)
INT64 = (-2 ** 63, 2 ** 63 - 1)

#: settings every time-stepped scenario has: name -> (dimension or type, help[, (lowest, highest) of a number])
COMMON_SETTINGS: dict[str, tuple] = {
    "dt": ("time", "control step (s)"),
    "t_end": ("time", "simulated duration (s)"),
    # the shot count is the binomial draw's n, a 64-bit integer
    "shots": ("count", "measurement shots per twin and step; 0 = exact expectations", (0, 10 ** 18)),
    "seed": ("integer", "seed of every random stream of the run", (0, INT64[1])),
    "integrator": ("integrator", "Lindblad step: first-order (the paper's) or exact"),
    "key_seed": ("integer", "pre-shared secret from which the per-link keys of qsdc-keyed derive", INT64),
    "link_keys": ("link_keys", "qsdc-keyed's link keys: pre-shared (from key_seed) or bb84 (exchanged first)"),
    # each side holds a few bytes per qubit of every link it has
    "bb84_qubits": ("count", "qubits each BB84 exchange sends per directed link", (1, 10 ** 6)),
    "key_mode": ("key_mode", "qsdc-keyed's keys: stream (expanded from the link secret by BLAKE2b, HMAC tags) or otp "
                             "(one-time pads from a key pool per link refilled by BB84, Wegman-Carter tags)"),
    "key_pool_bits": ("count", "key_mode=otp: bits of the pre-shared pool each directed link starts with",
                      (61, 10 ** 12)),
    "key_blocks": ("key_blocks", "key_mode=otp: what refills the pools: block-level decoy-state BB84 (the profile's "
                                 "block size) or per-pulse (the project's BB84 on key_block_pulses pulses, its real "
                                 "final key)"),
    "key_block_pulses": ("count", "key_blocks=per-pulse: pulses per block", (1000, 10 ** 8)),
    "key_pool_intercept": ("fraction", "key_mode=otp: share of each BB84 block's pulses an intercept-resend "
                                       "eavesdropper takes on every link, in [0, 1)"),
    "check_fraction": ("fraction", "fraction of steps per link that are check pairs, in [0, 1) (qsdc-keyed)"),
    "channel_noise": ("probability", "depolarizing probability per transmitted qubit, in [0, 1]"),
    "fiber_km": ("fiber", "fiber length of every communication link the scenario's fiber_km table does not name "
                          "(km, e.g. 25 or '25 km'); with link=ideal (no loss at any length) it changes nothing"),
    "copy_attempts": ("count", "times a sender prepares each twin copy per step on a physical link; the "
                               "receiver keeps the first heralded one (every attempt is a copy on the fiber)",
                      (1, 10 ** 9)),
    "link": ("link_profile", "hardware of every quantum link: a profile of params/link-profiles.yaml (qsdc link "
                             "--list), e.g. ideal (today's channel), gys, ghz-ingaas, snspd-ull"),
}

#: settings a scenario file may leave out
SETTING_DEFAULTS = {"key_seed": 20261213, "link_keys": "pre-shared", "bb84_qubits": 32768,
                    "check_fraction": 0.0, "channel_noise": 0.0, "fiber_km": 0.0, "link": "ideal",
                    "copy_attempts": 1, "key_mode": "stream", "key_pool_bits": 262144, "key_pool_intercept": 0.0,
                    "key_blocks": "block-level", "key_block_pulses": 1000000}

#: the longest fiber a link may have (km): 10^4 km of standard fiber lose 2000 dB, far past any key
MAX_FIBER_KM = 1e4

#: kind -> (extra settings, spec parser, plant model)
KINDS: dict[str, tuple[dict[str, tuple], Callable[[Section, dict], Any], str]] = {}


def register_kind(kind: str, settings: dict[str, tuple], parser: Callable[[Section, dict], Any],
                  model: str | None = None) -> None:
    """Make scenario files of ``kind`` loadable.

    Parameters
    ----------
    kind : str
        The value of a scenario file's ``kind`` key.
    settings : dict
        The kind's settings beyond the common ones: name -> (dimension or type, help), and for a count or an
        integer optionally a third item, its (lowest, highest) value (None: no bound).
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
    #: fiber length (km) of the communication links the file's ``fiber_km`` table names, by undirected (i, j), i < j
    link_lengths: dict[tuple[int, int], float] = field(default_factory=dict)
    #: one line per setting given that changes nothing under the others (:func:`settings_without_effect`)
    notes: list[str] = field(default_factory=list)

    @property
    def model(self) -> str:
        """The plant model of the kind: ``phase``, ``ac``, ``dc`` or ``eve`` (``ac-ring`` runs on ``ac``)."""
        return KINDS[self.kind][2]

    def culprit(self, name: str) -> tuple[str, str]:
        """(source, key) of setting ``name`` for an error: its ``--set`` override, or its key in the file."""
        return ("--set", name) if name in self.overrides else (self.source, f"settings.{name}")

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(t_end / dt) (1 to :data:`MAX_STEPS`, as the loader checks)."""
        return int(round(self.settings["t_end"] / self.settings["dt"]))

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


#: the lowest value of each kind of whole-number setting, unless its spec says otherwise (None: no bound)
LOWEST = {"count": 0, "integer": None, "ring_size": 3}
_WHOLE = re.compile(r"\s*[-+]?[0-9]+\s*")


def _parse_setting(spec: tuple, value: Any, from_cli: bool) -> Any:
    """``value`` as setting ``spec`` (:data:`COMMON_SETTINGS`) says; QuantityError saying why not."""
    kind = spec[0]
    if kind in LOWEST:
        low, high = spec[2] if len(spec) > 2 else (LOWEST[kind], None)
        if isinstance(value, str) and _WHOLE.fullmatch(value):
            value = int(value)
        if isinstance(value, bool) or not isinstance(value, int):
            raise QuantityError(f"expected a whole number, got {value!r}")
        if low is not None and value < low:
            raise QuantityError(f"a ring needs at least {low} members, got {value}" if kind == "ring_size"
                                else f"must be >= {low}, got {value}")
        if high is not None and value > high:
            raise QuantityError(f"must be <= {high}, got {value}")
        return value
    if kind in CHOICES:
        if not isinstance(value, str) or value not in CHOICES[kind]:
            raise QuantityError(f"{value!r} is not one of {', '.join(CHOICES[kind])}")
        return value
    if kind == "link_profile":
        names = link_profile_names()
        if not isinstance(value, str) or value not in names:
            raise QuantityError(f"{value!r} is not a link profile; the profiles are {', '.join(names)}")
        return value
    if kind == "fiber":
        out = parse_quantity(value, "length", bare_ok=True)
        if not 0.0 <= out <= MAX_FIBER_KM:
            raise QuantityError(f"must lie in [0, {MAX_FIBER_KM:g}] km, got {value!r}")
        return out
    if kind in ("dimensionless", "fraction", "probability"):
        out = parse_quantity(value, "dimensionless")
        if kind == "fraction" and not 0.0 <= out < 1.0:
            raise QuantityError(f"must lie in [0, 1), got {value!r}")
        if kind == "probability" and not 0.0 <= out <= 1.0:
            raise QuantityError(f"must lie in [0, 1], got {value!r}")
        return out
    return parse_quantity(value, kind, bare_ok=from_cli)


def link_profile_names() -> tuple[str, ...]:
    """The names of the link hardware profiles (``params/link-profiles.yaml``), in file order."""
    data = load_yaml(PARAMS_DIR / "link-profiles.yaml", "link profile file") or {}
    return tuple(str(name) for name in (data.get("profiles") or {}))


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
    extra_settings, parser, _model = KINDS[kind]
    schema = {**COMMON_SETTINGS, **extra_settings} if kind not in ("eve",) else extra_settings
    settings_section = top.section("settings")
    settings_section.unknown_keys(schema)
    settings = {}
    for name, spec in schema.items():
        raw = settings_section.raw(name, SETTING_DEFAULTS.get(name, MISSING))
        try:
            settings[name] = _parse_setting(spec, raw, False)
        except QuantityError as exc:
            raise settings_section.error(name, str(exc)) from None
    applied = {}
    for name, value in (overrides or {}).items():
        if name not in schema:
            raise ScenarioError("--set", name, f"unknown setting for a {kind} scenario; known: {', '.join(schema)}")
        try:
            settings[name] = applied[name] = _parse_setting(schema[name], value, True)
        except QuantityError as exc:
            raise ScenarioError("--set", name, str(exc)) from None

    def culprit(name: str) -> tuple[str, str]:
        """(source, key) of setting ``name``: its --set override, or its key in the file."""
        return ("--set", name) if name in applied else (source, f"settings.{name}")

    if "dt" in settings:
        _check_steps(settings, culprit, "dt" in applied and "t_end" not in applied)
    controllers = _controllers(top)
    spec = parser(top, settings)
    n_ders = len(getattr(spec, "ids", ()))
    if n_ders > MAX_DERS:
        size = [name for name, (dimension, *_) in extra_settings.items() if dimension == "ring_size"]
        raise ScenarioError(*(culprit(size[0]) if size else (source, "")),
                            f"{n_ders} DERs; a scenario has at most {MAX_DERS}")
    scenario = Scenario(
        name=top.text("name"), title=top.text("title"), paper=top.text("paper", default=""), kind=kind,
        controllers=controllers, settings=settings, spec=spec, source=source, overrides=applied)
    if "fiber_km" in top.data:
        scenario.link_lengths = _link_lengths(top, scenario.communication_edges)
    scenario.notes = settings_without_effect(scenario)
    # warned from this line, not the caller's: Python shows a warning once per line and text, so a command that
    # loads the scenario again (a sweep, a ROS run's plan) says it once
    for note in scenario.notes:
        warnings.warn(note, SettingWithoutEffect)
    return scenario


class SettingWithoutEffect(UserWarning):
    """A setting given that changes nothing under the scenario's other settings: the run goes on without it."""


#: the settings of key_mode=otp, and of the BB84 blocks that refill its pools
OTP_SETTINGS = ("key_pool_bits", "key_blocks", "key_block_pulses", "key_pool_intercept")


def settings_without_effect(scenario: Scenario) -> list[str]:
    """One line for each setting given a value other than its default that changes nothing under the scenario's
    other settings, naming where it was given and why.

    Those are: the fiber length (``fiber_km``) on a profile without fiber loss (``link=ideal``), and when the
    file's ``fiber_km`` table gives every link its length; ``copy_attempts`` over links that deliver every copy
    (``link=ideal``) with ``key_mode=stream`` (with ``otp`` it sizes the pads); the settings of ``key_mode=otp``
    with ``stream``, and with ``otp`` those of the BB84 blocks over links that make none (``link=ideal``: the pools
    hold their pre-shared bits only).
    """
    s, lengths = scenario.settings, scenario.link_lengths
    if "link" not in s:  # eve-single-qubit: no links
        return []
    link, stream = f"link={s['link']}", s["key_mode"] == "stream"
    lossless = link_model(s, 0, 0).attenuation_db_per_km == 0
    ideal = not lossy(s, lengths)
    why = {}
    if lossless:
        why["fiber_km"] = f"has no effect with {link}: it loses nothing at any length"
    elif {tuple(sorted(e)) for e in scenario.communication_edges} <= set(lengths):
        why["fiber_km"] = f"has no effect: the fiber_km table of {scenario.source} gives every link its length"
    if ideal and stream:
        why["copy_attempts"] = f"has no effect with {link} and key_mode=stream: every copy arrives at its first attempt"
    for name in OTP_SETTINGS:
        if stream:
            why[name] = "has no effect with key_mode=stream: it is a setting of key_mode=otp"
        elif ideal and name != "key_pool_bits":
            why[name] = f"has no effect with {link}: no BB84 block refills the key pools (they hold the pre-shared " \
                        f"bits only)"
    # (a file's fiber_km table is not named: it is the grid's data, which takes effect with a lossy profile)
    return [located(*scenario.culprit(name), problem) for name, problem in why.items()
            if s[name] != SETTING_DEFAULTS[name]]


def _link_lengths(top: Section, edges) -> dict[tuple[int, int], float]:
    """The file's ``fiber_km`` table: ``"i-j": length`` per communication link (km), e.g. ``{"1-2": 12 km}``."""
    table = top.section("fiber_km")
    known = {tuple(sorted(e)) for e in edges}
    out = {}
    for name, value in table.data.items():
        parts = str(name).split("-")
        if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
            raise table.error(name, "a link is written 'i-j' with two DER ids, e.g. '1-2'")
        link = tuple(sorted(int(p) for p in parts))
        if link not in known:
            raise table.error(name, f"DERs {link[0]} and {link[1]} have no communication link")
        try:
            out[link] = _parse_setting(COMMON_SETTINGS["fiber_km"], value, False)
        except QuantityError as exc:
            raise table.error(name, str(exc)) from None
    return out


def _check_steps(settings: dict, culprit, blame_dt: bool) -> None:
    """Refuse a dt or t_end that is not > 0 s, or that makes fewer than 1 or more than MAX_STEPS steps (blaming
    dt when ``blame_dt``, else t_end)."""
    for name in ("dt", "t_end"):
        if settings[name] <= 0:
            raise ScenarioError(*culprit(name), f"must be > 0 s, got {settings[name]:g} s")
    dt, t_end = settings["dt"], settings["t_end"]
    steps = t_end / dt  # inf when it overflows
    ratio = f"t_end / dt = {t_end:g} s / {dt:g} s = {steps:.3g}"
    if not steps <= MAX_STEPS:
        raise ScenarioError(*culprit("dt" if blame_dt else "t_end"),
                            f"{ratio} steps; a run has at most {MAX_STEPS:.0e} steps")
    if round(steps) < 1:
        raise ScenarioError(*culprit("dt" if blame_dt else "t_end"),
                            f"{ratio} rounds to 0 steps; a run needs at least 1 (t_end >= dt / 2)")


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
