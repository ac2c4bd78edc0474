"""Geometry and particle layout of the twin-fluid atomizer (paper Fig. 1 and 5).

The 2D slice through the nozzle axis: x axial (the nozzle exit, the end of the separator,
at x = 0), y radial (the axis at y = 0), both halves. From the axis outwards, for x < 0:
- the liquid duct |y| < R_l = D_l/2 over -L_l < x < 0 (L_l = 1 D_l);
- the separator (lip) R_l < |y| < R_i = R_l + e_s over the whole gas duct;
- the gas annulus R_i < |y| < R_g = R_i + H_g over -L_g < x < 0 (L_g = 6 D_l);
- the nozzle body R_g < |y| < R_o = R_g + nozzle_wall, whose tip is chamfered: a flat land
  R_g < |y| < R_g + tip_land at x = 0, then the chamfer at chamfer_angle from the axis back
  to the outer radius R_o;
- the cavity: from its back wall at x_back = -nozzle_protrusion (the nozzle tip protrudes
  into it) to the outlet at x_out = x_back + cavity_length, of half-height cavity_height at
  the back; its side walls open at cavity_half_angle;
- the entrainment co-flow slit R_o < |y| < R_o + H_e in the back wall.

Choices the paper leaves open (its Fig. 5 is a sketch without dimensions), with defaults in
the scene config: the nozzle wall thickness, the tip land and chamfer angle, the protrusion,
the cavity height and side-wall angle (with the defaults the layout has 5.80 M particles
at 20 um, the paper 5.83 M), the back wall (a slip wall, as the side walls: it is outside
the dashed rectangle of no-slip walls in the paper's Fig. 5).

Particles are laid out on lattices fitted to the walls (`layout`): x on (i + 1/2) dx from the
exit plane; upstream of it y in bands, each anchored at its lower wall: the liquid rows
(j + 1/2) dx from the axis, the gas rows from the separator's gas face, the outer rows from
the annulus' outer wall; downstream of it the rows (j + 1/2) dx from the axis. Lengths are
snapped to whole spacings (the separator thickness too where it is one spacing or more; a
thinner one is kept as given), so every fluid row lies half a spacing from its walls and the
inflow buffers' rows continue the ducts' rows. Wall particles are the lattice points inside
a solid within `wall_layers` spacings of a fluid or buffer point (the kernel support, 3 h).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial import cKDTree

from ..config import ConfigError

# Region codes of a layout point.
LIQUID, GAS, NO_SLIP_WALL, SLIP_WALL, LIP = 0, 1, 2, 3, 4
INLET_LIQUID, INLET_GAS, INLET_COFLOW, OUTLET = 5, 6, 7, 8
OUTSIDE = -1
REGION_NAMES = {
    LIQUID: "liquid", GAS: "gas", NO_SLIP_WALL: "no-slip wall", SLIP_WALL: "slip wall",
    LIP: "separator", INLET_LIQUID: "liquid inlet buffer", INLET_GAS: "gas inlet buffer",
    INLET_COFLOW: "co-flow inlet buffer", OUTLET: "outlet buffer",
}  # fmt: skip
BUFFER_REGIONS = (INLET_LIQUID, INLET_GAS, INLET_COFLOW, OUTLET)
MIN_ROWS = 2  # fluid rows across the liquid duct's half and across the gas annulus

# Dimensions of the scene block [m or deg], in the order of the docs.
LENGTHS = (
    "liquid_diameter", "separator_thickness", "gas_height", "liquid_duct_length",
    "gas_duct_length", "nozzle_wall", "tip_land", "nozzle_protrusion", "cavity_length",
    "cavity_height", "coflow_height",
)  # fmt: skip
ANGLES = ("chamfer_angle", "cavity_half_angle")


@dataclass(frozen=True)
class Geometry:
    """The atomizer's dimensions [m] and angles [deg]; see the module doc."""

    liquid_diameter: float
    separator_thickness: float
    gas_height: float
    liquid_duct_length: float
    gas_duct_length: float
    nozzle_wall: float
    tip_land: float
    chamfer_angle: float
    nozzle_protrusion: float
    cavity_length: float
    cavity_height: float
    cavity_half_angle: float
    coflow_height: float

    @classmethod
    def from_scene(cls, scene: Mapping) -> Geometry:
        """The geometry of a scene block, checked (ConfigError naming the field)."""
        geom = cls(**{k: float(scene[k]) for k in (*LENGTHS, *ANGLES)})
        geom.check()
        return geom

    # -- derived dimensions ---------------------------------------------------------------
    @property
    def r_l(self) -> float:
        """Liquid duct radius D_l / 2."""
        return 0.5 * self.liquid_diameter

    @property
    def r_i(self) -> float:
        """Inner radius of the gas annulus (the separator's gas face)."""
        return self.r_l + self.separator_thickness

    @property
    def r_g(self) -> float:
        """Outer radius of the gas annulus, D_g / 2."""
        return self.r_i + self.gas_height

    @property
    def r_o(self) -> float:
        """Outer radius of the nozzle body."""
        return self.r_g + self.nozzle_wall

    @property
    def chamfer_length(self) -> float:
        """Axial length of the chamfer from the tip land to the outer radius."""
        return (self.nozzle_wall - self.tip_land) / math.tan(math.radians(self.chamfer_angle))

    @property
    def x_back(self) -> float:
        """The cavity's back wall (the co-flow inlet)."""
        return -self.nozzle_protrusion

    @property
    def x_out(self) -> float:
        """The outlet."""
        return self.x_back + self.cavity_length

    @property
    def coflow_top(self) -> float:
        return self.r_o + self.coflow_height

    def side_wall(self, x: np.ndarray | float) -> np.ndarray | float:
        """Radius of the cavity's side wall at x: it opens at cavity_half_angle up to the
        outlet and runs parallel to the axis beside the outlet's buffer."""
        return self.cavity_height + (np.minimum(x, self.x_out) - self.x_back) * math.tan(
            math.radians(self.cavity_half_angle)
        )

    def nozzle_surface(self, x: np.ndarray) -> np.ndarray:
        """Outer radius of the nozzle at x <= 0 (the chamfer near the tip)."""
        tip = self.r_g + self.tip_land
        slope = math.tan(math.radians(self.chamfer_angle))
        return np.minimum(self.r_o, tip - np.minimum(x, 0.0) * slope)

    # -- checks ---------------------------------------------------------------------------
    def check(self) -> None:
        """Bad geometry, one ConfigError naming the scene field (lengths > 0 and angles in
        range are the schema's)."""

        def fail(field: str, why: str, allowed: str) -> None:
            raise ConfigError(f"scene.{field}: {why}; allowed: {allowed}")

        if self.separator_thickness >= self.gas_height:
            fail("separator_thickness", f"{self.separator_thickness:g} m is not thinner than"
                 f" the gas annulus (gas_height = {self.gas_height:g} m)",
                 "separator_thickness < gas_height")  # fmt: skip
        if self.liquid_duct_length > self.gas_duct_length:
            fail("liquid_duct_length", f"{self.liquid_duct_length:g} m reaches upstream of the"
                 f" gas duct (gas_duct_length = {self.gas_duct_length:g} m)",
                 "liquid_duct_length <= gas_duct_length")  # fmt: skip
        if self.tip_land >= self.nozzle_wall:
            fail("tip_land", f"{self.tip_land:g} m leaves no chamfer on a nozzle wall of"
                 f" {self.nozzle_wall:g} m", "tip_land < nozzle_wall")  # fmt: skip
        if self.chamfer_length > self.nozzle_protrusion:
            fail("nozzle_protrusion", f"{self.nozzle_protrusion:g} m is shorter than the"
                 f" chamfer ({self.chamfer_length:.4g} m at {self.chamfer_angle:g} deg)",
                 f"nozzle_protrusion >= {self.chamfer_length:.4g} m")  # fmt: skip
        if self.nozzle_protrusion >= self.gas_duct_length:
            fail("nozzle_protrusion", f"{self.nozzle_protrusion:g} m puts the cavity's back"
                 f" wall upstream of the gas inlet (gas_duct_length = {self.gas_duct_length:g}"
                 " m)", "nozzle_protrusion < gas_duct_length")  # fmt: skip
        if self.x_out <= 0.0:
            fail("cavity_length", f"the outlet at x = {self.x_out:g} m lies inside the nozzle"
                 " (its tip is at x = 0)",
                 f"cavity_length > nozzle_protrusion = {self.nozzle_protrusion:g} m")  # fmt: skip
        if self.coflow_top > self.cavity_height:
            fail("coflow_height", f"the co-flow slit reaches y = {self.coflow_top:g} m, beyond"
                 f" the cavity (cavity_height = {self.cavity_height:g} m)",
                 f"coflow_height <= cavity_height - {self.r_o:g} m")  # fmt: skip

    def check_spacing(self, dx: float) -> None:
        """Enough rows across the ducts at spacing dx (ConfigError naming scene.spacing)."""
        rows = {"liquid duct half": self.r_l / dx, "gas annulus": self.gas_height / dx,
                "co-flow slit": self.coflow_height / dx}  # fmt: skip
        for what, n in rows.items():
            if round(n) < MIN_ROWS:
                raise ConfigError(
                    f"scene.spacing: {dx:g} m gives {n:.3g} rows across the {what}; allowed:"
                    f" at least {MIN_ROWS} rows (spacing <= {min(rows.values()) * dx / 2:g} m)"
                )

    def snapped(self, dx: float) -> Geometry:
        """The geometry the lattice of spacing dx holds: lengths in whole spacings (at least
        one); the separator as given where it is thinner than a spacing, else in whole
        spacings too (a wall with sides holds its end's volume right only for whole
        spacings: at 1.5 spacings, case E at 67 um, the lip's end drew gas into itself and
        compressed it by 20 % at 174 us); the chamfer angle follows the snapped walls."""
        self.check_spacing(dx)

        def whole(v: float) -> float:
            return max(1, round(v / dx)) * dx

        e = self.separator_thickness
        return replace(
            self, liquid_diameter=2.0 * whole(self.r_l),
            separator_thickness=e if e < dx else whole(e),
            **{k: whole(getattr(self, k)) for k in LENGTHS if k not in
               ("liquid_diameter", "separator_thickness")},
        )  # fmt: skip

    def estimated_particles(self, dx: float, wall_layers: int) -> int:
        """An upper bound of the particle count: the bounding box of the layout / dx^2."""
        x0, x1, y1 = self.extent(dx, wall_layers)
        return int(math.ceil((x1 - x0) * 2.0 * y1 / dx**2))

    def extent(self, dx: float, wall_layers: int) -> tuple[float, float, float]:
        """x_min, x_max and the largest |y| of the layout's points (buffers and walls in)."""
        reach = 2 * wall_layers * dx  # a buffer of wall_layers, then walls beside it
        x0 = min(-self.gas_duct_length, self.x_back) - reach
        x1 = self.x_out + reach
        return x0, x1, float(self.side_wall(x1)) + wall_layers * dx


