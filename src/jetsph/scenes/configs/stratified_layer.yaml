# Liquid (1000 kg/m^3) under gas (1 kg/m^3) at rest in a 1 m tank under gravity, density
# ratio 1000. The hydrostatic pressure of the liquid, rho_l g H / 2 = 500 Pa, is 1 % of
# the shared Tait stiffness rho0 c^2 / gamma = 5e4 Pa (see docs/numerics.md).
name: stratified_layer
scene:
  type: stratified_layer
  height: 1.0
  particles_across: 40
  aspect: 1.0
  liquid_fraction: 0.5
  walls: no-slip
phases:
  - name: liquid
    density: 1000.0
    viscosity: 10.0
    sound_speed: 18.71
  - name: gas
    density: 1.0
    viscosity: 0.01
    sound_speed: 591.6
physics:
  background_pressure: 1000.0
  body_force: [0.0, -1.0]
  surface_tension:
    - {phases: [liquid, gas], coefficient: 1.0}
time:
  end: 1.0
output:
  directory: results/scenes/stratified_layer
  snapshot_interval: 0.1
  fields: [position, velocity, pressure, density, kind, phase]
