"""A scenario's quantum links as physics: the hardware profile and fiber length of each directed link.

The settings ``link`` (a profile of ``params/link-profiles.yaml``) and ``fiber_km`` give every
communication link of the scenario the same hardware and length; ``copy_attempts`` is how many
times a sender prepares each copy in a step (the receiver keeps the first heralded one). The default, ``ideal`` at
0 km, is the ideal channel: no link then has an arrival model and every run is what it was
without this module, bit for bit.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Iterable, Mapping

from .arrivals import CopyArrival, copy_arrival
from .model import LinkModel
from .profiles import LinkProfile, load_profile


@lru_cache(maxsize=None)
def _profile(name: str) -> LinkProfile:
    return load_profile(name)


def link_model(settings: Mapping, source: int, destination: int) -> LinkModel:
    """The physics of directed link ``source``>``destination`` under a scenario's ``settings``."""
    del source, destination  # every link alike, for now: one profile, one fiber length
    return _profile(settings.get("link", "ideal")).at(settings.get("fiber_km", 0.0))


def lossy(settings: Mapping) -> bool:
    """True when the scenario's links are not the ideal channel (some copies may not arrive, or arrive noisy)."""
    return not link_model(settings, 0, 0).ideal


def incoming_arrivals(settings: Mapping, destination: int, sources: Iterable[int]) -> dict[int, CopyArrival]:
    """How copies from each of ``sources`` reach DER ``destination``; {} over the ideal channel."""
    out = {}
    for source in sources:
        model = link_model(settings, source, destination)
        if not model.ideal:
            out[source] = copy_arrival(model, settings.get("copy_attempts", 1))
    return out
