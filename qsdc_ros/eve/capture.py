"""Eve's recording of an in-process run: a channel hook that keeps every packet, for the attackers.

:class:`TrafficCapture` is a ``channel`` hook of
:func:`~qsdc_ros.engine.inproc.run_inproc` that forwards every packet untouched
and keeps a copy; :meth:`TrafficCapture.traffic` turns the copies into the
:class:`~qsdc_ros.eve.attacks.LinkTraffic` the attackers read, scored
against the phase each packet was prepared from (the sender's phase after the
previous step, from the run's telemetry), as ``qsdc attack`` does for ROS
recordings.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..control.signals import TwinPair
from ..engine.inproc import run_inproc
from .attacks import AttackReport, LinkTraffic, run_attacks


class TrafficCapture:
    """Every quantum packet of a run, by directed link.

    Parameters
    ----------
    links : set of (int, int), optional
        The links to keep; all when None.
    """

    def __init__(self, links=None):
        self.links = set(links) if links is not None else None
        self.packets: dict[tuple[int, int], list[tuple[int, np.ndarray]]] = {}

    def __call__(self, step: int, source: int, destination: int, pair):
        if isinstance(pair, TwinPair) and (self.links is None or (source, destination) in self.links):
            self.packets.setdefault((source, destination), []).append((step, np.stack([pair.first, pair.second])))
        return pair

    def traffic(self, telemetry: Mapping[str, np.ndarray]) -> list[LinkTraffic]:
        """The kept packets with their true phases (rad), from a run's telemetry columns (``step``, ``phase_<i>``).

        A packet of step k carries the sender's phase after step k - 1; packets of
        step 0 and of steps without telemetry of the sender are left out.
        """
        row = {int(s): r for r, s in enumerate(telemetry["step"])}
        out = []
        for (source, destination), packets in sorted(self.packets.items()):
            phases = telemetry[f"phase_{source}"]
            kept = [(step, copies, phases[row[step - 1]]) for step, copies in packets
                    if step - 1 in row and np.isfinite(phases[row[step - 1]])]
            if kept:
                steps, copies, truth = zip(*kept, strict=True)
                out.append(LinkTraffic(f"{source}>{destination}", np.array(steps), np.array(copies), np.array(truth)))
        return out


def attack_inproc(scenario, controller: str, links=None, n_copies: int = 2000, window: int = 200,
                  seed: int = 0) -> tuple[AttackReport, object]:
    """Run ``scenario`` in process with Eve recording ``links`` (all by default) and attack what she saw.

    Returns
    -------
    (AttackReport, RunResult)
        The attackers' errors (as ``qsdc attack`` on a recording) and the run itself.
    """
    capture = TrafficCapture(links)
    result = run_inproc(scenario, controller, channel=capture)
    return run_attacks(controller, capture.traffic(result.telemetry), n_copies, window, seed), result
