"""The ROS 2 shell around the core: the only package that imports rclpy (and only where it must).

Its subpackages, each importing only those above it in this list:

* :mod:`.transport`: what travels: raw CDR of the lockstep's messages (``wire``), conversion to and from the
  ``qsdc_msgs`` message classes (``codec``, ``bb84_codec``), message types by name, the QoS profiles, the
  discovery environment and the Fast DDS profile of runs over several hosts (``profiles/``).
* :mod:`.recording`: rosbag2 bag directories and their MCAP files, written and read back tolerantly.
* :mod:`.live`: the live view served to Foxglove and the Foxglove layout.
* :mod:`.nodes`: the plan-driven nodes (DER, plant, recorder, eavesdropper, forger), each with its ``main()``, and
  what hosts them in a process: command lines, context and executor, the stop order, ``/diagnostics``.
* :mod:`.launch`: starting a plan's processes on a host and watching them (the launcher, the host agent, a free
  ROS domain per run).
* :mod:`.tools`: what the ``qsdc`` commands do with a finished run: replay, redraw, health, attacks on the
  recording, collecting the folders of several hosts.
"""
