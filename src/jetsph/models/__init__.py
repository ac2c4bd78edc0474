"""Models: what a scene can ask for. Each declares its fields, stage and parameters.

A scene returns a list of models; the builder allocates the union of their fields and
derives the frozen flags the kernels are compiled for, so physics that no model asks for is
neither allocated nor computed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..particles import FieldSpec


@dataclass(frozen=True)
class Model:
    """Base: a named piece of physics acting in the stages it names (step.STAGE_ORDER, or
    'update' for the kick-drift-kick); the stepper runs only the stages some model names."""

    stages: ClassVar[tuple[str, ...]] = ()

    def fields(self) -> tuple[FieldSpec, ...]:
        return ()


@dataclass(frozen=True)
class TaitEOS(Model):
    """Density by summation (Eq. 6) and Tait pressure (Eq. 9) per phase, and the form of
    the pressure force: 'sum' is the paper's Eq. 8a, -sum_b V_b (p_a + p_b) grad W_ab;
    'density_weighted' the inter-particle averaged pressure of Hu & Adams (2006) that
    Adami, Hu & Adams (2010) pair with their density-weighted colour gradient,
    -1/V_a sum_b (V_a^2 + V_b^2) (rho_b p_a + rho_a p_b)/(rho_a + rho_b) grad W_ab. Both are
    the same within one phase (rho_a = rho_b, V_a = V_b); across a density jump the second
    lets each side see the light phase's pressure, where the density-weighted surface
    force puts the interface (see docs/numerics.md)."""

    stages: ClassVar[tuple[str, ...]] = ("density",)
    pressure_operator: str = "sum"
    # 'limited' / 'full': the pair pressure p_a + p_b becomes 2 P* of the acoustic Riemann
    # problem (Zhang, Hu & Adams 2017; kernels.forces.riemann_pressure_jump)
    riemann: str = "none"


@dataclass(frozen=True)
class ContinuityDensity(Model):
    """The density as a state integrated in time instead of Eq. 6 (not in the paper):
      d rho_a/dt = rho_a sum_b V_b (u_a - u_b) . grad W_ab
                   + 2 delta h c_a sum_b V_b (rho_a - rho_b) F_ab   (fluid pairs b only)
    with V_b = m_b / rho_b, a wall neighbour taking its prescribed velocity; the second term
    is the density diffusion of Molteni & Colagrossi (2009), the delta-SPH term of Antuono
    et al. (2010) without its renormalised-gradient correction. V_a = m_a / rho_a and Eq. 9
    follow as with Eq. 6 (kernels/continuity.py). The start is Eq. 6's density. rho
    becomes part of the restart state, with the rate of the last step (the first half kick
    of the next uses it)."""

    stages: ClassVar[tuple[str, ...]] = ("density", "update")
    diffusion: float = 0.1  # delta

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("rho", state=True, doc="density [kg/m^3] (continuity equation)"),
            FieldSpec("drho", state=True, doc="d rho/dt [kg/(m^3 s)] of the last density pass"),
        )


@dataclass(frozen=True)
class NewtonianViscosity(Model):
    """Viscous force with the inter-particle viscosity of Eq. 10.

    operator 'monaghan' is the paper's Eq. 8b, K sum V_b mu_ab (u_ab.r_ab)/(r^2+eta^2) grad W;
    'morris' is mu_ab times the Laplacian of Eq. 5b (Brookshaw 1985; Morris, Fox & Zhu 1997),
    2 sum V_b mu_ab F_ab u_ab. Both give
    the Laplacian for a divergence-free field in the continuum limit; see docs/numerics.md
    for why the default is 'morris' (lattice error of Eq. 8b at h = dx).

    interface 'harmonic' gives a pair of two phases 2 mu_a mu_b / (mu_a + mu_b) (Hu & Adams
    2006) in place of Eq. 10, 'eq10' keeps the paper's; a scene of one phase has no such pair
    and takes 'eq10' (the same pass, nothing to select).
    """

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    operator: str = "morris"
    interface: str = "eq10"


def ramp_factor(t: float, ramp: float) -> float:
    """(sin((t/ramp - 1/2) pi) + 1) / 2 while t < ramp, then 1 (Adami et al. 2012): from 0
    to 1 with zero slope at both ends."""
    if t >= ramp:
        return 1.0
    return 0.5 * (math.sin((t / ramp - 0.5) * math.pi) + 1.0)


def ramp_integral(t: float, ramp: float) -> float:
    """The integral of ramp_factor from 0 to t: t/2 - ramp sin(pi t/ramp) / (2 pi) while
    t < ramp, then t - ramp/2."""
    if t >= ramp:
        return t - 0.5 * ramp
    return 0.5 * t - ramp * math.sin(math.pi * t / ramp) / (2.0 * math.pi)


@dataclass(frozen=True)
class BodyForce(Model):
    """Uniform body force g [m/s^2], ramped as in Adami et al. (2012) over `ramp` seconds."""

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    g: tuple[float, float] = (0.0, 0.0)
    ramp: float = 0.0

    def at(self, t: float) -> tuple[float, float]:
        """g(t) = g ramp_factor(t, ramp)."""
        if t >= self.ramp:
            return self.g
        f = ramp_factor(t, self.ramp)
        return (f * self.g[0], f * self.g[1])


@dataclass(frozen=True)
class AdamiWalls(Model):
    """Generalized wall boundary (Adami, Hu & Adams 2012) with prescribed wall velocity."""

    stages: ClassVar[tuple[str, ...]] = ("walls",)
    pressure: str = "extrapolated"  # or 'mirrored', 'summation' (kernels/walls.py)

    def fields(self) -> tuple[FieldSpec, ...]:
        velocity = (
            FieldSpec("u_wall", state=True, doc="prescribed wall velocity x [m/s]"),
            FieldSpec("v_wall", state=True, doc="prescribed wall velocity y [m/s]"),
        )
        if self.pressure != "summation":
            return velocity
        fill = FieldSpec(
            "wall_fill", state=True, fill=math.nan,
            doc="constant part of a wall particle's Eq. 6 sum [1/m^2] (wall_pressure summation)",
        )  # fmt: skip
        return (*velocity, fill)


@dataclass(frozen=True)
class WallBody:
    """A thin wall (a lip): its mid-line as a polyline of (x, y) points [m] and its thickness
    [m]. Wall particles of the body carry its index and the side they serve (+1: the left of
    the polyline's direction, -1: the right)."""

    points: tuple[tuple[float, float], ...]
    thickness: float

    def __post_init__(self) -> None:
        pts = self.points
        if len(pts) < 2 or any(a == b for a, b in zip(pts[:-1], pts[1:], strict=True)):
            raise ValueError(f"wall body {pts}: needs two or more points, none repeated")
        if not self.thickness > 0.0:
            raise ValueError(f"wall body thickness {self.thickness}: must be > 0")


@dataclass(frozen=True)
class SidedWalls(Model):
    """Walls with sides: a wall thinner than twice the kernel support (WallBody) has, on each
    side, a full support of wall particles that serve that side's fluid only (ghost layers
    that may overlap the other side in space), and no pair of particles sees through it: a
    pair whose segment crosses a body's mid-line is dropped from the neighbour lists
    (kernels/visibility.py), so every pass after the neighbour search is that of the plain
    Adami walls. A wall particle of a body is seen at the point of the body's surface on
    its side nearest to it (see docs/numerics.md "Walls")."""

    stages: ClassVar[tuple[str, ...]] = ("neighbours",)
    bodies: tuple[WallBody, ...] = ()

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("body", "int16", state=True, doc="thin wall body (-1: none)", fill=-1),
            FieldSpec("side", "int8", state=True, doc="side served: +1 left, -1 right"),
        )


