# A scale family (ours): N quantum nodes on a ring, every node pinned to the
# target, the initial states of three-node (paper Fig. 3) repeated around the
# ring; N = 3 is three-node itself. Change N with --set nodes=N.
# Paper Appendix B bounds the convergence rate from below by
# mu = lambda_min(sinc(eps) I + sinc(2 eps) L), eps = max_i |phi_i(0) - phi*|.
name: phase-ring
title: N quantum nodes on a ring pinned to pi/3 (N = 3 is three-node)
paper: (ours) scale family, Appendix B bound
kind: phase-ring
template: three-node
controllers: [qsdc, qsdc-keyed, qdc]
settings:
  dt: 10 ms            # first-order needs K*dt <= 1 (K = 3 on a ring)
  t_end: 10 s
  shots: 0
  seed: 1
  integrator: first-order
  nodes: 3
events: []
