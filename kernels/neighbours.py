"""Periodic images for hash-grid neighbour loops (model.md sec. 6, issue 2 item 3).

Warp's hash grid wraps cell indices modulo its dimensions, which is a correct periodic wrap only
when the box is a whole number of cells. We do not rely on it: a particle within h of a periodic
face also queries the grid at its image shifted by one box length, and every pair term uses the
separation from that image, i.e. the minimum image. A box at least 2 h long along each periodic
axis (checked by ``Parameters``) makes each neighbour turn up through exactly one image.

Loops look like::

    for k in range(8):
        if image_active(x, k, c.lower, c.upper, c.periodic, c.h):
            xq = x + image_shift(x, k, c.lower, c.upper, c.periodic, c.h)
            for j in wp.hash_grid_query(grid, xq, c.h):
                d = xq - positions[j]   # minimum-image separation
"""

import warp as wp

__all__ = ["image_active", "image_shift", "wrap_periodic"]


@wp.func
def _axis_shift(x: float, lo: float, hi: float, h: float):
    # +L for a particle near the lower face (its image sits beyond the upper face), -L near the upper
    if x - lo < h:
        return hi - lo
    if hi - x < h:
        return lo - hi
    return 0.0


@wp.func
def image_active(x: wp.vec3, k: int, lo: wp.vec3, hi: wp.vec3, periodic: wp.vec3i, h: float):
    """Whether image k (bit a of k set: shifted along axis a) of point x can have neighbours."""
    if k == 0:
        return True
    for ax in range(3):
        if (k >> ax) & 1 == 1:
            if periodic[ax] == 0:
                return False
            if _axis_shift(x[ax], lo[ax], hi[ax], h) == 0.0:
                return False
    return True


@wp.func
def image_shift(x: wp.vec3, k: int, lo: wp.vec3, hi: wp.vec3, periodic: wp.vec3i, h: float):
    """Shift [m] from x to its image k (valid only where :func:`image_active` is true)."""
    s = wp.vec3(0.0)
    for ax in range(3):
        if (k >> ax) & 1 == 1:
            s[ax] = _axis_shift(x[ax], lo[ax], hi[ax], h)
    return s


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
