"""Applying scenario events to a plant at their step, once each."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ..schema.events import Connection, DroopChange, LoadStep, MixingEvent


class EventQueue:
    """Time-ordered events, released at the first step whose time reaches them.

    An event at time t_e fires at the step k with k dt >= t_e - dt/2, so an event
    on the step grid fires exactly on its step despite rounding.
    """

    def __init__(self, events: Iterable, dt: float):
        self.pending = sorted((e for e in events if not isinstance(e, MixingEvent)), key=lambda e: e.at)
        self.dt = dt
        self.fired: list[tuple[float, object]] = []

    def add(self, event: LoadStep | DroopChange | Connection) -> None:
        """Queue one more event (one that comes while the run goes on: a DER's lifecycle unplugging it), in time
        order after those of the same time."""
        at = event.at
        k = next((n for n, e in enumerate(self.pending) if e.at > at), len(self.pending))
        self.pending.insert(k, event)

    def due(self, t: float) -> list:
        """Pop and return the events that fire at time ``t`` (s), recording them as fired."""
        out = []
        while self.pending and self.pending[0].at <= t + 0.5 * self.dt:
            event = self.pending.pop(0)
            out.append(event)
            self.fired.append((t, event))
        return out


class MixingSchedule:
    """Which DERs' qubits are mixed at each step, drawn from the plant's random stream."""

    def __init__(self, events: Iterable, ids: Iterable[int], rng: np.random.Generator):
        self.events = [e for e in events if isinstance(e, MixingEvent)]
        self.ids, self.rng = list(ids), rng

        self._index = {der: k for k, der in enumerate(self.ids)}

    def purity_array(self, t: float) -> np.ndarray:
        """Purity factor of each DER's fault at time ``t`` (s), in ``ids`` order; 1 = no fault this step.

        Draws, in event order and the event's DER order, one number per DER of each active
        event that strikes with a probability below 1.
        """
        out = np.ones(len(self.ids))
        for event in self.events:
            if not event.active(t):
                continue
            for der in event.ders:
                if event.probability >= 1.0 or self.rng.random() < event.probability:
                    k = self._index[der]
                    out[k] = min(out[k], event.purity)
        return out

    def purities(self, t: float) -> dict[int, float]:
        """:meth:`purity_array` as DER id -> purity."""
        return dict(zip(self.ids, self.purity_array(t).tolist(), strict=True))


def plant_rng(seed: int) -> np.random.Generator:
    """The plant's random stream (mixing faults) for a run with ``seed``; DER streams use ids >= 1."""
    return np.random.default_rng([seed, 0])
