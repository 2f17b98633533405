"""The interface every plant offers to an engine (in-process or the ROS plant node)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Mapping

import numpy as np

from ..control.signals import Command, Measurement


class Plant(ABC):
    """A plant stepped in lockstep: measure, collect commands, advance.

    Subclasses record one trajectory row per step time t_k = k dt, k = 0..n_steps,
    in :attr:`rows`; :meth:`columns` turns them into named arrays.
    """

    ids: list[int]
    dt: float

    def __init__(self):
        self.rows: list[list[float]] = []

    @abstractmethod
    def column_names(self) -> list[str]:
        """Names of the trajectory columns, ``t`` first."""

    @abstractmethod
    def measurements(self, step: int) -> dict[int, Measurement]:
        """Measurements of every DER at ``step`` (disconnected DERs have ``connected=False``)."""

    @abstractmethod
    def advance(self, step: int, commands: Mapping[int, Command]) -> None:
        """Apply the commands of the connected DERs and move from t_step to t_step+1."""

    def fired_events(self) -> list[tuple[float, str]]:
        """(step time in s, description) of every scenario event applied so far."""
        queue = getattr(self, "events", None)
        return [(t, repr(e)) for t, e in queue.fired] if queue is not None else []

    def columns(self) -> dict[str, np.ndarray]:
        """The recorded trajectory as columns, ``column_names()`` -> one value per recorded step."""
        data = np.asarray(self.rows, dtype=float)
        return {name: data[:, k] for k, name in enumerate(self.column_names())}
