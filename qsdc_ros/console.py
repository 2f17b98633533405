"""One console entry point per node, as ``ros2 run qsdc_ros NAME`` starts them (after a colcon build).

``qsdc_der ARGS`` is ``qsdc der ARGS``, ``qsdc_process ARGS`` is ``qsdc process ARGS``, and so on: the same
options, plans and ROS parameters (``--ros-args -p der_id:=3 ...``).
"""

from __future__ import annotations

import sys


def _command(name: str):
    def main() -> int:
        from .cli import main as qsdc

        return qsdc([name, *sys.argv[1:]])

    main.__doc__ = f"``qsdc {name}``: see ``qsdc {name} --help``."
    return main


der = _command("der")
plant = _command("plant")
eavesdropper = _command("eavesdropper")
recorder = _command("recorder")
forger = _command("forger")
process = _command("process")
