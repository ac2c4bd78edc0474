# Liquid (1000 kg/m^3) above gas (1 kg/m^3) in a 1 m tank, periodic in x, kept apart by a
# lip of half a spacing (e_s = 0.0125 m at 40 across), under gravity: the liquid rests on the
# lip, the gas below it; each layer starts hydrostatic and sliding along the lip (liquid at
# +0.01 m/s, gas at -0.1 m/s), so each side of the lip has its own pressure and its own
# shear. The layers must not see each other through the lip (models.SidedWalls).
# Both phases share the Tait stiffness rho0 c^2 / gamma = 5e4 Pa.
name: separated_layers
scene:
  type: separated_layers
  height: 1.0
  particles_across: 40
  aspect: 1.0
  lower_fraction: 0.5
  separator_thickness: 0.0125
  walls: no-slip
  lower_phase: gas
  upper_phase: liquid
  lower_velocity: -0.1
  upper_velocity: 0.01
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
  body_force: [0.0, -1.0]   # m/s^2: the liquid's hydrostatic pressure at the lip 500 Pa
time:
  end: 0.05
output:
  directory: results/scenes/separated_layers
  snapshot_interval: 0.01
  fields: [position, velocity, pressure, density, kind, phase]
