"""The pairwise-force SPH solver: one velocity-Verlet step as a fixed sequence of kernel launches.

The step never allocates or copies to the host, so on CUDA it is captured once into a graph and
replayed. Every ``reorder_interval`` steps the particle data are sorted by grid cell.
"""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from . import kernels as K
from .params import (
    Domain,
    EquationOfState,
    InteractionProfile,
    Parameters,
    WallPressure,
    kernel_constant,
)
from .state import State

__all__ = ["PairwiseForceSolver", "grid_layout", "grid_dimensions", "neighbour_capacity"]

_NO_STEP = 2147483647
_MAX_GRID_CELLS = 1 << 22


def grid_layout(domain: Domain, h: float, max_cells: int = _MAX_GRID_CELLS):
    """Hash-grid dimensions and per-axis cell widths w [m] for ``domain`` (see ``kernels.neighbours``).

    ``h`` is the nominal cell width (the support radius unless a finer grid is asked for).
    Periodic axes: w = L / floor(L / h), the box is exactly ``dims[a]`` cells. Closed axes: w = h,
    ``dims[a]`` covers the box unless the total passes ``max_cells``, beyond which cells share hash
    buckets: extra candidates, never wrong answers (every loop tests the distance).
    Returns (dims, widths).
    """
    size = domain.size
    dims = [max(1, math.ceil(L / h)) for L in size]
    widths = [h] * 3
    for a in range(3):
        if domain.periodic[a]:
            dims[a] = int(math.floor(size[a] / h * (1.0 + 1e-9)))
            widths[a] = size[a] / dims[a]
    closed = [a for a in range(3) if not domain.periodic[a]]
    total = dims[0] * dims[1] * dims[2]
    if total > max_cells and closed:
        f = (max_cells / total) ** (1.0 / len(closed))
        for a in closed:
            dims[a] = max(1, int(dims[a] * f))
    return tuple(dims), tuple(widths)


def grid_dimensions(domain: Domain, h: float) -> tuple[int, int, int]:
    """Hash-grid dimensions of :func:`grid_layout`."""
    return grid_layout(domain, h)[0]


def neighbour_capacity(params: Parameters) -> int:
    """Neighbour-list slots per particle: 25 % above a lattice's count within h (1 + skin), plus 16
    (the solver rounds it up to a multiple of four)."""
    if params.neighbour_capacity is not None:
        return int(params.neighbour_capacity)
    r = params.h * (1.0 + params.neighbour_skin) / params.dx
    return int(math.ceil(1.25 * 4.0 / 3.0 * math.pi * r**3)) + 16


