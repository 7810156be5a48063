"""Neighbour search: hash-grid coordinates, minimum images and the per-particle neighbour list.

Periodic boxes (model.md sec. 6, issue 2 item 3). Warp's hash grid wraps cell indices modulo
its dimensions, which is a correct periodic wrap only when the box is a whole number of cells.
So the grid is built on *grid coordinates* u = (x - lower) / w, with per-axis cell widths w:
along a periodic axis w = L / floor(L / h) >= h, so the box is exactly that many (>= 3) cells;
along a closed axis w = h. In grid coordinates the cells are unit cubes, and a query of radius
max_a(h / w_a) <= 1 visits every cell a neighbour within h can be in, across periodic faces
too. Every pair term then uses the minimum-image separation of the real positions.

Neighbour list (JAX-MD style, fixed capacity). Each fluid particle's neighbours within the
list radius r_l = h (1 + skin) (self excluded) go, four to an entry, into a [capacity / 4, N] array
of vec4i (slot-major on CUDA, so a warp's 16-byte reads and writes coalesce) with their true
count; the density and force passes walk it (:func:`listed_neighbour`). Candidates are read as
the packed (x, P/n^2) vec4 that :func:`grid_coordinates` refreshes each step: on CUDA one
16-byte load per candidate (``memory``), and one 16-byte load or store per four list entries. With
skin = 0 the list is rebuilt every step. With a skin it is rebuilt only when some particle has
moved more than skin h / 2 since the last build (a Verlet list: no pair can then have come
within h unlisted); the drift kernel raises the flag and the rebuild is a conditional graph
node. A particle whose count exceeds the capacity falls back to scanning the grid (rebuilt
every step, it is cheap), so an overflow costs speed, never correctness, and needs no host
check inside the step loop.
"""

import warp as wp

from .constants import SPHConstants
from .memory import load_entry, load_vec4, store_entry

# CUDA fast math (approximate sqrt, division, flush-to-zero) for the neighbour passes: 22 % off the
# H100 step at 1M particles (benchmarks/results_h100_bench_fast.log); CPU code is unaffected
wp.set_module_options({"fast_math": True, "enable_backward": False})

__all__ = [
    "minimum_image", "wrap_periodic", "grid_coordinates", "listed_neighbour", "build_neighbour_list", "set_flag",
]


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
    positions: wp.array[wp.vec3],
    lower: wp.vec3,
    inv_cell: wp.vec3,
    grid_points: wp.array[wp.vec3],
    packed_position: wp.array[wp.vec4],
):
    """u_i = (x_i - lower) / w, per axis (unit hash-grid cells), and the packed (x_i, 0) whose last
    component (P/n^2) the density pass fills."""
    i = wp.tid()
    x = positions[i]
    grid_points[i] = wp.cw_mul(x - lower, inv_cell)
    packed_position[i] = wp.vec4(x[0], x[1], x[2], 0.0)


@wp.func
def listed_neighbour(neighbours: wp.array2d[wp.vec4i], k: int, i: int):
    """The k-th listed neighbour of particle i (entries hold four)."""
    return load_entry(neighbours, k >> 2, i)[k & 3]


@wp.kernel
def build_neighbour_list(
    grid: wp.uint64,
    c: SPHConstants,
    packed_position: wp.array[wp.vec4],
    grid_points: wp.array[wp.vec3],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    neighbours: wp.array2d[wp.vec4i],
    neighbour_count: wp.array[wp.int32],
    reference_positions: wp.array[wp.vec3],
):
    """List of every fluid particle's neighbours within r_l (self excluded), their count, and the
    positions the list was built at (for the skin test). Solids get an empty list.

    Neighbours are collected four at a time in registers and stored as one vec4i; the unused
    lanes of the last entry are never read (the count bounds every walk).
    """
    i = wp.tid()
    if type_is_fluid[types[i]] == 0:
        neighbour_count[i] = 0
        return
    xi = load_vec4(packed_position, i)
    x = wp.vec3(xi[0], xi[1], xi[2])
    r2_list = c.list_radius * c.list_radius
    capacity = 4 * neighbours.shape[0]
    count = int(0)
    b0 = int(0)
    b1 = int(0)
    b2 = int(0)
    for j in wp.hash_grid_query(grid, grid_points[i], c.list_query_radius):
        if j != i:
            xp = load_vec4(packed_position, j)
            d = minimum_image(x - wp.vec3(xp[0], xp[1], xp[2]), c.box, c.periodic)
            if wp.dot(d, d) < r2_list:
                lane = count & 3
                if lane == 0:
                    b0 = j
                elif lane == 1:
                    b1 = j
                elif lane == 2:
                    b2 = j
                elif count < capacity:
                    store_entry(neighbours, count >> 2, i, wp.vec4i(b0, b1, b2, j))
                count += 1
    if (count & 3) != 0 and count < capacity:
        store_entry(neighbours, count >> 2, i, wp.vec4i(b0, b1, b2, 0))
    neighbour_count[i] = count
    reference_positions[i] = x


@wp.kernel
def set_flag(flag: wp.array[wp.int32], value: int):
    flag[0] = value