@dataclass(frozen=True)
class ParticleShifting(Model):
    """Particle shifting after each step, dr = -D grad C (Lind et al. 2012), with the
    diffusion coefficient D = coefficient * h * |u|_max * dt of Skillen et al. (2013) and
    |dr| <= max_shift * h. Not part of the paper's method: an option against the particle
    disorder of standard SPH in flows with stagnation points (Taylor-Green vortex), and
    with the hyperviscosity the default's regularisation of a phase whose viscosity is small
    at the particle scale (regularisation.py). `phases`: whether each phase is shifted
    (empty: all); with `reynolds_switch`, a phase only while its particle Reynolds number
    reaches regularisation.REYNOLDS_ON."""

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    coefficient: float = 0.5
    max_shift: float = 0.1
    phases: tuple[bool, ...] = ()
    reynolds_switch: bool = False


@dataclass(frozen=True)
class TransportVelocity(Model):
    """Transport-velocity formulation (Adami, Hu & Adams 2013, JCP 241): particles are
    advected with u~ = u + dt/2 a~ (their Eq. 14), where the transport acceleration
      a~_a = -2 p_tv / rho_a sum_b V_b grad W_ab
    is the background pressure p_tv acting on the advection only (their Eq. 13, in the form
    of Eq. 8a: on a uniform lattice the sum is zero), and the momentum equation gains the
    divergence of the extra stress A = rho u (x) (u~ - u) of that advection (their Eq. 8),
      f_A = sum_b V_b (A_a + A_b) . grad W_ab   (fluid pairs; antisymmetric like Eq. 8a).
    Not in the paper: it keeps the lattice regular without the stiff repulsion that a
    background pressure in Eq. 8a puts on the momentum; measured in the air channels it is
    no cure for their velocity noise (docs/numerics.md, air at atomizer speeds)."""

    stages: ClassVar[tuple[str, ...]] = ("forces", "update")
    background_pressure: float = 0.0

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("tax", state=True, doc="transport acceleration x [m/s^2] (Adami 2013)"),
            FieldSpec("tay", state=True, doc="transport acceleration y [m/s^2]"),
            FieldSpec("tu", doc="transport velocity minus velocity, x [m/s], of the drift"),
            FieldSpec("tv", doc="transport velocity minus velocity, y [m/s]"),
        )


