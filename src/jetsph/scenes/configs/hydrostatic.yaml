# Hydrostatic column: a closed 1 m x 1 m tank settling under gravity (ramped over 0.5 s).
# Settled: p(0) - p(H) = rho g H = 9810 Pa. The background pressure keeps the top out of tension.
name: hydrostatic
scene:
  type: hydrostatic
  height: 1.0
  particles_across: 20
  aspect: 1.0
  walls: no-slip
  side_walls: free-slip
phases:
  - name: water
    density: 1000.0
    viscosity: 10.0      # heavily damped: the column settles within a few seconds
    sound_speed: 50.0    # > 10 sqrt(2 g H)
physics:
  body_force: [0.0, -9.81]
  body_force_ramp: 0.5
  background_pressure: 9810.0
time:
  end: 3.0
output:
  directory: results/scenes/hydrostatic
  snapshot_interval: 0.5
  checkpoint_interval: 1.0
