# Classical-channel packet of the DAPI baseline: the sender's secondary
# variable, in the clear (an eavesdropper reads it directly).
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k
uint16 source_der               # 1-based id of the sending DER
uint16 destination_der          # 1-based id of the receiving DER
float64 value                   # DAPI secondary variable Omega_j: Hz (AC) or V (DC)
uint8[] auth_tag                # optional message authentication tag; empty when links are not authenticated
