# Overlay for the verification campaign alone (make verify-campaign): every case of
# jetsph.verify.cases over its resolution ladder, charted accuracy against cost.
#   snakemake --cores 2 --configfile config/config.yaml config/verification.yaml [--config scale=smoke]
# Merged over config/config.yaml key by key: the verification campaign on, the paper off.
campaigns:
  paper: {enabled: false}
  verification: {enabled: true}
