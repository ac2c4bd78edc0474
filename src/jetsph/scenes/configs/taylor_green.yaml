# Taylor-Green vortex at Re = U L / nu = 100 in a periodic unit square.
name: taylor_green
scene:
  type: taylor_green
  particles_across: 50
  length: 1.0          # m
  velocity: 1.0        # m/s
  initial_pressure: exact
phases:
  - name: fluid
    density: 1.0       # kg/m^3
    viscosity: 0.01    # Pa s  -> nu = 0.01 m^2/s, Re = 100
    sound_speed: 10.0  # m/s = 10 U
    gamma: 7.0
physics:
  background_pressure: 0.0
  shifting: {enabled: true, coefficient: 5.0}
time:
  end: 1.0
output:
  directory: results/scenes/taylor_green
  snapshot_interval: 0.1
  checkpoint_interval: 0.25
