"""A scenario's quantum links as physics: the hardware profile and fiber length of each directed link.

The setting ``link`` (a profile of ``data/params/link-profiles.yaml``) gives every communication link
of the scenario its hardware; a link's length is the one the scenario file's ``fiber_km`` table
gives it (``{"1-2": 12 km}``), else the setting ``fiber_km``; ``copy_attempts`` is how many
times a sender prepares each copy in a step (the receiver keeps the first heralded one), a number for every link
or ``auto``: per link the fewest that meet ``copy_miss_target`` (:func:`link_attempts`, the one place that reads
the setting). The default, ``ideal`` at 0 km, is the ideal channel: no link then has an arrival model and every
run is what it was without this module, bit for bit.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import cache

from ..schema.settings import AUTO, RunSettings
from .arrivals import CopyArrival, copy_arrival
from .attempts import ATTEMPTS_CAP, miss_probability, model_attempts
from .model import LinkModel
from .profiles import LinkProfile, load_profile


@cache
def _profile(name: str) -> LinkProfile:
    return load_profile(name)


@cache
def _profile_with(name: str, eps_sec: float, eps_cor: float) -> LinkProfile:
    return _profile(name).with_epsilon(eps_sec, eps_cor)


def link_profile(settings: RunSettings) -> LinkProfile:
    """The hardware profile of every link of a scenario (its setting ``link``), loaded once per name, with the
    run's ``eps_sec`` and ``eps_cor`` in its finite-key bound."""
    return _profile_with(settings.link, settings.eps_sec, settings.eps_cor)


def link_model(settings: RunSettings, source: int, destination: int,
               lengths: Mapping[tuple[int, int], float] | None = None) -> LinkModel:
    """The physics of directed link ``source``>``destination`` under a scenario's ``settings`` and its table of
    ``lengths`` (km, by undirected (i, j), i < j)."""
    km = (lengths or {}).get((min(source, destination), max(source, destination)), settings.fiber_km)
    return link_profile(settings).at(km)


def lossy(settings: RunSettings, lengths: Mapping[tuple[int, int], float] | None = None) -> bool:
    """True when some link of the scenario is not the ideal channel (copies may not arrive, or arrive noisy)."""
    return any(not link_model(settings, i, j, lengths).ideal for i, j in [(0, 0), *(lengths or {})])


def incoming_arrivals(settings: RunSettings, destination: int, sources: Iterable[int],
                      lengths: Mapping[tuple[int, int], float] | None = None) -> dict[int, CopyArrival]:
    """How copies from each of ``sources`` reach DER ``destination``; {} over the ideal channel."""
    out = {}
    for source in sources:
        model = link_model(settings, source, destination, lengths)
        if not model.ideal:
            out[source] = copy_arrival(model, link_attempts(settings, source, destination, lengths))
    return out


def link_attempts(settings: RunSettings, source: int, destination: int,
                  lengths: Mapping[tuple[int, int], float] | None = None) -> int:
    """The attempts per copy and step on directed link ``source``>``destination``: the setting ``copy_attempts``,
    or with ``auto`` the fewest whose miss probability is <= ``copy_miss_target`` at the link's herald probability
    per attempt (:func:`~.attempts.auto_attempts`, at most :data:`~.attempts.ATTEMPTS_CAP`). Every engine asks this."""
    if isinstance(settings.copy_attempts, int):  # a number, not auto
        return settings.copy_attempts
    return model_attempts(link_model(settings, source, destination, lengths), settings.copy_miss_target,
                          ATTEMPTS_CAP)


@dataclass(frozen=True)
class CopyAttempts:
    """What ``copy_attempts=auto`` chose for every directed link of a scenario.

    Attributes
    ----------
    target : float
        ``copy_miss_target``: the most a step's copy may miss (dimensionless).
    per_link : dict of (int, int) to int
        (source, destination) -> attempts per copy and step.
    km : dict of (int, int) to float
        (source, destination) -> fiber length (km).
    miss : dict of (int, int) to float
        (source, destination) -> the probability that a step's copy misses with those attempts.
    """

    target: float
    per_link: dict[tuple[int, int], int]
    km: dict[tuple[int, int], float]
    miss: dict[tuple[int, int], float]

    def as_dict(self) -> dict[str, int]:
        """``"i>j"`` -> attempts, links in order (``summary.json``'s ``copy_attempts``)."""
        return {f"{i}>{j}": a for (i, j), a in sorted(self.per_link.items())}

    def line(self) -> str:
        """One line: ``copy attempts (auto, miss ≤ 1e-06 a step): 12-41 per link`` (:func:`attempts_line`)."""
        return attempts_line(self.target, self.per_link.values())

    def warnings(self) -> list[str]:
        """One line per undirected link whose cap of attempts still misses the target."""
        out = []
        for (i, j), a in sorted(self.per_link.items()):
            if i < j and self.miss[i, j] > self.target:
                out.append(f"copy_attempts=auto: link {i}-{j} ({self.km[i, j]:g} km) misses a step's copy with "
                           f"probability {self.miss[i, j]:.3g} even at {a} attempts, above copy_miss_target "
                           f"{self.target:g}")
        return out


def attempts_line(target: float, counts: Iterable[int]) -> str:
    """``copy attempts (auto, miss ≤ 1e-06 a step): 12-41 per link``: the range of ``counts`` (attempts of each
    link) that ``copy_attempts=auto`` chose for ``target``."""
    counts = sorted(set(counts))
    shown = "no link" if not counts else str(counts[0]) if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    return f"copy attempts (auto, miss \u2264 {target:g} a step): {shown} per link"


def scenario_attempts(settings: RunSettings, edges: Iterable[tuple[int, int]],
                      lengths: Mapping[tuple[int, int], float] | None = None) -> CopyAttempts | None:
    """The attempts ``copy_attempts=auto`` chooses on both directions of every link of ``edges`` (undirected
    communication links); None when the setting is a number."""
    if settings.copy_attempts != AUTO:
        return None
    per_link, km, miss = {}, {}, {}
    for i, j in edges:
        for link in ((i, j), (j, i)):
            model = link_model(settings, *link, lengths)
            per_link[link] = a = link_attempts(settings, *link, lengths)
            km[link], miss[link] = model.length_km, miss_probability(copy_arrival(model).probability, a)
    return CopyAttempts(settings.copy_miss_target, per_link, km, miss)
