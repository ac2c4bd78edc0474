"""Analysis of probe signals and snapshots: the results of the paper's "Results and discussion"
(spectra and CSD, fundamental frequency, time delays and convective velocities, the Dimotakis
velocity, averaged profiles, Table 3) and their convergence between resolutions.

The public names are re-exported lazily (PEP 562), so that importing the command line, which
registers the ``analyse`` subcommands, does not import scipy and pandas.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "PhaseCompressibility": "compressibility",
    "phase_compressibility": "compressibility",
    "compare_frequencies": "convergence",
    "compare_profiles": "convergence",
    "DelayResult": "delays",
    "convective_velocity": "delays",
    "time_delay": "delays",
    "ProbeDataError": "probe_data",
    "ProbeSignals": "probe_data",
    "load_probes": "probe_data",
    "write_probes": "probe_data",
    "Profile": "profiles",
    "band_averaged_profile": "profiles",
    "PeakResult": "spectra",
    "csd_raw": "spectra",
    "csd_welch": "spectra",
    "default_threshold": "spectra",
    "find_fundamental": "spectra",
    "spectrum": "spectra",
    "table3": "tables",
    "write_csv": "tables",
    "dimotakis_velocity": "velocities",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> object:
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)


def __dir__() -> list[str]:
    return __all__
