"""The centralized in-process engine: every DER and the plant in one lockstep loop.

Per step k: the plant measures; every connected DER prepares its twin pair
for each neighbour; each connected DER steps with the pairs of the neighbours
the plant listed; the plant advances with the commands. The ROS engine moves
the same objects' inputs and outputs between processes in the same order.

Two paths do this. The **batched** path (:mod:`qsdc_ros.engine.batched`, the
default) steps all DERs at once as arrays; the **per-DER** path below steps one
controller object per DER, exactly as the ROS DER nodes do. They give the same
trajectories bit for bit (tests). The per-DER path is taken when the batched one
cannot reproduce it (:func:`per_der_reason`) or when asked for (``path="per-der"``).
"""

from __future__ import annotations

from ..control.registry import controller_kind
from ..link.scenario_links import lossy
from ..otp import OtpLinkKeys, run_pools
from ..scenario.loader import Scenario
from ..schema.errors import ScenarioError
from ..security.key_exchange import exchange_keys, refused_line
from ..security.link_keys import LinkKeys
from .batched import run_batched
from .factory import build_controller, build_plant, check_controller
from .result import RunResult, TelemetryLog
from .steps import ProgressFn, TimedSteps

PATHS = ("auto", "batched", "per-der")


def per_der_reason(scenario: Scenario, controller: str, channel=None) -> str | None:
    """Why this run needs the per-DER path, or None when the batched path reproduces it."""
    kind = controller_kind(controller)
    if channel is not None:
        return "an attacker acts on each channel packet"
    if kind.keyed:
        return "per-link keys and check pairs are not batched"
    s = scenario.run_settings
    if kind.link == "quantum" and s.channel_noise:
        return "channel noise is not batched"
    if kind.link == "quantum" and lossy(s, scenario.link_lengths):
        return "physical links (fiber, detectors) are not batched"
    if s.integrator == "exact" and kind.link == "quantum":
        return "the exact Lindblad integrator is not batched"
    return None


