# Plant -> DER: what one DER measures locally at one lockstep step.
builtin_interfaces/Time stamp   # simulated time of the step (s)
uint64 step                     # lockstep step index k (t = k * dt)
uint16 der_id                   # 1-based DER id
bool connected                  # false while the DER is disconnected from the network
uint16[] neighbors              # ids of connected neighbours whose packets the DER must use at this step
float64 sharing_signal          # sharing term the pinner is made of: n_i*P_i (AC, Hz), m_i*I_i (DC, V), or the target phase (phase scenarios, rad)
float64 droop_gain              # droop gain in force: n_i (AC, Hz/kW), m_i (DC, V/A), 0 in the phase scenarios
float64 output                  # DER output: active power P_i (AC, W) or current I_i (DC, A); 0 in the phase scenarios
float64 local_value             # local frequency f_i (AC, Hz) or output voltage V_i (DC, V); 0 in the phase scenarios
float64 mixing_purity           # Bloch-vector length r in (0, 1] the own qubit is depolarised to after this step's evolution; 1 = no fault
