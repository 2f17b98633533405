"""What scenario and parameter files describe, as plain dataclasses: typed YAML reading with units and one error
type, communication graphs, events, the kinds' specs (phase, AC, DC, eve). No ROS."""
