"""Building the plant and the per-DER controllers of a scenario.

Both engines call these, so a ROS run and an in-process run start from
identical objects for the same seed.
"""

from __future__ import annotations

from ..control.quantum_controller import QuantumController
from ..grid.base import Plant
from ..grid.phase_target import PhaseTargetPlant
from ..scenario.loader import Scenario


class UnsupportedController(ValueError):
    """The controller does not apply to this scenario."""


def check_controller(scenario: Scenario, controller: str) -> None:
    if controller not in scenario.controllers:
        raise UnsupportedController(
            f"controller {controller!r} does not apply to {scenario.name}; it runs with: {', '.join(scenario.controllers)}")


def build_plant(scenario: Scenario) -> Plant:
    s = scenario.settings
    if scenario.kind == "phase":
        return PhaseTargetPlant(scenario.spec, s["dt"], s["seed"])
    raise ValueError(f"scenario kind {scenario.kind!r} has no time-stepped plant")


def build_controller(scenario: Scenario, controller: str, der_id: int):
    """The controller object of DER ``der_id`` (it owns that DER's random stream)."""
    s = scenario.settings
    if scenario.kind == "phase":
        node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
        return QuantumController(der_id, controller, node.phase0, s["seed"], 1.0, s["shots"],
                                 s["integrator"], node.theta0)
    raise ValueError(f"scenario kind {scenario.kind!r} has no controllers")
