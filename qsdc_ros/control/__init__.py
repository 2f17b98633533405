"""Secondary controllers of one DER (QSDC, QDC, and later the baselines). No ROS."""

from .quantum_controller import QuantumController, der_rng
from .signals import Command, Measurement, TwinPair

__all__ = ["Command", "Measurement", "QuantumController", "TwinPair", "der_rng"]
