"""qsdc_ros: quantum-secure distributed control (QSDC) of microgrids.

The core (every layer below ``ros`` in :mod:`qsdc_ros.layers`) imports no ROS
and is deterministic for a seed; ``qsdc_ros.ros`` is the thin ROS 2 shell that
moves the core's inputs and outputs between processes.
"""

__version__ = "0.5.0"