@dataclass(frozen=True)
class SurfaceTensionCSF(Model):
    """Continuum surface force f = -sigma kappa grad C (paper Eq. 8c) after Adami, Hu &
    Adams (2010): density-weighted colour gradient (their Eq. 14-15), normal, curvature by
    the reproducing divergence (their Eq. 20). Coefficients per phase pair come from the
    phase table; only scenes with a surface-tension pair carry these fields."""

    stages: ClassVar[tuple[str, ...]] = ("interface", "curvature", "forces")

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("cx", doc="colour gradient x [1/m], into the partner phase"),
            FieldSpec("cy", doc="colour gradient y [1/m]"),
            FieldSpec("nx", doc="interface normal x (0 where not reliable)"),
            FieldSpec("ny", doc="interface normal y"),
            FieldSpec("kappa", doc="interface curvature [1/m], > 0 for a convex phase"),
        )


@dataclass(frozen=True)
class VelocityDamping(Model):
    """Damped start: u <- u exp(-dt / timescale) after each step with t < duration. Not in
    the paper; lets a scene that starts off its discrete equilibrium (e.g. a lattice droplet,
    whose staircase interface excites an undamped acoustic breathing at a density ratio of
    1000) settle before it is measured."""

    stages: ClassVar[tuple[str, ...]] = ("update",)
    duration: float = 0.0
    timescale: float = 0.01


@dataclass(frozen=True)
class ArtificialViscosity(Model):
    """Artificial viscosity of Monaghan (1992) on approaching pairs, not in the paper:
      f_a += sum_b V_b 2 rho_a rho_b / (rho_a + rho_b) alpha h c_ab
             (u_ab . r_ab) / (r_ab^2 + 0.01 h^2) grad W_ab    where u_ab . r_ab < 0,
    c_ab the mean of the phases' sound speeds; the density factor is the harmonic mean of
    Eq. 10, so a liquid/gas pair is damped at the gas's density. An option against the
    acoustic instability of a gas layer between a wall and a liquid (docs/numerics.md)."""

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    alpha: float = 0.0


@dataclass(frozen=True)
class HyperViscosity(Model):
    """Sixth-order hyperviscosity, not in the paper: the momentum gains
      f_a += C h^4 lap(mu lap(lap(u)))_a,  the Laplacian that of the viscous term (Morris,
    Fox & Zhu 1997) within a phase and with no-slip walls, mu_ab of Eq. 10 in the last one
    (kernels/hyperviscosity.py),
    so that a mode of wavenumber k decays at nu k^2 (1 + C (k h)^4) instead of nu k^2: 0.6 %
    more at 32 particles per wavelength and C = 4, while the lattice's checkerboard decays
    at 1 + 15 C times its viscous rate. An option against the particle noise that a
    sustained shear at a particle Reynolds number U h / nu of hundreds grows into a break
    (docs/numerics.md, air at atomizer speeds); it scales with each pair's own viscosity,
    so an inviscid phase gets none. `coefficients`: C per phase (a pair's is its phase's:
    the terms act within a phase; 0: none), as regularisation.py chooses them; with
    `reynolds_switch`, a phase's C acts only while its particle Reynolds number reaches
    regularisation.REYNOLDS_ON."""

    stages: ClassVar[tuple[str, ...]] = ("hyperviscosity", "forces")
    coefficients: tuple[float, ...] = ()  # C per phase
    reynolds_switch: bool = False

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("lap_u", doc="lap(u) [1/(m s)] of the hyperviscosity"),
            FieldSpec("lap_v", doc="lap(v) [1/(m s)]"),
            FieldSpec("bilap_u", doc="lap(lap(u)) [1/(m^3 s)] of the hyperviscosity"),
            FieldSpec("bilap_v", doc="lap(lap(v)) [1/(m^3 s)]"),
        )


