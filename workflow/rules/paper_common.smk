"""The paper campaign's run table, paths and the functions its rules call (the rules are in
paper.smk; the logic is jetsph.atomizer.campaign)."""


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
