# DER -> plant: the secondary-control output of one DER for one lockstep step.
# This is the local DER-to-inverter link, not network traffic.
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k this command answers
uint16 der_id                   # 1-based DER id
float64 secondary               # u_i added to the droop law: Hz (AC), V (DC), rad (phase scenarios)
float64 phase                   # controller phase phi_i after the step (rad); DAPI: its integral state in the units of secondary
