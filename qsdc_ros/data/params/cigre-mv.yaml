# cigre-mv: CIGRE TF C6.04.02 medium-voltage benchmark, 20 kV, with all its DERs, islanded (qsdc import pandapower cigre-mv).
# 15 DERs (2.679 MVA), 14 buses, 15 lines at 20 kV, 50 Hz.
# Written by qsdc_ros/scenario/pandapower_import.py; its docstring and docs/benchmark-grids.md give
# the rules. Sources: [pp] the pandapower network (table and index named beside each value);
# [rule] the importer's rule, named beside the value; [P07] Pogaku et al., IEEE TPEL 2007.
# Islanding:
#   removed: 2 trafo (trafo indices 0-1)
#   removed: 1 ext_grid (ext_grid indices 0)
#   removed: 1 buses of another voltage level (the HV side): 0
#   removed: every switch closed (3 of 8 were open; 0 bus-bus switches merge their buses)
#   parts: with the switches as shipped the network falls into 2 parts (11 buses with 15 DERs; 3 buses with 0 DERs); with every switch closed, 1
#   loads scaled by 0.0299382: 44.7422 MW + 11.04 Mvar -> 50% of the DERs' capacity
name: cigre-mv
nominal:
  frequency: 50.0 Hz   # [pp] net.f_hz
  voltage_ll: 20000.0 V   # [pp] vn_kv of the DERs' buses; the inverters hold |E| = V_LL/sqrt3
filter_cutoff: 31.41 rad/s   # [P07] power-measurement low-pass
coupling:   # [rule] the per-unit coupling on a 1 MVA base; every DER below names its own
  resistance: 6.0 Ohm
  inductance: 0.1909859317102744 H
pinner_gain: 3.0 rad/Hz   # [rule] k n_i S_i = 1.5 rad < pi/2 at rating
dapi_gain: 0.5 s   # [ours] as the paper's network (params/ac-networked-microgrid.yaml)
# DERs: droop = 0.5 Hz / rating [rule]; coupling 0.015 + j0.15 pu on the rating [rule]; bus, rating [pp]
ders:
  1: {microgrid: 1, bus: 3, droop: 0.025 Hz/kW, coupling: {resistance: 300.0 Ohm, inductance: 9.54929658551372 H}}   # [pp] sgen 0 'PV 3' PV, sn 0.02 MVA, bus 3
  2: {microgrid: 1, bus: 4, droop: 0.025 Hz/kW, coupling: {resistance: 300.0 Ohm, inductance: 9.54929658551372 H}}   # [pp] sgen 1 'PV 4' PV, sn 0.02 MVA, bus 4
  3: {microgrid: 1, bus: 5, droop: 0.016666666666666666 Hz/kW, coupling: {resistance: 200.0 Ohm, inductance: 6.366197723675813 H}}   # [pp] sgen 2 'PV 5' PV, sn 0.03 MVA, bus 5
  4: {microgrid: 1, bus: 6, droop: 0.016666666666666666 Hz/kW, coupling: {resistance: 200.0 Ohm, inductance: 6.366197723675813 H}}   # [pp] sgen 3 'PV 6' PV, sn 0.03 MVA, bus 6
  5: {microgrid: 1, bus: 8, droop: 0.016666666666666666 Hz/kW, coupling: {resistance: 200.0 Ohm, inductance: 6.366197723675813 H}}   # [pp] sgen 4 'PV 8' PV, sn 0.03 MVA, bus 8
  6: {microgrid: 1, bus: 9, droop: 0.016666666666666666 Hz/kW, coupling: {resistance: 200.0 Ohm, inductance: 6.366197723675813 H}}   # [pp] sgen 5 'PV 9' PV, sn 0.03 MVA, bus 9
  7: {microgrid: 1, bus: 10, droop: 0.0125 Hz/kW, coupling: {resistance: 150.0 Ohm, inductance: 4.77464829275686 H}}   # [pp] sgen 6 'PV 10' PV, sn 0.04 MVA, bus 10
  8: {microgrid: 1, bus: 11, droop: 0.05 Hz/kW, coupling: {resistance: 600.0 Ohm, inductance: 19.09859317102744 H}}   # [pp] sgen 7 'PV 11' PV, sn 0.01 MVA, bus 11
  9: {microgrid: 1, bus: 7, droop: 0.0003333333333333333 Hz/kW, coupling: {resistance: 4.0 Ohm, inductance: 0.12732395447351627 H}}   # [pp] sgen 8 'WKA 7' WP, sn 1.5 MVA, bus 7
  10: {microgrid: 1, bus: 5, droop: 0.015151515151515152 Hz/kW, coupling: {resistance: 181.8181818181818 Ohm, inductance: 5.787452476068921 H}}   # [pp] sgen 9 'Residential fuel cell 1' Residential fuel cell, sn 0.033 MVA, bus 5
  11: {microgrid: 1, bus: 9, droop: 0.0016129032258064516 Hz/kW, coupling: {resistance: 19.35483870967742 Ohm, inductance: 0.6160836506783046 H}}   # [pp] sgen 10 'CHP diesel 1' CHP diesel, sn 0.31 MVA, bus 9
  12: {microgrid: 1, bus: 9, droop: 0.0023584905660377358 Hz/kW, coupling: {resistance: 28.30188679245283 Ohm, inductance: 0.9008770363692189 H}}   # [pp] sgen 11 'Fuel cell 1' Fuel cell, sn 0.212 MVA, bus 9
  13: {microgrid: 1, bus: 10, droop: 0.03571428571428571 Hz/kW, coupling: {resistance: 428.57142857142856 Ohm, inductance: 13.6418522650196 H}}   # [pp] sgen 12 'Residential fuel cell 2' Residential fuel cell, sn 0.014 MVA, bus 10
  14: {microgrid: 1, bus: 5, droop: 0.0025 Hz/kW, coupling: {resistance: 30.0 Ohm, inductance: 0.954929658551372 H}}   # [pp] storage 0 'Battery 1' Battery, sn 0.2 MVA, bus 5
  15: {microgrid: 1, bus: 10, droop: 0.0025 Hz/kW, coupling: {resistance: 30.0 Ohm, inductance: 0.954929658551372 H}}   # [pp] storage 1 'Battery 2' Battery, sn 0.2 MVA, bus 10
