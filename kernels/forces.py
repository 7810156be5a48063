"""Momentum equation of the pairwise-force model, model.md sec. 4-5.

    dv_i/dt = -(1/m_i) sum_j (P_i/n_i^2 + P_j/n_j^2) dW/dr(r_ij) e_ij                 pressure
              + (1/m_i) sum_j (mu_i + mu_j) (v_i - v_j) dW/dr(r_ij) / (n_i n_j (r_ij + eps))   viscosity
              + (1/m_i) sum_j s_ab phi(r_ij) e_ij                                      pairwise
              + sum_{j solid, r_ij < dx} k c^2 / r_ij [(dx/r_ij)^12 - (dx/r_ij)^4] e_ij   wall repulsion (option)
              + g

Every pair term is antisymmetric in i, j, so fluid-fluid momentum is conserved to round-off.
Solid neighbours enter with v_j = 0 (no slip), mu_j = mu_i and, by default, mirrored pressure
(n_j = n_i, P_j = P_i).
"""

import warp as wp

from .constants import PROFILE_KERNEL_DIFFERENCE, WALL_MIRRORED, SPHConstants
from .memory import load_entry, load_vec4
from .neighbours import minimum_image
from .quintic import quintic_dwdr, quintic_w
from .ramp import strength_ramp

# CUDA fast math (approximate sqrt, division, flush-to-zero) for the neighbour passes: 22 % off the
# H100 step at 1M particles (benchmarks/results_h100_bench_fast.log); CPU code is unaffected
wp.set_module_options({"fast_math": True, "enable_backward": False})

__all__ = [
    "cos_three_half_pi", "interaction_profile", "wall_repulsion", "pair_force_terms",
    "compute_acceleration", "pair_virials", "pair_forces_by_group",
]


@wp.func
def cos_three_half_pi(q: float):
    """cos(3 pi q / 2) for 0 <= q <= 1, to float32 round-off, without a libm call.

    cos(pi t) = -sin(pi (t - 1/2)); the sine argument is folded into [-pi/2, pi/2] and summed
    as its Taylor series to z^11 (truncation below 6e-8). On CPU a libm cos cost 40 % of the
    force pass.
    """
    u = 1.5 * q - 0.5
    if u > 0.5:
        u = 1.0 - u
    z = wp.pi * u
    z2 = z * z
    s = z * (1.0 + z2 * (-1.0 / 6.0 + z2 * (1.0 / 120.0 + z2 * (-1.0 / 5040.0 + z2 * (1.0 / 362880.0 - z2 / 39916800.0)))))
    return -s


@wp.func
def interaction_profile(r: float, c: SPHConstants):
    """phi(r) of the pairwise force (dimensionless; > 0 repulsive).

    Cosine (default): cos(3 pi r / (2 h)). Kernel difference: h^3 [A W(r, h0) - B W(r, h)].
    """
    if c.profile == PROFILE_KERNEL_DIFFERENCE:
        h3 = c.h * c.h * c.h
        return h3 * (c.kd_amp_a * quintic_w(r, c.kd_h0, c.kd_a0) - c.kd_amp_b * quintic_w(r, c.h, c.kernel_a))
    return cos_three_half_pi(r / c.h)


@wp.func
def wall_repulsion(r: float, c: SPHConstants):
    """Acceleration magnitude [m/s^2] pushing a fluid particle away from a wall particle at r [m]:
    k c^2 / r [(r0 / r)^12 - (r0 / r)^4] for r < r0 (Monaghan 1994), zero beyond. It scales with c^2,
    like the pressure it backs up; below r0 / 4 the bracket is held at its value there (the 1/r
    factor still grows), and a particle that close sets a short adaptive dt (sec. 7)."""
    if r >= c.wall_repulsion_radius:
        return 0.0
    q = wp.min(c.wall_repulsion_radius / r, 4.0)  # caps (r0/r)^12 at 4^12 for r < r0 / 4
    q2 = q * q
    q4 = q2 * q2
    return c.wall_repulsion / r * (q4 * q4 * q4 - q4)


