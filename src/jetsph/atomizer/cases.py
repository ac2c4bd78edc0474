"""The case table of the atomizer (cases.yaml: Table 1 liquids, Table 2 cases, the scales)
and what is made from it: a case's run config for the scene `atomizer`, its derived numbers
beside the paper's, and the cost of a run (`jetsph info CASE`).

A case's run config is computed, not written by hand: the phases from the liquid and the
gas density, the sound speeds from the inflow (c >= 10 u_max, one Tait stiffness), the
velocities of the scene, the probes P0..P29 on both sides of the jet, the scale's domain and
duration. scenes/configs/atomizer.yaml is case A at the smoke scale (a test keeps them equal).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..config import ConfigError
from ..config.schema import MAX_MACH
from ..time_step import TimeStepControl
from . import numbers
from .geometry import PAPER_GEOMETRY, Geometry, layout

CASES_FILE = Path(__file__).with_name("cases.yaml")
WALL_LAYERS = 3  # the kernel support in spacings (scenes.base.WALL_LAYERS; a test checks)
LIQUID, GAS = "liquid", "gas"
PROBE_COUNT = 30
PROBE_START = 0.5e-3  # P0 downstream of the exit [m]
PROBE_STEP = 0.1e-3
COUNT_LIMIT = 4_000_000  # larger layouts are counted at twice the spacing, times 4
INFO_FIELDS = ("U_l", "Re_l", "Re_g", "We", "M", "GLR", "L_c", "U_D")


def load_table(path: str | Path = CASES_FILE) -> dict:
    """The case table, checked: every case names a liquid of the table."""
    return check_table(yaml.safe_load(Path(path).read_text(encoding="utf-8")))


CASE_KEYS = ("pressure", "gas_density", "gas_velocity", "liquid", "liquid_velocity",
             "coflow_velocity", "spacings")  # fmt: skip


def check_table(table: dict, source: str = "cases") -> dict:
    """``table``, or ConfigError naming the first case (under ``source``) that lacks a key
    of CASE_KEYS or names a liquid the table does not have."""
    for name, case in table["cases"].items():
        missing = [key for key in CASE_KEYS if key not in case]
        if missing:
            raise ConfigError(
                f"{source}.{name}: missing {', '.join(missing)}"
                f" (a case sets {', '.join(CASE_KEYS)})"
            )
        if case["liquid"] not in table["liquids"]:
            raise ConfigError(
                f"{source}.{name}.liquid: {case['liquid']!r} is not in the table's liquids;"
                f" allowed: {', '.join(table['liquids'])}"
            )
    return table


def _pick(table: Mapping, key: str, name: str) -> Mapping:
    if name not in table[key]:
        raise ConfigError(f"{key}: {name!r} is not defined; allowed: {', '.join(table[key])}")
    return table[key][name]


@dataclass(frozen=True)
class Case:
    """One case of the table at one scale and spacing, with what follows from it."""

    name: str
    scale: str
    spacing: float
    entry: Mapping
    liquid: Mapping
    table: Mapping

    @property
    def geometry(self) -> Geometry:
        return Geometry.from_scene({**PAPER_GEOMETRY, **self.table["scales"][self.scale]["scene"]})

    def inputs(self) -> numbers.Inputs:
        """The derived numbers' inputs: the paper's nozzle (Eq. 2 is of the experiment)."""
        liquid = self.liquid
        mu_l = liquid["viscosity"] if "viscosity" in liquid else liquid["apparent_viscosity"]
        return numbers.Inputs(
            rho_l=liquid["density"], rho_g=self.entry["gas_density"],
            u_l=self.entry["liquid_velocity"], u_g=self.entry["gas_velocity"], mu_l=mu_l,
            mu_g=self.table["gas"]["viscosity"], sigma=liquid["surface_tension"],
            d_l=PAPER_GEOMETRY["liquid_diameter"], e_s=PAPER_GEOMETRY["separator_thickness"],
            h_g=PAPER_GEOMETRY["gas_height"],
        )  # fmt: skip

    @property
    def gas_peak(self) -> float:
        """Largest gas inflow speed: the power-law profile's peak or the co-flow."""
        peak = numbers.power_law_peak(self.table["gas"]["profile_exponent"])
        return max(peak * self.entry["gas_velocity"], self.entry["coflow_velocity"])

    def sound_speeds(self) -> tuple[float, float]:
        """(c_liquid, c_gas): module doc of cases.yaml."""
        factor = self.table["sound_speed_factor"]
        c_gas = factor * self.gas_peak
        ratio = math.sqrt(self.entry["gas_density"] / self.liquid["density"])
        c_liq = max(c_gas * ratio, factor * numbers.LAMINAR_PEAK * self.entry["liquid_velocity"])
        return c_liq, c_gas

    def liquid_mach_limit(self) -> float:
        """run.max_mach of the liquid: MAX_MACH of the gas' sound speed, in the liquid's.

        At one Tait stiffness a liquid is compressed by the pressure the gas sets, as the gas
        is, not by its own speed: liquid torn off by the stream moves at a good part of the
        gas speed, past MAX_MACH c_liquid (6-23 m/s against c_l = 21-76 m/s at demo scale)
        with densities within 1.3 % (99th percentile) of rho0 (docs/numerics.md, "The
        atomizer"). It may move as fast as the gas may; its compression is judged by
        run.max_density_deviation."""
        c_liq, c_gas = self.sound_speeds()
        return round(MAX_MACH * c_gas / c_liq, 3)

    def phases(self) -> list[dict]:
        c_liq, c_gas = self.sound_speeds()
        liquid: dict[str, Any] = {"name": LIQUID, "density": self.liquid["density"]}
        if "cross" in self.liquid:
            liquid.update(viscosity_model="cross", cross=dict(self.liquid["cross"]))
        else:
            liquid["viscosity"] = self.liquid["viscosity"]
        liquid["sound_speed"] = round(c_liq, 3)
        gas = {
            "name": GAS,
            "density": self.entry["gas_density"],
            "viscosity": self.table["gas"]["viscosity"],
            "sound_speed": round(c_gas, 3),
        }
        return [liquid, gas]

    def config(self, directory: str | None = None) -> dict:
        """The run config of this case (raw: validate it with the scene schemas)."""
        scale = self.table["scales"][self.scale]
        scene = {"type": "atomizer", "spacing": self.spacing, **scale["scene"],
                 "liquid_velocity": self.entry["liquid_velocity"],
                 "gas_velocity": self.entry["gas_velocity"],
                 "coflow_velocity": self.entry["coflow_velocity"],
                 "gas_profile_exponent": self.table["gas"]["profile_exponent"]}  # fmt: skip
        p_back = self.table["background_factor"] * self.entry["gas_density"] * self.gas_peak**2
        fields = ["position", "velocity", "pressure", "density", "kind", "phase"]
        if "cross" in self.liquid:
            fields += ["shear_rate", "viscosity"]  # the viscosity profile of Fig. 17
        name = f"atomizer_{self.name}_{self.scale}"
        return {
            "name": name,
            "scene": scene,
            "phases": self.phases(),
            "physics": {
                **self.table.get("physics", {}),
                "background_pressure": round(p_back, 3),
                "surface_tension": [
                    {"phases": [LIQUID, GAS], "coefficient": self.liquid["surface_tension"]}
                ],
                # Eq. 16 on the liquid only: on the gas it focused the gas converging
                # behind the liquid's tip onto the axis (docs/numerics.md, "The atomizer")
                "slice_corrections": {"curvature": {"enabled": True},
                                      "cylindrical_viscosity": {"enabled": True},
                                      "radial_velocity": {"enabled": True,
                                                          "phases": [LIQUID]}},
            },  # fmt: skip
            "time": {"end": scale["end"]},
            "run": {"max_mach": {LIQUID: self.liquid_mach_limit()}},
            "output": {"directory": directory or f"results/atomizer/{name}",
                       "snapshot_interval": scale["snapshot_interval"], "fields": fields},
            "probes": probes_block(scale["probe_interval"], self.geometry.liquid_diameter),
        }  # fmt: skip

    def numbers(self) -> numbers.Numbers:
        return numbers.derived(self.inputs())

    def time_step(self) -> float:
        """The first step's time step: acoustic, viscous and capillary limits at the
        inflow's peak speed (time_step.TimeStepControl, the run's defaults)."""
        c_liq, c_gas = self.sound_speeds()
        phases = self.phases()
        mu_l = phases[0].get("viscosity") or phases[0]["cross"]["mu0"]
        nu = max(mu_l / phases[0]["density"], phases[1]["viscosity"] / phases[1]["density"])
        rho_mean = 0.5 * (phases[0]["density"] + phases[1]["density"])
        control = TimeStepControl(
            h=self.spacing, c_max=max(c_liq, c_gas), nu_max=nu,
            capillary_pairs=((self.liquid["surface_tension"], rho_mean),),
        )  # fmt: skip
        return control.dt(self.gas_peak, 0.0)

    def estimate(self, end: float | None = None) -> tuple[int, float, int, float]:
        """(particles, first time step, steps, core-hours) of a run to ``end`` (default the
        scale's) at the table's measured `speed` (particle-steps per second, one thread)."""
        n, dt = self.particles(), self.time_step()
        steps = math.ceil((end or self.table["scales"][self.scale]["end"]) / dt)
        return n, dt, steps, n * steps / self.table["speed"] / 3600.0

    def particles(self) -> int:
        """Particles of the layout (fluid, buffers, walls); above COUNT_LIMIT estimated as
        4 x the count at twice the spacing."""
        g = self.geometry
        dx = self.spacing
        factor = 1
        while g.estimated_particles(dx, WALL_LAYERS) > COUNT_LIMIT:
            dx, factor = 2.0 * dx, 4 * factor
        return factor * len(layout(g, dx, WALL_LAYERS).x)


