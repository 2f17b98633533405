"""Quantum core: qubit states, validation, local registers, measurement. No ROS."""

from .states import (IDENTITY, PAULI_X, PAULI_Y, PAULI_Z, bloch_vector, depolarize,
                     qubit_state, rz)
from .validation import DensityMatrixError, density_matrix_from_parts, validate_density_matrix
from .register import LocalRegister, StepTooLargeError
from .measurement import measure_expectation, readout_qdc, readout_qsdc

__all__ = [
    "IDENTITY", "PAULI_X", "PAULI_Y", "PAULI_Z", "bloch_vector", "depolarize",
    "qubit_state", "rz", "DensityMatrixError", "density_matrix_from_parts",
    "validate_density_matrix", "LocalRegister", "StepTooLargeError",
    "measure_expectation", "readout_qdc", "readout_qsdc",
]
