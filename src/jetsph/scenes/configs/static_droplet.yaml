# Static droplet: a liquid circle of radius R = 20 dx in gas, density ratio 1000.
# Laplace pressure sigma / R = 4 Pa. Both phases share the Tait stiffness
# rho0 c^2 / gamma = 400 Pa (100 x the Laplace pressure; see docs/numerics.md), so the gas
# speed of sound is sqrt(1000) times the liquid's.
# Density ratio 1: set the gas density to 1000 and its sound_speed to 1.673.
name: static_droplet
scene:
  type: static_droplet
  particles_across: 80
  length: 1.0        # m
  radius: 0.25       # m
phases:
  - name: liquid
    density: 1000.0  # kg/m^3
    viscosity: 10.0  # Pa s: Ohnesorge mu / sqrt(rho sigma R) = 0.63
    sound_speed: 1.673
  - name: gas
    density: 1.0
    viscosity: 0.01
    sound_speed: 52.92
physics:
  background_pressure: 4.0     # = sigma / R: keeps p > 0; more destabilises the lattice (docs)
  pressure_operator: density_weighted  # Hu & Adams (2006); see docs/numerics.md
  surface_tension:
    - {phases: [liquid, gas], coefficient: 1.0}   # N/m
time:
  end: 0.5
output:
  directory: results/scenes/static_droplet
  snapshot_interval: 0.05
  fields: [position, velocity, pressure, density, kind, phase]
