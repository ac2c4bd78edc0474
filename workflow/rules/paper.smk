"""The paper campaign (type paper): the atomizer case table (src/jetsph/atomizer/cases.yaml,
with the campaign's own atomizer_cases merged over it) at the configured scale, one run per
case and spacing (resolve_run and simulate_scene of the other stages: a killed run continues
from its checkpoint, a run reruns only when its own config changes); per run the spectra and
delays of the probe pairs on both interfaces, the viscosity profile of a Cross liquid and the
figures named after the paper figure they answer; then the tables, the convergence of the
cases with two spacings, the campaign figures and the report."""


localrules:
    paper_spectra,
    paper_csd,
    paper_delays,
    paper_liquid,
    paper_closeup,
    paper_series,
    paper_convergence,
    paper_domain,
    paper_cross_curve,
    paper_tables,
    paper_figures,


rule paper_spectra:
    """FT/CSD of the case's probe pairs on both interfaces, f0 and f1 or "no clear peak";
    the figure of the first pair's signals and every pair's |CSD|."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        table=PAPER_PATHS["spectra"],
        png=f"{PAPER}/csd.png",
    params:
        output=run_output,
        pairs=lambda wc: paper_campaign.pairs_argument(paper_campaign.probe_pairs(paper_run(wc))),
        # the paper's frequencies (0.25-2.7 kHz) and 20 bins of the record at least
        plot_f_max=lambda wc: max(5000.0, 20.0 / paper_run_block(wc)["config"]["time"]["end"]),
        directory=PAPER,
    log:
        log_path("analyse", "{campaign}/{case}_n{resolution}_spectra"),
    shell:
        "jetsph analyse spectra {params.output}/probes.h5 --pairs {params.pairs}"
        " --title 'case {wildcards.case}, {wildcards.resolution} um'"
        " --plot-f-max {params.plot_f_max}"
        " --out {params.directory} > {log} 2>&1"


rule paper_csd:
    """The spectra's figure under the paper figure's name (Figs. 8-10, 13, 15, 16)."""
    conda:
        ENV
    input:
        f"{PAPER}/csd.png",
    output:
        report(
            PAPER_FIGURE.replace("{kind}", "csd"),
            caption="../report/paper_csd.rst",
            category="{campaign}",
            subcategory="probe signals and CSD",
            labels={"case": "{case}", "spacing": "{resolution} um", "paper": "Fig. {number}"},
        ),
    log:
        log_path("figures", "{campaign}/{case}_n{resolution}_fig{number}_csd"),
    shell:
        "cp {input} {output} 2> {log}"


rule paper_delays:
    """Cross-correlation delays of the pairs, convective velocities, the Dimotakis velocity."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        PAPER_PATHS["delays"],
    params:
        output=run_output,
        pairs=lambda wc: paper_campaign.pairs_argument(paper_campaign.probe_pairs(paper_run(wc))),
        dimotakis=lambda wc: " ".join(map(str, paper_campaign.dimotakis_inputs(paper_run(wc)))),
        directory=PAPER,
    log:
        log_path("analyse", "{campaign}/{case}_n{resolution}_delays"),
    shell:
        "jetsph analyse delays {params.output}/probes.h5 --pairs {params.pairs}"
        " --dimotakis {params.dimotakis} --out {params.directory} > {log} 2>&1"


