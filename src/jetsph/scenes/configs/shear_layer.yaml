# Kelvin-Helmholtz shear layer, density ratio 1, one wavelength (1 m) per box width,
# dU = 1 m/s. sigma = 0.04 N/m is half the cut-off sigma_c = rho dU^2 / (2 k) = 0.0796 N/m:
# inviscid growth rate s = (k dU / 2) / sqrt(2) = 2.221 1/s. Above the cut-off
# (coefficient > 0.0796) the mode is stable.
# Density ratio 1000: give `lower` density 1000 (sound speed 10) and `upper` sound speed
# 316.2, so that rho0 c^2 / gamma stays common (docs/numerics.md); the growth rate is then
# k dU sqrt(1000) / 1001 = 0.2 1/s without surface tension (not verified yet).
name: shear_layer
scene:
  type: shear_layer
  particles_across: 64
  wavelength: 1.0
  velocity_difference: 1.0
  amplitude: 0.01
phases:
  - name: upper
    density: 1.0
    viscosity: 0.0001    # Re = dU lambda / nu = 10000
    sound_speed: 10.0    # 20 x the largest speed dU/2
  - name: lower
    density: 1.0
    viscosity: 0.0001
    sound_speed: 10.0
physics:
  background_pressure: 10.0
  surface_tension:
    - {phases: [upper, lower], coefficient: 0.04}
time:
  end: 1.5
output:
  directory: results/scenes/shear_layer
  snapshot_interval: 0.1
  fields: [position, velocity, pressure, density, kind, phase]
