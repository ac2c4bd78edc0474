"""Stage 3: a case's ladder as one table, with the observed order between rungs."""


localrules:
    analyse_case,


rule analyse_case:
    conda:
        ENV
    input:
        case_rows,
    output:
        PATHS["case_table"],
    log:
        log_path("analyse", "{campaign}/{case}"),
    script:
        "../scripts/analyse_case.py"
