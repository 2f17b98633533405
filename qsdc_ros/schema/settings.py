"""Run settings: what a scenario file's ``settings`` and the ``--set`` overrides give a run, as one frozen, typed
dataclass, :class:`RunSettings`.

It is built once, when the scenario loads (:meth:`Settings.load`, the only place that reads settings by name),
checked there, and read as attributes everywhere else (``scenario.settings.dt``). Each field declares its
metadata once (:func:`about`): its type or dimension, unit, meaning, bounds or choices; the field's default is the
value a scenario file may leave out. ``qsdc run --help`` and the settings table of ``docs/cli.md`` are generated
from the same metadata (:func:`help_lines`, :func:`markdown_rows`).

A kind with settings of its own subclasses :class:`RunSettings` and registers the subclass with the kind (the
ring families: ``ac-ring``'s ``microgrids``, ``phase-ring``'s ``nodes``), so a key of one kind is an unknown
setting of every other. The single-qubit experiment (kind ``eve``) is not time-stepped: it has
:class:`~qsdc_ros.schema.eve.EveSettings` instead, on the same base :class:`Settings`.
"""

from __future__ import annotations

import difflib
import re
import textwrap
from collections.abc import Callable, Mapping
from dataclasses import MISSING, Field, dataclass, field, fields
from typing import Any, Literal, TypeVar

from ..quantum.register import INTEGRATORS
from .errors import ScenarioError
from .params import PARAMS_DIR
from .quantities import CANONICAL, QuantityError, parse_quantity
from .reader import MISSING as REQUIRED
from .reader import Section, load_yaml

LINK_KEY_SOURCES = ("pre-shared", "bb84")
#: how qsdc-keyed spends its keys: a stream expanded from the link secret, or one-time pads from a key pool per link
KEY_MODES = ("stream", "otp")
#: what refills a key pool: block-level decoy-state BB84 blocks, or the project's per-pulse BB84
KEY_BLOCKS = ("block-level", "per-pulse")
#: whether a link whose pool is short draws its step's bits relayed over other links' pools (trusted DERs)
KEY_RELAY = ("off", "on")
#: where the one-time-pad pools' bits come from: each DER's model of the project's simulated links, or a key
#: manager over ETSI GS QKD 014 (docs/kme.md)
KEY_SOURCES = ("links", "etsi014")

#: the longest run a scenario may ask for: round(t_end / dt) steps. The longest shipped run is 30 000 steps
#: (``qsdc bench memory``: 300 s of the 1500-DER ring at dt = 10 ms); 10^7 steps of 10 ms are 28 simulated hours
MAX_STEPS = 10 ** 7
#: the range of a seed: the seeds are packed as signed 64-bit integers into what is hashed (link secrets, check
#: outcomes, an eavesdropper's choices)
INT64 = (-2 ** 63, 2 ** 63 - 1)
#: the longest fiber a link may have (km): 10^4 km of standard fiber lose 2000 dB, far past any key
MAX_FIBER_KM = 1e4

#: the types of whole-number settings, with their lowest value unless a setting's bounds say otherwise
LOWEST = {"count": 0, "integer": None, "ring_size": 3}
#: the types of settings: the whole numbers, one of a few words, a link profile's name, a fiber length (km, a bare
#: number allowed in a file too), a share, a probability (in [0, 1], or a tail probability in (0, 1)), and the
#: dimensions of :mod:`.quantities` (``time``, ``angle``)
TYPES = (*LOWEST, "choice", "link_profile", "fiber", "fraction", "probability", "tail_probability", "path", "time",
         "angle")
#: the word a whole-number setting with ``auto=True`` takes instead of a number (``copy_attempts=auto``)
AUTO = "auto"
#: the key of a field's :class:`Setting` in its ``dataclasses.field`` metadata
SETTING = "setting"
_WHOLE = re.compile(r"\s*[-+]?[0-9]+\s*")


