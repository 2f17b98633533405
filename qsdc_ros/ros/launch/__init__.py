"""Starting a run plan's processes on a host and watching them: the launcher (``qsdc run``, ``qsdc host``), the
host agent that hears the plant from a host without it, and a free ROS domain for each run."""
