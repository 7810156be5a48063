"""warpsph: pairwise-force SPH on NVIDIA Warp for droplet and film flow on fracture surfaces."""

from .params import (
    Domain,
    EquationOfState,
    FluidType,
    InteractionProfile,
    KernelNormalisation,
    Parameters,
    SolidType,
    WallPressure,
)
from .particles import ParticleSet, Snapshot

__version__ = "0.1.0"

__all__ = [
    "Domain",
    "EquationOfState",
    "FluidType",
    "InteractionProfile",
    "KernelNormalisation",
    "Parameters",
    "ParticleSet",
    "Snapshot",
    "SolidType",
    "WallPressure",
    "__version__",
]
