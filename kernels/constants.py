"""The constants every pass needs, packed in one Warp struct (built by ``warpsph.solver``)."""

import warp as wp

__all__ = ["SPHConstants", "EOS_LINEAR", "EOS_TAIT", "WALL_MIRRORED", "WALL_SUMMATION",
           "PROFILE_COSINE", "PROFILE_KERNEL_DIFFERENCE"]

EOS_LINEAR = wp.constant(0)
EOS_TAIT = wp.constant(1)
WALL_MIRRORED = wp.constant(0)
WALL_SUMMATION = wp.constant(1)
PROFILE_COSINE = wp.constant(0)
PROFILE_KERNEL_DIFFERENCE = wp.constant(1)


@wp.struct
class SPHConstants:
    """Static model constants, SI units.

    Attributes:
        h: kernel support radius [m].
        kernel_a: quintic normalisation a [m^-3] for support h.
        sound_speed2: c^2 [m^2/s^2].
        eos: EOS_LINEAR or EOS_TAIT.
        clamp_negative_pressure: 1 to use P = max(P, 0).
        wall_pressure: WALL_MIRRORED or WALL_SUMMATION.
        profile: PROFILE_COSINE or PROFILE_KERNEL_DIFFERENCE.
        kd_h0: inner support h0 of the kernel-difference profile [m].
        kd_a0: quintic normalisation for support h0 [m^-3].
        kd_amp_a, kd_amp_b: amplitudes A, B of the kernel-difference profile.
        viscosity_eps: guard eps added to r in the Morris term [m].
        wall_repulsion: k c^2 of the fluid-solid repulsion [m^2/s^2] (0: off).
        wall_repulsion_radius: its range r0 = dx [m].
        eos_ramp_steps: the pressure force is ramped with s over this many steps (0: not ramped).
        lower, upper: domain box [m]; box = upper - lower.
        periodic: per axis 1 if periodic.
        inv_cell: per-axis inverse hash-grid cell width [1/m] (see ``neighbours``).
        query_radius: hash-grid query radius in grid coordinates, max_a(h inv_cell_a).
        list_radius: neighbour-list radius r_l = h (1 + skin) [m].
        list_query_radius: query radius for r_l in grid coordinates.
        skin_half: skin h / 2 [m]: a displacement beyond it since the last list build forces a
            rebuild (0: the list is rebuilt every step anyway).
    """

    h: float
    kernel_a: float
    sound_speed2: float
    eos: int
    clamp_negative_pressure: int
    wall_pressure: int
    profile: int
    kd_h0: float
    kd_a0: float
    kd_amp_a: float
    kd_amp_b: float
    viscosity_eps: float
    wall_repulsion: float
    wall_repulsion_radius: float
    eos_ramp_steps: int
    lower: wp.vec3
    upper: wp.vec3
    box: wp.vec3
    inv_box: wp.vec3
    periodic: wp.vec3i
    inv_cell: wp.vec3
    query_radius: float
    list_radius: float
    list_query_radius: float
    skin_half: float
