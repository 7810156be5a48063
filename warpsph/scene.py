"""Scenes: walls from heightfields, droplets, films and fluid boxes on one cubic lattice.

Users describe an experiment ("a 10 uL water droplet on a rough fracture inclined at 45
degrees"); this module turns it into :class:`warpsph.Parameters` and a
:class:`warpsph.ParticleSet`. A :class:`SceneBuilder` holds the lattice of a domain, takes
walls first and fluid bodies after, and :meth:`SceneBuilder.build` returns a frozen
:class:`Scene` that records its physical description for analysis (volumes, angle, fluid
properties: enough to report Ca and Bo).

The lattice. Every particle, fluid or solid, sits on the cubic lattice of spacing dx anchored
cell-centred in the domain: point (i, j, k) is at ``domain.lower + (i + 1/2, j + 1/2, k + 1/2) dx``.
A periodic axis must therefore be a whole number of dx long (:func:`lattice_domain` rounds it).
Fluid and solid particles can never overlap and are never closer than dx.

Walls (model.md sec. 6). A lower wall under the surface z_s(x, y) holds every lattice point
that lies below the surface at its own column (z <= z_s(x, y)) and within ``depth`` of the
surface. On a flat wall that is the layer z_s - depth <= z <= z_s; on a slope the layer is
thickened (the distance is measured to the surface heights of the neighbouring columns, not
only straight down) so that its thickness normal to the surface is still at least ``depth``,
and the tops of pillars and the flanks of steep sinusoids are solid all the way through: no
fluid particle sees a truncated wall. ``depth`` defaults to h + dx. An upper wall (the second
wall of a fracture) is the mirror image: solid above its surface.

Interaction strengths. Until the calibration tables of issue 5 exist, s_ff and s_fs come from
the first-guess estimates of model.md sec. 8 (:func:`first_guess_s_ff`,
:func:`first_guess_s_fs_ratio`). They are **provisional**: the surface tension and contact
angle a run shows will differ from the targets (the SPH pressure term lowers sigma to about a
third, model.md sec. 8). The targets recorded in :attr:`Scene.info` are labelled as such.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from .heightfield import Heightfield
from .params import (
    Domain,
    FluidType,
    KernelNormalisation,
    Parameters,
    SolidType,
    WallPressure,
    _check_positive,
    check_lattice,
    lattice_number_density,
)
from .particles import ParticleSet, Source

__all__ = [
    "Scene",
    "SceneBuilder",
    "water_parameters",
    "lattice_domain",
    "wall_depth",
    "first_guess_s_ff",
    "first_guess_surface_tension",
    "first_guess_s_fs_ratio",
    "first_guess_contact_angle",
    "target_surface_tension",
    "target_contact_angles",
    "inclination_angle",
    "inclined_gravity",
    "cap_volume",
    "cap_radius",
    "scene_options",
    "lattice_spacing",
    "WATER",
    "WATER_SURFACE_TENSION",
    "SCENE_WALL_REPULSION",
]

WATER = FluidType("water", 1000.0, 1.0e-3)
"""Water at 20 C: rho = 1000 kg/m^3, mu = 1.0e-3 Pa s."""

WATER_SURFACE_TENSION = 0.0728
"""Water at 20 C, sigma [N/m]."""

KIRKWOOD_BUFF_COEFFICIENT = 0.0424
"""sigma ~ 0.0424 s_ff n^2 h^5 for the cosine profile (model.md sec. 8)."""

SCENE_WALL_REPULSION = 0.01
"""The strength k of :attr:`Parameters.wall_repulsion` the scene builders set unless told otherwise (see
:func:`water_parameters`: it keeps wetting liquid out of the wall lattice)."""

PROVISIONAL_NOTE = (
    "s_ff and s_fs from the first-guess estimates of model.md sec. 8 "
    "(sigma = 0.0424 s_ff n0^2 h^5 / 3, s_fs/s_ff = (1 + cos theta)/2); provisional: under constant noise "
    "(u0 = 0.02 c) the Laplace test measured sigma = 0.035-0.046 s_ff n0^2 h^5 at h/dx = 3-5 (fits), 2.5-3.3 times "
    "the target, but a noise-free droplet is solid-like (l = 2 test), so whether it follows that sigma is "
    "not shown and no measured map is adopted yet (validation/REPORT.md)"
)


# -- first-guess calibration (model.md sec. 8) ---------------------------------------------------


def first_guess_s_ff(
    sigma: float, *, dx: float, h: float, normalisation: KernelNormalisation = KernelNormalisation.EXACT
) -> float:
    """Fluid-fluid strength s_ff [N] for a target surface tension ``sigma`` [N/m] (provisional).

    Kirkwood-Buff with the cosine profile gives sigma ~ 0.0424 s_ff n^2 h^5, which the SPH
    pressure term reduces to about a third (model.md sec. 8); this inverts
    sigma = 0.0424 s_ff n0^2 h^5 / 3 with n0 the lattice number density.
    """
    if not (math.isfinite(sigma) and sigma > 0.0):
        raise ValueError(f"sigma = {sigma!r} N/m; the surface tension must be a finite number > 0")
    n0 = lattice_number_density(dx, h, normalisation)
    return 3.0 * sigma / (KIRKWOOD_BUFF_COEFFICIENT * n0**2 * h**5)


def first_guess_surface_tension(
    s_ff: float, *, dx: float, h: float, normalisation: KernelNormalisation = KernelNormalisation.EXACT
) -> float:
    """The inverse of :func:`first_guess_s_ff`: sigma [N/m] for s_ff [N] (provisional)."""
    n0 = lattice_number_density(dx, h, normalisation)
    return KIRKWOOD_BUFF_COEFFICIENT * s_ff * n0**2 * h**5 / 3.0


def first_guess_s_fs_ratio(contact_angle: float) -> float:
    """s_fs / s_ff = (1 + cos theta) / 2 for a static contact angle theta [degrees] in [0, 180]
    (Young-Dupre with pairwise additivity, equal densities; model.md sec. 8; provisional)."""
    if not (math.isfinite(contact_angle) and 0.0 <= contact_angle <= 180.0):
        raise ValueError(f"contact angle = {contact_angle!r} degrees; it must be in [0, 180]")
    return 0.5 * (1.0 + math.cos(math.radians(contact_angle)))


def first_guess_contact_angle(ratio: float) -> float:
    """The inverse of :func:`first_guess_s_fs_ratio` [degrees]; ratios >= 1 give 0 (wetting)."""
    return math.degrees(math.acos(min(1.0, max(-1.0, 2.0 * ratio - 1.0))))


def target_surface_tension(params: Parameters, fluid: int | None = None) -> float:
    """The surface tension [N/m] that ``params``' s_ff stands for under the current (first-guess)
    map. ``fluid``: type index (default: the first fluid)."""
    f = params.fluid_type_ids[0] if fluid is None else fluid
    return first_guess_surface_tension(
        params.interaction[f][f], dx=params.dx, h=params.h, normalisation=params.kernel_normalisation
    )


def target_contact_angles(params: Parameters, fluid: int | None = None) -> dict[str, float]:
    """Contact angle [degrees] per solid type name that ``params``' s_fs/s_ff stand for (first guess)."""
    f = params.fluid_type_ids[0] if fluid is None else fluid
    s_ff = params.interaction[f][f]
    out = {}
    for s in params.solid_type_ids:
        ratio = params.interaction[f][s] / s_ff if s_ff > 0 else 0.0
        out[params.types[s].name] = first_guess_contact_angle(ratio)
    return out


