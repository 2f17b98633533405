# A density matrix rho of a quantum system, dimensionless, row-major.
# rho[r][c] = real[r*dim + c] + 1j * imag[r*dim + c].
# The receiver validates it (shape, finite, Hermitian, trace 1, positive
# semidefinite) before use; nothing here is trusted.
uint32 dim          # Hilbert-space dimension (2 for one qubit)
float64[] real      # real parts, dim*dim entries, row-major
float64[] imag      # imaginary parts, dim*dim entries, row-major
