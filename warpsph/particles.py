"""Host-side particle sets: what scene builders produce and :class:`warpsph.Simulation` consumes."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["ParticleSet", "Snapshot"]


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

    def extend(self, other: "ParticleSet") -> slice:
        """Append all particles of another set; returns the slice they occupy."""
        start = self._count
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
