# SLURM: snakemake --profile workflow/profiles/slurm (needs the workflow extra:
# snakemake-executor-plugin-slurm). Replace the account and partition placeholders.
executor: slurm
jobs: 100
latency-wait: 60
printshellcmds: true
rerun-incomplete: true
keep-going: true
rerun-triggers: [mtime, params, input]
# MPI runs (ranks > 1) are submitted with --ntasks=<ranks> --cpus-per-task=<threads> and
# start as "srun -n <ranks> jetsph ..." inside their allocation (launcher.mpi: auto).
default-resources:
  slurm_account: "YOUR_ACCOUNT"
  slurm_partition: "YOUR_PARTITION"
  runtime: 60          # minutes per job
  mem_mb: 4000
set-resources:
  simulate_verification:
    runtime: 240
# The resolve, analyse, figure and table jobs are small: they run on the submitting node
# (localrules in workflow/rules/*.smk); only simulate jobs are submitted.