@dataclass(frozen=True)
class Boundary:
    """An open boundary: the segment from `origin` along the tangent (-n_y, n_x) over
    `width`, `normal` pointing into the fluid; `fluid` is 'liquid' or 'gas', `profile` the
    shape of its inflow ('parabolic', 'power_law', 'uniform') or 'outflow'."""

    name: str
    origin: tuple[float, float]
    normal: tuple[float, float]
    width: float
    fluid: str
    profile: str

    @property
    def end(self) -> tuple[float, float]:
        (ox, oy), (nx, ny) = self.origin, self.normal
        return (ox - ny * self.width, oy + nx * self.width)


def boundaries(g: Geometry) -> list[Boundary]:
    """The inlets and the outlet of a (snapped) geometry, in this order: the liquid inlet
    across the duct, the gas inlets (upper, lower), the co-flow slits (upper, lower), the
    outlet across the cavity."""
    y_out = float(g.side_wall(g.x_out))
    xl, xg = -g.liquid_duct_length, -g.gas_duct_length
    return [
        Boundary("liquid_inlet", (xl, -g.r_l), (1.0, 0.0), 2.0 * g.r_l, "liquid", "parabolic"),
        Boundary("gas_inlet_upper", (xg, g.r_i), (1.0, 0.0), g.gas_height, "gas", "power_law"),
        Boundary("gas_inlet_lower", (xg, -g.r_g), (1.0, 0.0), g.gas_height, "gas", "power_law"),
        Boundary("coflow_upper", (g.x_back, g.r_o), (1.0, 0.0), g.coflow_height, "gas",
                 "uniform"),
        Boundary("coflow_lower", (g.x_back, -g.coflow_top), (1.0, 0.0), g.coflow_height, "gas",
                 "uniform"),
        Boundary("outlet", (g.x_out, y_out), (-1.0, 0.0), 2.0 * y_out, "gas", "outflow"),
    ]  # fmt: skip