def run_inproc(scenario: Scenario, controller: str, progress: ProgressFn | None = None, channel=None,
               path: str = "auto", link_keys: LinkKeys | None = None, key_exchange_eve=None) -> RunResult:
    """Run ``scenario`` with ``controller`` in this process.

    Parameters
    ----------
    scenario : Scenario
        A loaded time-stepped scenario.
    controller : str
        One of ``scenario.controllers``.
    progress : callable, optional
        Called as ``progress(step, n_steps)`` now and then.
    channel : callable, optional
        ``channel(step, source, destination, payload) -> payload``: what the link does
        to a packet (an attacker such as :class:`~qsdc_ros.eve.intercept_resend.InterceptResend`);
        the identity when omitted. Runs on the per-DER path.
    path : {"auto", "batched", "per-der"}
        ``auto``: batched unless :func:`per_der_reason` gives a reason; ``batched`` refuses
        (ValueError) what it cannot reproduce; ``per-der`` always steps one controller per DER.
    link_keys : LinkKeys, optional
        Secrets of the links for the keyed mode; by default the ``key_seed`` ones,
        or with ``link_keys = bb84`` the outcome of an in-process BB84 exchange.
    key_exchange_eve : callable, optional
        With ``link_keys = bb84``: what the quantum channel does to the exchange's qubits
        (:class:`~qsdc_ros.eve.intercept_resend.Bb84InterceptResend`), as ``qsdc keys --intercept-resend``.

    Returns
    -------
    RunResult
        With ``engine_path`` saying which path ran (and why, for per-DER), the eavesdropping ``alarms`` and,
        with ``link_keys = bb84``, the exchange's ``keys.json`` (``key_exchange``).
    """
    if path not in PATHS:
        raise ValueError(f"unknown in-process path {path!r}; choose one of {PATHS}")
    check_controller(scenario, controller)
    if scenario.run_settings.key_source == "etsi014":
        raise ScenarioError(*scenario.culprit("key_source"),
                            "etsi014 takes the keys from a key manager, which a ROS run has (--engine ros); "
                            "key_source=links draws the same bits in this process")
    reason = per_der_reason(scenario, controller, channel)
    if path == "batched" and reason:
        raise ValueError(f"the batched path cannot run this: {reason}")
    if path != "per-der" and reason is None:
        return run_batched(scenario, controller, progress)
    steps = TimedSteps(scenario.n_steps, progress)
    plant = build_plant(scenario, controller)
    notes: list[str] = []
    key_exchange = None
    if controller_kind(controller).keyed and link_keys is None and scenario.run_settings.link_keys == "bb84":
        link_keys, notes, key_exchange = bb84_link_keys(scenario, key_exchange_eve)
    controllers = {}  # built at each DER's first connected step, as a DER node does
    telemetry = TelemetryLog(plant.ids)
    dt = scenario.run_settings.dt
    for step in steps:
        measurements = plant.measurements(step)
        live = [i for i in plant.ids if measurements[i].connected]
        for i in live:
            if i not in controllers:
                controllers[i] = build_controller(scenario, controller, i, measurements[i], link_keys)
        sent = _outgoing(controllers, step, {i: measurements[i].neighbors for i in live})  # all before any update
        commands = {}
        for i in live:
            received = _deliver(sent, step, i, measurements[i].neighbors, channel)
            commands[i] = controllers[i].update(measurements[i], received, dt)
            telemetry.add(controllers[i].telemetry)
        plant.advance(step, commands)
    warnings = notes + [w for c in controllers.values() for w in getattr(c, "warnings", [])]
    alarms = sorted((a for c in controllers.values() for a in getattr(c, "alarms", [])), key=lambda a: a.step)
    result = RunResult(scenario, "inproc", controller, plant.columns(), telemetry.columns(), wall_s=steps.wall_s,
                       warnings=warnings, events=plant.fired_events(), alarms=[a.as_dict() for a in alarms],
                       engine_path=f"per-der ({reason or 'asked for'})", setup_s=steps.setup_s,
                       key_exchange=key_exchange, silent_copies=silent_copies(controllers),
                       **run_pools(otp_keys(controllers), scenario.n_steps))
    result.key_ledgers = {(i, link): ledger for i, keys in otp_keys(controllers).items()
                          for link, ledger in keys.ledgers().items()}
    return result


def otp_keys(controllers) -> dict[int, OtpLinkKeys]:
    """DER id -> its controller's one-time-pad keys (``key_mode = otp``); {} in any other mode."""
    return {i: c.link_keys for i, c in controllers.items() if isinstance(getattr(c, "link_keys", None), OtpLinkKeys)}


def silent_copies(controllers) -> dict[str, int]:
    """``"i>j"`` -> steps in which no copy of i reached j (lossy links with shots), over every controller."""
    return {f"{i}>{j}": n for j, c in sorted(controllers.items())
            for i, n in sorted(getattr(c, "silent_steps", {}).items())}


def _outgoing(controllers, step: int, neighbours: dict) -> dict:
    """What each sender sends each receiver at ``step``, {(sender, receiver): payload}, taken from the senders'
    states before the step (a DER sends before it updates, as over ROS)."""
    return {(j, i): controllers[j].outgoing(step, i) for i, senders in neighbours.items() for j in senders}


def _deliver(sent: dict, step: int, receiver: int, neighbours, channel) -> dict:
    """What reaches ``receiver`` at ``step``: each neighbour's payload for it, through ``channel``; nothing on a
    link the sender has no payload for (a refused keyed link, droop alone)."""
    received = {}
    for j in neighbours:
        payload = sent[j, receiver]
        if payload is not None:
            received[j] = payload if channel is None else channel(step, j, receiver, payload)
    return received


def bb84_link_keys(scenario: Scenario, eve=None) -> tuple[LinkKeys, list[str], dict]:
    """The keys of an in-process BB84 exchange on every directed link (through ``eve``, if given), a line for
    each link it refused, and the exchange's ``keys.json``."""
    report = exchange_keys(scenario, eve)
    return report.link_keys(), [refused_line(link, r.reason) for link, r in report.results.items()
                                if r.status != "ok"], report.as_json()
