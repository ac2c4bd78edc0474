"""Stage 6: the HTML report. After a run, `snakemake --report results/report.html` gathers
the outputs flagged with report() in the figures and tables stages, with the captions of
workflow/report/ and the workflow description below. (It is not a rule: the report reads
Snakemake's own records of the finished jobs, so it is built by its own invocation.)"""


report: "../report/workflow.rst"
