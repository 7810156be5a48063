"""Host-side particle sets: what scene builders produce and :class:`warpsph.Simulation` consumes."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["ParticleSet", "Snapshot", "Source", "RESERVE"]

RESERVE = -1
"""Type of a not-yet-emitted source particle in a :class:`ParticleSet` (the engine maps it to
its internal reserve type, index ``len(Parameters.types)``)."""


@dataclass(frozen=True)
class Source:
    """An inflow: layers of fluid particles emitted from fixed sites at a constant rate.

    Every ``period`` = dx / |velocity| seconds from ``start_time``, one particle leaves each
    site with ``velocity``, so the volumetric rate is Q = site_count dx^3 / period
    = site_count dx^2 |velocity|. The particles come from a reserve of ``capacity`` set aside
    in advance (the step never allocates); once it is used up, the source stops.

    Attributes:
        sites: [k, 3] emission positions [m] (on the fluid lattice, one layer).
        velocity: Emission velocity [m/s], shape (3,).
        type: Fluid type index of the emitted particles.
        capacity: Number of particles the source can emit.
        period: Time between layers [s].
        start_time: Physical time of the first layer [s].
    """

    sites: np.ndarray
    velocity: tuple[float, float, float]
    type: int
    capacity: int
    period: float
    start_time: float = 0.0

    def __post_init__(self):
        sites = np.asarray(self.sites, dtype=np.float64)
        if sites.ndim != 2 or sites.shape[1] != 3 or len(sites) == 0:
            raise ValueError(f"Source.sites has shape {sites.shape}; it must be [count >= 1, 3]")
        if not np.all(np.isfinite(sites)):
            raise ValueError("Source.sites contains non-finite positions")
        object.__setattr__(self, "sites", sites)
        v = tuple(float(c) for c in self.velocity)
        if len(v) != 3 or not all(np.isfinite(v)) or not any(v):
            raise ValueError(f"Source.velocity = {self.velocity!r}; give three finite numbers, not all zero [m/s]")
        object.__setattr__(self, "velocity", v)
        if int(self.capacity) != self.capacity or self.capacity < 1:
            raise ValueError(f"Source.capacity = {self.capacity!r}; it must be an integer >= 1")
        if not (np.isfinite(self.period) and self.period > 0):
            raise ValueError(f"Source.period = {self.period!r} s; it must be > 0")
        if not (np.isfinite(self.start_time) and self.start_time >= 0):
            raise ValueError(f"Source.start_time = {self.start_time!r} s; it must be >= 0")

    def volume_rate(self, dx: float) -> float:
        """Q = site_count dx^3 / period [m^3/s]."""
        return len(self.sites) * dx**3 / self.period


class ParticleSet:
    """A growing collection of particles on the host (numpy), the input of a simulation.

    Positions [m] and velocities [m/s] have shape [particle_count, 3]; types are indices into
    :attr:`warpsph.Parameters.types`. Groups added with :meth:`add` keep their order, so a scene
    can find its particles again by the slice :meth:`add` returns.
    """

    def __init__(self):
        self._x: list[np.ndarray] = []
        self._v: list[np.ndarray] = []
        self._t: list[np.ndarray] = []
        self._count = 0
        self.sources: list[tuple[Source, slice]] = []

    def add(self, positions, *, type: int, velocities=None) -> slice:
        """Append particles of one type; returns the slice they occupy.

        Args:
            positions: [k, 3] positions [m].
            type: Type index into ``Parameters.types``.
            velocities: [k, 3] velocities [m/s] or one velocity for all; zero if omitted.
        """
        x = np.asarray(positions, dtype=np.float64)
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"positions has shape {x.shape}; it must be [count, 3]")
        if not np.all(np.isfinite(x)):
            bad = int(np.argwhere(~np.isfinite(x))[0, 0])
            raise ValueError(f"positions[{bad}] = {x[bad].tolist()} is not finite")
        if velocities is None:
            v = np.zeros_like(x)
        else:
            v = np.broadcast_to(np.asarray(velocities, dtype=np.float64), x.shape).copy()
            if not np.all(np.isfinite(v)):
                bad = int(np.argwhere(~np.isfinite(v))[0, 0])
                raise ValueError(f"velocities[{bad}] = {v[bad].tolist()} is not finite")
        if int(type) != type or type < 0:
            raise ValueError(f"type = {type!r}; it must be a type index >= 0")
        self._x.append(x)
        self._v.append(v)
        self._t.append(np.full(len(x), int(type), dtype=np.int32))
        start = self._count
        self._count += len(x)
        return slice(start, self._count)

    def add_source(self, source: Source) -> slice:
        """Set aside ``source.capacity`` reserve particles for ``source``; returns their slice.

        Reserve particles carry type :data:`RESERVE` until emitted; their ids are their indices.
        """
        if not isinstance(source, Source):
            raise ValueError(f"add_source takes a warpsph.Source, got {type(source).__name__}")
        x = np.repeat(source.sites[:1], source.capacity, axis=0)
        self._x.append(x)
        self._v.append(np.zeros_like(x))
        self._t.append(np.full(source.capacity, RESERVE, dtype=np.int32))
        sl = slice(self._count, self._count + source.capacity)
        self._count += source.capacity
        self.sources.append((source, sl))
        return sl

    def extend(self, other: "ParticleSet") -> slice:
        """Append all particles of another set; returns the slice they occupy."""
        start = self._count
        for src, sl in other.sources:
            self.sources.append((src, slice(sl.start + start, sl.stop + start)))
        for x, v, t in zip(other._x, other._v, other._t):
            self._x.append(x)
            self._v.append(v)
            self._t.append(t)
            self._count += len(x)
        return slice(start, self._count)

    def __len__(self) -> int:
        return self._count

    @property
    def positions(self) -> np.ndarray:
        """[particle_count, 3] positions [m]."""
        return np.concatenate(self._x) if self._x else np.zeros((0, 3))

    @property
    def velocities(self) -> np.ndarray:
        """[particle_count, 3] velocities [m/s]."""
        return np.concatenate(self._v) if self._v else np.zeros((0, 3))

    @property
    def types(self) -> np.ndarray:
        """[particle_count] type indices."""
        return np.concatenate(self._t) if self._t else np.zeros(0, dtype=np.int32)


@dataclass
class Snapshot:
    """One frame of a run copied to the host, in the original particle order (by ``ids``).

    Attributes:
        time: Physical time t [s] (0 during relaxation).
        step: Steps taken since the start (relaxation included).
        dt: Last time step [s].
        positions: [N, 3] positions [m].
        velocities: [N, 3] velocities [m/s].
        types: [N] type indices.
        ids: [N] persistent particle ids (the index in the original ParticleSet).
        density: [N] mass density rho = m n [kg/m^3] (solids: their own summation, or 0 when mirrored).
        pressure: [N] EOS pressure [Pa].
        number_density: [N] n [m^-3].
        relaxing: True while the relaxation phase runs.
        accelerations: [N, 3] accelerations a(t) [m/s^2] (their viscous part used the half-step
            velocities of the step that produced them, so a bit-exact restart needs them).
    """

    time: float
    step: int
    dt: float
    positions: np.ndarray
    velocities: np.ndarray
    types: np.ndarray
    ids: np.ndarray
    density: np.ndarray
    pressure: np.ndarray
    number_density: np.ndarray
    relaxing: bool = False
    accelerations: np.ndarray | None = None
    extra: dict = field(default_factory=dict)
