# Plant -> recorder: one row of the run's trajectories (the columns of
# trajectories.csv), so a run can be re-plotted from its recording.
builtin_interfaces/Time stamp   # simulated time of the row (s)
uint64 step                     # row index k (t = k * dt)
string[] names                  # column names: t, phi_<id> (rad), f_<id> (Hz) or v_<id> (V), nP_<id> (Hz) or mI_<id> (V), connected_<id> (0/1), u_<id> (Hz or V), ...
float64[] values                # the row, in the order of names; NaN where undefined