def inclined_gravity(gravity: float, inclination: float) -> tuple[float, float, float]:
    """g [m/s^2] of magnitude ``gravity`` rotated by ``inclination`` [degrees] about the y axis:
    |g| (sin alpha, 0, -cos alpha), so a horizontal wall acts as one inclined by alpha along +x."""
    a = math.radians(inclination)
    return (gravity * math.sin(a), 0.0, -gravity * math.cos(a))


def inclination_angle(params: Parameters) -> float:
    """Inclination alpha [degrees] of gravity in the x-z plane: g = |g| (sin alpha, 0, -cos alpha)."""
    gx, gy, gz = params.gravity
    if gx == 0.0 and gz == 0.0:
        return 0.0
    return math.degrees(math.atan2(gx, -gz))


# -- parameters and domain ----------------------------------------------------------------------


def lattice_domain(
    dx: float,
    lower: Sequence[float],
    upper: Sequence[float],
    *,
    periodic: Sequence[bool] = (False, False, False),
) -> Domain:
    """A :class:`Domain` whose periodic axes are a whole number of lattice spacings dx [m] long.

    Each periodic length upper - lower is rounded to the nearest multiple of dx (at least one),
    moving ``upper``; non-periodic axes are kept as given.
    """
    _check_positive("dx (lattice spacing)", dx, "m")
    lo = [float(v) for v in lower]
    hi = [float(v) for v in upper]
    per = tuple(bool(p) for p in periodic)
    for a in range(3):
        if per[a]:
            n = max(1, int(round((hi[a] - lo[a]) / dx)))
            hi[a] = lo[a] + n * dx
    return Domain(tuple(lo), tuple(hi), per)


def wall_depth(params: Parameters) -> float:
    """Default wall thickness [m]: h + dx (model.md sec. 6: at least h, plus one spacing), or 2 h
    under own-summation wall pressure, so every wall particle a fluid particle can see has its
    full support of wall particles below it (no spurious density deficit)."""
    if params.wall_pressure is WallPressure.SUMMATION:
        return max(2.0 * params.h, params.h + params.dx)
    return params.h + params.dx


def water_parameters(
    dx: float,
    *,
    h_over_dx: float = 4.0,
    contact_angles: float | Mapping[str, float] = 90.0,
    sigma: float = WATER_SURFACE_TENSION,
    fluid: FluidType = WATER,
    gravity: float = 9.81,
    inclination: float = 0.0,
    domain: Domain | None = None,
    max_speed: float | None = None,
    relax_steps: int = 1500,
    ramp_steps: int = 200,
    **overrides: Any,
) -> Parameters:
    """Parameters for water (or ``fluid``) on walls of given contact angles at lattice spacing dx.

    Types are ``(fluid, *solids)``: index 0 is the liquid, then one :class:`SolidType` per entry
    of ``contact_angles``. s_ff and s_fs come from the provisional first guesses of model.md
    sec. 8 (see the module docstring). The sound speed is c = max(c_min, 10 U_max) with c_min from
    :meth:`Parameters.min_sound_speed` (model.md sec. 3).

    Args:
        dx: Lattice spacing [m].
        h_over_dx: Kernel support h / dx, in [2, 6] (model.md: 4 is the paper's choice).
        contact_angles: Target static contact angle [degrees] of the one solid "wall", or a
            mapping solid name -> angle for several wall materials (wetting patches).
        sigma: Target surface tension [N/m].
        fluid: The liquid (density, viscosity).
        gravity: |g| [m/s^2].
        inclination: alpha [degrees]: gravity is rotated about the y axis,
            g = |g| (sin alpha, 0, -cos alpha), so flow runs along +x while walls stay
            axis-aligned (0: horizontal wall, 90: vertical wall).
        domain: Simulation box (see :func:`lattice_domain`).
        max_speed: Expected largest speed U_max [m/s]; enforces c >= 10 U_max.
        relax_steps, ramp_steps: Relaxation phase and s ramp (model.md sec. 5).
        overrides: Any other :class:`Parameters` field (dt, eos, wall_pressure, ...).
    """
    if isinstance(contact_angles, Mapping):
        solids = dict(contact_angles)
    else:
        solids = {"wall": float(contact_angles)}
    _check_positive("dx (lattice spacing)", dx, "m")
    _check_positive("h_over_dx (kernel support / dx)", h_over_dx, "")
    check_lattice(dx, h_over_dx * dx)
    if not solids:
        raise ValueError("contact_angles is empty; give at least one solid name -> angle [degrees]")
    if not (math.isfinite(inclination) and -180.0 <= inclination <= 180.0):
        raise ValueError(f"inclination = {inclination!r} degrees; it must be in [-180, 180]")
    if not (math.isfinite(gravity) and gravity >= 0.0):
        raise ValueError(f"gravity = {gravity!r} m/s^2; |g| must be finite and >= 0")
    # Own-summation wall pressure: the mirrored option is not energy-consistent (the wall pushes
    # with each fluid particle's own pressure but feels no reaction), and a film at rest on a
    # wall measured under it grows from 0.06 m/s to 5.8 m/s within 1000 steps after a
    # 2000-step relaxation, sinking into the wall; with summation it stayed below 0.08 m/s
    # (tests/test_physics.py::test_film_at_rest_on_wall_stays_calm).
    overrides.setdefault("wall_pressure", WallPressure.SUMMATION)
    # Short-range fluid-solid repulsion (Parameters.wall_repulsion): without it, wetting liquid at
    # h >= 4 dx seeps through the gaps of the wall lattice (a 30-degree, s_fs/s_ff = 0.93 droplet
    # lost 65 of 300 particles into the wall during its relaxation; GPU sessile runs at water's
    # viscosity had fluid down to the wall's bottom layer for every ratio >= 0.5 started spread).
    # With k = 0.01 none entered, and the sessile angles at h = 4 dx moved by <= 3 degrees
    # (validation/REPORT.md; tests/test_physics.py::test_wall_repulsion_keeps_a_wetting_droplet_out_of_the_wall).
    overrides.setdefault("wall_repulsion", SCENE_WALL_REPULSION)
    # a long, gentle relaxation: with 400 steps at 5 % damping a wetting film still moved at
    # 0.3-0.5 m/s afterwards; 1500 steps at 2 % left it below 0.07 m/s (CPU, h = 3 dx)
    overrides.setdefault("relax_damping", 0.02)
    h = h_over_dx * dx
    normalisation = KernelNormalisation(overrides.get("kernel_normalisation", KernelNormalisation.EXACT))
    s_ff = first_guess_s_ff(sigma, dx=dx, h=h, normalisation=normalisation)
    types = (fluid,) + tuple(SolidType(name) for name in solids)
    nt = len(types)
    s = np.zeros((nt, nt))
    s[0, 0] = s_ff
    for k, (name, theta) in enumerate(solids.items(), start=1):
        s[0, k] = s[k, 0] = s_ff * first_guess_s_fs_ratio(theta)
    g = inclined_gravity(gravity, inclination)
    dt = overrides.pop("dt", None)
    # c_min depends on s and the lattice only; a provisional c far above it passes validation.
    probe = Parameters(
        dx=dx,
        h=h,
        sound_speed=1.0e6,
        types=types,
        interaction=tuple(map(tuple, s)),
        gravity=g,
        domain=domain,
        relax_steps=relax_steps,
        ramp_steps=ramp_steps,
        **overrides,
    )
    c = probe.min_sound_speed()
    if max_speed is not None:
        c = max(c, 10.0 * max_speed)
    return probe.replace(sound_speed=c, max_speed_hint=max_speed, dt=dt)


