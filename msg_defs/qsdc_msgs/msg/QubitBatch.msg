# BB84 on the directed link source_der > destination_der: qubits start .. start + count - 1 of the
# exchange, on the link's quantum channel, as the density matrices the sender prepared. No basis and no
# bit travels here; the receiver validates every matrix (finite, Hermitian, trace 1, positive
# semidefinite) before it measures.
uint16 source_der               # 1-based id of the sending DER (the link's BB84 sender)
uint16 destination_der          # 1-based id of the receiving DER
uint32 start                    # index of the batch's first qubit in the exchange (0-based)
uint32 count                    # qubits in the batch
uint32 dim                      # Hilbert-space dimension of each qubit (2)
float64[] real                  # real parts, count*dim*dim entries: qubit after qubit, each row-major
float64[] imag                  # imaginary parts, in the same layout
