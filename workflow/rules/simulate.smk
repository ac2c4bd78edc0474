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
    threads: lambda wc: run_block(wc)["ranks"] * run_block(wc)["threads"]
    resources:
        tasks=lambda wc: run_block(wc)["ranks"],
        cpus_per_task=lambda wc: run_block(wc)["threads"],
        mpi=mpi_launcher,
    shell:
        "workflow/scripts/launch {resources.tasks} '{resources.mpi}'"
        " jetsph verify --cases {wildcards.case} --ladder {wildcards.resolution}"
        " --threads {resources.cpus_per_task} --csv {output.row} > {log} 2>&1"
        " || [ $? -eq 1 ]"
