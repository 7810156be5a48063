"""``Simulation``: a run of the pairwise-force SPH model on one device."""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
import warp as wp

from .params import Domain, Parameters
from .particles import RESERVE, ParticleSet, Snapshot
from .solver import PairwiseForceSolver
from .state import State

__all__ = ["Simulation", "SimulationError", "Diagnostics", "fit_domain"]

log = logging.getLogger("warpsph")

_NO_STEP = 2147483647
_ERROR_NAMES = {1: "a non-finite position or velocity", 2: "a particle left the domain"}


def resolve_device(device=None):
    """``wp.get_device(device)``, with a device that is not there (``"cuda"`` on a machine without a CUDA
    driver, for which Warp raises RuntimeError) as a ValueError that names it."""
    try:
        return wp.get_device(device)
    except RuntimeError as e:
        raise ValueError(f"device {device!r} is not available here: {e} (`warpsph info` lists the devices Warp sees)") from None


class SimulationError(RuntimeError):
    """A run stopped by a blow-up; ``step``, ``time`` and ``particle_id`` say where."""

    def __init__(self, message: str, *, step: int | None = None, time: float | None = None, particle_id: int | None = None):
        super().__init__(message)
        self.step = step
        self.time = time
        self.particle_id = particle_id


@dataclass(frozen=True)
class Diagnostics:
    """Whole-system figures of one time level (fluid particles only).

    Attributes:
        time: Physical time [s].
        step: Time level (steps taken, relaxation included).
        dt: Time step of the next step [s].
        kinetic_energy: sum 1/2 m v^2 [J].
        momentum: sum m v [kg m/s], shape (3,).
        max_speed: max |v| [m/s].
        density_min, density_max: range of rho = m n [kg/m^3].
        fluid_count: number of fluid particles.
    """

    time: float
    step: int
    dt: float
    kinetic_energy: float
    momentum: np.ndarray
    max_speed: float
    density_min: float
    density_max: float
    fluid_count: int


