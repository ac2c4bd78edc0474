"""The kernels' compile-time options: one frozen, hashable object per run, derived from the
scene's models. The force pass is compiled (and cached on disk) once per distinct value."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .models import (
    AdamiWalls,
    ArtificialViscosity,
    BalsaraSwitch,
    CrossViscosity,
    CylindricalViscosity,
    HyperViscosity,
    Model,
    NewtonianViscosity,
    ParticleShifting,
    RadialVelocityCorrection,
    RiemannReconstruction,
    SliceCurvature,
    SurfaceTensionCSF,
    TaitEOS,
    TransportVelocity,
)


@dataclass(frozen=True)
class KernelOptions:
    """Compile-time switches; a switched-off term is absent from the compiled step."""

    has_walls: bool = False
    viscous: bool = False
    viscous_operator: str = "morris"
    harmonic_interface: bool = False  # 2 mu_a mu_b / (mu_a + mu_b) between phases
    shifting: bool = False
    surface_tension: bool = False
    pressure_operator: str = "sum"
    artificial_viscosity: bool = False
    cross: bool = False  # per-particle viscosity of Eq. 1 (some phase is Cross)
    cylindrical_viscosity: bool = False  # Eq. 15a, b
    slice_curvature: bool = False  # Eq. 14
    radial_velocity: bool = False  # Eq. 16
    radial_converging: bool = False  # Eq. 16 also on motion towards the axis
    riemann: str = "none"  # pressure dissipation of the acoustic Riemann solver
    riemann_reconstruction: bool = False  # its states linearly reconstructed (all of grad u)
    wall_pressure: str = "extrapolated"  # or 'mirrored', 'summation' (kernels/walls.py)
    balsara: bool = False  # the artificial viscosity switched off in shear (Balsara 1995)
    transport_velocity: bool = False  # Adami, Hu & Adams 2013: a~ and the extra stress
    hyperviscosity: bool = False  # C h^4 lap(mu lap(lap(u))) (models.HyperViscosity)

    @classmethod
    def from_models(cls, models: Iterable[Model]) -> KernelOptions:
        models = tuple(models)
        eos = [m for m in models if isinstance(m, TaitEOS)]
        viscosity = [m for m in models if isinstance(m, NewtonianViscosity)]
        walls = [m for m in models if isinstance(m, AdamiWalls)]
        return cls(
            has_walls=bool(walls),
            viscous=bool(viscosity),
            viscous_operator=viscosity[0].operator if viscosity else "morris",
            harmonic_interface=bool(viscosity) and viscosity[0].interface == "harmonic",
            shifting=any(isinstance(m, ParticleShifting) for m in models),
            surface_tension=any(isinstance(m, SurfaceTensionCSF) for m in models),
            pressure_operator=eos[0].pressure_operator if eos else "sum",
            artificial_viscosity=any(isinstance(m, ArtificialViscosity) for m in models),
            cross=any(isinstance(m, CrossViscosity) for m in models),
            cylindrical_viscosity=any(isinstance(m, CylindricalViscosity) for m in models),
            slice_curvature=any(isinstance(m, SliceCurvature) for m in models),
            radial_velocity=any(isinstance(m, RadialVelocityCorrection) for m in models),
            radial_converging=any(
                isinstance(m, RadialVelocityCorrection) and m.converging for m in models
            ),
            riemann=eos[0].riemann if eos else "none",
            riemann_reconstruction=any(isinstance(m, RiemannReconstruction) for m in models),
            wall_pressure=walls[0].pressure if walls else "extrapolated",
            balsara=any(isinstance(m, BalsaraSwitch) for m in models),
            transport_velocity=any(isinstance(m, TransportVelocity) for m in models),
            hyperviscosity=any(isinstance(m, HyperViscosity) for m in models),
        )
