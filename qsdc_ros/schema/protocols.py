"""What the layers below :mod:`qsdc_ros.scenario` read of a loaded scenario, as a typing Protocol.

The controllers' registry and the in-process BB84 driver take a
:class:`~qsdc_ros.scenario.loader.Scenario`, but sit below it; they are annotated with
:class:`RunScenario`, which names only what they read of it, and which a Scenario satisfies.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from .settings import RunSettings


class RunScenario(Protocol):
    """A time-stepped scenario as the controllers and the key exchange read it."""

    @property
    def run_settings(self) -> RunSettings:
        """The run's settings (a scenario that is not time-stepped raises ValueError)."""

    @property
    def spec(self) -> Any:
        """The kind's spec (PhaseSpec, AcSpec, DcSpec)."""

    @property
    def model(self) -> str:
        """The plant model: ``phase``, ``ac`` or ``dc``."""

    @property
    def communication_edges(self) -> tuple[tuple[int, int], ...]:
        """The communication graph: undirected (i, j) DER pairs."""

    @property
    def link_lengths(self) -> Mapping[tuple[int, int], float]:
        """Fiber length (km) of the links the scenario names, by undirected (i, j), i < j."""

    def culprit(self, name: str) -> tuple[str, str]:
        """(source, key) of setting ``name`` for an error message."""
