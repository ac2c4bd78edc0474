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
  # The paper (the default; `make demo`): every case of the atomizer's case table
  # (src/jetsph/atomizer/cases.yaml: A-E, Table 2) at the scale (smoke, demo; full = the
  # table's `paper` scale, 20 and 10 um, 45 ms), each at its coarsest spacing and, where
  # `spacings` says all, at its second too (E: the paper's 20 and 10 um pair, scaled). Per
  # run: probes on both interfaces, spectra and f0/f1, delays and convective velocities, the
  # viscosity profile of a Cross liquid, snapshots; then Table 2, Table 3, the velocities,
  # case D's mean viscosity, E's convergence, figures named after the paper's (fig06_...).
  # A run reruns only when its own config changes, and continues from its checkpoint when
  # killed. Add a case: an entry under atomizer_cases (the keys of a cases.yaml entry).
  paper:
    type: paper
    enabled: true
    ranks: 1       # MPI ranks per run
    threads: 1     # numba threads per rank
    spacings: {smoke: coarsest, demo: all, full: all}
    skip: []       # cases of the table left out, e.g. [B, C]
    atomizer_cases: {}
    #   F:         # e.g. case C's gas at 80 m/s (the keys of a cases.yaml entry)
    #     pressure: 11.0e+5
    #     gas_density: 13.25
    #     gas_velocity: 80.0
    #     liquid: L1
    #     liquid_velocity: 0.8634
    #     coflow_velocity: 10.0
    #     spacings: [2.0e-5]
    set: {}        # config blocks merged over every run, e.g. {time: {end: 5.0e-6}}

  # The verification ladder: its own target, `make verify-campaign` (config/verification.yaml
  # switches it on and the paper off); `make verify` runs the same cases without Snakemake.
  verification:
    type: verification
    enabled: false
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
      # ratio 1000 (issue 14): 15 000 steps at 32, 30 000 at 64: no smoke rung
      kelvin_helmholtz_ratio1000: {smoke: [], demo: [32],             full: [32, 64]}
      layer_at_rest:          {smoke: [40],     demo: [40],             full: [40]}
      # the layer without artificial viscosity (issue 14): 1e5 steps, ~5 min at 20 across
      wall_gas_layer:         {smoke: [],       demo: [20],             full: [20, 40]}
      cross_channel:          {smoke: [20],     demo: [20, 40],         full: [20, 40]}
      hagen_poiseuille:       {smoke: [20],     demo: [20, 40],         full: [20, 40, 80]}
      slice_plane_channel:    {smoke: [20],     demo: [20, 40],         full: [20, 40]}
      liquid_sheet_ratio1:    {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      liquid_sheet_ratio1000: {smoke: [40],     demo: [40, 80],         full: [40, 80]}
      liquid_sheet_off:       {smoke: [40],     demo: [40],             full: [40]}
      radial_flux:            {smoke: [4],      demo: [4],              full: [4]}
      probe_advection:        {smoke: [32],     demo: [32],             full: [32, 64]}
      # air at 58 m/s in the 1.6 mm annulus (issue 14): ~1e5 steps at 32, no smoke rung
      air_poiseuille:         {smoke: [],       demo: [16, 32],         full: [16, 32]}
      air_couette:            {smoke: [],       demo: [16, 32],         full: [16, 32]}
      # the same air sheared without walls: the sheared particles' failure apart from a wall's
      air_shear_wave:         {smoke: [],       demo: [16, 32],         full: [16, 32]}
      # L1 in air at 58 m/s (issue 14): droplet 3000 steps at 96, channel 1e5 steps at 40
      droplet_in_stream:      {smoke: [],       demo: [96],             full: [96]}
      droplet_in_stream_own_range: {smoke: [],  demo: [96],             full: [96]}
      gas_over_liquid:        {smoke: [],       demo: [16],             full: [16, 40]}
      open_channel:           {smoke: [12],     demo: [12, 20],         full: [10, 20, 40]}
      # surface tension in motion (issue 14): minutes per rung; the ratio-1000 droplet
      # takes about 1e5 steps per period at R = 10 dx, so full scale only
      droplet_oscillation:    {smoke: [],       demo: [10],             full: [10, 20]}
      droplet_oscillation_ratio1000: {smoke: [], demo: [],              full: [10, 20]}
      capillary_wave:         {smoke: [16],     demo: [16, 32],         full: [16, 32, 64]}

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

  # The stability map (docs/stability.md): each point is one small liquid/gas scene with
  # knobs set, run for at most `steps` steps / `end` s and classified stable, or by its
  # failure and the detector that caught it. One heat map per map, one CSV of all points.
  # Off by default (the demo map alone took 10.4 min here, the smoke map 1.5 min); on, with
  # the others off, for one command:
  #   make stability [SCALE=smoke]
  #   snakemake --cores 2 --configfile config/config.yaml config/stability.yaml
  # (--config cannot switch it: Snakemake passes nested values as strings).
  stability:
    type: stability
    enabled: false
    threads: 1
    bases:
      kh:        # Kelvin-Helmholtz layer, 32 particles per wavelength (2048 particles)
        scene: shear_layer
        heavy_phase: upper
        set: {scene: {particles_across: 32}}
        steps: 3000
        end: 2.0
      layer:     # liquid under gas between walls, ratio 1000, 20 particles over the height
        scene: stratified_layer
        heavy_phase: liquid
        set: {scene: {particles_across: 20}}
        steps: 6000
        end: 1.0
      droplet:   # square droplet relaxing, ratio 1000, 24 across
        scene: square_droplet
        heavy_phase: liquid
        set: {scene: {particles_across: 24}}
        steps: 3000
        end: 2.0
      kh_air:    # Kelvin-Helmholtz at ratio 1000 (verify's kelvin_helmholtz_ratio1000): a
                 # liquid band under gas, lambda 1 mm, c_gas 300 m/s, one Tait stiffness,
                 # sigma 0.0716 N/m (sigma_c / 2 at dU = 30 m/s), p_back rho_g (30 m/s)^2 / 2
        scene: shear_layer
        heavy_phase: lower
        set:
          scene: {particles_across: 32, wavelength: 1.0e-3, velocity_difference: 30.0,
                  amplitude: 1.0e-3, layer_phase: lower, ambient_phase: upper}
          phases:
            - {name: upper, density: 1.0, viscosity: 1.0e-7, sound_speed: 300.0}
            - {name: lower, density: 1000.0, viscosity: 1.0e-4, sound_speed: 9.4868}
          physics:
            background_pressure: 450.0
            surface_tension: [{phases: [upper, lower], coefficient: 0.0716}]
        steps: 3000
        end: 1.0
      sheet:     # liquid sheet around the axis of the 2D slice, ratio 1000, 24 across
        scene: liquid_sheet
        heavy_phase: liquid
        set: {scene: {particles_across: 24}}
        steps: 3000
        end: 1.0
    knobs:       # values per scale (the knobs and their units: docs/stability.md)
      density_ratio:        {smoke: [1, 1000], demo: [1, 100, 1000], full: [1, 3, 10, 30, 100, 300, 1000]}
      weber:                {smoke: [0.1], demo: [0.1, 0.3, 25], full: [0.03, 0.1, 0.3, 1, 3, 25, 100]}
      sound_speed_factor:   {smoke: [1], demo: [0.1, 0.25, 1], full: [0.1, 0.25, 0.5, 1, 2]}
      background_pressure:  {smoke: [0], demo: [0, 0.02, 0.2], full: [0, 0.002, 0.02, 0.2, 1]}
      cfl:                  {smoke: [0.25], demo: [0.25, 1.0], full: [0.1, 0.25, 0.5, 1.0]}
      viscous_factor:       {smoke: [0.125], demo: [0.125, 0.25, 0.5], full: [0.0625, 0.125, 0.25, 0.5]}
      capillary_factor:     {smoke: [1.0], demo: [0.25, 0.5, 1.0], full: [0.125, 0.25, 0.5, 1.0]}
      viscosity_ratio:      {smoke: [0.001], demo: [0.001, 0.1, 1], full: [0.0001, 0.001, 0.01, 0.1, 1]}
      artificial_viscosity: {smoke: [0.2], demo: [0, 0.05, 0.2], full: [0, 0.05, 0.1, 0.2, 0.5]}
      resolution:           {smoke: [16], demo: [16, 24, 32], full: [16, 24, 32, 48, 64]}
      gas_speed:            {smoke: [60], demo: [30, 60, 80], full: [10, 20, 30, 45, 60, 70, 80]}
      regularisation:       {smoke: [auto], demo: [auto, none], full: [auto, none]}
      slice_corrections:    {smoke: [all], demo: [none, curvature, cylindrical_viscosity, radial_velocity, all], full: [none, curvature, cylindrical_viscosity, radial_velocity, all]}
    maps:        # pairs of knobs on a base; the other knobs at the base's values or `fixed`
      kh_ratio_weber:       {base: kh, knobs: [density_ratio, weber]}
      kh_sound_speed_cfl:   {base: kh, knobs: [sound_speed_factor, cfl]}
      kh_weber_capillary:   {base: kh, knobs: [weber, capillary_factor]}
      layer_ratio_viscosity: {base: layer, knobs: [density_ratio, artificial_viscosity]}
      layer_background_sound: {base: layer, knobs: [background_pressure, sound_speed_factor]}
      droplet_viscosity:    {base: droplet, knobs: [viscosity_ratio, viscous_factor]}
      sheet_slice_ratio:    {base: sheet, knobs: [slice_corrections, density_ratio]}
      # issue 14: the default's regularisation against the paper's method, alpha 0, over
      # the resolution (the gas between a wall and the liquid); the gas speed of a KH layer
      # at ratio 1000 over the resolution, under the default
      layer_regularisation_resolution: {base: layer, knobs: [regularisation, resolution],
                                        fixed: {artificial_viscosity: 0.0}}
      kh_air_speed_resolution: {base: kh_air, knobs: [gas_speed, resolution]}
