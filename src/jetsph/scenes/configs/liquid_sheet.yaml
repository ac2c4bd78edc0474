# Liquid sheet |y| < R = 0.25 m at rest in gas (periodic box of height 1 m, 40 particles
# across: R = 10 dx), density ratio 1000, sigma = 1 N/m; the jet's pressure jump sigma/R =
# 4 Pa comes from the curvature force of Eq. 14 alone (a plane sheet has none of its own).
# Phases and numerics as the static droplet (docs/numerics.md, "Liquid and gas").
name: liquid_sheet
scene:
  type: liquid_sheet
  particles_across: 40
  height: 1.0        # m
  half_width: 0.25   # m
phases:
  - name: liquid
    density: 1000.0
    viscosity: 10.0
    sound_speed: 1.673
  - name: gas
    density: 1.0
    viscosity: 0.01
    sound_speed: 52.92
physics:
  background_pressure: 4.0
  pressure_operator: density_weighted
  relaxation: {duration: 0.5, timescale: 0.05}
  surface_tension:
    - {phases: [liquid, gas], coefficient: 1.0}   # N/m
  slice_corrections:
    curvature: {enabled: true}   # eps_x = 1 (no potential core in this check)
time:
  end: 1.0
output:
  directory: results/scenes/liquid_sheet
  snapshot_interval: 0.1
  fields: [position, velocity, pressure, density, kind, phase]
