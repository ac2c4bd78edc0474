"""Figures: each is written as a non-empty PNG and PDF from small synthetic inputs (no pixel
checks), the Cross curve has the shear thinning of the paper's Fig. 2, and the figure
subcommands of ``jetsph analyse`` run end to end."""

from __future__ import annotations

import numpy as np
import pytest

from jetsph.analysis import csd_raw
from jetsph.cli import EXIT_INPUT, main
from jetsph.io import SnapshotWriter
from jetsph.kernels.rheology import cross_viscosity
from jetsph.plotting import (
    L2_CROSS,
    cross_curve_figure,
    probe_figure,
    profile_figure,
    snapshot_figure,
)


def assert_written(paths):
    png, pdf = paths
    assert (png.suffix, pdf.suffix) == (".png", ".pdf") and png.with_suffix("") == pdf.with_suffix(
        ""
    )
    assert png.stat().st_size > 0 and pdf.stat().st_size > 0


def particles(n: int = 400) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    position = rng.random((n, 2)) * 1e-3
    phase = (np.hypot(*(position - 5e-4).T) < 3e-4).astype(np.int32)
    velocity = np.column_stack([position[:, 1], -position[:, 0]])
    return {"position": position, "phase": phase, "pressure": position[:, 0], "velocity": velocity}


@pytest.mark.parametrize("color", ["phase", "pressure", "velocity"])
def test_snapshot_figure(tmp_path, color):
    assert_written(snapshot_figure(particles(), tmp_path / f"snap_{color}", color=color))
    with pytest.raises(ValueError, match="no field 'density'"):
        snapshot_figure(particles(), tmp_path / "x", color="density")


def test_probe_and_profile_figures(tmp_path):
    dt = 1e-5
    t = np.arange(2000) * dt
    a = (np.sin(2 * np.pi * 500 * t) > 0).astype(float)
    b = (np.sin(2 * np.pi * 500 * (t - 2e-4)) > 0).astype(float)
    spectra = {"P0-P1": csd_raw(a, b, dt), "P0-P0": csd_raw(a, a, dt)}
    paths = probe_figure(t, {"P0": a, "P1": b}, spectra, tmp_path / "probes", peaks=[500.0])
    assert_written(paths)
    x = np.linspace(0, 6e-3, 20)
    assert_written(profile_figure({"coarse": (x, 2 * x), "fine": (x, 2.1 * x)}, tmp_path / "p",
                                  ylabel="viscosity [Pa s]"))  # fmt: skip


def test_cross_curve_has_the_shear_thinning_of_fig2(tmp_path):
    mu = cross_viscosity(np.array([1.0, 100.0, 1000.0, 1e6]), **L2_CROSS)
    print(f"\nCross L2: mu at 1, 1e2, 1e3, 1e6 1/s = {np.round(mu, 4)} Pa s")
    assert mu[1] == pytest.approx(0.25, abs=0.005) and mu[2] == pytest.approx(0.12, abs=0.005)
    # the text's order (tau = 0.630 s, m = 6.02e-3) is nearly constant (SPEC.md)
    swapped = cross_viscosity(np.array([1.0, 1e6]), 0.420, 0.018, tau=0.630, m=6.02e-3)
    assert swapped.min() > 0.20 and swapped.max() < 0.23
    assert_written(cross_curve_figure(tmp_path / "cross"))


def test_cli_figures(tmp_path, capsys):
    out = tmp_path / "figures"
    assert main(["-q", "analyse", "cross-curve", "--out", str(out), "--tau", "6.02e-3"]) == 0
    assert_written((out / "cross_curve.png", out / "cross_curve.pdf"))
    snapshot = SnapshotWriter(tmp_path / "run").write(3, 1e-3, particles())
    assert main(["-q", "analyse", "snapshot", str(snapshot), "--out", str(out)]) == 0
    assert_written((out / f"{snapshot.stem}_phase.png", out / f"{snapshot.stem}_phase.pdf"))
    args = ["analyse", "snapshot", str(snapshot), "--color", "viscosity", "--out", str(out)]
    assert main(args) == EXIT_INPUT
    err = capsys.readouterr().err
    assert "no field 'viscosity'" in err and "Traceback" not in err
