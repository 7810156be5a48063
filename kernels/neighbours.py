"""Neighbour search: hash-grid coordinates, minimum images and the per-particle neighbour list.

Periodic boxes (model.md sec. 6, issue 2 item 3). Warp's hash grid wraps cell indices modulo
its dimensions, which is a correct periodic wrap only when the box is a whole number of cells.
So the grid is built on *grid coordinates* u = (x - lower) / w, with per-axis cell widths w:
along a periodic axis w = L / floor(L / h) >= h, so the box is exactly that many (>= 3) cells;
along a closed axis w = h. In grid coordinates the cells are unit cubes, and a query of radius
max_a(h / w_a) <= 1 visits every cell a neighbour within h can be in, across periodic faces
too. Every pair term then uses the minimum-image separation of the real positions.

Neighbour list (JAX-MD style, fixed capacity). The density pass, which must scan the grid
anyway, records each particle's neighbours (within h, self excluded) in a [capacity, N] array
(column-major, so a warp's reads coalesce) and their true count. The force pass walks the list;
a particle whose count exceeds the capacity falls back to scanning the grid itself, so an
overflow costs speed, never correctness, and needs no host check inside the step loop.
"""

import warp as wp

__all__ = ["minimum_image", "wrap_periodic", "grid_coordinates"]


@wp.func
def _fold(d: float, L: float):
    # neighbours found through the grid are less than one box length away
    r = d
    if r > 0.5 * L:
        r = r - L
    elif r < -0.5 * L:
        r = r + L
    return r


@wp.func
def minimum_image(d: wp.vec3, box: wp.vec3, periodic: wp.vec3i):
    """Separation d [m] (|d_a| < L_a) folded to its nearest periodic image."""
    r = d
    if periodic[0] != 0:
        r[0] = _fold(r[0], box[0])
    if periodic[1] != 0:
        r[1] = _fold(r[1], box[1])
    if periodic[2] != 0:
        r[2] = _fold(r[2], box[2])
    return r


@wp.func
def wrap_periodic(x: wp.vec3, lo: wp.vec3, hi: wp.vec3, periodic: wp.vec3i):
    """x folded back into [lo, hi) along the periodic axes."""
    y = x
    for ax in range(3):
        if periodic[ax] != 0:
            L = hi[ax] - lo[ax]
            if y[ax] >= hi[ax]:
                y[ax] = y[ax] - L
            elif y[ax] < lo[ax]:
                y[ax] = y[ax] + L
    return y


@wp.kernel
def grid_coordinates(
    positions: wp.array[wp.vec3], lower: wp.vec3, inv_cell: wp.vec3, grid_points: wp.array[wp.vec3]
):
    """u_i = (x_i - lower) / w, per axis (unit hash-grid cells)."""
    i = wp.tid()
    grid_points[i] = wp.cw_mul(positions[i] - lower, inv_cell)
