"""The centralized in-process engine: every DER and the plant in one lockstep loop.

Per step k: the plant measures; every connected DER prepares its twin pair
for each neighbour; each connected DER steps with the pairs of the neighbours
the plant listed; the plant advances with the commands. The ROS engine moves
the same objects' inputs and outputs between processes in the same order.
"""

from __future__ import annotations

import time
from typing import Callable

from ..scenario.loader import Scenario
from ..security.link_keys import LinkKeys
from .factory import KEYED, build_controller, build_plant, check_controller
from .result import RunResult, TelemetryLog

ProgressFn = Callable[[int, int], None]


def run_inproc(scenario: Scenario, controller: str, progress: ProgressFn | None = None, channel=None,
               link_keys: LinkKeys | None = None) -> RunResult:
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
        to a packet (an attacker such as :class:`~qsdc_ros.security.intercept_resend.InterceptResend`);
        the identity when omitted.
    link_keys : LinkKeys, optional
        Secrets of the links for the keyed mode; by default the ``key_seed`` ones,
        or with ``link_keys = bb84`` the outcome of an in-process BB84 exchange.

    Returns
    -------
    RunResult
    """
    check_controller(scenario, controller)
    plant = build_plant(scenario, controller)
    notes = []
    if controller == KEYED and link_keys is None and scenario.settings["link_keys"] == "bb84":
        link_keys, notes = _bb84_link_keys(scenario)
    controllers = {i: build_controller(scenario, controller, i, plant, link_keys) for i in plant.ids}
    telemetry = TelemetryLog(plant.ids)
    dt, n_steps = scenario.settings["dt"], scenario.n_steps
    every = max(1, n_steps // 20)
    started = time.perf_counter()
    for step in range(n_steps):
        measurements = plant.measurements(step)
        live = [i for i in plant.ids if measurements[i].connected]
        commands = {}
        for i in live:
            received = _deliver(controllers, step, i, measurements[i].neighbors, channel)
            commands[i] = controllers[i].update(measurements[i], received, dt)
            telemetry.add(controllers[i].telemetry)
        plant.advance(step, commands)
        if progress and (step % every == 0 or step == n_steps - 1):
            progress(step + 1, n_steps)
    wall = time.perf_counter() - started
    warnings = notes + [w for c in controllers.values() for w in getattr(c, "warnings", [])]
    alarms = sorted((a for c in controllers.values() for a in getattr(c, "alarms", [])), key=lambda a: a.step)
    return RunResult(scenario, "inproc", controller, plant.columns(), telemetry.columns(), wall_s=wall,
                     warnings=warnings, events=plant.fired_events(), alarms=[a.as_dict() for a in alarms])


def _deliver(controllers, step: int, receiver: int, neighbours, channel) -> dict:
    """What reaches ``receiver`` at ``step``: each neighbour's pair for it, through ``channel``; nothing on a
    link the sender has no pair for (a refused keyed link, droop alone)."""
    received = {}
    for j in neighbours:
        payload = controllers[j].outgoing(step, receiver)
        if payload is not None:
            received[j] = payload if channel is None else channel(step, j, receiver, payload)
    return received


def _bb84_link_keys(scenario: Scenario) -> tuple[LinkKeys, list[str]]:
    """The keys of an in-process BB84 exchange on every directed link, and a line for each link it refused."""
    from ..security.key_exchange import exchange_keys

    report = exchange_keys(scenario)
    return report.link_keys(), [f"link {link} refused: {r.reason}" for link, r in report.results.items()
                                if r.status != "ok"]
