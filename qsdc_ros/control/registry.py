"""The one registry of secondary-controller kinds: name, link type, how to build one, how to draw it.

Everything that needs to know which controllers exist (the scenario loader,
the engines, the DER node, the run plan, the command line, the plots) asks
this module. A controller is built from the first measurement its DER sees,
so a DER process never needs the plant: at step 0 a microgrid runs in steady
state with u_i = the DER's sharing term, which the measurement carries.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from .dapi import DapiController, DroopOnly
from .quantum_controller import QuantumController
from .signals import Command, Measurement

#: what a link carries: twin qubits as density matrices, a classical number, or nothing
LINK_KINDS = ("quantum", "classical", None)


@dataclass(frozen=True)
class ControllerKind:
    """One kind of secondary controller.

    Attributes
    ----------
    name : str
        As on the command line and in scenario files.
    link : {"quantum", "classical", None}
        What its DERs exchange per step: ``quantum`` (ChannelPacket, twin density matrices),
        ``classical`` (ClassicalPacket, one number in the clear) or nothing.
    secondary : bool
        Whether it runs a secondary loop (the plant then starts with u_i = its sharing term).
    summary : str
        One line for ``--help``.
    build : callable
        ``build(scenario, der_id, measurement) -> controller`` with the first measurement the DER sees.
    style : tuple of (str, str)
        Matplotlib colour and line style in comparison plots.
    benchmark_only : bool
        Not offered for scenarios (the benchmark's no-computation floor).
    """

    name: str
    link: str | None
    secondary: bool
    summary: str
    build: Callable
    style: tuple[str, str] = ("0.5", "-")
    benchmark_only: bool = False


def _initial_secondary(measurement: Measurement) -> float:
    """u_i at the DER's first step: its sharing term (steady state under a secondary loop)."""
    return float(measurement.sharing_signal)


def _build_quantum(mode: str):
    def build(scenario, der_id: int, measurement: Measurement) -> QuantumController:
        s = scenario.settings
        if scenario.kind == "phase":
            node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
            return QuantumController(der_id, mode, node.phase0, s["seed"], 1.0, s["shots"], s["integrator"],
                                     node.theta0, key_seed=s["key_seed"])
        gain = scenario.spec.params.pinner_gain
        return QuantumController(der_id, mode, gain * _initial_secondary(measurement), s["seed"], gain, s["shots"],
                                 s["integrator"], check_pinner_range=True, key_seed=s["key_seed"])
    return build


def _build_dapi(scenario, der_id: int, measurement: Measurement) -> DapiController:
    params = scenario.spec.params
    return DapiController(der_id, _initial_secondary(measurement), params.dapi_gain, params.frequency)


def _build_droop(scenario, der_id: int, measurement: Measurement) -> DroopOnly:
    return DroopOnly(der_id)


class FloorController:
    """The benchmark's floor: a quantum-link controller that computes nothing.

    It sends one fixed twin pair every step and answers with its initial command, so a ROS run
    with it has the same nodes, topics and message sizes as a QSDC run and measures the cost of
    everything but the computation.
    """

    def __init__(self, der_id: int, secondary: float):
        from ..quantum.states import qubit_state
        from .signals import Telemetry, TwinPair

        state = qubit_state(0.5 * math.pi, 0.0)
        self.der_id, self.secondary = der_id, secondary
        self._pair = TwinPair(state, state)
        self.telemetry = Telemetry(0, der_id, 0.0, 0.0, (1.0, 0.0, 0.0))
        self.warnings: list[str] = []

    def outgoing(self, step: int):
        """The same pair every step."""
        return self._pair

    def update(self, measurement: Measurement, received, dt: float) -> Command:
        """The initial command again; telemetry with the step number only."""
        self.telemetry.step = measurement.step
        return Command(measurement.step, self.der_id, self.secondary, 0.0)


def _build_floor(scenario, der_id: int, measurement: Measurement) -> FloorController:
    return FloorController(der_id, _initial_secondary(measurement))


CONTROLLERS: dict[str, ControllerKind] = {k.name: k for k in (
    ControllerKind("qsdc", "quantum", True, "quantum-secure distributed control: random theta, atan2 read-out",
                   _build_quantum("qsdc"), ("0.3", "--")),
    ControllerKind("qdc", "quantum", True, "the earlier quantum distributed control: equator, arccos read-out",
                   _build_quantum("qdc"), ("C2", "-")),
    ControllerKind("qsdc-keyed", "quantum", True, "QSDC with a secret network phase key on every channel state",
                   _build_quantum("qsdc-keyed"), ("C4", "-.")),
    ControllerKind("dapi", "classical", True, "classical distributed-averaging PI (Simpson-Porco et al. 2015)",
                   _build_dapi, ("C3", "--")),
    ControllerKind("none", None, False, "primary droop alone, no secondary control", _build_droop, ("C0", ":")),
    ControllerKind("floor", "quantum", True, "benchmark floor: QSDC's messages, no computation", _build_floor,
                   benchmark_only=True),
)}


def names(include_benchmark: bool = False) -> tuple[str, ...]:
    """Controller names, in registry order (scenario controllers only, unless ``include_benchmark``)."""
    return tuple(n for n, k in CONTROLLERS.items() if include_benchmark or not k.benchmark_only)


def quantum_names() -> tuple[str, ...]:
    """Names of the controllers whose links carry qubits."""
    return tuple(n for n in names() if CONTROLLERS[n].link == "quantum")


def controller_kind(name: str) -> ControllerKind:
    """The registered kind ``name``; ValueError naming the known ones otherwise."""
    try:
        return CONTROLLERS[name]
    except KeyError:
        raise ValueError(f"unknown controller {name!r}; known: {', '.join(names(True))}") from None


def build_controller(scenario, name: str, der_id: int, measurement: Measurement):
    """The controller of DER ``der_id``, from the first (connected) measurement that DER sees.

    Parameters
    ----------
    scenario : Scenario
    name : str
        A registered controller name.
    der_id : int
        1-based DER id; the controller owns that DER's random stream.
    measurement : Measurement
        The DER's first measurement; microgrid controllers start in the steady state it shows
        (secondary variable = sharing term, Hz or V).
    """
    return controller_kind(name).build(scenario, der_id, measurement)
