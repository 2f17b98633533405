# Paper Fig. s1: 40 kW step load on microgrid 2 at 10 s; droop gains of DER 1
# and DER 7 change at 17 s and 20 s (the paper's 5e-3 -> 4.7e-3 and
# 2e-3 -> 2.1e-3, in our units x4 Hz/kW; see the parameter file).
name: ac-step-load
title: AC networked microgrid, 40 kW step on MG2 at 10 s, droop changes at 17 s and 20 s
paper: Fig. s1
kind: ac
parameters: ac-networked-microgrid
controllers: [qsdc, qsdc-keyed, qdc, dapi, none]
settings:
  dt: 10 ms
  t_end: 30 s
  shots: 0
  seed: 1
  integrator: first-order
events:
  - {type: load_step, at: 10 s, bus: 5, power: 40 kW, reactive: 0 kvar}
  - {type: droop_change, at: 17 s, der: 1, droop: 18.8e-3 Hz/kW}
  - {type: droop_change, at: 20 s, der: 7, droop: 8.4e-3 Hz/kW}
