"""The batched in-process path: every DER's step at once, as arrays (see :mod:`qsdc_ros.engine.inproc`).

Per step: ``plant.read`` gives every DER's readings as arrays, the neighbour
table follows the connections, the batched controller steps every connected
DER, and ``plant.apply`` takes their commands. Telemetry goes to the run's
TelemetryLog a step at a time; plant rows stream to disk as they come, so
memory stays flat however long the run.
"""

from __future__ import annotations

import numpy as np

from ..control.neighbour_table import NeighbourTable
from ..scenario.loader import Scenario
from .factory import build_batch, build_plant
from .result import RunResult, TelemetryLog
from .steps import TimedSteps


def run_batched(scenario: Scenario, controller: str, progress=None) -> RunResult:
    """Run ``scenario`` with ``controller``, all DERs batched; as :func:`~qsdc_ros.engine.inproc.run_inproc`."""
    steps = TimedSteps(scenario.n_steps, progress)
    plant = build_plant(scenario, controller)
    batch = build_batch(scenario, controller, plant)
    table = NeighbourTable(plant.ids, {i: plant.neighbours_of(i) for i in plant.ids})
    telemetry = TelemetryLog(plant.ids)
    dt = scenario.run_settings.dt
    for step in steps:
        readings = plant.read(step)
        table.update(readings.connected)
        secondary, phase = batch.step(readings, table, dt)
        if batch.telemetry is not None and np.any(readings.connected):
            telemetry.add_step(step, batch.telemetry)
        plant.apply(step, secondary, phase, readings.connected)
    return RunResult(scenario, "inproc", controller, plant.columns(), telemetry.columns(), wall_s=steps.wall_s,
                     warnings=list(batch.warnings), events=plant.fired_events(), engine_path="batched",
                     setup_s=steps.setup_s)
