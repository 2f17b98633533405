"""Quantum core: qubit states, validation, local registers, measurement. No ROS."""

from .measurement import measure_expectation, readout_qdc, readout_qsdc
from .register import LocalRegister, StepTooLargeError
from .states import IDENTITY, PAULI_X, PAULI_Y, PAULI_Z, bloch_vector, depolarize, qubit_state, rz
from .validation import DensityMatrixError, density_matrix_from_parts, validate_density_matrix

__all__ = [
                     "IDENTITY",
                     "PAULI_X",
                     "PAULI_Y",
                     "PAULI_Z",
                     "DensityMatrixError",
                     "LocalRegister",
                     "StepTooLargeError",
                     "bloch_vector",
                     "density_matrix_from_parts",
                     "depolarize",
                     "measure_expectation",
                     "qubit_state",
                     "readout_qdc",
                     "readout_qsdc",
                     "rz",
                     "validate_density_matrix",
]
