"""The centralized in-process engine: every DER and the plant in one lockstep loop.

Per step k: the plant measures; every connected DER prepares its twin pair;
each connected DER steps with the pairs of the neighbours the plant listed;
the plant advances with the commands. The ROS engine moves the same objects'
inputs and outputs between processes in the same order.
"""

from __future__ import annotations

import time
from typing import Callable

from ..scenario.loader import Scenario
from .factory import build_controller, build_plant, check_controller
from .result import RunResult, TelemetryLog

ProgressFn = Callable[[int, int], None]


def run_inproc(scenario: Scenario, controller: str, progress: ProgressFn | None = None, channel=None) -> RunResult:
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

    Returns
    -------
    RunResult
    """
    check_controller(scenario, controller)
    plant = build_plant(scenario, controller)
    controllers = {}  # built at each DER's first connected step, as a DER node does
    telemetry = TelemetryLog(plant.ids)
    dt, n_steps = scenario.settings["dt"], scenario.n_steps
    every = max(1, n_steps // 20)
    started = time.perf_counter()
    for step in range(n_steps):
        measurements = plant.measurements(step)
        live = [i for i in plant.ids if measurements[i].connected]
        for i in live:
            if i not in controllers:
                controllers[i] = build_controller(scenario, controller, i, measurements[i])
        outgoing = {i: controllers[i].outgoing(step) for i in live}
        commands = {}
        for i in live:
            if channel is None:
                received = {j: outgoing[j] for j in measurements[i].neighbors}
            else:
                received = {j: channel(step, j, i, outgoing[j]) for j in measurements[i].neighbors}
            commands[i] = controllers[i].update(measurements[i], received, dt)
            telemetry.add(controllers[i].telemetry)
        plant.advance(step, commands)
        if progress and (step % every == 0 or step == n_steps - 1):
            progress(step + 1, n_steps)
    wall = time.perf_counter() - started
    warnings = [w for c in controllers.values() for w in getattr(c, "warnings", [])]
    return RunResult(scenario, "inproc", controller, plant.columns(), telemetry.columns(), wall_s=wall,
                     warnings=warnings, events=plant.fired_events())
