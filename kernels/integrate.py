"""Velocity-Verlet (kick-drift-kick) integration and the device clock, model.md sec. 7.

One step with dt_n:  v += dt_n/2 a;  x += dt_n v;  (neighbours, n, P, a);  v += dt_n/2 a.
Then the clock advances (t += dt_n outside relaxation, step += 1) and the next step's dt is
chosen on the device from

    dt <= 0.25 h_s / c,   dt <= 0.125 h_s^2 rho / mu,   dt <= 0.25 sqrt(h_s / max|a|),   h_s = h/3

so the step loop needs no host round trip. A fixed dt is checked against the same limits.
Blow-ups (non-finite state, a particle leaving the box along a closed axis) are recorded by the
first step in which they happen and the smallest particle id, for the host to report.
"""

import warp as wp

from .constants import SPHConstants
from .neighbours import minimum_image, wrap_periodic

wp.set_module_options({"enable_backward": False})  # forward simulation only: no adjoint kernels to compile

__all__ = [
    "ERROR_NONE",
    "ERROR_NOT_FINITE",
    "ERROR_LEFT_DOMAIN",
    "kick_drift",
    "kick",
    "advance_clock",
    "choose_time_step",
]

ERROR_NONE = wp.constant(0)
ERROR_NOT_FINITE = wp.constant(1)
ERROR_LEFT_DOMAIN = wp.constant(2)
NO_STEP = wp.constant(2147483647)


@wp.func
def _is_finite3(v: wp.vec3):
    return wp.isfinite(v[0]) and wp.isfinite(v[1]) and wp.isfinite(v[2])


@wp.kernel
def kick_drift(
    c: SPHConstants,
    types: wp.array[wp.int32],
    ids: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    accelerations: wp.array[wp.vec3],
    dt: wp.array[float],
    step: wp.array[wp.int32],
    positions: wp.array[wp.vec3],
    velocities: wp.array[wp.vec3],
    reference_positions: wp.array[wp.vec3],
    rebuild_list: wp.array[wp.int32],
    error_step: wp.array[wp.int32],
    error_key: wp.array[wp.int32],
):
    """v += dt/2 a; x += dt v, folded into the box along periodic axes; blow-up check; and the
    Verlet-list test: a displacement beyond skin h / 2 since the last list build raises
    ``rebuild_list`` (every writer writes 1)."""
    i = wp.tid()
    if type_is_fluid[types[i]] == 0:
        return
    h = dt[0]
    v = velocities[i] + 0.5 * h * accelerations[i]
    x = wrap_periodic(positions[i] + h * v, c.lower, c.upper, c.periodic)
    velocities[i] = v
    positions[i] = x
    if c.skin_half > 0.0:
        moved = minimum_image(x - reference_positions[i], c.box, c.periodic)
        if wp.dot(moved, moved) > c.skin_half * c.skin_half:
            rebuild_list[0] = 1
    code = ERROR_NONE
    if not (_is_finite3(x) and _is_finite3(v)):
        code = ERROR_NOT_FINITE
    else:
        for ax in range(3):
            if c.periodic[ax] == 0 and (x[ax] < c.lower[ax] or x[ax] > c.upper[ax]):
                code = ERROR_LEFT_DOMAIN
    if code != ERROR_NONE:
        k = step[0]
        if error_step[0] >= k:
            wp.atomic_min(error_step, 0, k)
            wp.atomic_min(error_key, 0, ids[i] * 4 + code)


@wp.func
def langevin_kick(v: wp.vec3, friction: float, speed: float, rng: wp.uint32):
    """Ornstein-Uhlenbeck step v <- (1 - a) v + sqrt(a (2 - a)) u xi (xi ~ N(0, 1) per component):
    keeps <v_x^2> = u^2 once settled, whatever a. Returns the new v."""
    state = rng
    xi = wp.vec3(wp.randn(state), wp.randn(state), wp.randn(state))
    return v * (1.0 - friction) + (wp.sqrt(friction * (2.0 - friction)) * speed) * xi


@wp.kernel
def kick(
    types: wp.array[wp.int32],
    ids: wp.array[wp.int32],
    type_is_fluid: wp.array[wp.int32],
    accelerations: wp.array[wp.vec3],
    dt: wp.array[float],
    step: wp.array[wp.int32],
    relax_steps: int,
    relax_damping: float,
    anneal_steps: int,
    anneal_speed: float,
    anneal_seed: int,
    quench_steps: int,
    anneal_cool_steps: int,
    velocities: wp.array[wp.vec3],
):
    """v += dt/2 a, closing a step (``step`` already advanced to the new time level).

    During relaxation v is damped by (1 - relax_damping) per step and zeroed by its last step; on
    the steps k = K - anneal_steps ... K - 1, K = relax_steps - quench_steps, the damping is a
    Langevin kick instead (:func:`langevin_kick`, a = relax_damping, u = anneal_speed
    sqrt(min(1, (K - k) / C)), C = anneal_cool_steps, or anneal_steps where that is 0), its noise keyed by (anneal_seed, k, particle id): independent of the particle
    order, so a restored run continues the same noise (statistically, not bitwise, the same on
    CPU and CUDA).
    """
    i = wp.tid()
    if type_is_fluid[types[i]] == 0:
        return
    v = velocities[i] + 0.5 * dt[0] * accelerations[i]
    k = step[0]
    if k == relax_steps:
        v = wp.vec3(0.0)
    elif k < relax_steps:
        left = relax_steps - quench_steps - k
        if left > 0 and left <= anneal_steps:
            cool = anneal_steps
            if anneal_cool_steps > 0:
                cool = anneal_cool_steps
            u = anneal_speed * wp.sqrt(wp.min(1.0, float(left) / float(cool)))
            step_key = wp.randi(wp.rand_init(anneal_seed, k))  # a hash of (seed, step): seeds s and s + 1 differ
            v = langevin_kick(v, relax_damping, u, wp.rand_init(step_key, ids[i]))
        else:
            v = v * (1.0 - relax_damping)
    velocities[i] = v


@wp.kernel
def advance_clock(
    relax_steps: int,
    dt: wp.array[float],
    time: wp.array[wp.float64],
    step: wp.array[wp.int32],
):
    """t += dt (physical steps only: relaxation leaves t at 0) and step += 1."""
    k = step[0]
    if k >= relax_steps:
        time[0] = time[0] + wp.float64(dt[0])
    step[0] = k + 1


@wp.kernel
def choose_time_step(
    h_s: float,
    dt_static: float,
    dt_safety: float,
    adaptive: int,
    max_acceleration: wp.array[float],
    step: wp.array[wp.int32],
    dt: wp.array[float],
    dt_violation_step: wp.array[wp.int32],
):
    """dt for the next step from the limits of sec. 7, or check a fixed dt against them.

    ``dt_static`` is min(0.25 h_s / c, 0.125 h_s^2 rho / mu) (adaptive) or the fixed dt. A fixed
    dt above 0.25 sqrt(h_s / max|a|) records the first step where that happened.
    """
    amax = max_acceleration[0]
    dt_acc = float(1.0e30)
    if amax > 0.0:
        dt_acc = 0.25 * wp.sqrt(h_s / amax)
    if adaptive != 0:
        dt[0] = dt_safety * wp.min(dt_static, dt_acc)
    elif dt_static > dt_acc and dt_violation_step[0] == NO_STEP:
        dt_violation_step[0] = step[0]
