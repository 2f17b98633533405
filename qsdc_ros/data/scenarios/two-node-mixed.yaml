# Paper Fig. 'violation': two nodes, q1 = (|0>+|1>)/sqrt2, q2 = (|0>+i|1>)/sqrt2,
# target pi/6. Qubit 2 becomes slightly mixed after evolution at random steps.
name: two-node-mixed
title: QDC vs QSDC when qubit 2 becomes mixed at random steps
paper: Fig. violation
kind: phase
controllers: [qsdc, qsdc-keyed, qdc]
settings:
  dt: 10 ms
  t_end: 10 s
  shots: 0
  seed: 1
  integrator: first-order
target_phase: 30 deg
nodes:
  1: {phase0: 0 rad, theta0: 90 deg}
  2: {phase0: 90 deg, theta0: 90 deg}
edges: [[1, 2]]
events:
  # the mixing level: at each step, with probability 0.1, qubit 2's Bloch vector
  # is shrunk to 0.95 of its length after the master-equation step
  - {type: mixing, at: 0 s, ders: [2], purity: 0.95, probability: 0.1}
