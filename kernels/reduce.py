"""Block-wise maximum (for max |a| in the time-step rule), without atomics.

One launch reduces an array in blocks of ``REDUCE_BLOCK`` values to one value per block;
the solver chains launches until one value is left. Out-of-range tile entries load as zero,
which is neutral for the non-negative values reduced here.
"""

import warp as wp

__all__ = ["REDUCE_BLOCK", "block_max"]

wp.set_module_options({"enable_backward": False})  # forward simulation only: no adjoint kernels to compile

REDUCE_BLOCK = 256


@wp.kernel
def block_max(values: wp.array[float], partial: wp.array[float]):
    """partial[b] = max(values[b B : (b + 1) B]) for B = REDUCE_BLOCK (launch_tiled, one block each)."""
    b = wp.tid()
    t = wp.tile_load(values, shape=REDUCE_BLOCK, offset=b * REDUCE_BLOCK)
    wp.tile_store(partial, wp.tile_max(t), offset=b)
