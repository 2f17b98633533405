# Five AC microgrids of three DERs each (15 DERs), 380 V, 60 Hz: a phasor model
# of droop-controlled inverters (fixed voltage magnitude, first-order power
# filter) behind coupling inductors, lines, tie lines and constant-impedance
# loads, solved by Kron reduction. Per-phase quantities, three-phase powers.
#
# Sources:
#   [P07] N. Pogaku, M. Prodanovic, T. C. Green, "Modeling, analysis and testing of
#         autonomous operation of an inverter-based microgrid", IEEE TPEL 22(2), 2007.
#   [B13] A. Bidram, A. Davoudi, F. L. Lewis, J. M. Guerrero, "Distributed cooperative
#         secondary control of microgrids using feedback linearization", IEEE TPWRS 2013
#         (reuses the [P07] microgrid).
#   [QSDC] the paper (Sec. IV-A): 380 V, 60 Hz, 5 x 3 DERs, droop gains n_1 = 5e-3,
#         n_7 = 2e-3 (no unit given).
#   [D] ../shared/DESIGN.md section 3 (prototype choices: 1.8 mH coupling, 60 kW +
#         20 kvar per microgrid, ring of 0.5 + j0.8 Ohm tie lines).
#   [ours] our choice, explained beside the value.
name: ac-networked-microgrid
nominal:
  frequency: 60 Hz                 # [QSDC]
  voltage_ll: 380 V                # line-to-line RMS [QSDC]; inverters hold |E| = 380/sqrt(3) V per phase [ours: fixed voltage magnitude, no Q-V droop]
filter_cutoff: 31.41 rad/s         # power-measurement low-pass omega_c [P07]
coupling:
  inductance: 1.8 mH               # [D]
  resistance: 0.03 Ohm             # r_Lc [P07]
pinner_gain: 3 rad/Hz              # k: the largest n_i P_i reached is ~0.35 Hz (after the 40 kW step), k*0.35 = 1.05 rad < pi/2 [ours, paper's bound]
dapi_gain: 0.5 s                   # k_i of DAPI, k_i dOmega/dt = -(f_i - f*) - sum_j a_ij (Omega_i - Omega_j) [ours, Simpson-Porco 2015 form]
# Droop gains n_i: the paper's values times 4 in Hz/kW. The paper fixes only the
# ratios (n_1 = 5e-3, n_7 = 2e-3, no unit); x4 Hz/kW puts them near [P07]'s
# m_p = 9.4e-5 rad/s/W = 0.015 Hz/kW and makes the 40 kW step a visible dip
# (about 0.04 Hz) [ours]. Each DER sits at its own bus (bus id = DER id).
ders:
  1:  {microgrid: 1, bus: 1,  droop: 20e-3 Hz/kW}   # paper n_1 = 5e-3
  2:  {microgrid: 1, bus: 2,  droop: 16e-3 Hz/kW}
  3:  {microgrid: 1, bus: 3,  droop: 12e-3 Hz/kW}
  4:  {microgrid: 2, bus: 4,  droop: 18e-3 Hz/kW}
  5:  {microgrid: 2, bus: 5,  droop: 14e-3 Hz/kW}
  6:  {microgrid: 2, bus: 6,  droop: 10e-3 Hz/kW}
  7:  {microgrid: 3, bus: 7,  droop: 8e-3 Hz/kW}    # paper n_7 = 2e-3
  8:  {microgrid: 3, bus: 8,  droop: 12e-3 Hz/kW}
  9:  {microgrid: 3, bus: 9,  droop: 16e-3 Hz/kW}
  10: {microgrid: 4, bus: 10, droop: 20e-3 Hz/kW}
  11: {microgrid: 4, bus: 11, droop: 14e-3 Hz/kW}
  12: {microgrid: 4, bus: 12, droop: 10e-3 Hz/kW}
  13: {microgrid: 5, bus: 13, droop: 16e-3 Hz/kW}
  14: {microgrid: 5, bus: 14, droop: 12e-3 Hz/kW}
  15: {microgrid: 5, bus: 15, droop: 18e-3 Hz/kW}