# The corrected velocity gradient (Eq. 13) of the velocity-gradient stage, one spec per
# component shared by every model that reads it (the store holds each field once).
VELOCITY_GRADIENT = {
    name: FieldSpec(name, doc=f"{name[:2]}/{name[2:]} [1/s] (Eq. 13)")
    for name in ("dudx", "dudy", "dvdx", "dvdy")
}


@dataclass(frozen=True)
class BalsaraSwitch(Model):
    """Balsara's (1995) switch on the artificial viscosity: alpha is multiplied by the mean
    over the pair of f = |div u| / (|div u| + |curl u| + 1e-4 c / h), from the corrected
    velocity gradient of the velocity-gradient stage (Eq. 13), so that a shear flow
    (div u = 0, curl u = -du/dy) is not damped and particle noise (compressive) is."""

    stages: ClassVar[tuple[str, ...]] = ("velocity_gradient",)

    def fields(self) -> tuple[FieldSpec, ...]:
        return tuple(VELOCITY_GRADIENT.values())


# Cross constants of liquid L2 (CMC, Table 1). The paper's text gives "tau and m ... 0.630
# and 6.02e-3"; in that order the viscosity is nearly constant (0.21-0.22 Pa s over 1-1e6
# 1/s), against its Fig. 2. tau = 6.02e-3 s and m = 0.630 give Fig. 2 (see SPEC.md and
# docs/numerics.md), so those are the defaults; both are configurable per phase.
CROSS_TAU = 6.02e-3  # s
CROSS_M = 0.630
L2_CROSS = {"mu0": 0.420, "mu_inf": 0.018, "tau": CROSS_TAU, "m": CROSS_M}


@dataclass(frozen=True)
class CrossViscosity(Model):
    """Shear-thinning viscosity of Eq. 1 per particle of a Cross phase, from the shear rate
    of the trace-free strain rate (Eq. 11, 12) of the SPH velocity gradient (Eq. 13), in a
    stage before the force pass (kernels/rheology.py). The force pass then reads mu_a, mu_b
    per particle in Eq. 10. Only scenes with a Cross phase carry it: Newtonian scenes have
    neither the fields nor the stage, and the force pass is compiled without them."""

    stages: ClassVar[tuple[str, ...]] = ("velocity_gradient",)

    def fields(self) -> tuple[FieldSpec, ...]:
        return (
            FieldSpec("shear_rate", doc="shear rate of Eq. 12 [1/s] (Cross phases; else 0)"),
            FieldSpec("mu", doc="dynamic viscosity [Pa s] (Eq. 1 or the phase's constant)"),
        )


@dataclass(frozen=True)
class CylindricalViscosity(Model):
    """The cylindrical Laplacian of a 2D slice of a round jet (Eq. 15a, b), axis y = 0: the
    viscous force gains mu_a eps_y ((1/y) du/dy, (1/y) dv/dy - v/y^2), eps_y of Eq. 14, with
    du/dy and dv/dy from the velocity-gradient stage."""

    stages: ClassVar[tuple[str, ...]] = ("velocity_gradient",)

    def fields(self) -> tuple[FieldSpec, ...]:
        return (VELOCITY_GRADIENT["dudy"], VELOCITY_GRADIENT["dvdy"])


@dataclass(frozen=True)
class RiemannReconstruction(Model):
    """Linear reconstruction of the velocities of a pair to their midpoint before the
    Riemann dissipation (forces.py) sees their jump: u_R - u_L = u_b - u_a - G_ab r_ba, G_ab
    the mean of the pair's corrected velocity gradients (Eq. 13, kernels/rheology.py), so
    that a linear field (a shear flow) carries no dissipation and only the particle-scale
    departure from it is damped (the MUSCL reconstruction of Vila 1999)."""

    stages: ClassVar[tuple[str, ...]] = ("velocity_gradient",)

    def fields(self) -> tuple[FieldSpec, ...]:
        return tuple(VELOCITY_GRADIENT.values())


@dataclass(frozen=True)
class SliceCurvature(Model):
    """The extra surface-tension force of Eq. 14 for the azimuthal curvature of a round jet:
    f = -eps_x eps_y sigma_a s_a/|y| grad C_a, eps_y = 1 - exp(-y^2/h^2),
    eps_x = (1 - x/L_c)^0.2 on 0 < x < L_c (1 upstream, 0 downstream), L_c = 6 D_l/sqrt(M);
    s_a = sign(n_a,y y) makes it the curvature of a's phase (+ for the jet, - for the gas
    around it). L_c = inf: eps_x = 1 everywhere."""

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    potential_core_length: float = math.inf


