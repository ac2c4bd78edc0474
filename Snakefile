# The campaign: `snakemake --cores 2` runs the default campaign of config/config.yaml with
# the local profile (profiles/ -> workflow/profiles/default). The rules live in workflow/;
# the default target has to be defined here (Snakemake ignores it in an included file).
include: "workflow/Snakefile"


rule all:
    input:
        campaign_targets(),
    default_target: True
