# The atomizer cases of the paper (Table 2) and the scales they run at (atomizer/cases.py).
# A new case is a new entry under `cases`; a new liquid a new entry under `liquids`. SI units.

liquids:                       # Table 1
  L1:                          # glycerol/water, Newtonian
    density: 1233.0
    viscosity: 0.200
    surface_tension: 0.0636
  L2:                          # CMC, shear-thinning (Cross, Eq. 1)
    density: 1006.0
    cross: {mu0: 0.420, mu_inf: 0.018, tau: 6.02e-3, m: 0.630}   # tau, m: see docs (SPEC)
    apparent_viscosity: 0.151  # Table 1, for Re_l only
    surface_tension: 0.0689

gas:
  viscosity: 1.8e-5            # air; Table 2's Re_g implies 1.32e-5 (jetsph info shows both)
  profile_exponent: 7.0        # the turbulent mean profile of the gas inlet: the 1/7 law

# The sound speeds follow from the inflow: c_gas = sound_speed_factor x the largest inflow
# speed, c_liquid = c_gas sqrt(rho_g / rho_l) (one Tait stiffness for both phases,
# docs/numerics.md), at least sound_speed_factor x the liquid's peak. The background pressure
# is background_factor x rho_g u_max^2: twice the gas's largest pressure drop (rho_g u^2 in a
# vortex core), so that the absolute pressure stays positive in the wake behind the jet's tip.
# At 1 x, case E at 67 um stopped at 471 us on a gas particle on the axis 1.77 mm downstream,
# rarefied by 20 % (negative pressure: the tensile instability opens a void).
sound_speed_factor: 10.0
background_factor: 2.0

# Physics settings of every case beyond the scene's own (merged into its physics block):
# the core's default formulation (no artificial viscosity; the per-phase regularisation
# acts on the gas, hyperviscosity and shifting: auto; Eq. 16 only away from the axis) with
# two choices of the scene's (docs/numerics.md, "The atomizer"):
# - the walls' density follows Eq. 6 (wall_pressure summation): with the extrapolated
#   pressure the gas passing the end of the one-spacing lip at 67 um is drawn into its end
#   face (A stopped at 182 us, E at 450 us).
# - between liquid and gas the paper's Eq. 10 (interface_viscosity eq10), as the paper: the
#   harmonic default couples L1 to air 5.9 x less (docs/numerics.md, "The viscosity of a
#   pair of two phases").
# Until 2026-12-24 the cases carried alpha 0.2 with Balsara's switch (4.4 x air's viscosity
# in the air Poiseuille start-up at 2 ms), without which the paper's method stopped case A
# at 217 us on the gas's particle noise.
physics: {wall_pressure: summation, interface_viscosity: eq10}

# Particle-steps per second on one thread used for the cost estimate of `jetsph info`, per
# particle of the layout (walls and buffers included, as the cost counts them): case E at
# demo, `jetsph run` over 813 steps alone (load 0.3 on 2 vCPUs, 2026-12-15): 0.335 M fluid
# particle-steps/s, x 8 882 / 7 474 layout particles per fluid particle; two such runs at
# once gave 0.306 and 0.318 M each (the 2 vCPUs nearly double the throughput of two runs).
# `jetsph bench --scene atomizer` (case D demo) gave 0.327 M fluid particle-steps/s.
speed: 4.0e+5

# The probe pairs of the spectra and delays (campaign.py): the paper's (P10, P15), (P10, P20),
# (P10, P25) of Figs. 8-10 (spacings 0.5, 1.0, 1.5 mm), analysed on the upper interface and,
# as (P10_low, P15_low), ..., on the lower one; a case may set its own `probe_pairs`.
probe_pairs: [[P10, P15], [P10, P20], [P10, P25]]

