"""``qsdc_process --plan P --name PROCESS`` (``qsdc process ...``): every node a plan puts in one process.

The launcher starts one of these per process of the plan on its host
(``python -m qsdc_ros.ros.nodes.process``); the nodes, whatever their roles,
share one executor (:func:`~.hosting.host`).
"""

from __future__ import annotations

import sys

from .command import NodeCommand, parse
from .der_node import DerNode
from .eavesdropper_node import EavesdropperNode
from .forger_node import ForgerNode
from .hosting import host
from .plant_node import PlantNode
from .recorder_node import RecorderNode


class OwnKme:
    """The run's own key manager (:class:`~.kme_node.KmeNode`), imported by the one process that hosts it: its
    HTTPS server (aiohttp) takes about 0.3 s to import, which no other process should pay."""

    @staticmethod
    def from_plan(*args, **kwargs):
        from .kme_node import KmeNode
        return KmeNode.from_plan(*args, **kwargs)


#: the node class of each role of a plan
NODE_CLASSES = {"der": DerNode, "plant": PlantNode, "eavesdropper": EavesdropperNode, "recorder": RecorderNode,
                "forger": ForgerNode, "kme": OwnKme}


def host_command(command: NodeCommand) -> int:
    """Host the nodes of ``command``, whatever their roles; the exit status (see :func:`~.hosting.host`)."""
    return host(command, NODE_CLASSES)


def main(argv: list[str] | None = None) -> int:
    """``qsdc_process --plan P --name PROCESS [--out DIR] [--ros-args ...]``; the exit status."""
    return host(parse("process", argv), NODE_CLASSES)


if __name__ == "__main__":
    sys.exit(main())