@wp.func
def pair_force_terms(
    j: int,
    x: wp.vec3,
    v: wp.vec3,
    n_i: float,
    pn_i: float,
    mu_i: float,
    m_i: float,
    ti: int,
    ramp: float,
    c: SPHConstants,
    packed_position: wp.array[wp.vec4],
    packed_velocity: wp.array[wp.vec4],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    type_viscosity: wp.array[float],
    interaction: wp.array2d[float],
):
    """The terms of neighbour j's force on particle i (all zero beyond h): returns e_ij and

        push      m_i k c^2 / r [(r0/r)^12 - (r0/r)^4]     [N]  wall repulsion (solid j, option; else 0)
        pull      ramp s_ab phi(r_ij)                        [N]  pairwise
        press     (P_i/n_i^2 + P_j/n_j^2) dW/dr(r_ij)        [N]  pressure (its force is -press e_ij)
        viscous   (mu_i + mu_j) dW/dr (v_i - v_j) / (n_i n_j (r_ij + eps))   [N, vector]

    ``pn_i`` is P_i / n_i^2; j's data come packed as (x_j, P_j/n_j^2) and (v_j, n_j) (see
    ``density``; solids carry v = 0). Solids are mirrored (n_j = n_i, P_j = P_i) unless
    WALL_SUMMATION gives them their own n, P.
    """
    xp = load_vec4(packed_position, j)
    d = minimum_image(x - wp.vec3(xp[0], xp[1], xp[2]), c.box, c.periodic)
    r2 = wp.dot(d, d)
    e = wp.vec3(0.0)
    push = float(0.0)
    pull = float(0.0)
    press = float(0.0)
    viscous = wp.vec3(0.0)
    if r2 < c.h * c.h and r2 > 0.0:
        vp = load_vec4(packed_velocity, j)
        tj = types[j]
        r = wp.sqrt(r2)
        e = d * (1.0 / r)
        dw = quintic_dwdr(r, c.h, c.kernel_a)
        pn_j = xp[3]
        n_j = vp[3]
        mu_j = mu_i
        if type_is_fluid[tj] != 0:
            mu_j = type_viscosity[tj]
        else:
            if c.wall_pressure == WALL_MIRRORED:
                n_j = n_i
                pn_j = pn_i
            if c.wall_repulsion > 0.0:
                push = m_i * wall_repulsion(r, c)
        pull = ramp * interaction[ti, tj] * interaction_profile(r, c)
        press = (pn_i + pn_j) * dw
        viscous = (mu_i + mu_j) * dw / (n_i * n_j * (r + c.viscosity_eps)) * (v - wp.vec3(vp[0], vp[1], vp[2]))
    return e, push, pull, press, viscous


@wp.kernel
def compute_acceleration(
    grid: wp.uint64,
    c: SPHConstants,
    positions: wp.array[wp.vec3],
    grid_points: wp.array[wp.vec3],
    velocities: wp.array[wp.vec3],
    number_density: wp.array[float],
    packed_position: wp.array[wp.vec4],
    packed_velocity: wp.array[wp.vec4],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    type_mass: wp.array[float],
    type_viscosity: wp.array[float],
    type_gravity: wp.array[wp.vec3],
    interaction: wp.array2d[float],
    neighbours: wp.array2d[wp.vec4i],
    neighbour_count: wp.array[wp.int32],
    step: wp.array[wp.int32],
    ramp_steps: int,
    relax_steps: int,
    accelerations: wp.array[wp.vec3],
    acceleration_norm: wp.array[float],
):
    """a_i of every fluid particle [m/s^2] (solids: 0) and |a_i| (for the time-step rule).

    ``step`` is the device clock (the time level): s is ramped over the first ``ramp_steps``
    levels and gravity (per type: ``type_gravity``) is off during the first ``relax_steps``
    (relaxation).
    """
    i = wp.tid()
    ti = types[i]
    if type_is_fluid[ti] == 0:
        accelerations[i] = wp.vec3(0.0)
        acceleration_norm[i] = 0.0
        return
    k_step = step[0]
    ramp = strength_ramp(k_step, ramp_steps)
    x = positions[i]
    v = velocities[i]
    n_i = number_density[i]
    pn_i = packed_position[i][3]
    mu_i = type_viscosity[ti]
    m_i = type_mass[ti]
    f = wp.vec3(0.0)
    count = neighbour_count[i]
    if count <= 4 * neighbours.shape[0]:
        for chunk in range((count + 3) >> 2):
            q = load_entry(neighbours, chunk, i)
            for lane in range(4):
                if 4 * chunk + lane < count:
                    e, push, pull, press, viscous = pair_force_terms(q[lane], x, v, n_i, pn_i, mu_i, m_i, ti, ramp, c,
                                                                     packed_position, packed_velocity, types,
                                                                     type_is_fluid, type_viscosity, interaction)
                    f += push * e + (pull - press) * e + viscous
    else:
        for j in wp.hash_grid_query(grid, grid_points[i], c.query_radius):
            e, push, pull, press, viscous = pair_force_terms(j, x, v, n_i, pn_i, mu_i, m_i, ti, ramp, c,
                                                             packed_position, packed_velocity, types, type_is_fluid,
                                                             type_viscosity, interaction)
            f += push * e + (pull - press) * e + viscous
    a = f / m_i
    if k_step >= relax_steps:
        a += type_gravity[ti]
    accelerations[i] = a
    acceleration_norm[i] = wp.length(a)