rule paper_profile:
    """A Cross liquid's viscosity against x (Fig. 17): the liquid in |y| < D_l/2 over
    0 < x < 6 mm, averaged over the later half of the snapshots (the start-up left out)."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        PAPER_PATHS["profile"],
    params:
        output=run_output,
        band=lambda wc: paper_campaign.viscosity_band(paper_run(wc)),
        directory=PAPER,
    log:
        log_path("analyse", "{campaign}/{case}_n{resolution}_profile"),
    shell:
        "jetsph analyse profile $(workflow/scripts/later_snapshots {params.output})"
        " --field viscosity --phase 0 --half-width {params.band[half_width]}"
        " --x-range {params.band[x_lo]} {params.band[x_hi]} --out {params.directory} > {log} 2>&1"


rule paper_liquid:
    """The liquid at the end of the run (Figs. 6, 11, 14)."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        report(
            PAPER_FIGURE.replace("{kind}", "liquid"),
            caption="../report/paper_liquid.rst",
            category="{campaign}",
            subcategory="liquid snapshots",
            labels={"case": "{case}", "spacing": "{resolution} um", "paper": "Fig. {number}"},
        ),
    params:
        output=run_output,
        scratch=f"{PAPER}/liquid",
    log:
        log_path("figures", "{campaign}/{case}_n{resolution}_fig{number}_liquid"),
    shell:
        "last=$(ls {params.output}/snapshot_*.h5 | sort | tail -n 1);"
        " jetsph analyse snapshot $last --color phase --out {params.scratch} > {log} 2>&1"
        " && cp {params.scratch}/$(basename $last .h5)_phase.png {output}"


