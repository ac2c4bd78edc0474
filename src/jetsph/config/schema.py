"""JSON schema (draft 2020-12) of a jetsph run config.

All quantities are in SI units. Every property carries a ``description`` with its meaning,
units and allowed range; :mod:`jetsph.config.validation` quotes it in error messages.

``scene.type`` is a plain string here: the set of scene types is only known at run time, so
:func:`jetsph.config.validate_config` inserts the enum of registered scenes before validating.
The rest of the ``scene`` block is validated against the schema of the selected scene.

Rules between fields are in the schema where JSON Schema can say them (``if``/``then`` for a
phase's viscosity model and the fields it allows, ``dependentRequired`` for pairs); a
forbidden value (:func:`_forbidden`) carries its whole error message in ``description``.
Rules that compare values (mu_inf < mu0, dt <= time.end, unique phase names, names of
defined phases) stay in :mod:`jetsph.config.validation`.
"""

from __future__ import annotations

from typing import Any

#: Largest Mach number |u| / c of a fluid particle in its phase (run.max_mach, the default of
#: every phase): the weakly-compressible design rule c >= 10 max|u| with a margin of 3.
MAX_MACH = 0.3

#: Verlet skin of the neighbour lists, in particle spacings (run.neighbour_skin): chosen by
#: measurement (docs/performance.md, "Neighbour lists kept across steps").
SKIN_DEFAULT = 0.5

#: Fields that can be written to snapshots, in the order the writer uses.
OUTPUT_FIELDS = [
    "position",
    "velocity",
    "acceleration",
    "pressure",
    "density",
    "volume",
    "mass",
    "kind",
    "phase",
    "gid",
    "shear_rate",
    "viscosity",
]

_CROSS: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "required": ["mu0", "mu_inf"],
    "description": "constants of the Cross model (Eq. 1),"
    " mu = (mu0 - mu_inf) / (1 + (tau gdot)^m) + mu_inf",
    "properties": {
        "mu0": {
            "type": "number",
            "exclusiveMinimum": 0,
            "description": "zero-shear dynamic viscosity in Pa s, mu0 > 0",
        },
        "mu_inf": {
            "type": "number",
            "minimum": 0,
            "description": "infinite-shear dynamic viscosity in Pa s, 0 <= mu_inf < mu0",
        },
        "tau": {
            "type": "number",
            "exclusiveMinimum": 0,
            "default": 6.02e-3,
            "description": "time constant in s, tau > 0 (liquid L2: 6.02e-3, see docs)",
        },
        "m": {
            "type": "number",
            "exclusiveMinimum": 0,
            "maximum": 1,
            "default": 0.630,
            "description": "Cross exponent, 0 < m <= 1 (liquid L2: 0.630, see docs)",
        },
    },
}

_SWITCH = {"type": "boolean", "default": False, "description": "apply the correction"}


def _forbidden(message: str, what: dict[str, Any] | None = None) -> dict[str, Any]:
    """A value that must not be `what` (by default: must not be there at all), for the
    rules between fields; `message` is the whole error after the field's path."""
    return {"not": what or {}, "description": message}


_SLICE_CORRECTIONS: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "default": {},
    "description": "corrections of a 2D slice through the axis (y = 0) of a round jet",
    "properties": {
        "curvature": {
            "type": "object",
            "additionalProperties": False,
            "default": {},
            "description": "extra surface-tension force of the azimuthal curvature (Eq. 14);"
            " needs a surface-tension pair",
            "properties": {
                "enabled": _SWITCH,
                "jet_diameter": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "liquid jet diameter D_l in m for L_c = 6 D_l / sqrt(M)"
                    " (absent: eps_x = 1 everywhere)",
                },
                "momentum_flux_ratio": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "momentum flux ratio M (Eq. 2) for L_c = 6 D_l / sqrt(M)",
                },
            },
            # L_c = 6 D_l / sqrt(M) needs both
            "dependentRequired": {
                "jet_diameter": ["momentum_flux_ratio"],
                "momentum_flux_ratio": ["jet_diameter"],
            },
        },
        "cylindrical_viscosity": {
            "type": "object",
            "additionalProperties": False,
            "default": {},
            "description": "cylindrical Laplacian terms of the viscous force (Eq. 15a, b)",
            "properties": {"enabled": _SWITCH},
        },
        "radial_velocity": {
            "type": "object",
            "additionalProperties": False,
            "default": {},
            "description": "radial-velocity correction of the mass flux (Eq. 16)",
            "properties": {
                "enabled": _SWITCH,
                "phases": {
                    "type": "array",
                    "items": {"type": "string"},
                    "uniqueItems": True,
                    "description": "names of the phases it acts on (absent: all phases)",
                },
                "converging": {
                    "type": "boolean",
                    "default": False,
                    "description": "also where the particle moves towards the axis (v y < 0;"
                    " the paper's Eq. 16 in both directions): there it accelerates the"
                    " particle as y v = const, without bound on the axis, as the 2D slice has"
                    " no 3D pressure to stop a converging flow; false: only where it moves"
                    " away (v y > 0), where it decelerates it; see docs/numerics.md",
                },
            },
        },
    },
}

