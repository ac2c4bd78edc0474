"""Stage 2: one run. ranks > 1 starts it through the MPI launcher (config launcher.mpi;
auto: srun inside a SLURM allocation, mpiexec elsewhere); one rank runs jetsph directly. A rung that misses its
tolerance is a result (charted and tabled as FAIL), not a failed job: exit code 1 of
`jetsph verify` is accepted, bad input (2) and an unstable run (3) fail the job."""


rule simulate_verification:
    conda:
        ENV
    input:
        PATHS["run_config"],
    output:
        row=PATHS["run_row"],
    log:
        log_path("simulate", "{campaign}/{case}_n{resolution}"),
    threads: run_threads
    resources:
        **RUN_RESOURCES,
    shell:
        "workflow/scripts/launch {resources.tasks} '{resources.mpi}'"
        " jetsph verify --cases {wildcards.case} --ladder {wildcards.resolution}"
        " --threads {resources.cpus_per_task} --csv {output.row} > {log} 2>&1"
        " || [ $? -eq 1 ]"


rule simulate_scene:
    """A scene run (`jetsph run`) in the run's output directory. If that directory holds a
    checkpoint of this very config (an interrupted run), it continues from it (--restart);
    a changed config starts from t = 0."""
    conda:
        ENV
    input:
        PATHS["run_config"],
    output:
        PATHS["run_done"],
    params:
        directory=PATHS["run_output"],
        # a paper run's health stop is a result its tables report (where, why), not a failure
        on_stop=lambda wc: "result" if CAMPAIGNS[wc.campaign]["type"] == "paper" else "fail",
    log:
        log_path("simulate", "{campaign}/{case}_n{resolution}"),
    threads: run_threads
    priority: scene_priority
    resources:
        **RUN_RESOURCES,
        runtime=scene_runtime,
    shell:
        "workflow/scripts/run_scene {input} {params.directory} {output}"
        " {resources.tasks} '{resources.mpi}' {params.on_stop} > {log} 2>&1"
