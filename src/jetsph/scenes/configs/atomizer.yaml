# The atomizer (paper Fig. 1 and 5): case A (Table 2: 1 bar, U_g = 58.3 m/s, liquid L1) at
# the smoke scale (50 um, a small nozzle and cavity; every feature on). Written by
# jetsph.atomizer.cases.run_config("A", "smoke") (tests/test_atomizer.py keeps them equal):
# edit atomizer/cases.yaml, not this file. Geometry fields absent here take the paper's
# dimensions (scene schema defaults); sound speeds follow c >= 10 u_max with one Tait
# stiffness; the probes are P0..P29 on y = +D_l/2 and P0_low..P29_low on y = -D_l/2.
name: atomizer
scene: {type: atomizer, spacing: 5.0e-05, liquid_diameter: 0.001, gas_height: 0.0012, liquid_duct_length: 0.0005,
  gas_duct_length: 0.001, nozzle_wall: 0.0004, nozzle_protrusion: 0.0005, cavity_length: 0.004, cavity_height: 0.0028,
  coflow_height: 0.0004, inflow_ramp: 0.25, liquid_velocity: 0.8574, gas_velocity: 58.3, coflow_velocity: 10.0,
  gas_profile_exponent: 7.0}
phases:
- {name: liquid, density: 1233.0, viscosity: 0.2, sound_speed: 20.786}
- {name: gas, density: 1.2, viscosity: 1.8e-05, sound_speed: 666.286}
physics:
  wall_pressure: summation
  interface_viscosity: eq10
  background_pressure: 10654.48
  surface_tension:
  - phases: [liquid, gas]
    coefficient: 0.0636
  slice_corrections:
    curvature: {enabled: true}
    cylindrical_viscosity: {enabled: true}
    radial_velocity: {enabled: true, phases: [liquid]}
time: {end: 1.0e-05}
run:
  max_mach: {liquid: 9.616}
output:
  directory: results/scenes/atomizer
  snapshot_interval: 5.0e-06
  fields: [position, velocity, pressure, density, kind, phase]
probes:
  interval: 1.0e-06
  phase: liquid
  lines:
  - start: [0.0005, 0.0005]
    step: [0.0001, 0.0]
    count: 30
  - start: [0.0005, -0.0005]
    step: [0.0001, 0.0]
    count: 30
  names: [P0, P1, P2, P3, P4, P5, P6, P7, P8, P9, P10, P11, P12, P13, P14, P15, P16, P17, P18, P19, P20,
    P21, P22, P23, P24, P25, P26, P27, P28, P29, P0_low, P1_low, P2_low, P3_low, P4_low, P5_low, P6_low,
    P7_low, P8_low, P9_low, P10_low, P11_low, P12_low, P13_low, P14_low, P15_low, P16_low, P17_low, P18_low,
    P19_low, P20_low, P21_low, P22_low, P23_low, P24_low, P25_low, P26_low, P27_low, P28_low, P29_low]
