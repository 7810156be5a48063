"""Warp kernels of the pairwise-force SPH model, one module per physical pass.

Shipped as ``warpsph.kernels``. Everything here is pure ``@wp.func``/``@wp.kernel`` code: it takes
arrays and scalars, never Python objects. Equation numbers refer to ``shared/model.md``.

- :mod:`.quintic`: the quintic kernel W and dW/dr (sec. 1)
- :mod:`.neighbours`: periodic images and minimum-image helpers for hash-grid loops (sec. 6)
- :mod:`.density`: summation density and equations of state (sec. 2-3)
- :mod:`.forces`: pressure, Morris viscosity and pairwise forces (sec. 4-5)
- :mod:`.ramp`: the strength ramp of the pair force (and optionally the EOS) at the start (sec. 5)
- :mod:`.integrate`: velocity-Verlet kick/drift, time step, clock (sec. 7)
- :mod:`.reorder`: sorting particle data by grid cell
- :mod:`.reduce`: block-wise maximum (max |a| for the time step)
- :mod:`.memory`: 16-byte loads and stores of the packed vec4 and the neighbour entries
- :mod:`.sources`: inflow sources emitting reserve particles
"""

from . import density, forces, integrate, memory, neighbours, quintic, ramp, reduce, reorder, sources
from .constants import SPHConstants

__all__ = ["SPHConstants", "density", "forces", "integrate", "memory", "neighbours", "quintic", "ramp", "reduce", "reorder", "sources"]