_CROSS_PHASE = {
    "properties": {"viscosity_model": {"const": "cross"}},
    "required": ["viscosity_model"],
}

_PHASE: dict[str, Any] = {
    "type": "object",
    "description": "one fluid phase",
    "additionalProperties": False,
    "required": ["name", "density", "sound_speed"],
    "properties": {
        "name": {
            "type": "string",
            "pattern": "^[A-Za-z][A-Za-z0-9_]*$",
            "description": "phase name: a letter followed by letters, digits or '_'",
        },
        "density": {
            "type": "number",
            "exclusiveMinimum": 0,
            "description": "reference density in kg/m^3, density > 0",
        },
        "viscosity": {
            "type": "number",
            "minimum": 0,
            "description": "dynamic viscosity in Pa s, viscosity >= 0 (Newtonian phases)",
        },
        "viscosity_model": {
            "type": "string",
            "enum": ["cross", "newtonian"],
            "default": "newtonian",
            "description": "'newtonian' (constant viscosity) or 'cross' (shear-thinning, Eq. 1,"
            " constants in 'cross')",
        },
        "cross": _CROSS,
        "sound_speed": {
            "type": "number",
            "exclusiveMinimum": 0,
            "description": "artificial speed of sound in m/s, sound_speed > 0",
        },
        "gamma": {
            "type": "number",
            "minimum": 1,
            "maximum": 10,
            "default": 7.0,
            "description": "polytropic exponent of the Tait equation of state, 1 <= gamma <= 10",
        },
    },
    # A Cross phase has 'cross' and no 'viscosity'; a Newtonian phase the reverse.
    "if": _CROSS_PHASE,
    "then": {
        "required": ["cross"],
        "properties": {
            "cross": {"description": "the constants mu0, mu_inf, tau, m of Eq. 1, needed by"
                      " viscosity_model 'cross'"},
            "viscosity": _forbidden("not used by a Cross phase (its viscosity is Eq. 1 of"
                                    " cross.mu0, mu_inf, tau, m); allowed: remove it"),
        },
    },
    "else": {
        "required": ["viscosity"],
        "properties": {
            "viscosity": {"description": "dynamic viscosity in Pa s, viscosity >= 0 (Newtonian"
                          " phases)"},
            "cross": _forbidden("only for a Cross phase; allowed: remove it or set"
                                " viscosity_model: cross"),
        },
    },
}  # fmt: skip

_CROSS_PHASE = {
    "properties": {"viscosity_model": {"const": "cross"}},
    "required": ["viscosity_model"],
}


def _needs_cross_phase(field: str) -> dict[str, Any]:
    """Output field `field` only when some phase is a Cross phase."""
    return {
        "if": {"properties": {"phases": {"not": {"contains": _CROSS_PHASE}}}},
        "then": {"properties": {"output": {"properties": {"fields": _forbidden(
            f"{field!r} needs a phase with viscosity_model: cross; allowed without one: the"
            " other fields", {"contains": {"const": field}})}}}},
    }  # fmt: skip


# Eq. 14 needs a surface-tension pair: without a non-empty physics.surface_tension, the
# curvature correction must not be enabled.
_CURVATURE_NEEDS_SURFACE_TENSION = {
    "if": {"properties": {"physics": {"not": {
        "required": ["surface_tension"], "properties": {"surface_tension": {"minItems": 1}}}}}},
    "then": {"properties": {"physics": {"properties": {"slice_corrections": {"properties": {
        "curvature": {"properties": {"enabled": _forbidden(
            "the curvature force of Eq. 14 needs a surface-tension pair; allowed: false, or add"
            " physics.surface_tension", {"const": True})}}}}}}}},
}  # fmt: skip

