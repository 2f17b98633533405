"""Scenario and parameter files: YAML with units, read into plain dataclasses. No ROS."""

from ..spec.errors import ScenarioError
from .loader import Scenario, available_scenarios, load_scenario

__all__ = ["ScenarioError", "Scenario", "available_scenarios", "load_scenario"]
