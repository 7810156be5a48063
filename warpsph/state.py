"""Device-resident state: the time-varying arrays of a run, nothing else."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import warp as wp

__all__ = ["State"]


@dataclass
class State:
    """Time-varying particle data on one Warp device, in the solver's (cell-sorted) order.

    Attributes:
        positions: Positions [m], vec3, shape [particle_count].
        velocities: Velocities [m/s], vec3, shape [particle_count].
        accelerations: Accelerations at the current time level [m/s^2], vec3, shape [particle_count].
        number_density: Summation number density n [m^-3], shape [particle_count].
        pressure: EOS pressure P [Pa], shape [particle_count].
        types: Type index into ``Parameters.types``, int32, shape [particle_count].
        ids: Persistent particle id (index in the input ParticleSet), int32, shape [particle_count].
        time: Physical time t [s], float64, shape [1].
        step: Time level (steps taken, relaxation included), int32, shape [1].
        dt: Time step of the next step [s], shape [1].
    """

    positions: wp.array
    velocities: wp.array
    accelerations: wp.array
    number_density: wp.array
    pressure: wp.array
    types: wp.array
    ids: wp.array
    time: wp.array
    step: wp.array
    dt: wp.array

    @property
    def particle_count(self) -> int:
        return self.positions.shape[0]

    @classmethod
    def from_numpy(cls, positions, velocities, types, ids, *, time=0.0, step=0, dt=0.0, device=None) -> "State":
        n = len(positions)
        return cls(
            positions=wp.array(np.asarray(positions, dtype=np.float32), dtype=wp.vec3, device=device),
            velocities=wp.array(np.asarray(velocities, dtype=np.float32), dtype=wp.vec3, device=device),
            accelerations=wp.zeros(n, dtype=wp.vec3, device=device),
            number_density=wp.zeros(n, dtype=float, device=device),
            pressure=wp.zeros(n, dtype=float, device=device),
            types=wp.array(np.asarray(types, dtype=np.int32), dtype=wp.int32, device=device),
            ids=wp.array(np.asarray(ids, dtype=np.int32), dtype=wp.int32, device=device),
            time=wp.array([time], dtype=wp.float64, device=device),
            step=wp.array([step], dtype=wp.int32, device=device),
            dt=wp.array([dt], dtype=float, device=device),
        )

    def particle_arrays(self) -> tuple[wp.array, ...]:
        """The per-particle arrays, which a reorder must permute together."""
        return (
            self.positions,
            self.velocities,
            self.accelerations,
            self.number_density,
            self.pressure,
            self.types,
            self.ids,
        )
