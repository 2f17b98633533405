# Paper Figs. M1 and M222: X, Y, Z circuits with 2000 shots on a qubit that
# encodes phi = pi/6, once on the equator and once with a fresh random theta per
# shot; the paper's attacker (arccos of <X>) against a two-axis attacker (atan2).
name: eve-single-qubit
title: 2000-shot X/Y/Z circuits, equator vs random theta, naive vs two-axis attacker
paper: Figs. M1, M222
kind: eve
controllers: [qsdc, qdc]
settings:
  phase: 30 deg
  shots: 2000
  trials: 200          # repetitions of the whole experiment for error statistics
  seed: 1
