"""Momentum equation of the pairwise-force model, model.md sec. 4-5.

    dv_i/dt = -(1/m_i) sum_j (P_i/n_i^2 + P_j/n_j^2) dW/dr(r_ij) e_ij                 pressure
              + (1/m_i) sum_j (mu_i + mu_j) (v_i - v_j) dW/dr(r_ij) / (n_i n_j (r_ij + eps))   viscosity
              + (1/m_i) sum_j s_ab phi(r_ij) e_ij                                      pairwise
              + g

Every pair term is antisymmetric in i, j, so fluid-fluid momentum is conserved to round-off.
Solid neighbours enter with v_j = 0 (no slip), mu_j = mu_i and, by default, mirrored pressure
(n_j = n_i, P_j = P_i).
"""

import warp as wp

from .constants import PROFILE_KERNEL_DIFFERENCE, WALL_MIRRORED, SPHConstants
from .neighbours import image_active, image_shift
from .quintic import quintic_dwdr, quintic_w

__all__ = ["interaction_profile", "compute_acceleration"]


@wp.func
def interaction_profile(r: float, c: SPHConstants):
    """phi(r) of the pairwise force (dimensionless; > 0 repulsive).

    Cosine (default): cos(3 pi r / (2 h)). Kernel difference: h^3 [A W(r, h0) - B W(r, h)].
    """
    if c.profile == PROFILE_KERNEL_DIFFERENCE:
        h3 = c.h * c.h * c.h
        return h3 * (c.kd_amp_a * quintic_w(r, c.kd_h0, c.kd_a0) - c.kd_amp_b * quintic_w(r, c.h, c.kernel_a))
    return wp.cos(1.5 * wp.pi * r / c.h)


@wp.func
def strength_ramp(step: int, ramp_steps: int):
    """0.5 (1 - cos(pi k / K)) for k < K, else 1 (sec. 5)."""
    if step >= ramp_steps:
        return 1.0
    return 0.5 * (1.0 - wp.cos(wp.pi * float(step) / float(ramp_steps)))


@wp.kernel
def compute_acceleration(
    grid: wp.uint64,
    c: SPHConstants,
    positions: wp.array[wp.vec3],
    velocities: wp.array[wp.vec3],
    number_density: wp.array[float],
    pressure: wp.array[float],
    types: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    type_mass: wp.array[float],
    type_viscosity: wp.array[float],
    interaction: wp.array2d[float],
    step: wp.array[wp.int32],
    ramp_steps: int,
    relax_steps: int,
    accelerations: wp.array[wp.vec3],
    max_acceleration: wp.array[float],
):
    """a_i of every fluid particle [m/s^2] (solids: 0), and max |a| over fluids (atomic max).

    ``step`` is the device clock: s is ramped over the first ``ramp_steps`` steps and gravity
    is off during the first ``relax_steps`` (relaxation).
    """
    i = wp.tid()
    ti = types[i]
    if type_is_fluid[ti] == 0:
        accelerations[i] = wp.vec3(0.0)
        return
    k_step = step[0]
    ramp = strength_ramp(k_step, ramp_steps)
    x = positions[i]
    v = velocities[i]
    n_i = number_density[i]
    p_i = pressure[i]
    mu_i = type_viscosity[ti]
    pn_i = p_i / (n_i * n_i)
    h2 = c.h * c.h
    f = wp.vec3(0.0)
    for k in range(8):
        if image_active(x, k, c.lower, c.upper, c.periodic, c.h):
            xq = x + image_shift(x, k, c.lower, c.upper, c.periodic, c.h)
            for j in wp.hash_grid_query(grid, xq, c.h):
                d = xq - positions[j]
                r2 = wp.dot(d, d)
                if r2 < h2 and r2 > 0.0:
                    r = wp.sqrt(r2)
                    e = d / r
                    tj = types[j]
                    dw = quintic_dwdr(r, c.h, c.kernel_a)
                    pn_j = pn_i
                    n_j = n_i
                    mu_j = mu_i
                    v_j = wp.vec3(0.0)
                    if type_is_fluid[tj] != 0:
                        n_j = number_density[j]
                        pn_j = pressure[j] / (n_j * n_j)
                        mu_j = type_viscosity[tj]
                        v_j = velocities[j]
                    elif c.wall_pressure != WALL_MIRRORED:
                        n_j = number_density[j]
                        pn_j = pressure[j] / (n_j * n_j)
                    f_pair = (ramp * interaction[ti, tj] * interaction_profile(r, c) - (pn_i + pn_j) * dw) * e
                    f_pair += (mu_i + mu_j) * dw / (n_i * n_j * (r + c.viscosity_eps)) * (v - v_j)
                    f += f_pair
    a = f / type_mass[ti]
    if k_step >= relax_steps:
        a += c.gravity
    accelerations[i] = a
    wp.atomic_max(max_acceleration, 0, wp.length(a))
