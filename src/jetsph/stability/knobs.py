"""The knobs of the stability map: each maps one value onto a run config.

A knob acts on a validated run config (a copy) and is applied in the order of KNOBS, so that
the knobs that rescale the phases (density ratio, sound speed) come before those expressed
in units of them (background pressure in units of the Tait stiffness, Weber number from the
light density). The "heavy" phase is the base's reference (the liquid); the "light" one is
its surface-tension partner, or the other phase of a two-phase scene.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..config import ConfigError
from ..config.schema import RUN_SCHEMA
from ..exact_solutions import kelvin_helmholtz_wave_velocity

# The regularisation knob: the default's per-phase hyperviscosity and shifting, or none
# (the paper's method, regularisation.PAPERS_METHOD).
REGULARISATION_SETTINGS = ("auto", "none")

# The slice_corrections knob: which of the 2D-slice corrections (Eq. 14, 15a-b, 16) is on.
SLICE_CORRECTIONS = ("curvature", "cylindrical_viscosity", "radial_velocity")
SLICE_SETTINGS = ("none", *SLICE_CORRECTIONS, "all")


@dataclass(frozen=True)
class Knob:
    """One axis of the map: what it sets (doc), the values it takes and how it applies."""

    doc: str
    apply: Callable[[dict, Any, int, int], None]  # (config, value, heavy, light)
    minimum: float | None = None  # None with choices: a categorical knob
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] = ()
    integer: bool = False

    def check(self, value: object) -> str | None:
        """Why `value` is not a value of this knob (None when it is)."""
        if self.choices:
            return None if value in self.choices else f"one of {list(self.choices)}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"a number ({self.range_text()})"
        v = float(value)
        low_bad = self.minimum is not None and (
            v <= self.minimum if self.exclusive_minimum else v < self.minimum
        )
        high_bad = self.maximum is not None and v > self.maximum
        what = "an integer" if self.integer else "a number"
        fraction = self.integer and not v.is_integer()
        bad = low_bad or high_bad or math.isnan(v) or fraction
        return f"{what} {self.range_text()}" if bad else None

    def range_text(self) -> str:
        if self.choices:
            return " | ".join(self.choices)
        low = (
            ""
            if self.minimum is None
            else f"{self.minimum:g} {'<' if self.exclusive_minimum else '<='} "
        )
        high = "" if self.maximum is None else f" <= {self.maximum:g}"
        return f"{low}value{high}"


def stiffness(phase: Mapping) -> float:
    """Tait stiffness B = rho0 c^2 / gamma of a phase (Eq. 9)."""
    return phase["density"] * phase["sound_speed"] ** 2 / phase["gamma"]


def _density_ratio(config: dict, ratio: float, heavy: int, light: int) -> None:
    """rho_light = rho_heavy / ratio with the Tait stiffness B of the heavy phase (one B for
    all phases, docs/numerics.md) and each phase's kinematic viscosity kept."""
    h, g = config["phases"][heavy], config["phases"][light]
    nu = g.get("viscosity", 0.0) / g["density"]
    g["density"] = h["density"] / ratio
    g["sound_speed"] = math.sqrt(stiffness(h) * g["gamma"] / g["density"])
    if "viscosity" in g:
        g["viscosity"] = nu * g["density"]


def _viscosity_ratio(config: dict, ratio: float, heavy: int, light: int) -> None:
    """mu_light = ratio * mu_heavy (dynamic viscosities, Eq. 10 blends them)."""
    config["phases"][light]["viscosity"] = ratio * config["phases"][heavy]["viscosity"]


def _sound_speed_factor(config: dict, factor: float, heavy: int, light: int) -> None:
    """Every phase's artificial sound speed times `factor` (B times factor^2, still common)."""
    for phase in config["phases"]:
        phase["sound_speed"] *= factor


def _background_pressure(config: dict, value: float, heavy: int, light: int) -> None:
    """p_back (Eq. 9) = value * B, B the largest Tait stiffness of the phases."""
    config["physics"]["background_pressure"] = value * max(map(stiffness, config["phases"]))


def _weber(config: dict, weber: float, heavy: int, light: int) -> None:
    """Kelvin-Helmholtz layer: sigma = rho_light dU^2 lambda / We (the gas Weber number of the
    atomisation literature; the mode is stable below We_c = 2 pi (1 + rho_light/rho_heavy))."""
    sc, names = _shear_layer(config, "weber"), [p["name"] for p in config["phases"]]
    sigma = config["phases"][light]["density"] * sc["velocity_difference"] ** 2
    sigma *= sc["wavelength"] / weber
    pair = {names[heavy], names[light]}
    for entry in config["physics"]["surface_tension"]:
        if set(entry["phases"]) == pair:
            entry["coefficient"] = sigma
            return
    config["physics"]["surface_tension"].append(
        {"phases": [names[heavy], names[light]], "coefficient": sigma}
    )


def _shear_layer(config: dict, knob: str) -> dict:
    """The scene block of a shear_layer config, or a ConfigError naming the knob."""
    if config["scene"]["type"] != "shear_layer":
        raise ConfigError(
            f"stability knob {knob!r}: needs scene type shear_layer, not"
            f" {config['scene']['type']!r}"
        )
    return config["scene"]


