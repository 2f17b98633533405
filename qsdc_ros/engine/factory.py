"""Building the plant and the per-DER controllers of a scenario.

Both engines call these, so a ROS run and an in-process run start from
identical objects for the same seed.
"""

from __future__ import annotations

from ..control.dapi import DapiController, DroopOnly
from ..control.quantum_controller import MODES as QUANTUM_MODES
from ..control.quantum_controller import QuantumController
from ..grid.ac_plant import AcPlant
from ..grid.base import Plant
from ..grid.phase_target import PhaseTargetPlant
from ..scenario.graph import neighbours
from ..scenario.loader import Scenario
from ..security.link_keys import LinkKeys
from ..security.sequential_test import CusumDesign, design_cusum

#: the controller whose links carry per-link phase keys and check pairs
KEYED = "qsdc-keyed"


class UnsupportedController(ValueError):
    """The controller does not apply to this scenario."""


def check_controller(scenario: Scenario, controller: str) -> None:
    """Raise UnsupportedController, naming the ones that apply, when ``scenario`` does not list ``controller``."""
    if controller not in scenario.controllers:
        raise UnsupportedController(
            f"controller {controller!r} does not apply to {scenario.name}; it runs with: {', '.join(scenario.controllers)}")
    s = scenario.settings
    if s.get("check_fraction") and controller != KEYED:
        raise UnsupportedController(
            f"check pairs (check_fraction = {s['check_fraction']:g}) need --controller {KEYED}: without a phase key "
            f"on the link an eavesdropper could tell a check state from data")
    if s.get("link_keys") == "bb84" and controller != KEYED:
        raise UnsupportedController(f"BB84 link keys (link_keys = bb84) feed the per-link keys of {KEYED}, "
                                    f"not {controller}")


def check_design(scenario: Scenario) -> CusumDesign | None:
    """The sequential test of every incoming link (None without check pairs), from channel_noise, check_fraction, dt."""
    s = scenario.settings
    if not s.get("check_fraction"):
        return None
    return design_cusum(s["channel_noise"], s["check_fraction"], s["dt"])


def pre_shared_link_keys(scenario: Scenario) -> LinkKeys:
    """Link secrets derived from the scenario's ``key_seed`` for every directed link of its graph."""
    return LinkKeys.pre_shared(scenario.settings["key_seed"], communication_edges(scenario))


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


def build_controller(scenario: Scenario, controller: str, der_id: int, plant: Plant,
                     link_keys: LinkKeys | None = None):
    """The controller object of DER ``der_id`` (it owns that DER's random stream).

    Microgrid controllers start in the steady state of ``plant`` at t = 0: the
    secondary variable equals the DER's initial sharing term (n_i P_i or m_i I_i).

    Parameters
    ----------
    link_keys : LinkKeys, optional
        Secrets of the links (keyed mode): the result of a BB84 exchange, or a
        keystore's; the ``key_seed`` ones when omitted and ``link_keys`` is pre-shared.
    """
    s = scenario.settings
    if controller in QUANTUM_MODES:
        if controller == KEYED and link_keys is None:
            if s["link_keys"] == "bb84":
                raise ValueError("BB84 link keys come out of the key exchange: run it first "
                                 "(qsdc_ros.security.key_exchange.exchange_keys) and pass its link_keys")
            link_keys = pre_shared_link_keys(scenario)
        security = dict(link_keys=link_keys, check_fraction=s["check_fraction"], channel_noise=s["channel_noise"],
                        cusum=check_design(scenario), neighbours=neighbours(communication_edges(scenario), der_id))
    if scenario.kind == "phase" and controller in QUANTUM_MODES:
        node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
        return QuantumController(der_id, controller, node.phase0, s["seed"], 1.0, s["shots"],
                                 s["integrator"], node.theta0, **security)
    if scenario.kind in ("ac", "dc"):
        params = scenario.spec.params
        u0 = float(plant.u[plant.index[der_id]])
        if controller in QUANTUM_MODES:
            return QuantumController(der_id, controller, params.pinner_gain * u0, s["seed"], params.pinner_gain,
                                     s["shots"], s["integrator"], check_pinner_range=True, **security)
        if controller == "dapi":
            return DapiController(der_id, u0, params.dapi_gain, params.frequency)
        if controller == "none":
            return DroopOnly(der_id)
    raise ValueError(f"scenario kind {scenario.kind!r} has no controller {controller!r}")
