# CIGRE TF C6.04.02 medium-voltage benchmark, 20 kV, with all its DERs, islanded: 15 droop DERs (qsdc import pandapower cigre-mv).
# A 10% load step at the bus of the largest load at 5 s;
# at 15 s the largest DER of at most 10% of the capacity leaves (DER 12, sgen 11, 0.212 of 2.679 MVA).
name: cigre-mv
title: cigre-mv islanded (15 DERs), 10% load step at 5 s, DER 12 lost at 15 s
paper: (ours) benchmark grid
kind: ac
parameters: cigre-mv
controllers: [qsdc, qsdc-keyed, qdc, dapi, none]
settings:
  dt: 10 ms
  t_end: 25 s
  shots: 0
  seed: 1
  integrator: first-order
events:
  - {type: load_step, at: 5 s, bus: 12, power: 133950.0 W, reactive: 33051.77200379004 var}   # pandapower bus 12
  - {type: disconnect, at: 15 s, der: 12}
# fiber length of each communication link: the length of the line path between the DERs' buses
fiber_km:
  "1-2": 0.61 km
  "1-8": 1.1 km
  "2-3": 0.56 km
  "2-8": 0.49 km
  "3-4": 1.54 km
  "3-10": 0.0 km
  "3-14": 0.0 km
  "4-9": 0.24 km
  "5-6": 0.32 km
  "5-9": 1.67 km
  "5-11": 0.32 km
  "6-7": 0.77 km
  "6-11": 0.0 km
  "6-12": 0.0 km
  "7-8": 0.33 km
  "7-13": 0.0 km
  "7-15": 0.0 km
  "8-13": 0.33 km
  "10-14": 0.0 km
  "11-12": 0.0 km
  "13-15": 0.0 km
