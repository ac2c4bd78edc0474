# The local profile: `snakemake --cores 2` at the repository root uses it (Snakemake picks
# workflow/profiles/default on its own; --workflow-profile none switches it off).
cores: 2
printshellcmds: true
rerun-incomplete: true   # a killed campaign: the interrupted jobs rerun, finished ones stay
keep-going: true         # one failed run does not stop the others
show-failed-logs: true
# A job reruns when its inputs (by content: Snakemake checksums small files), its params
# (each run's own config block) or its set of inputs change; not when a script is edited
# (use --forcerun RULE then), so editing a figure script never reruns a simulation.
rerun-triggers: [mtime, params, input]
