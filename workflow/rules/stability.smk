"""Stability campaigns: each point of a map of two knobs is resolved into its own config,
run for its bounded budget and classified (jetsph.stability); the points are gathered into
one table and a heat map per map. An unstable point is a result, not a failed job."""


localrules:
    resolve_point,
    stability_table,
    figure_map,


rule resolve_point:
    conda:
        ENV
    output:
        PATHS["point_config"],
    params:
        point=point_block,
    log:
        log_path("resolve", "{campaign}/{map}/{point}"),
    script:
        "../scripts/resolve_point.py"


rule simulate_point:
    conda:
        ENV
    input:
        PATHS["point_config"],
    output:
        PATHS["point_row"],
    log:
        log_path("simulate", "{campaign}/{map}/{point}"),
    threads: lambda wc: CAMPAIGNS[wc.campaign]["threads"]
    script:
        "../scripts/simulate_point.py"


rule stability_table:
    conda:
        ENV
    input:
        point_rows,
    output:
        report(
            PATHS["stability_table"],
            caption="../report/stability_table.rst",
            category="{campaign}",
            subcategory="tables",
            labels={"table": "every point"},
        ),
    params:
        scale=SCALE,
    log:
        log_path("tables", "{campaign}_stability"),
    script:
        "../scripts/stability_table.py"


rule figure_map:
    conda:
        ENV
    input:
        point_rows,
    output:
        png=report(
            PATHS["map_figure"],
            caption="../report/map_figure.rst",
            category="{campaign}",
            subcategory="maps",
            labels={"map": "{map}"},
        ),
        pdf=PATHS["map_figure"].replace(".png", ".pdf"),
    log:
        log_path("figures", "{campaign}/{map}"),
    script:
        "../scripts/figure_map.py"
