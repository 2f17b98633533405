"""Engines that step a scenario: the in-process lockstep engine and its run result. No ROS."""

from .inproc import run_inproc
from .result import RunResult

__all__ = ["RunResult", "run_inproc"]
