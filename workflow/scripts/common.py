"""What the workflow's scripts share: logging into the rule's log file."""

import logging


def log_to(snakemake) -> logging.Logger:
    """Send the package's and the script's log records to the job's log file."""
    logging.basicConfig(
        filename=snakemake.log[0],
        level=logging.INFO,
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
        force=True,
    )
    return logging.getLogger(f"workflow.{snakemake.rule}")
