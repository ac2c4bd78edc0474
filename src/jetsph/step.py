"""One time step as a sequence of neighbour passes (stages) with sync points.

The method fixes the order of the stages (STAGE_ORDER); a scene runs those its models name
(Model.stages), the neighbour search and the force pass always. Stages: boundaries (open
boundaries: particles created, converted and removed; open_boundaries.py) -> neighbours (bin,
sort, lists) -> density (Eq. 6, 9) -> buffers (the buffer particles' pressure and velocity
from their ghost points, Tafuni et al. 2018) -> walls (Adami 2012) -> velocity_gradient (Eq. 13 and,
for Cross phases, Eq. 11, 12, 1; for the cylindrical viscosity Eq. 15 its du/dy, dv/dy) ->
interface (colour gradient and normals) -> curvature (both for surface tension) ->
hyperviscosity (lap(u) and lap(lap(u)), walls mirrored between them) -> forces
(Eq. 7, 8a, 8b, 8c, 10 and the slice corrections Eq. 14-16). After each stage sits a sync
point that refreshes the halo copies of the fields the stage wrote, so that halo copies
equal their owners' particles at every sync point: nothing to do in a serial run. Under MPI
the neighbours stage also migrates particles and rebuilds the halo (parallel/), in the steps
that build the lists (every step without a skin; neighbours.py).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .domain import Domain
from .kernel_options import KernelOptions
from .kernels.continuity import continuity_rate, kick_density
from .kernels.density import density_pass
from .kernels.forces import make_force_pass
from .kernels.hyperviscosity import laplacian_pass, wall_mirror_pass
from .kernels.integration import damp_velocities, kick, kick_drift, shift_particles
from .kernels.rheology import velocity_gradient_pass
from .kernels.surface_tension import colour_gradient_pass, curvature_pass
from .kernels.walls import WALL_PRESSURES, wall_pass
from .models import (
    ArtificialViscosity,
    BodyForce,
    ContinuityDensity,
    HyperViscosity,
    Model,
    ParticleShifting,
    RadialVelocityCorrection,
    SidedWalls,
    SliceCurvature,
    TransportVelocity,
    VelocityDamping,
)
from .neighbours import NeighbourSearch
from .open_boundaries import OpenBoundaries
from .parallel import SerialSync
from .particles import ParticleStore
from .phases import PhaseTable
from .regularisation import particle_scale_is_inertial

# Stages that write state (kinds, the particle set, buffer velocities, accelerations): the
# evaluation of a restart, whose state is the checkpoint's, skips them.
WRITE_STATE = ("boundaries", "buffers", "forces")


def _first(models: Sequence[Model], kind: type) -> Model | None:
    return next((m for m in models if isinstance(m, kind)), None)


# The order of the stages is the method's; which of them run is the scene's: a stage runs
# when some model names it (Model.stages), the neighbour search and the force pass always.
# Stages that change the particle set (the open boundaries' "boundaries") come before
# "neighbours", so that a particle made or removed there is binned, migrated and given a
# halo in the same step; the buffer particles' fields ("buffers") come after the density,
# before the walls that read their pressure.
STAGE_ORDER = (
    "boundaries", "neighbours", "density", "buffers", "walls", "velocity_gradient",
    "interface", "curvature", "hyperviscosity", "forces",
)  # fmt: skip
ALWAYS = frozenset({"neighbours", "forces"})

# Fields each stage writes, refreshed on the halo copies after it (sync point). Halo copies
# arrive with the whole particle state, so the neighbours stage has none. Only mu is read
# at the neighbours from the velocity-gradient stage (Eq. 10), but copies get everything a
# stage wrote, so that they equal their owners; accelerations too, so that the kick moves a
# copy exactly as its owner and maxima over a rank's particles equal those over its own.
HALO_FIELDS = {
    "boundaries": (),  # before the neighbours, which fetch fresh copies
    "neighbours": (),
    "density": ("rho", "p", "vol", "drho"),
    "buffers": ("rho", "p", "vol", "u", "v"),
    "walls": ("rho", "p", "vol", "u", "v"),
    # lap_u, lap_v: the hyperviscosity's first Laplacian, computed there when both run
    "velocity_gradient": ("shear_rate", "mu", "dudx", "dudy", "dvdx", "dvdy", "lap_u", "lap_v"),
    "interface": ("cx", "cy", "nx", "ny"),
    "curvature": ("kappa",),
    "hyperviscosity": ("lap_u", "lap_v", "bilap_u", "bilap_v"),
    "forces": ("ax", "ay", "tax", "tay"),
}


@dataclass
class Stage:
    name: str
    run: Callable[[float], None]
    halo_fields: tuple[str, ...]  # what the stage wrote: refreshed on the halo copies after it
    seconds: float = 0.0  # wall time spent, for the profile by pass


class Stepper:
    """Evaluates accelerations and advances the particles by one kick-drift-kick step."""

    def __init__(
        self,
        store: ParticleStore,
        domain: Domain,
        h: float,
        phases: PhaseTable,
        models: Sequence[Model],
        background_pressure: float,
        sync: SerialSync | None = None,
        open_boundaries: OpenBoundaries | None = None,
        skin: float = 0.0,
        offsets: bool = False,
    ):
        self.store = store
        self.domain = domain
        self.h = h
        self.inv_h = 1.0 / h
        self.phases = phases
        self.options = options = KernelOptions.from_models(models)
        self.body_force = _first(models, BodyForce) or BodyForce()
        self.p_back = background_pressure
        self.shifting = _first(models, ParticleShifting)
        self.damping = _first(models, VelocityDamping)
        self.continuity = _first(models, ContinuityDensity)
        # What the continuity density does in this evaluation (evaluate sets them): a step's
        # second half kick over dt, the start (dt 0) or a restart (no forces).
        self._step_dt = 0.0
        self._fresh = True
        transport = _first(models, TransportVelocity)
        self.p_tv = transport.background_pressure if transport else 0.0
        n_phases = len(phases.names)
        hyper = _first(models, HyperViscosity)
        self._hyper_h4 = np.array(hyper.coefficients if hyper else (0.0,) * n_phases) * h**4
        self.hyper_h4 = self._hyper_h4.copy()  # C h^4 per phase while it is switched on
        self.viscosity_group = phases.viscosity_groups()
        # grad C and grad u for the shift: only allocated when the scene shifts particles.
        self._shift_gradients = np.zeros((store.capacity if self.shifting else 0, 6))
        # whether each phase is shifted (its own fastest particle scales its shift)
        shifted = self.shifting.phases if self.shifting and self.shifting.phases else None
        self._shifted = np.array(shifted or (True,) * n_phases, dtype=np.float64)
        self._shift_on = np.ones(n_phases)  # 0 while its Reynolds switch holds it off
        self._shift_coefficient = np.zeros(n_phases)
        # the switches of the default's regularisation (regularisation.py)
        self._switched = (
            bool(hyper and hyper.reynolds_switch),
            bool(self.shifting and self.shifting.reynolds_switch),
        )
        self._nu = phases.mu / phases.rho0
        self.sync = sync or SerialSync()
        sided = _first(models, SidedWalls)
        bodies = sided.bodies if sided else ()
        self.search = NeighbourSearch(domain, h, store.n, bodies=bodies, skin=skin, offsets=offsets)
        self._force_pass = make_force_pass(options)
        curvature = _first(models, SliceCurvature)
        self.inv_lc = 1.0 / curvature.potential_core_length if curvature else 0.0
        radial = _first(models, RadialVelocityCorrection) or RadialVelocityCorrection()
        self.radial_weight = radial.weights(len(phases.names))
        self.alpha = (_first(models, ArtificialViscosity) or ArtificialViscosity()).alpha
        self._empty = np.zeros(0)  # the force pass has one signature: absent fields are empty
        # the slots the passes compute (empty: all; under MPI the owned ones, _mark_owned)
        self.active = np.zeros(0, dtype=np.bool_)
        self._owned = np.zeros(0, dtype=np.bool_)
        self.open_boundaries = open_boundaries
        asked = {name for m in models for name in m.stages}
        unknown = asked - set(STAGE_ORDER) - {"update"}
        if unknown:
            raise ValueError(f"models ask for unknown stages {sorted(unknown)}")
        if "boundaries" in asked and not open_boundaries:
            raise ValueError("open-boundary models need the run's OpenBoundaries")
        self.stages = [
            Stage(name, getattr(self, f"_{name}"), self._halo_fields(name))
            for name in STAGE_ORDER
            if name in asked or name in ALWAYS
        ]
        # The hyperviscosity's first Laplacian rides in the velocity-gradient pass when the
        # scene has both: the two read the same neighbours (one loop saved per step).
        self._fused_laplacian = {"velocity_gradient", "hyperviscosity"} <= asked
        self.kick_seconds = 0.0

    def _halo_fields(self, name: str) -> tuple[str, ...]:
        """What stage `name` wrote, among the fields this run has."""
        return tuple(f for f in HALO_FIELDS[name] if f in self.store)

    # -- stages (looked up by name: `_<name>` runs stage <name>) ---------------------------
    def _neighbours(self, t: float) -> None:
        # The build is due on every rank when it is due on one (with a skin: one particle
        # moved half of it), so that all ranks migrate and fetch copies in the same steps.
        # Between builds a halo copy moves exactly as its owner, so nothing is sent.
        search = self.search
        due = search.build_due(self.store)
        if search.skin > 0.0:
            due = self.sync.max(float(due))[0] > 0.0
        if due:
            search.set_reference(self.store)
            self.sync.redistribute(self.store)
            search.sort(self.store)
            self.sync.index_halo(self.store)
            self._mark_owned()
            search.build(self.store, self.active)  # no lists for the copies: none is read
        else:
            search.refresh(self.store)

    def _mark_owned(self) -> None:
        """Under MPI, which slots the passes compute: the owned particles. A halo copy's
        fields arrive from its owner at each sync point, so computing them here too (as
        before) was the halo fraction's share of every pass done twice."""
        if self.sync.size == 1:
            return
        n = self.store.n
        if self._owned.shape[0] < n:
            self._owned = np.empty(self.store.capacity, dtype=np.bool_)
        np.equal(self.store["owner"], self.sync.rank, out=self._owned[:n])
        self.active = self._owned[:n]

    def _density(self, t: float) -> None:
        s, ph, ns = self.store, self.phases, self.search
        start = self._fresh and self._step_dt == 0.0
        if self.continuity is None or start:  # Eq. 6: the density, or the continuity's start
            density_pass(
                s["kind"], s["phase"], s["m"], s["x"], s["y"], ns.nbr, ns.nbr_count,
                self.inv_h, ns.period_x, ns.period_y, ph.rho0, ph.sound_speed, ph.gamma,
                self.p_back, s["rho"], s["p"], s["vol"], self.active,
            )  # fmt: skip
        if self.continuity is None:
            return
        # The continuity density: in a step (and at the start) its rate at the new positions,
        # then the second half kick; after a restart, whose density and rate are the
        # checkpoint's, the pressure and volume of that density only (half kick of 0). The
        # rate reads the wall volumes of the last wall pass: at the start, there is none yet.
        e = self._empty
        if start and "walls" in (st.name for st in self.stages):
            self._walls(t)
            self.sync.exchange(s, self._halo_fields("walls"))
        if self._fresh:
            continuity_rate(
                s["kind"], s["phase"], s["m"], s["x"], s["y"], s["u"], s["v"], s["rho"],
                s.get("u_wall", e), s.get("v_wall", e), ns.nbr, ns.nbr_count, self.inv_h,
                ns.period_x, ns.period_y, self.continuity.diffusion, ph.sound_speed,
                s["drho"], self.active,
            )  # fmt: skip
        kick_density(
            s["kind"], s["phase"], s["m"], s["rho"], s["drho"], 0.5 * self._step_dt, ph.rho0,
            ph.sound_speed, ph.gamma, self.p_back, s["p"], s["vol"],
        )  # fmt: skip

    def _boundaries(self, t: float) -> None:
        self.open_boundaries.update(t)

    def _buffers(self, t: float) -> None:
        self.open_boundaries.buffers(self.search, self.phases, self.p_back, self.active)

    def _walls(self, t: float) -> None:
        s, ph, ns = self.store, self.phases, self.search
        gx, gy = self.body_force.at(t)
        wall_pass(
            s["kind"], s["phase"], s["m"], s["x"], s["y"], s["u"], s["v"], s["rho"], s["p"],
            s["vol"], s["u_wall"], s["v_wall"], ns.nbr, ns.nbr_count, self.inv_h,
            ns.period_x, ns.period_y, gx, gy, ph.rho0, ph.sound_speed, ph.gamma, self.p_back,
            WALL_PRESSURES.index(self.options.wall_pressure), s.get("wall_fill", self._empty),
            self.active,
        )  # fmt: skip

    def _velocity_gradient(self, t: float) -> None:
        s, ph, ns, e = self.store, self.phases, self.search, self._empty
        velocity_gradient_pass(
            s["kind"], s["phase"], s["x"], s["y"], s["u"], s["v"], s["vol"], ns.nbr,
            ns.nbr_count, self.inv_h, ns.period_x, ns.period_y, ph.is_cross, ph.mu, ph.mu0,
            ph.mu_inf, ph.tau, ph.m, self.options.cross, self.options.cylindrical_viscosity,
            self.options.riemann_reconstruction or self.options.balsara,
            s.get("shear_rate", e), s.get("mu", e), s.get("dudx", e), s.get("dudy", e),
            s.get("dvdx", e), s.get("dvdy", e), self._fused_laplacian and self.hyper_h4.any(),
            self.viscosity_group, self.options.has_walls, s.get("lap_u", e), s.get("lap_v", e),
            self.active,
        )  # fmt: skip

    def _interface(self, t: float) -> None:
        s, ph, ns = self.store, self.phases, self.search
        colour_gradient_pass(
            s["kind"], s["phase"], s["x"], s["y"], s["rho"], s["vol"], ns.nbr, ns.nbr_count,
            self.inv_h, ns.period_x, ns.period_y, ph.partner, ph.rho0,
            s["cx"], s["cy"], s["nx"], s["ny"], self.active,
        )  # fmt: skip

    def _curvature(self, t: float) -> None:
        s, ns = self.store, self.search
        curvature_pass(
            s["kind"], s["phase"], s["x"], s["y"], s["vol"], ns.nbr, ns.nbr_count, self.inv_h,
            ns.period_x, ns.period_y, self.phases.partner, s["nx"], s["ny"], s["kappa"],
            self.active,
        )  # fmt: skip

    def regularise(self, phase_speed: np.ndarray) -> None:
        """Switch the hyperviscosity and the shift of each phase on or off by its particle
        Reynolds number phase_speed[p] h / nu_p (regularisation.particle_scale_is_inertial;
        phase_speed the rms speed of the phase, the same on every rank), where the models
        ask for it."""
        if not any(self._switched):
            return
        on = particle_scale_is_inertial(phase_speed, self.h, self._nu)
        if self._switched[0]:
            np.multiply(self._hyper_h4, on, out=self.hyper_h4)
        if self._switched[1]:
            self._shift_on[:] = on

    def _hyperviscosity(self, t: float) -> None:
        if not self.hyper_h4.any():  # switched off in every phase: the force pass adds 0
            return
        # The second Laplacian reads the neighbours' first: halo copies refreshed between
        # (the stage's own sync point refreshes the second). The first is the
        # velocity-gradient stage's where that stage runs (its sync point refreshed it).
        first = ("lap_u", "lap_v")
        if not self._fused_laplacian:
            self._laplacian(("u", "v"), first)
        self._wall_laplacian(first, parity=1.0)
        self.sync.exchange(self.store, first)
        self._laplacian(first, ("bilap_u", "bilap_v"))
        self._wall_laplacian(("bilap_u", "bilap_v"), parity=-1.0)

    def _laplacian(self, source: tuple[str, str], target: tuple[str, str]) -> None:
        """lap of the fields `source` into `target` (kernels/hyperviscosity.py)."""
        s, ns = self.store, self.search
        laplacian_pass(
            s["kind"], s["phase"], self.viscosity_group, s["x"], s["y"], s[source[0]],
            s[source[1]], s["vol"], ns.nbr, ns.nbr_count, self.inv_h, ns.period_x,
            ns.period_y, self.options.has_walls, *(s[name] for name in target), self.active,
        )  # fmt: skip

    def _wall_laplacian(self, target: tuple[str, str], parity: float) -> None:
        """The no-slip walls' `target`: the fluid's continued (parity 1) or mirrored (-1)."""
        if not self.options.has_walls:
            return
        s, ns = self.store, self.search
        self.sync.exchange(s, target)  # a wall's value reads its fluid neighbours' fresh ones
        wall_mirror_pass(
            s["kind"], s["x"], s["y"], ns.nbr, ns.nbr_count, self.inv_h, ns.period_x,
            ns.period_y, parity, *(s[name] for name in target), self.active,
        )  # fmt: skip

    def _forces(self, t: float) -> None:
        s, ns, ph, e = self.store, self.search, self.phases, self._empty
        gx, gy = self.body_force.at(t)
        if self.shifting is not None and self._shift_gradients.shape[0] < s.n:
            self._shift_gradients = np.zeros((s.capacity, 6))
        # By keyword: the dispatcher binds the names against the kernel's signature, so a
        # swapped, missing or misspelt argument is an error, not a silent mix-up.
        self._force_pass(
            kind=s["kind"], phase=s["phase"], x=s["x"], y=s["y"], u=s["u"], v=s["v"],
            rho=s["rho"], p=s["p"], vol=s["vol"], nbr=ns.nbr, nbr_count=ns.nbr_count,
            inv_h=self.inv_h, period_x=ns.period_x, period_y=ns.period_y, gx=gx, gy=gy,
            mu=ph.mu, ax=s["ax"], ay=s["ay"], gc=self._shift_gradients[: s.n],
            partner=ph.partner, sigma=ph.sigma, colour_gx=s.get("cx", e),
            colour_gy=s.get("cy", e), nx=s.get("nx", e), ny=s.get("ny", e),
            kappa=s.get("kappa", e), alpha=self.alpha, sound_speed=ph.sound_speed,
            mu_p=s.get("mu", e), dudy=s.get("dudy", e), dvdy=s.get("dvdy", e),
            inv_lc=self.inv_lc, rho0=ph.rho0, p_back=self.p_back, dudx=s.get("dudx", e),
            dvdx=s.get("dvdx", e), p_tv=self.p_tv, tu=s.get("tu", e), tv=s.get("tv", e),
            tax=s.get("tax", e), tay=s.get("tay", e), radial_weight=self.radial_weight,
            bilap_u=s.get("bilap_u", e), bilap_v=s.get("bilap_v", e), hyper_h4=self.hyper_h4,
            active=self.active,
            viscosity_group=self.viscosity_group,
        )  # fmt: skip

    # -- the step -------------------------------------------------------------------------
    def evaluate(self, t: float, forces: bool = True, dt: float = 0.0) -> None:
        """Run every stage at time t: fills rho, p, vol and the accelerations (without the
        stages that write state, as a restart needs: its derived fields only). dt: the step
        that ended at t (0 at the start), whose second half the continuity density kicks."""
        self._fresh, self._step_dt = forces, dt
        for stage in (
            self.stages if forces else [s for s in self.stages if s.name not in WRITE_STATE]
        ):
            t0 = time.perf_counter()
            stage.run(t)
            self.sync.exchange(self.store, stage.halo_fields)
            stage.seconds += time.perf_counter() - t0

    def advance(self, t: float, dt: float, phase_speed: np.ndarray | None = None) -> None:
        """One kick-drift-kick step from t to t + dt (accelerations at t must be current).

        phase_speed[p] (the largest speed at t of phase p's particles) scales the shift of
        that phase, when the scene has shifting (Skillen et al. 2013 take the largest speed:
        here each phase's own, so that a fast gas does not shift a slow liquid).
        """
        s, d, e = self.store, self.domain, self._empty
        t0 = time.perf_counter()
        kick_drift(
            s["kind"], s["x"], s["y"], s["u"], s["v"], s["ax"], s["ay"], dt,
            d.lo[0], d.lo[1], d.period(0), d.period(1), self.options.transport_velocity,
            s.get("tax", e), s.get("tay", e), s.get("tu", e), s.get("tv", e),
        )  # fmt: skip
        if self.open_boundaries:
            self.open_boundaries.drift(dt)
        if self.continuity is not None:
            ph = self.phases
            kick_density(
                s["kind"], s["phase"], s["m"], s["rho"], s["drho"], 0.5 * dt, ph.rho0,
                ph.sound_speed, ph.gamma, self.p_back, s["p"], s["vol"],
            )  # fmt: skip
        self.kick_seconds += time.perf_counter() - t0
        self.evaluate(t + dt, dt=dt)
        t0 = time.perf_counter()
        kick(s["kind"], s["u"], s["v"], s["ax"], s["ay"], dt)
        if self.damping is not None and t + dt <= self.damping.duration:
            damp_velocities(s["kind"], s["u"], s["v"], math.exp(-dt / self.damping.timescale))
        if self.shifting is not None:
            sh = self.shifting
            # D per phase: (coefficient h) |u|_p dt, 0 where the phase is not shifted
            coeff = self._shift_coefficient
            coeff[:] = 0.0 if phase_speed is None else phase_speed
            coeff *= sh.coefficient * self.h
            coeff *= dt
            coeff *= self._shifted
            coeff *= self._shift_on
            shift_particles(
                s["kind"], s["phase"], coeff, s["x"], s["y"], s["u"], s["v"],
                self._shift_gradients[: s.n],
                sh.max_shift * self.h, d.lo[0], d.lo[1], d.period(0), d.period(1),
            )  # fmt: skip
            # The shift of a halo copy saw only part of its neighbours: take the owner's.
            self.sync.exchange(s, ("x", "y", "u", "v"))
        self.kick_seconds += time.perf_counter() - t0

    def profile(self) -> dict[str, float]:
        """Wall seconds spent per stage since the start (the kick-drift-kick as 'update')."""
        out = {st.name: st.seconds for st in self.stages}
        out["update"] = self.kick_seconds
        return out
