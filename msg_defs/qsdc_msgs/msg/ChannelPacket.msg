# One quantum-channel transmission: the twin pair of qubits that DER
# source_der prepared at lockstep step `step` and sends to destination_der.
# Only density matrices travel; no phase phi or polar angle theta is sent.
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k (t = k * dt)
uint16 source_der               # 1-based id of the sending DER
uint16 destination_der          # 1-based id of the receiving DER
DensityMatrix first_twin        # twin measured in sigma_x at the receiver's register
DensityMatrix second_twin       # identical twin, measured in sigma_y
uint8[] auth_tag                # optional message authentication tag; empty when links are not authenticated
