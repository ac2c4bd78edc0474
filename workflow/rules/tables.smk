"""Stage 5: one CSV of every run of the campaign and one summary line per case."""


localrules:
    tables,


rule tables:
    conda:
        ENV
    input:
        case_tables,
    output:
        runs=report(
            PATHS["campaign_table"],
            caption="../report/campaign_table.rst",
            category="{campaign}",
            subcategory="tables",
            labels={"table": "every run"},
        ),
        summary=report(
            PATHS["summary_table"],
            caption="../report/summary_table.rst",
            category="{campaign}",
            subcategory="tables",
            labels={"table": "one line per case"},
        ),
    params:
        scale=SCALE,
    log:
        log_path("tables"),
    script:
        "../scripts/tables.py"
