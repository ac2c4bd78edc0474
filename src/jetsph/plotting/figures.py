"""Figures of the paper's kind: particle snapshots (Figs. 6, 11, 14), probe signals with their
CSD (Figs. 8-10), field profiles against x (Fig. 17), the Cross viscosity curve (Fig. 2) and
the atomizer's domain (Fig. 5).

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
    "domain_figure",
    "probe_figure",
    "profile_figure",
    "save_figure",
    "snapshot_figure",
    "snapshot_series_figure",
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


def _particles(
    fields: Mapping[str, np.ndarray], color: str, window: Sequence[float] | None
) -> tuple[np.ndarray, np.ndarray]:
    """Positions [mm] and colour values of the particles inside ``window`` (x0, x1, y0, y1
    in m; all without one); the magnitude of a vector field."""
    if color not in fields:
        raise ValueError(f"no field {color!r} to colour by (fields: {', '.join(fields)})")
    position = np.asarray(fields["position"], dtype=np.float64)
    values = np.asarray(fields[color], dtype=np.float64)
    if values.ndim == 2:
        values = np.hypot(values[:, 0], values[:, 1])
    if window is not None:
        x0, x1, y0, y1 = window
        if not (x0 < x1 and y0 < y1):
            raise ValueError(f"window {list(window)}: expected X0 < X1 and Y0 < Y1")
        keep = (position[:, 0] >= x0) & (position[:, 0] <= x1)
        keep &= (position[:, 1] >= y0) & (position[:, 1] <= y1)
        position, values = position[keep], values[keep]
    return position * MM, values


def _draw_particles(
    fig: Figure,
    ax,
    position: np.ndarray,
    values: np.ndarray,
    color: str,
    *,
    legend: bool = True,
    norm: tuple[float, float] | None = None,
) -> None:
    """Scatter the particles on ``ax``: one colour per phase, or a field with its colour bar."""
    size = float(np.clip(4e4 / max(len(position), 1), 0.05, 10.0))
    if color == "phase":
        for phase in np.unique(values):
            pick = values == phase
            ax.scatter(*position[pick].T, s=size, lw=0, color=f"C{int(phase) % 10}",
                       label=f"phase {phase:g}")  # fmt: skip
        if legend:
            ax.legend(loc="upper right", markerscale=max(1.0, 4.0 / size))
    else:
        vmin, vmax = norm if norm is not None else (None, None)
        dots = ax.scatter(*position.T, c=values, s=size, lw=0, cmap="viridis", vmin=vmin,
                          vmax=vmax)  # fmt: skip
        if legend:
            fig.colorbar(dots, ax=ax, label=color)
    ax.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]")


def snapshot_figure(
    fields: Mapping[str, np.ndarray],
    base: str | os.PathLike[str],
    *,
    color: str = "phase",
    title: str | None = None,
    window: Sequence[float] | None = None,
) -> tuple[Path, Path]:
    """Particles at their positions, coloured by phase (one colour per phase, with a legend)
    or by any field (colour bar; the magnitude of a vector field); only those inside
    ``window`` (x0, x1, y0, y1 in m) where given, as the paper's close-up of Fig. 12."""
    position, values = _particles(fields, color, window)
    extent = np.ptp(position, axis=0) if len(position) else np.ones(2)
    aspect = extent[1] / extent[0] if extent[0] > 0 else 1.0
    fig, (ax,) = _figure(height=float(np.clip(5.0 * aspect + 1.2, 2.4, 9.0)))
    _draw_particles(fig, ax, position, values, color)
    ax.set(title=title or "")
    return save_figure(fig, base)


def snapshot_series_figure(
    frames: Sequence[tuple[float, Mapping[str, np.ndarray]]],
    base: str | os.PathLike[str],
    *,
    color: str = "phase",
    window: Sequence[float] | None = None,
    columns: int = 4,
) -> tuple[Path, Path]:
    """(time, fields) frames left to right, then top to bottom, one panel each, titled with
    its time (as the paper's Fig. 18, a sequence 100 us apart near the nozzle exit); a field
    is drawn on the colour range of all frames."""
    if not frames:
        raise ValueError("no snapshots to draw")
    drawn = [(t, *_particles(fields, color, window)) for t, fields in frames]
    norm = None
    if color != "phase":
        every = np.concatenate([v for _, _, v in drawn])
        norm = (float(every.min()), float(every.max())) if every.size else None
    columns = max(1, min(columns, len(drawn)))
    rows = -(-len(drawn) // columns)
    fig = Figure(figsize=(3.2 * columns, 2.8 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    for k, (t, position, values) in enumerate(drawn):
        ax = fig.add_subplot(rows, columns, k + 1)
        _draw_particles(fig, ax, position, values, color, legend=False, norm=norm)
        ax.set_title(f"t = {t * MS:.4g} ms", fontsize=9)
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


def domain_figure(
    layout,
    base: str | os.PathLike[str],
    *,
    probes: np.ndarray | None = None,
    title: str | None = None,
) -> tuple[Path, Path]:
    """The atomizer's domain as the paper's Fig. 5: the particles of an atomizer.geometry
    Layout by region (fluid, no-slip and slip walls, separator, buffers), the inlets and the
    outlet as lines, the probes as dots; left the whole domain, right the nozzle exit."""
    from ..atomizer import geometry as geo

    fig = Figure(figsize=(12.0, 5.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = [fig.add_subplot(1, 2, k + 1) for k in range(2)]
    colours = {geo.LIQUID: "tab:blue", geo.GAS: "0.88", geo.NO_SLIP_WALL: "k",
               geo.SLIP_WALL: "tab:brown", geo.LIP: "tab:red", geo.INLET_LIQUID: "tab:cyan",
               geo.INLET_GAS: "tab:orange", geo.INLET_COFLOW: "tab:green",
               geo.OUTLET: "tab:purple"}  # fmt: skip
    line_colours = {"parabolic": "tab:cyan", "power_law": "tab:orange",
                    "uniform": "tab:green", "outflow": "tab:purple"}  # fmt: skip
    g = layout.geometry
    zoom = (-2.0 * g.r_g * MM, (3.0 * g.r_g) * MM, -1.6 * g.r_g * MM, 1.6 * g.r_g * MM)
    for k, ax in enumerate(axes):
        size = 0.3 if k == 0 else 4.0
        for code, colour in colours.items():
            pick = layout.region == code
            if pick.any():
                ax.scatter(layout.x[pick] * MM, layout.y[pick] * MM, s=size, lw=0, c=colour,
                           label=geo.REGION_NAMES[code] if k == 0 else None)  # fmt: skip
        for b in layout.boundaries:
            (x0, y0), (x1, y1) = b.origin, b.end
            ax.plot([x0 * MM, x1 * MM], [y0 * MM, y1 * MM], c=line_colours[b.profile], lw=2.0)
        if probes is not None and len(probes):
            ax.scatter(probes[:, 0] * MM, probes[:, 1] * MM, s=6 if k else 2, c="tab:red",
                       marker="o", label="probes" if k == 0 else None)  # fmt: skip
        ax.set(aspect="equal", xlabel="x [mm]", ylabel="y [mm]")
    axes[1].set(xlim=zoom[:2], ylim=zoom[2:], title="nozzle exit and probes")
    axes[0].set(title=title or "domain")
    fig.legend(loc="outside lower center", ncols=5, markerscale=6.0, fontsize="small")
    return save_figure(fig, base)