@wp.kernel
def pair_virials(
    grid: wp.uint64,
    c: SPHConstants,
    grid_points: wp.array[wp.vec3],
    packed_position: wp.array[wp.vec4],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    interaction: wp.array2d[float],
    step: wp.array[wp.int32],
    ramp_steps: int,
    pairwise: wp.array[float],
    pressure_term: wp.array[float],
):
    """Per fluid particle i, the virials sum_j r_ij . F_ij [N m] of two of its pair forces (solids: 0):

        pairwise:      sum_j s_ab ramp phi(r_ij) r_ij
        pressure_term: -sum_j (P_i / n_i^2 + P_j / n_j^2) dW/dr(r_ij) r_ij

    with the force passes' data (``packed_position`` = (x_j, P_j / n_j^2), solids mirrored unless
    WALL_SUMMATION), so they are those of the forces the step applied. A probe's mechanical
    pressure takes (1 / (6 V)) times their sum over its particles (warpsph.analysis.probe_pressure).
    """
    i = wp.tid()
    ti = types[i]
    if type_is_fluid[ti] == 0:
        pairwise[i] = 0.0
        pressure_term[i] = 0.0
        return
    ramp = strength_ramp(step[0], ramp_steps)
    xi = load_vec4(packed_position, i)
    x = wp.vec3(xi[0], xi[1], xi[2])
    pn_i = xi[3]
    vp = float(0.0)
    vq = float(0.0)
    for j in wp.hash_grid_query(grid, grid_points[i], c.query_radius):
        xp = load_vec4(packed_position, j)
        d = minimum_image(x - wp.vec3(xp[0], xp[1], xp[2]), c.box, c.periodic)
        r2 = wp.dot(d, d)
        if r2 < c.h * c.h and r2 > 0.0:
            tj = types[j]
            r = wp.sqrt(r2)
            pn_j = xp[3]
            if type_is_fluid[tj] == 0 and c.wall_pressure == WALL_MIRRORED:
                pn_j = pn_i
            vp += ramp * interaction[ti, tj] * interaction_profile(r, c) * r
            vq -= (pn_i + pn_j) * quintic_dwdr(r, c.h, c.kernel_a) * r
    pairwise[i] = vp
    pressure_term[i] = vq


FORCE_TERMS = 4
"""Terms of ``pair_forces_by_group``, in this order: pressure, viscosity, pairwise, wall repulsion."""


@wp.kernel
def pair_forces_by_group(
    grid: wp.uint64,
    c: SPHConstants,
    grid_points: wp.array[wp.vec3],
    positions: wp.array[wp.vec3],
    packed_position: wp.array[wp.vec4],
    packed_velocity: wp.array[wp.vec4],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    type_mass: wp.array[float],
    type_viscosity: wp.array[float],
    interaction: wp.array2d[float],
    step: wp.array[wp.int32],
    ramp_steps: int,
    group: wp.array[wp.int32],
    forces: wp.array3d[wp.vec3],
):
    """Per fluid particle i and group g, the forces [N] of its neighbours in g, term by term:

        forces[i, g, 0] = -sum_{j in g} (P_i/n_i^2 + P_j/n_j^2) dW/dr(r_ij) e_ij            pressure
        forces[i, g, 1] =  sum_{j in g} (mu_i + mu_j) dW/dr (v_i - v_j) / (n_i n_j (r_ij + eps))   viscosity
        forces[i, g, 2] =  sum_{j in g} ramp s_ab phi(r_ij) e_ij                             pairwise
        forces[i, g, 3] =  sum_{j in g, solid} m_i k c^2 / r_ij [...] e_ij                   wall repulsion

    (``pair_force_terms``; solids and particles of group < 0 get none, nor act). Over all groups
    and terms this is the force of the step's force pass, m_i (a_i - g_i): the pass's packed data
    are read, v_i included, so the viscous term is the one the step applied.
    """
    i = wp.tid()
    ti = types[i]
    groups = forces.shape[1]
    for g in range(groups):
        for k in range(FORCE_TERMS):
            forces[i, g, k] = wp.vec3(0.0)
    if type_is_fluid[ti] == 0 or group[i] < 0:
        return
    ramp = strength_ramp(step[0], ramp_steps)
    x = positions[i]
    vi = load_vec4(packed_velocity, i)
    v = wp.vec3(vi[0], vi[1], vi[2])
    n_i = vi[3]
    pn_i = packed_position[i][3]
    mu_i = type_viscosity[ti]
    m_i = type_mass[ti]
    for j in wp.hash_grid_query(grid, grid_points[i], c.query_radius):
        g = group[j]
        if g >= 0 and g < groups:
            e, push, pull, press, viscous = pair_force_terms(j, x, v, n_i, pn_i, mu_i, m_i, ti, ramp, c, packed_position,
                                                             packed_velocity, types, type_is_fluid, type_viscosity,
                                                             interaction)
            forces[i, g, 0] = forces[i, g, 0] - press * e
            forces[i, g, 1] = forces[i, g, 1] + viscous
            forces[i, g, 2] = forces[i, g, 2] + pull * e
            forces[i, g, 3] = forces[i, g, 3] + push * e
