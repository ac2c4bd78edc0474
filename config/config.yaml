# The campaign (see config/README.md): which campaigns run, at which scale, their cases and
# resolution ladders, and the MPI ranks and numba threads of each run. Validated against
# config/schema.yaml before anything runs.

# smoke: seconds-to-minutes plumbing check (CI); demo: the default, bounded on 2 cores;
# full: the full ladders (a cluster: workflow/profiles/slurm).
scale: demo

# How a run with ranks > 1 is started: "<mpi> -n <ranks> jetsph ...". auto: srun inside a
# SLURM allocation (the SLURM profile), mpiexec elsewhere. Runs with ranks = 1 start jetsph
# directly.
launcher:
  mpi: auto

campaigns:
  verification:
    type: verification
    enabled: true
    ranks: 1       # MPI ranks per run (a case may override)
    threads: 1     # numba threads per rank (a case may override)
    # Each case of jetsph.verify.cases.CASES with its resolution ladder per scale
    # (resolution = the case's own measure: particles across, per wavelength, ...).
    cases:
      poiseuille:             {smoke: [10, 20], demo: [10, 20, 40, 80], full: [10, 20, 40, 80]}
      couette:                {smoke: [10, 20], demo: [10, 20, 40, 80], full: [10, 20, 40, 80]}
      taylor_green:           {smoke: [25],     demo: [25, 50, 100],    full: [25, 50, 100]}
      hydrostatic:            {smoke: [10, 20], demo: [10, 20, 40],     full: [10, 20, 40]}
      laplace_ratio1:         {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      laplace_ratio1000:      {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      square_droplet_ratio1:  {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      square_droplet_ratio1000: {smoke: [40],   demo: [40],             full: [40]}
      kelvin_helmholtz:       {smoke: [32],     demo: [32, 64],         full: [32, 64, 128]}
      kelvin_helmholtz_stable: {smoke: [32],    demo: [32, 64],         full: [32, 64]}
      layer_at_rest:          {smoke: [40],     demo: [40],             full: [40]}
      cross_channel:          {smoke: [20],     demo: [20, 40],         full: [20, 40]}
      hagen_poiseuille:       {smoke: [20],     demo: [20, 40],         full: [20, 40, 80]}
      slice_plane_channel:    {smoke: [20],     demo: [20, 40],         full: [20, 40]}
      liquid_sheet_ratio1:    {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      liquid_sheet_ratio1000: {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      liquid_sheet_off:       {smoke: [40],     demo: [40],             full: [40]}
      radial_flux:            {smoke: [4],      demo: [4],              full: [4]}
      probe_advection:        {smoke: [32],     demo: [32],             full: [32, 64]}

  # Scene runs (the atomizer cases A-E join here): `jetsph run` of a scene's config with the
  # blocks of `set` merged over it and `resolution_key` (default scene.particles_across) set
  # from the ladder; an interrupted run continues from its latest checkpoint. Off here.
  scenes:
    type: scenes
    enabled: false
    cases:
      couette:
        scene: couette
        set: {time: {end: 0.5}, output: {checkpoint_interval: 0.05, snapshot_interval: 0.25}}
        smoke: [10]
        demo: [20]
        full: [40]
