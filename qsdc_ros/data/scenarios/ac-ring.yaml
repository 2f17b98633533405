# A scale family (ours; the paper stops at 15 DERs): M microgrids of three DERs
# in a ring, microgrid m a copy of microgrid ((m-1) mod 5) + 1 of the paper's
# network (droop gains, lines, loads, its communication triangle, the tie line
# and communication link to the next microgrid); see qsdc_ros/scenario/ac_ring.py.
# M = 5 is the paper's 15-DER network itself. Change M with --set microgrids=M.
# A 10 % step of microgrid 2's load (6 kW + 2 kvar at rated voltage) at 5 s.
name: ac-ring
title: M microgrids of 3 DERs in a ring (M = 5 the paper's network), 10 % load step on MG2 at 5 s
paper: (ours) scale family
kind: ac-ring
parameters: ac-networked-microgrid
controllers: [qsdc, qsdc-keyed, qdc, dapi, none]
settings:
  dt: 10 ms
  t_end: 15 s
  shots: 0
  seed: 1
  integrator: first-order
  microgrids: 5
events:
  - {type: load_step, at: 5 s, microgrid: 2, fraction: 10 %}
