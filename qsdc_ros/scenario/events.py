"""Scenario events shared by every plant: when they happen and what they change."""

from __future__ import annotations

from dataclasses import dataclass

from .reader import Section


@dataclass(frozen=True)
class MixingEvent:
    """From ``start`` on, the own qubits of ``ders`` become mixed after evolution.

    Attributes
    ----------
    start : float
        Time the fault begins (s).
    ders : tuple of int
        1-based ids of the affected DERs.
    purity : float
        Bloch-vector scale r in (0, 1] applied when the fault strikes (dimensionless).
    probability : float
        Chance per step and DER that it strikes, in [0, 1] (1 = every step).
    end : float
        Time the fault stops (s); ``inf`` for never.
    """

    start: float
    ders: tuple[int, ...]
    purity: float
    probability: float = 1.0
    end: float = float("inf")

    def active(self, t: float) -> bool:
        return self.start <= t < self.end


def parse_mixing_event(section: Section, known_ids) -> MixingEvent:
    """Read a ``{type: mixing, at, ders, purity, probability, until}`` event."""
    section.unknown_keys({"type", "at", "ders", "purity", "probability", "until"})
    return MixingEvent(
        start=section.quantity("at", "time"),
        ders=tuple(section.id_list("ders", known_ids)),
        purity=section.number("purity", low=0.0, high=1.0),
        probability=section.number("probability", 1.0, low=0.0, high=1.0),
        end=section.quantity("until", "time", float("inf")),
    )