# Lines inside each microgrid: the two [P07] line impedances (bus a, bus b).
# Tie lines: a ring through the middle bus of each microgrid [D].
lines:
  - {from: 1,  to: 2,  resistance: 0.23 Ohm, inductance: 0.265 mH}   # 0.23 + j0.10 Ohm at 60 Hz [P07]
  - {from: 2,  to: 3,  resistance: 0.35 Ohm, inductance: 1.539 mH}   # 0.35 + j0.58 Ohm [P07]
  - {from: 4,  to: 5,  resistance: 0.23 Ohm, inductance: 0.265 mH}
  - {from: 5,  to: 6,  resistance: 0.35 Ohm, inductance: 1.539 mH}
  - {from: 7,  to: 8,  resistance: 0.23 Ohm, inductance: 0.265 mH}
  - {from: 8,  to: 9,  resistance: 0.35 Ohm, inductance: 1.539 mH}
  - {from: 10, to: 11, resistance: 0.23 Ohm, inductance: 0.265 mH}
  - {from: 11, to: 12, resistance: 0.35 Ohm, inductance: 1.539 mH}
  - {from: 13, to: 14, resistance: 0.23 Ohm, inductance: 0.265 mH}
  - {from: 14, to: 15, resistance: 0.35 Ohm, inductance: 1.539 mH}
  - {from: 2,  to: 5,  resistance: 0.5 Ohm, inductance: 2.122 mH}    # tie lines 0.5 + j0.8 Ohm [D]
  - {from: 5,  to: 8,  resistance: 0.5 Ohm, inductance: 2.122 mH}
  - {from: 8,  to: 11, resistance: 0.5 Ohm, inductance: 2.122 mH}
  - {from: 11, to: 14, resistance: 0.5 Ohm, inductance: 2.122 mH}
  - {from: 14, to: 2,  resistance: 0.5 Ohm, inductance: 2.122 mH}
# Constant-impedance loads, rated at nominal voltage: 60 kW + 20 kvar per
# microgrid [D], split over its first and last bus [ours]. They draw (|V|/380 V)^2
# of their rating; the buses sit about 5 % below the inverters' fixed 380 V, so
# the 300 kW draw about 270 kW (and the 40 kW step about 36 kW).
loads:
  - {bus: 1,  power: 25 kW, reactive: 8 kvar}
  - {bus: 3,  power: 35 kW, reactive: 12 kvar}
  - {bus: 4,  power: 25 kW, reactive: 8 kvar}
  - {bus: 6,  power: 35 kW, reactive: 12 kvar}
  - {bus: 7,  power: 25 kW, reactive: 8 kvar}
  - {bus: 9,  power: 35 kW, reactive: 12 kvar}
  - {bus: 10, power: 25 kW, reactive: 8 kvar}
  - {bus: 12, power: 35 kW, reactive: 12 kvar}
  - {bus: 13, power: 25 kW, reactive: 8 kvar}
  - {bus: 15, power: 35 kW, reactive: 12 kvar}
# Communication graph [ours]: a triangle inside each microgrid and a ring
# 3-4, 6-7, 9-10, 12-13, 15-1 between them. It stays connected when DER 8 and
# DER 11 (the middle DERs of microgrids 3 and 4) leave.
communication:
  - [1, 2]
  - [2, 3]
  - [1, 3]
  - [4, 5]
  - [5, 6]
  - [4, 6]
  - [7, 8]
  - [8, 9]
  - [7, 9]
  - [10, 11]
  - [11, 12]
  - [10, 12]
  - [13, 14]
  - [14, 15]
  - [13, 15]
  - [3, 4]
  - [6, 7]
  - [9, 10]
  - [12, 13]
  - [15, 1]
