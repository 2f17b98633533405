# DER -> plant: the secondary-control output of one DER for one lockstep step,
# with what the DER reports about that step (its telemetry, for re-plotting a run
# from its recording). This is the local DER-to-inverter link, not network traffic;
# nothing here is ever sent on a channel link.
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k this command answers
uint16 der_id                   # 1-based DER id
float64 secondary               # u_i added to the droop law: Hz (AC), V (DC), rad (phase scenarios); NaN: no step (disconnected)
float64 phase                   # controller phase phi_i after the step (rad); DAPI: its integral state in the units of secondary
float64 pinner                  # pinner phi_t,i used in the step (rad); NaN when the controller keeps no quantum telemetry (DAPI, droop only)
float64 bloch_x                 # <sigma_x> of the own qubit after evolution (dimensionless); NaN as for pinner
float64 bloch_y                 # <sigma_y> of the own qubit after evolution (dimensionless); NaN as for pinner
float64 bloch_z                 # <sigma_z> of the own qubit after evolution (dimensionless); NaN as for pinner
uint32 rejected_packets         # channel packets this DER rejected by validation so far (count)