@dataclass(frozen=True)
class Setting:
    """What one setting takes, and what it means.

    Attributes
    ----------
    type : str
        One of :data:`TYPES`.
    help : str
        Its meaning, one phrase, for ``--help`` and the docs.
    unit : str
        The unit of a number (a bare ``--set`` number is in it); default the canonical unit of a dimension.
    bounds : tuple of (int or None, int or None), optional
        (lowest, highest) of a whole number (None: no bound); default (:data:`LOWEST`, None).
    choices : tuple of str
        The words a ``choice`` takes.
    auto : bool
        A whole number that also takes the word :data:`AUTO` (kept as that string: the code that reads the
        setting chooses the number).
    """

    type: str
    help: str
    unit: str = ""
    bounds: tuple[int | None, int | None] | None = None
    choices: tuple[str, ...] = ()
    auto: bool = False

    @property
    def whole_bounds(self) -> tuple[int | None, int | None]:
        """(lowest, highest) of a whole-number setting: its bounds, else its type's lowest and no highest."""
        return self.bounds or (LOWEST[self.type], None)

    def parse(self, value: Any, from_cli: bool) -> Any:
        """``value`` (from a file, or a ``--set`` text when ``from_cli``) as this setting's type, in its unit;
        QuantityError saying what it expects otherwise."""
        if self.type in LOWEST:
            low, high = self.whole_bounds
            if self.auto and isinstance(value, str) and value.strip() == AUTO:
                return AUTO
            if isinstance(value, str) and _WHOLE.fullmatch(value):
                value = int(value)
            word = f" or {AUTO}" if self.auto else ""
            if isinstance(value, bool) or not isinstance(value, int):
                raise QuantityError(f"expected a whole number{word}, got {value!r}")
            if low is not None and value < low:
                raise QuantityError(f"a ring needs at least {low} members, got {value}" if self.type == "ring_size"
                                    else f"must be >= {low}{word}, got {value}")
            if high is not None and value > high:
                raise QuantityError(f"must be <= {high}{word}, got {value}")
            return value
        if self.type == "choice":
            if not isinstance(value, str) or value not in self.choices:
                raise QuantityError(f"{value!r} is not one of {', '.join(self.choices)}")
            return value
        if self.type == "link_profile":
            names = link_profile_names()
            if not isinstance(value, str) or value not in names:
                raise QuantityError(f"{value!r} is not a link profile; the profiles are {', '.join(names)}")
            return value
        if self.type == "fiber":
            out = parse_quantity(value, "length", bare_ok=True)
            if not 0.0 <= out <= MAX_FIBER_KM:
                raise QuantityError(f"must lie in [0, {MAX_FIBER_KM:g}] km, got {value!r}")
            return out
        if self.type == "path":
            if not isinstance(value, str):
                raise QuantityError(f"expected a file's path, got {value!r}")
            return value.strip()
        if self.type in ("fraction", "probability", "tail_probability"):
            out = parse_quantity(value, "dimensionless")
            if self.type == "fraction" and not 0.0 <= out < 1.0:
                raise QuantityError(f"must lie in [0, 1), got {value!r}")
            if self.type == "probability" and not 0.0 <= out <= 1.0:
                raise QuantityError(f"must lie in [0, 1], got {value!r}")
            if self.type == "tail_probability" and not 0.0 < out < 1.0:
                raise QuantityError(f"must lie in (0, 1), got {value!r}")
            return out
        return parse_quantity(value, self.type, bare_ok=from_cli)

    def takes(self, profiles: bool = True) -> str:
        """What the setting takes, in a few words (``a whole number 1 to 10^6``, ``stream or otp``); a link profile
        by name when not ``profiles`` (no file read)."""
        if self.type in LOWEST:
            low, high = self.whole_bounds
            word = f" or {AUTO}" if self.auto else ""
            if low is not None and high is not None:
                return f"a whole number {_bound(low)} to {_bound(high)}{word}"
            return (f"a whole number >= {_bound(low)}" if low is not None else "a whole number") + word
        if self.type == "choice":
            return _either(self.choices)
        if self.type == "link_profile":
            return _either(link_profile_names()) if profiles else "a link profile's name"
        if self.type == "fiber":
            return f"a length 0 to {MAX_FIBER_KM:g}"
        if self.type == "fraction":
            return "a share in [0, 1)"
        if self.type == "probability":
            return "a probability in [0, 1]"
        if self.type == "tail_probability":
            return "a probability in (0, 1)"
        if self.type == "path":
            return "a file's path"
        return "a time > 0" if self.type == "time" else "an angle"


