# mv-oberrhein: MV Oberrhein, a real German 20 kV grid (pandapower.networks), islanded (qsdc import pandapower mv-oberrhein).
# 153 DERs (22.0739 MVA), 177 buses, 181 lines at 20 kV, 50 Hz.
# Written by qsdc_ros/scenario/pandapower_import.py; its docstring and docs/benchmark-grids.md give
# the rules. Sources: [pp] the pandapower network (table and index named beside each value);
# [rule] the importer's rule, named beside the value; [P07] Pogaku et al., IEEE TPEL 2007.
# Islanding:
#   removed: 2 trafo (trafo indices 114, 142)
#   removed: 2 ext_grid (ext_grid indices 0-1)
#   removed: 2 buses of another voltage level (the HV side): 58, 318
#   removed: every switch closed (6 of 322 were open; 0 bus-bus switches merge their buses)
#   parts: with the switches as shipped the network falls into 2 parts (108 buses with 93 DERs; 69 buses with 60 DERs); with every switch closed, 1
#   loads scaled by 0.297363: 37.116 MW + 7.53673 Mvar -> 50% of the DERs' capacity
name: mv-oberrhein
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
  1: {microgrid: 1, bus: 1, droop: 0.004093327875562832 Hz/kW, coupling: {resistance: 49.11993450675399 Ohm, inductance: 1.5635360762200115 H}}   # [pp] sgen 0 'Static Generator 0' PV, sn 0.12215 MVA, bus 0
  2: {microgrid: 1, bus: 2, droop: 0.0054577705007504435 Hz/kW, coupling: {resistance: 65.49324600900532 Ohm, inductance: 2.084714768293349 H}}   # [pp] sgen 1 'Static Generator 1' PV, sn 0.0916125 MVA, bus 1
  3: {microgrid: 1, bus: 3, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 2 'Static Generator 2' PV, sn 0.0763438 MVA, bus 2
  4: {microgrid: 1, bus: 4, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 3 'Static Generator 3' PV, sn 0.0763438 MVA, bus 3
  5: {microgrid: 1, bus: 5, droop: 0.0054577705007504435 Hz/kW, coupling: {resistance: 65.49324600900532 Ohm, inductance: 2.084714768293349 H}}   # [pp] sgen 4 'Static Generator 4' PV, sn 0.0916125 MVA, bus 4
  6: {microgrid: 1, bus: 6, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 5 'Static Generator 5' PV, sn 0.0763438 MVA, bus 5
  7: {microgrid: 1, bus: 9, droop: 0.0036385136671669626 Hz/kW, coupling: {resistance: 43.66216400600355 Ohm, inductance: 1.3898098455288992 H}}   # [pp] sgen 6 'Static Generator 6' PV, sn 0.137419 MVA, bus 8
  8: {microgrid: 1, bus: 10, droop: 0.00125 Hz/kW, coupling: {resistance: 15.0 Ohm, inductance: 0.477464829275686 H}}   # [pp] sgen 7 'Static Generator 7' PV, sn 0.4 MVA, bus 29
  9: {microgrid: 1, bus: 12, droop: 0.000625 Hz/kW, coupling: {resistance: 7.5 Ohm, inductance: 0.238732414637843 H}}   # [pp] sgen 8 'Static Generator 8' PV, sn 0.8 MVA, bus 31
  10: {microgrid: 1, bus: 13, droop: 0.0025 Hz/kW, coupling: {resistance: 30.0 Ohm, inductance: 0.954929658551372 H}}   # [pp] sgen 9 'Static Generator 9' PV, sn 0.2 MVA, bus 32
  11: {microgrid: 1, bus: 14, droop: 0.0005841121495327102 Hz/kW, coupling: {resistance: 7.009345794392523 Ohm, inductance: 0.22311440620359158 H}}   # [pp] sgen 10 'Static Generator 10' PV, sn 0.856 MVA, bus 33
  12: {microgrid: 1, bus: 15, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 11 'Static Generator 11' PV, sn 0.117827 MVA, bus 34
  13: {microgrid: 1, bus: 16, droop: 0.0032231175335793397 Hz/kW, coupling: {resistance: 38.67741040295208 Ohm, inductance: 1.2311402103247435 H}}   # [pp] sgen 12 'Static Generator 12' PV, sn 0.155129 MVA, bus 35
  14: {microgrid: 1, bus: 17, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 13 'Static Generator 13' PV, sn 0.117827 MVA, bus 36
  15: {microgrid: 1, bus: 18, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 14 'Static Generator 14' PV, sn 0.232694 MVA, bus 37
  16: {microgrid: 1, bus: 19, droop: 0.010174880763116057 Hz/kW, coupling: {resistance: 122.09856915739269 Ohm, inductance: 3.886518165169336 H}}   # [pp] sgen 15 'Static Generator 15' PV, sn 0.0491406 MVA, bus 38
  17: {microgrid: 1, bus: 21, droop: 0.003125 Hz/kW, coupling: {resistance: 37.5 Ohm, inductance: 1.193662073189215 H}}   # [pp] sgen 16 'Static Generator 16' PV, sn 0.16 MVA, bus 40
  18: {microgrid: 1, bus: 22, droop: 0.0035812417039770435 Hz/kW, coupling: {resistance: 42.97490044772452 Ohm, inductance: 1.3679335670274928 H}}   # [pp] sgen 17 'Static Generator 17' PV, sn 0.139616 MVA, bus 41
  19: {microgrid: 1, bus: 23, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 18 'Static Generator 18' PV, sn 0.191468 MVA, bus 42
  20: {microgrid: 1, bus: 24, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 19 'Static Generator 19' PV, sn 0.232694 MVA, bus 43
  21: {microgrid: 1, bus: 25, droop: 0.0016974081726010234 Hz/kW, coupling: {resistance: 20.368898071212282 Ohm, inductance: 0.6483621626736814 H}}   # [pp] sgen 20 'Static Generator 20' PV, sn 0.294567 MVA, bus 44
  22: {microgrid: 1, bus: 26, droop: 0.005371862555965566 Hz/kW, coupling: {resistance: 64.46235067158679 Ohm, inductance: 2.051900350541239 H}}   # [pp] sgen 21 'Static Generator 21' PV, sn 0.0930776 MVA, bus 45
  23: {microgrid: 1, bus: 27, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 22 'Static Generator 22' PV, sn 0.309295 MVA, bus 46
  24: {microgrid: 1, bus: 28, droop: 0.0035812417039770435 Hz/kW, coupling: {resistance: 42.97490044772452 Ohm, inductance: 1.3679335670274928 H}}   # [pp] sgen 23 'Static Generator 23' PV, sn 0.139616 MVA, bus 47
  25: {microgrid: 1, bus: 30, droop: 0.005371862555965566 Hz/kW, coupling: {resistance: 64.46235067158679 Ohm, inductance: 2.051900350541239 H}}   # [pp] sgen 24 'Static Generator 24' PV, sn 0.0930776 MVA, bus 49
  26: {microgrid: 1, bus: 31, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 25 'Static Generator 25' PV, sn 0.117827 MVA, bus 50
  27: {microgrid: 1, bus: 32, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 26 'Static Generator 26' PV, sn 0.191468 MVA, bus 51
  28: {microgrid: 1, bus: 34, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 27 'Static Generator 27' PV, sn 0.117827 MVA, bus 53
  29: {microgrid: 1, bus: 35, droop: 0.0036385136671669626 Hz/kW, coupling: {resistance: 43.66216400600355 Ohm, inductance: 1.3898098455288992 H}}   # [pp] sgen 28 'Static Generator 28' PV, sn 0.137419 MVA, bus 54
  30: {microgrid: 1, bus: 37, droop: 0.0016974081726010234 Hz/kW, coupling: {resistance: 20.368898071212282 Ohm, inductance: 0.6483621626736814 H}}   # [pp] sgen 29 'Static Generator 29' PV, sn 0.294567 MVA, bus 56
  31: {microgrid: 1, bus: 38, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 30 'Static Generator 30' PV, sn 0.191468 MVA, bus 57
  32: {microgrid: 1, bus: 40, droop: 0.0016974081726010234 Hz/kW, coupling: {resistance: 20.368898071212282 Ohm, inductance: 0.6483621626736814 H}}   # [pp] sgen 31 'Static Generator 31' PV, sn 0.294567 MVA, bus 65
  33: {microgrid: 1, bus: 41, droop: 0.0032231175335793397 Hz/kW, coupling: {resistance: 38.67741040295208 Ohm, inductance: 1.2311402103247435 H}}   # [pp] sgen 32 'Static Generator 32' PV, sn 0.155129 MVA, bus 71
  34: {microgrid: 1, bus: 42, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 33 'Static Generator 33' PV, sn 0.117827 MVA, bus 72
  35: {microgrid: 1, bus: 43, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 34 'Static Generator 34' PV, sn 0.232694 MVA, bus 73
  36: {microgrid: 1, bus: 45, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 35 'Static Generator 35' PV, sn 0.117827 MVA, bus 75
  37: {microgrid: 1, bus: 46, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 36 'Static Generator 36' PV, sn 0.117827 MVA, bus 76
  38: {microgrid: 1, bus: 47, droop: 0.0032231175335793397 Hz/kW, coupling: {resistance: 38.67741040295208 Ohm, inductance: 1.2311402103247435 H}}   # [pp] sgen 37 'Static Generator 37' PV, sn 0.155129 MVA, bus 77
  39: {microgrid: 1, bus: 49, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 38 'Static Generator 38' PV, sn 0.191468 MVA, bus 79
  40: {microgrid: 1, bus: 50, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 39 'Static Generator 39' PV, sn 0.232694 MVA, bus 80
  41: {microgrid: 1, bus: 51, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 40 'Static Generator 40' PV, sn 0.232694 MVA, bus 81
  42: {microgrid: 1, bus: 52, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 41 'Static Generator 41' PV, sn 0.117827 MVA, bus 82
  43: {microgrid: 1, bus: 53, droop: 0.0015873015873015873 Hz/kW, coupling: {resistance: 19.047619047619047 Ohm, inductance: 0.6063045451119823 H}}   # [pp] sgen 42 'Static Generator 42' PV, sn 0.315 MVA, bus 83
  44: {microgrid: 1, bus: 54, droop: 0.001 Hz/kW, coupling: {resistance: 12.0 Ohm, inductance: 0.3819718634205488 H}}   # [pp] sgen 43 'Static Generator 43' PV, sn 0.5 MVA, bus 84
  45: {microgrid: 1, bus: 55, droop: 0.0016666666666666668 Hz/kW, coupling: {resistance: 20.0 Ohm, inductance: 0.6366197723675814 H}}   # [pp] sgen 44 'Static Generator 44' PV, sn 0.3 MVA, bus 85
  46: {microgrid: 1, bus: 57, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 45 'Static Generator 45' PV, sn 0.108109 MVA, bus 94
  47: {microgrid: 1, bus: 58, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 46 'Static Generator 46' PV, sn 0.108109 MVA, bus 95
  48: {microgrid: 1, bus: 59, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 47 'Static Generator 47' PV, sn 0.0687969 MVA, bus 98
  49: {microgrid: 1, bus: 60, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 48 'Static Generator 48' PV, sn 0.108109 MVA, bus 100
  50: {microgrid: 1, bus: 61, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 49 'Static Generator 49' PV, sn 0.191468 MVA, bus 101
  51: {microgrid: 1, bus: 62, droop: 0.0042395336512983575 Hz/kW, coupling: {resistance: 50.87440381558029 Ohm, inductance: 1.6193825688205565 H}}   # [pp] sgen 50 'Static Generator 50' PV, sn 0.117938 MVA, bus 102
  52: {microgrid: 1, bus: 63, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 51 'Static Generator 51' PV, sn 0.117827 MVA, bus 103
  53: {microgrid: 1, bus: 65, droop: 0.0016974081726010234 Hz/kW, coupling: {resistance: 20.368898071212282 Ohm, inductance: 0.6483621626736814 H}}   # [pp] sgen 52 'Static Generator 52' PV, sn 0.294567 MVA, bus 106
  54: {microgrid: 1, bus: 66, droop: 0.010174880763116057 Hz/kW, coupling: {resistance: 122.09856915739269 Ohm, inductance: 3.886518165169336 H}}   # [pp] sgen 53 'Static Generator 53' PV, sn 0.0491406 MVA, bus 107
  55: {microgrid: 1, bus: 67, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 54 'Static Generator 54' PV, sn 0.191468 MVA, bus 108
  56: {microgrid: 1, bus: 68, droop: 0.010174880763116057 Hz/kW, coupling: {resistance: 122.09856915739269 Ohm, inductance: 3.886518165169336 H}}   # [pp] sgen 55 'Static Generator 55' PV, sn 0.0491406 MVA, bus 109
  57: {microgrid: 1, bus: 69, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 56 'Static Generator 56' PV, sn 0.309295 MVA, bus 110
  58: {microgrid: 1, bus: 70, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 57 'Static Generator 57' PV, sn 0.117827 MVA, bus 111
  59: {microgrid: 1, bus: 72, droop: 0.0035812417039770435 Hz/kW, coupling: {resistance: 42.97490044772452 Ohm, inductance: 1.3679335670274928 H}}   # [pp] sgen 58 'Static Generator 58' PV, sn 0.139616 MVA, bus 117
  60: {microgrid: 1, bus: 73, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 59 'Static Generator 59' PV, sn 0.232694 MVA, bus 118
  61: {microgrid: 1, bus: 74, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 60 'Static Generator 60' PV, sn 0.232694 MVA, bus 119
  62: {microgrid: 1, bus: 75, droop: 0.005371862555965566 Hz/kW, coupling: {resistance: 64.46235067158679 Ohm, inductance: 2.051900350541239 H}}   # [pp] sgen 61 'Static Generator 61' PV, sn 0.0930776 MVA, bus 120
  63: {microgrid: 1, bus: 77, droop: 0.005256138698839972 Hz/kW, coupling: {resistance: 63.07366438607966 Ohm, inductance: 2.007697093192763 H}}   # [pp] sgen 62 'Static Generator 62' PV, sn 0.0951269 MVA, bus 129
  64: {microgrid: 1, bus: 79, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 63 'Static Generator 63' PV, sn 0.0687969 MVA, bus 132
  65: {microgrid: 1, bus: 80, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 64 'Static Generator 64' PV, sn 0.0763438 MVA, bus 133
  66: {microgrid: 1, bus: 81, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 65 'Static Generator 65' PV, sn 0.0687969 MVA, bus 134
  67: {microgrid: 1, bus: 82, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 66 'Static Generator 66' PV, sn 0.191468 MVA, bus 136
  68: {microgrid: 1, bus: 83, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 67 'Static Generator 67' PV, sn 0.0687969 MVA, bus 137
  69: {microgrid: 1, bus: 84, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 68 'Static Generator 68' PV, sn 0.117827 MVA, bus 138
  70: {microgrid: 1, bus: 85, droop: 0.004093327875562832 Hz/kW, coupling: {resistance: 49.11993450675399 Ohm, inductance: 1.5635360762200115 H}}   # [pp] sgen 69 'Static Generator 69' PV, sn 0.12215 MVA, bus 140
  71: {microgrid: 1, bus: 86, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 70 'Static Generator 70' PV, sn 0.0763438 MVA, bus 141
  72: {microgrid: 1, bus: 88, droop: 0.0032231175335793397 Hz/kW, coupling: {resistance: 38.67741040295208 Ohm, inductance: 1.2311402103247435 H}}   # [pp] sgen 71 'Static Generator 71' PV, sn 0.155129 MVA, bus 143
  73: {microgrid: 1, bus: 89, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 72 'Static Generator 72' PV, sn 0.0763438 MVA, bus 144
  74: {microgrid: 1, bus: 90, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 73 'Static Generator 73' PV, sn 0.232694 MVA, bus 145
  75: {microgrid: 1, bus: 91, droop: 0.002148745022386226 Hz/kW, coupling: {resistance: 25.784940268634713 Ohm, inductance: 0.8207601402164956 H}}   # [pp] sgen 74 'Static Generator 74' PV, sn 0.232694 MVA, bus 146
  76: {microgrid: 1, bus: 92, droop: 0.0036385136671669626 Hz/kW, coupling: {resistance: 43.66216400600355 Ohm, inductance: 1.3898098455288992 H}}   # [pp] sgen 75 'Static Generator 75' PV, sn 0.137419 MVA, bus 147
  77: {microgrid: 1, bus: 93, droop: 0.005371862555965566 Hz/kW, coupling: {resistance: 64.46235067158679 Ohm, inductance: 2.051900350541239 H}}   # [pp] sgen 76 'Static Generator 76' PV, sn 0.0930776 MVA, bus 148
  78: {microgrid: 1, bus: 94, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 77 'Static Generator 77' PV, sn 0.0763438 MVA, bus 149
  79: {microgrid: 1, bus: 95, droop: 0.005371862555965566 Hz/kW, coupling: {resistance: 64.46235067158679 Ohm, inductance: 2.051900350541239 H}}   # [pp] sgen 78 'Static Generator 78' PV, sn 0.0930776 MVA, bus 150
  80: {microgrid: 1, bus: 96, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 79 'Static Generator 79' PV, sn 0.0679478 MVA, bus 153
  81: {microgrid: 1, bus: 97, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 80 'Static Generator 80' PV, sn 0.0407687 MVA, bus 155
  82: {microgrid: 1, bus: 98, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 81 'Static Generator 81' PV, sn 0.0679478 MVA, bus 157
  83: {microgrid: 1, bus: 99, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 82 'Static Generator 82' PV, sn 0.0679478 MVA, bus 159
  84: {microgrid: 1, bus: 100, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 83 'Static Generator 83' PV, sn 0.0687969 MVA, bus 161
  85: {microgrid: 1, bus: 101, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 84 'Static Generator 84' PV, sn 0.108109 MVA, bus 162
  86: {microgrid: 1, bus: 102, droop: 0.004599121361484975 Hz/kW, coupling: {resistance: 55.189456337819706 Ohm, inductance: 1.7567349565436676 H}}   # [pp] sgen 85 'Static Generator 85' PV, sn 0.108716 MVA, bus 167
  87: {microgrid: 1, bus: 103, droop: 0.004599121361484975 Hz/kW, coupling: {resistance: 55.189456337819706 Ohm, inductance: 1.7567349565436676 H}}   # [pp] sgen 86 'Static Generator 86' PV, sn 0.108716 MVA, bus 168
  88: {microgrid: 1, bus: 104, droop: 0.004599121361484975 Hz/kW, coupling: {resistance: 55.189456337819706 Ohm, inductance: 1.7567349565436676 H}}   # [pp] sgen 87 'Static Generator 87' PV, sn 0.108716 MVA, bus 169
  89: {microgrid: 1, bus: 105, droop: 0.004243520431502558 Hz/kW, coupling: {resistance: 50.9222451780307 Ohm, inductance: 1.6209054066842035 H}}   # [pp] sgen 88 'Static Generator 88' PV, sn 0.117827 MVA, bus 170
  90: {microgrid: 1, bus: 107, droop: 0.0023390445003216185 Hz/kW, coupling: {resistance: 28.068534003859423 Ohm, inductance: 0.8934491864114351 H}}   # [pp] sgen 89 'Static Generator 89' PV, sn 0.213762 MVA, bus 172
  91: {microgrid: 1, bus: 108, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 90 'Static Generator 90' PV, sn 0.0687969 MVA, bus 173
  92: {microgrid: 1, bus: 109, droop: 0.0042395336512983575 Hz/kW, coupling: {resistance: 50.87440381558029 Ohm, inductance: 1.6193825688205565 H}}   # [pp] sgen 91 'Static Generator 91' PV, sn 0.117938 MVA, bus 174
  93: {microgrid: 1, bus: 110, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 92 'Static Generator 92' PV, sn 0.0407687 MVA, bus 176
  94: {microgrid: 1, bus: 111, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 93 'Static Generator 93' PV, sn 0.0679478 MVA, bus 178
  95: {microgrid: 1, bus: 112, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 94 'Static Generator 94' PV, sn 0.0679478 MVA, bus 181
  96: {microgrid: 1, bus: 113, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 95 'Static Generator 95' PV, sn 0.0407687 MVA, bus 184
  97: {microgrid: 1, bus: 114, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 96 'Static Generator 96' PV, sn 0.0407687 MVA, bus 186
  98: {microgrid: 1, bus: 115, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 97 'Static Generator 97' PV, sn 0.0679478 MVA, bus 188
  99: {microgrid: 1, bus: 116, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 98 'Static Generator 98' PV, sn 0.309295 MVA, bus 189
  100: {microgrid: 1, bus: 117, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 99 'Static Generator 99' PV, sn 0.309295 MVA, bus 190
  101: {microgrid: 1, bus: 118, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 100 'Static Generator 100' PV, sn 0.309295 MVA, bus 192
  102: {microgrid: 1, bus: 119, droop: 0.012718600953895072 Hz/kW, coupling: {resistance: 152.62321144674087 Ohm, inductance: 4.85814770646167 H}}   # [pp] sgen 101 'Static Generator 101' PV, sn 0.0393125 MVA, bus 194
  103: {microgrid: 1, bus: 120, droop: 0.012718600953895072 Hz/kW, coupling: {resistance: 152.62321144674087 Ohm, inductance: 4.85814770646167 H}}   # [pp] sgen 102 'Static Generator 102' PV, sn 0.0393125 MVA, bus 195
  104: {microgrid: 1, bus: 121, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 103 'Static Generator 103' PV, sn 0.309295 MVA, bus 196
  105: {microgrid: 1, bus: 122, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 104 'Static Generator 104' PV, sn 0.0679478 MVA, bus 197
  106: {microgrid: 1, bus: 123, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 105 'Static Generator 105' PV, sn 0.0679478 MVA, bus 198
  107: {microgrid: 1, bus: 124, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 106 'Static Generator 106' PV, sn 0.0679478 MVA, bus 199
  108: {microgrid: 1, bus: 125, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 107 'Static Generator 107' PV, sn 0.0407687 MVA, bus 200
  109: {microgrid: 1, bus: 126, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 108 'Static Generator 108' PV, sn 0.108109 MVA, bus 201
  110: {microgrid: 1, bus: 127, droop: 0.0042395336512983575 Hz/kW, coupling: {resistance: 50.87440381558029 Ohm, inductance: 1.6193825688205565 H}}   # [pp] sgen 109 'Static Generator 109' PV, sn 0.117938 MVA, bus 205
  111: {microgrid: 1, bus: 128, droop: 0.0042395336512983575 Hz/kW, coupling: {resistance: 50.87440381558029 Ohm, inductance: 1.6193825688205565 H}}   # [pp] sgen 110 'Static Generator 110' PV, sn 0.117938 MVA, bus 207
  112: {microgrid: 1, bus: 129, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 111 'Static Generator 111' PV, sn 0.0687969 MVA, bus 210
  113: {microgrid: 1, bus: 130, droop: 0.00462494580141639 Hz/kW, coupling: {resistance: 55.499349616996675 Ohm, inductance: 1.7665991659860618 H}}   # [pp] sgen 112 'Static Generator 112' PV, sn 0.108109 MVA, bus 213
  114: {microgrid: 1, bus: 132, droop: 0.0072677719736543266 Hz/kW, coupling: {resistance: 87.21326368385192 Ohm, inductance: 2.7760844036923826 H}}   # [pp] sgen 113 'Static Generator 113' PV, sn 0.0687969 MVA, bus 216
  115: {microgrid: 1, bus: 133, droop: 0.004989270384445975 Hz/kW, coupling: {resistance: 59.87124461335169 Ohm, inductance: 1.905760905855787 H}}   # [pp] sgen 114 'Static Generator 114' PV, sn 0.100215 MVA, bus 219
  116: {microgrid: 1, bus: 134, droop: 0.00831545064074329 Hz/kW, coupling: {resistance: 99.78540768891949 Ohm, inductance: 3.176268176426311 H}}   # [pp] sgen 115 'Static Generator 115' PV, sn 0.060129 MVA, bus 221
  117: {microgrid: 1, bus: 135, droop: 0.0033261802562973156 Hz/kW, coupling: {resistance: 39.91416307556779 Ohm, inductance: 1.2705072705705243 H}}   # [pp] sgen 116 'Static Generator 116' PV, sn 0.150323 MVA, bus 223
  118: {microgrid: 1, bus: 136, droop: 0.0033261802562973156 Hz/kW, coupling: {resistance: 39.91416307556779 Ohm, inductance: 1.2705072705705243 H}}   # [pp] sgen 117 'Static Generator 117' PV, sn 0.150323 MVA, bus 224
  119: {microgrid: 1, bus: 137, droop: 0.004989270384445975 Hz/kW, coupling: {resistance: 59.87124461335169 Ohm, inductance: 1.905760905855787 H}}   # [pp] sgen 118 'Static Generator 118' PV, sn 0.100215 MVA, bus 227
  120: {microgrid: 1, bus: 138, droop: 0.00831545064074329 Hz/kW, coupling: {resistance: 99.78540768891949 Ohm, inductance: 3.176268176426311 H}}   # [pp] sgen 119 'Static Generator 119' PV, sn 0.060129 MVA, bus 229
  121: {microgrid: 1, bus: 139, droop: 0.00831545064074329 Hz/kW, coupling: {resistance: 99.78540768891949 Ohm, inductance: 3.176268176426311 H}}   # [pp] sgen 120 'Static Generator 120' PV, sn 0.060129 MVA, bus 231
  122: {microgrid: 1, bus: 141, droop: 0.003118293990278734 Hz/kW, coupling: {resistance: 37.419527883344806 Ohm, inductance: 1.1911005661598666 H}}   # [pp] sgen 121 'Static Generator 121' PV, sn 0.160344 MVA, bus 236
  123: {microgrid: 1, bus: 142, droop: 0.0033333333333333335 Hz/kW, coupling: {resistance: 40.0 Ohm, inductance: 1.2732395447351628 H}}   # [pp] sgen 122 'Static Generator 122' PV, sn 0.15 MVA, bus 237
  124: {microgrid: 1, bus: 144, droop: 0.005543633760495526 Hz/kW, coupling: {resistance: 66.52360512594632 Ohm, inductance: 2.1175121176175407 H}}   # [pp] sgen 123 'Static Generator 123' PV, sn 0.0901935 MVA, bus 239
  125: {microgrid: 1, bus: 145, droop: 0.004093327875562832 Hz/kW, coupling: {resistance: 49.11993450675399 Ohm, inductance: 1.5635360762200115 H}}   # [pp] sgen 124 'Static Generator 124' PV, sn 0.12215 MVA, bus 240
  126: {microgrid: 1, bus: 146, droop: 0.006549324600900532 Hz/kW, coupling: {resistance: 78.59189521080638 Ohm, inductance: 2.5016577219520184 H}}   # [pp] sgen 125 'Static Generator 125' PV, sn 0.0763438 MVA, bus 241
  127: {microgrid: 1, bus: 147, droop: 0.004093327875562832 Hz/kW, coupling: {resistance: 49.11993450675399 Ohm, inductance: 1.5635360762200115 H}}   # [pp] sgen 126 'Static Generator 126' PV, sn 0.12215 MVA, bus 242
  128: {microgrid: 1, bus: 149, droop: 0.0036385136671669626 Hz/kW, coupling: {resistance: 43.66216400600355 Ohm, inductance: 1.3898098455288992 H}}   # [pp] sgen 127 'Static Generator 127' PV, sn 0.137419 MVA, bus 244
  129: {microgrid: 1, bus: 150, droop: 0.0025189710003463584 Hz/kW, coupling: {resistance: 30.2276520041563 Ohm, inductance: 0.9621760469046224 H}}   # [pp] sgen 128 'Static Generator 128' PV, sn 0.198494 MVA, bus 245
  130: {microgrid: 1, bus: 151, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 129 'Static Generator 129' PV, sn 0.0407687 MVA, bus 246
  131: {microgrid: 1, bus: 153, droop: 0.001694915254237288 Hz/kW, coupling: {resistance: 20.338983050847457 Ohm, inductance: 0.6474099380009302 H}}   # [pp] sgen 130 'Static Generator 130' PV, sn 0.295 MVA, bus 248
  132: {microgrid: 1, bus: 154, droop: 0.0014084507042253522 Hz/kW, coupling: {resistance: 16.901408450704224 Ohm, inductance: 0.5379885400289419 H}}   # [pp] sgen 131 'Static Generator 131' PV, sn 0.355 MVA, bus 253
  133: {microgrid: 1, bus: 155, droop: 0.0016165792120009747 Hz/kW, coupling: {resistance: 19.398950544011694 Ohm, inductance: 0.6174877739749347 H}}   # [pp] sgen 132 'Static Generator 132' PV, sn 0.309295 MVA, bus 269
  134: {microgrid: 1, bus: 156, droop: 0.004599121361484975 Hz/kW, coupling: {resistance: 55.189456337819706 Ohm, inductance: 1.7567349565436676 H}}   # [pp] sgen 133 'Static Generator 133' PV, sn 0.108716 MVA, bus 271
  135: {microgrid: 1, bus: 157, droop: 0.005256138698839972 Hz/kW, coupling: {resistance: 63.07366438607966 Ohm, inductance: 2.007697093192763 H}}   # [pp] sgen 134 'Static Generator 134' PV, sn 0.0951269 MVA, bus 273
  136: {microgrid: 1, bus: 158, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 135 'Static Generator 135' PV, sn 0.0407687 MVA, bus 275
  137: {microgrid: 1, bus: 159, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 136 'Static Generator 136' PV, sn 0.0679478 MVA, bus 281
  138: {microgrid: 1, bus: 160, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 137 'Static Generator 137' PV, sn 0.0407687 MVA, bus 285
  139: {microgrid: 1, bus: 161, droop: 0.00919824272296995 Hz/kW, coupling: {resistance: 110.37891267563941 Ohm, inductance: 3.5134699130873353 H}}   # [pp] sgen 138 'Static Generator 138' PV, sn 0.0543582 MVA, bus 286
  140: {microgrid: 1, bus: 162, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 139 'Static Generator 139' PV, sn 0.0679478 MVA, bus 287
  141: {microgrid: 1, bus: 163, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 140 'Static Generator 140' PV, sn 0.0407687 MVA, bus 288
  142: {microgrid: 1, bus: 164, droop: 0.002611397188616959 Hz/kW, coupling: {resistance: 31.336766263403508 Ohm, inductance: 0.9974802502672021 H}}   # [pp] sgen 141 'Static Generator 141' PV, sn 0.191468 MVA, bus 289
  143: {microgrid: 1, bus: 165, droop: 0.0025189710003463584 Hz/kW, coupling: {resistance: 30.2276520041563 Ohm, inductance: 0.9621760469046224 H}}   # [pp] sgen 142 'Static Generator 142' PV, sn 0.198494 MVA, bus 290
  144: {microgrid: 1, bus: 166, droop: 0.0016666666666666668 Hz/kW, coupling: {resistance: 20.0 Ohm, inductance: 0.6366197723675814 H}}   # [pp] sgen 143 'Static Generator 143' PV, sn 0.3 MVA, bus 298
  145: {microgrid: 1, bus: 167, droop: 0.00919824272296995 Hz/kW, coupling: {resistance: 110.37891267563941 Ohm, inductance: 3.5134699130873353 H}}   # [pp] sgen 144 'Static Generator 144' PV, sn 0.0543582 MVA, bus 301
  146: {microgrid: 1, bus: 168, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 145 'Static Generator 145' PV, sn 0.0407687 MVA, bus 303
  147: {microgrid: 1, bus: 169, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 146 'Static Generator 146' PV, sn 0.0407687 MVA, bus 304
  148: {microgrid: 1, bus: 170, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 147 'Static Generator 147' PV, sn 0.0407687 MVA, bus 305
  149: {microgrid: 1, bus: 171, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 148 'Static Generator 148' PV, sn 0.0679478 MVA, bus 312
  150: {microgrid: 1, bus: 172, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 149 'Static Generator 149' PV, sn 0.0679478 MVA, bus 313
  151: {microgrid: 1, bus: 173, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 150 'Static Generator 150' PV, sn 0.0679478 MVA, bus 314
  152: {microgrid: 1, bus: 174, droop: 0.007358594178375962 Hz/kW, coupling: {resistance: 88.30313014051154 Ohm, inductance: 2.8107759304698683 H}}   # [pp] sgen 151 'Static Generator 151' PV, sn 0.0679478 MVA, bus 315
  153: {microgrid: 1, bus: 175, droop: 0.012264323630626604 Hz/kW, coupling: {resistance: 147.17188356751922 Ohm, inductance: 4.684626550783113 H}}   # [pp] sgen 152 'Static Generator 152' PV, sn 0.0407687 MVA, bus 316
# Lines: R, X = per-km value x length / parallel [pp]; L = X / (2 pi f); shunt C dropped [rule]
lines:
  - {from: 143, to: 68, resistance: 0.0944049582 Ohm, inductance: 0.00021837600530930556 H}   # [pp] line 0: 0.586366 km x (0.161 + j0.117) Ohm/km / 1, buses 238-109
  - {from: 143, to: 21, resistance: 0.22113349999999998 Ohm, inductance: 0.0005115223955479206 H}   # [pp] line 1: 1.3735 km x (0.161 + j0.117) Ohm/km / 1, buses 238-40
  - {from: 143, to: 134, resistance: 0.033225425100000004 Ohm, inductance: 7.685650993743605e-05 H}   # [pp] line 2: 0.206369 km x (0.161 + j0.117) Ohm/km / 1, buses 238-221
  - {from: 134, to: 144, resistance: 0.09935807490000001 Ohm, inductance: 0.00022983347385121535 H}   # [pp] line 3: 0.617131 km x (0.161 + j0.117) Ohm/km / 1, buses 221-239
  - {from: 144, to: 141, resistance: 0.06149685122 Ohm, inductance: 0.00014225351045729604 H}   # [pp] line 4: 0.381968 km x (0.161 + j0.117) Ohm/km / 1, buses 239-236
  - {from: 104, to: 35, resistance: 0.5317508 Ohm, inductance: 0.001230037253742754 H}   # [pp] line 5: 3.3028 km x (0.161 + j0.117) Ohm/km / 1, buses 169-54
  - {from: 104, to: 158, resistance: 0.056414399999999996 Ohm, inductance: 0.0001304968674189963 H}   # [pp] line 6: 0.3504 km x (0.161 + j0.117) Ohm/km / 1, buses 169-275
  - {from: 104, to: 162, resistance: 0.11846380000000001 Ohm, inductance: 0.0002740285246772188 H}   # [pp] line 7: 0.7358 km x (0.161 + j0.117) Ohm/km / 1, buses 169-287
  - {from: 102, to: 77, resistance: 0.0234255 Ohm, inductance: 5.418748347449761e-05 H}   # [pp] line 8: 0.1455 km x (0.161 + j0.117) Ohm/km / 1, buses 167-129
  - {from: 122, to: 102, resistance: 0.050454646900000004 Ohm, inductance: 0.00011671086402020712 H}   # [pp] line 10: 0.313383 km x (0.161 + j0.117) Ohm/km / 1, buses 197-167
  - {from: 124, to: 102, resistance: 0.041538000000000005 Ohm, inductance: 9.608502224343905e-05 H}   # [pp] line 11: 0.258 km x (0.161 + j0.117) Ohm/km / 1, buses 199-167
  - {from: 103, to: 157, resistance: 0.0699706 Ohm, inductance: 0.00016185484754650627 H}   # [pp] line 12: 0.4346 km x (0.161 + j0.117) Ohm/km / 1, buses 168-273
  - {from: 103, to: 151, resistance: 0.0575092 Ohm, inductance: 0.00013302934087347455 H}   # [pp] line 14: 0.3572 km x (0.161 + j0.117) Ohm/km / 1, buses 168-246
  - {from: 107, to: 78, resistance: 0.04085396574 Ohm, inductance: 9.45027253806297e-05 H}   # [pp] line 15: 0.253751 km x (0.161 + j0.117) Ohm/km / 1, buses 172-131
  - {from: 89, to: 107, resistance: 0.1022833 Ohm, inductance: 0.00023660005671029779 H}   # [pp] line 16: 0.6353 km x (0.161 + j0.117) Ohm/km / 1, buses 144-172
  - {from: 154, to: 106, resistance: 0.20927494035000002 Ohm, inductance: 0.0004840913693130178 H}   # [pp] line 17: 1.29984 km x (0.161 + j0.117) Ohm/km / 1, buses 253-171
  - {from: 106, to: 9, resistance: 0.02235141909 Ohm, inductance: 5.170293708014537e-05 H}   # [pp] line 18: 0.138829 km x (0.161 + j0.117) Ohm/km / 1, buses 171-8
  - {from: 105, to: 82, resistance: 0.10171980000000001 Ohm, inductance: 0.00023529657772637517 H}   # [pp] line 20: 0.6318 km x (0.161 + j0.117) Ohm/km / 1, buses 170-136
  - {from: 105, to: 71, resistance: 0.0179625446 Ohm, inductance: 4.15506643901913e-05 H}   # [pp] line 21: 0.111569 km x (0.161 + j0.117) Ohm/km / 1, buses 170-116
  - {from: 132, to: 120, resistance: 0.0501837 Ohm, inductance: 0.00011608411408248044 H}   # [pp] line 22: 0.3117 km x (0.161 + j0.117) Ohm/km / 1, buses 216-195
  - {from: 120, to: 79, resistance: 0.191208752 Ohm, inductance: 0.00044230095789542646 H}   # [pp] line 23: 1.18763 km x (0.161 + j0.117) Ohm/km / 1, buses 195-132
  - {from: 120, to: 176, resistance: 0.11193250656 Ohm, inductance: 0.0002589204435115193 H}   # [pp] line 24: 0.695233 km x (0.161 + j0.117) Ohm/km / 1, buses 195-317
  - {from: 130, to: 119, resistance: 0.037852816018500005 Ohm, inductance: 8.756051492884537e-05 H}   # [pp] line 25: 0.235111 km x (0.161 + j0.117) Ohm/km / 1, buses 213-194
  - {from: 128, to: 119, resistance: 0.0902888 Ohm, inductance: 0.00020885457548108766 H}   # [pp] line 26: 0.5608 km x (0.161 + j0.117) Ohm/km / 1, buses 207-194
  - {from: 155, to: 121, resistance: 0.0839937 Ohm, inductance: 0.00019429285311783784 H}   # [pp] line 27: 0.5217 km x (0.161 + j0.117) Ohm/km / 1, buses 269-196
  - {from: 121, to: 44, resistance: 0.03448231302 Ohm, inductance: 0.0001007638399072135 H}   # [pp] line 28: 0.282642 km x (0.122 + j0.112) Ohm/km / 1, buses 196-74
  - {from: 116, to: 52, resistance: 0.2717358 Ohm, inductance: 0.0006285748083041722 H}   # [pp] line 29: 1.6878 km x (0.161 + j0.117) Ohm/km / 1, buses 189-82
  - {from: 32, to: 116, resistance: 0.1726886 Ohm, inductance: 0.0003994604451872586 H}   # [pp] line 30: 1.0726 km x (0.161 + j0.117) Ohm/km / 1, buses 51-189
  - {from: 12, to: 117, resistance: 0.15572892762 Ohm, inductance: 0.0003602296084143341 H}   # [pp] line 31: 0.96726 km x (0.161 + j0.117) Ohm/km / 1, buses 31-190
  - {from: 40, to: 117, resistance: 0.052083500000000005 Ohm, inductance: 0.00012047870037113386 H}   # [pp] line 32: 0.3235 km x (0.161 + j0.117) Ohm/km / 1, buses 65-190
  - {from: 118, to: 25, resistance: 0.049716800000000005 Ohm, inductance: 0.00011500408863865884 H}   # [pp] line 34: 0.3088 km x (0.161 + j0.117) Ohm/km / 1, buses 192-44
  - {from: 38, to: 118, resistance: 0.08715690564 Ohm, inductance: 0.00020160992866986177 H}   # [pp] line 35: 0.541347 km x (0.161 + j0.117) Ohm/km / 1, buses 57-192
  - {from: 164, to: 42, resistance: 0.036124199999999995 Ohm, inductance: 0.00010556174417490285 H}   # [pp] line 36: 0.2961 km x (0.122 + j0.112) Ohm/km / 1, buses 289-72
  - {from: 164, to: 45, resistance: 0.058559999999999994 Ohm, inductance: 0.00017112339481240588 H}   # [pp] line 37: 0.48 km x (0.122 + j0.112) Ohm/km / 1, buses 289-75
  - {from: 165, to: 8, resistance: 0.084476175696 Ohm, inductance: 0.0007242990402972568 H}   # [pp] line 38: 0.711079 km x (0.1188 + j0.32) Ohm/km / 1, buses 290-7
  - {from: 165, to: 147, resistance: 0.0389298 Ohm, inductance: 9.005177666071147e-05 H}   # [pp] line 39: 0.2418 km x (0.161 + j0.117) Ohm/km / 1, buses 290-242
  - {from: 165, to: 145, resistance: 0.042021 Ohm, inductance: 9.720228994394416e-05 H}   # [pp] line 40: 0.261 km x (0.161 + j0.117) Ohm/km / 1, buses 290-240
  - {from: 155, to: 67, resistance: 0.0554967 Ohm, inductance: 0.0001283740587880366 H}   # [pp] line 41: 0.3447 km x (0.161 + j0.117) Ohm/km / 1, buses 269-108
  - {from: 96, to: 175, resistance: 0.26095994925 Ohm, inductance: 0.0006036482865889783 H}   # [pp] line 42: 1.62087 km x (0.161 + j0.117) Ohm/km / 1, buses 153-316
  - {from: 175, to: 99, resistance: 0.12588590000000002 Ohm, inductance: 0.00029119720500831397 H}   # [pp] line 43: 0.7819 km x (0.161 + j0.117) Ohm/km / 1, buses 316-159
  - {from: 175, to: 98, resistance: 0.0400085 Ohm, inductance: 9.254700785850622e-05 H}   # [pp] line 44: 0.2485 km x (0.161 + j0.117) Ohm/km / 1, buses 316-157
  - {from: 176, to: 14, resistance: 0.42038884765500006 Ohm, inductance: 0.0009724366069099232 H}   # [pp] line 45: 2.61111 km x (0.161 + j0.117) Ohm/km / 1, buses 317-33
  - {from: 150, to: 166, resistance: 0.1864759756657 Ohm, inductance: 0.0004313531770837736 H}   # [pp] line 46: 1.15824 km x (0.161 + j0.117) Ohm/km / 1, buses 245-298
  - {from: 166, to: 153, resistance: 0.2457664528753 Ohm, inductance: 0.0005685029392655958 H}   # [pp] line 47: 1.5265 km x (0.161 + j0.117) Ohm/km / 1, buses 298-248
  - {from: 142, to: 152, resistance: 0.3273751945093 Ohm, inductance: 0.0007572789456973442 H}   # [pp] line 48: 2.03339 km x (0.161 + j0.117) Ohm/km / 1, buses 237-247
  - {from: 152, to: 21, resistance: 0.1605009 Ohm, inductance: 0.0003712680568778465 H}   # [pp] line 49: 0.9969 km x (0.161 + j0.117) Ohm/km / 1, buses 247-40
  - {from: 80, to: 153, resistance: 0.1294762 Ohm, inductance: 0.0002995022282487352 H}   # [pp] line 50: 0.8042 km x (0.161 + j0.117) Ohm/km / 1, buses 133-248
  - {from: 142, to: 82, resistance: 0.1525314 Ohm, inductance: 0.00035283313981951224 H}   # [pp] line 51: 0.9474 km x (0.161 + j0.117) Ohm/km / 1, buses 237-136
  - {from: 10, to: 11, resistance: 0.11031582196800001 Ohm, inductance: 0.0009458482622196739 H}   # [pp] line 52: 0.928584 km x (0.1188 + j0.32) Ohm/km / 1, buses 29-30
  - {from: 76, to: 10, resistance: 0.09238281214932 Ohm, inductance: 0.0007920905702515438 H}   # [pp] line 53: 0.777633 km x (0.1188 + j0.32) Ohm/km / 1, buses 126-29
  - {from: 11, to: 42, resistance: 0.0869372 Ohm, inductance: 0.00025404693988191753 H}   # [pp] line 54: 0.7126 km x (0.122 + j0.112) Ohm/km / 1, buses 30-72
  - {from: 154, to: 169, resistance: 0.18287989999999998 Ohm, inductance: 0.00042303479366791636 H}   # [pp] line 55: 1.1359 km x (0.161 + j0.117) Ohm/km / 1, buses 253-304
  - {from: 14, to: 64, resistance: 0.3460157930082 Ohm, inductance: 0.0008003980732768574 H}   # [pp] line 56: 2.14917 km x (0.161 + j0.117) Ohm/km / 1, buses 33-104
  - {from: 69, to: 12, resistance: 0.1305264973621 Ohm, inductance: 0.0003019317589290666 H}   # [pp] line 57: 0.810724 km x (0.161 + j0.117) Ohm/km / 1, buses 110-31
  - {from: 15, to: 46, resistance: 0.0757022 Ohm, inductance: 0.0001751130909258335 H}   # [pp] line 58: 0.4702 km x (0.161 + j0.117) Ohm/km / 1, buses 34-76
  - {from: 26, to: 15, resistance: 0.50801772882 Ohm, inductance: 0.0011751383016450258 H}   # [pp] line 59: 3.15539 km x (0.161 + j0.117) Ohm/km / 1, buses 45-34
  - {from: 13, to: 15, resistance: 0.09341220000000001 Ohm, inductance: 0.00021607957327768738 H}   # [pp] line 60: 0.5802 km x (0.161 + j0.117) Ohm/km / 1, buses 32-34
  - {from: 27, to: 13, resistance: 0.09951912736990001 Ohm, inductance: 0.00023020601779056494 H}   # [pp] line 61: 0.618131 km x (0.161 + j0.117) Ohm/km / 1, buses 46-32
  - {from: 177, to: 76, resistance: 0.11954740294728 Ohm, inductance: 0.00102499987139977 H}   # [pp] line 62: 1.00629 km x (0.1188 + j0.32) Ohm/km / 1, buses 319-126
  - {from: 31, to: 29, resistance: 0.03572569392 Ohm, inductance: 8.264009087980875e-05 H}   # [pp] line 63: 0.221899 km x (0.161 + j0.117) Ohm/km / 1, buses 50-48
  - {from: 23, to: 31, resistance: 0.15069932626 Ohm, inductance: 0.0003485952168078237 H}   # [pp] line 64: 0.936021 km x (0.161 + j0.117) Ohm/km / 1, buses 42-50
  - {from: 54, to: 31, resistance: 0.21594929999999998 Ohm, inductance: 0.0004995303888958325 H}   # [pp] line 65: 1.3413 km x (0.161 + j0.117) Ohm/km / 1, buses 84-50
  - {from: 35, to: 92, resistance: 0.0717899 Ohm, inductance: 0.00016606322255174216 H}   # [pp] line 66: 0.4459 km x (0.161 + j0.117) Ohm/km / 1, buses 54-147
  - {from: 35, to: 89, resistance: 0.041908299999999996 Ohm, inductance: 9.694159414715963e-05 H}   # [pp] line 67: 0.2603 km x (0.161 + j0.117) Ohm/km / 1, buses 54-144
  - {from: 136, to: 19, resistance: 0.29048922073010003 Ohm, inductance: 0.0006719549144236828 H}   # [pp] line 68: 1.80428 km x (0.161 + j0.117) Ohm/km / 1, buses 224-38
  - {from: 19, to: 100, resistance: 0.0950383 Ohm, inductance: 0.00021984104120272122 H}   # [pp] line 69: 0.5903 km x (0.161 + j0.117) Ohm/km / 1, buses 38-161
  - {from: 81, to: 87, resistance: 0.0592641 Ohm, inductance: 0.00013708874685197642 H}   # [pp] line 70: 0.3681 km x (0.161 + j0.117) Ohm/km / 1, buses 134-142
  - {from: 87, to: 140, resistance: 0.026077363200000002 Ohm, inductance: 6.0321730057350837e-05 H}   # [pp] line 71: 0.161971 km x (0.161 + j0.117) Ohm/km / 1, buses 142-235
  - {from: 87, to: 53, resistance: 0.23425548300000001 Ohm, inductance: 0.0005418759520126765 H}   # [pp] line 72: 1.455 km x (0.161 + j0.117) Ohm/km / 1, buses 142-83
  - {from: 79, to: 83, resistance: 0.07494550000000001 Ohm, inductance: 0.00017336270486170883 H}   # [pp] line 73: 0.4655 km x (0.161 + j0.117) Ohm/km / 1, buses 132-137
  - {from: 83, to: 58, resistance: 0.0854105 Ohm, inductance: 0.00019757017170598612 H}   # [pp] line 74: 0.5305 km x (0.161 + j0.117) Ohm/km / 1, buses 137-95
  - {from: 79, to: 81, resistance: 0.049003248000000006 Ohm, inductance: 0.00011335351182244597 H}   # [pp] line 75: 0.304368 km x (0.161 + j0.117) Ohm/km / 1, buses 132-134
  - {from: 77, to: 115, resistance: 0.0558509 Ohm, inductance: 0.00012919338843507368 H}   # [pp] line 76: 0.3469 km x (0.161 + j0.117) Ohm/km / 1, buses 129-188
  - {from: 55, to: 77, resistance: 0.34162077849340006 Ohm, inductance: 0.0007902315975819565 H}   # [pp] line 77: 2.12187 km x (0.161 + j0.117) Ohm/km / 1, buses 85-129
  - {from: 59, to: 60, resistance: 0.0477365 Ohm, inductance: 0.0001104232910665879 H}   # [pp] line 78: 0.2965 km x (0.161 + j0.117) Ohm/km / 1, buses 98-100
  - {from: 60, to: 62, resistance: 0.0442911 Ohm, inductance: 0.00010245344813631816 H}   # [pp] line 79: 0.2751 km x (0.161 + j0.117) Ohm/km / 1, buses 100-102
  - {from: 57, to: 62, resistance: 0.0689885 Ohm, inductance: 0.00015958306988881252 H}   # [pp] line 80: 0.4285 km x (0.161 + j0.117) Ohm/km / 1, buses 94-102
  - {from: 60, to: 66, resistance: 0.054337500000000004 Ohm, inductance: 0.00012569261630682434 H}   # [pp] line 81: 0.3375 km x (0.161 + j0.117) Ohm/km / 1, buses 100-107
  - {from: 57, to: 58, resistance: 0.0561407 Ohm, inductance: 0.00012986374905537675 H}   # [pp] line 82: 0.3487 km x (0.161 + j0.117) Ohm/km / 1, buses 94-95
  - {from: 129, to: 131, resistance: 0.052969 Ohm, inductance: 0.00012252702448872657 H}   # [pp] line 85: 0.329 km x (0.161 + j0.117) Ohm/km / 1, buses 210-215
  - {from: 132, to: 131, resistance: 0.0419727 Ohm, inductance: 9.709056317389365e-05 H}   # [pp] line 86: 0.2607 km x (0.161 + j0.117) Ohm/km / 1, buses 216-215
  - {from: 133, to: 141, resistance: 0.0480102 Ohm, inductance: 0.00011105640943020746 H}   # [pp] line 87: 0.2982 km x (0.161 + j0.117) Ohm/km / 1, buses 219-236
  - {from: 141, to: 135, resistance: 0.0476077 Ohm, inductance: 0.0001101253530131199 H}   # [pp] line 88: 0.2957 km x (0.161 + j0.117) Ohm/km / 1, buses 236-223
  - {from: 68, to: 126, resistance: 0.0507472 Ohm, inductance: 0.00011738759306640305 H}   # [pp] line 90: 0.3152 km x (0.161 + j0.117) Ohm/km / 1, buses 109-201
  - {from: 108, to: 66, resistance: 0.4070402 Ohm, inductance: 0.0009415587334723357 H}   # [pp] line 91: 2.5282 km x (0.161 + j0.117) Ohm/km / 1, buses 173-107
  - {from: 127, to: 128, resistance: 0.0150213 Ohm, inductance: 3.474702548570877e-05 H}   # [pp] line 92: 0.0933 km x (0.161 + j0.117) Ohm/km / 1, buses 205-207
  - {from: 132, to: 127, resistance: 0.06225273012 Ohm, inductance: 0.00014400199716632983 H}   # [pp] line 93: 0.386663 km x (0.161 + j0.117) Ohm/km / 1, buses 216-205
  - {from: 126, to: 130, resistance: 0.0438564 Ohm, inductance: 0.00010144790720586355 H}   # [pp] line 94: 0.2724 km x (0.161 + j0.117) Ohm/km / 1, buses 201-213
  - {from: 108, to: 109, resistance: 0.0398314 Ohm, inductance: 9.213734303498769e-05 H}   # [pp] line 95: 0.2474 km x (0.161 + j0.117) Ohm/km / 1, buses 173-174
  - {from: 109, to: 101, resistance: 0.0402822 Ohm, inductance: 9.318012622212577e-05 H}   # [pp] line 96: 0.2502 km x (0.161 + j0.117) Ohm/km / 1, buses 174-162
  - {from: 100, to: 101, resistance: 0.0738668 Ohm, inductance: 0.0001708674736639141 H}   # [pp] line 97: 0.4588 km x (0.161 + j0.117) Ohm/km / 1, buses 161-162
  - {from: 98, to: 97, resistance: 0.0588455 Ohm, inductance: 0.00013612044817820534 H}   # [pp] line 98: 0.3655 km x (0.161 + j0.117) Ohm/km / 1, buses 157-155
  - {from: 96, to: 125, resistance: 0.046851 Ohm, inductance: 0.00010837496694899521 H}   # [pp] line 99: 0.291 km x (0.161 + j0.117) Ohm/km / 1, buses 153-200
  - {from: 138, to: 136, resistance: 0.04809070000000001 Ohm, inductance: 0.00011124262071362499 H}   # [pp] line 100: 0.2987 km x (0.161 + j0.117) Ohm/km / 1, buses 229-224
  - {from: 135, to: 137, resistance: 0.0379155 Ohm, inductance: 8.770551448965077e-05 H}   # [pp] line 101: 0.2355 km x (0.161 + j0.117) Ohm/km / 1, buses 223-227
  - {from: 137, to: 139, resistance: 0.0787612 Ohm, inductance: 0.00018218911969569918 H}   # [pp] line 102: 0.4892 km x (0.161 + j0.117) Ohm/km / 1, buses 227-231
  - {from: 139, to: 138, resistance: 0.0480102 Ohm, inductance: 0.00011105640943020746 H}   # [pp] line 103: 0.2982 km x (0.161 + j0.117) Ohm/km / 1, buses 231-229
  - {from: 160, to: 163, resistance: 0.038382400000000004 Ohm, inductance: 8.878553993347237e-05 H}   # [pp] line 104: 0.2384 km x (0.161 + j0.117) Ohm/km / 1, buses 285-288
  - {from: 163, to: 161, resistance: 0.028545300000000003 Ohm, inductance: 6.603052109985172e-05 H}   # [pp] line 105: 0.1773 km x (0.161 + j0.117) Ohm/km / 1, buses 288-286
  - {from: 110, to: 160, resistance: 0.045514700000000005 Ohm, inductance: 0.00010528385964426444 H}   # [pp] line 106: 0.2827 km x (0.161 + j0.117) Ohm/km / 1, buses 176-285
  - {from: 111, to: 110, resistance: 0.0990311 Ohm, inductance: 0.0002290771208602301 H}   # [pp] line 107: 0.6151 km x (0.161 + j0.117) Ohm/km / 1, buses 178-176
  - {from: 111, to: 122, resistance: 0.20570663161369998 Ohm, inductance: 0.0004758372159041188 H}   # [pp] line 108: 1.27768 km x (0.161 + j0.117) Ohm/km / 1, buses 178-197
  - {from: 162, to: 161, resistance: 0.023634800000000004 Ohm, inductance: 5.467163281138316e-05 H}   # [pp] line 109: 0.1468 km x (0.161 + j0.117) Ohm/km / 1, buses 287-286
  - {from: 125, to: 113, resistance: 0.040797400000000004 Ohm, inductance: 9.43718784359979e-05 H}   # [pp] line 110: 0.2534 km x (0.161 + j0.117) Ohm/km / 1, buses 200-184
  - {from: 123, to: 124, resistance: 0.0344218 Ohm, inductance: 7.96239447893305e-05 H}   # [pp] line 111: 0.2138 km x (0.161 + j0.117) Ohm/km / 1, buses 198-199
  - {from: 124, to: 112, resistance: 0.0668311 Ohm, inductance: 0.00015459260749322307 H}   # [pp] line 112: 0.4151 km x (0.161 + j0.117) Ohm/km / 1, buses 199-181
  - {from: 123, to: 113, resistance: 0.0290605 Ohm, inductance: 6.722227331372384e-05 H}   # [pp] line 113: 0.1805 km x (0.161 + j0.117) Ohm/km / 1, buses 198-184
  - {from: 112, to: 114, resistance: 0.0904498 Ohm, inductance: 0.0002092269980479227 H}   # [pp] line 114: 0.5618 km x (0.161 + j0.117) Ohm/km / 1, buses 181-186
  - {from: 173, to: 167, resistance: 0.0643034 Ohm, inductance: 0.00014874557319391303 H}   # [pp] line 116: 0.3994 km x (0.161 + j0.117) Ohm/km / 1, buses 314-301
  - {from: 167, to: 168, resistance: 0.0419888 Ohm, inductance: 9.712780543057714e-05 H}   # [pp] line 117: 0.2608 km x (0.161 + j0.117) Ohm/km / 1, buses 301-303
  - {from: 168, to: 169, resistance: 0.0595056 Ohm, inductance: 0.00013764738070222898 H}   # [pp] line 118: 0.3696 km x (0.161 + j0.117) Ohm/km / 1, buses 303-304
  - {from: 157, to: 174, resistance: 0.040362699999999994 Ohm, inductance: 9.336633750554329e-05 H}   # [pp] line 119: 0.2507 km x (0.161 + j0.117) Ohm/km / 1, buses 273-315
  - {from: 173, to: 151, resistance: 0.048944 Ohm, inductance: 0.00011321646031785067 H}   # [pp] line 120: 0.304 km x (0.161 + j0.117) Ohm/km / 1, buses 314-246
  - {from: 156, to: 170, resistance: 0.0374486 Ohm, inductance: 8.662548904582916e-05 H}   # [pp] line 121: 0.2326 km x (0.161 + j0.117) Ohm/km / 1, buses 271-305
  - {from: 171, to: 157, resistance: 0.019046300000000002 Ohm, inductance: 4.405758965658465e-05 H}   # [pp] line 122: 0.1183 km x (0.161 + j0.117) Ohm/km / 1, buses 312-273
  - {from: 156, to: 159, resistance: 0.063917 Ohm, inductance: 0.00014785175903350893 H}   # [pp] line 123: 0.397 km x (0.161 + j0.117) Ohm/km / 1, buses 271-281
  - {from: 159, to: 171, resistance: 0.0837522 Ohm, inductance: 0.00019373421926758527 H}   # [pp] line 124: 0.5202 km x (0.161 + j0.117) Ohm/km / 1, buses 281-312
  - {from: 156, to: 55, resistance: 0.24565922579660002 Ohm, inductance: 0.0005682549033408524 H}   # [pp] line 125: 1.52583 km x (0.161 + j0.117) Ohm/km / 1, buses 271-85
  - {from: 171, to: 172, resistance: 0.0408135 Ohm, inductance: 9.44091206926814e-05 H}   # [pp] line 126: 0.2535 km x (0.161 + j0.117) Ohm/km / 1, buses 312-313
  - {from: 8, to: 7, resistance: 0.190153784304 Ohm, inductance: 0.0016303792441541636 H}   # [pp] line 127: 1.60062 km x (0.1188 + j0.32) Ohm/km / 1, buses 7-6
  - {from: 8, to: 6, resistance: 0.0761691 Ohm, inductance: 0.00017619311636965512 H}   # [pp] line 128: 0.4731 km x (0.161 + j0.117) Ohm/km / 1, buses 7-5
  - {from: 149, to: 2, resistance: 0.047945800000000004 Ohm, inductance: 0.00011090744040347346 H}   # [pp] line 129: 0.2978 km x (0.161 + j0.117) Ohm/km / 1, buses 244-1
  - {from: 1, to: 5, resistance: 0.0474467 Ohm, inductance: 0.00010975293044628484 H}   # [pp] line 130: 0.2947 km x (0.161 + j0.117) Ohm/km / 1, buses 0-4
  - {from: 146, to: 5, resistance: 0.0670887 Ohm, inductance: 0.00015518848360015914 H}   # [pp] line 131: 0.4167 km x (0.161 + j0.117) Ohm/km / 1, buses 241-4
  - {from: 9, to: 1, resistance: 0.05207888091 Ohm, inductance: 0.00012046801556769135 H}   # [pp] line 132: 0.323471 km x (0.161 + j0.117) Ohm/km / 1, buses 8-0
  - {from: 148, to: 3, resistance: 0.0477204 Ohm, inductance: 0.00011038604880990441 H}   # [pp] line 133: 0.2964 km x (0.161 + j0.117) Ohm/km / 1, buses 243-2
  - {from: 150, to: 4, resistance: 0.0454181 Ohm, inductance: 0.00010506040610416341 H}   # [pp] line 134: 0.2821 km x (0.161 + j0.117) Ohm/km / 1, buses 245-3
  - {from: 145, to: 146, resistance: 0.0638365 Ohm, inductance: 0.00014766554775009144 H}   # [pp] line 135: 0.3965 km x (0.161 + j0.117) Ohm/km / 1, buses 240-241
  - {from: 147, to: 148, resistance: 0.0597149 Ohm, inductance: 0.00013813153003911454 H}   # [pp] line 136: 0.3709 km x (0.161 + j0.117) Ohm/km / 1, buses 242-243
  - {from: 150, to: 149, resistance: 0.0440496 Ohm, inductance: 0.00010189481428606562 H}   # [pp] line 137: 0.2736 km x (0.161 + j0.117) Ohm/km / 1, buses 245-244
  - {from: 149, to: 148, resistance: 0.0529368 Ohm, inductance: 0.00012245253997535954 H}   # [pp] line 138: 0.3288 km x (0.161 + j0.117) Ohm/km / 1, buses 244-243
  - {from: 71, to: 84, resistance: 0.08040845540000001 Ohm, inductance: 0.00018599952394601516 H}   # [pp] line 139: 0.499431 km x (0.161 + j0.117) Ohm/km / 1, buses 116-138
  - {from: 71, to: 70, resistance: 0.050940400000000004 Ohm, inductance: 0.00011783450014660512 H}   # [pp] line 140: 0.3164 km x (0.161 + j0.117) Ohm/km / 1, buses 116-111
  - {from: 69, to: 67, resistance: 0.062403600000000004 Ohm, inductance: 0.0001443509869052596 H}   # [pp] line 141: 0.3876 km x (0.161 + j0.117) Ohm/km / 1, buses 110-108
  - {from: 78, to: 85, resistance: 0.01134223426 Ohm, inductance: 2.6236670787288664e-05 H}   # [pp] line 142: 0.0704487 km x (0.161 + j0.117) Ohm/km / 1, buses 131-140
  - {from: 78, to: 80, resistance: 0.046046 Ohm, inductance: 0.00010651285411482003 H}   # [pp] line 143: 0.286 km x (0.161 + j0.117) Ohm/km / 1, buses 131-133
  - {from: 86, to: 84, resistance: 0.24426920000000002 Ohm, inductance: 0.0005650395184021153 H}   # [pp] line 144: 1.5172 km x (0.161 + j0.117) Ohm/km / 1, buses 141-138
  - {from: 94, to: 86, resistance: 0.1157912 Ohm, inductance: 0.00026784631006775725 H}   # [pp] line 145: 0.7192 km x (0.161 + j0.117) Ohm/km / 1, buses 149-141
  - {from: 92, to: 94, resistance: 0.0354683 Ohm, inductance: 8.204469147375823e-05 H}   # [pp] line 146: 0.2203 km x (0.161 + j0.117) Ohm/km / 1, buses 147-149
  - {from: 39, to: 40, resistance: 0.0337456 Ohm, inductance: 7.805977000862336e-05 H}   # [pp] line 147: 0.2096 km x (0.161 + j0.117) Ohm/km / 1, buses 64-65
  - {from: 40, to: 17, resistance: 0.0385273 Ohm, inductance: 8.91207202436239e-05 H}   # [pp] line 148: 0.2393 km x (0.161 + j0.117) Ohm/km / 1, buses 65-36
  - {from: 49, to: 39, resistance: 0.0554967 Ohm, inductance: 0.0001283740587880366 H}   # [pp] line 149: 0.3447 km x (0.161 + j0.117) Ohm/km / 1, buses 79-64
  - {from: 49, to: 52, resistance: 0.052663100000000004 Ohm, inductance: 0.00012181942161174 H}   # [pp] line 150: 0.3271 km x (0.161 + j0.117) Ohm/km / 1, buses 79-82
  - {from: 44, to: 45, resistance: 0.0675148 Ohm, inductance: 0.00019729101393580294 H}   # [pp] line 151: 0.5534 km x (0.122 + j0.112) Ohm/km / 1, buses 74-75
  - {from: 44, to: 61, resistance: 0.023515352490000002 Ohm, inductance: 5.439532878482258e-05 H}   # [pp] line 152: 0.146058 km x (0.161 + j0.117) Ohm/km / 1, buses 74-101
  - {from: 69, to: 63, resistance: 0.0775537 Ohm, inductance: 0.00017939595044443642 H}   # [pp] line 153: 0.4817 km x (0.161 + j0.117) Ohm/km / 1, buses 110-103
  - {from: 64, to: 63, resistance: 0.0712586 Ohm, inductance: 0.00016483422808118655 H}   # [pp] line 154: 0.4426 km x (0.161 + j0.117) Ohm/km / 1, buses 104-103
  - {from: 64, to: 65, resistance: 0.045756200000000004 Ohm, inductance: 0.00010584249349451697 H}   # [pp] line 156: 0.2842 km x (0.161 + j0.117) Ohm/km / 1, buses 104-106
  - {from: 56, to: 41, resistance: 0.128496208896 Ohm, inductance: 0.0011017269664305549 H}   # [pp] line 157: 1.08162 km x (0.1188 + j0.32) Ohm/km / 1, buses 86-71
  - {from: 41, to: 43, resistance: 0.08187696000000001 Ohm, inductance: 0.0007020133553851793 H}   # [pp] line 158: 0.6892 km x (0.1188 + j0.32) Ohm/km / 1, buses 71-73
  - {from: 43, to: 48, resistance: 0.0571204 Ohm, inductance: 0.0001669166113566009 H}   # [pp] line 161: 0.4682 km x (0.122 + j0.112) Ohm/km / 1, buses 73-78
  - {from: 50, to: 20, resistance: 0.30832164 Ohm, inductance: 0.002643550872360934 H}   # [pp] line 162: 2.5953 km x (0.1188 + j0.32) Ohm/km / 1, buses 80-39
  - {from: 38, to: 34, resistance: 0.0491855 Ohm, inductance: 0.00011377509416810323 H}   # [pp] line 163: 0.3055 km x (0.161 + j0.117) Ohm/km / 1, buses 57-53
  - {from: 27, to: 34, resistance: 0.09120650000000001 Ohm, inductance: 0.0002109773841120474 H}   # [pp] line 164: 0.5665 km x (0.161 + j0.117) Ohm/km / 1, buses 46-53
  - {from: 20, to: 56, resistance: 0.043336111104 Ohm, inductance: 0.0003715639755733966 H}   # [pp] line 165: 0.364782 km x (0.1188 + j0.32) Ohm/km / 1, buses 39-86
  - {from: 23, to: 32, resistance: 0.074704 Ohm, inductance: 0.0001728040710114563 H}   # [pp] line 167: 0.464 km x (0.161 + j0.117) Ohm/km / 1, buses 42-51
  - {from: 25, to: 37, resistance: 0.06765220000000001 Ohm, inductance: 0.00015649196258408175 H}   # [pp] line 168: 0.4202 km x (0.161 + j0.117) Ohm/km / 1, buses 44-56
  - {from: 37, to: 54, resistance: 0.0438081 Ohm, inductance: 0.00010133618043581305 H}   # [pp] line 169: 0.2721 km x (0.161 + j0.117) Ohm/km / 1, buses 56-84
  - {from: 33, to: 95, resistance: 0.0459494 Ohm, inductance: 0.00010628940057471901 H}   # [pp] line 170: 0.2854 km x (0.161 + j0.117) Ohm/km / 1, buses 52-150
  - {from: 91, to: 95, resistance: 0.12392170000000001 Ohm, inductance: 0.0002866536496929265 H}   # [pp] line 171: 0.7697 km x (0.161 + j0.117) Ohm/km / 1, buses 146-150
  - {from: 72, to: 93, resistance: 0.032171399999999996 Ohm, inductance: 9.401091502506547e-05 H}   # [pp] line 172: 0.2637 km x (0.122 + j0.112) Ohm/km / 1, buses 117-148
  - {from: 93, to: 75, resistance: 0.023985199999999998 Ohm, inductance: 7.008929045858123e-05 H}   # [pp] line 173: 0.1966 km x (0.122 + j0.112) Ohm/km / 1, buses 148-120
  - {from: 73, to: 93, resistance: 0.0450156 Ohm, inductance: 0.00010412934968707582 H}   # [pp] line 174: 0.2796 km x (0.161 + j0.117) Ohm/km / 1, buses 118-148
  - {from: 50, to: 72, resistance: 0.0485072 Ohm, inductance: 0.0001417472120362762 H}   # [pp] line 175: 0.3976 km x (0.122 + j0.112) Ohm/km / 1, buses 80-117
  - {from: 91, to: 88, resistance: 0.0472213 Ohm, inductance: 0.0001092315388527158 H}   # [pp] line 177: 0.2933 km x (0.161 + j0.117) Ohm/km / 1, buses 146-143
  - {from: 90, to: 91, resistance: 0.0722246 Ohm, inductance: 0.00016706876348219674 H}   # [pp] line 178: 0.4486 km x (0.161 + j0.117) Ohm/km / 1, buses 145-146
  - {from: 36, to: 90, resistance: 0.0886788 Ohm, inductance: 0.00020513034981273733 H}   # [pp] line 179: 0.5508 km x (0.161 + j0.117) Ohm/km / 1, buses 55-145
  - {from: 53, to: 22, resistance: 0.22870001699999998 Ohm, inductance: 0.0005290251389214668 H}   # [pp] line 180: 1.4205 km x (0.161 + j0.117) Ohm/km / 1, buses 83-41
  - {from: 51, to: 47, resistance: 0.0869078 Ohm, inductance: 0.00020103370157755192 H}   # [pp] line 181: 0.5398 km x (0.161 + j0.117) Ohm/km / 1, buses 81-77
  - {from: 47, to: 16, resistance: 0.0432612 Ohm, inductance: 0.00012641740791766485 H}   # [pp] line 182: 0.3546 km x (0.122 + j0.112) Ohm/km / 1, buses 77-35
  - {from: 48, to: 16, resistance: 0.0411872 Ohm, inductance: 0.00012035678768472547 H}   # [pp] line 183: 0.3376 km x (0.122 + j0.112) Ohm/km / 1, buses 78-35
  - {from: 50, to: 74, resistance: 0.0707595 Ohm, inductance: 0.00016367971812399792 H}   # [pp] line 184: 0.4395 km x (0.161 + j0.117) Ohm/km / 1, buses 80-119
  - {from: 51, to: 18, resistance: 0.1763272 Ohm, inductance: 0.00040787719519773044 H}   # [pp] line 185: 1.0952 km x (0.161 + j0.117) Ohm/km / 1, buses 81-37
  - {from: 51, to: 24, resistance: 0.0557382 Ohm, inductance: 0.00012893269263828915 H}   # [pp] line 186: 0.3462 km x (0.161 + j0.117) Ohm/km / 1, buses 81-43
  - {from: 18, to: 22, resistance: 0.0659939 Ohm, inductance: 0.00015265601014568088 H}   # [pp] line 187: 0.4099 km x (0.161 + j0.117) Ohm/km / 1, buses 37-41
  - {from: 16, to: 26, resistance: 0.06221207118 Ohm, inductance: 0.0001439079455713013 H}   # [pp] line 188: 0.38641 km x (0.161 + j0.117) Ohm/km / 1, buses 35-45
  - {from: 26, to: 28, resistance: 0.0718543 Ohm, inductance: 0.00016621219157847617 H}   # [pp] line 189: 0.4463 km x (0.161 + j0.117) Ohm/km / 1, buses 45-47
  - {from: 28, to: 30, resistance: 0.0506184 Ohm, inductance: 0.00011708965501293505 H}   # [pp] line 190: 0.3144 km x (0.161 + j0.117) Ohm/km / 1, buses 47-49
  - {from: 30, to: 33, resistance: 0.0244076 Ohm, inductance: 5.6459261132191326e-05 H}   # [pp] line 191: 0.1516 km x (0.161 + j0.117) Ohm/km / 1, buses 49-52
  - {from: 36, to: 75, resistance: 0.0639814 Ohm, inductance: 0.00014800072806024295 H}   # [pp] line 192: 0.3974 km x (0.161 + j0.117) Ohm/km / 1, buses 55-120
  - {from: 7, to: 177, resistance: 0.11954740294728 Ohm, inductance: 0.00102499987139977 H}   # [pp] line 193: 1.00629 km x (0.1188 + j0.32) Ohm/km / 1, buses 6-319
# Loads: constant impedance at 20 kV [plant]; p_mw, q_mvar x scaling [pp] x 0.297363 [rule]
loads:
  - {bus: 1, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 0
  - {bus: 2, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 1
  - {bus: 3, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 2
  - {bus: 4, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 3
  - {bus: 5, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 4
  - {bus: 6, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 5
  - {bus: 7, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 6
  - {bus: 9, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 8
  - {bus: 15, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 34
  - {bus: 16, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 35
  - {bus: 17, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 36
  - {bus: 18, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 37
  - {bus: 19, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 38
  - {bus: 22, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 41
  - {bus: 23, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 42
  - {bus: 24, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 43
  - {bus: 25, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 44
  - {bus: 26, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 45
  - {bus: 27, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 46
  - {bus: 28, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 47
  - {bus: 29, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 48
  - {bus: 30, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 49
  - {bus: 31, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 50
  - {bus: 32, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 51
  - {bus: 33, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 52
  - {bus: 34, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 53
  - {bus: 35, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 54
  - {bus: 36, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 55
  - {bus: 37, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 56
  - {bus: 38, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 57
  - {bus: 40, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 65
  - {bus: 41, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 71
  - {bus: 42, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 72
  - {bus: 43, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 73
  - {bus: 45, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 75
  - {bus: 46, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 76
  - {bus: 47, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 77
  - {bus: 49, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 79
  - {bus: 50, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 80
  - {bus: 51, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 81
  - {bus: 52, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 82
  - {bus: 57, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 94
  - {bus: 58, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 95
  - {bus: 59, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 98
  - {bus: 60, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 100
  - {bus: 61, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 101
  - {bus: 62, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 102
  - {bus: 63, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 103
  - {bus: 65, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 106
  - {bus: 66, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 107
  - {bus: 67, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 108
  - {bus: 68, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 109
  - {bus: 69, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 110
  - {bus: 70, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 111
  - {bus: 72, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 117
  - {bus: 73, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 118
  - {bus: 74, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 119
  - {bus: 75, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 120
  - {bus: 77, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 129
  - {bus: 79, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 132
  - {bus: 80, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 133
  - {bus: 81, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 134
  - {bus: 82, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 136
  - {bus: 83, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 137
  - {bus: 84, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 138
  - {bus: 85, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 140
  - {bus: 86, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 141
  - {bus: 88, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 143
  - {bus: 89, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 144
  - {bus: 90, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 145
  - {bus: 91, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 146
  - {bus: 92, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 147
  - {bus: 93, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 148
  - {bus: 94, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 149
  - {bus: 95, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 150
  - {bus: 96, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 153
  - {bus: 97, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 155
  - {bus: 98, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 157
  - {bus: 99, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 159
  - {bus: 100, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 161
  - {bus: 101, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 162
  - {bus: 102, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 167
  - {bus: 103, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 168
  - {bus: 104, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 169
  - {bus: 105, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 170
  - {bus: 107, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 172
  - {bus: 108, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 173
  - {bus: 109, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 174
  - {bus: 110, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 176
  - {bus: 111, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 178
  - {bus: 112, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 181
  - {bus: 113, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 184
  - {bus: 114, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 186
  - {bus: 115, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 188
  - {bus: 116, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 189
  - {bus: 117, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 190
  - {bus: 118, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 192
  - {bus: 119, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 194
  - {bus: 120, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 195
  - {bus: 121, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 196
  - {bus: 122, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 197
  - {bus: 123, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 198
  - {bus: 124, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 199
  - {bus: 125, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 200
  - {bus: 126, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 201
  - {bus: 127, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 205
  - {bus: 128, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 207
  - {bus: 129, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 210
  - {bus: 130, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 213
  - {bus: 131, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 215
  - {bus: 132, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 216
  - {bus: 133, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 219
  - {bus: 134, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 221
  - {bus: 135, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 223
  - {bus: 136, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 224
  - {bus: 137, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 227
  - {bus: 138, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 229
  - {bus: 139, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 231
  - {bus: 140, power: 89208.99168323641 W, reactive: 18114.658367708005 var}   # [pp] loads at bus 235
  - {bus: 141, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 236
  - {bus: 144, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 239
  - {bus: 145, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 240
  - {bus: 146, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 241
  - {bus: 147, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 242
  - {bus: 149, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 244
  - {bus: 150, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 245
  - {bus: 151, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 246
  - {bus: 155, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 269
  - {bus: 156, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 271
  - {bus: 157, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 273
  - {bus: 158, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 275
  - {bus: 159, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 281
  - {bus: 160, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 285
  - {bus: 161, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 286
  - {bus: 162, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 287
  - {bus: 163, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 288
  - {bus: 164, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 289
  - {bus: 165, power: 112403.32952087789 W, reactive: 22824.469543312083 var}   # [pp] loads at bus 290
  - {bus: 167, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 301
  - {bus: 168, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 303
  - {bus: 169, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 304
  - {bus: 170, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 305
  - {bus: 171, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 312
  - {bus: 172, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 313
  - {bus: 173, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 314
  - {bus: 174, power: 71367.19334658913 W, reactive: 14491.7266941664 var}   # [pp] loads at bus 315
  - {bus: 175, power: 44604.495841618205 W, reactive: 9057.329183854003 var}   # [pp] loads at bus 316
# Communication [rule]: each DER with its 2 electrically nearest DERs, plus the minimum spanning tree of the electrical distance
communication:
  - [1, 5]   # 0.058652 Ohm, 0.2947 km of line
  - [1, 7]   # 0.0643781 Ohm, 0.323471 km of line
  - [2, 128]   # 0.0592689 Ohm, 0.2978 km of line
  - [2, 129]   # 0.113722 Ohm, 0.5714 km of line
  - [3, 127]   # 0.132808 Ohm, 0.6673 km of line
  - [3, 128]   # 0.124429 Ohm, 0.6252 km of line
  - [4, 128]   # 0.110597 Ohm, 0.5557 km of line
  - [4, 129]   # 0.0561443 Ohm, 0.2821 km of line
  - [5, 7]   # 0.12303 Ohm, 0.618171 km of line
  - [5, 126]   # 0.0829327 Ohm, 0.4167 km of line
  - [6, 127]   # 0.385001 Ohm, 1.42598 km of line
  - [6, 143]   # 0.336878 Ohm, 1.18418 km of line
  - [7, 132]   # 0.286328 Ohm, 1.43867 km of line
  - [8, 34]   # 0.43498 Ohm, 1.64118 km of line
  - [8, 142]   # 0.484018 Ohm, 1.93728 km of line
  - [9, 57]   # 0.161352 Ohm, 0.810724 km of line
  - [9, 100]   # 0.192507 Ohm, 0.96726 km of line
  - [10, 12]   # 0.115473 Ohm, 0.5802 km of line
  - [10, 23]   # 0.123022 Ohm, 0.618131 km of line
  - [10, 37]   # 0.209053 Ohm, 1.0504 km of line
  - [11, 52]   # 0.51582 Ohm, 2.59177 km of line
  - [11, 53]   # 0.484295 Ohm, 2.43337 km of line
  - [12, 22]   # 0.627994 Ohm, 3.15539 km of line
  - [12, 37]   # 0.0935804 Ohm, 0.4702 km of line
  - [13, 22]   # 0.0769044 Ohm, 0.38641 km of line
  - [13, 33]   # 0.368704 Ohm, 1.495 km of line
  - [13, 35]   # 0.133452 Ohm, 0.8058 km of line
  - [13, 38]   # 0.0587267 Ohm, 0.3546 km of line
  - [14, 32]   # 0.0476261 Ohm, 0.2393 km of line
  - [14, 100]   # 0.11201 Ohm, 0.5628 km of line
  - [15, 18]   # 0.0815794 Ohm, 0.4099 km of line
  - [15, 41]   # 0.21797 Ohm, 1.0952 km of line
  - [16, 84]   # 0.117483 Ohm, 0.5903 km of line
  - [16, 85]   # 0.208795 Ohm, 1.0491 km of line
  - [16, 118]   # 0.359093 Ohm, 1.80428 km of line
  - [17, 56]   # 0.390058 Ohm, 1.95987 km of line
  - [17, 116]   # 0.31443 Ohm, 1.57987 km of line
  - [17, 123]   # 0.603095 Ohm, 3.03029 km of line
  - [18, 43]   # 0.282711 Ohm, 1.4205 km of line
  - [19, 26]   # 0.186289 Ohm, 0.936021 km of line
  - [19, 27]   # 0.0923465 Ohm, 0.464 km of line
  - [19, 99]   # 0.305818 Ohm, 1.5366 km of line
  - [20, 38]   # 0.176334 Ohm, 0.886 km of line
  - [20, 41]   # 0.0689016 Ohm, 0.3462 km of line
  - [21, 30]   # 0.0836293 Ohm, 0.4202 km of line
  - [21, 44]   # 0.137783 Ohm, 0.6923 km of line
  - [21, 101]   # 0.0614582 Ohm, 0.3088 km of line
  - [22, 24]   # 0.0888238 Ohm, 0.4463 km of line
  - [23, 28]   # 0.112746 Ohm, 0.5665 km of line
  - [24, 25]   # 0.0625727 Ohm, 0.3144 km of line
  - [24, 79]   # 0.149546 Ohm, 0.7514 km of line
  - [25, 79]   # 0.0869729 Ohm, 0.437 km of line
  - [26, 44]   # 0.266949 Ohm, 1.3413 km of line
  - [27, 99]   # 0.213472 Ohm, 1.0726 km of line
  - [28, 31]   # 0.0608014 Ohm, 0.3055 km of line
  - [29, 73]   # 0.0518056 Ohm, 0.2603 km of line
  - [29, 76]   # 0.0887442 Ohm, 0.4459 km of line
  - [29, 78]   # 0.132589 Ohm, 0.6662 km of line
  - [30, 44]   # 0.0541541 Ohm, 0.2721 km of line
  - [31, 101]   # 0.10774 Ohm, 0.541347 km of line
  - [32, 39]   # 0.110318 Ohm, 0.5543 km of line
  - [32, 42]   # 0.175419 Ohm, 0.8814 km of line
  - [32, 100]   # 0.0643838 Ohm, 0.3235 km of line
  - [33, 35]   # 0.235252 Ohm, 0.6892 km of line
  - [34, 36]   # 0.128533 Ohm, 0.7761 km of line
  - [34, 142]   # 0.0490383 Ohm, 0.2961 km of line
  - [35, 38]   # 0.192178 Ohm, 1.1604 km of line
  - [36, 50]   # 0.12072 Ohm, 0.699458 km of line
  - [36, 142]   # 0.0794947 Ohm, 0.48 km of line
  - [38, 41]   # 0.107432 Ohm, 0.5398 km of line
  - [39, 42]   # 0.0651003 Ohm, 0.3271 km of line
  - [40, 59]   # 0.0658481 Ohm, 0.3976 km of line
  - [40, 61]   # 0.0874704 Ohm, 0.4395 km of line
  - [42, 99]   # 0.33591 Ohm, 1.6878 km of line
  - [43, 66]   # 0.362839 Ohm, 1.8231 km of line
  - [45, 63]   # 0.4223 Ohm, 2.12187 km of line
  - [45, 134]   # 0.303675 Ohm, 1.52583 km of line
  - [45, 148]   # 0.349968 Ohm, 1.75843 km of line
  - [46, 47]   # 0.0693992 Ohm, 0.3487 km of line
  - [46, 51]   # 0.0852812 Ohm, 0.4285 km of line
  - [47, 68]   # 0.105581 Ohm, 0.5305 km of line
  - [48, 49]   # 0.0590102 Ohm, 0.2965 km of line
  - [48, 51]   # 0.113761 Ohm, 0.5716 km of line
  - [49, 51]   # 0.0547511 Ohm, 0.2751 km of line
  - [49, 54]   # 0.0671701 Ohm, 0.3375 km of line
  - [50, 104]   # 0.0758783 Ohm, 0.4287 km of line
  - [51, 54]   # 0.121921 Ohm, 0.6126 km of line
  - [52, 53]   # 0.14465 Ohm, 0.7268 km of line
  - [52, 57]   # 0.0958692 Ohm, 0.4817 km of line
  - [53, 57]   # 0.240519 Ohm, 1.2085 km of line
  - [55, 57]   # 0.0771412 Ohm, 0.3876 km of line
  - [55, 133]   # 0.0686031 Ohm, 0.3447 km of line
  - [56, 109]   # 0.0627319 Ohm, 0.3152 km of line
  - [56, 113]   # 0.116946 Ohm, 0.5876 km of line
  - [56, 116]   # 0.157772 Ohm, 0.792735 km of line
  - [58, 69]   # 0.162369 Ohm, 0.815831 km of line
  - [58, 89]   # 0.0851754 Ohm, 0.427969 km of line
  - [59, 61]   # 0.153319 Ohm, 0.8371 km of line
  - [59, 62]   # 0.0762321 Ohm, 0.4603 km of line
  - [59, 77]   # 0.0436724 Ohm, 0.2637 km of line
  - [60, 62]   # 0.0882064 Ohm, 0.4762 km of line
  - [60, 77]   # 0.0556467 Ohm, 0.2796 km of line
  - [62, 74]   # 0.188713 Ohm, 0.9482 km of line
  - [62, 77]   # 0.0325597 Ohm, 0.1966 km of line
  - [63, 86]   # 0.0289578 Ohm, 0.1455 km of line
  - [63, 98]   # 0.0690409 Ohm, 0.3469 km of line
  - [63, 105]   # 0.0913281 Ohm, 0.458883 km of line
  - [64, 66]   # 0.0605761 Ohm, 0.304368 km of line
  - [64, 68]   # 0.092645 Ohm, 0.4655 km of line
  - [64, 103]   # 0.236366 Ohm, 1.18763 km of line
  - [65, 70]   # 0.0709413 Ohm, 0.356449 km of line
  - [65, 90]   # 0.107423 Ohm, 0.539751 km of line
  - [65, 131]   # 0.160054 Ohm, 0.8042 km of line
  - [66, 68]   # 0.153221 Ohm, 0.769868 km of line
  - [67, 89]   # 0.125742 Ohm, 0.6318 km of line
  - [67, 123]   # 0.188554 Ohm, 0.9474 km of line
  - [69, 71]   # 0.301957 Ohm, 1.5172 km of line
  - [69, 89]   # 0.121603 Ohm, 0.611 km of line
  - [70, 90]   # 0.0645231 Ohm, 0.3242 km of line
  - [70, 131]   # 0.230995 Ohm, 1.16065 km of line
  - [71, 76]   # 0.186982 Ohm, 0.9395 km of line
  - [71, 78]   # 0.143137 Ohm, 0.7192 km of line
  - [72, 74]   # 0.147655 Ohm, 0.7419 km of line
  - [72, 75]   # 0.0583733 Ohm, 0.2933 km of line
  - [73, 90]   # 0.126439 Ohm, 0.6353 km of line
  - [74, 75]   # 0.0892815 Ohm, 0.4486 km of line
  - [75, 79]   # 0.153188 Ohm, 0.7697 km of line
  - [76, 78]   # 0.0438447 Ohm, 0.2203 km of line
  - [80, 96]   # 0.108348 Ohm, 0.5444 km of line
  - [80, 108]   # 0.0579156 Ohm, 0.291 km of line
  - [80, 153]   # 0.32259 Ohm, 1.62087 km of line
  - [81, 82]   # 0.0727428 Ohm, 0.3655 km of line
  - [81, 153]   # 0.1222 Ohm, 0.614 km of line
  - [82, 83]   # 0.205073 Ohm, 1.0304 km of line
  - [82, 153]   # 0.0494571 Ohm, 0.2485 km of line
  - [83, 153]   # 0.155616 Ohm, 0.7819 km of line
  - [84, 85]   # 0.0913116 Ohm, 0.4588 km of line
  - [85, 91]   # 0.0990337 Ohm, 0.4976 km of line
  - [85, 92]   # 0.0497955 Ohm, 0.2502 km of line
  - [86, 98]   # 0.0979987 Ohm, 0.4924 km of line
  - [86, 105]   # 0.0623703 Ohm, 0.313383 km of line
  - [86, 107]   # 0.0513478 Ohm, 0.258 km of line
  - [87, 130]   # 0.0710909 Ohm, 0.3572 km of line
  - [87, 135]   # 0.0864952 Ohm, 0.4346 km of line
  - [88, 136]   # 0.0697375 Ohm, 0.3504 km of line
  - [88, 140]   # 0.146441 Ohm, 0.7358 km of line
  - [89, 123]   # 0.314297 Ohm, 1.5792 km of line
  - [91, 92]   # 0.0492382 Ohm, 0.2474 km of line
  - [93, 94]   # 0.122419 Ohm, 0.6151 km of line
  - [93, 138]   # 0.0562637 Ohm, 0.2827 km of line
  - [93, 141]   # 0.103711 Ohm, 0.5211 km of line
  - [94, 105]   # 0.254287 Ohm, 1.27768 km of line
  - [94, 138]   # 0.178683 Ohm, 0.8978 km of line
  - [95, 97]   # 0.111811 Ohm, 0.5618 km of line
  - [95, 107]   # 0.0826143 Ohm, 0.4151 km of line
  - [96, 106]   # 0.0359236 Ohm, 0.1805 km of line
  - [96, 108]   # 0.0504323 Ohm, 0.2534 km of line
  - [97, 107]   # 0.194425 Ohm, 0.9769 km of line
  - [102, 109]   # 0.101006 Ohm, 0.507511 km of line
  - [102, 111]   # 0.111612 Ohm, 0.5608 km of line
  - [102, 113]   # 0.0467923 Ohm, 0.235111 km of line
  - [103, 110]   # 0.13899 Ohm, 0.698363 km of line
  - [103, 112]   # 0.179399 Ohm, 0.9014 km of line
  - [103, 114]   # 0.0620353 Ohm, 0.3117 km of line
  - [104, 133]   # 0.10383 Ohm, 0.5217 km of line
  - [106, 107]   # 0.042551 Ohm, 0.2138 km of line
  - [109, 113]   # 0.0542138 Ohm, 0.2724 km of line
  - [110, 111]   # 0.0185688 Ohm, 0.0933 km of line
  - [110, 114]   # 0.0769547 Ohm, 0.386663 km of line
  - [111, 114]   # 0.0955235 Ohm, 0.479963 km of line
  - [112, 114]   # 0.117364 Ohm, 0.5897 km of line
  - [115, 117]   # 0.1182 Ohm, 0.5939 km of line
  - [115, 122]   # 0.0593485 Ohm, 0.2982 km of line
  - [116, 124]   # 0.122823 Ohm, 0.617131 km of line
  - [117, 119]   # 0.0468698 Ohm, 0.2355 km of line
  - [117, 122]   # 0.058851 Ohm, 0.2957 km of line
  - [118, 120]   # 0.0594481 Ohm, 0.2987 km of line
  - [118, 121]   # 0.118797 Ohm, 0.5969 km of line
  - [119, 121]   # 0.0973619 Ohm, 0.4892 km of line
  - [120, 121]   # 0.0593485 Ohm, 0.2982 km of line
  - [122, 124]   # 0.0760203 Ohm, 0.381968 km of line
  - [125, 126]   # 0.0789125 Ohm, 0.3965 km of line
  - [125, 127]   # 0.100069 Ohm, 0.5028 km of line
  - [125, 143]   # 0.0519449 Ohm, 0.261 km of line
  - [127, 143]   # 0.0481237 Ohm, 0.2418 km of line
  - [128, 129]   # 0.0544526 Ohm, 0.2736 km of line
  - [128, 144]   # 0.284968 Ohm, 1.43184 km of line
  - [129, 144]   # 0.230515 Ohm, 1.15824 km of line
  - [130, 151]   # 0.0605029 Ohm, 0.304 km of line
  - [131, 144]   # 0.303808 Ohm, 1.5265 km of line
  - [132, 147]   # 0.22607 Ohm, 1.1359 km of line
  - [134, 137]   # 0.079012 Ohm, 0.397 km of line
  - [134, 148]   # 0.0462927 Ohm, 0.2326 km of line
  - [135, 149]   # 0.0235444 Ohm, 0.1183 km of line
  - [135, 150]   # 0.0739966 Ohm, 0.3718 km of line
  - [135, 152]   # 0.049895 Ohm, 0.2507 km of line
  - [136, 140]   # 0.216178 Ohm, 1.0862 km of line
  - [137, 148]   # 0.125305 Ohm, 0.6296 km of line
  - [137, 149]   # 0.103532 Ohm, 0.5202 km of line
  - [138, 141]   # 0.047447 Ohm, 0.2384 km of line
  - [139, 140]   # 0.0292165 Ohm, 0.1468 km of line
  - [139, 141]   # 0.0352867 Ohm, 0.1773 km of line
  - [140, 141]   # 0.0645032 Ohm, 0.3241 km of line
  - [145, 146]   # 0.0519051 Ohm, 0.2608 km of line
  - [145, 147]   # 0.125464 Ohm, 0.6304 km of line
  - [145, 151]   # 0.0794896 Ohm, 0.3994 km of line
  - [146, 147]   # 0.0735588 Ohm, 0.3696 km of line
  - [149, 150]   # 0.0504522 Ohm, 0.2535 km of line
  - [149, 152]   # 0.0734393 Ohm, 0.369 km of line
