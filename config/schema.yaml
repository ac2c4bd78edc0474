$schema: "https://json-schema.org/draft/2020-12/schema"
description: the campaign config (config/config.yaml); see config/README.md
type: object
additionalProperties: false
required: [scale, campaigns]
properties:
  scale:
    description: which ladder of every case runs
    type: string
    enum: [smoke, demo, full]
  launcher:
    type: object
    additionalProperties: false
    default: {mpi: auto}
    properties:
      mpi:
        description: >-
          MPI launcher for runs with ranks > 1, used as '<mpi> -n <ranks> jetsph ...';
          auto - srun inside a SLURM allocation, mpiexec elsewhere
        type: string
        minLength: 1
        default: auto
  campaigns:
    description: campaign name -> its block
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_-]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [type]
      # verification and scenes campaigns list cases; a stability campaign bases, knobs, maps;
      # a paper campaign needs nothing (its cases are the atomizer's case table)
      if: {properties: {type: {const: stability}}}
      then: {required: [bases, knobs, maps]}
      else:
        if: {properties: {type: {const: paper}}}
        then: {}
        else: {required: [cases]}
      properties:
        type:
          description: >-
            what a run of this campaign is - verification (a case of jetsph verify),
            scenes (jetsph run of a scene config; restarts from its checkpoints) or
            stability (one bounded run per point of a map of knobs, classified stable or
            by the failure and its detector; docs/stability.md) or paper (the atomizer's
            case table A-E at the scale, analysed into the paper's tables and figures)
          type: string
          enum: [verification, scenes, stability, paper]
        atomizer_cases:
          description: >-
            (paper) case name -> an entry of the atomizer case table
            (src/jetsph/atomizer/cases.yaml, same keys): a new name adds a case, a name of
            the table is merged over that case key by key
          type: object
          propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
          additionalProperties: {type: object}
          default: {}
        skip:
          description: (paper) cases of the table left out of the campaign
          type: array
          uniqueItems: true
          items: {type: string}
          default: []
        spacings:
          description: >-
            (paper) per scale, which spacings of each case run - coarsest (one run per
            case) or all (also the second spacing of a case with two, E's 20 and 10 um)
          type: object
          additionalProperties: false
          properties:
            smoke: {$ref: "#/$defs/spacings"}
            demo: {$ref: "#/$defs/spacings"}
            full: {$ref: "#/$defs/spacings"}
          default: {}
        enabled: {type: boolean, default: true}
        ranks: {description: MPI ranks per run, type: integer, minimum: 1, default: 1}
        threads: {description: numba threads per rank, type: integer, minimum: 1, default: 1}
        bases:
          description: (stability) base name -> a small scene and its step and time budget
          type: object
          minProperties: 1
          additionalProperties:
            type: object
            additionalProperties: false
            required: [scene, steps, end]
            properties:
              scene: {description: a built-in scene name or a run config file, type: string, minLength: 1}
              heavy_phase: {description: the reference (liquid) phase; default the first, type: string}
              set:
                description: config blocks merged over the scene's config (a phases list replaces the scene's)
                type: object
                additionalProperties: {type: [object, array]}
              steps: {description: step budget of a point, type: integer, minimum: 1}
              end: {description: simulated-time budget of a point in s, type: number, exclusiveMinimum: 0}
        knobs:
          description: >-
            (stability) knob name -> its values per scale (the knobs:
            jetsph.stability.knobs.KNOBS, docs/stability.md)
          type: object
          minProperties: 1
          additionalProperties:
            type: object
            additionalProperties: false
            required: [smoke, demo, full]
            properties:
              smoke: {$ref: "#/$defs/values"}
              demo: {$ref: "#/$defs/values"}
              full: {$ref: "#/$defs/values"}
        maps:
          description: (stability) map name -> its base, its two knobs and fixed knob values
          type: object
          minProperties: 1
          propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
          additionalProperties:
            type: object
            additionalProperties: false
            required: [base, knobs]
            properties:
              base: {type: string}
              knobs: {type: array, minItems: 2, maxItems: 2, items: {type: string}}
              fixed: {type: object}
        set:
          description: (paper) config blocks merged over every run's config
          type: object
          additionalProperties: {type: object}
          default: {}
        cases:
          description: case name -> its resolution ladder per scale
          type: object
          minProperties: 1
          additionalProperties:
            type: object
            additionalProperties: false
            required: [smoke, demo, full]
            properties:
              smoke: {$ref: "#/$defs/ladder"}
              demo: {$ref: "#/$defs/ladder"}
              full: {$ref: "#/$defs/ladder"}
              scene:
                description: (scenes) a built-in scene name or a run config file
                type: string
                minLength: 1
              set:
                description: (scenes) config blocks merged over the scene's config
                type: object
                additionalProperties: {type: object}
              resolution_key:
                description: (scenes) the config key the ladder sets, block.key
                type: string
                pattern: "^[a-z_]+\\.[a-z_]+$"
                default: scene.particles_across
              ranks: {description: overrides the campaign's ranks, type: integer, minimum: 1}
              threads: {description: overrides the campaign's threads, type: integer, minimum: 1}
$defs:
  spacings:
    description: which spacings of a case run at this scale
    type: string
    enum: [coarsest, all]
  values:
    description: knob values of one scale, numbers or names, no repeats (may be empty)
    type: array
    uniqueItems: true
    items: {type: [number, string]}
  ladder:
    description: resolutions of one scale, each an integer >= 1, no repeats (may be empty)
    type: array
    uniqueItems: true
    items: {type: integer, minimum: 1}
