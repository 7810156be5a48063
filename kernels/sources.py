"""Inflow sources: reserve particles become fluid on a fixed schedule (issue 3 item 3).

Reserve particle k of a source (k = id - first_id) belongs to layer k // S and site k % S of
its S sites; it is emitted at t_k = t0 + (k // S) period, placed at its site advanced by
v (t - t_k) and given velocity v. Before that it waits outside the domain as the internal
reserve type, which no kernel treats as fluid or lists as a neighbour. An emission forces a
neighbour-list rebuild in the same step.
"""

import warp as wp

__all__ = ["emit_particles"]

wp.set_module_options({"enable_backward": False})  # forward simulation only: no adjoint kernels to compile


@wp.kernel
def emit_particles(
    sites: wp.array[wp.vec3],
    velocity: wp.vec3,
    fluid_type: int,
    reserve_type: int,
    first_id: int,
    capacity: int,
    period: wp.float64,
    start_time: wp.float64,
    time: wp.array[wp.float64],
    types: wp.array[wp.int32],
    ids: wp.array[wp.int32],
    positions: wp.array[wp.vec3],
    velocities: wp.array[wp.vec3],
    accelerations: wp.array[wp.vec3],
    rebuild_list: wp.array[wp.int32],
):
    i = wp.tid()
    if types[i] != reserve_type:
        return
    k = ids[i] - first_id
    if k < 0 or k >= capacity:
        return
    n_sites = sites.shape[0]
    t_emit = start_time + wp.float64(k // n_sites) * period
    t = time[0]
    if t >= t_emit:
        types[i] = fluid_type
        positions[i] = sites[k % n_sites] + velocity * float(t - t_emit)
        velocities[i] = velocity
        accelerations[i] = wp.vec3(0.0)
        rebuild_list[0] = 1  # it is in no neighbour list yet
