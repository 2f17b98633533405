"""Building the plant and the per-DER controllers of a scenario.

Both engines call these, so a ROS run and an in-process run start from
identical objects for the same seed.
"""

from __future__ import annotations

from ..control.dapi import DapiController, DroopOnly
from ..control.quantum_controller import QuantumController
from ..grid.ac_plant import AcPlant
from ..grid.base import Plant
from ..grid.phase_target import PhaseTargetPlant
from ..scenario.loader import Scenario


class UnsupportedController(ValueError):
    """The controller does not apply to this scenario."""


def check_controller(scenario: Scenario, controller: str) -> None:
    """Raise UnsupportedController, naming the ones that apply, when ``scenario`` does not list ``controller``."""
    if controller not in scenario.controllers:
        raise UnsupportedController(
            f"controller {controller!r} does not apply to {scenario.name}; it runs with: {', '.join(scenario.controllers)}")


def communication_edges(scenario: Scenario) -> tuple[tuple[int, int], ...]:
    """The scenario's communication graph: undirected (i, j) DER pairs."""
    spec = scenario.spec
    return spec.params.communication if hasattr(spec, "params") else spec.edges


def der_ids(scenario: Scenario) -> list[int]:
    """The scenario's DER ids, 1-based."""
    spec = scenario.spec
    return spec.params.ids if hasattr(spec, "params") else spec.ids


def build_plant(scenario: Scenario, controller: str) -> Plant:
    """The scenario's plant, in its initial steady state for ``controller``."""
    s = scenario.settings
    if scenario.kind == "phase":
        return PhaseTargetPlant(scenario.spec, s["dt"], s["seed"])
    if scenario.kind == "ac":
        return AcPlant(scenario.spec, s["dt"], s["seed"], secondary=controller != "none")
    if scenario.kind == "dc":
        from ..grid.dc_plant import DcPlant

        return DcPlant(scenario.spec, s["dt"], s["seed"], secondary=controller != "none")
    raise ValueError(f"scenario kind {scenario.kind!r} has no time-stepped plant")


def build_controller(scenario: Scenario, controller: str, der_id: int, plant: Plant):
    """The controller object of DER ``der_id`` (it owns that DER's random stream).

    Microgrid controllers start in the steady state of ``plant`` at t = 0: the
    secondary variable equals the DER's initial sharing term (n_i P_i or m_i I_i).
    """
    s = scenario.settings
    if scenario.kind == "phase":
        node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
        return QuantumController(der_id, controller, node.phase0, s["seed"], 1.0, s["shots"],
                                 s["integrator"], node.theta0, key_seed=s["key_seed"])
    if scenario.kind in ("ac", "dc"):
        params = scenario.spec.params
        u0 = float(plant.u[plant.index[der_id]])
        if controller in ("qsdc", "qdc", "qsdc-keyed"):
            return QuantumController(der_id, controller, params.pinner_gain * u0, s["seed"], params.pinner_gain,
                                     s["shots"], s["integrator"], check_pinner_range=True, key_seed=s["key_seed"])
        if controller == "dapi":
            return DapiController(der_id, u0, params.dapi_gain, params.frequency)
        if controller == "none":
            return DroopOnly(der_id)
    raise ValueError(f"scenario kind {scenario.kind!r} has no controller {controller!r}")
