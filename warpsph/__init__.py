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
from .simulation import Diagnostics, Simulation, SimulationError
from .state import State

__version__ = "0.1.0"

__all__ = [
    "Diagnostics",
    "Domain",
    "EquationOfState",
    "FluidType",
    "InteractionProfile",
    "KernelNormalisation",
    "Parameters",
    "ParticleSet",
    "Simulation",
    "SimulationError",
    "Snapshot",
    "SolidType",
    "State",
    "WallPressure",
    "__version__",
]
