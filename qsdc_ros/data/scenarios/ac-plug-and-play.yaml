# Paper Fig. 8: DER 8 leaves at 20 s and DER 11 at 30 s; DER 11 rejoins at 40 s
# and DER 8 at 50 s. QSDC against DAPI.
name: ac-plug-and-play
title: AC networked microgrid, DER 8 and DER 11 leave (20 s, 30 s) and rejoin (40 s, 50 s)
paper: Fig. 8
kind: ac
parameters: ac-networked-microgrid
controllers: [qsdc, qsdc-keyed, dapi, qdc, none]
settings:
  dt: 10 ms
  t_end: 60 s
  shots: 0
  seed: 1
  integrator: first-order
events:
  - {type: disconnect, at: 20 s, der: 8}
  - {type: disconnect, at: 30 s, der: 11}
  - {type: reconnect, at: 40 s, der: 11}
  - {type: reconnect, at: 50 s, der: 8}