# Lines: R, X = per-km value x length / parallel [pp]; L = X / (2 pi f); shunt C dropped [rule]
lines:
  - {from: 1, to: 2, resistance: 1.41282 Ohm, inductance: 0.0064270585739141526 H}   # [pp] line 0: 2.82 km x (0.501 + j0.716) Ohm/km / 1, buses 1-2
  - {from: 2, to: 3, resistance: 2.21442 Ohm, inductance: 0.01007361663003566 H}   # [pp] line 1: 4.42 km x (0.501 + j0.716) Ohm/km / 1, buses 2-3
  - {from: 3, to: 4, resistance: 0.30561 Ohm, inductance: 0.001390250258896324 H}   # [pp] line 2: 0.61 km x (0.501 + j0.716) Ohm/km / 1, buses 3-4
  - {from: 4, to: 5, resistance: 0.28056000000000003 Ohm, inductance: 0.0012762953196425273 H}   # [pp] line 3: 0.56 km x (0.501 + j0.716) Ohm/km / 1, buses 4-5
  - {from: 5, to: 6, resistance: 0.77154 Ohm, inductance: 0.0035098121290169496 H}   # [pp] line 4: 1.54 km x (0.501 + j0.716) Ohm/km / 1, buses 5-6
  - {from: 7, to: 8, resistance: 0.8366699999999999 Ohm, inductance: 0.0038060949710768213 H}   # [pp] line 5: 1.67 km x (0.501 + j0.716) Ohm/km / 1, buses 7-8
  - {from: 8, to: 9, resistance: 0.16032 Ohm, inductance: 0.0007293116112243012 H}   # [pp] line 6: 0.32 km x (0.501 + j0.716) Ohm/km / 1, buses 8-9
  - {from: 9, to: 10, resistance: 0.38577 Ohm, inductance: 0.0017549060645084748 H}   # [pp] line 7: 0.77 km x (0.501 + j0.716) Ohm/km / 1, buses 9-10
  - {from: 10, to: 11, resistance: 0.16533 Ohm, inductance: 0.0007521025990750605 H}   # [pp] line 8: 0.33 km x (0.501 + j0.716) Ohm/km / 1, buses 10-11
  - {from: 3, to: 8, resistance: 0.6513 Ohm, inductance: 0.0029628284205987236 H}   # [pp] line 9: 1.3 km x (0.501 + j0.716) Ohm/km / 1, buses 3-8
  - {from: 12, to: 13, resistance: 2.4939 Ohm, inductance: 0.005696919356985775 H}   # [pp] line 10: 4.89 km x (0.51 + j0.366) Ohm/km / 1, buses 12-13
  - {from: 13, to: 14, resistance: 1.5249000000000001 Ohm, inductance: 0.0034833924084636952 H}   # [pp] line 11: 2.99 km x (0.51 + j0.366) Ohm/km / 1, buses 13-14
  - {from: 6, to: 7, resistance: 0.12024 Ohm, inductance: 0.0005469837084182259 H}   # [pp] line 12: 0.24 km x (0.501 + j0.716) Ohm/km / 1, buses 6-7
  - {from: 11, to: 4, resistance: 0.24548999999999999 Ohm, inductance: 0.001116758404687211 H}   # [pp] line 13: 0.49 km x (0.501 + j0.716) Ohm/km / 1, buses 11-4
  - {from: 14, to: 8, resistance: 1.02 Ohm, inductance: 0.0023300283668653476 H}   # [pp] line 14: 2 km x (0.51 + j0.366) Ohm/km / 1, buses 14-8
