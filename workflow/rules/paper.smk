"""The paper campaign (type paper): the atomizer case table (src/jetsph/atomizer/cases.yaml,
with the campaign's own `cases` merged over it) at the configured scale, one run per case and
spacing (resolve_run and simulate_scene of the other stages: a killed run continues from its
checkpoint, a run reruns only when its own config changes); per run the spectra and delays of
the probe pairs on both interfaces, the viscosity profile of a Cross liquid and the figures
named after the paper figure they answer; then the tables, the convergence of the cases with
two spacings, the campaign figures and the report (jetsph.atomizer.campaign holds the logic)."""

import functools

from jetsph.atomizer import campaign as paper_campaign
from jetsph.config import ConfigError

PAPER = "results/{campaign}/analysis/{case}/n{resolution}"
PAPER_FIGURE = "results/{campaign}/figures/fig{number}_{kind}_{case}_n{resolution}.png"
PAPER_PATHS = {
    "spectra": f"{PAPER}/spectra.csv",
    "delays": f"{PAPER}/delays.csv",
    "profile": f"{PAPER}/profile_viscosity.csv",
    "convergence": "results/{campaign}/convergence/{case}.csv",
    "tables": "results/{campaign}/tables",
    "fig_domain": "results/{campaign}/figures/fig05_domain.png",
    "fig_cross": "results/{campaign}/figures/fig02_cross_curve.png",
    "fig_viscosity": "results/{campaign}/figures/fig17_viscosity.png",
    "fig_cost": "results/{campaign}/figures/convergence_cost.png",
}
PAPER_TABLES = ("table2", "table3", "velocities", "viscosity", "convergence", "runs")


wildcard_constraints:
    number="[0-9]{2}",
    kind="liquid|csd|shear_rate|viscosity|series",


@functools.cache
def paper_table(campaign):
    """The case table of a paper campaign (cases.yaml with the config's cases over it)."""
    try:
        return paper_campaign.campaign_table(CAMPAIGNS[campaign])
    except ConfigError as exc:
        raise WorkflowError(f"config: {exc}") from None


@functools.cache
def paper_runs(campaign):
    """{(case, resolution): atomizer.cases.Case} of a paper campaign at this scale."""
    try:
        runs = paper_campaign.campaign_runs(CAMPAIGNS[campaign], SCALE, paper_table(campaign))
    except ConfigError as exc:
        raise WorkflowError(f"config: {exc}") from None
    return {(r.name, str(paper_campaign.resolution(r.spacing))): r for r in runs}


def paper_run(wildcards):
    return paper_runs(wildcards.campaign)[(wildcards.case, wildcards.resolution)]


def paper_run_block(wildcards):
    """A paper run's whole config (the resolve rule's params: it reruns when this changes)."""
    block = CAMPAIGNS[wildcards.campaign]
    directory = PATHS["run_output"].format(**wildcards)
    return {
        "campaign": wildcards.campaign, "type": "paper", "case": wildcards.case,
        "resolution": int(wildcards.resolution), "ranks": block["ranks"],
        "threads": block["threads"],
        "config": paper_campaign.run_config(
            paper_run(wildcards), directory, block.get("set"), block["threads"]
        ),
    }


@functools.cache
def _paper_walltime(campaign, case, resolution):
    block = CAMPAIGNS[campaign]
    run = paper_runs(campaign)[(case, resolution)]
    end = paper_campaign.run_config(run, "x", block.get("set"), 1)["time"]["end"]
    return paper_campaign.walltime_minutes(run, end, block["ranks"], block["threads"])


def paper_walltime(wildcards):
    """Minutes of a paper run's cluster job, from its estimated cost (campaign.walltime_minutes)."""
    return _paper_walltime(wildcards.campaign, wildcards.case, wildcards.resolution)