# -- droplet geometry ---------------------------------------------------------------------------


def cap_volume(radius: float, contact_angle: float) -> float:
    """Volume [m^3] of a spherical cap of curvature radius R [m] and contact angle theta [degrees]:
    V = pi R^3 (1 - cos theta)^2 (2 + cos theta) / 3 (theta = 180: the whole sphere)."""
    c = math.cos(math.radians(contact_angle))
    return math.pi * radius**3 * (1.0 - c) ** 2 * (2.0 + c) / 3.0


def cap_radius(volume: float, contact_angle: float) -> float:
    """Curvature radius R [m] of a spherical cap of ``volume`` [m^3] and contact angle [degrees];
    ValueError unless volume > 0 and 0 < theta <= 180."""
    if not (math.isfinite(volume) and volume > 0.0):
        raise ValueError(f"a droplet volume must be positive, not {volume!r} m^3")
    if not (0.0 < contact_angle <= 180.0):
        raise ValueError(f"a contact angle must lie in (0, 180] degrees, not {contact_angle!r}")
    return (volume / cap_volume(1.0, contact_angle)) ** (1.0 / 3.0)


def cap_half_width(volume: float, contact_angle: float) -> float:
    """Half the widest horizontal extent [m] of a spherical cap of ``volume`` [m^3] and contact angle
    theta [degrees]: the contact radius R sin(theta) below 90 degrees, R (the equator) from 90 up."""
    R = cap_radius(volume, contact_angle)
    return R * math.sin(math.radians(contact_angle)) if contact_angle < 90.0 else R


def droplet_domain(
    dx: float, h: float, volume: float, contact_angle: float, *, length: float | None = None, width: float | None = None
) -> Domain:
    """A box periodic along x and y over a flat floor at z = 0, for one cap of ``volume`` [m^3] and
    contact angle theta [degrees]: x in [0, length], y in [0, width] (each by default 2 a + 6 h, a =
    :func:`cap_half_width`, so the droplet stays clear of its periodic images), z from -(2 h + 2 dx)
    (room for the wall layers) to the cap's height R (1 - cos theta) plus max(R, 10 h) of headroom."""
    R = cap_radius(volume, contact_angle)
    side = 2.0 * cap_half_width(volume, contact_angle) + 6.0 * h
    top = R * (1.0 - math.cos(math.radians(contact_angle))) + max(R, 10.0 * h)
    return lattice_domain(
        dx,
        (0.0, 0.0, -2.0 * h - 2.0 * dx),
        (side if length is None else length, side if width is None else width, top),
        periodic=(True, True, False),
    )


def scene_options(name: str, defaults: Mapping[str, Any], options: Mapping[str, Any]) -> dict[str, Any]:
    """``defaults`` updated by ``options``; an unknown option is a ValueError listing the known ones.

    Scene scripts take ``build(resolution, **options)``; this keeps a misspelt option from being
    silently ignored.
    """
    unknown = sorted(set(options) - set(defaults))
    if unknown:
        raise ValueError(
            f"unknown option(s) {unknown} for scene {name!r}; known options and defaults: {dict(defaults)}"
        )
    return {**defaults, **options}


def lattice_spacing(reference_dx: float, resolution: float) -> float:
    """dx = reference_dx / resolution [m]: the resolution knob of the scene scripts (2 halves dx,
    so a scene has about 8 times the particles)."""
    if isinstance(resolution, bool) or not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"resolution = {resolution!r}; it must be a finite number > 0 (1 = the scene's default)")
    return float(reference_dx) / float(resolution)


# -- the scene ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Scene:
    """A ready-to-run experiment.

    Attributes:
        name: Short name (the scene script's name).
        params: Model parameters, domain included.
        particles: All particles: walls first, then the fluid bodies in the order added.
        info: Physical description (JSON-able): fluid properties and targets, gravity and
            inclination, walls, and per fluid body its kind, volume [uL], radius [m], contact
            angle [degrees], Bond number, particle count and slice; see :meth:`SceneBuilder.build`.
        t_end: Default physical run length [s].
        frames: Default number of output frames over ``t_end``.
    """

    name: str
    params: Parameters
    particles: ParticleSet
    info: dict
    t_end: float
    frames: int = 50

    def __post_init__(self):
        if not (math.isfinite(self.t_end) and self.t_end > 0.0):
            raise ValueError(f"Scene {self.name!r}: t_end = {self.t_end!r} s; it must be a finite number > 0")
        if int(self.frames) != self.frames or self.frames < 0:
            raise ValueError(f"Scene {self.name!r}: frames = {self.frames!r}; it must be an integer >= 0")

    @property
    def fluid_count(self) -> int:
        fluids = np.asarray(self.params.fluid_type_ids)
        return int(np.isin(self.particles.types, fluids).sum())

    def __repr__(self) -> str:
        return (
            f"Scene({self.name!r}: {len(self.particles)} particles, {self.fluid_count} fluid, "
            f"dx = {self.params.dx:.3g} m, h = {self.params.h:.3g} m, t_end = {self.t_end:.3g} s, "
            f"inclination = {inclination_angle(self.params):.3g} deg)"
        )


_EPS = 1e-9  # in lattice units: a point exactly on a surface belongs to the wall


