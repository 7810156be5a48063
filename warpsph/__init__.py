"""warpsph: pairwise-force SPH on NVIDIA Warp for droplet and film flow on fracture surfaces.

The public API is small: :class:`Parameters` (with :class:`FluidType`, :class:`SolidType`,
:class:`Domain` and the model switches), a :class:`ParticleSet` to fill, :class:`Simulation` to
run it, the scene builders in :mod:`warpsph.scene` and :mod:`warpsph.heightfield`, the writers in
:mod:`warpsph.output` and :mod:`warpsph.checkpoint`, and :mod:`warpsph.analysis`.
"""

from . import analysis, calibration, heightfield, scene
from .heightfield import Heightfield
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
from .particles import ParticleSet, Snapshot, Source
from .scene import Scene, SceneBuilder, water_parameters
from .simulation import Diagnostics, Simulation, SimulationError
from .state import State

__version__ = "0.1.0"

__all__ = [
    "Diagnostics",
    "Domain",
    "EquationOfState",
    "FluidType",
    "Heightfield",
    "InteractionProfile",
    "KernelNormalisation",
    "Parameters",
    "ParticleSet",
    "Scene",
    "SceneBuilder",
    "Simulation",
    "SimulationError",
    "Snapshot",
    "SolidType",
    "Source",
    "State",
    "WallPressure",
    "analysis",
    "calibration",
    "heightfield",
    "scene",
    "water_parameters",
    "__version__",
]
