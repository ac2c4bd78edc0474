"""Figures of the paper's kind: particle snapshots (Figs. 6, 11, 14), probe signals with their
CSD (Figs. 8-10), field profiles against x (Fig. 17) and the Cross viscosity curve (Fig. 2).

Each function draws on a matplotlib Figure with the Agg canvas (no pyplot, no display),
saves ``<base>.png`` and ``<base>.pdf`` side by side, atomically, and returns both paths.
Lengths are plotted in mm and times in ms.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..io import atomic_path
from ..models import L2_CROSS

__all__ = [
    "L2_CROSS",
    "cross_curve_figure",
    "probe_figure",
    "profile_figure",
    "save_figure",
    "snapshot_figure",
]

logger = logging.getLogger(__name__)

MM = 1e3
MS = 1e3


def _figure(rows: int = 1, height: float = 3.6) -> tuple[Figure, list]:
    fig = Figure(figsize=(6.4, height * rows), layout="constrained")
    FigureCanvasAgg(fig)
    return fig, [fig.add_subplot(rows, 1, r + 1) for r in range(rows)]


def save_figure(fig: Figure, base: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Save ``fig`` as ``base``.png (150 dpi) and ``base``.pdf, atomically; return the paths."""
    base = Path(base)
    base.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in ("png", "pdf"):
        path = base.with_name(f"{base.name}.{fmt}")
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=fmt, dpi=150)
        paths.append(path)
    logger.info("wrote %s and %s", *paths)
    return paths[0], paths[1]


def snapshot_figure(
    fields: Mapping[str, np.ndarray],
    base: str | os.PathLike[str],
    *,
    color: str = "phase",
    title: str | None = None,
) -> tuple[Path, Path]:
    """Particles at their positions, coloured by phase (one colour per phase, with a legend)
    or by any field (colour bar; the magnitude of a vector field)."""
    if color not in fields:
        raise ValueError(f"no field {color!r} to colour by (fields: {', '.join(fields)})")
    position = np.asarray(fields["position"]) * MM
    values = np.asarray(fields[color], dtype=np.float64)
    if values.ndim == 2:
        values = np.hypot(values[:, 0], values[:, 1])
    size = float(np.clip(4e4 / max(len(position), 1), 0.05, 10.0))
    extent = np.ptp(position, axis=0) if len(position) else np.ones(2)
    aspect = extent[1] / extent[0] if extent[0] > 0 else 1.0
    fig, (ax,) = _figure(height=float(np.clip(5.0 * aspect + 1.2, 2.4, 9.0)))
    if color == "phase":
        for phase in np.unique(values):
            pick = values == phase
            ax.scatter(*position[pick].T, s=size, lw=0, label=f"phase {phase:g}")
        ax.legend(loc="upper right", markerscale=max(1.0, 4.0 / size))
    else:
        dots = ax.scatter(*position.T, c=values, s=size, lw=0, cmap="viridis")
        fig.colorbar(dots, ax=ax, label=color)
    ax.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]", title=title or "")
    return save_figure(fig, base)


def probe_figure(
    time: np.ndarray,
    traces: Mapping[str, np.ndarray],
    spectra: Mapping[str, tuple[np.ndarray, np.ndarray]],
    base: str | os.PathLike[str],
    *,
    peaks: Sequence[float] = (),
    f_max: float | None = None,
    title: str | None = None,
) -> tuple[Path, Path]:
    """Two panels as the paper's Fig. 8: probe signals against time (top) and |CSD| of probe
    pairs against frequency (bottom), with dashed lines at ``peaks`` (e.g. f0, f1)."""
    fig, (top, bottom) = _figure(rows=2, height=3.0)
    for label, trace in traces.items():
        top.step(np.asarray(time) * MS, trace, where="post", lw=0.8, label=label)
    top.set(xlabel="t [ms]", ylabel="signal", title=title or "")
    top.legend(loc="upper right")
    for label, (freqs, csd) in spectra.items():
        bottom.plot(freqs, np.abs(csd), lw=0.8, label=label)
    for f in peaks:
        bottom.axvline(f, color="k", ls="--", lw=0.8)
    bottom.set(xlabel="f [Hz]", ylabel="|CSD|", xlim=(0, f_max) if f_max else None)
    bottom.legend(loc="upper right")
    return save_figure(fig, base)


def profile_figure(
    profiles: Mapping[str, tuple[np.ndarray, np.ndarray]],
    base: str | os.PathLike[str],
    *,
    ylabel: str,
    title: str | None = None,
) -> tuple[Path, Path]:
    """Field profiles against x, one line per label (as the paper's Fig. 17)."""
    fig, (ax,) = _figure()
    for label, (x, y) in profiles.items():
        ax.plot(np.asarray(x) * MM, y, marker=".", label=label)
    ax.set(xlabel="x [mm]", ylabel=ylabel, title=title or "")
    ax.legend()
    return save_figure(fig, base)


def cross_curve_figure(
    base: str | os.PathLike[str],
    *,
    mu0: float = L2_CROSS["mu0"],
    mu_inf: float = L2_CROSS["mu_inf"],
    tau: float = L2_CROSS["tau"],
    m: float = L2_CROSS["m"],
    shear_rate_range: tuple[float, float] = (1.0, 1e6),
) -> tuple[Path, Path]:
    """Viscosity against shear rate on log-log axes (the paper's Fig. 2, liquid L2 by default),
    drawn with the solver's own Cross model (kernels.rheology.cross_viscosity, Eq. 1)."""
    from ..kernels.rheology import cross_viscosity  # numba: only this figure needs it

    shear_rate = np.geomspace(*shear_rate_range, 400)
    fig, (ax,) = _figure()
    ax.loglog(shear_rate, cross_viscosity(shear_rate, mu0, mu_inf, tau, m))
    label = f"Cross: mu0 {mu0:g}, mu_inf {mu_inf:g} Pa s, tau {tau:g} s, m {m:g}"
    ax.set(xlabel="shear rate [1/s]", ylabel="viscosity [Pa s]", title=label)
    ax.grid(True, which="both", lw=0.3)
    return save_figure(fig, base)