def classify(g: Geometry, x: np.ndarray, y: np.ndarray, depth: float) -> np.ndarray:
    """Region code of points (x, |y|) of a snapped geometry; `depth` is the buffers' depth.
    The separator's own points are made by `separator_points`, so LIP only marks where no
    lattice point may lie."""
    y = np.abs(y)
    in_nozzle = (x < 0.0) & (y < g.nozzle_surface(x))
    xl, xg = -g.liquid_duct_length, -g.gas_duct_length
    side = g.side_wall(x)
    conditions = [
        (y < g.r_l) & (x > xl) & (x < 0.0),  # liquid duct
        (y < g.r_l) & (x > xl - depth) & (x < 0.0),  # its inflow buffer
        (y < g.r_l) & (x < 0.0) & (x > xg - depth),  # the nozzle behind it
        (y <= g.r_i) & (x < 0.0),  # the separator
        (y < g.r_g) & (x > xg) & (x < 0.0),  # gas annulus
        (y < g.r_g) & (x > xg - depth) & (x < 0.0),  # its inflow buffer
        (y < g.r_g) & (x < 0.0),  # behind it
        in_nozzle & (x > xg - depth),  # nozzle body
        (y >= g.r_o) & (y < g.coflow_top) & (x <= g.x_back) & (x > g.x_back - depth),
        (y >= g.r_o) & (y < g.coflow_top) & (x <= g.x_back),  # behind the co-flow buffer
        (x <= g.x_back) & (y >= g.coflow_top) & (x > xg - depth),  # back wall
        (x > g.x_back) & (y >= side),  # side walls
        (x > g.x_back) & (x < g.x_out) & ~in_nozzle,  # cavity
        (x >= g.x_out) & (x < g.x_out + depth),  # outlet buffer
    ]
    codes = [LIQUID, INLET_LIQUID, NO_SLIP_WALL, LIP, GAS, INLET_GAS, OUTSIDE, NO_SLIP_WALL,
             INLET_COFLOW, OUTSIDE, SLIP_WALL, SLIP_WALL, GAS, OUTLET]  # fmt: skip
    return np.select(conditions, codes, default=OUTSIDE).astype(np.int8)


