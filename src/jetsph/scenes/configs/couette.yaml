# Plane Couette start-up (Morris, Fox & Zhu 1997): upper wall at 2.5e-5 m/s, L = 1 mm.
name: couette
scene:
  type: couette
  width: 1.0e-3
  particles_across: 40
  length_particles: 12
  wall_velocity: 2.5e-5
phases:
  - name: water
    density: 1000.0
    viscosity: 1.0e-3
    sound_speed: 1.0e-2
time:
  end: 1.0
output:
  directory: results/scenes/couette
  snapshot_interval: 0.1
  checkpoint_interval: 0.25
