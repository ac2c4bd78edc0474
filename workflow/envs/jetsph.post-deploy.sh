#!/usr/bin/env bash
# Run by Snakemake in the new conda environment, from the repository root.
set -euo pipefail
python -m pip install --no-deps -e .
