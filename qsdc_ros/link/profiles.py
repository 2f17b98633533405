"""Named link hardware profiles, read from ``qsdc_ros/data/params/link-profiles.yaml``.

Values are written as "<number> <unit>" like the grid parameters (lengths in km or m,
attenuation in dB/km, loss in dB, the clock in Hz, kHz, MHz or GHz, probabilities in %
or as bare numbers, photons per pulse as bare numbers), each with its source in a
comment. A broken file raises :class:`~qsdc_ros.schema.errors.ScenarioError` naming
the file and the key.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..schema.params import PARAMS_DIR, read_yaml
from ..schema.quantities import QuantityError, parse_quantity
from ..schema.reader import MISSING, Section
from .finite_key import FiniteKeyParameters, FiniteKeyRate, finite_key_rate, optimise, pulses_for_key_bits
from .keyrate import max_distance
from .model import Intensities, LinkModel

PROFILES_FILE = PARAMS_DIR / "link-profiles.yaml"

#: units of the link quantities -> (dimension, factor to the canonical unit: km, dB/km, dB, Hz)
LINK_UNITS: dict[str, tuple[str, float]] = {
    "km": ("length", 1.0), "m": ("length", 1e-3),
    "dB/km": ("attenuation", 1.0), "dB": ("loss", 1.0),
    "Hz": ("frequency", 1.0), "kHz": ("frequency", 1e3), "MHz": ("frequency", 1e6), "GHz": ("frequency", 1e9),
}
LINK_CANONICAL = {"length": "km", "attenuation": "dB/km", "loss": "dB", "frequency": "Hz"}

MODEL_KEYS = {"length", "attenuation", "detector_efficiency", "receiver_efficiency", "extra_loss", "dark_count",
              "misalignment", "afterpulse", "clock", "ec_efficiency", "intensities"}
PROFILE_KEYS = MODEL_KEYS | {"title", "reference", "finite_key"}
FINITE_KEYS = {"probabilities", "basis_x", "eps_sec", "eps_cor", "block_pulses", "block_key_bits"}


def parse_link_quantity(value, dimension: str) -> float:
    """``value`` ("0.21 dB/km", "2.5 GHz", "3.3 %") in the canonical unit of ``dimension``.

    The link dimensions (length, attenuation, loss, frequency) use :data:`LINK_UNITS`; any other
    dimension is the grid parameters' (:func:`~qsdc_ros.schema.quantities.parse_quantity`).

    Raises
    ------
    QuantityError
    """
    if dimension not in LINK_CANONICAL:
        return parse_quantity(value, dimension)
    example = f"'1 {LINK_CANONICAL[dimension]}'"
    parts = value.split() if isinstance(value, str) else []
    if len(parts) != 2:
        raise QuantityError(f"expected a {dimension} like {example}, got {value!r}")
    try:
        number = float(parts[0])
    except ValueError:
        raise QuantityError(f"expected a {dimension} like {example}, got {value!r}") from None
    if parts[1] not in LINK_UNITS:
        raise QuantityError(f"unknown unit {parts[1]!r} in {value!r}; a {dimension} takes e.g. {example}")
    dim, factor = LINK_UNITS[parts[1]]
    if dim != dimension:
        raise QuantityError(f"wrong unit: {value!r} is a {dim}, expected a {dimension} (e.g. {example})")
    return number * factor


def _quantity(section: Section, name: str | int, dimension: str, default: Any = MISSING) -> float:
    if not section.has(name) and default is not MISSING:
        return default
    try:
        return parse_link_quantity(section.raw(name), dimension)
    except QuantityError as exc:
        raise section.error(name, str(exc)) from None


def _probability(section: Section, name: str | int, default: Any = MISSING) -> float:
    """A probability written in % or as a bare number in [0, 1]."""
    if not section.has(name) and default is not MISSING:
        return default
    value = section.raw(name)
    out = _quantity(section, name, "fraction") if isinstance(value, str) and value.strip().endswith("%") \
        else section.number(name)
    if not 0.0 <= out <= 1.0:
        raise section.error(name, f"a probability lies in [0, 1] (0 to 100 %), got {value!r}")
    return out


@dataclass(frozen=True)
class LinkProfile:
    """One named hardware profile.

    Attributes
    ----------
    name, title, reference : str
        Its key in the file, a one-line description, and the publication it follows.
    model : LinkModel
        The hardware over the profile's default fiber length (usually 0 km).
    finite : FiniteKeyParameters
        The protocol's parameters for the finite-key rate.
    block_pulses : float or None
        Block size N in pulses, or None when given as ``block_key_bits``.
    block_key_bits : float or None
        Block size as key-basis detections n_X (bits), converted to pulses per fiber length.
    """

    name: str
    title: str
    reference: str
    model: LinkModel
    finite: FiniteKeyParameters
    block_pulses: float | None
    block_key_bits: float | None

    def with_epsilon(self, eps_sec: float | None = None, eps_cor: float | None = None) -> LinkProfile:
        """This profile with its finite-key bound at ``eps_sec`` and ``eps_cor`` (dimensionless; its own where
        None); itself when they are its own."""
        eps_sec = self.finite.eps_sec if eps_sec is None else eps_sec
        eps_cor = self.finite.eps_cor if eps_cor is None else eps_cor
        if (self.finite.eps_sec, self.finite.eps_cor) == (eps_sec, eps_cor):
            return self
        return replace(self, finite=replace(self.finite, eps_sec=eps_sec, eps_cor=eps_cor))

    def at(self, length_km: float) -> LinkModel:
        """The profile's hardware over ``length_km`` (km) of fiber."""
        return self.model.at(length_km)

    def pulses(self, model: LinkModel | None = None, params: FiniteKeyParameters | None = None) -> float:
        """N, pulses per block on ``model`` with ``params`` (the profile's own when omitted)."""
        if self.block_pulses is not None:
            return self.block_pulses
        assert self.block_key_bits is not None  # a profile gives one of the two (_finite)
        return pulses_for_key_bits(model or self.model, params or self.finite, self.block_key_bits)

    def finite_key(self, length_km: float, optimised: bool = False) -> FiniteKeyRate:
        """The finite-key rate over ``length_km`` (km) at the profile's block size, with its protocol parameters
        or (``optimised``) with those that maximise the rate there."""
        model = self.at(length_km)

        def evaluate(params: FiniteKeyParameters) -> FiniteKeyRate:
            return finite_key_rate(model, params, self.pulses(model, params))
        params = optimise(model, lambda p: evaluate(p).result, self.finite).params if optimised else self.finite
        return evaluate(params)

    def finite_max_distance(self, optimised: bool = True, high_km: float = 1000.0) -> float:
        """The longest fiber (km) with a positive finite-key rate at the profile's block size (to 0.5 km)."""
        return max_distance(lambda length: self.finite_key(length, optimised).result.bits, high_km=high_km,
                            tol_km=0.5)


