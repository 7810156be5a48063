"""Model parameters: frozen, validated dataclasses in SI units.

Everything the solver needs to know that does not change during a run lives here. Each
``[choice]`` of ``shared/model.md`` is an enum field, so a calibration table can record the
exact options it was measured with (:meth:`Parameters.options`).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

__all__ = [
    "KernelNormalisation",
    "EquationOfState",
    "WallPressure",
    "InteractionProfile",
    "FluidType",
    "SolidType",
    "Domain",
    "Parameters",
    "kernel_constant",
    "lattice_number_density",
]


def _check_positive(name: str, value: float, unit: str):
    try:
        ok = math.isfinite(value) and value > 0.0
    except TypeError:
        ok = False
    if not ok:
        raise ValueError(f"{name} = {value!r}{' ' + unit if unit else ''}; it must be a finite number > 0")


def _vec3(name: str, v: Sequence[float]) -> tuple[float, float, float]:
    try:
        t = tuple(float(x) for x in v)
    except TypeError:
        raise ValueError(f"{name} = {v!r}; give three numbers (x, y, z)") from None
    if len(t) != 3 or not all(math.isfinite(x) for x in t):
        raise ValueError(f"{name} = {v!r}; give three finite numbers (x, y, z)")
    return t


class KernelNormalisation(enum.Enum):
    """Normalisation constant ``a`` of the quintic kernel (model.md sec. 1)."""

    EXACT = "exact"  # a = 9 / (40 pi h^3): sum of W dx^3 over a lattice is 1
    PAPER = "paper"  # a = 81 / (359 pi h^3): Morris (1997), 0.28 % too large


class EquationOfState(enum.Enum):
    """Equation of state P(rho) (model.md sec. 3)."""

    LINEAR = "linear"  # P = c^2 (rho - rho0)
    TAIT = "tait"  # P = c^2 rho0 / 7 [(rho / rho0)^7 - 1]


class WallPressure(enum.Enum):
    """Pressure a solid neighbour contributes to the pressure term (model.md sec. 4).

    MIRRORED is the model's default, but it is not energy-consistent: the wall pushes with each
    fluid particle's own pressure and feels no reaction. Measured here (CPU, h = 3 dx), a
    wetting 6-layer film at rest on a flat wall relaxed for 2000 damped steps then grew from
    0.06 m/s to 5.8 m/s within 1000 steps and sank into the wall; under SUMMATION, where each
    wall particle's n and P come from its own neighbours and the fluid-solid pressure term has
    the symmetric fluid-fluid form, it stayed below 0.08 m/s. The scene builders
    (:func:`warpsph.scene.water_parameters`) therefore choose SUMMATION.
    """

    MIRRORED = "mirrored"  # n_j = n_i, P_j = P_i: solids need no density pass
    SUMMATION = "summation"  # solids sum their own n over fluid and solid neighbours


class InteractionProfile(enum.Enum):
    """Shape phi(r) of the pairwise force F_ij = s_ab phi(r) e_ij (model.md sec. 5)."""

    COSINE = "cosine"  # phi = cos(3 pi r / (2 h))
    KERNEL_DIFFERENCE = "kernel_difference"  # phi = h^3 [A W(r, h0) - B W(r, h)]


@dataclass(frozen=True)
class FluidType:
    """A liquid phase.

    Attributes:
        name: Label used in output and calibration tables.
        density: Reference density rho0 [kg/m^3].
        viscosity: Dynamic viscosity mu [Pa s].
        gravity: Body acceleration of this liquid [m/s^2] in place of :attr:`Parameters.gravity`
            (``None``: the global one). For ensembles: independent droplets of one run (separate
            fluid types that do not interact, more than h apart) under different inclinations.
    """

    name: str = "water"
    density: float = 1000.0
    viscosity: float = 1.0e-3
    gravity: tuple[float, float, float] | None = None

    is_fluid = True

    def __post_init__(self):
        _check_positive(f"FluidType {self.name!r}: density", self.density, "kg/m^3")
        if self.gravity is not None:
            object.__setattr__(self, "gravity", _vec3(f"FluidType {self.name!r}: gravity", self.gravity))
        if not (math.isfinite(self.viscosity) and self.viscosity >= 0.0):
            raise ValueError(
                f"FluidType {self.name!r}: viscosity = {self.viscosity!r} Pa s; it must be finite and >= 0"
            )


@dataclass(frozen=True)
class SolidType:
    """A wall material. Solid particles are fixed; only s_fs tells materials apart.

    Attributes:
        name: Label used in output and calibration tables.
    """

    name: str = "wall"

    is_fluid = False


@dataclass(frozen=True)
class Domain:
    """Axis-aligned simulation box [m].

    A particle that leaves the box along a non-periodic axis stops the run (a blow-up); along a
    periodic axis it re-enters on the other side and every pair term uses the minimum image.

    Attributes:
        lower: Lower corner (x, y, z) [m].
        upper: Upper corner (x, y, z) [m].
        periodic: Per axis, whether the box wraps around.
    """

    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    periodic: tuple[bool, bool, bool] = (False, False, False)

    def __post_init__(self):
        lo = _vec3("Domain.lower", self.lower)
        hi = _vec3("Domain.upper", self.upper)
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)
        per = tuple(bool(p) for p in self.periodic)
        if len(per) != 3:
            raise ValueError(f"Domain.periodic = {self.periodic!r}; give one flag per axis (x, y, z)")
        object.__setattr__(self, "periodic", per)
        for a in range(3):
            if not hi[a] > lo[a]:
                raise ValueError(
                    f"Domain axis {'xyz'[a]}: upper = {hi[a]!r} m must be greater than lower = {lo[a]!r} m"
                )

    @property
    def size(self) -> tuple[float, float, float]:
        """Edge lengths (Lx, Ly, Lz) [m]."""
        return tuple(u - l for u, l in zip(self.upper, self.lower))


def check_lattice(dx: float, h: float) -> None:
    """ValueError unless the lattice spacing dx [m] and kernel support h [m] are finite and > 0 with h / dx in
    [2, 6] (to round-off; the kernels' range: below 2 a particle sees too few neighbours, above 6 the neighbour
    lists grow past what was tested). Everything that sets up a lattice from dx and h checks this first
    (``Parameters``, ``water_parameters``, ``lattice_number_density`` and the first guesses built on it)."""
    _check_positive("dx (lattice spacing)", dx, "m")
    _check_positive("h (kernel support radius)", h, "m")
    ratio = h / dx
    if not 2.0 * (1.0 - 1e-12) <= ratio <= 6.0 * (1.0 + 1e-12):  # h = 6 dx computed as h_over_dx * dx may round up
        raise ValueError(f"h = {h!r} m with dx = {dx!r} m gives h/dx = {ratio:.3g}; h/dx must be in [2, 6]")


def kernel_constant(h: float, normalisation: KernelNormalisation = KernelNormalisation.EXACT) -> float:
    """Normalisation ``a`` of the quintic kernel of support ``h`` [m^-3] (model.md eq. 5)."""
    _check_positive("h (kernel support radius)", h, "m")
    if normalisation is KernelNormalisation.EXACT:
        return 9.0 / (40.0 * math.pi * h**3)
    return 81.0 / (359.0 * math.pi * h**3)


def _quintic_w_numpy(r: np.ndarray, h: float, a: float) -> np.ndarray:
    q = np.asarray(r, dtype=np.float64) / h
    w = np.maximum(3.0 - 3.0 * q, 0.0) ** 5
    w -= 6.0 * np.maximum(2.0 - 3.0 * q, 0.0) ** 5
    w += 15.0 * np.maximum(1.0 - 3.0 * q, 0.0) ** 5
    return a * w


def lattice_number_density(
    dx: float, h: float, normalisation: KernelNormalisation = KernelNormalisation.EXACT
) -> float:
    """Number density n0 = sum_j W(r_ij, h) of a particle inside an infinite cubic lattice [m^-3].

    This is the reference the mass m = rho0 / n0 is set from, so a fresh lattice sits exactly at
    rho0 whichever kernel constant is chosen.
    """
    check_lattice(dx, h)
    k = int(math.ceil(h / dx))
    ax = np.arange(-k, k + 1, dtype=np.float64) * dx
    X, Y, Z = np.meshgrid(ax, ax, ax, indexing="ij")
    r = np.sqrt(X * X + Y * Y + Z * Z)
    return float(_quintic_w_numpy(r, h, kernel_constant(h, normalisation)).sum())


@dataclass(frozen=True)
class Parameters:
    """Everything static about a pairwise-force SPH run (model.md sec. 1-7), in SI units.

    Attributes:
        dx: Initial lattice spacing [m].
        h: Kernel support radius [m] (W = 0 for r >= h); h/dx must be in [2, 6].
        sound_speed: Artificial sound speed c [m/s] of the EOS.
        types: Particle types; a particle's type is its index in this tuple.
        interaction: Interaction strengths s_ab [N], a symmetric len(types) x len(types) matrix.
            Solid-solid entries are ignored (those pairs are never computed).
        gravity: Body acceleration g [m/s^2]; incline a wall by rotating it.
        domain: Simulation box; ``None`` lets :class:`warpsph.Simulation` fit one around the particles.
        dt: Fixed time step [s], checked against the limits of sec. 7; ``None`` for adaptive.
        dt_safety: Multiplier (0, 1] on the adaptive time step.
        kernel_normalisation, eos, wall_pressure, profile: the model's switches ([choice]s).
        clamp_negative_pressure: P = max(P, 0) (model.md sec. 3); off by default.
        wall_repulsion: Strength k of a short-range fluid-solid repulsion that keeps fluid out of
            the gaps of the wall lattice (Monaghan 1994 form, per unit mass of the fluid particle):
            a = k c^2 / r [(dx / r)^12 - (dx / r)^4] e_ij for r < dx, zero beyond (a fluid
            particle >= dx from every wall particle feels none). 0 (default) is the model as
            written, under which wetting liquid at h >= 4 dx seeps into the wall (validation/REPORT.md).
        ramp_steps: Steps over which s is ramped from 0 as 0.5 (1 - cos(pi k / ramp_steps)).
        eos_ramp: Ramp the pressure force with s over ``ramp_steps`` (model.md sec. 5: "the EOS ramped
            with s"): the force pass uses r_k P, r_k the s ramp, while the reported P stays the EOS value.
            Off by default (every run in validation/ was made without it). A particle cut from the
            lattice at a free surface starts with a density deficit, so at full strength the EOS pulls
            it inward at once while s, ramped, does not hold it: at h = 5 dx a rim particle of a
            wetting droplet (n / n0 = 0.46) reached 0.8 c in 5 steps, was thrown about by the wall
            repulsion at up to 3 c and left the box (validation/REPORT.md, sessile findings).
        relax_steps: Steps of relaxation before physical time starts (t stays 0, gravity off,
            velocities damped by ``relax_damping`` per step); the s ramp (and with ``eos_ramp`` the
            EOS's) runs over their first ``ramp_steps``.
        relax_damping: Fraction of the velocity removed per relaxation step, in [0, 1).
        anneal_steps: Relaxation steps k = relax_steps - anneal_steps ... relax_steps - 1 anneal
            instead of damping (0: none): a
            Langevin (Ornstein-Uhlenbeck) kick per fluid particle and step,
            v <- (1 - a) v + sqrt(a (2 - a)) u_k xi, a = ``relax_damping``, xi standard normal per
            component, with u_k = ``anneal_speed`` sqrt((relax_steps - k) / anneal_steps) falling to 0
            (the kinetic temperature falls linearly), and v = 0 when the relaxation ends. Without
            thermal motion a relaxed droplet holds its particle arrangement like a solid (its
            contact angle depends on its start, validation/REPORT.md); the noise shakes it into a
            lower-energy state, as vibration does to a real droplet. A preparation protocol, not part
            of the model: physical time starts after it (or after the quench).
        anneal_cool_steps: The anneal's last this many steps cool (u_k as above with
            anneal_cool_steps in place of anneal_steps); before them the noise holds u_0, a constant
            temperature (:func:`warpsph.calibration.measure_laplace_thermal` samples there).
            0 (default): the whole anneal cools.
        quench_steps: Damped relaxation steps after the anneal (0: none, the anneal ends the
            relaxation): the anneal then runs on the steps k = relax_steps - quench_steps -
            anneal_steps ... relax_steps - quench_steps - 1 (u_k as above with relax_steps -
            quench_steps in place of relax_steps). Zeroing v at the anneal's end removes its kinetic
            energy but not the potential energy of the density fluctuations it left; these ring on as
            sound (undamped at water's viscosity) and scatter the probe pressure of a Laplace droplet
            (validation/REPORT.md). Under the damping an underdamped mode's amplitude falls by about (1 - a)^(n/2)
            over n steps.
        anneal_speed: u_0, the RMS velocity per component the noise drives at the anneal's start [m/s].
        anneal_seed: Seed of the noise (the same seed gives the same noise on one device; CPU and CUDA
            draw statistically equivalent noise, not bitwise the same).
        kd_h0_ratio, kd_a, kd_b: Kernel-difference profile phi = h^3 [A W(r, h0) - B W(r, h)] with
            h0 = kd_h0_ratio h; ``kd_a = None`` picks A so that phi(h/3) = 0 as for the cosine.
        viscosity_eps: Guard eps of the Morris term, as a fraction of h/3 inside (r + eps).
        reorder_interval: Steps between sorts of the particle data by grid cell (0: never).
        max_speed_hint: Expected largest flow speed U_max [m/s]; when given, c >= 10 U_max is enforced.
        neighbour_capacity: Neighbour-list slots per particle (``None``: 25 % above the lattice count;
            0: no list, the force pass scans the grid too); particles with more neighbours than
            slots fall back to a grid scan (slower, still exact).
        neighbour_skin: Verlet skin as a fraction of h: the list holds neighbours within
            h (1 + skin) and is rebuilt only when a particle has moved skin h / 2 since the last
            build (0: rebuilt every step). :meth:`Simulation.run` rebuilds it at every frame
            boundary, so a run resumed from a frame continues bit for bit. 0.1 cut the CPU step
            time by a quarter at h = 4 dx (benchmarks/throughput.py).
    """

    dx: float
    h: float
    sound_speed: float
    types: tuple[Any, ...] = (FluidType(), SolidType())
    interaction: tuple[tuple[float, ...], ...] = ((0.0, 0.0), (0.0, 0.0))
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    domain: Domain | None = None
    dt: float | None = None
    dt_safety: float = 1.0
    kernel_normalisation: KernelNormalisation = KernelNormalisation.EXACT
    eos: EquationOfState = EquationOfState.LINEAR
    wall_pressure: WallPressure = WallPressure.MIRRORED
    profile: InteractionProfile = InteractionProfile.COSINE
    clamp_negative_pressure: bool = False
    wall_repulsion: float = 0.0
    ramp_steps: int = 200
    eos_ramp: bool = False
    relax_steps: int = 0
    relax_damping: float = 0.05
    anneal_steps: int = 0
    anneal_speed: float = 0.0
    anneal_seed: int = 0
    anneal_cool_steps: int = 0
    quench_steps: int = 0
    kd_h0_ratio: float = 0.5
    kd_a: float | None = None
    kd_b: float = 1.0
    viscosity_eps: float = 0.01
    reorder_interval: int = 25
    max_speed_hint: float | None = None
    neighbour_capacity: int | None = None
    neighbour_skin: float = 0.1

    def __post_init__(self):
        check_lattice(self.dx, self.h)
        _check_positive("sound_speed c", self.sound_speed, "m/s")
        types = tuple(self.types)
        object.__setattr__(self, "types", types)
        if not types:
            raise ValueError("types is empty; give at least one FluidType")
        for k, t in enumerate(types):
            if not isinstance(t, (FluidType, SolidType)):
                raise ValueError(f"types[{k}] = {t!r} is not a FluidType or SolidType")
        if not any(t.is_fluid for t in types):
            raise ValueError("types has no FluidType; at least one particle type must be a fluid")
        names = [t.name for t in types]
        if len(set(names)) != len(names):
            raise ValueError(f"type names must be unique, got {names}")
        s = np.asarray(self.interaction, dtype=np.float64)
        nt = len(types)
        if s.shape != (nt, nt):
            raise ValueError(f"interaction has shape {s.shape}; it must be {nt} x {nt} (one row per type)")
        if not np.all(np.isfinite(s)):
            raise ValueError(f"interaction contains non-finite values: {s.tolist()}")
        if not np.allclose(s, s.T, rtol=0, atol=0):
            raise ValueError(f"interaction must be symmetric (s_ab = s_ba), got {s.tolist()}")
        object.__setattr__(self, "interaction", tuple(tuple(float(v) for v in row) for row in s))
        object.__setattr__(self, "gravity", _vec3("gravity", self.gravity))
        if self.dt is not None:
            _check_positive("dt", self.dt, "s")
        if not 0.0 < self.dt_safety <= 1.0:
            raise ValueError(f"dt_safety = {self.dt_safety!r}; it must be in (0, 1]")
        object.__setattr__(self, "kernel_normalisation", KernelNormalisation(self.kernel_normalisation))
        object.__setattr__(self, "eos", EquationOfState(self.eos))
        object.__setattr__(self, "wall_pressure", WallPressure(self.wall_pressure))
        object.__setattr__(self, "profile", InteractionProfile(self.profile))
        for name in ("ramp_steps", "relax_steps", "reorder_interval", "anneal_steps", "quench_steps",
                     "anneal_cool_steps"):
            v = getattr(self, name)
            if int(v) != v or v < 0:
                raise ValueError(f"{name} = {v!r}; it must be an integer >= 0")
        if not 0.0 <= self.relax_damping < 1.0:
            raise ValueError(f"relax_damping = {self.relax_damping!r}; it must be in [0, 1)")
        if self.anneal_steps + self.quench_steps > self.relax_steps:
            raise ValueError(
                f"anneal_steps + quench_steps = {self.anneal_steps!r} + {self.quench_steps!r} > relax_steps = "
                f"{self.relax_steps!r}; the anneal and its quench are the last part of the relaxation"
            )
        if self.anneal_cool_steps > self.anneal_steps:
            raise ValueError(f"anneal_cool_steps = {self.anneal_cool_steps!r} > anneal_steps = {self.anneal_steps!r}; the "
                             "cooling is the last part of the anneal")
        if self.quench_steps > 0 and self.anneal_steps == 0:
            raise ValueError(f"quench_steps = {self.quench_steps!r} without an anneal (anneal_steps = 0): the quench "
                             "is the damping after an anneal; lengthen relax_steps instead")
        if not (math.isfinite(self.anneal_speed) and self.anneal_speed >= 0.0):
            raise ValueError(f"anneal_speed = {self.anneal_speed!r}; the noise's RMS speed must be a finite number >= 0 m/s")
        if self.anneal_steps > 0 and (self.anneal_speed == 0.0 or self.relax_damping == 0.0):
            raise ValueError(
                f"anneal_steps = {self.anneal_steps!r} with anneal_speed = {self.anneal_speed!r} m/s and relax_damping = "
                f"{self.relax_damping!r}; an anneal needs both > 0 (noise speed and friction)"
            )
        if int(self.anneal_seed) != self.anneal_seed or not 0 <= self.anneal_seed < 2**31:
            raise ValueError(f"anneal_seed = {self.anneal_seed!r}; it must be an integer in [0, 2^31)")
        if not 0.0 < self.kd_h0_ratio < 1.0:
            raise ValueError(f"kd_h0_ratio = {self.kd_h0_ratio!r}; h0/h must be in (0, 1)")
        if self.neighbour_capacity is not None and (
            int(self.neighbour_capacity) != self.neighbour_capacity or self.neighbour_capacity < 0
        ):
            raise ValueError(f"neighbour_capacity = {self.neighbour_capacity!r}; it must be an integer >= 0")
        if not (math.isfinite(self.neighbour_skin) and 0.0 <= self.neighbour_skin <= 0.5):
            raise ValueError(f"neighbour_skin = {self.neighbour_skin!r}; the Verlet skin must be in [0, 0.5] (fraction of h)")
        if not (math.isfinite(self.wall_repulsion) and self.wall_repulsion >= 0.0):
            raise ValueError(f"wall_repulsion = {self.wall_repulsion!r}; the strength k must be a finite number >= 0")
        if not 0.0 < self.viscosity_eps <= 1.0:
            raise ValueError(f"viscosity_eps = {self.viscosity_eps!r}; it must be in (0, 1]")
        if self.domain is not None and not isinstance(self.domain, Domain):
            raise ValueError(f"domain = {self.domain!r} is not a Domain")
        if self.domain is not None:
            for a in range(3):
                if self.domain.periodic[a] and self.domain.size[a] < 3.0 * self.h:
                    raise ValueError(
                        f"periodic axis {'xyz'[a]} has length {self.domain.size[a]!r} m; a periodic "
                        f"length must be at least 3 h = {3 * self.h!r} m"
                    )
        self._check_sound_speed()
        if self.dt is not None:
            limit = min(self.dt_limit_sound(), self.dt_limit_viscous())
            if self.dt > limit:
                raise ValueError(
                    f"dt = {self.dt!r} s exceeds the time-step limit {limit:.4g} s "
                    f"(0.25 h_s / c = {self.dt_limit_sound():.4g} s, "
                    f"0.125 h_s^2 rho / mu = {self.dt_limit_viscous():.4g} s; model.md sec. 7)"
                )

    # -- derived quantities -------------------------------------------------------------------

    @property
    def type_count(self) -> int:
        return len(self.types)

    def type_gravity(self, k: int) -> tuple[float, float, float]:
        """Body acceleration [m/s^2] of type ``k``: its own (fluids) or :attr:`gravity`."""
        t = self.types[k]
        own = getattr(t, "gravity", None)
        return self.gravity if own is None else own

    @property
    def fluid_type_ids(self) -> tuple[int, ...]:
        return tuple(k for k, t in enumerate(self.types) if t.is_fluid)

    @property
    def solid_type_ids(self) -> tuple[int, ...]:
        return tuple(k for k, t in enumerate(self.types) if not t.is_fluid)

    @property
    def h_s(self) -> float:
        """The kernel's smoothing length h/3 [m], the length the time-step rules use."""
        return self.h / 3.0

    @property
    def number_density0(self) -> float:
        """Lattice number density n0 [m^-3] (see :func:`lattice_number_density`)."""
        return lattice_number_density(self.dx, self.h, self.kernel_normalisation)

    def type_mass(self, k: int) -> float:
        """Particle mass of type k, m = rho0 / n0 [kg] (solids: the mass of the fluid type 0)."""
        t = self.types[k]
        rho0 = t.density if t.is_fluid else self.types[self.fluid_type_ids[0]].density
        return rho0 / self.number_density0

    def type_index(self, name: str) -> int:
        """Index of the type called ``name``."""
        for k, t in enumerate(self.types):
            if t.name == name:
                return k
        raise ValueError(f"unknown particle type {name!r}; known: {[t.name for t in self.types]}")

    @property
    def max_fluid_interaction(self) -> float:
        ids = self.fluid_type_ids
        return max(abs(self.interaction[a][b]) for a in ids for b in ids)

    def min_sound_speed(self) -> float:
        """c_min from model.md sec. 3: c^2 >= 100 * 0.3 s_ff n0 h^4 / m (density variation ~1 %)."""
        n0 = self.number_density0
        cmin2 = 0.0
        for k in self.fluid_type_ids:
            cmin2 = max(cmin2, 30.0 * self.max_fluid_interaction * n0 * self.h**4 / self.type_mass(k))
        return math.sqrt(cmin2)

    def _check_sound_speed(self):
        cmin = self.min_sound_speed()
        if self.sound_speed < cmin * (1.0 - 1e-9):
            raise ValueError(
                f"sound_speed c = {self.sound_speed!r} m/s is below the stability rule of model.md sec. 3: "
                f"c^2 >= 30 s_ff n0 h^4 / m gives c >= {cmin:.4g} m/s for s_ff = {self.max_fluid_interaction:.4g} N"
            )
        if self.max_speed_hint is not None and self.sound_speed < 10.0 * self.max_speed_hint:
            raise ValueError(
                f"sound_speed c = {self.sound_speed!r} m/s is below 10 U_max = {10.0 * self.max_speed_hint:.4g} m/s "
                "(model.md sec. 3 keeps the Mach number under 0.1)"
            )

    def nominal_dt(self) -> float:
        """The fixed dt, or the adaptive one where the acceleration limit does not bind:
        dt_safety min(0.25 h_s / c, 0.125 h_s^2 rho0 / mu) [s]; turns physical times into step counts."""
        if self.dt is not None:
            return float(self.dt)
        return self.dt_safety * min(self.dt_limit_sound(), self.dt_limit_viscous())

    def dt_limit_sound(self) -> float:
        """0.25 h_s / c [s]."""
        return 0.25 * self.h_s / self.sound_speed

    def dt_limit_viscous(self) -> float:
        """min over fluids of 0.125 h_s^2 rho0 / mu [s] (inf for inviscid fluids)."""
        lim = math.inf
        for k in self.fluid_type_ids:
            t = self.types[k]
            if t.viscosity > 0.0:
                lim = min(lim, 0.125 * self.h_s**2 * t.density / t.viscosity)
        return lim

    @property
    def kd_amplitude_a(self) -> float:
        """A of the kernel-difference profile (chosen so phi(h/3) = 0 unless given)."""
        if self.kd_a is not None:
            return float(self.kd_a)
        h0 = self.kd_h0_ratio * self.h
        r = self.h / 3.0
        w_h = _quintic_w_numpy(np.array(r), self.h, kernel_constant(self.h, self.kernel_normalisation))
        w_h0 = _quintic_w_numpy(np.array(r), h0, kernel_constant(h0, self.kernel_normalisation))
        if w_h0 <= 0.0:
            raise ValueError(
                f"kd_h0_ratio = {self.kd_h0_ratio!r} puts h/3 outside the inner kernel; give kd_a explicitly"
            )
        return float(self.kd_b * w_h / w_h0)

    def options(self) -> dict[str, Any]:
        """The model switches a calibration depends on (record these with every table)."""
        return {
            "h_over_dx": self.h / self.dx,
            "kernel_normalisation": self.kernel_normalisation.value,
            "eos": self.eos.value,
            "wall_pressure": self.wall_pressure.value,
            "profile": self.profile.value,
            "clamp_negative_pressure": self.clamp_negative_pressure,
            "density": "summation",
            # only when on, so tables measured before the option existed keep matching
            **({"wall_repulsion": self.wall_repulsion} if self.wall_repulsion > 0.0 else {}),
            **({"eos_ramp": True} if self.eos_ramp else {}),
        }

    # -- serialisation (checkpoints, HDF5 attributes) ------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able dict that :meth:`from_dict` turns back into equal parameters."""
        d: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, enum.Enum):
                v = v.value
            elif f.name == "types":
                v = [
                    {"kind": "fluid", **dataclasses.asdict(t)} if t.is_fluid else {"kind": "solid", **dataclasses.asdict(t)}
                    for t in v
                ]
            elif f.name == "domain" and v is not None:
                v = {"lower": list(v.lower), "upper": list(v.upper), "periodic": list(v.periodic)}
            elif isinstance(v, tuple):
                v = [list(x) if isinstance(x, tuple) else x for x in v]
            d[f.name] = v
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> "Parameters":
        d = dict(d)
        types = []
        for t in d.pop("types"):
            t = dict(t)
            kind = t.pop("kind")
            types.append(FluidType(**t) if kind == "fluid" else SolidType(**t))
        dom = d.pop("domain", None)
        if dom is not None:
            dom = Domain(tuple(dom["lower"]), tuple(dom["upper"]), tuple(dom["periodic"]))
        d["interaction"] = tuple(tuple(r) for r in d["interaction"])
        d["gravity"] = tuple(d["gravity"])
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = set(d) - known - {"domain", "types"}
        if unknown:
            raise ValueError(f"unknown parameter fields {sorted(unknown)}")
        return cls(types=tuple(types), domain=dom, **d)

    def replace(self, **changes) -> "Parameters":
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    def with_anneal(self, steps: int, speed: float, quench_steps: int = 0) -> "Parameters":
        """A copy whose relaxation ends with ``steps`` anneal steps of noise ``speed`` [m/s] (u_0 of
        :attr:`anneal_speed`) and then ``quench_steps`` damped steps, appended to its relaxation
        (relax_steps grows by steps + quench_steps)."""
        return self.replace(relax_steps=self.relax_steps + steps + quench_steps, anneal_steps=steps,
                            anneal_speed=speed, quench_steps=quench_steps)
