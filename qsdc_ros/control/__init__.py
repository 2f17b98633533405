"""Secondary controllers of one DER (QSDC, QDC, and later the baselines). No ROS."""

from .signals import Command, Measurement, TwinPair
from .quantum_controller import QuantumController, der_rng

__all__ = ["Command", "Measurement", "TwinPair", "QuantumController", "der_rng"]