def probes_block(interval: float, d_l: float) -> dict:
    """P0..P29 at x = 0.5 mm + k 0.1 mm on y = +D_l/2, P0_low..P29_low on y = -D_l/2."""
    lines = [{"start": [PROBE_START, s * 0.5 * d_l], "step": [PROBE_STEP, 0.0],
              "count": PROBE_COUNT} for s in (1, -1)]  # fmt: skip
    names = [f"P{k}" for k in range(PROBE_COUNT)] + [f"P{k}_low" for k in range(PROBE_COUNT)]
    return {"interval": interval, "phase": LIQUID, "lines": lines, "names": names}


def ladder(spacings: list[float], sc: Mapping, coarsest_only: bool = False) -> list[float]:
    """A case's spacings at scale ``sc``, coarsest first: its own times the scale's
    spacing_factor (only the coarsest if ``coarsest_only``). A scale with ``refinement``
    keeps the coarsest and makes each finer one that much finer than the one before, rounded
    to whole micrometres (runs are named by them): the demo's E pair is 100 and 67 um, where
    the paper's ratio of 2 would cost 8 times the coarse run (README, "Campaign")."""
    scaled = sorted((s * sc["spacing_factor"] for s in spacings), reverse=True)
    if coarsest_only:
        return scaled[:1]
    ratio = sc.get("refinement")
    if ratio is None:
        return scaled
    return [scaled[0]] + [round(scaled[0] / ratio**k * 1e6) * 1e-6 for k in range(1, len(scaled))]


