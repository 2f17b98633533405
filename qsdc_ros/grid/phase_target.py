"""The plant of the phase scenarios: a fixed target phase and the mixing faults."""

from __future__ import annotations

import numpy as np

from ..schema.graph import neighbour_lists
from ..schema.phase import PhaseSpec
from .base import Plant, Readings
from .events import MixingSchedule, plant_rng


class PhaseTargetPlant(Plant):
    """Every node is pinned to ``spec.target_phase``; records phi_i(t) (rad).

    Parameters
    ----------
    spec : PhaseSpec
        Nodes, graph, target (rad), mixing events.
    dt : float
        Step (s).
    seed : int
        Run seed; the mixing faults draw from :func:`plant_rng`.
    """

    def __init__(self, spec: PhaseSpec, dt: float, seed: int):
        super().__init__()
        self.spec, self.dt = spec, dt
        self.ids = spec.ids
        self.index = {der: k for k, der in enumerate(self.ids)}
        self.connected = np.ones(len(self.ids), dtype=bool)
        self.mixing = MixingSchedule(spec.mixing, self.ids, plant_rng(seed))
        self.phases = np.array([n.phase0 for n in spec.nodes], dtype=float)
        self._neighbours = neighbour_lists(spec.edges, self.ids)
        self._target = np.full(len(self.ids), spec.target_phase)
        self._zeros = np.zeros(len(self.ids))
        self._record_row(np.concatenate(([0.0], self.phases)))

    def column_names(self) -> list[str]:
        return ["t"] + [f"phi_{i}" for i in self.ids]

    def read(self, step: int) -> Readings:
        t = step * self.dt
        return Readings(step, t, self.connected, self._target, self._zeros, self._zeros, self._zeros,
                        self.mixing.purity_array(t))

    def apply(self, step: int, secondary: np.ndarray, phase: np.ndarray, answered: np.ndarray) -> None:
        self.phases[answered] = phase[answered]
        self._record_row(np.concatenate(([(step + 1) * self.dt], self.phases)))