@dataclass(frozen=True)
class Layout:
    """Points of the upper and lower halves: positions, region codes, and the snapped
    geometry and open boundaries they were made for."""

    x: np.ndarray
    y: np.ndarray
    region: np.ndarray
    geometry: Geometry
    boundaries: list[Boundary]
    dx: float

    def count(self, *regions: int) -> int:
        return int(np.isin(self.region, regions).sum())


def _rows(g: Geometry, dx: float, y_max: float) -> np.ndarray:
    """Lattice rows y > 0 of the upper half upstream of the exit: the liquid rows from the
    axis, the gas rows from the separator's gas face, the outer rows from the annulus'
    outer wall (the separator's own points: separator_points)."""
    liquid = (np.arange(round(g.r_l / dx)) + 0.5) * dx
    gas = g.r_i + (np.arange(round(g.gas_height / dx)) + 0.5) * dx
    outer = g.r_g + (np.arange(int(math.ceil((y_max - g.r_g) / dx))) + 0.5) * dx
    return np.concatenate([liquid, gas, outer])


def separator_points(g: Geometry, dx: float, x0: float) -> tuple[np.ndarray, np.ndarray]:
    """The separator (lip) of the upper half as ordinary wall particles from x0 to the exit:
    rows that fill its thickness (at least one row, so a lip thinner than a spacing is still
    a wall), at the lattice's columns. Thinner than the kernel support, such a lip lets the
    liquid and the gas see each other through it: walls with sides (models.SidedWalls)
    replace it where they are available."""
    n = max(1, int(round(g.separator_thickness / dx)))
    ys = g.r_l + (np.arange(n) + 0.5) * (g.separator_thickness / n)
    xs = -(np.arange(int(round(-x0 / dx))) + 0.5) * dx
    X, Y = np.meshgrid(xs, ys)
    return X.ravel(), Y.ravel()