def _model(name: str, p: Section) -> LinkModel:
    i = p.section("intensities")
    i.unknown_keys({"signal", "decoy", "vacuum"})
    try:
        intensities = Intensities(i.number("signal", low=0.0), i.number("decoy", low=0.0),
                                  i.number("vacuum", low=0.0))
    except ValueError as exc:
        raise p.error("intensities", str(exc)) from None
    receiver = _probability(p, "receiver_efficiency", None)
    return LinkModel(
        length_km=_quantity(p, "length", "length", 0.0),
        attenuation_db_per_km=_quantity(p, "attenuation", "attenuation"),
        detector_efficiency=_probability(p, "detector_efficiency", 1.0),
        bob_efficiency=receiver,
        extra_loss_db=_quantity(p, "extra_loss", "loss", 0.0),
        dark_count=_probability(p, "dark_count"),
        misalignment=_probability(p, "misalignment"),
        afterpulse=_probability(p, "afterpulse", 0.0),
        clock_hz=_quantity(p, "clock", "frequency"),
        intensities=intensities,
        ec_efficiency=p.number("ec_efficiency", low=1.0),
        name=name)


def _finite(p: Section) -> tuple[FiniteKeyParameters, float | None, float | None]:
    f = p.section("finite_key")
    f.unknown_keys(FINITE_KEYS)
    if f.has("block_pulses") == f.has("block_key_bits"):
        raise f.error("block_pulses", "give the block size as one of block_pulses or block_key_bits")
    probabilities = f.items("probabilities")
    if len(probabilities) != 3:
        raise f.error("probabilities", "three probabilities: signal, decoy, vacuum")
    probs = Section({k: v for k, v in enumerate(probabilities)}, f.source, f.key("probabilities"))
    try:
        signal, decoy, vacuum = (_probability(probs, k) for k in range(3))
        params = FiniteKeyParameters(probabilities=(signal, decoy, vacuum),
                                     basis_x=_probability(f, "basis_x"), eps_sec=f.number("eps_sec"),
                                     eps_cor=f.number("eps_cor"))
    except ValueError as exc:
        raise f.error("probabilities", str(exc)) from None
    pulses = f.number("block_pulses", low=1.0) if f.has("block_pulses") else None
    bits = f.number("block_key_bits", low=1.0) if f.has("block_key_bits") else None
    return params, pulses, bits


def load_profiles(path: Path | str = PROFILES_FILE) -> dict[str, LinkProfile]:
    """Every profile of the parameter file at ``path``, by name, in file order."""
    top = read_yaml(Path(path))
    top.unknown_keys({"name", "profiles"})
    profiles = top.section("profiles")
    out = {}
    for name in profiles.data:
        p = profiles.section(name)
        p.unknown_keys(PROFILE_KEYS)
        finite, pulses, bits = _finite(p)
        out[str(name)] = LinkProfile(str(name), p.text("title"), p.text("reference"), _model(str(name), p), finite,
                                     pulses, bits)
    return out


def load_profile(name: str, path: Path | str = PROFILES_FILE) -> LinkProfile:
    """The profile ``name`` (KeyError listing the known ones when there is none)."""
    profiles = load_profiles(path)
    if name not in profiles:
        raise KeyError(f"no link profile {name!r}; the profiles are {', '.join(profiles)}")
    return profiles[name]