def _either(words: tuple[str, ...]) -> str:
    return " or ".join(words) if len(words) < 3 else f"{', '.join(words[:-1])} or {words[-1]}"


def _bound(value: int) -> str:
    """A bound for people: 10^18 for a large power of ten, 2^63 - 1 for the largest int64, else the number."""
    if value in INT64:
        return "-2^63" if value < 0 else "2^63 - 1"
    if value >= 10 ** 6 and str(value).rstrip("0") == "1":
        return f"10^{len(str(value)) - 1}"
    return str(value)


def about(type_: str, help_: str, *, unit: str | None = None, bounds: tuple[int | None, int | None] | None = None,
          choices: tuple[str, ...] = (), auto: bool = False) -> dict[str, Setting]:
    """The ``metadata`` of a settings field: ``field(default=..., metadata=about("count", "shots ..."))``.

    Parameters
    ----------
    type_ : str
        One of :data:`TYPES`.
    help_ : str
        Its meaning.
    unit : str, optional
        Default: the canonical unit of a dimension (``time``: s, ``angle``: rad), km for ``fiber``, none else.
    bounds, choices, auto
        As :class:`Setting` (``auto`` only for a whole number).
    """
    if type_ not in TYPES:
        raise ValueError(f"unknown setting type {type_!r}; the types: {', '.join(TYPES)}")
    if auto and type_ not in LOWEST:
        raise ValueError(f"only a whole number takes {AUTO!r}, not a {type_}")
    if unit is None:
        unit = {"time": CANONICAL["time"], "angle": CANONICAL["angle"], "fiber": "km"}.get(type_, "")
    return {SETTING: Setting(type_, help_, unit, bounds, choices, auto)}


def link_profile_names() -> tuple[str, ...]:
    """The names of the link hardware profiles (``data/params/link-profiles.yaml``), in file order."""
    data = load_yaml(PARAMS_DIR / "link-profiles.yaml", "link profile file") or {}
    return tuple(str(name) for name in (data.get("profiles") or {}))


def nearest(name: str, known: tuple[str, ...]) -> str | None:
    """The name of ``known`` nearest to ``name`` (difflib's ratio, case ignored), or None when none is near."""
    lower = {k.lower(): k for k in known}
    found = difflib.get_close_matches(str(name).lower(), list(lower), n=1)
    return lower[found[0]] if found else None


S = TypeVar("S", bound="Settings")
#: ``culprit(name) -> (source, key)``: where setting ``name`` was given, for an error
Culprit = Callable[[str], tuple[str, str]]


