# Paper Fig. 999: scenario 1 (ac-step-load) with the qubits of DERs 1, 5, 9 and
# 11 mixed after the master-equation step from 10 s on. QSDC against QDC.
name: ac-mixed
title: ac-step-load with the qubits of DERs 1, 5, 9, 11 mixed after 10 s
paper: Fig. 999
kind: ac
parameters: ac-networked-microgrid
controllers: [qsdc, qsdc-keyed, qdc]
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
  # every step from 10 s on, the Bloch vectors of these DERs' qubits shrink to 0.9
  - {type: mixing, at: 10 s, ders: [1, 5, 9, 11], purity: 0.9, probability: 1.0}
