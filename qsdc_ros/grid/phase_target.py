"""The plant of the phase scenarios: a fixed target phase and the mixing faults."""

from __future__ import annotations

from typing import Mapping

from ..control.signals import Command, Measurement
from ..scenario.graph import neighbours
from ..scenario.phase_spec import PhaseSpec
from .base import Plant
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
        self.mixing = MixingSchedule(spec.mixing, self.ids, plant_rng(seed))
        self.phases = {n.der_id: n.phase0 for n in spec.nodes}
        self._neighbours = {i: tuple(neighbours(spec.edges, i)) for i in self.ids}
        self.rows.append([0.0] + [self.phases[i] for i in self.ids])

    def column_names(self) -> list[str]:
        return ["t"] + [f"phi_{i}" for i in self.ids]

    def measurements(self, step: int) -> dict[int, Measurement]:
        t = step * self.dt
        purity = self.mixing.purities(t)
        return {i: Measurement(step, t, i, True, self._neighbours[i], self.spec.target_phase,
                               mixing_purity=purity[i]) for i in self.ids}

    def advance(self, step: int, commands: Mapping[int, Command]) -> None:
        for i, cmd in commands.items():
            self.phases[i] = cmd.phase
        self.rows.append([(step + 1) * self.dt] + [self.phases[i] for i in self.ids])
