"""Stage 4: per case, error against wall time (log-log) with the observed orders; one
summary chart of every case (error / tolerance against wall time)."""


localrules:
    figure_case,
    figure_summary,


rule figure_case:
    conda:
        ENV
    input:
        PATHS["case_table"],
    output:
        png=report(
            PATHS["case_figure"],
            caption="../report/case_figure.rst",
            category="{campaign}",
            subcategory="cases",
            labels={"case": "{case}", "figure": "error against wall time"},
        ),
        pdf=PATHS["case_figure"].replace(".png", ".pdf"),
    log:
        log_path("figures", "{campaign}/{case}"),
    script:
        "../scripts/figure_case.py"


rule figure_summary:
    conda:
        ENV
    input:
        case_tables,
    output:
        png=report(
            PATHS["summary_figure"],
            caption="../report/summary_figure.rst",
            category="{campaign}",
            subcategory="summary",
            labels={"figure": "accuracy against cost, every case"},
        ),
        pdf=PATHS["summary_figure"].replace(".png", ".pdf"),
    log:
        log_path("figures", "{campaign}/summary"),
    script:
        "../scripts/figure_summary.py"