# Loads: constant impedance at 20 kV [plant]; p_mw, q_mvar x scaling [pp] x 0.0299382 [rule]
loads:
  - {bus: 1, power: 593944.200267533 W, reactive: 138827.5649503021 var}   # [pp] loads at bus 1
  - {bus: 3, power: 15020.001273966494 W, reactive: 6253.563105520936 var}   # [pp] loads at bus 3
  - {bus: 4, power: 12922.829479584687 W, reactive: 3238.7663610753634 var}   # [pp] loads at bus 4
  - {bus: 5, power: 21780.04968469329 W, reactive: 5458.594990576442 var}   # [pp] loads at bus 5
  - {bus: 6, power: 16407.637429135608 W, reactive: 4112.1415595675935 var}   # [pp] loads at bus 6
  - {bus: 7, power: 2290.273265813109 W, reactive: 1419.3838898836577 var}   # [pp] loads at bus 7
  - {bus: 8, power: 17569.24007898592 W, reactive: 4403.266625731671 var}   # [pp] loads at bus 8
  - {bus: 9, power: 17177.04949359832 W, reactive: 10645.379174127436 var}   # [pp] loads at bus 9
  - {bus: 10, power: 16265.430919166825 W, reactive: 4827.956629295417 var}   # [pp] loads at bus 10
  - {bus: 11, power: 9873.622523727627 W, reactive: 2474.5630623946568 var}   # [pp] loads at bus 11
  - {bus: 12, power: 599063.6346264093 W, reactive: 140510.2416515713 var}   # [pp] loads at bus 12
  - {bus: 13, power: 1017.8992292502707 W, reactive: 630.8372843927366 var}   # [pp] loads at bus 13
  - {bus: 14, power: 16168.13172813555 W, reactive: 7715.4607534611005 var}   # [pp] loads at bus 14
# Communication [rule]: each DER with its 2 electrically nearest DERs, plus the minimum spanning tree of the electrical distance
communication:
  - [1, 2]   # 0.533064 Ohm, 0.61 km of line
  - [1, 8]   # 0.961262 Ohm, 1.1 km of line
  - [2, 3]   # 0.48937 Ohm, 0.56 km of line
  - [2, 8]   # 0.428199 Ohm, 0.49 km of line
  - [3, 4]   # 1.34577 Ohm, 1.54 km of line
  - [3, 10]   # 0 Ohm, 0 km of line
  - [3, 14]   # 0 Ohm, 0 km of line
  - [4, 9]   # 0.20973 Ohm, 0.24 km of line
  - [5, 6]   # 0.27964 Ohm, 0.32 km of line
  - [5, 9]   # 1.45937 Ohm, 1.67 km of line
  - [5, 11]   # 0.27964 Ohm, 0.32 km of line
  - [6, 7]   # 0.672884 Ohm, 0.77 km of line
  - [6, 11]   # 0 Ohm, 0 km of line
  - [6, 12]   # 0 Ohm, 0 km of line
  - [7, 8]   # 0.288379 Ohm, 0.33 km of line
  - [7, 13]   # 0 Ohm, 0 km of line
  - [7, 15]   # 0 Ohm, 0 km of line
  - [8, 13]   # 0.288379 Ohm, 0.33 km of line
  - [10, 14]   # 0 Ohm, 0 km of line
  - [11, 12]   # 0 Ohm, 0 km of line
  - [13, 15]   # 0 Ohm, 0 km of line
