# Paper Fig. 3: three quantum nodes on a complete graph, target phi* = pi/3.
name: three-node
title: three quantum nodes, complete graph, synchronise to pi/3
paper: Fig. 3
kind: phase
controllers: [qsdc, qsdc-keyed, qdc]
settings:
  dt: 10 ms            # control step; first-order needs K*dt <= 1 (K = 3 here)
  t_end: 10 s
  shots: 0             # 0 = exact expectations
  seed: 1
  integrator: first-order
target_phase: 1.0471975511965976 rad   # pi/3
nodes:                  # theta0: the paper's polar angles of the first preparation (QSDC)
  1: {phase0: 0 rad, theta0: 1.96 rad}
  2: {phase0: 22.5 deg, theta0: 1.49 rad}
  3: {phase0: 90 deg, theta0: 2.07 rad}
edges: [[1, 2], [2, 3], [1, 3]]
events: []
