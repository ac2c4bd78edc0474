"""The analysis end to end on a real run: an interface pattern advected at 1 m/s past a row
of probes (verify/probe_advection.py) gives back its frequency U / L and its velocity, from
the package functions and from the `jetsph analyse` command chain; figures are written."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from jetsph.cli import main
from jetsph.scenes import simulation
from jetsph.verify.cases import case_config
from jetsph.verify.probe_advection import advection_config, advection_error


@pytest.fixture(scope="module")
def advected(tmp_path_factory) -> dict:
    """One run of the advected pattern at 16 particles per wavelength (the verification
    suite runs 32 and 64), read by both tests."""
    config = advection_config(case_config, 16, tmp_path_factory.mktemp("advection") / "run")
    config["output"]["snapshot_interval"] = 3.0
    simulation(config).run()
    return config


def test_probes_of_an_advected_pattern_give_its_frequency_and_velocity(advected):
    row = advection_error(advected)
    print(f"\nadvected pattern, 16 per wavelength: {row}")
    assert row["error"] < 0.02


def test_the_analyse_commands_chain_on_a_run(advected, tmp_path):
    run = Path(advected["output"]["directory"])
    probes, out = run / "probes.h5", tmp_path / "analysis"
    assert main(["-q", "analyse", "spectra", str(probes), "--pairs", "P0:P4", "--pad", "4",
                 "--out", str(out)]) == 0  # fmt: skip
    assert main(["-q", "analyse", "delays", str(probes), "--pairs", "P0:P4",
                 "--out", str(out)]) == 0  # fmt: skip
    snapshot = sorted(run.glob("snapshot_*.h5"))[-1]
    assert main(["-q", "analyse", "snapshot", str(snapshot), "--color", "phase",
                 "--out", str(out)]) == 0  # fmt: skip
    with open(out / "spectra.csv") as f:
        (spectra,) = list(csv.DictReader(f))
    with open(out / "delays.csv") as f:
        (delays,) = list(csv.DictReader(f))
    print(f"\nspectra.csv: {spectra}\ndelays.csv: {delays}")
    assert float(spectra["f0"]) == pytest.approx(1.0, rel=0.02)
    assert float(delays["velocity"]) == pytest.approx(1.0, rel=0.02)
    figures = sorted(p.name for p in out.iterdir() if p.suffix in (".png", ".pdf"))
    assert len(figures) >= 4 and all((out / name).stat().st_size > 0 for name in figures)