_POINT: dict[str, Any] = {
    "type": "array",
    "minItems": 2,
    "maxItems": 2,
    "items": {"type": "number"},
    "description": "[x, y] in m",
}

RUN_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "jetsph run config",
    "type": "object",
    "additionalProperties": False,
    "required": ["scene", "phases", "time", "output"],
    "allOf": [
        _needs_cross_phase("shear_rate"),
        _needs_cross_phase("viscosity"),
        _CURVATURE_NEEDS_SURFACE_TENSION,
    ],
    "properties": {
        "name": {
            "type": "string",
            "pattern": "^[A-Za-z0-9_.-]+$",
            "description": "run name: letters, digits, '_', '.' or '-' (default: the scene type)",
        },
        "scene": {
            "type": "object",
            "description": "scene block: 'type' selects the scene, whose schema checks the rest",
            "additionalProperties": True,
            "required": ["type"],
            "properties": {
                "type": {"type": "string", "description": "scene type"},
            },
        },
        "phases": {
            "type": "array",
            "minItems": 1,
            "maxItems": 8,
            "description": "fluid phases, 1 to 8, with unique names",
            "items": _PHASE,
        },
        "physics": {
            "type": "object",
            "additionalProperties": False,
            "default": {},
            "description": "physical parameters shared by all phases",
            "properties": {
                "background_pressure": {
                    "type": "number",
                    "minimum": 0,
                    "default": 0.0,
                    "description": "background pressure added to the EOS in Pa, >= 0",
                },
                "body_force": {
                    "type": "array",
                    "minItems": 2,
                    "maxItems": 2,
                    "items": {"type": "number"},
                    "default": [0.0, 0.0],
                    "description": "body force per unit mass [x, y] in m/s^2",
                },
                "body_force_ramp": {
                    "type": "number",
                    "minimum": 0,
                    "default": 0.0,
                    "description": "time in s over which the body force is ramped up from 0, >= 0",
                },
                "density": {
                    "type": "string",
                    "enum": ["continuity", "summation"],
                    "default": "summation",
                    "description": "how the density is found: 'summation' is the paper's"
                    " Eq. 6 (V_a = 1 / sum_b W_ab), 'continuity' integrates the continuity"
                    " equation with the delta-SPH density diffusion (Molteni & Colagrossi"
                    " 2009; one phase, no open boundaries); see docs/numerics.md",
                },
                "density_diffusion": {
                    "type": "number",
                    "minimum": 0,
                    "maximum": 1,
                    "default": 0.1,
                    "description": "delta of the density diffusion of physics.density"
                    " continuity, 0 <= delta <= 1 (0: none; Antuono et al. 2010 use 0.1)",
                },
                "pressure_operator": {
                    "type": "string",
                    "enum": ["density_weighted", "sum"],
                    "default": "sum",
                    "description": "SPH pressure force: 'sum' is the paper's Eq. 8a,"
                    " 'density_weighted' the inter-particle averaged pressure of Hu & Adams"
                    " (2006); the same within a phase, see docs/numerics.md",
                },
                "riemann_dissipation": {
                    "type": "string",
                    "enum": ["full", "limited", "none"],
                    "default": "none",
                    "description": "pressure dissipation of the acoustic Riemann solver (Zhang,"
                    " Hu & Adams 2017): 'limited' acts in compression only with their"
                    " low-dissipation limiter, 'full' in both; see docs/numerics.md",
                },
                "riemann_reconstruction": {
                    "type": "boolean",
                    "default": False,
                    "description": "reconstruct the pair's velocities linearly to their"
                    " midpoint before the Riemann dissipation (a shear flow is then not"
                    " damped); see docs/numerics.md",
                },
                "wall_pressure": {
                    "type": "string",
                    "enum": ["auto", "extrapolated", "mirrored", "summation"],
                    "default": "auto",
                    "description": "pressure a wall particle exerts: 'extrapolated' from the"
                    " fluid (Adami et al. 2012), 'mirrored' that of the fluid particle it acts"
                    " on plus the hydrostatic increment, 'summation' Eq. 9 of the wall's"
                    " density by Eq. 6 (from Eq. 27's start), or 'auto' (summation where the"
                    " scene's phases span a density ratio of 10 or more, else extrapolated);"
                    " see docs/numerics.md",
                },
                "viscous_operator": {
                    "type": "string",
                    "enum": ["monaghan", "morris"],
                    "default": "morris",
                    "description": "SPH viscous term: 'monaghan' is the paper's Eq. 8b (K = 8),"
                    " 'morris' the form of Morris, Fox & Zhu (1997); see docs/numerics.md",
                },
                "interface_viscosity": {
                    "type": "string",
                    "enum": ["harmonic", "eq10"],
                    "default": "harmonic",
                    "description": "viscosity of a pair of two phases: 'harmonic' 2 mu_a mu_b /"
                    " (mu_a + mu_b) (Hu & Adams 2006), 'eq10' the paper's Eq. 10; see"
                    " docs/numerics.md",
                },
                "surface_tension": {
                    "type": "array",
                    "maxItems": 4,
                    "default": [],
                    "description": "surface tension per phase pair (continuum surface force of"
                    " Adami, Hu & Adams 2010, Eq. 8c); each phase in at most one pair",
                    "items": {
                        "type": "object",
                        "additionalProperties": False,
                        "required": ["phases", "coefficient"],
                        "properties": {
                            "phases": {
                                "type": "array",
                                "minItems": 2,
                                "maxItems": 2,
                                "items": {"type": "string"},
                                "description": "names of the two phases of the interface",
                            },
                            "coefficient": {
                                "type": "number",
                                "exclusiveMinimum": 0,
                                "description": "surface tension coefficient sigma in N/m, > 0",
                            },
                        },
                    },
                },
                "artificial_viscosity": {
                    "type": "number",
                    "minimum": 0,
                    "maximum": 1,
                    "default": 0.0,
                    "description": "Monaghan (1992) artificial viscosity alpha, 0 <= alpha <= 1"
                    " (not in the paper; 0: off; see docs/numerics.md)",
                },
                "artificial_viscosity_switch": {
                    "type": "string",
                    "enum": ["balsara", "none"],
                    "default": "none",
                    "description": "switch on the artificial viscosity: 'balsara' multiplies"
                    " alpha by |div u| / (|div u| + |curl u|) (Balsara 1995: no damping of a"
                    " shear flow); see docs/numerics.md",
                },
                "hyperviscosity": {
                    "anyOf": [
                        {"type": "number", "minimum": 0, "maximum": 100},
                        {"const": "auto"},
                    ],
                    "default": "auto",
                    "description": "coefficient C of the sixth-order hyperviscosity"
                    " C h^4 lap(mu lap(lap(u))) of every viscous phase, 0 <= C <= 100 (0:"
                    " off, the paper's Eq. 8b alone), or 'auto' (C = 2 for each phase whose"
                    " own c dx / nu >= 61 at the default cfl, where it costs no time step;"
                    " 0 for the others); not in the paper, see docs/numerics.md",
                },
                "relaxation": {
                    "type": "object",
                    "additionalProperties": False,
                    "default": {},
                    "description": "damped start (not in the paper): for t < duration the fluid"
                    " velocities decay as exp(-t/timescale), so that a scene settles into the"
                    " discrete equilibrium of the method before it is measured",
                    "properties": {
                        "duration": {
                            "type": "number",
                            "minimum": 0,
                            "default": 0.0,
                            "description": "damped time in s from t = 0, >= 0 (0: no damping)",
                        },
                        "timescale": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "default": 0.01,
                            "description": "e-folding time of the damping in s, > 0",
                        },
                    },
                },
                "slice_corrections": _SLICE_CORRECTIONS,
                "transport_velocity": {
                    "type": "object",
                    "additionalProperties": False,
                    "default": {},
                    "description": "transport-velocity formulation (Adami, Hu & Adams 2013;"
                    " not in the paper): particles advected with u + dt/2 a~, a~ from a"
                    " background pressure acting on the advection only, and the extra stress"
                    " rho u (u~ - u) in the momentum; see docs/numerics.md",
                    "properties": {
                        "enabled": {"type": "boolean", "default": False},
                        "background_pressure": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "description": "p_tv of a~ in Pa, > 0 (default: the largest Tait"
                            " stiffness rho0 c^2 / gamma of the phases, Adami's p_b = p_0)",
                        },
                    },
                },
                "shifting": {
                    "type": "object",
                    "additionalProperties": False,
                    "default": {},
                    "description": "particle shifting (Lind et al. 2012; not in the paper)",
                    "properties": {
                        "enabled": {
                            "anyOf": [{"type": "boolean"}, {"const": "auto"}],
                            "default": "auto",
                            "description": "true (every phase), false (none: the paper's"
                            " method) or 'auto' (the phases that physics.hyperviscosity"
                            " 'auto' selects, also when it is a number)",
                        },
                        "coefficient": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "maximum": 10,
                            "default": 0.5,
                            "description": "D = coefficient * h * max|u| * dt, 0 < c <= 10",
                        },
                        "max_shift": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "maximum": 0.5,
                            "default": 0.1,
                            "description": "largest shift per step in units of h, <= 0.5",
                        },
                    },
                },
            },
        },
        "time": {
            "type": "object",
            "additionalProperties": False,
            "required": ["end"],
            "description": "time integration",
            "properties": {
                "end": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "simulated end time in s, end > 0",
                },
                "cfl": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 1,
                    "default": 0.25,
                    "description": "acoustic CFL factor, 0 < cfl <= 1",
                },
                "viscous_factor": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 0.5,
                    "default": 0.125,
                    "description": "viscous time step factor, 0 < viscous_factor <= 0.5",
                },
                "force_factor": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 1,
                    "default": 0.25,
                    "description": "acceleration time step factor, 0 < force_factor <= 1",
                },
                "capillary_factor": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 1,
                    "default": 0.25,
                    "description": "capillary time step factor, 0 < capillary_factor <= 1",
                },
                "dt": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "fixed time step in s, 0 < dt <= time.end (absent: adaptive)",
                },
                "max_steps": {
                    "type": "integer",
                    "minimum": 1,
                    "description": "stop after this many steps, >= 1 (absent: no limit)",
                },
            },
        },
        "output": {
            "type": "object",
            "additionalProperties": False,
            "required": ["directory"],
            "description": "what is written where",
            "properties": {
                "directory": {
                    "type": "string",
                    "minLength": 1,
                    "description": "output directory for snapshots and checkpoints",
                },
                "snapshot_interval": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": (
                        "simulated time in s between snapshots, 0 < interval <= time.end "
                        "(absent: final state only)"
                    ),
                },
                "checkpoint_interval": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": (
                        "simulated time in s between checkpoints, > 0 "
                        "(absent: time.end / 10, so a failing run keeps a recent good state)"
                    ),
                },
                "fields": {
                    "type": "array",
                    "uniqueItems": True,
                    "items": {"type": "string", "enum": OUTPUT_FIELDS},
                    "default": ["position", "velocity", "pressure", "density", "kind"],
                    "description": "particle fields written to snapshots, each at most once",
                },
            },
        },
        "probes": {
            "type": "object",
            "additionalProperties": False,
            "required": ["interval", "phase"],
            "description": "fixed points where the presence of a phase and fields are sampled"
            " at a fixed rate into probes.h5 (absent: no probes)",
            "properties": {
                "interval": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "description": "simulated time in s between samples, > 0",
                },
                "phase": {"type": "string", "description": "the phase whose presence is sampled"},
                "points": {
                    "type": "array",
                    "items": _POINT,
                    "default": [],
                    "description": "probe positions [[x, y], ...] in m",
                },
                "lines": {
                    "type": "array",
                    "default": [],
                    "description": "rows of equally spaced probes, after the points",
                    "items": {
                        "type": "object",
                        "additionalProperties": False,
                        "required": ["start", "step", "count"],
                        "properties": {
                            "start": _POINT,
                            "step": _POINT,
                            "count": {
                                "type": "integer",
                                "minimum": 1,
                                "maximum": 10000,
                                "description": "number of probes in the row, 1 to 10000",
                            },
                        },
                    },
                },
                "names": {
                    "type": "array",
                    "items": {"type": "string", "pattern": "^[A-Za-z0-9_.-]+$"},
                    "uniqueItems": True,
                    "description": "one name per probe (default P0, P1, ...)",
                },
                "fields": {
                    "type": "array",
                    "uniqueItems": True,
                    "items": {"type": "string", "enum": ["u", "v", "p", "rho"]},
                    "default": [],
                    "description": "particle fields sampled besides the phase (Eq. 4)",
                },
            },
        },
        "run": {
            "type": "object",
            "additionalProperties": False,
            "default": {},
            "description": "run control",
            "properties": {
                "threads": {
                    "anyOf": [
                        {"type": "integer", "minimum": 1, "maximum": 256},
                        {"const": "auto"},
                    ],
                    "default": 1,
                    "description": (
                        "numba threads per rank: 1 <= threads <= 256, or 'auto' (the cores of"
                        " the rank); JETSPH_THREADS overrides it"
                    ),
                },
                "neighbour_skin": {
                    "type": "number",
                    "minimum": 0,
                    "maximum": 1.5,
                    "default": SKIN_DEFAULT,
                    "description": (
                        "Verlet skin of the neighbour lists in particle spacings, 0 <="
                        " neighbour_skin <= 1.5: the lists hold the pairs within support +"
                        " skin and are rebuilt when a particle has moved half of it (0: every"
                        " step; scenes with open boundaries build every step)"
                    ),
                },
                "neighbour_candidates": {
                    "enum": ["slots", "offsets"],
                    "default": "slots",
                    "description": (
                        "how the Verlet candidates (neighbour_skin > 0) are stored: 'slots',"
                        " 4 B each, or 'offsets' from their particle's slot, 2 B each (about"
                        " 90 B per particle less; the filter of every step 5 % slower)"
                    ),
                },
                "decomposition": {
                    "type": "object",
                    "additionalProperties": False,
                    "default": {},
                    "description": "how MPI ranks share the particles (ignored on one rank)",
                    "properties": {
                        "method": {
                            "enum": ["rcb", "slabs"],
                            "default": "rcb",
                            "description": "recursive bisection boxes or slabs along x",
                        },
                        "rebalance_interval": {
                            "type": "integer",
                            "minimum": 1,
                            "default": 100,
                            "description": (
                                "neighbour-list builds between load-balance checks, >= 1"
                                " (every step builds without a skin)"
                            ),
                        },
                        "imbalance": {
                            "type": "number",
                            "exclusiveMinimum": 0,
                            "default": 0.05,
                            "description": (
                                "rebalance when the largest rank's load (see balance) is more"
                                " than (1 + imbalance) x the mean, > 0"
                            ),
                        },
                        "balance": {
                            "enum": ["cost", "count"],
                            "default": "cost",
                            "description": (
                                "what the boxes share equally: the measured cost (each rank's"
                                " busy time since the last check, its particles weighted by"
                                " its time per particle) or the particle count"
                            ),
                        },
                    },
                },
                "collective_timeout": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "default": 300.0,
                    "description": (
                        "MPI runs: seconds a rank may wait at a sync point before the job is"
                        " aborted naming the ranks it waited for (a stopped, hung or lost"
                        " rank), > 0"
                    ),
                },
                "progress_interval": {
                    "type": "number",
                    "minimum": 0,
                    "default": 2.0,
                    "description": "wall-clock seconds between progress lines, >= 0",
                },
                "max_density_deviation": {
                    "type": "number",
                    "exclusiveMinimum": 0,
                    "maximum": 1,
                    "default": 0.2,
                    "description": (
                        "the run stops when |rho/rho0 - 1| exceeds this, "
                        "0 < max_density_deviation <= 1"
                    ),
                },
                "max_mach": {
                    "anyOf": [
                        {"type": "number", "exclusiveMinimum": 0},
                        {
                            "type": "object",
                            "minProperties": 1,
                            "additionalProperties": {"type": "number", "exclusiveMinimum": 0},
                        },
                    ],
                    "default": MAX_MACH,
                    "description": (
                        "the run stops when a fluid particle's |u| / c of its phase exceeds"
                        " this (weakly compressible: c >= 10 max|u| is the design rule): a"
                        f" number > 0 for every phase, or a mapping phase name -> number > 0"
                        f" (phases not named get {MAX_MACH})"
                    ),
                },
                "check_interval": {
                    "type": "integer",
                    "minimum": 1,
                    "default": 1,
                    "description": "time steps between health checks, >= 1",
                },
            },
        },
    },
}
