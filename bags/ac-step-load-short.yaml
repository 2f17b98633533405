# ac-step-load with its events moved early (1 s, 1.7 s, 2 s) and t_end 6 s: the
# scenario of the sample recording bags/ac-step-load-short-qsdc/. Made by
#   qsdc run bags/ac-step-load-short.yaml --engine ros --out <dir>
name: ac-step-load-short
title: ac-step-load compressed into 6 s (40 kW step at 1 s, droop changes at 1.7 s and 2 s), for the sample recording
paper: Fig. s1
kind: ac
parameters: ac-networked-microgrid
controllers: [qsdc, qsdc-keyed, qdc, dapi, none]
settings:
  dt: 10 ms
  t_end: 6 s
  shots: 0
  seed: 1
  integrator: first-order
events:
  - {type: load_step, at: 1 s, bus: 5, power: 40 kW, reactive: 0 kvar}
  - {type: droop_change, at: 1.7 s, der: 1, droop: 18.8e-3 Hz/kW}
  - {type: droop_change, at: 2 s, der: 7, droop: 8.4e-3 Hz/kW}