class SceneBuilder:
    """Accumulates walls and fluid bodies on the lattice of ``params.domain``; :meth:`build`
    returns the :class:`Scene`.

    Add walls first (:meth:`add_wall`), then fluid bodies (:meth:`add_droplet`,
    :meth:`add_film`, :meth:`add_box`). Fluid never enters a wall: a body's lattice points lie
    strictly above every lower wall and below every upper wall of their column. Where two fluid
    bodies share lattice points the later one keeps them (a droplet placed on a film replaces
    the film under it). Everything is vectorised numpy; nothing loops over particles.

    Args:
        params: Parameters with a domain (periodic axes a whole number of dx long).
    """

    def __init__(self, params: Parameters):
        if not isinstance(params, Parameters):
            raise ValueError(f"params = {params!r} is not a Parameters")
        if params.domain is None:
            raise ValueError(
                "params.domain is None; a scene needs its domain to anchor the lattice "
                "(build one with warpsph.scene.lattice_domain)"
            )
        self.params = params
        dom = params.domain
        dx = params.dx
        n = []
        for a in range(3):
            L = dom.size[a]
            m = L / dx
            if dom.periodic[a]:
                if abs(m - round(m)) > 1e-6 * max(1.0, m):
                    raise ValueError(
                        f"periodic axis {'xyz'[a]} has length {L!r} m = {m:.6g} dx; a periodic length must be a "
                        f"whole number of lattice spacings dx = {dx!r} m (use warpsph.scene.lattice_domain)"
                    )
                n.append(int(round(m)))
            else:
                n.append(int(math.floor(m + 1e-9)))
            if n[-1] < 1:
                raise ValueError(f"domain axis {'xyz'[a]} ({L!r} m) is shorter than dx = {dx!r} m")
        self.shape = tuple(n)  # (nx, ny, nz) lattice points
        self.origin = np.asarray(dom.lower, dtype=np.float64) + 0.5 * dx
        nx, ny, nz = self.shape
        self._floor = np.full((ny, nx), -1, dtype=np.int64)  # highest lower-wall k per column
        self._has_floor = np.zeros((ny, nx), dtype=bool)
        self._ceil = np.full((ny, nx), nz, dtype=np.int64)  # lowest upper-wall k per column
        self._walls: list[tuple[np.ndarray, np.ndarray, dict]] = []
        self._bodies: list[tuple[np.ndarray, int, np.ndarray, dict]] = []
        self._sources: list[tuple[Source, dict]] = []

    # -- lattice --------------------------------------------------------------------------------

    @property
    def column_shape(self) -> tuple[int, int]:
        """(ny, nx): the lattice columns (the shape a wall mask array must have)."""
        return self.shape[1], self.shape[0]

    def column_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """(X, Y) [m] of the lattice columns, each [ny, nx]."""
        nx, ny, _ = self.shape
        x = self.origin[0] + self.params.dx * np.arange(nx)
        y = self.origin[1] + self.params.dx * np.arange(ny)
        return np.meshgrid(x, y)

    def positions(self, index: np.ndarray) -> np.ndarray:
        """[k, 3] positions [m] of lattice indices [k, 3] (i, j, k)."""
        return self.origin + self.params.dx * np.asarray(index, dtype=np.float64)

    def _keys(self, idx: np.ndarray) -> np.ndarray:
        nx, ny, nz = self.shape
        return (idx[:, 2] * ny + idx[:, 1]) * nx + idx[:, 0]

    def _solid(self, solid) -> int:
        p = self.params
        if solid is None:
            if not p.solid_type_ids:
                raise ValueError("params.types has no SolidType; add one for the walls")
            return p.solid_type_ids[0]
        k = p.type_index(solid) if isinstance(solid, str) else int(solid)
        if not 0 <= k < p.type_count or p.types[k].is_fluid:
            raise ValueError(
                f"wall type {solid!r} is not a solid type; solids are "
                f"{[(i, p.types[i].name) for i in p.solid_type_ids]}"
            )
        return k

    def _fluid(self, fluid) -> int:
        p = self.params
        if fluid is None:
            return p.fluid_type_ids[0]
        k = p.type_index(fluid) if isinstance(fluid, str) else int(fluid)
        if not 0 <= k < p.type_count or not p.types[k].is_fluid:
            raise ValueError(
                f"fluid type {fluid!r} is not a fluid type; fluids are "
                f"{[(i, p.types[i].name) for i in p.fluid_type_ids]}"
            )
        return k

    # -- walls ----------------------------------------------------------------------------------

    def add_wall(
        self,
        surface: Heightfield,
        *,
        side: str = "lower",
        solid: int | str | None = None,
        mask: np.ndarray | Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
        depth: float | None = None,
    ) -> int:
        """Fill a wall under (``side="lower"``) or over (``"upper"``) a heightfield with solid particles.

        The wall covers the whole domain in x and y; the heightfield is sampled (bilinearly) at
        the lattice columns. See the module docstring for which lattice points are solid.

        Args:
            surface: The wall surface z_s(x, y) [m].
            side: "lower": solid below the surface (the floor); "upper": solid above it (the
                second wall of a fracture).
            solid: Wall type (index or name; default the first solid type).
            mask: Per-column wall types, for wetting and non-wetting patches: an int array of
                type indices of shape :attr:`column_shape` (ny, nx), or a callable
                ``mask(x, y) -> type indices`` on the column coordinates [m] ([ny, nx] arrays).
                Overrides ``solid``.
            depth: Wall thickness [m], >= h (default h + dx).

        Returns:
            The number of solid particles of this wall.
        """
        if self._bodies:
            raise ValueError("add walls before fluid bodies (the fluid is placed against the walls)")
        if not isinstance(surface, Heightfield):
            raise ValueError(f"surface = {surface!r} is not a warpsph.heightfield.Heightfield")
        if side not in ("lower", "upper"):
            raise ValueError(f"side = {side!r}; it must be 'lower' (solid below) or 'upper' (solid above)")
        p = self.params
        dx, h = p.dx, p.h
        depth = wall_depth(p) if depth is None else float(depth)
        if not (math.isfinite(depth) and depth >= h * (1.0 - 1e-12)):
            raise ValueError(
                f"depth = {depth!r} m; a wall must be at least the kernel support h = {h!r} m thick "
                f"(default h + dx = {wall_depth(p)!r} m)"
            )
        dom = p.domain
        for a, L in ((0, surface.size[0]), (1, surface.size[1])):
            if dom.periodic[a] and surface.periodic and abs(L - dom.size[a]) > 1e-9 * dom.size[a]:
                raise ValueError(
                    f"the heightfield's period along {'xy'[a]} is {L!r} m but the periodic domain is "
                    f"{dom.size[a]!r} m long; make them equal so the wall wraps without a seam"
                )
        nx, ny, nz = self.shape
        X, Y = self.column_coordinates()
        zc = surface.height_at(X, Y)  # [ny, nx]
        types = self._wall_types(solid, mask)
        oz = self.origin[2]
        sign = 1.0 if side == "lower" else -1.0
        # Distance to the surface over the neighbouring columns: a min (lower) or max (upper) of
        # z_s(c') -/+ sqrt(depth^2 - r^2) over columns c' within depth (a hemispherical erosion).
        pw = int(math.floor(depth / dx + 1e-9))
        modes = ["wrap" if dom.periodic[1] else "edge", "wrap" if dom.periodic[0] else "edge"]
        zp = sign * zc
        if pw > 0:
            zp = np.pad(zp, ((pw, 0), (0, 0)), mode=modes[0])
            zp = np.pad(zp, ((0, pw), (0, 0)), mode=modes[0])
            zp = np.pad(zp, ((0, 0), (pw, pw)), mode=modes[1])
        reach = sign * zc - depth
        for dj in range(-pw, pw + 1):
            for di in range(-pw, pw + 1):
                r2 = (di * di + dj * dj) * dx * dx
                if (di == 0 and dj == 0) or r2 > depth * depth:
                    continue
                shifted = zp[pw + dj : pw + dj + ny, pw + di : pw + di + nx]
                reach = np.minimum(reach, shifted - math.sqrt(depth * depth - r2))
        if side == "lower":
            k_hi = np.floor((zc - oz) / dx + _EPS).astype(np.int64)
            k_lo = np.ceil((reach - oz) / dx - _EPS).astype(np.int64)
        else:
            k_lo = np.ceil((zc - oz) / dx - _EPS).astype(np.int64)
            k_hi = np.floor((-reach - oz) / dx + _EPS).astype(np.int64)
        zlo, zhi = dom.lower[2], dom.upper[2]
        if k_lo.min() < 0:
            j, i = np.unravel_index(np.argmin(k_lo), k_lo.shape)
            z = oz + dx * k_lo[j, i]
            raise ValueError(
                f"the {side} wall reaches down to z = {z:.6g} m at (x, y) = ({X[j, i]:.6g}, {Y[j, i]:.6g}) m, "
                f"below the domain's lower z = {zlo!r} m; lower Domain.lower[2] to at most {z - dx:.6g} m "
                f"or raise the surface"
            )
        if k_hi.max() >= nz:
            j, i = np.unravel_index(np.argmax(k_hi), k_hi.shape)
            z = oz + dx * k_hi[j, i]
            raise ValueError(
                f"the {side} wall reaches up to z = {z:.6g} m at (x, y) = ({X[j, i]:.6g}, {Y[j, i]:.6g}) m, "
                f"above the domain's upper z = {zhi!r} m; raise Domain.upper[2] to at least {z + dx:.6g} m"
            )
        count = (k_hi - k_lo + 1).ravel()
        total = int(count.sum())
        col = np.repeat(np.arange(nx * ny), count)
        start = np.repeat(np.cumsum(count) - count, count)
        k = np.repeat(k_lo.ravel(), count) + (np.arange(total) - start)
        idx = np.stack([col % nx, col // nx, k], axis=1)
        tps = types.ravel()[col]
        if side == "lower":
            np.maximum(self._floor, k_hi, out=self._floor)
            self._has_floor[:] = True
        else:
            np.minimum(self._ceil, k_lo, out=self._ceil)
        info = {
            "side": side,
            "types": sorted({p.types[t].name for t in np.unique(types).tolist()}),
            "depth_m": depth,
            "heightfield": {
                "shape_ny_nx": list(surface.shape),
                "spacing_m": [surface.dx, surface.dy],
                "periodic": surface.periodic,
                "mean_m": surface.mean,
                "rms_m": surface.rms,
                "min_m": surface.min,
                "max_m": surface.max,
                "rms_slope": surface.rms_slope,
            },
        }
        self._walls.append((idx, tps.astype(np.int32), info))
        return total

    def _wall_types(self, solid, mask) -> np.ndarray:
        ny, nx = self.column_shape
        if mask is None:
            return np.full((ny, nx), self._solid(solid), dtype=np.int32)
        if callable(mask):
            X, Y = self.column_coordinates()
            m = np.asarray(mask(X, Y))
            m = np.broadcast_to(m, (ny, nx)) if m.ndim == 0 else m
        else:
            m = np.asarray(mask)
        if m.shape != (ny, nx):
            raise ValueError(
                f"wall mask has shape {m.shape}; it must be one type index per lattice column, shape "
                f"(ny, nx) = {(ny, nx)} (SceneBuilder.column_shape), or a callable mask(x, y)"
            )
        if not np.issubdtype(m.dtype, np.integer):
            if not np.all(m == np.round(m)):
                raise ValueError(f"wall mask values must be integer type indices, got dtype {m.dtype}")
        m = m.astype(np.int32)
        for t in np.unique(m).tolist():
            self._solid(int(t))
        return m

    # -- fluid bodies ---------------------------------------------------------------------------

    def _wrap(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Wrap indices along periodic axes; returns (wrapped, inside-the-domain flag)."""
        idx = idx.copy()
        inside = np.ones(len(idx), dtype=bool)
        for a in range(3):
            n = self.shape[a]
            if self.params.domain.periodic[a]:
                idx[:, a] %= n
            else:
                inside &= (idx[:, a] >= 0) & (idx[:, a] < n)
        return idx, inside

    def _free(self, idx: np.ndarray, inside: np.ndarray) -> np.ndarray:
        """Lattice points (wrapped, [k, 3]) that are inside the domain and outside every wall."""
        ok = inside.copy()
        i, j, k = idx[ok, 0], idx[ok, 1], idx[ok, 2]
        ok[ok] = (k > self._floor[j, i]) & (k < self._ceil[j, i])
        return ok

    def _place(self, sel: np.ndarray, name: str, where: str, axes=(0, 1, 2)) -> np.ndarray:
        """Lattice indices ``sel`` of a new body wrapped into the domain, checked to fit: along periodic ``axes``
        with a gap of h to its own image, inside the domain elsewhere, and clear of walls (ValueError naming
        ``name`` and ``where`` otherwise)."""
        p = self.params
        dx = p.dx
        gap = int(math.ceil(p.h / dx))
        for a in axes:
            width = int(sel[:, a].max() - sel[:, a].min()) + 1
            if p.domain.periodic[a] and width + gap > self.shape[a]:
                raise ValueError(
                    f"{name} is {width * dx:.4g} m wide along {'xyz'[a]}; it does not fit in the periodic domain "
                    f"of length {p.domain.size[a]:.4g} m with a gap of h = {p.h:.4g} m to its own image"
                )
        wrapped, inside = self._wrap(sel)
        if not inside.all():
            bad = self.positions(sel[~inside][0])
            raise ValueError(f"{name} {where} does not fit in the domain {p.domain.lower}..{p.domain.upper} m "
                             f"(it reaches {bad.tolist()} m)")
        free = self._free(wrapped, inside)
        if not free.all():
            bad = self.positions(wrapped[~free][0])
            raise ValueError(f"{name} {where} intersects a wall at {bad.tolist()} m; move it, make it smaller, or "
                             "widen the aperture")
        return wrapped

    def _add_body(self, idx: np.ndarray, fluid: int, velocity, info: dict):
        v = np.zeros(3) if velocity is None else np.asarray(velocity, dtype=np.float64)
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ValueError(f"velocity = {velocity!r}; give three finite numbers (vx, vy, vz) in m/s")
        self._bodies.append((idx, fluid, v, info))

    def add_droplet(
        self,
        *,
        x: float,
        y: float,
        volume_ul: float | None = None,
        radius: float | None = None,
        contact_angle: float = 90.0,
        z: float | None = None,
        velocity: Sequence[float] | None = None,
        fluid: int | str | None = None,
    ) -> int:
        """A droplet given by its volume or its radius, resting on the floor at (x, y) or free.

        Resting (``z=None``): a spherical cap of the chosen initial contact angle (180: a whole
        sphere touching the wall). Its lowest layer sits one lattice level above the highest wall
        particle under its footprint, so it rests on the surface at (x, y) whatever its height
        (on a rough wall it rests on the highest asperity under it). Free (``z`` given): a whole
        sphere centred at (x, y, z).

        The lattice points taken are the N nearest to the sphere's centre (above the cap's base)
        with N = round(V / dx^3), so the volume from the count, N dx^3, is within half a particle
        of the request.

        Args:
            x, y: Centre [m].
            volume_ul: Volume [uL] (1 uL = 1e-9 m^3); give this or ``radius``.
            radius: Curvature radius R of the cap (the sphere's radius) [m].
            contact_angle: Initial contact angle theta [degrees] in (0, 180].
            z: Centre height of a free sphere [m].
            velocity: Initial velocity [m/s].
            fluid: Fluid type (index or name; default the first fluid).

        Returns:
            N, the droplet's particle count.

        Raises:
            ValueError: the droplet does not fit in the domain, intersects a wall, has no floor
                under it (resting), is too small for the lattice, or is given inconsistently.
        """
        p = self.params
        dx = p.dx
        ft = self._fluid(fluid)
        if (volume_ul is None) == (radius is None):
            raise ValueError(
                f"give exactly one of volume_ul (got {volume_ul!r}) and radius (got {radius!r})"
            )
        theta = 180.0 if z is not None else float(contact_angle)
        if not (math.isfinite(theta) and 0.0 < theta <= 180.0):
            raise ValueError(f"contact_angle = {contact_angle!r} degrees; it must be in (0, 180]")
        if volume_ul is not None:
            if not (math.isfinite(volume_ul) and volume_ul > 0.0):
                raise ValueError(f"volume_ul = {volume_ul!r} uL; it must be a finite number > 0")
            volume = volume_ul * 1e-9
            R = cap_radius(volume, theta)
        else:
            if not (math.isfinite(radius) and radius > 0.0):
                raise ValueError(f"radius = {radius!r} m; it must be a finite number > 0")
            R = float(radius)
            volume = cap_volume(R, theta)
        what = f"of volume_ul = {volume_ul!r} uL" if volume_ul is not None else f"of radius = {radius!r} m"
        N = int(round(volume / dx**3))
        if N < 25:
            raise ValueError(
                f"a droplet {what} is only {N} particles at dx = {dx!r} m; it needs at least 25 "
                f"(volume >= {25 * dx**3 * 1e9:.3g} uL) to hold its volume within 2 %; refine dx"
            )
        cos_t = math.cos(math.radians(theta))
        if z is None and R * (1.0 - cos_t) < 1.5 * dx:
            raise ValueError(
                f"a droplet {what} at contact angle {theta!r} degrees is only "
                f"{R * (1.0 - cos_t):.3g} m high, under 1.5 dx = {1.5 * dx:.3g} m; raise the angle or refine dx"
            )
        ox, oy, oz = self.origin
        ci = np.array([(x - ox) / dx, (y - oy) / dx, 0.0])
        k_base = None
        if z is None:
            # Lowest fluid level: one above the highest floor particle within the footprint.
            lateral = (R * math.sin(math.radians(theta)) if theta <= 90.0 else R) * 1.05 + dx
            w = int(math.ceil(lateral / dx)) + 1
            di, dj = np.meshgrid(np.arange(-w, w + 1), np.arange(-w, w + 1))
            ii = np.floor(ci[0]).astype(np.int64) + di.ravel()
            jj = np.floor(ci[1]).astype(np.int64) + dj.ravel()
            near = (ii - ci[0]) ** 2 + (jj - ci[1]) ** 2 <= (lateral / dx + 1.0) ** 2
            cols = np.stack([ii[near], jj[near], np.zeros(int(near.sum()), dtype=np.int64)], axis=1)
            cols, inside = self._wrap(cols)
            if not inside.all():
                raise ValueError(
                    f"the droplet at (x, y) = ({x!r}, {y!r}) m with footprint radius {lateral:.4g} m does "
                    f"not fit in the domain {p.domain.lower}..{p.domain.upper} m"
                )
            has = self._has_floor[cols[:, 1], cols[:, 0]]
            if not has.any():
                raise ValueError(
                    f"no lower wall under the droplet at (x, y) = ({x!r}, {y!r}) m; add a wall first, or give z "
                    "for a free sphere"
                )
            k_base = int(self._floor[cols[has, 1], cols[has, 0]].max()) + 1
            z_base = oz + (k_base - 0.5) * dx  # the lowest cell's lower face
            zc = z_base - R * cos_t
        else:
            if not math.isfinite(z):
                raise ValueError(f"z = {z!r} m; it must be finite")
            zc = float(z)
        ci[2] = (zc - oz) / dx
        w = int(math.ceil(1.3 * R / dx)) + 3
        base = np.floor(ci).astype(np.int64)
        rng = np.arange(-w, w + 1)
        I, J, K = np.meshgrid(rng + base[0], rng + base[1], rng + base[2], indexing="ij")
        idx = np.stack([I.ravel(), J.ravel(), K.ravel()], axis=1)
        if k_base is not None:
            idx = idx[idx[:, 2] >= k_base]
        d2 = np.sum((idx - ci) ** 2, axis=1)
        order = np.argsort(d2, kind="stable")[:N]
        sel = idx[order]
        r_eff = math.sqrt(float(d2[order[-1]])) * dx
        wrapped = self._place(sel, f"the droplet {what}", f"(radius {R:.4g} m) centred at ({x!r}, {y!r}, {zc:.6g}) m")
        V_count = N * dx**3
        g = math.sqrt(sum(c * c for c in p.gravity))
        rho = p.types[ft].density
        sigma = target_surface_tension(p, ft)
        info = {
            "kind": "droplet",
            "resting": z is None,
            "volume_requested_ul": volume * 1e9,
            "volume_ul": V_count * 1e9,
            "radius_m": r_eff,
            "equivalent_sphere_radius_m": (3.0 * V_count / (4.0 * math.pi)) ** (1.0 / 3.0),
            "contact_angle_initial_deg": theta,
            "contact_radius_m": r_eff * math.sin(math.radians(theta)) if z is None else 0.0,
            "centre_m": [float(x), float(y), float(zc)],
            "base_z_m": None if k_base is None else float(oz + (k_base - 0.5) * dx),
            "bond_number": rho * g * V_count ** (2.0 / 3.0) / sigma,
        }
        self._add_body(wrapped, ft, velocity, info)
        return N

    def add_column(
        self,
        *,
        axis: int,
        centre: Sequence[float],
        radius: float,
        velocity: Sequence[float] | None = None,
        fluid: int | str | None = None,
    ) -> int:
        """A liquid column (a cylinder of ``radius`` [m]) across the whole domain along a periodic ``axis``.

        Each lattice plane across the axis holds the same M nearest points to the line through
        ``centre`` [m] along ``axis``, M = round(pi R^2 / dx^2), so its volume is pi R^2 L within
        half a particle per plane (L the periodic length). Across the axis it is a free cylinder: its
        Laplace pressure is sigma / R (half the 2 sigma / R of a sphere), and it holds 3 L / (4 R) of the
        particles of a sphere of its radius (:func:`warpsph.calibration.measure_laplace_batch`,
        ``geometry="cylinder"``, for what that buys). A column longer than its circumference 2 pi R
        breaks up into droplets (Rayleigh-Plateau); this is not checked here. ``info["radius_m"]`` is
        the equivalent radius sqrt(M / pi) dx (a droplet's: its farthest point's distance).

        Returns:
            N, the column's particle count.

        Raises:
            ValueError: the axis is not periodic, the column is too thin for the lattice, does not
                fit across the axis with a gap of h to its own image, or meets a wall.
        """
        p = self.params
        dx = p.dx
        ft = self._fluid(fluid)
        if axis not in (0, 1, 2):
            raise ValueError(f"axis = {axis!r}; a column runs along axis 0, 1 or 2")
        if not p.domain.periodic[axis]:
            raise ValueError(f"a column along {'xyz'[axis]} needs a domain periodic along it (periodic = {p.domain.periodic})")
        if not (math.isfinite(radius) and radius >= 1.5 * dx):
            raise ValueError(f"radius = {radius!r} m; a column needs a finite radius >= 1.5 dx = {1.5 * dx:.3g} m")
        c = np.asarray([float(v) for v in centre])
        if c.shape != (3,) or not np.all(np.isfinite(c)):
            raise ValueError(f"centre = {centre!r}; give three finite numbers [m]")
        ci = (c - self.origin) / dx
        across = [a for a in range(3) if a != axis]
        n_axis = self.shape[axis]
        M = int(round(math.pi * radius**2 / dx**2))
        w = int(math.ceil(1.3 * radius / dx)) + 3
        base = np.floor(ci).astype(np.int64)
        rng = np.arange(-w, w + 1)
        A, B = np.meshgrid(rng + base[across[0]], rng + base[across[1]], indexing="ij")
        plane = np.stack([A.ravel(), B.ravel()], axis=1)
        d2 = np.sum((plane - ci[across]) ** 2, axis=1)
        plane = plane[np.argsort(d2, kind="stable")[:M]]
        sel = np.zeros((M * n_axis, 3), dtype=np.int64)
        sel[:, axis] = np.repeat(np.arange(n_axis), M)
        sel[:, across] = np.tile(plane, (n_axis, 1))
        N = len(sel)
        wrapped = self._place(sel, f"the column of radius {radius!r} m", f"about {c.tolist()} m along {'xyz'[axis]}",
                              axes=across)
        info = {
            "kind": "column",
            "axis": "xyz"[axis],
            "centre_m": c.tolist(),
            "radius_requested_m": float(radius),
            "radius_m": math.sqrt(M / math.pi) * dx,
            "length_m": n_axis * dx,
            "volume_ul": N * dx**3 * 1e9,
        }
        self._add_body(wrapped, ft, velocity, info)
        return N

    def add_film(
        self,
        thickness: float,
        *,
        region: Sequence[float] | None = None,
        velocity: Sequence[float] | None = None,
        fluid: int | str | None = None,
    ) -> int:
        """A liquid film of ``thickness`` [m] on the floor (a prewetted wall, or a film to release).

        The film is round(thickness / dx) >= 1 lattice layers directly above the highest floor
        particle of each column (thickness measured along z).

        Args:
            thickness: Film thickness [m], >= dx / 2.
            region: (x_min, x_max, y_min, y_max) [m] of the covered columns (default: all).
            velocity: Initial velocity [m/s].
            fluid: Fluid type (index or name).

        Returns:
            The film's particle count.
        """
        p = self.params
        dx = p.dx
        ft = self._fluid(fluid)
        if not (math.isfinite(thickness) and thickness >= 0.5 * dx):
            raise ValueError(
                f"film thickness = {thickness!r} m; it must be at least dx / 2 = {0.5 * dx!r} m (one particle layer)"
            )
        if not self._has_floor.any():
            raise ValueError("a film needs a lower wall to lie on; add one first")
        layers = int(round(thickness / dx))
        X, Y = self.column_coordinates()
        cover = self._has_floor.copy()
        if region is not None:
            try:
                x0, x1, y0, y1 = (float(v) for v in region)
            except (TypeError, ValueError):
                raise ValueError(f"region = {region!r}; give (x_min, x_max, y_min, y_max) in metres") from None
            cover &= (X >= x0) & (X <= x1) & (Y >= y0) & (Y <= y1)
            if not cover.any():
                raise ValueError(f"region = {region!r} m covers no lattice column of the floor")
        jj, ii = np.nonzero(cover)
        top = self._floor[jj, ii] + layers  # highest film level per column
        nz = self.shape[2]
        room = np.minimum(self._ceil[jj, ii], nz) - 1  # highest free level
        if (top > room).any():
            c = int(np.argmax(top - room))
            limit = "the upper wall" if self._ceil[jj[c], ii[c]] < nz else "the domain top"
            space = (room[c] - self._floor[jj[c], ii[c]]) * dx
            raise ValueError(
                f"film thickness = {thickness!r} m ({layers} layers) does not fit under {limit} at "
                f"(x, y) = ({X[jj[c], ii[c]]:.6g}, {Y[jj[c], ii[c]]:.6g}) m, where there is room for {space:.4g} m"
            )
        col = np.repeat(np.arange(len(ii)), layers)
        lev = np.tile(np.arange(1, layers + 1), len(ii))
        idx = np.stack([ii[col], jj[col], self._floor[jj, ii][col] + lev], axis=1)
        count = len(idx)
        info = {
            "kind": "film",
            "thickness_m": layers * dx,
            "thickness_requested_m": float(thickness),
            "layers": layers,
            "area_m2": float(len(ii) * dx * dx),
            "volume_ul": count * dx**3 * 1e9,
            "region_m": None if region is None else [float(v) for v in region],
        }
        self._add_body(idx, ft, velocity, info)
        return count

    def add_box(
        self,
        lower: Sequence[float],
        upper: Sequence[float],
        *,
        velocity: Sequence[float] | None = None,
        fluid: int | str | None = None,
    ) -> int:
        """Fluid on every free lattice point of the box [lower, upper] [m] (wall points skipped).

        Returns:
            The box's particle count.
        """
        p = self.params
        lo, hi, idx = self._free_points_in_box(lower, upper, "box", strict=True)
        ft = self._fluid(fluid)
        info = {
            "kind": "box",
            "lower_m": lo.tolist(),
            "upper_m": hi.tolist(),
            "volume_ul": len(idx) * p.dx**3 * 1e9,
        }
        self._add_body(idx, ft, velocity, info)
        return len(idx)

    def _free_points_in_box(self, lower, upper, what: str, *, strict: bool):
        """(lower, upper, lattice indices) of the free lattice points of a box [m] inside the domain."""
        dom = self.params.domain
        lo = np.asarray([float(v) for v in lower])
        hi = np.asarray([float(v) for v in upper])
        if lo.shape != (3,) or hi.shape != (3,) or not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ValueError(f"{what} lower = {lower!r}, upper = {upper!r}; give three finite numbers each [m]")
        if np.any(hi <= lo) if strict else np.any(hi < lo):
            raise ValueError(f"{what} upper = {hi.tolist()} m must exceed lower = {lo.tolist()} m on every axis")
        for a in range(3):
            if not dom.periodic[a] and (lo[a] < dom.lower[a] or hi[a] > dom.upper[a]):
                raise ValueError(
                    f"{what} [{lo[a]!r}, {hi[a]!r}] m along {'xyz'[a]} leaves the domain [{dom.lower[a]!r}, {dom.upper[a]!r}] m"
                )
        dx = self.params.dx
        a0 = np.ceil((lo - self.origin) / dx - _EPS).astype(np.int64)
        a1 = np.floor((hi - self.origin) / dx + _EPS).astype(np.int64)
        I, J, K = np.meshgrid(*(np.arange(a0[a], a1[a] + 1) for a in range(3)), indexing="ij")
        idx = np.stack([I.ravel(), J.ravel(), K.ravel()], axis=1)
        idx, inside = self._wrap(idx)
        idx = idx[self._free(idx, inside)]
        if len(idx) == 0:
            raise ValueError(f"the {what} {lo.tolist()}..{hi.tolist()} m holds no free lattice point (all wall or empty)")
        return lo, hi, idx

    def add_source(
        self,
        lower: Sequence[float],
        upper: Sequence[float],
        *,
        rate_ul_s: float,
        duration: float,
        direction: Sequence[float] = (0.0, 0.0, -1.0),
        start_time: float = 0.0,
        fluid: int | str | None = None,
    ) -> Source:
        """An inflow of ``rate_ul_s`` [uL/s] from the free lattice points of the box [lower, upper]
        [m] (make it one lattice layer thick across ``direction``), for ``duration`` [s].

        The particles leave the sites along ``direction`` at |v| = Q / (sites dx^2), one layer
        every dx / |v|; the reserve (Q duration / dx^3 particles) is set aside now, so the step
        never allocates. |v| must stay below c / 10 (the EOS's Mach limit, model.md sec. 3).
        """
        p = self.params
        if not (math.isfinite(rate_ul_s) and rate_ul_s > 0):
            raise ValueError(f"rate_ul_s = {rate_ul_s!r} uL/s; it must be > 0")
        if not (math.isfinite(duration) and duration > 0):
            raise ValueError(f"duration = {duration!r} s; it must be > 0")
        d = np.asarray([float(c) for c in direction])
        if d.shape != (3,) or not np.all(np.isfinite(d)) or np.linalg.norm(d) == 0:
            raise ValueError(f"direction = {direction!r}; give a non-zero vector (x, y, z)")
        d = d / np.linalg.norm(d)
        _, _, idx = self._free_points_in_box(lower, upper, "source box", strict=False)
        ft = self._fluid(fluid)
        Q = rate_ul_s * 1e-9
        speed = Q / (len(idx) * p.dx**2)
        if speed > 0.1 * p.sound_speed:
            raise ValueError(
                f"rate {rate_ul_s!r} uL/s through {len(idx)} sites needs |v| = {speed:.3g} m/s, above c/10 = "
                f"{0.1 * p.sound_speed:.3g} m/s; use a larger source area or a lower rate"
            )
        src = Source(
            sites=self.positions(idx),
            velocity=tuple(speed * d),
            type=ft,
            capacity=int(math.ceil(Q * duration / p.dx**3)),
            period=p.dx / speed,
            start_time=start_time,
        )
        info = {
            "kind": "source",
            "rate_ul_s": rate_ul_s,
            "sites": len(idx),
            "speed_m_s": speed,
            "capacity": src.capacity,
            "start_time_s": start_time,
            "duration_s": duration,
            "type": p.types[ft].name,
        }
        self._sources.append((src, info))
        return src

    # -- result ---------------------------------------------------------------------------------

    def build(
        self,
        name: str,
        *,
        t_end: float,
        frames: int = 50,
        description: str = "",
        info: Mapping[str, Any] | None = None,
    ) -> Scene:
        """The :class:`Scene`: walls first (deduplicated: the first wall keeps a shared point),
        then the fluid bodies in order (the later body keeps a shared point).

        ``Scene.info`` holds: name, description, dx and h [m], the fluid (rho [kg/m^3], mu [Pa s],
        sigma target [N/m], capillary length [m]), target contact angles per solid [degrees],
        gravity |g| [m/s^2] and vector, inclination alpha [degrees], the walls, and the bodies
        (kind, counts, volume [uL], slice ``[start, stop)`` into the particle arrays, ...), plus
        ``info`` merged in.
        """
        p = self.params
        if not self._bodies and not self._sources:
            raise ValueError("the scene has no fluid; add a droplet, film, box or source")
        ps = ParticleSet()
        walls_out = []
        if self._walls:
            widx = np.concatenate([w[0] for w in self._walls])
            wtyp = np.concatenate([w[1] for w in self._walls])
            owner = np.concatenate([np.full(len(w[0]), n) for n, w in enumerate(self._walls)])
            _, first = np.unique(self._keys(widx), return_index=True)
            first.sort()
            widx, wtyp, owner = widx[first], wtyp[first], owner[first]
            for t in np.unique(wtyp).tolist():
                m = wtyp == t
                ps.add(self.positions(widx[m]), type=int(t))
            for n, w in enumerate(self._walls):
                walls_out.append({**w[2], "count": int((owner == n).sum())})
        # Later bodies keep shared lattice points.
        seen = np.zeros(0, dtype=np.int64)
        kept = [None] * len(self._bodies)
        for n in range(len(self._bodies) - 1, -1, -1):
            idx = self._bodies[n][0]
            keys = self._keys(idx)
            keep = ~np.isin(keys, seen)
            kept[n] = idx[keep]
            seen = np.concatenate([seen, keys[keep]])
        bodies_out = []
        for n, (_, ft, v, binfo) in enumerate(self._bodies):
            sl = ps.add(self.positions(kept[n]), type=ft, velocities=v)
            out = {**binfo, "type": p.types[ft].name, "count": sl.stop - sl.start, "slice": [sl.start, sl.stop]}
            if binfo["kind"] != "droplet":
                out["volume_ul"] = out["count"] * p.dx**3 * 1e9
            out["initial_velocity_m_s"] = v.tolist()
            bodies_out.append(out)
        sources_out = []
        for src, sinfo in self._sources:
            sl = ps.add_source(src)
            sources_out.append({**sinfo, "slice": [sl.start, sl.stop]})
        f = p.fluid_type_ids[0]
        fluid = p.types[f]
        sigma = target_surface_tension(p, f)
        g = math.sqrt(sum(c * c for c in p.gravity))
        scene_info = {
            "name": name,
            "description": description,
            "dx_m": p.dx,
            "h_m": p.h,
            "h_over_dx": p.h / p.dx,
            "fluid": {
                "name": fluid.name,
                "rho_kg_m3": fluid.density,
                "mu_pa_s": fluid.viscosity,
                "sigma_target_n_m": sigma,
                "capillary_length_m": math.sqrt(sigma / (fluid.density * g)) if g > 0 else math.inf,
            },
            "contact_angle_target_deg": target_contact_angles(p, f),
            "calibration": PROVISIONAL_NOTE,
            "gravity_m_s2": g,
            "gravity_vector_m_s2": list(p.gravity),
            "inclination_deg": inclination_angle(p),
            "sound_speed_m_s": p.sound_speed,
            "domain": {
                "lower_m": list(p.domain.lower),
                "upper_m": list(p.domain.upper),
                "periodic": list(p.domain.periodic),
            },
            "walls": walls_out,
            "bodies": bodies_out,
            "sources": sources_out,
            "fluid_volume_ul": sum(b["count"] for b in bodies_out) * p.dx**3 * 1e9,
        }
        if info:
            scene_info.update(dict(info))
        return Scene(name=name, params=p, particles=ps, info=scene_info, t_end=t_end, frames=frames)
