"""Frozen, hashable run options: what the kernels are compiled for."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .models import (
    AdamiWalls,
    ArtificialViscosity,
    Model,
    NewtonianViscosity,
    ParticleShifting,
    SurfaceTensionCSF,
    TaitEOS,
)


@dataclass(frozen=True)
class Options:
    """Compile-time switches; a switched-off term is absent from the compiled step."""

    has_walls: bool = False
    viscous: bool = False
    viscous_operator: str = "morris"
    shifting: bool = False
    surface_tension: bool = False
    pressure_operator: str = "sum"
    artificial_viscosity: bool = False

    @classmethod
    def from_models(cls, models: Iterable[Model]) -> Options:
        models = tuple(models)
        eos = [m for m in models if isinstance(m, TaitEOS)]
        viscosity = [m for m in models if isinstance(m, NewtonianViscosity)]
        return cls(
            has_walls=any(isinstance(m, AdamiWalls) for m in models),
            viscous=bool(viscosity),
            viscous_operator=viscosity[0].operator if viscosity else "morris",
            shifting=any(isinstance(m, ParticleShifting) for m in models),
            surface_tension=any(isinstance(m, SurfaceTensionCSF) for m in models),
            pressure_operator=eos[0].pressure_operator if eos else "sum",
            artificial_viscosity=any(isinstance(m, ArtificialViscosity) for m in models),
        )
