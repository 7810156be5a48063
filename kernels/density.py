"""Summation density and the equation of state, model.md sec. 2-3.

    n_i   = sum_j W(r_ij, h)                over fluid and solid j, self included   [m^-3]
    rho_i = m_i n_i                                                                 [kg/m^3]
    P_i   = c^2 (rho_i - rho0)                              (linear, default)       [Pa]
          = c^2 rho0 / 7 [(rho_i / rho0)^7 - 1]             (Tait)

With ``eos_ramp_steps`` > 0 the pressure the force pass reads (the packed P/n^2) is r_k P_i, r_k the
s ramp 0.5 (1 - cos(pi k / ramp_steps)) of step k (1 from then on; model.md sec. 5: "the EOS ramped
with s"); the pressure array keeps the EOS value.

The density pass also packs what the force pass gathers from every neighbour into two vec4
arrays, (x, P/n^2) (x written by the grid pass, which this pass reads too) and (v, n), so a
neighbour costs two 16-byte loads (``memory``) instead of eight scalar ones (solids: v = 0, no slip).
"""

import warp as wp

from .constants import EOS_TAIT, WALL_SUMMATION, SPHConstants
from .memory import load_entry, load_vec4
from .neighbours import minimum_image
from .quintic import quintic_w
from .ramp import strength_ramp

# CUDA fast math (approximate sqrt, division, flush-to-zero) for the neighbour passes: 22 % off the
# H100 step at 1M particles (benchmarks/results_h100_bench_fast.log); CPU code is unaffected
wp.set_module_options({"fast_math": True, "enable_backward": False})

__all__ = ["eos_pressure", "eos_ramp", "compute_density", "compute_wall_density"]


@wp.func
def eos_pressure(rho: float, rho0: float, c: SPHConstants):
    """P(rho) [Pa] of sec. 3, optionally clamped at zero."""
    p = c.sound_speed2 * (rho - rho0)
    if c.eos == EOS_TAIT:
        r = rho / rho0
        r2 = r * r
        p = c.sound_speed2 * rho0 / 7.0 * (r2 * r2 * r2 * r - 1.0)
    if c.clamp_negative_pressure != 0:
        p = wp.max(p, 0.0)
    return p


@wp.func
def eos_ramp(step: int, c: SPHConstants):
    """r_k of the pressure force at step k: the s ramp when ``eos_ramp_steps`` > 0, else 1."""
    r = float(1.0)
    if c.eos_ramp_steps > 0:
        r = strength_ramp(step, c.eos_ramp_steps)
    return r


@wp.kernel
def compute_density(
    grid: wp.uint64,
    c: SPHConstants,
    velocities: wp.array[wp.vec3],
    grid_points: wp.array[wp.vec3],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    type_mass: wp.array[float],
    type_rho0: wp.array[float],
    neighbours: wp.array2d[wp.vec4i],
    neighbour_count: wp.array[wp.int32],
    number_density: wp.array[float],
    pressure: wp.array[float],
    wall_in_use: wp.array[wp.int32],
    packed_position: wp.array[wp.vec4],
    packed_velocity: wp.array[wp.vec4],
    step: wp.array[wp.int32],
):
    """n_i and P_i of every fluid particle, summed over its neighbour list (or the grid, if the list
    overflowed), and the packed P/n^2 (into (x, P/n^2), whose x the grid pass wrote) and (v, n)
    the force pass reads. Under WALL_SUMMATION it also flags each solid neighbour in
    ``wall_in_use`` (every writer writes 1), so :func:`compute_wall_density` visits only the wall
    the fluid touches. Solids get n = P = 0 and v = 0 here.
    """
    i = wp.tid()
    ti = types[i]
    if type_is_fluid[ti] == 0:
        number_density[i] = 0.0
        pressure[i] = 0.0  # P/n^2 in packed_position stays the grid pass's 0
        packed_velocity[i] = wp.vec4(0.0)
        return
    xi = load_vec4(packed_position, i)
    x = wp.vec3(xi[0], xi[1], xi[2])
    h2 = c.h * c.h
    mark_walls = c.wall_pressure == WALL_SUMMATION
    n = quintic_w(0.0, c.h, c.kernel_a)
    count = neighbour_count[i]
    if count <= 4 * neighbours.shape[0]:
        for chunk in range((count + 3) >> 2):
            q = load_entry(neighbours, chunk, i)
            for lane in range(4):
                if 4 * chunk + lane < count:
                    j = q[lane]
                    xp = load_vec4(packed_position, j)
                    d = minimum_image(x - wp.vec3(xp[0], xp[1], xp[2]), c.box, c.periodic)
                    r2 = wp.dot(d, d)
                    n += quintic_w(wp.sqrt(r2), c.h, c.kernel_a)  # zero beyond h (listed up to r_l)
                    if mark_walls and r2 < h2:
                        if type_is_fluid[types[j]] == 0:
                            wall_in_use[j] = 1
    else:
        for j in wp.hash_grid_query(grid, grid_points[i], c.query_radius):
            if j != i:
                xp = load_vec4(packed_position, j)
                d = minimum_image(x - wp.vec3(xp[0], xp[1], xp[2]), c.box, c.periodic)
                r2 = wp.dot(d, d)
                if r2 < h2:
                    n += quintic_w(wp.sqrt(r2), c.h, c.kernel_a)
                    if mark_walls and type_is_fluid[types[j]] == 0:
                        wall_in_use[j] = 1
    number_density[i] = n
    p = eos_pressure(type_mass[ti] * n, type_rho0[ti], c)
    pressure[i] = p
    # only the last component: other threads read this x concurrently
    packed_position[i][3] = eos_ramp(step[0], c) * p / (n * n)
    v = velocities[i]
    packed_velocity[i] = wp.vec4(v[0], v[1], v[2], n)


@wp.kernel
def compute_wall_density(
    grid: wp.uint64,
    c: SPHConstants,
    positions: wp.array[wp.vec3],
    grid_points: wp.array[wp.vec3],
    types: wp.array[wp.int32],
    type_mass: wp.array[float],
    type_rho0: wp.array[float],
    wall_in_use: wp.array[wp.int32],
    number_density: wp.array[float],
    pressure: wp.array[float],
    packed_position: wp.array[wp.vec4],
    packed_velocity: wp.array[wp.vec4],
    step: wp.array[wp.int32],
):
    """Own-summation n and P of the solids some fluid particle sees (WALL_SUMMATION), then clears
    the flag for the next step (and writes them into the packed arrays). A wall pushes but never pulls: P is clamped at zero, since wall
    particles far from the fluid lack neighbours behind the wall and a negative P there would
    suck fluid through (adhesion is s_fs's job).
    """
    i = wp.tid()
    if wall_in_use[i] == 0:
        return
    wall_in_use[i] = 0
    x = positions[i]
    h2 = c.h * c.h
    n = float(0.0)
    for j in wp.hash_grid_query(grid, grid_points[i], c.query_radius):
        d = minimum_image(x - positions[j], c.box, c.periodic)
        r2 = wp.dot(d, d)
        if r2 < h2:
            n += quintic_w(wp.sqrt(r2), c.h, c.kernel_a)
    ti = types[i]
    p = wp.max(eos_pressure(type_mass[ti] * n, type_rho0[ti], c), 0.0)
    number_density[i] = n
    pressure[i] = p
    packed_position[i][3] = eos_ramp(step[0], c) * p / (n * n)
    packed_velocity[i] = wp.vec4(0.0, 0.0, 0.0, n)
