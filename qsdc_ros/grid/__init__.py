"""Plants: what the secondary controllers act on (phase targets, AC and DC microgrids). No ROS."""
