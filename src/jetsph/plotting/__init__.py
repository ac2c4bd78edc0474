"""Figures of the analysis: snapshots, probe signals and spectra, profiles, the Cross curve."""

from .figures import (
    L2_CROSS,
    cross_curve_figure,
    domain_figure,
    probe_figure,
    profile_figure,
    save_figure,
    snapshot_figure,
    snapshot_series_figure,
)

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
