# Overlay for the stability map alone (make stability, docs/stability.md):
#   snakemake --cores 2 --configfile config/config.yaml config/stability.yaml [--config scale=smoke]
# Merged over config/config.yaml key by key: the stability campaign on, the others off.
campaigns:
  paper: {enabled: false}
  verification: {enabled: false}
  stability: {enabled: true}