class PairwiseForceSolver:
    """Kernels, static model arrays and scratch buffers for one particle count on one device.

    Args:
        params: Model parameters.
        domain: The box (resolved: never ``None`` here).
        particle_count: Number of particles (fluid and solid) in the states it will step.
        device: Warp device.
        cell_ratio: Hash-grid cell width as a fraction of h (1: cells of width h, 27 cells per
            query; 0.5: 125 smaller cells, about 40 % fewer candidates). Answers do not depend
            on it beyond summation order.
    """

    def __init__(self, params: Parameters, domain: Domain, particle_count: int, device, *, cell_ratio: float = 1.0):
        if not 0.2 <= cell_ratio <= 1.0:
            raise ValueError(f"cell_ratio = {cell_ratio!r}; the grid cell width must be 0.2 h to h")
        self.params = params
        self.domain = domain
        self.device = wp.get_device(device)
        self.particle_count = int(particle_count)
        p = params
        h = p.h

        c = K.SPHConstants()
        c.h = h
        c.kernel_a = kernel_constant(h, p.kernel_normalisation)
        c.sound_speed2 = p.sound_speed**2
        c.eos = 1 if p.eos is EquationOfState.TAIT else 0
        c.clamp_negative_pressure = 1 if p.clamp_negative_pressure else 0
        c.wall_pressure = 1 if p.wall_pressure is WallPressure.SUMMATION else 0
        c.profile = 1 if p.profile is InteractionProfile.KERNEL_DIFFERENCE else 0
        c.kd_h0 = p.kd_h0_ratio * h
        c.kd_a0 = kernel_constant(p.kd_h0_ratio * h, p.kernel_normalisation)
        c.kd_amp_a = p.kd_amplitude_a if c.profile == 1 else 0.0
        c.kd_amp_b = p.kd_b
        c.viscosity_eps = p.viscosity_eps * p.h_s
        c.wall_repulsion = p.wall_repulsion * p.sound_speed**2
        c.wall_repulsion_radius = p.dx
        c.eos_ramp_steps = p.ramp_steps if p.eos_ramp else 0
        c.lower = wp.vec3(*domain.lower)
        c.upper = wp.vec3(*domain.upper)
        c.box = wp.vec3(*domain.size)
        c.inv_box = wp.vec3(*[1.0 / L for L in domain.size])
        c.periodic = wp.vec3i(*[1 if q else 0 for q in domain.periodic])
        dims, widths = grid_layout(domain, h * cell_ratio)
        c.inv_cell = wp.vec3(*[1.0 / w for w in widths])
        c.query_radius = max(h / w for w in widths)
        c.list_radius = h * (1.0 + p.neighbour_skin)
        c.list_query_radius = max(c.list_radius / w for w in widths)
        c.skin_half = 0.5 * p.neighbour_skin * h
        self.constants = c

        dev = self.device
        # type tables carry one extra, internal type at index type_count: the reserve of
        # not-yet-emitted source particles (not fluid, no interactions, parked off the domain)
        nt = p.type_count
        self.reserve_type = nt
        rho_ref = p.types[p.fluid_type_ids[0]].density
        self.type_is_fluid = wp.array([1 if t.is_fluid else 0 for t in p.types] + [0], dtype=wp.int32, device=dev)
        self.type_mass = wp.array([p.type_mass(k) for k in range(nt)] + [1.0], dtype=float, device=dev)
        self.type_rho0 = wp.array(
            [t.density if t.is_fluid else rho_ref for t in p.types] + [rho_ref], dtype=float, device=dev
        )
        self.type_viscosity = wp.array(
            [t.viscosity if t.is_fluid else 0.0 for t in p.types] + [0.0], dtype=float, device=dev
        )
        self.type_gravity = wp.array([p.type_gravity(k) for k in range(nt)] + [(0.0, 0.0, 0.0)], dtype=wp.vec3, device=dev)
        s_ab = np.zeros((nt + 1, nt + 1), dtype=np.float32)
        s_ab[:nt, :nt] = np.asarray(p.interaction)
        self.interaction = wp.array(s_ab, dtype=float, device=dev)
        self.sources: list[dict] = []

        self.adaptive = p.dt is None
        # the step-independent limits (dt_safety is applied per step) or the fixed dt
        self.dt_static = min(p.dt_limit_sound(), p.dt_limit_viscous()) if self.adaptive else float(p.dt)

        n = self.particle_count
        self.grid = wp.HashGrid(*dims, device=dev)
        self.grid.reserve(max(n, 1))
        self.grid_points = wp.zeros(n, dtype=wp.vec3, device=dev)
        # indexed [entry, particle] in the kernels, four neighbours an entry; stored entry-major on
        # CUDA (coalesced across a warp) and particle-major on CPU (one thread walks its own row)
        entries = -(-neighbour_capacity(p) // 4)
        if dev.is_cuda or entries == 0:
            self.neighbours = wp.zeros((entries, n), dtype=wp.vec4i, device=dev)
        else:
            self.neighbours = wp.zeros((n, entries), dtype=wp.vec4i, device=dev).transpose()
        self.neighbour_count = wp.zeros(n, dtype=wp.int32, device=dev)
        self.acceleration_norm = wp.zeros(n, dtype=float, device=dev)
        # what the force pass gathers per neighbour: (x, P/n^2) and (v, n), written by the density pass
        self.packed_position = wp.zeros(n, dtype=wp.vec4, device=dev)
        self.packed_velocity = wp.zeros(n, dtype=wp.vec4, device=dev)
        self.wall_in_use = wp.zeros(n, dtype=wp.int32, device=dev)
        self.reference_positions = wp.zeros(n, dtype=wp.vec3, device=dev)
        self.rebuild_list = wp.ones(1, dtype=wp.int32, device=dev)
        self._virials: tuple[wp.array, wp.array] | None = None  # pair_virials' outputs, made on first use
        self._forces_by_group: wp.array | None = None  # pair_forces_by_group's output, made on first use
        # rebuild the list only when rebuild_list is set (a conditional graph node on CUDA);
        # False rebuilds it every step, as with no skin
        self.conditional_rebuild = True
        # threads per block of the neighbour passes (list build, density, forces)
        self.block_dim = 128  # H100, 1M particles: 12.1 ms against 13.3 at 256 (benchmarks/results_h100_bench_new.log)
        # chain of block maxima: n -> ceil(n / B) -> ... -> 1 (the last is max |a|)
        self._max_levels = []
        size = n
        while True:
            size = -(-size // K.reduce.REDUCE_BLOCK)
            self._max_levels.append(wp.zeros(size, dtype=float, device=dev))
            if size == 1:
                break
        self.max_acceleration = self._max_levels[-1]
        self.error_step = wp.array([_NO_STEP], dtype=wp.int32, device=dev)
        self.error_key = wp.array([_NO_STEP], dtype=wp.int32, device=dev)
        self.dt_violation_step = wp.array([_NO_STEP], dtype=wp.int32, device=dev)
        self.order = wp.zeros(n, dtype=wp.int32, device=dev)
        self._scratch: dict = {}

    # -- passes ------------------------------------------------------------------------------

    def compute_forces(self, state: State):
        """Rebuild the grid and the neighbour list, then n, P (sec. 2-3) and a (sec. 4-5)."""
        self.build_grid(state)
        self.build_neighbour_list(state)
        self.compute_density(state)
        self.compute_acceleration(state)

    def build_neighbour_list(self, state: State):
        """Neighbours within h (1 + skin) of every fluid particle; needs a current grid."""
        wp.launch(
            K.neighbours.build_neighbour_list,
            dim=self.particle_count,
            inputs=[
                self.grid.id, self.constants, self.packed_position, self.grid_points, state.types,
                self.type_is_fluid, self.neighbours, self.neighbour_count, self.reference_positions,
            ],
            device=self.device,
            block_dim=self.block_dim,
        )
        wp.launch(K.neighbours.set_flag, dim=1, inputs=[self.rebuild_list, 0], device=self.device)

    def compute_density(self, state: State):
        """n and P (sec. 2-3) over the neighbour list, and the packed pair data; needs the grid and list."""
        c, n, dev = self.constants, self.particle_count, self.device
        wp.launch(
            K.density.compute_density,
            dim=n,
            inputs=[
                self.grid.id, c, state.velocities, self.grid_points, state.types,
                self.type_is_fluid, self.type_mass, self.type_rho0, self.neighbours, self.neighbour_count,
                state.number_density, state.pressure, self.wall_in_use,
                self.packed_position, self.packed_velocity, state.step,
            ],
            device=dev,
            block_dim=self.block_dim,
        )
        if self.params.wall_pressure is WallPressure.SUMMATION:
            wp.launch(
                K.density.compute_wall_density,
                dim=n,
                inputs=[
                    self.grid.id, c, state.positions, self.grid_points, state.types, self.type_mass,
                    self.type_rho0, self.wall_in_use, state.number_density, state.pressure,
                    self.packed_position, self.packed_velocity, state.step,
                ],
                device=dev,
            )

    def compute_acceleration(self, state: State):
        """a (sec. 4-5) and max |a|; needs n, P and the neighbour list."""
        p, c, n, dev = self.params, self.constants, self.particle_count, self.device
        wp.launch(
            K.forces.compute_acceleration,
            dim=n,
            inputs=[
                self.grid.id, c, state.positions, self.grid_points, state.velocities, state.number_density,
                self.packed_position, self.packed_velocity, state.types, self.type_is_fluid, self.type_mass,
                self.type_viscosity, self.type_gravity, self.interaction, self.neighbours, self.neighbour_count,
                state.step, p.ramp_steps, p.relax_steps, state.accelerations, self.acceleration_norm,
            ],
            device=dev,
            block_dim=self.block_dim,
        )
        src = self.acceleration_norm
        for dst in self._max_levels:
            wp.launch_tiled(
                K.reduce.block_max, dim=[dst.shape[0]], inputs=[src, dst], block_dim=K.reduce.REDUCE_BLOCK, device=dev
            )
            src = dst

    def pair_virials(self, state: State) -> tuple[wp.array, wp.array]:
        """Per-particle virials of the pairwise and pressure-term forces (``K.forces.pair_virials``) at
        the current time level; needs the grid and packed data of the last step (device order)."""
        if self._virials is None:
            self._virials = (wp.zeros(self.particle_count, dtype=float, device=self.device),
                             wp.zeros(self.particle_count, dtype=float, device=self.device))
        wp.launch(
            K.forces.pair_virials,
            dim=self.particle_count,
            inputs=[
                self.grid.id, self.constants, self.grid_points, self.packed_position, state.types, self.type_is_fluid,
                self.interaction, state.step, self.params.ramp_steps, *self._virials,
            ],
            device=self.device,
        )
        return self._virials

    def pair_forces_by_group(self, state: State, group: wp.array, groups: int) -> wp.array:
        """Per fluid particle, the forces of its neighbours of each of ``groups`` groups, by term
        (``K.forces.pair_forces_by_group``: shape (n, groups, 4) of vec3 [N]) at the current time
        level; ``group`` in device order (< 0: in no group). Needs the grid and packed data of the
        last step (device order). The output array is kept for the next call with as many groups (the
        kernel writes every entry)."""
        out = self._forces_by_group
        if out is None or out.shape[1] != groups:
            out = wp.empty((self.particle_count, groups, K.forces.FORCE_TERMS), dtype=wp.vec3, device=self.device)
            self._forces_by_group = out
        wp.launch(
            K.forces.pair_forces_by_group,
            dim=self.particle_count,
            inputs=[
                self.grid.id, self.constants, self.grid_points, state.positions, self.packed_position,
                self.packed_velocity, state.types, self.type_is_fluid, self.type_mass, self.type_viscosity,
                self.interaction, state.step, self.params.ramp_steps, group, out,
            ],
            device=self.device,
        )
        return out

    def build_grid(self, state: State):
        """Hash grid over the grid coordinates of the current positions (unit cells); refreshes the
        x of the packed (x, P/n^2) that the list, density and force passes read."""
        c = self.constants
        wp.launch(
            K.neighbours.grid_coordinates,
            dim=self.particle_count,
            inputs=[state.positions, c.lower, c.inv_cell, self.grid_points, self.packed_position],
            device=self.device,
        )
        self.grid.build(self.grid_points, 1.0)

    def choose_time_step(self, state: State):
        """dt of the next step from the limits of model.md sec. 7 (or check the fixed dt)."""
        wp.launch(
            K.integrate.choose_time_step,
            dim=1,
            inputs=[
                self.params.h_s, self.dt_static, self.params.dt_safety, 1 if self.adaptive else 0,
                self.max_acceleration, state.step, state.dt, self.dt_violation_step,
            ],
            device=self.device,
        )

    def initialise(self, state: State):
        """Forces and dt at the state's time level (the start of a run, or after a restore)."""
        if not self.adaptive:
            state.dt.fill_(self.dt_static)
        self.compute_forces(state)
        if self.adaptive:
            self.choose_time_step(state)

    def step(self, state: State, *, reorder: bool = False):
        """One kick-drift-kick step of ``state`` in place (sec. 7)."""
        p, c, n, dev = self.params, self.constants, self.particle_count, self.device
        wp.launch(
            K.integrate.kick_drift,
            dim=n,
            inputs=[
                c, state.types, state.ids, self.type_is_fluid, state.accelerations, state.dt, state.step,
                state.positions, state.velocities, self.reference_positions, self.rebuild_list,
                self.error_step, self.error_key,
            ],
            device=dev,
        )
        wp.launch(K.integrate.advance_clock, dim=1, inputs=[p.relax_steps, state.dt, state.time, state.step], device=dev)
        for src in self.sources:
            wp.launch(
                K.sources.emit_particles,
                dim=n,
                inputs=[
                    src["sites"], src["velocity"], src["type"], self.reserve_type, src["first_id"], src["capacity"],
                    src["period"], src["start_time"], state.time, state.types, state.ids, state.positions,
                    state.velocities, state.accelerations, self.rebuild_list,
                ],
                device=dev,
            )
        if reorder:
            self.reorder(state)
        # every step: a hash-grid build cannot sit in a conditional graph node (CUDA refuses to
        # instantiate it there)
        self.build_grid(state)
        if self.params.neighbour_skin == 0.0 or reorder or not self.conditional_rebuild:
            self.build_neighbour_list(state)
        else:
            wp.capture_if(self.rebuild_list, on_true=self.build_neighbour_list, state=state)
        self.compute_density(state)
        self.compute_acceleration(state)
        wp.launch(
            K.integrate.kick,
            dim=n,
            inputs=[
                state.types, state.ids, self.type_is_fluid, state.accelerations, state.dt, state.step,
                p.relax_steps, p.relax_damping, p.anneal_steps, p.anneal_speed, p.anneal_seed, p.quench_steps,
                p.anneal_cool_steps, state.velocities,
            ],
            device=dev,
        )
        self.choose_time_step(state)

    def reorder(self, state: State):
        """Permute every particle array into grid-cell order (positions must be current)."""
        n, dev = self.particle_count, self.device
        self.build_grid(state)
        wp.launch(K.reorder.cell_order, dim=n, inputs=[self.grid.id, self.order], device=dev)
        for a in state.particle_arrays():
            tmp = self._scratch_like(a)
            wp.launch(K.reorder.gather, dim=n, inputs=[a, self.order, tmp], device=dev)
            wp.copy(a, tmp)

    def add_source(self, source, first_id: int):
        """Register an inflow :class:`warpsph.Source` whose reserve has ids first_id, first_id + 1, ..."""
        self.sources.append(
            {
                "sites": wp.array(np.asarray(source.sites, dtype=np.float32), dtype=wp.vec3, device=self.device),
                "velocity": wp.vec3(*source.velocity),
                "type": int(source.type),
                "first_id": int(first_id),
                "capacity": int(source.capacity),
                "period": float(source.period),
                "start_time": float(source.start_time),
            }
        )

    def _scratch_like(self, a: wp.array) -> wp.array:
        key = (a.dtype, a.shape)
        if key not in self._scratch:
            self._scratch[key] = wp.empty_like(a)
        return self._scratch[key]

    def prepare_scratch(self, state: State):
        """Allocate reorder buffers before any graph capture."""
        for a in state.particle_arrays():
            self._scratch_like(a)
