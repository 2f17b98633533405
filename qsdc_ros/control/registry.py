"""The one registry of secondary-controller kinds: name, link type, how to build one, how to draw it.

Everything that needs to know which controllers exist (the scenario loader,
the engines, the DER node, the run plan, the command line, the plots) asks
this module. A controller is built from the first measurement its DER sees,
so a DER process never needs the plant: at step 0 a microgrid runs in steady
state with u_i = the DER's sharing term, which the measurement carries.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..grid.base import Plant
from ..link.scenario_links import incoming_arrivals
from ..otp import OtpLinkKeys, otp_link_keys
from ..quantum.states import qubit_state
from ..schema.errors import ScenarioError
from ..schema.graph import neighbours
from ..schema.protocols import RunScenario
from ..security.link_keys import KeySource, LinkKeys
from ..security.sequential_test import design_cusum
from .classical_batch import DapiBatch, DroopBatch
from .dapi import DapiController, DroopOnly
from .quantum_batch import QuantumBatch
from .quantum_controller import QuantumController
from .signals import Command, Measurement, Telemetry, TwinPair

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
    build_batch : callable or None
        ``build_batch(scenario, plant) -> batch``: every DER's controller as one array-stepped object for
        the batched in-process engine, from the plant's initial state (what each DER's first measurement
        shows); None when the kind has no batched form.
    keyed : bool
        Its links carry per-link phase keys (and, with ``check_fraction``, check pairs); link secrets come
        from the scenario's ``key_seed``, a keystore or a BB84 exchange.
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
    build_batch: Callable | None = None
    style: tuple[str, str] = ("0.5", "-")
    benchmark_only: bool = False
    keyed: bool = False


def _initial_secondary(measurement: Measurement) -> float:
    """u_i at the DER's first step: its sharing term (steady state under a secondary loop)."""
    return float(measurement.sharing_signal)


def _quantum_arguments(scenario: RunScenario, mode: str, der_id: int, initial_secondary: float) -> dict[str, Any]:
    """Keyword arguments of DER ``der_id``'s quantum controller (per DER and batched alike)."""
    s = scenario.run_settings
    common = dict(mode=mode, seed=s.seed, shots=s.shots)
    if scenario.model == "phase":
        node = next(n for n in scenario.spec.nodes if n.der_id == der_id)
        return dict(common, phase0=node.phase0, pinner_gain=1.0, theta0=node.theta0, check_pinner_range=False)
    gain = scenario.spec.params.pinner_gain
    return dict(common, phase0=gain * initial_secondary, pinner_gain=gain, theta0=None, check_pinner_range=True)


def _security_arguments(scenario: RunScenario, keyed: bool, der_id: int, link_keys: KeySource | None
                        ) -> dict[str, Any]:
    """What a DER's quantum controller needs of the channel: channel noise and its links' arrivals (every quantum
    mode);
    link secrets, check fraction, the sequential test and the DER's neighbours (keyed mode)."""
    s = scenario.run_settings
    out: dict[str, Any] = {"channel_noise": s.channel_noise,
           "arrivals": incoming_arrivals(s, der_id, neighbours(scenario.communication_edges, der_id),
                                         scenario.link_lengths)}
    if keyed:
        if s.check_fraction and any(not a.certain for a in out["arrivals"].values()):
            source, key = scenario.culprit("check_fraction")
            raise ScenarioError(source, key,
                                "check pairs over links that lose copies are not modelled (a lost check copy "
                                f"cannot be measured); use check_fraction=0 or link=ideal (link={s.link}, "
                                f"fiber_km={s.fiber_km:g})")
        otp = s.key_mode == "otp"
        if otp and not isinstance(link_keys, OtpLinkKeys):
            link_keys = otp_link_keys(scenario, der_id)
        if link_keys is None:
            if s.link_keys == "bb84":
                raise ValueError("BB84 link keys come out of the key exchange: run it first "
                                 "(qsdc_ros.security.key_exchange.exchange_keys) and pass its link_keys")
            link_keys = LinkKeys.pre_shared(s.key_seed, scenario.communication_edges)
        out.update(link_keys=link_keys, check_fraction=s.check_fraction, theta_grid=otp,
                   cusum=design_cusum(s.channel_noise, s.check_fraction, s.dt) if s.check_fraction
                   else None, neighbours=neighbours(scenario.communication_edges, der_id))
    return out


def _build_quantum(mode: str, keyed: bool = False) -> Callable[..., QuantumController]:
    def build(scenario: RunScenario, der_id: int, measurement: Measurement, link_keys: KeySource | None = None
              ) -> QuantumController:
        return QuantumController(der_id, integrator=scenario.run_settings.integrator,
                                 **_quantum_arguments(scenario, mode, der_id, _initial_secondary(measurement)),
                                 **_security_arguments(scenario, keyed, der_id, link_keys))
    return build


def _initial_secondaries(plant: Plant) -> np.ndarray:
    """u_i at step 0 of every DER (the steady state each first measurement shows); 0 for the phase plant."""
    return plant.u.copy() if hasattr(plant, "u") else np.zeros(len(plant.ids))