def layout(geometry: Geometry, dx: float, wall_layers: int) -> Layout:
    """The atomizer's points at spacing dx (module doc): fluid, buffers (one wall_layers deep,
    where the open boundaries' buffers go), walls within wall_layers spacings of them."""
    g = geometry.snapped(dx)
    depth = wall_layers * dx
    x0, x1, y_max = g.extent(dx, wall_layers)
    cols = (np.arange(math.floor(x0 / dx), math.ceil(x1 / dx)) + 0.5) * dx
    # Upstream of the exit the rows of the bands; downstream the rows from the axis, so that
    # the cavity has no gap where the separator's rows end (a shift at x = 0 instead).
    X, Y = np.meshgrid(cols[cols < 0.0], _rows(g, dx, y_max))
    X2, Y2 = np.meshgrid(cols[cols > 0.0], (np.arange(math.ceil(y_max / dx)) + 0.5) * dx)
    x, y = np.concatenate([X.ravel(), X2.ravel()]), np.concatenate([Y.ravel(), Y2.ravel()])
    region = classify(g, x, y, depth)
    keep = (region != OUTSIDE) & (region != LIP)
    x, y, region = x[keep], y[keep], region[keep]
    open_ = ~np.isin(region, (NO_SLIP_WALL, SLIP_WALL))
    near = cKDTree(np.column_stack([x[open_], y[open_]]))
    solid = np.flatnonzero(~open_)
    dist, _ = near.query(np.column_stack([x[solid], y[solid]]), distance_upper_bound=1.5 * depth)
    wall = np.ones(len(x), dtype=bool)
    wall[solid] = dist <= depth * (1.0 + 1e-9)
    lx, ly = separator_points(g, dx, -g.gas_duct_length - depth)
    x = np.concatenate([x[wall], lx])
    y = np.concatenate([y[wall], ly])
    region = np.concatenate([region[wall], np.full(len(lx), LIP, dtype=np.int8)])
    # Both halves: the lower one mirrors the upper one about the axis.
    return Layout(
        np.concatenate([x, x]), np.concatenate([y, -y]), np.concatenate([region, region]),
        g, boundaries(g), dx,
    )  # fmt: skip


def nearest_fluid(lay: Layout, points: np.ndarray) -> np.ndarray:
    """For each point, the region (LIQUID or GAS, buffers counted as their fluid) of the
    nearest fluid or buffer point of the layout: the phase a wall particle serves."""
    fluid_of = {LIQUID: LIQUID, INLET_LIQUID: LIQUID, GAS: GAS, INLET_GAS: GAS,
                INLET_COFLOW: GAS, OUTLET: GAS}  # fmt: skip
    pick = np.isin(lay.region, list(fluid_of))
    _, index = cKDTree(np.column_stack([lay.x[pick], lay.y[pick]])).query(points)
    codes = lay.region[pick][index]
    return np.where(np.isin(codes, (LIQUID, INLET_LIQUID)), LIQUID, GAS).astype(np.int8)


# The paper's nozzle and cavity (its "Experiment" and "Numerical setup"; the dimensions it
# does not give are this scene's choices, module doc) [m, deg].
PAPER_GEOMETRY = {
    "liquid_diameter": 2.0e-3, "separator_thickness": 1.0e-4, "gas_height": 1.6e-3,
    "liquid_duct_length": 2.0e-3, "gas_duct_length": 1.2e-2, "nozzle_wall": 1.0e-3,
    "tip_land": 2.0e-4, "chamfer_angle": 45.0, "nozzle_protrusion": 2.0e-3,
    "cavity_length": 4.0e-2, "cavity_height": 2.1e-2, "cavity_half_angle": 20.0,
    "coflow_height": 8.0e-3,
}  # fmt: skip