def _parking_positions(domain: Domain, h: float, count: int) -> np.ndarray:
    """Where source reserves wait: beyond the box along a closed axis, 2 h apart (so they never
    meet a neighbour loop and spread over many hash buckets)."""
    closed = [a for a in range(3) if not domain.periodic[a]]
    if not closed:
        raise ValueError("a source needs a domain with at least one closed (non-periodic) axis")
    a = closed[-1]
    b, c = [k for k in range(3) if k != a]
    lo, size = np.asarray(domain.lower), np.asarray(domain.size)
    nb = max(1, int(size[b] // (2 * h)))
    nc = max(1, int(size[c] // (2 * h)))
    k = np.arange(count)
    x = np.empty((count, 3))
    x[:, b] = lo[b] + (k % nb + 0.5) * 2 * h
    x[:, c] = lo[c] + ((k // nb) % nc + 0.5) * 2 * h
    x[:, a] = domain.upper[a] + 10.0 * max(size[a], h) + (k // (nb * nc)) * 2 * h
    return x


def fit_domain(params: Parameters, positions: np.ndarray) -> Domain:
    """A closed box around ``positions``: padded by half the extent plus 4 h on every side."""
    lo = positions.min(axis=0)
    hi = positions.max(axis=0)
    pad = 0.5 * (hi - lo).max() + 4.0 * params.h
    return Domain(tuple(lo - pad), tuple(hi + pad))


class Simulation:
    """A pairwise-force SPH run (model.md sec. 1-7) of ``particles`` under ``params``.

    Args:
        params: Model parameters; ``params.domain = None`` fits a closed box (:func:`fit_domain`).
        particles: Positions, velocities and types of all particles (fluid and solid).
        device: Warp device (``"cpu"``, ``"cuda"``, ``"cuda:1"``); Warp's default if omitted.
        use_graph: Capture the step in a CUDA graph (default: on CUDA devices).
        cell_ratio: Neighbour-grid cell width over h (see :class:`warpsph.solver.PairwiseForceSolver`).

    The step loop stays on the device; ``time``, ``step_count``, ``snapshot()`` and
    ``diagnostics()`` copy to the host, so call them per output frame, not per step.
    """

    def __init__(
        self,
        params: Parameters,
        particles: ParticleSet,
        *,
        device=None,
        use_graph: bool | None = None,
        cell_ratio: float = 1.0,
    ):
        if not isinstance(params, Parameters):
            raise ValueError(f"params must be a warpsph.Parameters, got {type(params).__name__}")
        x = np.asarray(particles.positions, dtype=np.float64).copy()
        types = np.asarray(particles.types).copy()
        sources = list(getattr(particles, "sources", []))
        if len(x) == 0:
            raise ValueError("the particle set is empty")
        reserve = types == RESERVE
        bad = np.flatnonzero(((types < 0) | (types >= params.type_count)) & ~reserve)
        if bad.size:
            raise ValueError(
                f"particle {int(bad[0])} has type {int(types[bad[0]])}; types must be in "
                f"[0, {params.type_count - 1}] ({[t.name for t in params.types]})"
            )
        for src, _ in sources:
            if src.type not in params.fluid_type_ids:
                raise ValueError(f"a source emits type {src.type}, which is not a fluid type {params.fluid_type_ids}")
        if not np.isin(types, params.fluid_type_ids).any() and not sources:
            raise ValueError("the particle set has no fluid particle and no source")
        domain = params.domain or fit_domain(params, x[~reserve])
        self._check_inside(domain, x[~reserve], types[~reserve], params)
        if reserve.any():
            x[reserve] = _parking_positions(domain, params.h, int(reserve.sum()))
            types[reserve] = params.type_count
        self.params = params
        self.domain = domain
        self.device = resolve_device(device)
        self.state = State.from_numpy(
            x, particles.velocities, types, np.arange(len(x), dtype=np.int32), device=self.device
        )
        self._fluid_types = np.asarray(params.fluid_type_ids)
        self.solver = PairwiseForceSolver(params, domain, len(x), self.device, cell_ratio=cell_ratio)
        for src, sl in sources:
            self.solver.add_source(src, first_id=sl.start)
        self.use_graph = self.device.is_cuda if use_graph is None else bool(use_graph and self.device.is_cuda)
        self._graphs: dict[bool, object] = {}
        self._step_count = 0
        self._relax_reported = params.relax_steps == 0
        self.solver.prepare_scratch(self.state)
        self.solver.initialise(self.state)
        self._check_errors()

    @staticmethod
    def _check_inside(domain: Domain, x: np.ndarray, types: np.ndarray, params: Parameters):
        lo = np.asarray(domain.lower)
        hi = np.asarray(domain.upper)
        out = np.flatnonzero(((x < lo) | (x > hi)).any(axis=1))
        if out.size:
            i = int(out[0])
            raise ValueError(
                f"particle {i} ({params.types[types[i]].name}) at {x[i].tolist()} m lies outside the domain "
                f"[{domain.lower}, {domain.upper}] m"
            )

    # -- stepping ----------------------------------------------------------------------------

    @property
    def particle_count(self) -> int:
        return self.state.particle_count

    @property
    def fluid_count(self) -> int:
        return int(np.isin(self.state.types.numpy(), self._fluid_types).sum())

    @property
    def step_count(self) -> int:
        """Steps taken (relaxation included); a host-side counter, no device copy."""
        return self._step_count

    @property
    def time(self) -> float:
        """Physical time t [s] (copies one number from the device)."""
        return float(self.state.time.numpy()[0])

    @property
    def dt(self) -> float:
        """Time step of the next step [s] (copies one number from the device)."""
        return float(self.state.dt.numpy()[0])

    @property
    def relaxing(self) -> bool:
        return self._step_count < self.params.relax_steps

    def _launch_step(self, reorder: bool):
        if not self.use_graph:
            self.solver.step(self.state, reorder=reorder)
            return
        graph = self._graphs.get(reorder)
        if graph is None:
            try:
                with wp.ScopedCapture(device=self.device) as cap:
                    self.solver.step(self.state, reorder=reorder)
            except Exception as e:  # conditional graph nodes need CUDA >= 12.4 drivers
                if not self.solver.conditional_rebuild or self.params.neighbour_skin == 0.0:
                    raise
                log.warning("no conditional graph nodes here (%s); the neighbour list is rebuilt every step", e)
                self.solver.conditional_rebuild = False
                with wp.ScopedCapture(device=self.device) as cap:
                    self.solver.step(self.state, reorder=reorder)
            graph = self._graphs[reorder] = cap.graph
        wp.capture_launch(graph)

    def step(self, count: int = 1):
        """Advance ``count`` steps on the device (no host copy, no error check)."""
        k = self.params.reorder_interval
        for _ in range(int(count)):
            self._step_count += 1
            self._launch_step(k > 0 and self._step_count % k == 0)

    def run(
        self,
        *,
        t_end: float | None = None,
        steps: int | None = None,
        frames: int = 0,
        callback: Callable[["Simulation", int], None] | None = None,
    ):
        """Advance to physical time ``t_end`` [s] or by ``steps`` steps, checking for blow-ups.

        With ``frames`` > 0 the run is cut into that many equal pieces (of time, or of steps) and
        ``callback(sim, k)`` is called at k = 0 (now) and after each piece (k = 1..frames). A frame
        lands on the first step at or after its time, never before it. Relaxation steps (``t``
        stays 0) count towards ``steps`` but not towards ``t_end``.
        """
        if (t_end is None) == (steps is None):
            raise ValueError("give exactly one of t_end (s) or steps")
        if steps is not None and (int(steps) != steps or steps < 0):
            raise ValueError(f"steps = {steps!r}; it must be an integer >= 0")
        if t_end is not None and not (math.isfinite(t_end) and t_end >= 0):
            raise ValueError(f"t_end = {t_end!r} s; it must be a finite time >= 0")
        if int(frames) != frames or frames < 0:
            raise ValueError(f"frames = {frames!r}; it must be an integer >= 0")
        pieces = max(int(frames), 1)
        if callback is not None and frames:
            callback(self, 0)
        start_step = self._step_count
        t0 = self.time
        for k in range(1, pieces + 1):
            # a fresh neighbour list at every frame boundary: a run resumed from a frame's
            # checkpoint then sums its pairs in the same order as the uninterrupted run
            self.solver.rebuild_list.fill_(1)
            if steps is not None:
                target = start_step + (int(steps) * k) // pieces
                self._advance_steps(target - self._step_count)
            else:
                self._advance_time(t0 + (t_end - t0) * k / pieces)
            if callback is not None and frames:
                callback(self, k)

    def _advance_steps(self, count: int, chunk: int = 200):
        while count > 0:
            m = min(count, chunk)
            self.step(m)
            count -= m
            self._check_errors()

    def _advance_time(self, t_target: float, chunk: int = 200):
        # finish the relaxation first: t does not move during it
        self._advance_steps(max(self.params.relax_steps - self._step_count, 0))
        while True:
            t, dt = self.time, self.dt
            if t >= t_target - 1e-12 * max(abs(t_target), 1e-30):
                return
            if not (dt > 0.0 and math.isfinite(dt)):
                raise SimulationError(f"time step dt = {dt!r} s at step {self._step_count}", step=self._step_count, time=t)
            m = max(1, min(chunk, int((t_target - t) / dt)))
            self.step(m)
            self._check_errors()

    def _check_errors(self):
        s = self.solver
        err_step = int(s.error_step.numpy()[0])
        if err_step != _NO_STEP:
            key = int(s.error_key.numpy()[0])
            pid, code = key // 4, key % 4
            t = self.time
            hint = ("; it happened during the s ramp, where a lattice-cut surface particle can be flung: "
                    "Parameters(eos_ramp=True) ramps the EOS with s (model.md sec. 5)"
                    if err_step < self.params.ramp_steps and not self.params.eos_ramp else "")
            raise SimulationError(
                f"blow-up at step {err_step + 1}, t = {t:.6g} s: {_ERROR_NAMES.get(code, 'error')} "
                f"(particle id {pid}); the state after that step is invalid{hint}",
                step=err_step + 1,
                time=t,
                particle_id=pid,
            )
        vstep = int(s.dt_violation_step.numpy()[0])
        if vstep != _NO_STEP:
            raise SimulationError(
                f"fixed dt = {self.params.dt!r} s exceeded the acceleration limit 0.25 sqrt(h_s / max|a|) "
                f"at step {vstep} (model.md sec. 7); use a smaller dt or dt=None (adaptive)",
                step=vstep,
                time=self.time,
            )
        if not self._relax_reported and self._step_count >= self.params.relax_steps:
            self._relax_reported = True
            log.info("relaxation ended after %d steps; physical time starts at t = 0", self.params.relax_steps)

    # -- host views --------------------------------------------------------------------------

    def snapshot(self, *, order: str = "id") -> Snapshot:
        """The current time level on the host.

        ``order="id"``: the particles in input order, without source reserves not yet emitted
        (for output). ``order="device"``: every particle in the solver's order, reserves (type
        ``len(params.types)``) included (for checkpoints and :meth:`restore`).
        """
        st = self.state
        ids = st.ids.numpy()
        types = st.types.numpy()
        n = st.number_density.numpy()
        perm = self._order(order, ids, types)
        mass = np.array([self.params.type_mass(k) for k in range(self.params.type_count)] + [0.0])
        return Snapshot(
            time=self.time,
            step=self._step_count,
            dt=self.dt,
            positions=st.positions.numpy()[perm],
            velocities=st.velocities.numpy()[perm],
            types=types[perm],
            ids=ids[perm],
            density=(mass[types] * n)[perm],
            pressure=st.pressure.numpy()[perm],
            number_density=n[perm],
            relaxing=self.relaxing,
            accelerations=st.accelerations.numpy()[perm],
        )

    def _order(self, order: str, ids: np.ndarray, types: np.ndarray):
        if order == "id":
            perm = np.argsort(ids, kind="stable")
            return perm[types[perm] < self.params.type_count]  # source reserves are not output
        if order == "device":
            return slice(None)
        raise ValueError(f"order = {order!r}; use 'id' or 'device'")

    def pair_virials(self, *, order: str = "id") -> tuple[np.ndarray, np.ndarray]:
        """Per-particle virials [N m] of the pairwise and the pressure-term forces at the current time
        level, sum_j r_ij . F_ij (``kernels.forces.pair_virials``; solids 0), in the order of
        :meth:`snapshot` with the same ``order``. Computed on the device: the probe pressure of
        :func:`warpsph.analysis.probe_pressure` then needs no neighbour search on the host."""
        pair, press = self.solver.pair_virials(self.state)
        perm = self._order(order, self.state.ids.numpy(), self.state.types.numpy())
        return pair.numpy()[perm].astype(np.float64), press.numpy()[perm].astype(np.float64)

    def pair_forces_by_group(self, group, *, order: str = "id") -> np.ndarray:
        """Forces [N] on each particle from its neighbours, split by the neighbours' group and by term,
        at the current time level: ``F[i, g, k] = sum_{j in group g} F_ij^(k)`` with the terms k =
        pressure, viscosity, pairwise, wall repulsion (``kernels.forces.pair_forces_by_group``).

        ``group`` is an int per particle of :meth:`snapshot` (same ``order``), from 0 to G - 1; a
        particle of a negative group neither gets nor exerts a force here. Solids get none. Summed over g
        and k, a fluid particle's row is the force of the last step's pass, m_i (a_i - g_i), when every
        particle is in a group. Sums over a set of particles give what acts on it from outside: its
        own pairs cancel (every term is antisymmetric in i, j), so the forces of a droplet's wall,
        film and body on the droplet can be told apart (e.g. wall friction against film drag).

        Returns an array of shape (N, G, 4, 3), float64, in the order of :meth:`snapshot`.
        """
        types = self.state.types.numpy()
        perm = self._order(order, self.state.ids.numpy(), types)
        rows = np.arange(types.size)[perm]
        g = np.asarray(group)
        if g.shape != rows.shape or not np.issubdtype(g.dtype, np.integer):
            raise ValueError(f"group has shape {g.shape} and dtype {g.dtype}; it must be {rows.shape} integers, one per "
                             f"snapshot particle (order {order!r})")
        groups = int(g.max()) + 1 if g.size else 0
        if groups < 1:
            raise ValueError("group puts no particle in a group (every value < 0)")
        dev_group = np.full(types.size, -1, dtype=np.int32)
        dev_group[rows] = g
        out = self.solver.pair_forces_by_group(self.state, wp.array(dev_group, dtype=wp.int32, device=self.device), groups)
        return out.numpy()[perm].astype(np.float64)

    def diagnostics(self) -> Diagnostics:
        """Kinetic energy, momentum, max speed, density range and dt of the fluid (host copy)."""
        types = self.state.types.numpy()
        fluid = np.isin(types, self._fluid_types)
        v = self.state.velocities.numpy()[fluid].astype(np.float64)
        mass = np.array([self.params.type_mass(k) for k in self._fluid_types])[
            np.searchsorted(self._fluid_types, types[fluid])
        ]
        rho = mass * self.state.number_density.numpy()[fluid]
        speed2 = (v * v).sum(axis=1)
        return Diagnostics(
            time=self.time,
            step=self._step_count,
            dt=self.dt,
            kinetic_energy=float(0.5 * (mass * speed2).sum()),
            momentum=(mass[:, None] * v).sum(axis=0),
            max_speed=float(np.sqrt(speed2.max())) if speed2.size else 0.0,
            density_min=float(rho.min()) if rho.size else 0.0,
            density_max=float(rho.max()) if rho.size else 0.0,
            fluid_count=int(fluid.sum()),
        )

    def restore(self, snap) -> None:
        """Continue from a saved time level (a Snapshot or checkpoint data in device order).

        ``snap`` needs positions, velocities, types, ids, time, step and dt. The neighbour grid,
        n and P are rebuilt from the positions; a is taken from ``snap.accelerations`` (or
        ``snap.extra["accelerations"]``) when present, else recomputed, which differs in the
        viscous part (the half-step velocities are gone). With saved accelerations and ``snap``
        in device order, 2N steps equal N steps, a restore, and N more steps, bit for bit.
        """
        x = np.asarray(snap.positions)
        if x.shape != (self.particle_count, 3):
            raise ValueError(
                f"restore: {x.shape[0]} particles in the saved state, this simulation has {self.particle_count}"
            )
        types = np.asarray(snap.types)
        if not np.all(np.isfinite(x)) or not np.all(np.isfinite(snap.velocities)):
            raise ValueError("restore: the saved positions or velocities are not finite")
        bad = np.flatnonzero((types < 0) | (types > self.params.type_count))
        if bad.size:
            raise ValueError(f"restore: particle {int(bad[0])} has unknown type {int(types[bad[0]])}")
        st = self.state
        st.positions.assign(np.asarray(x, dtype=np.float32))
        st.velocities.assign(np.asarray(snap.velocities, dtype=np.float32))
        st.types.assign(types.astype(np.int32))
        st.ids.assign(np.asarray(snap.ids, dtype=np.int32))
        st.time.assign(np.array([snap.time], dtype=np.float64))
        st.step.assign(np.array([snap.step], dtype=np.int32))
        st.dt.assign(np.array([snap.dt], dtype=np.float32))
        self._step_count = int(snap.step)
        self._relax_reported = self._step_count >= self.params.relax_steps
        for a in (self.solver.error_step, self.solver.error_key, self.solver.dt_violation_step):
            a.fill_(_NO_STEP)
        saved_dt = np.float32(snap.dt)
        self._graphs.clear()  # recapture after this eager pass, in case buffers moved
        self.solver.rebuild_list.fill_(1)
        self.solver.compute_forces(st)
        acc = getattr(snap, "accelerations", None)
        if acc is None:
            acc = (getattr(snap, "extra", None) or {}).get("accelerations")
        if acc is not None:
            acc = np.asarray(acc, dtype=np.float32)
            if acc.shape != x.shape:
                raise ValueError(f"restore: saved accelerations have shape {acc.shape}, positions {x.shape}")
            st.accelerations.assign(acc)
        if self.solver.adaptive:
            # the saved dt was chosen from these accelerations; keep it exactly
            st.dt.assign(np.array([saved_dt], dtype=np.float32))