def paper_keys(campaign, case=None):
    """(case, resolution) of every run of the campaign (or of one case), coarsest first."""
    keys = [k for k in paper_runs(campaign) if case is None or k[0] == case]
    return sorted(keys, key=lambda k: (list(paper_table(campaign)["cases"]).index(k[0]),
                                       -int(k[1])))


def paper_path(key, campaign, case, resolution, **extra):
    return PAPER_PATHS[key].format(campaign=campaign, case=case, resolution=resolution, **extra)


def paper_run_figures(campaign, case, resolution):
    """The figure files of one run: the paper figure numbers from its case (campaign.figures);
    a Cross liquid's close-up (Fig. 12) as two figures, shear rate and viscosity."""
    run = paper_runs(campaign)[(case, resolution)]
    found = []
    for kind, number in paper_campaign.figures(run).items():
        kinds = ("shear_rate", "viscosity") if kind == "closeup" else (kind,)
        found += [
            PAPER_FIGURE.format(campaign=campaign, number=f"{number:02d}", kind=k, case=case,
                                resolution=resolution)
            for k in kinds
        ]
    return found


def paper_multi(campaign):
    """The cases with more than one run (the convergence of E at its two resolutions)."""
    counts = {}
    for case, _ in paper_keys(campaign):
        counts[case] = counts.get(case, 0) + 1
    return [case for case, n in counts.items() if n > 1]


def paper_cross_runs(campaign):
    return [k for k in paper_keys(campaign) if paper_campaign.is_cross(paper_runs(campaign)[k])]


def paper_inputs(wildcards):
    """What the tables and campaign figures read: every run's analysis and done file, and
    the convergence of each case with two spacings."""
    c = wildcards.campaign
    keys = paper_keys(c)
    return {
        "done": [PATHS["run_done"].format(campaign=c, case=k[0], resolution=k[1]) for k in keys],
        "spectra": [paper_path("spectra", c, *k) for k in keys],
        "delays": [paper_path("delays", c, *k) for k in keys],
        "profiles": [paper_path("profile", c, *k) for k in paper_cross_runs(c)],
        "convergence": [paper_path("convergence", c, case, 0) for case in paper_multi(c)],
    }


def paper_convergence_inputs(campaign, case):
    """The analyses of the two finest runs of `case` (spectra; profiles of a Cross liquid)."""
    found = []
    for key in paper_keys(campaign, case)[-2:]:
        found.append(paper_path("spectra", campaign, *key))
        if key in paper_cross_runs(campaign):
            found.append(paper_path("profile", campaign, *key))
    return found


def paper_targets(campaign):
    targets = []
    for case, resolution in paper_keys(campaign):
        targets += paper_run_figures(campaign, case, resolution)
    targets += [f"{paper_path('tables', campaign, '', 0)}/{name}.csv" for name in PAPER_TABLES]
    targets.append(f"{paper_path('tables', campaign, '', 0)}/tables.html")
    targets += [paper_path(k, campaign, "", 0) for k in ("fig_domain", "fig_viscosity", "fig_cost")]
    if paper_cross_runs(campaign):
        targets.append(paper_path("fig_cross", campaign, "", 0))
    return targets


def paper_window(run):
    """The close-up of Figs. 12 and 18: from the back of the liquid duct's exit to the
    probes' end (3.5 mm), a liquid diameter and a half either side of the axis."""
    d = run.geometry.liquid_diameter
    x1 = min(3.5e-3, run.geometry.x_out)
    return " ".join(f"{v:.6f}" for v in (-0.5 * d, x1, -1.5 * d, 1.5 * d))


def run_output(wildcards):
    return PATHS["run_output"].format(**wildcards)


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
        directory=PAPER,
    log:
        log_path("analyse", "{campaign}/{case}_n{resolution}_spectra"),
    shell:
        "jetsph analyse spectra {params.output}/probes.h5 --pairs {params.pairs}"
        " --out {params.directory} > {log} 2>&1"


rule paper_csd:
    """The spectra's figure under the paper figure's name (Figs. 8-10, 13, 15, 16)."""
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