@dataclass(frozen=True)
class RadialVelocityCorrection(Model):
    """Radial-velocity correction of Eq. 16, U_r(y + dy) = U_y(y + dy) (1 - dy/y): along a
    particle path dv/dt = -eps_y v^2 / y, which keeps y v (the radial mass flux of an
    axisymmetric source flow) constant; eps_y of Eq. 14 guards the axis. `phases`: the
    phase indices it acts on (None: all). `converging`: also on a particle moving towards
    the axis (v y < 0), where y v = const accelerates it without bound (the paper's form);
    False: only on one moving away, which it decelerates (docs/numerics.md, "The atomizer")."""

    stages: ClassVar[tuple[str, ...]] = ("forces",)
    phases: tuple[int, ...] | None = None
    converging: bool = False

    def weights(self, n_phases: int) -> np.ndarray:
        """1 for each phase it acts on, else 0 (the force pass's factor per phase)."""
        if self.phases is None:
            return np.ones(n_phases)
        return np.isin(np.arange(n_phases), self.phases).astype(np.float64)


BUFFER_FIELD = FieldSpec(
    "buffer", "int8", state=True, doc="index of the open boundary a buffer particle is in", fill=-1
)


@dataclass(frozen=True)
class OpenBoundary(Model):
    """A straight open boundary: the segment from `origin` along the tangent (-n_y, n_x)
    over `width`, with the inward unit normal `normal` (into the fluid), and a buffer of
    `depth` outside it (open_boundaries.py; Tafuni et al. 2018). `index` is the value of
    the particles' `buffer` field. Its `boundaries` stage runs before the neighbour stage,
    so that a particle created or removed there migrates (MPI) in the step it is made; its
    `buffers` stage after the density stage sets the buffer particles' fields."""

    stages: ClassVar[tuple[str, ...]] = ("boundaries", "buffers")
    index: int = 0
    origin: tuple[float, float] = (0.0, 0.0)
    normal: tuple[float, float] = (1.0, 0.0)
    width: float = 1.0
    depth: float = 0.0
    spacing: float = 1.0
    phase: int = 0

    def fields(self) -> tuple[FieldSpec, ...]:
        return (BUFFER_FIELD,)

    @property
    def tangent(self) -> tuple[float, float]:
        return (-self.normal[1], self.normal[0])


@dataclass(frozen=True)
class InflowBuffer(OpenBoundary):
    """Inflow: buffer particles move at the prescribed velocity u(s) n (their own, not
    accelerated), their pressure extrapolated from the fluid at the mirrored point; they
    become fluid when they cross the boundary, and a new particle is created at the
    upstream end of a row once its last one has moved a spacing on. The profile over the
    segment, s in [0, width] between two walls, eta = s / width:
      parabolic  u = 6 U eta (1 - eta)                      (laminar, plane Poiseuille)
      power_law  u = U (n+1)/n (1 - |2 eta - 1|)^(1/n)      (turbulent mean, n = 7: 1/7 law)
      uniform    u = U
    sampled at the rows and scaled so that the created mass rate is exactly `mass_rate`
    [kg/(m s)] with particles of mass `mass`; the speed is ramped up from 0 over `ramp`
    seconds (ramp_factor), 0 being an impulsive start."""

    profile: str = "uniform"
    exponent: float = 7.0
    mass_rate: float = 0.0
    mass: float = 0.0
    ramp: float = 0.0


@dataclass(frozen=True)
class OutflowBuffer(OpenBoundary):
    """Outflow: fluid particles that cross the boundary become buffer particles; their
    velocity is extrapolated from the fluid at the mirrored point, their pressure is
    `pressure` at the boundary extended with the fluid's normal gradient; they are removed
    past the buffer's end (and become fluid again if they come back). Where the flow enters
    through it (the entrainment of a jet draws gas in at an outlet's sides), the buffer
    particles move inward and particles of mass `mass` refill the buffer's outer end, so
    that the boundary is open both ways (open_boundaries.py; `mass` 0: no refill).
    `pressure_slope` weighs the fluid's normal pressure gradient in the buffer's pressure
    (1: continued, as a viscous channel's linear pressure; 0: p_out throughout);
    `shepard_velocity` takes the velocity from the Shepard mean of the fluid at the ghost
    point instead of the linear fit (kernels/open_boundaries.py: a backflow beside a wall);
    without `backflow` the buffer's velocity along n is clipped to outflow (a fluid that
    would flow in meets a buffer at rest at p_out)."""

    pressure: float = 0.0
    mass: float = 0.0
    pressure_slope: float = 1.0
    shepard_velocity: bool = False
    backflow: bool = True
