# A 9-DER DC microgrid: each DER is a droop-controlled voltage source
# V_i = V* - m_i If_i + u_i (first-order current filter) behind its line
# resistance R_i to one of three buses; the buses form a ring of cables and
# carry constant-resistance loads. Ignoring line inductance (as the paper does),
# the network is algebraic and Kron-reduced onto the DERs.
#
# Sources:
#   [QSDC] the paper (Sec. IV-B): 9 DERs, V_ref = V* - m_i I_i + phi_i/c, a 3 Ohm step
#          load, m_i >> R_i assumed, parameters in its ref. [9850415] which we do not have.
#   [D]    ../shared/DESIGN.md section 3 (m_i/R_i between about 7 and 800).
#   [ours] our choice, explained beside the value.
name: dc-microgrid
nominal:
  voltage: 380 V                  # V* [ours: a common DC microgrid level]
filter_cutoff: 31.41 rad/s        # current-measurement low-pass, as the AC inverters [ours]
pinner_gain: 0.05 rad/V           # c: the largest m_i I_i reached is ~20 V (after the 3 Ohm step, DER 2 out), c*20 = 1 rad < pi/2 [ours, paper's bound]
dapi_gain: 0.5 s                  # unused: the DC scenario runs QSDC, QDC and droop only
# droop m_i (V/A) and line resistance R_i (Ohm) of each DER: m_i/R_i from 40 to 1600
# ([D] tried 7 to 800; below ~20 the sharing error R_i/m_i alone exceeds 5 %) [ours]
ders:
  1: {bus: 1, droop: 0.60 V/A, resistance: 0.015 Ohm}    # m/R = 40
  2: {bus: 1, droop: 0.80 V/A, resistance: 0.0005 Ohm}   # m/R = 1600
  3: {bus: 1, droop: 0.50 V/A, resistance: 0.010 Ohm}    # m/R = 50
  4: {bus: 2, droop: 0.70 V/A, resistance: 0.010 Ohm}    # m/R = 70
  5: {bus: 2, droop: 0.60 V/A, resistance: 0.002 Ohm}    # m/R = 300
  6: {bus: 2, droop: 0.90 V/A, resistance: 0.015 Ohm}    # m/R = 60
  7: {bus: 3, droop: 0.40 V/A, resistance: 0.005 Ohm}    # m/R = 80
  8: {bus: 3, droop: 1.00 V/A, resistance: 0.020 Ohm}    # m/R = 50
  9: {bus: 3, droop: 0.70 V/A, resistance: 0.001 Ohm}    # m/R = 700
lines:                            # cables between the buses [ours]
  - {from: 1, to: 2, resistance: 0.005 Ohm}
  - {from: 2, to: 3, resistance: 0.008 Ohm}
  - {from: 3, to: 1, resistance: 0.006 Ohm}
loads:                            # constant-resistance loads at the buses [ours]
  - {bus: 1, resistance: 8 Ohm}
  - {bus: 2, resistance: 10 Ohm}
  - {bus: 3, resistance: 12 Ohm}
# communication graph [ours]: a ring 1-2-...-9-1 with chords 1-5 and 4-8; stays
# connected when DER 2 leaves
communication:
  - [1, 2]
  - [2, 3]
  - [3, 4]
  - [4, 5]
  - [5, 6]
  - [6, 7]
  - [7, 8]
  - [8, 9]
  - [9, 1]
  - [1, 5]
  - [4, 8]
