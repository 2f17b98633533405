# Paper Fig. 9: 9-DER DC microgrid; the qubits of DERs 2, 3 and 5 become mixed
# after 20 s; a 3 Ohm load steps in at 20 s; DER 2 leaves at 28 s and rejoins at 35 s.
name: dc-microgrid
title: DC microgrid, 3 Ohm step at 20 s, DERs 2, 3, 5 mixed after 20 s, DER 2 off 28-35 s
paper: Fig. 9
kind: dc
parameters: dc-microgrid
controllers: [qsdc, qsdc-keyed, qdc, none]
settings:
  dt: 10 ms
  t_end: 45 s
  shots: 0
  seed: 1
  integrator: first-order
events:
  - {type: load_step, at: 20 s, bus: 2, resistance: 3 Ohm}
  - {type: mixing, at: 20 s, ders: [2, 3, 5], purity: 0.9, probability: 1.0}
  - {type: disconnect, at: 28 s, der: 2}
  - {type: reconnect, at: 35 s, der: 2}
