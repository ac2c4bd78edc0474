# Liquid (1000 kg/m^3) under gas (1 kg/m^3) at rest in a 1 m tank with walls at the bottom
# and the top, under gravity, density ratio 1000, surface tension on, started hydrostatic
# with a random velocity of 1 mm/s rms. Both phases share the Tait stiffness
# rho0 c^2 / gamma = 5e4 Pa = 100 x the liquid's hydrostatic pressure.
# No artificial viscosity: the default's walls follow Eq. 6 at this density ratio
# (physics.wall_pressure auto), which holds the gas layer between a wall and the liquid
# that the extrapolated walls lose without alpha = 0.2 (docs/numerics.md).
name: stratified_layer
scene:
  type: stratified_layer
  height: 1.0
  particles_across: 40
  aspect: 1.0
  liquid_fraction: 0.5
  walls: no-slip
  perturbation: 0.001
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
  background_pressure: 100.0
  body_force: [0.0, -1.0]   # m/s^2: the liquid's hydrostatic pressure rho_l g H / 2 = 500 Pa
  surface_tension:
    - {phases: [liquid, gas], coefficient: 1.0}
time:
  end: 0.2            # s: about 19 000 steps at 40 across
output:
  directory: results/scenes/stratified_layer
  snapshot_interval: 0.02
  fields: [position, velocity, pressure, density, kind, phase]
