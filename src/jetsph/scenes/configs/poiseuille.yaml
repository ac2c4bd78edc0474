# Plane Poiseuille start-up (Morris, Fox & Zhu 1997): L = 1 mm, nu = 1e-6 m^2/s, F = 2e-4 m/s^2,
# steady centreline velocity F L^2 / (8 nu) = 2.5e-5 m/s, reached after about L^2/nu = 1 s.
name: poiseuille
scene:
  type: poiseuille
  width: 1.0e-3        # m
  particles_across: 40
  length_particles: 12
phases:
  - name: water
    density: 1000.0
    viscosity: 1.0e-3
    sound_speed: 1.0e-2  # 400 x u_max: the time step is viscous-limited anyway
physics:
  body_force: [2.0e-4, 0.0]
time:
  end: 1.0
output:
  directory: results/scenes/poiseuille
  snapshot_interval: 0.1
  checkpoint_interval: 0.25
