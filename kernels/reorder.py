"""Sorting particle data by hash-grid cell, so that neighbours sit close in memory.

After ``HashGrid.build`` the grid holds its points sorted by cell; ``hash_grid_point_id(grid, k)``
is the index of the k-th point in that order. Gathering every particle array through that
permutation makes the next neighbour loops read coalesced memory.
"""

from typing import Any

import warp as wp

__all__ = ["cell_order", "gather"]

wp.set_module_options({"enable_backward": False})  # forward simulation only: no adjoint kernels to compile


@wp.kernel
def cell_order(grid: wp.uint64, order: wp.array[wp.int32]):
    """order[k] = index of the k-th particle in cell order."""
    k = wp.tid()
    order[k] = wp.hash_grid_point_id(grid, k)


@wp.kernel
def gather(src: wp.array(dtype=Any), order: wp.array[wp.int32], dst: wp.array(dtype=Any)):
    """dst[k] = src[order[k]]."""
    k = wp.tid()
    dst[k] = src[order[k]]
