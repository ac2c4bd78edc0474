"""jetsph: 2D weakly-compressible multiphase SPH for liquid atomization campaigns."""

__version__ = "0.1.0"
