# A shear wave of air at 58 m/s decaying in a periodic box of 1.6 mm (the atomizer's gas
# annulus), 32 particles per wavelength: the verification case air_shear_wave at its
# claimed rung, with the default of physics (U dx / nu = 193 at the start).
name: shear_wave
scene:
  type: shear_wave
  particles_across: 32
  length: 1.6e-3       # m, the wavelength
  velocity: 58.0       # m/s
phases:
  - name: air
    density: 1.2       # kg/m^3
    viscosity: 1.8e-5  # Pa s
    sound_speed: 580.0 # m/s = 10 U
    gamma: 7.0
time:
  end: 2.0e-3
output:
  directory: results/scenes/shear_wave
  snapshot_interval: 2.5e-4
  checkpoint_interval: 1.0e-3
