# DER -> recorder: a DER's local quantities after one step, for re-plotting a
# run from its recording. Local diagnostics, never sent on a channel link.
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k
uint16 der_id                   # 1-based DER id
float64 phase                   # phi_i after the step (rad)
float64 pinner                  # pinner phi_t,i used in the step (rad)
float64 bloch_x                 # <sigma_x> of the own qubit after evolution (dimensionless)
float64 bloch_y                 # <sigma_y> of the own qubit after evolution (dimensionless)
float64 bloch_z                 # <sigma_z> of the own qubit after evolution (dimensionless)
uint32 rejected_packets         # channel packets rejected by validation so far (count)