def _gas_speed(config: dict, speed: float, heavy: int, light: int) -> None:
    """Kelvin-Helmholtz layer: the velocity jump dU (m/s) across the interface, in the
    frame of the wave (the zero-momentum frame: mean_velocity minus the density-weighted
    mean of +-dU/2, so that at a density ratio of 1000 the gas moves at about dU and the
    liquid stands). The sound speeds are kept, so the gas's Mach number grows with dU; the
    surface tension stays (a Weber knob, applied after this one, sets it for the new dU)."""
    sc = _shear_layer(config, "gas_speed")
    names = [p["name"] for p in config["phases"]]
    band = names.index(sc.get("layer_phase") or names[0])
    ambient = names.index(sc.get("ambient_phase") or names[1])
    rho = [p["density"] for p in config["phases"]]
    du = float(speed)
    sc["velocity_difference"] = du
    sc["mean_velocity"] = -kelvin_helmholtz_wave_velocity(rho[band], du / 2, rho[ambient], -du / 2)


def _resolution(config: dict, across: float, heavy: int, light: int) -> None:
    """scene.particles_across of the base (its own unit: across the box, the layer or per
    wavelength)."""
    config["scene"]["particles_across"] = int(across)


def _regularisation(config: dict, which: str, heavy: int, light: int) -> None:
    """auto: the default's per-phase hyperviscosity and shifting (regularisation.py); none:
    neither, the paper's Eq. 8a/8b."""
    physics = config["physics"]
    physics["hyperviscosity"] = "auto" if which == "auto" else 0.0
    physics.setdefault("shifting", {})["enabled"] = "auto" if which == "auto" else False


def _slice_corrections(config: dict, which: str, heavy: int, light: int) -> None:
    """Exactly the named 2D-slice correction on (none: all off; all: every one on)."""
    block = config["physics"]["slice_corrections"]
    for name in SLICE_CORRECTIONS:
        block.setdefault(name, {})["enabled"] = which in (name, "all")


def _setting(block: str, key: str) -> Callable[[dict, Any, int, int], None]:
    def apply(config: dict, value: Any, heavy: int, light: int) -> None:
        config.setdefault(block, {})[key] = value

    return apply


def _schema_knob(block: str, key: str, doc: str) -> Knob:
    """A knob that sets one config key, with the range of the run schema (one source)."""
    spec = RUN_SCHEMA["properties"][block]["properties"][key]
    exclusive = "exclusiveMinimum" in spec
    return Knob(
        doc=f"{block}.{key}: {doc}",
        apply=_setting(block, key),
        minimum=spec.get("exclusiveMinimum", spec.get("minimum")),
        maximum=spec.get("maximum"),
        exclusive_minimum=exclusive,
    )


#: name -> knob, in the order they are applied.
KNOBS: dict[str, Knob] = {
    "resolution": Knob(
        "scene.particles_across of the base", _resolution, minimum=4.0, maximum=4096.0,
        integer=True,
    ),
    "density_ratio": Knob(
        "rho_heavy / rho_light; the light phase's sound speed keeps one Tait stiffness",
        _density_ratio, minimum=1.0, maximum=1.0e4,
    ),
    "viscosity_ratio": Knob(
        "mu_light / mu_heavy (dynamic viscosities)", _viscosity_ratio, minimum=0.0,
        exclusive_minimum=True,
    ),
    "sound_speed_factor": Knob(
        "every phase's sound speed times this factor", _sound_speed_factor, minimum=0.0,
        exclusive_minimum=True,
    ),
    "background_pressure": Knob(
        "physics.background_pressure in units of the Tait stiffness B = rho0 c^2 / gamma",
        _background_pressure, minimum=0.0,
    ),
    "gas_speed": Knob(
        "Kelvin-Helmholtz layer: the velocity jump dU in m/s (sound speeds kept)", _gas_speed,
        minimum=0.0, maximum=1000.0,
    ),
    "weber": Knob(
        "Kelvin-Helmholtz layer: We = rho_light dU^2 lambda / sigma", _weber, minimum=0.0,
        exclusive_minimum=True,
    ),
    "cfl": _schema_knob("time", "cfl", "acoustic time-step factor"),
    "viscous_factor": _schema_knob("time", "viscous_factor", "viscous time-step factor"),
    "capillary_factor": _schema_knob("time", "capillary_factor", "capillary time-step factor"),
    "artificial_viscosity": _schema_knob(
        "physics", "artificial_viscosity", "Monaghan alpha (the cure of docs/numerics.md)"
    ),
    "regularisation": Knob(
        "physics.hyperviscosity and physics.shifting.enabled: auto (the default) or none (the"
        " paper's method)", _regularisation, choices=REGULARISATION_SETTINGS,
    ),
    "slice_corrections": Knob(
        "which 2D-slice correction is on (Eq. 14 curvature, Eq. 15 cylindrical_viscosity,"
        " Eq. 16 radial_velocity)",
        _slice_corrections, choices=SLICE_SETTINGS,
    ),
}  # fmt: skip


def knob_named(name: str, where: str) -> Knob:
    """The knob `name`, or a ConfigError at `where` naming the allowed knobs."""
    if name not in KNOBS:
        raise ConfigError(f"{where}: unknown knob {name!r}; allowed knobs: {', '.join(KNOBS)}")
    return KNOBS[name]


def apply_knobs(config: dict, settings: Mapping[str, Any], heavy: int, light: int) -> dict:
    """`config` with the knobs of `settings` applied in the order of KNOBS (in place)."""
    for name in settings:
        knob_named(name, "stability point")
    for name, knob in KNOBS.items():
        if name in settings:
            knob.apply(config, settings[name], heavy, light)
    return config
