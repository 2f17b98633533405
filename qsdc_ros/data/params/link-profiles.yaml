# Hardware profiles of the quantum links between DERs: fiber, receiver, source, and the
# decoy-state BB84 run on them (qsdc_ros/link). A profile is the hardware; the fiber
# length comes from the scenario (fiber_km), 0 km here. Every value carries its source.
#
# Sources:
#   [MQZL05] X. Ma, B. Qi, Y. Zhao, H.-K. Lo, "Practical decoy state for quantum key
#            distribution", PRA 72, 012326 (2005): Table 1 (the GYS row) and text.
#   [GYS04]  C. Gobby, Z. L. Yuan, A. J. Shields, APL 84, 3762 (2004), the experiment
#            behind [MQZL05]'s GYS row.
#   [L14]    C. C. W. Lim, M. Curty, N. Walenta, F. Xu, H. Zbinden, "Concise security bounds
#            for practical decoy-state QKD", PRA 89, 022307 (2014), Sec. IV.
#   [Y18]    Z. L. Yuan et al., "10-Mb/s quantum key distribution", JLT 36, 3427 (2018):
#            1 GHz, self-differencing InGaAs APDs, 13.72 Mb/s over a 2 dB channel, 1e8-bit blocks.
#   [B18]    A. Boaron et al., "Secure quantum key distribution over 421 km of optical fiber",
#            PRL 121, 190502 (2018): 2.5 GHz, ultralow-loss fiber, SNSPDs, 6.5 bit/s at 405 km.
#   [D]      ../../../shared/DESIGN.md section 8 (0.16 dB/km for ultralow-loss fiber).
#   [ours]   our choice or assumption, explained beside the value. The detector figures of
#            [Y18] and [B18] were not available to us: where a value says "calibrated", it is
#            the one that makes our model (Lim et al.'s bound, two decoys) reproduce the
#            paper's published key rate, the other values being assumptions.
name: link-profiles
profiles:
  ideal:
    title: "today's channel: every photon detected, no noise"   # [ours]
    reference: "none: the paper's ideal channel"                 # [ours]
    attenuation: 0 dB/km                 # [ours: no loss at any length]
    detector_efficiency: 100 %           # [ours]
    dark_count: 0                        # Y0 per window [ours]
    misalignment: 0 %                    # e_det [ours]
    clock: 1 GHz                         # [ours: sets only the bit/s scale]
    ec_efficiency: 1.16                  # f_EC [L14 Sec. IV]
    intensities:
      signal: 0.5                        # photons per pulse [ours]
      decoy: 0.1                         # [ours]
      vacuum: 0                          # [ours]
    finite_key:
      probabilities: [0.4, 0.45, 0.15]   # signal, decoy, vacuum [ours: near the optimum of gys at 25-50 km]
      basis_x: 0.85                      # q_X [ours: likewise]
      eps_sec: 1e-9                      # [ours]
      eps_cor: 1e-15                     # [L14 Sec. IV]
      block_pulses: 1e10                 # N [ours: 10 s of a 1 GHz source]
  gys:
    title: "classic decoy-state setting (GYS, 1550 nm, 2 MHz)"   # [MQZL05 Table 1]
    reference: "Ma, Qi, Zhao, Lo, PRA 72, 012326 (2005), GYS row of Table 1 (Gobby, Yuan, Shields, APL 84, 3762 (2004))"  # [MQZL05]
    attenuation: 0.21 dB/km              # alpha [MQZL05 Table 1, GYS04]
    receiver_efficiency: 4.5 %           # eta_Bob, optics and detector lumped [MQZL05 Table 1]
    dark_count: 1.7e-6                   # Y0 per pulse [MQZL05 Table 1]
    misalignment: 3.3 %                  # e_detector [MQZL05 Table 1]
    clock: 2 MHz                         # [MQZL05 Table 1]
    ec_efficiency: 1.22                  # f(e) [MQZL05 text: the upper bound of f in the secure distance of GYS]
    intensities:
      signal: 0.48                       # mu [MQZL05 text: optimal mu for f(e) = 1.22]
      decoy: 0.1                         # nu [ours]
      vacuum: 0                          # [MQZL05: the vacuum decoy]
    finite_key:
      probabilities: [0.4, 0.45, 0.15]   # signal, decoy, vacuum [ours: near the optimum at 25-50 km, N = 1e10]
      basis_x: 0.85                      # q_X [ours: likewise]
      eps_sec: 1e-9                      # [ours]
      eps_cor: 1e-15                     # [L14 Sec. IV]
      block_pulses: 1e10                 # N [ours: 1.4 h of the 2 MHz source]
  ghz-ingaas:
    title: "GHz-clocked decoy-state system, self-differencing InGaAs APDs (Toshiba)"  # [Y18]
    reference: "Yuan et al., JLT 36, 3427 (2018): 13.72 Mb/s over a 2 dB channel, 1e8-bit blocks"  # [Y18]
    attenuation: 0.2 dB/km               # [ours: standard fiber; Y18's 2 dB channel is then 10 km]
    receiver_efficiency: 24 %            # eta_Bob [ours: calibrated, 13.7 Mb/s at 2 dB with 1e8-bit blocks]
    dark_count: 2e-5                     # Y0 per 1 ns gate [ours: assumed, typical of self-differencing InGaAs]
    misalignment: 2 %                    # e_det [ours: assumed; afterpulses folded in]
    afterpulse: 0 %                      # [ours: folded into the misalignment]
    clock: 1 GHz                         # [Y18]
    ec_efficiency: 1.16                  # f_EC [L14 Sec. IV]
    intensities:
      signal: 0.5                        # [ours: assumed; near our optimum, 0.50]
      decoy: 0.1                         # [ours: assumed]
      vacuum: 2e-4                       # [L14 Sec. IV: a finite extinction]
    finite_key:
      probabilities: [0.6, 0.3, 0.1]     # signal, decoy, vacuum [ours: near our optimum at 2 dB]
      basis_x: 0.92                      # q_X, efficient BB84 [ours: our optimum at 2 dB, 0.915]
      eps_sec: 1e-9                      # [ours]
      eps_cor: 1e-15                     # [L14 Sec. IV]
      block_key_bits: 1e8                # n_X [Y18]
  snspd-ull:
    title: "long-distance system: 2.5 GHz, ultralow-loss fiber, SNSPDs (Geneva)"      # [B18]
    reference: "Boaron et al., PRL 121, 190502 (2018): 6.5 bit/s at 405 km, 421 km maximum"  # [B18]
    attenuation: 0.16 dB/km              # ultralow-loss fiber [D, B18]
    detector_efficiency: 30 %            # receiver and SNSPD [ours: assumed]
    dark_count: 3.3e-9                   # Y0 per 400 ps window [ours: calibrated, 6.5 bit/s at 405 km with 1e7-bit blocks]
    misalignment: 0.5 %                  # e_det [ours: assumed, time-bin interferometer]
    clock: 2.5 GHz                       # [B18]
    ec_efficiency: 1.16                  # f_EC [L14 Sec. IV]
    intensities:
      signal: 0.5                        # [ours: assumed]
      decoy: 0.2                         # [ours: assumed; B18 run one decoy, we two (the bound of L14)]
      vacuum: 2e-4                       # [L14 Sec. IV]
    finite_key:
      probabilities: [0.5, 0.35, 0.15]   # signal, decoy, vacuum [ours]
      basis_x: 0.8                       # q_X [ours]
      eps_sec: 1e-9                      # [ours]
      eps_cor: 1e-15                     # [L14 Sec. IV]
      block_key_bits: 1e7                # n_X [ours: assumed]
