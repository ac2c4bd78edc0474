# Plane channel with an inflow and an outflow (docs/numerics.md, "Open boundaries"): water in a
# 1 mm channel 4 mm long, mean velocity 1 cm/s (Re = 10), parabolic inflow, outlet at p = 0;
# steady pressure drop 12 mu U L / H^2 = 0.48 Pa. The run lasts one flow-through time L/U.
name: open_channel
scene:
  type: open_channel
  width: 1.0e-3         # m
  length: 4.0e-3        # m
  particles_across: 40
  inflow:
    profile: parabolic
    mean_velocity: 1.0e-2  # m/s
  outflow:
    pressure: 0.0       # Pa
phases:
  - name: water
    density: 1000.0
    viscosity: 1.0e-3
    sound_speed: 0.2    # 13 x the centreline velocity 1.5 U: Mach 0.075
time:
  end: 0.4
output:
  directory: results/scenes/open_channel
  snapshot_interval: 0.04
  checkpoint_interval: 0.1