# Table 2. liquid_velocity: the paper gives M, not U_l; U_l = U_g sqrt(rho_g / (rho_l M))
# (4 digits) is 0.85-0.88 m/s (one liquid flow rate, about 2.7 ml/s), and M, L_c and
# GLR are computed from it. paper: Table 2's numbers and the Dimotakis velocity of the text.
# results: the paper's own simulated f0 (and f1, and the corrected value where the paper
# takes the harmonic: B, C), the experiment's f_exp (Table 3), the delays tau_cc [s] and
# convective velocities [m/s] of the text for the three probe spacings, case D's mean
# viscosity over 0 < x < 6 mm (simulated, experiment; Fig. 17). figures: the paper figure
# each of a run's figures answers (campaign.FIGURE_KINDS; series: Fig. 18's time series).
cases:
  A:
    pressure: 1.0e+5
    gas_density: 1.20
    gas_velocity: 58.3
    liquid: L1
    liquid_velocity: 0.8574
    coflow_velocity: 10.0
    spacings: [2.0e-5]
    paper: {Re_g: 17.0e+3, We: 125, GLR: 0.4, M: 4.5, U_D: 2.59}
    results: {f0: 251, f_exp: 524, delays: [283.0e-6, 554.0e-6, 821.0e-6],
              velocities: [1.77, 1.80, 1.83]}
    figures: {liquid: 6, csd: 8}
  B:
    pressure: 7.0e+5
    gas_density: 8.43
    gas_velocity: 58.3
    liquid: L1
    liquid_velocity: 0.8658
    coflow_velocity: 10.0
    spacings: [2.0e-5]
    paper: {Re_g: 119.0e+3, We: 874, GLR: 2.8, M: 31, U_D: 5.24}
    results: {f0: 755, f1: 1486, corrected: 1486, f_exp: 1479,
              delays: [131.0e-6, 230.0e-6, 314.0e-6], velocities: [3.82, 4.34, 4.78]}
    figures: {liquid: 6, csd: 9}
  C:
    pressure: 11.0e+5
    gas_density: 13.25
    gas_velocity: 58.3
    liquid: L1
    liquid_velocity: 0.8634
    coflow_velocity: 10.0
    spacings: [2.0e-5]
    paper: {Re_g: 187.0e+3, We: 1375, GLR: 4.4, M: 49, U_D: 6.25}
    results: {f0: 958, f1: 1991, corrected: 1991, f_exp: 2153,
              delays: [73.0e-6, 127.0e-6, 162.0e-6], velocities: [6.88, 7.87, 9.25]}
    figures: {liquid: 6, csd: 10}
  D:
    pressure: 1.0e+5
    gas_density: 1.20
    gas_velocity: 72.8
    liquid: L2
    liquid_velocity: 0.8780
    coflow_velocity: 10.0
    spacings: [2.0e-5]
    paper: {Re_g: 21.2e+3, We: 181, GLR: 0.6, M: 8.2, U_D: 3.28}
    probe_pairs: [[P0, P5], [P0, P10], [P0, P15]]   # Fig. 13's pairs
    results: {f_exp: 768, delays: [290.0e-6, 534.0e-6, 791.0e-6],
              velocities: [1.72, 1.87, 1.97], mean_viscosity: 0.122,
              mean_viscosity_exp: 0.151}
    figures: {liquid: 11, csd: 13, closeup: 12}
  E:
    pressure: 11.0e+5
    gas_density: 13.25
    gas_velocity: 58.3
    liquid: L2
    liquid_velocity: 0.8497
    coflow_velocity: 10.0
    spacings: [2.0e-5, 1.0e-5]
    paper: {Re_g: 187.0e+3, We: 1269, GLR: 5.5, M: 62, U_D: 6.8}
    probe_pairs: [[P8, P13], [P8, P18], [P8, P23]]  # Fig. 15's pairs
    results: {f0: 1320, corrected: 2640, delays: [31.0e-6, 73.0e-6, 108.0e-6],
              velocities: [15.9, 13.7, 13.9]}  # f0: 1252 at 10 um, 1307 at 20 um
    figures: {liquid: 14, csd: 15, series: 18}

# Scales of the same scene: spacing_factor multiplies the case's spacings (the paper campaign's
# `spacings` runs the coarsest or all of them, per scale), `refinement` (optional) makes each
# finer spacing that much finer than the one before instead; `scene` overrides the paper
# geometry of the scene's defaults; probes sampled every probe_interval (2 us: delays of
# 10 us are resolved to a fifth).
scales:
  smoke:                       # CI: seconds, every feature on; at 50 um, where the separator
    spacing_factor: 2.5        # is two spacings (no pair across it), a nozzle of half the
                               # paper's liquid diameter in a cavity that holds the probes
    scene: {liquid_diameter: 1.0e-3, gas_height: 1.2e-3, liquid_duct_length: 5.0e-4,
            gas_duct_length: 1.0e-3, nozzle_wall: 4.0e-4, nozzle_protrusion: 5.0e-4,
            cavity_length: 4.0e-3, cavity_height: 2.8e-3, coflow_height: 4.0e-4,
            inflow_ramp: 0.25}         # 1.7 us: the ramp in the smoke too
    end: 1.0e-5                # the co-flow advances 2 spacings, the gas 11.7 (tests/test_atomizer.py)
    probe_interval: 1.0e-6
    snapshot_interval: 5.0e-6
  demo:                        # the campaign on this 2-core machine: 100 um (the separator
    spacing_factor: 5.0        # one spacing: walls with sides), about 11 min of one core a
    refinement: 1.5            # case for 1 ms (jetsph info); E's finer run 1.5 x finer
                               # (67 um: 3.3 x the coarse run's cost, the paper's 2 x: 8 x)
    scene: {gas_duct_length: 3.0e-3, liquid_duct_length: 2.0e-3, nozzle_wall: 5.0e-4,
            nozzle_protrusion: 1.0e-3, cavity_length: 6.0e-3, cavity_height: 4.5e-3,
            coflow_height: 1.0e-3, separator: sided}
    end: 1.0e-3
    probe_interval: 2.0e-6
    snapshot_interval: 1.0e-4
  paper:                       # Table 2 resolutions, the full domain, 45 ms (a cluster)
    spacing_factor: 1.0
    scene: {}
    end: 4.5e-2
    probe_interval: 2.0e-6
    snapshot_interval: 1.0e-3
