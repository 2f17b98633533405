"""Building the plant and the per-DER controllers of a scenario.

Both engines call these, so a ROS run and an in-process run start from
identical objects for the same seed.
"""

from __future__ import annotations

import numpy as np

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
    if scenario.model == "phase":
        return PhaseTargetPlant(scenario.spec, s["dt"], s["seed"])
    if scenario.model == "ac":
        return AcPlant(scenario.spec, s["dt"], s["seed"], secondary=controller != "none")
    if scenario.model == "dc":
        from ..grid.dc_plant import DcPlant

        return DcPlant(scenario.spec, s["dt"], s["seed"], secondary=controller != "none")
    raise ValueError(f"scenario kind {scenario.kind!r} has no time-stepped plant")


def _quantum_arguments(scenario: Scenario, controller: str, der_id: int, plant: Plant) -> dict:
    """Keyword arguments of DER ``der_id``'s quantum controller (per-DER and batched alike)."""
    s = scenario.settings
    common = dict(mode=controller, seed=s["seed"], shots=s["shots"], key_seed=s["key_seed"])
    if scenario.model == "phase":
        node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
        return dict(common, phase0=node.phase0, pinner_gain=1.0, theta0=node.theta0, check_pinner_range=False)
    gain = scenario.spec.params.pinner_gain
    return dict(common, phase0=gain * float(plant.u[plant.index[der_id]]), pinner_gain=gain, theta0=None,
                check_pinner_range=True)


def build_controller(scenario: Scenario, controller: str, der_id: int, plant: Plant):
    """The controller object of DER ``der_id`` (it owns that DER's random stream).

    Microgrid controllers start in the steady state of ``plant`` at t = 0: the
    secondary variable equals the DER's initial sharing term (n_i P_i or m_i I_i).
    """
    if controller in ("qsdc", "qdc", "qsdc-keyed") and scenario.model in ("phase", "ac", "dc"):
        return QuantumController(der_id, integrator=scenario.settings["integrator"],
                                 **_quantum_arguments(scenario, controller, der_id, plant))
    if scenario.model in ("ac", "dc"):
        params = scenario.spec.params
        u0 = float(plant.u[plant.index[der_id]])
        if controller == "dapi":
            return DapiController(der_id, u0, params.dapi_gain, params.frequency)
        if controller == "none":
            return DroopOnly(der_id)
    raise ValueError(f"scenario kind {scenario.kind!r} has no controller {controller!r}")


def build_batch(scenario: Scenario, controller: str, plant: Plant):
    """Every DER's controller as one batched object (:mod:`qsdc_ros.control.quantum_batch`,
    :mod:`qsdc_ros.control.classical_batch`), with the parameters :func:`build_controller` gives each DER."""
    from ..control.classical_batch import DapiBatch, DroopBatch
    from ..control.quantum_batch import QuantumBatch

    if controller in ("qsdc", "qdc", "qsdc-keyed") and scenario.model in ("phase", "ac", "dc"):
        per_der = [_quantum_arguments(scenario, controller, i, plant) for i in plant.ids]
        first = per_der[0]
        theta0 = np.array([np.nan if a["theta0"] is None else a["theta0"] for a in per_der])
        return QuantumBatch(plant.ids, controller, np.array([a["phase0"] for a in per_der]), first["seed"],
                            first["pinner_gain"], first["shots"], theta0, first["check_pinner_range"],
                            first["key_seed"])
    if scenario.model in ("ac", "dc"):
        params = scenario.spec.params
        if controller == "dapi":
            return DapiBatch(plant.u.copy(), params.dapi_gain, params.frequency)
        if controller == "none":
            return DroopBatch(len(plant.ids))
    raise ValueError(f"scenario kind {scenario.kind!r} has no controller {controller!r}")
