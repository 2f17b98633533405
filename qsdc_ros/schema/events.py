"""Scenario events shared by every plant: when they happen and what they change."""

from __future__ import annotations

from dataclasses import dataclass

from .reader import Section, id_ranges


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
        """True while the mixing applies at time ``t`` (s): start <= t < end."""
        return self.start <= t < self.end


def parse_mixing_event(section: Section, known_ids) -> MixingEvent:
    """Read a ``{type: mixing, at, ders, purity, probability, until}`` event."""
    section.unknown_keys({"type", "at", "ders", "purity", "probability", "until"})
    return MixingEvent(
        start=section.quantity("at", "time", at_least=0.0),
        ders=tuple(section.id_list("ders", known_ids)),
        purity=section.number("purity", low=0.0, high=1.0),
        probability=section.number("probability", 1.0, low=0.0, high=1.0),
        end=section.quantity("until", "time", float("inf")),
    )


@dataclass(frozen=True)
class LoadStep:
    """At ``at`` (s), add ``power`` (W) and ``reactive`` (var) at ``bus`` (AC); or add a
    load of ``resistance`` (Ohm) in parallel at ``bus`` (DC)."""

    at: float
    bus: int
    power: float = 0.0
    reactive: float = 0.0
    resistance: float = float("inf")


@dataclass(frozen=True)
class DroopChange:
    """At ``at`` (s), DER ``der`` takes droop gain ``droop`` (Hz/kW for AC, Ohm = V/A for DC)."""

    at: float
    der: int
    droop: float


@dataclass(frozen=True)
class Connection:
    """At ``at`` (s), DER ``der`` leaves (``connected=False``) or rejoins the network."""

    at: float
    der: int
    connected: bool


def parse_grid_events(top: Section, der_ids, bus_ids, droop_dimension: str, ac: bool) -> tuple:
    """The ``events`` list of an AC or DC scenario: load steps, droop changes,
    disconnect/reconnect and mixing faults, sorted by time."""
    events = [parse_grid_event(event, der_ids, bus_ids, droop_dimension, ac) for event in top.sections("events")]
    return sort_events(events)


def sort_events(events) -> tuple:
    """``events`` ordered by the time they take effect (s); the sort is stable."""
    return tuple(sorted(events, key=lambda e: getattr(e, "at", getattr(e, "start", 0.0))))


def parse_grid_event(event: Section, der_ids, bus_ids, droop_dimension: str, ac: bool):
    """One event of an AC or DC scenario (see :func:`parse_grid_events`)."""
    kind = event.text("type", ("load_step", "droop_change", "disconnect", "reconnect", "mixing"))
    if kind == "mixing":
        return parse_mixing_event(event, der_ids)
    if kind == "load_step":
        if ac:
            event.unknown_keys({"type", "at", "bus", "power", "reactive"})
            load = dict(power=event.quantity("power", "power"),
                        reactive=event.quantity("reactive", "reactive_power", 0.0))
        else:
            event.unknown_keys({"type", "at", "bus", "resistance"})
            load = dict(resistance=event.quantity("resistance", "resistance", above=0.0))
        bus = event.integer("bus")
        if bus not in bus_ids:
            raise event.error("bus", f"unknown bus {bus}; the buses are {id_ranges(bus_ids)}")
        return LoadStep(event.quantity("at", "time", at_least=0.0), bus, **load)
    der = event.integer("der")
    if der not in der_ids:
        raise event.error("der", f"unknown DER id {der}; the DERs are {id_ranges(der_ids)}")
    if kind == "droop_change":
        event.unknown_keys({"type", "at", "der", "droop"})
        return DroopChange(event.quantity("at", "time", at_least=0.0), der,
                           event.quantity("droop", droop_dimension, above=0.0))
    event.unknown_keys({"type", "at", "der"})
    return Connection(event.quantity("at", "time", at_least=0.0), der, kind == "reconnect")