@dataclass(frozen=True, kw_only=True)
class Settings:
    """The base of a kind's settings: construction from a file and overrides, and the fields' metadata.

    A subclass is a frozen, keyword-only dataclass whose every field has :func:`about` metadata.
    """

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The settings, in declaration order (a subclass's last)."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def setting(cls, name: str) -> Setting:
        """The metadata of setting ``name``; KeyError for a name the class lacks."""
        return _fields(cls)[name].metadata[SETTING]

    @classmethod
    def default(cls, name: str) -> Any:
        """The value a file may leave setting ``name`` at; ``dataclasses.MISSING`` when the file must give it."""
        return _fields(cls)[name].default

    @classmethod
    def size_setting(cls) -> str | None:
        """The name of the family's size setting (type ``ring_size``), None when it has none."""
        return next((f.name for f in fields(cls) if f.metadata[SETTING].type == "ring_size"), None)

    @classmethod
    def load(cls: type[S], section: Section, overrides: Mapping[str, str], what: str) -> tuple[S, dict[str, Any]]:
        """The settings of a file's ``settings`` section with ``--set`` ``overrides`` applied, checked.

        Parameters
        ----------
        section : Section
            The file's ``settings``.
        overrides : mapping of str to str
            ``--set`` values, e.g. ``{"t_end": "20", "dt": "5 ms"}``; bare numbers are in the setting's unit.
        what : str
            What the scenario is, for an unknown key (``a phase scenario``).

        Returns
        -------
        settings : Settings
        applied : dict
            The overrides as parsed values, in the order given (a run's ``summary.json`` lists them).

        Raises
        ------
        ScenarioError
            Naming the file's key or the ``--set`` one: an unknown key (with the nearest known one), a value of the
            wrong type or out of its bounds, or settings that do not go together (:meth:`check`).
        """
        known = cls.names()
        for name in section.data:
            if name not in known:
                raise section.error(name, f"unknown key{_hint(name, known)}; {what} takes {', '.join(known)}")
        values = {}
        for name in known:
            default = cls.default(name)
            raw = section.raw(name, REQUIRED if default is MISSING else default)
            try:
                values[name] = cls.setting(name).parse(raw, False)
            except QuantityError as exc:
                raise section.error(name, str(exc)) from None
        applied = {}
        for name, text in overrides.items():
            if name not in known:
                raise ScenarioError("--set", name, f"unknown setting{_hint(name, known)}; {what} takes "
                                                   f"{', '.join(known)}")
            try:
                values[name] = applied[name] = cls.setting(name).parse(text, True)
            except QuantityError as exc:
                raise ScenarioError("--set", name, str(exc)) from None
        out = cls(**values)

        def culprit(name: str) -> tuple[str, str]:
            return ("--set", name) if name in applied else (section.source, section.key(name))

        out.check(culprit, applied)
        return out, applied

    def check(self, culprit: Culprit, applied: Mapping[str, Any]) -> None:
        """Raise ScenarioError, at ``culprit(name)``, for settings that do not go together (``applied``: the
        overrides given); nothing to check here."""

    def changed(self) -> set[str]:
        """The names of the settings with a default that are not at it."""
        return {f.name for f in fields(self) if f.default is not MISSING and getattr(self, f.name) != f.default}


def _fields(cls: type) -> dict[str, Field]:
    return {f.name: f for f in fields(cls)}


def _hint(name: str, known: tuple[str, ...]) -> str:
    near = nearest(name, known)
    return f" (did you mean {near}?)" if near else ""


def documented(cls: type[S]) -> type[S]:
    """``cls`` with an ``Attributes`` section of its docstring written from its fields' metadata (each field's
    type, unit, meaning, what it takes and its default): the field docs, declared once."""
    lines = ["", "Attributes", "----------"]
    for f in fields(cls):
        s: Setting = f.metadata[SETTING]
        unit = f" ({s.unit})" if s.unit else ""
        given = "the scenario file gives it" if f.default is MISSING else f"default {_shown(f.default)}"
        lines += [f"{f.name} : {f.type}", f"    {s.help}{unit}: {s.takes(profiles=False)}; {given}."]
    cls.__doc__ = (cls.__doc__ or "").rstrip() + "\n" + textwrap.indent("\n".join(lines), "    ") + "\n"
    return cls


def _shown(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def help_lines(cls: type[Settings], names: tuple[str, ...] | None = None, width: int = 110) -> list[str]:
    """One entry per setting of ``cls`` (or of ``names``) for ``--help``: name, meaning, then unit, what it takes
    and default in brackets; wrapped at ``width`` characters."""
    out = []
    for name in names or cls.names():
        s, default = cls.setting(name), cls.default(name)
        facts = [s.unit, s.takes(), "" if default is MISSING else f"default {_shown(default)}"]
        text = f"{s.help} [{'; '.join(fact for fact in facts if fact)}]"
        out += textwrap.wrap(text, width, initial_indent=f"  {name:<20}", subsequent_indent=" " * 22)
    return out


def markdown_rows(cls: type[Settings], names: tuple[str, ...] | None = None, note: str = "") -> list[str]:
    """One Markdown table row per setting of ``cls`` (or of ``names``): key, unit, what it takes, default, meaning
    (after ``note``); ``—`` for a default the scenario file gives."""
    out = []
    for name in names or cls.names():
        s, default = cls.setting(name), cls.default(name)
        shown = "—" if default is MISSING else f"`{_shown(default)}`"
        out.append(f"| `{name}` | {s.unit} | {s.takes()} | {shown} | {note}{s.help} |")
    return out


@documented
@dataclass(frozen=True, kw_only=True)
class RunSettings(Settings):
    """The settings of a time-stepped run (every kind but ``eve``), in their units; a ring family adds its size.

    Built by :meth:`Settings.load` from the scenario file and ``--set``, which also checks that dt and t_end make
    1 to :data:`MAX_STEPS` steps.
    """

    dt: float = field(metadata=about("time", "control step"))
    t_end: float = field(metadata=about("time", "simulated duration"))
    # the shot count is the binomial draw's n, a 64-bit integer
    shots: int = field(metadata=about("count", "measurement shots per twin and step; 0 = exact expectations",
                                      bounds=(0, 10 ** 18)))
    seed: int = field(metadata=about("integer", "seed of every random stream of the run (also --seed N)",
                                     bounds=(0, INT64[1])))
    integrator: str = field(metadata=about("choice", "Lindblad step: first-order (the paper's; CPTP only while "
                                                     "K*dt <= 1, and refused beyond) or exact", choices=INTEGRATORS))
    key_seed: int = field(default=20261213, metadata=about(
        "integer", "pre-shared secret from which the per-link keys of qsdc-keyed derive", bounds=INT64))
    link_keys: str = field(default="pre-shared", metadata=about(
        "choice", "qsdc-keyed's link keys: pre-shared (from key_seed) or bb84 (exchanged first)",
        choices=LINK_KEY_SOURCES))
    # each side holds a few bytes per qubit of every link it has
    bb84_qubits: int = field(default=32768, metadata=about(
        "count", "qubits each BB84 exchange sends per directed link", bounds=(1, 10 ** 6)))
    key_mode: str = field(default="stream", metadata=about(
        "choice", "qsdc-keyed's keys: stream (expanded from the link secret by BLAKE2b, HMAC tags) or otp (one-time "
                  "pads from a key pool per link refilled by BB84, Wegman-Carter tags: docs/keys.md)",
        choices=KEY_MODES))
    key_pool_bits: int = field(default=262144, metadata=about(
        "count", "key_mode=otp: the pre-shared pool each directed link starts with", unit="bit",
        bounds=(61, 10 ** 12)))
    key_blocks: str = field(default="block-level", metadata=about(
        "choice", "key_mode=otp: what refills the pools: block-level decoy-state BB84 (the profile's block size) or "
                  "per-pulse (the project's BB84 on key_block_pulses pulses, its real final key)", choices=KEY_BLOCKS))
    key_block_pulses: int = field(default=1000000, metadata=about(
        "count", "key_blocks=per-pulse: pulses per block", bounds=(1000, 10 ** 8)))
    key_pool_intercept: float = field(default=0.0, metadata=about(
        "fraction", "key_mode=otp: share of each BB84 block's pulses an intercept-resend eavesdropper takes on "
                    "every link"))
    eps_sec: float = field(default=1e-9, metadata=about(
        "tail_probability", "key_mode=otp: secrecy parameter of every block-level BB84 block (Lim et al. 2014): "
                            "each block spent adds eps_sec + eps_cor to the run's epsilon (docs/keys.md); a smaller "
                            "one costs a block at least 6 log2 of the ratio in bits"))
    eps_cor: float = field(default=1e-15, metadata=about(
        "tail_probability", "key_mode=otp: correctness parameter of every BB84 block (its verification hash "
                            "discloses log2(2/eps_cor) bits)"))
    key_relay: str = field(default="off", metadata=about(
        "choice", "key_mode=otp: a link whose pool cannot pay a step draws its bits relayed over a path of links "
                  "whose pools can (every hop pays them; the path's DERs are trusted: docs/keys.md)",
        choices=KEY_RELAY))
    key_source: str = field(default="links", metadata=about(
        "choice", "key_mode=otp: what fills the pools: links (each DER models its links' BB84, pre-shared pool "
                  "first) or etsi014 (a key manager over ETSI GS QKD 014: the run's own, or the kme file's; "
                  "docs/kme.md)", choices=KEY_SOURCES))
    kme: str = field(default="", metadata=about(
        "path", "key_source=etsi014: the KME file (kme_url, ca_cert, sae_certs: docs/kme.md); empty: the run's own "
                "KME, a process of the run plan serving the simulated links"))
    kme_key_bits: int = field(default=256, metadata=about(
        "count", "key_source=etsi014: the size of the keys a DER asks its KME for (a multiple of 8)", unit="bit",
        bounds=(8, 8192)))
    kme_prefetch_steps: int = field(default=200, metadata=about(
        "count", "key_source=etsi014: steps of key a DER keeps fetched ahead on every link it sends on",
        bounds=(1, 10 ** 6)))
    kme_lead_steps: int = field(default=20, metadata=about(
        "count", "key_source=etsi014: steps between the receiver's word that it holds a batch of keys and the first "
                 "step that may use it (the batch's announcement must arrive within them)", bounds=(1, 10 ** 4)))
    check_fraction: float = field(default=0.0, metadata=about(
        "fraction", "share of the steps per link sent as check pairs (qsdc-keyed only)"))
    channel_noise: float = field(default=0.0, metadata=about(
        "probability", "depolarizing probability per transmitted qubit (every quantum controller, both engines)"))
    fiber_km: float = field(default=0.0, metadata=about(
        "fiber", "fiber length of every communication link the scenario's fiber_km table does not name (bare or "
                 "'25 km'); with link=ideal (no loss at any length) it changes nothing"))
    copy_attempts: int | Literal["auto"] = field(default=1, metadata=about(
        "count", "times a sender prepares each twin copy per step on a physical link; the receiver keeps the first "
                 "heralded one (every attempt is a copy on the fiber); auto: per link the fewest that miss a step's "
                 "copy with probability <= copy_miss_target (docs/links.md)", bounds=(1, 10 ** 9), auto=True))
    copy_miss_target: float = field(default=1e-6, metadata=about(
        "tail_probability", "copy_attempts=auto: the probability that none of a copy's attempts arrives in a step, "
                            "at most, on every link"))
    link: str = field(default="ideal", metadata=about(
        "link_profile", "hardware of every quantum link: a profile of data/params/link-profiles.yaml (qsdc link "
                        "--list); ideal is the lossless channel"))

    @property
    def n_steps(self) -> int:
        """Number of control steps, round(t_end / dt) (1 to :data:`MAX_STEPS`, as :meth:`check` makes sure)."""
        return round(self.t_end / self.dt)

    def check(self, culprit: Culprit, applied: Mapping[str, Any]) -> None:
        """Refuse a dt or t_end that is not > 0 s, or that makes fewer than 1 or more than :data:`MAX_STEPS` steps
        (blaming dt when only dt was overridden, else t_end)."""
        for name, value in (("dt", self.dt), ("t_end", self.t_end)):
            if value <= 0:
                raise ScenarioError(*culprit(name), f"must be > 0 s, got {value:g} s")
        blame = culprit("dt" if "dt" in applied and "t_end" not in applied else "t_end")
        steps = self.t_end / self.dt  # inf when it overflows
        ratio = f"t_end / dt = {self.t_end:g} s / {self.dt:g} s = {steps:.3g}"
        if not steps <= MAX_STEPS:
            raise ScenarioError(*blame, f"{ratio} steps; a run has at most {MAX_STEPS:.0e} steps")
        if round(steps) < 1:
            raise ScenarioError(*blame, f"{ratio} rounds to 0 steps; a run needs at least 1 (t_end >= dt / 2)")
