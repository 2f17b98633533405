"""Scenarios: a scenario file found, read, checked and overridden into a :class:`Scenario` (settings in canonical
units, the kind's spec), and the ring families. No ROS.

Importing the package registers the built-in kinds (:mod:`.kinds`).
"""

from ..schema.errors import ScenarioError
from . import kinds  # noqa: F401  (registers the built-in kinds)
from .loader import Scenario, available_scenarios, load_scenario

__all__ = ["Scenario", "ScenarioError", "available_scenarios", "load_scenario"]