def _batch_quantum(mode: str) -> Callable[[RunScenario, Plant], QuantumBatch]:
    def build_batch(scenario: RunScenario, plant: Plant) -> QuantumBatch:
        u0 = _initial_secondaries(plant)
        per_der = [_quantum_arguments(scenario, mode, i, float(u0[k])) for k, i in enumerate(plant.ids)]
        first = per_der[0]
        theta0 = np.array([np.nan if a["theta0"] is None else a["theta0"] for a in per_der])
        return QuantumBatch(plant.ids, mode, np.array([a["phase0"] for a in per_der]), first["seed"],
                            first["pinner_gain"], first["shots"], theta0, first["check_pinner_range"])
    return build_batch


def _batch_dapi(scenario: RunScenario, plant: Plant) -> DapiBatch:
    params = scenario.spec.params
    return DapiBatch(_initial_secondaries(plant), params.dapi_gain, params.frequency)


def _batch_droop(scenario: RunScenario, plant: Plant) -> DroopBatch:
    return DroopBatch(len(plant.ids))


def _build_dapi(scenario: RunScenario, der_id: int, measurement: Measurement, link_keys: KeySource | None = None
                ) -> DapiController:
    params = scenario.spec.params
    return DapiController(der_id, _initial_secondary(measurement), params.dapi_gain, params.frequency)


def _build_droop(scenario: RunScenario, der_id: int, measurement: Measurement, link_keys: KeySource | None = None
                 ) -> DroopOnly:
    return DroopOnly(der_id)


class FloorController:
    """The benchmark's floor: a quantum-link controller that computes nothing.

    It sends one fixed twin pair every step and answers with its initial command, so a ROS run
    with it has the same nodes, topics and message sizes as a QSDC run and measures the cost of
    everything but the computation.
    """

    def __init__(self, der_id: int, secondary: float):
        state = qubit_state(0.5 * math.pi, 0.0)
        self.der_id, self.secondary = der_id, secondary
        self._pair = TwinPair(state, state)
        self.telemetry = Telemetry(0, der_id, 0.0, 0.0, (1.0, 0.0, 0.0))
        self.warnings: list[str] = []

    def outgoing(self, step: int, destination: int | None = None) -> TwinPair:
        """The same pair every step, for every destination."""
        return self._pair

    def update(self, measurement: Measurement, received: Mapping[int, TwinPair], dt: float) -> Command:
        """The initial command again; telemetry with the step number only."""
        self.telemetry.step = measurement.step
        return Command(measurement.step, self.der_id, self.secondary, 0.0)


#: one DER's controller, of any kind (:func:`build_controller`)
Controller = QuantumController | DapiController | DroopOnly | FloorController


def _build_floor(scenario: RunScenario, der_id: int, measurement: Measurement, link_keys: KeySource | None = None
                 ) -> FloorController:
    return FloorController(der_id, _initial_secondary(measurement))


CONTROLLERS: dict[str, ControllerKind] = {k.name: k for k in (
    ControllerKind("qsdc", "quantum", True, "quantum-secure distributed control: random theta, atan2 read-out",
                   _build_quantum("qsdc"), _batch_quantum("qsdc"), ("0.3", "--")),
    ControllerKind("qdc", "quantum", True, "the earlier quantum distributed control: equator, arccos read-out",
                   _build_quantum("qdc"), _batch_quantum("qdc"), ("C2", "-")),
    ControllerKind("qsdc-keyed", "quantum", True, "QSDC with a secret phase key per link, and optional check pairs "
                   "that detect an eavesdropper", _build_quantum("qsdc-keyed", keyed=True), None, ("C4", "-."),
                   keyed=True),
    ControllerKind("dapi", "classical", True, "classical distributed-averaging PI (Simpson-Porco et al. 2015)",
                   _build_dapi, _batch_dapi, ("C3", "--")),
    ControllerKind("none", None, False, "primary droop alone, no secondary control", _build_droop, _batch_droop,
                   ("C0", ":")),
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


def build_controller(scenario: RunScenario, name: str, der_id: int, measurement: Measurement,
                     link_keys: KeySource | None = None) -> Controller:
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
    link_keys : LinkKeys, optional
        Secrets of the links (keyed mode): a BB84 exchange's or a keystore's; the ``key_seed`` ones when
        omitted.
    """
    return controller_kind(name).build(scenario, der_id, measurement, link_keys)


def build_batch(scenario: RunScenario, name: str, plant: Plant) -> QuantumBatch | DapiBatch | DroopBatch:
    """Every DER's controller of kind ``name`` as one batched object (:mod:`.quantum_batch`,
    :mod:`.classical_batch`), with the parameters :func:`build_controller` gives each DER at step 0."""
    kind = controller_kind(name)
    if kind.build_batch is None:
        raise ValueError(f"controller {name!r} has no batched form")
    return kind.build_batch(scenario, plant)
