"""Time- and band-averaged particle fields against the axial coordinate.

As the paper's Fig. 17 does for the viscosity of cases D and E ("time and radially averaged
viscosity versus the axial coordinate"): the mean, over snapshots and over the particles of
one phase inside the band |y - y0| < half_width, of a field in bins of x.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ..io import read_snapshot

__all__ = ["Profile", "band_averaged_profile"]

logger = logging.getLogger(__name__)

Snapshot = str | os.PathLike[str] | Mapping[str, np.ndarray]


@dataclass(frozen=True, eq=False)
class Profile:
    """Bin centres ``x`` [m], the bin means of ``field`` (NaN where a bin is empty), the number
    of particle samples per bin and the bin ``edges``."""

    field: str
    x: np.ndarray
    mean: np.ndarray
    count: np.ndarray
    edges: np.ndarray


def _band_samples(
    fields: Mapping[str, np.ndarray],
    name: str,
    label: str,
    *,
    y0: float,
    half_width: float,
    phase: int | None,
    component: int | None,
) -> tuple[np.ndarray, np.ndarray]:
    """x and field value of the particles of ``phase`` inside the band, from one snapshot."""
    for required in ("position", name, *(("phase",) if phase is not None else ())):
        if required not in fields:
            known = ", ".join(fields)
            raise ValueError(f"{label}: no field {required!r} (fields: {known})")
    values = np.asarray(fields[name], dtype=np.float64)
    if values.ndim == 2:
        if component is None:
            raise ValueError(f"{label}: field {name!r} is a vector; give its component (0 or 1)")
        values = values[:, component]
    position = np.asarray(fields["position"], dtype=np.float64)
    keep = np.abs(position[:, 1] - y0) < half_width
    if phase is not None:
        keep &= np.asarray(fields["phase"]) == phase
    return position[keep, 0], values[keep]


def band_averaged_profile(
    snapshots: Iterable[Snapshot],
    field: str,
    *,
    half_width: float,
    y0: float = 0.0,
    phase: int | None = None,
    bins: int | np.ndarray = 30,
    x_range: tuple[float, float] | None = None,
    component: int | None = None,
) -> Profile:
    """Mean of ``field`` in x bins over all snapshots and the particles with |y - y0| <
    half_width (and of ``phase`` when given), as in the paper's Fig. 17.

    ``snapshots`` are snapshot file paths (read with :func:`jetsph.io.read_snapshot`) or
    field mappings with 'position' (N, 2), the field and, to select a phase, 'phase'.
    Samples are pooled: each bin's mean weights every particle of every snapshot equally.
    ``bins`` is a number of equal bins over ``x_range`` (default: the extent of the selected
    particles) or an array of edges; ``component`` picks the x (0) or y (1) component of a
    vector field such as 'velocity'.
    """
    if half_width <= 0:
        raise ValueError(f"half_width must be positive, got {half_width}")
    xs, vs = [], []
    n_snapshots = 0
    for index, snapshot in enumerate(snapshots):
        if isinstance(snapshot, Mapping):
            fields, label = snapshot, f"snapshot {index}"
        else:
            fields, label = read_snapshot(snapshot)[0], str(snapshot)
        x, v = _band_samples(
            fields, field, label, y0=y0, half_width=half_width, phase=phase, component=component
        )
        xs.append(x)
        vs.append(v)
        n_snapshots += 1
    if n_snapshots == 0:
        raise ValueError("no snapshots given")
    x, values = np.concatenate(xs), np.concatenate(vs)
    if x.size == 0:
        raise ValueError(
            f"no particles{'' if phase is None else f' of phase {phase}'} within"
            f" |y - {y0:g}| < {half_width:g} in {n_snapshots} snapshots"
        )
    edges = np.histogram_bin_edges(x, bins=bins, range=x_range)
    count, _ = np.histogram(x, bins=edges)
    total, _ = np.histogram(x, bins=edges, weights=values)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / count, np.nan)
    logger.debug("%s profile: %d samples from %d snapshots", field, x.size, n_snapshots)
    return Profile(field, 0.5 * (edges[:-1] + edges[1:]), mean, count, edges)