rule paper_closeup:
    """Shear rate or viscosity at the nozzle exit at the end of the run (Fig. 12)."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        report(
            PAPER_FIGURE,
            caption="../report/paper_closeup.rst",
            category="{campaign}",
            subcategory="shear rate and viscosity close-ups",
            labels={"case": "{case}", "spacing": "{resolution} um", "field": "{kind}"},
        ),
    wildcard_constraints:
        kind="shear_rate|viscosity",
    params:
        output=run_output,
        window=lambda wc: paper_window(paper_run(wc)),
        scratch=f"{PAPER}/closeup",
    log:
        log_path("figures", "{campaign}/{case}_n{resolution}_fig{number}_{kind}"),
    shell:
        "last=$(ls {params.output}/snapshot_*.h5 | sort | tail -n 1);"
        " jetsph analyse snapshot $last --color {wildcards.kind} --window {params.window}"
        " --out {params.scratch} > {log} 2>&1"
        " && cp {params.scratch}/$(basename $last .h5)_{wildcards.kind}.png {output}"


rule paper_series:
    """The last eight snapshots at the nozzle exit in time order (Fig. 18: 100 us apart)."""
    conda:
        ENV
    input:
        PATHS["run_done"],
    output:
        report(
            PAPER_FIGURE.replace("{kind}", "series"),
            caption="../report/paper_series.rst",
            category="{campaign}",
            subcategory="time series",
            labels={"case": "{case}", "spacing": "{resolution} um", "paper": "Fig. {number}"},
        ),
    params:
        output=run_output,
        window=lambda wc: paper_window(paper_run(wc)),
        scratch=f"{PAPER}/series",
    log:
        log_path("figures", "{campaign}/{case}_n{resolution}_fig{number}_series"),
    shell:
        "jetsph analyse series $(ls {params.output}/snapshot_*.h5 | sort | tail -n 8)"
        " --window {params.window} --out {params.scratch} > {log} 2>&1"
        " && cp {params.scratch}/series.png {output}"


rule paper_convergence:
    """A case at two spacings (E: the paper's 20 and 10 um): the relative difference of f0 of
    each pair and of the viscosity profile, finest against the next coarser."""
    conda:
        ENV
    input:
        lambda wc: paper_convergence_inputs(wc.campaign, wc.case),
    output:
        PAPER_PATHS["convergence"],
    params:
        finest=lambda wc: PAPER.format(campaign=wc.campaign, case=wc.case,
                                       resolution=paper_keys(wc.campaign, wc.case)[-1][1]),
        coarser=lambda wc: PAPER.format(campaign=wc.campaign, case=wc.case,
                                        resolution=paper_keys(wc.campaign, wc.case)[-2][1]),
    log:
        log_path("analyse", "{campaign}/{case}_convergence"),
    shell:
        "jetsph analyse convergence {params.finest} {params.coarser} --out {output} > {log} 2>&1"


rule paper_domain:
    """The domain with walls, inlets, outlet and probes at the first run's spacing (Fig. 5)."""
    conda:
        ENV
    input:
        lambda wc: PATHS["run_config"].format(
            campaign=wc.campaign, case=paper_keys(wc.campaign)[0][0],
            resolution=paper_keys(wc.campaign)[0][1],
        ),
    output:
        report(
            PAPER_PATHS["fig_domain"],
            caption="../report/paper_domain.rst",
            category="{campaign}",
            subcategory="set-up",
            labels={"figure": "domain", "paper": "Fig. 5"},
        ),
    params:
        scratch="results/{campaign}/analysis/domain",
    log:
        log_path("figures", "{campaign}/fig05_domain"),
    shell:
        "jetsph analyse domain {input} --out {params.scratch} > {log} 2>&1"
        " && cp {params.scratch}/domain.png {output}"


rule paper_cross_curve:
    """Viscosity against shear rate of the first Cross liquid of the runs (Fig. 2: L2)."""
    conda:
        ENV
    output:
        report(
            PAPER_PATHS["fig_cross"],
            caption="../report/paper_cross.rst",
            category="{campaign}",
            subcategory="set-up",
            labels={"figure": "Cross curve", "paper": "Fig. 2"},
        ),
    params:
        cross=lambda wc: paper_runs(wc.campaign)[paper_cross_runs(wc.campaign)[0]].liquid["cross"],
        scratch="results/{campaign}/analysis/cross_curve",
    log:
        log_path("figures", "{campaign}/fig02_cross_curve"),
    shell:
        "jetsph analyse cross-curve --mu0 {params.cross[mu0]} --mu-inf {params.cross[mu_inf]}"
        " --tau {params.cross[tau]} --m {params.cross[m]} --out {params.scratch} > {log} 2>&1"
        " && cp {params.scratch}/cross_curve.png {output}"


rule paper_tables:
    """Table 2, Table 3, the convective velocities, the mean viscosity, the convergence and
    the runs' costs: one CSV each and every one rendered, ours beside the paper's."""
    conda:
        ENV
    input:
        unpack(paper_inputs),
    output:
        **{
            name: report(
                f"{PAPER_PATHS['tables']}/{name}.csv",
                caption="../report/paper_table.rst",
                category="{campaign}",
                subcategory="tables (CSV)",
                labels={"table": name},
            )
            for name in PAPER_TABLES
        },
        html=report(
            f"{PAPER_PATHS['tables']}/tables.html",
            caption="../report/paper_tables.rst",
            category="{campaign}",
            subcategory="tables",
            labels={"table": "every table, ours beside the paper's"},
        ),
    params:
        block=lambda wc: CAMPAIGNS[wc.campaign],
        scale=SCALE,
        runs=lambda wc: paper_keys(wc.campaign),
        outputs=lambda wc: [
            PATHS["run_output"].format(campaign=wc.campaign, case=k[0], resolution=k[1])
            for k in paper_keys(wc.campaign)
        ],
        multi=lambda wc: paper_multi(wc.campaign),
    log:
        log_path("tables", "{campaign}_paper"),
    script:
        "../scripts/paper_tables.py"


rule paper_figures:
    """Viscosity against x of every Cross run (Fig. 17) and the accuracy-versus-cost chart of
    the paper's observables (f0, convective velocity against particle-steps and CPU s)."""
    conda:
        ENV
    input:
        profiles=lambda wc: paper_inputs(wc)["profiles"],
        runs=f"{PAPER_PATHS['tables']}/runs.csv",
    output:
        viscosity=report(
            PAPER_PATHS["fig_viscosity"],
            caption="../report/paper_viscosity.rst",
            category="{campaign}",
            subcategory="viscosity and convergence",
            labels={"figure": "viscosity against x", "paper": "Fig. 17"},
        ),
        cost=report(
            PAPER_PATHS["fig_cost"],
            caption="../report/paper_cost.rst",
            category="{campaign}",
            subcategory="viscosity and convergence",
            labels={"figure": "accuracy against cost", "paper": "Figs. 15-17"},
        ),
    params:
        cross_runs=lambda wc: paper_cross_runs(wc.campaign),
    log:
        log_path("figures", "{campaign}_paper"),
    script:
        "../scripts/paper_figures.py"
