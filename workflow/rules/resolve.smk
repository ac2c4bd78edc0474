"""Stage 1: each run's full config, written to its own file (the simulate rule's input)."""


localrules:
    resolve_run,


rule resolve_run:
    conda:
        ENV
    output:
        PATHS["run_config"],
    params:
        run=run_block,
    # the run's own priority: a priority is not inherited, and the scheduler would start
    # the first resolved run, not the costliest
    priority: scene_priority
    log:
        log_path("resolve", "{campaign}/{case}_n{resolution}"),
    script:
        "../scripts/resolve_run.py"
