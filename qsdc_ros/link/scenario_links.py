"""A scenario's quantum links as physics: the hardware profile and fiber length of each directed link.

The setting ``link`` (a profile of ``data/params/link-profiles.yaml``) gives every communication link
of the scenario its hardware; a link's length is the one the scenario file's ``fiber_km`` table
gives it (``{"1-2": 12 km}``), else the setting ``fiber_km``; ``copy_attempts`` is how many
times a sender prepares each copy in a step (the receiver keeps the first heralded one). The default, ``ideal`` at
0 km, is the ideal channel: no link then has an arrival model and every run is what it was
without this module, bit for bit.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from functools import cache

from ..schema.settings import RunSettings
from .arrivals import CopyArrival, copy_arrival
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
    km = (lengths or {}).get(tuple(sorted((source, destination))), settings.fiber_km)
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
            out[source] = copy_arrival(model, settings.copy_attempts)
    return out