def cases(
    name: str, scale: str = "demo", table: Mapping | None = None, coarsest_only: bool = False
) -> list[Case]:
    """The case `name` at `scale`, one per spacing of its ladder (or its coarsest only)."""
    table = table or load_table()
    entry = _pick(table, "cases", name)
    spacings = ladder(entry["spacings"], _pick(table, "scales", scale), coarsest_only)
    liquid = table["liquids"][entry["liquid"]]
    return [Case(name, scale, dx, entry, liquid, table) for dx in spacings]


def info_rows(case: Case) -> list[tuple[str, float, float | None]]:
    """(quantity, computed, paper or None) for the derived numbers of a case."""
    computed = case.numbers().as_dict()
    paper = dict(case.entry.get("paper", {}))
    return [(key, computed[key], paper.get(key)) for key in INFO_FIELDS]


def info_text(name: str, scale: str = "demo", table: Mapping | None = None) -> str:
    """What `jetsph info CASE` prints: the derived numbers beside Table 2 with the deviation
    of each, then per spacing the particle count, time step, steps and estimated cost."""
    table = table or load_table()
    runs = cases(name, scale, table)
    first = runs[0]
    e = first.entry
    lines = [
        f"case {name}: p = {e['pressure'] / 1e5:g} bar, rho_g = {e['gas_density']:g} kg/m3,"
        f" U_g = {e['gas_velocity']:g} m/s, liquid {e['liquid']}, U_l = {e['liquid_velocity']:g}"
        f" m/s, co-flow {e['coflow_velocity']:g} m/s",
        f"{'quantity':10s} {'computed':>12s} {'paper':>12s} {'deviation':>10s}",
    ]
    for key, value, paper in info_rows(first):
        ref = f"{paper:12.4g}" if paper is not None else f"{'-':>12s}"
        dev = f"{100.0 * (value / paper - 1.0):+9.1f}%" if paper else f"{'-':>10s}"
        lines.append(f"{key:10s} {value:12.4g} {ref} {dev}")
    mu_g = e["gas_density"] * 2.0 * PAPER_GEOMETRY["gas_height"] * e["gas_velocity"]
    if "Re_g" in e.get("paper", {}):
        lines.append(f"(Table 2's Re_g implies mu_g = {mu_g / e['paper']['Re_g']:.3g} Pa s;"
                     f" this table uses {table['gas']['viscosity']:.3g})")  # fmt: skip
    speed = table["speed"]
    lines.append(f"scale {scale} (cost at {speed / 1e6:.3g} M particle-steps/s, one thread):")
    lines.append(f"{'spacing':>10s} {'particles':>11s} {'dt':>10s} {'steps':>10s} "
                 f"{'core-hours':>12s}")  # fmt: skip
    for run in runs:
        n, dt, steps, hours = run.estimate()
        lines.append(f"{run.spacing:10.3g} {n:11d} {dt:10.3g} {steps:10d} {hours:9.3g} h")
    return "\n".join(lines)


def run_config(name: str, scale: str, spacing: float | None = None) -> dict:
    """The raw run config of case `name` at `scale` (the coarsest spacing unless given)."""
    runs = cases(name, scale)
    if spacing is None:
        return runs[0].config()
    match = [r for r in runs if math.isclose(r.spacing, spacing, rel_tol=1e-9)]
    if not match:
        allowed = ", ".join(f"{r.spacing:g}" for r in runs)
        raise ConfigError(f"spacing: {spacing:g} m is not in case {name}'s ladder at {scale};"
                          f" allowed: {allowed}")  # fmt: skip
    return copy.deepcopy(match[0].config())


def default_scene_config() -> dict:
    """The scene's shipped config (scenes/configs/atomizer.yaml): case A at the smoke scale."""
    config = run_config("A", "smoke")
    config["name"] = "atomizer"
    config["output"]["directory"] = "results/scenes/atomizer"
    return config
