"""Measurements on simulation frames: pure numpy on :class:`~warpsph.particles.Snapshot` objects.

Everything here is a pure function of host arrays (a :class:`Snapshot`, or anything with its
attributes) and :class:`~warpsph.params.Parameters`; nothing touches the device or keeps state.
The quantities are those that the calibration and validation of ``shared/model.md`` sec. 8-9
need:

- neighbour search (cell lists by ``np.floor`` and sorting) and connected components;
- free-surface particles (number-density deficit, neighbour-centroid offset);
- the static contact angle of a sessile droplet (spherical-cap fit, or 2 atan(H / a)), the
  advancing and receding angles in the symmetry plane, and the droplet's footprint;
- the terminal velocity of a time series with plateau detection;
- the mechanical pressure in a probe (EOS plus pair-force virial);
- the l = 2 oscillation period of a free droplet and sigma from it;
- trailing films on the wall and their mass per unit length;
- Ca, Bo and Re of a run.

Conventions. Positions are [m], shape [N, 3]; masks are boolean [N] over all particles (fluid
and solid) of the snapshot. A wall is a :class:`WallPlane` (a point on the plane and its unit
normal pointing into the fluid). For a lattice wall the plane lies half a spacing above the
centres of the top solid layer (:func:`wall_plane_from_solids`): it is the boundary between the
volumes dx^3 that the solid and fluid particles stand for. Measurements in the wall plane use a
frame (xi along the flow direction, eta across it, zeta the height above the wall).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import product
from typing import Any, Iterator, Mapping, Sequence

import numpy as np

from .params import (
    Domain,
    InteractionProfile,
    KernelNormalisation,
    Parameters,
    _quintic_w_numpy,
    kernel_constant,
)

__all__ = [
    # neighbours
    "iter_neighbour_pairs",
    "neighbour_pairs",
    "connected_components",
    "cluster_link",
    "nearest_neighbour_distances",
    "kernel_number_density",
    # walls and droplet measures
    "WallPlane",
    "wall_plane_from_solids",
    "particle_masses",
    "fluid_mask",
    "centre_of_mass",
    "centre_of_mass_velocity",
    "DropletGeometry",
    "droplet_geometry",
    # free surface
    "deficit_layer_depth",
    "centroid_offset_layer_depth",
    "neighbour_centroid_offset",
    "free_surface_mask",
    # contact angles
    "SphereFit",
    "CircleFit",
    "fit_sphere",
    "fit_circle",
    "ContactAngle",
    "contact_angle_cap_fit",
    "contact_angle_height_radius",
    "DynamicContactAngles",
    "advancing_receding_angles",
    # time series
    "Plateau",
    "terminal_velocity",
    "plateau_samples",
    "l2_shape_measure",
    "OscillationFit",
    "oscillation_period",
    "l2_period",
    "sigma_from_l2_period",
    # pressure
    "COSINE_VIRIAL_CONSTANT",
    "pair_force_profile",
    "pair_virial_constant",
    "ProbePressure",
    "in_probe",
    "probe_pressure",
    # films
    "Film",
    "detect_film",
    # dimensionless numbers
    "capillary_number",
    "bond_number",
    "reynolds_number",
    "dimensionless_numbers",
]


# =============================================================================================
# small checks
# =============================================================================================


def _points(name: str, x) -> np.ndarray:
    a = np.asarray(x, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"{name} has shape {a.shape}; it must be [count, 3]")
    if not np.all(np.isfinite(a)):
        bad = int(np.argwhere(~np.isfinite(a))[0, 0])
        raise ValueError(f"{name}[{bad}] = {a[bad].tolist()} is not finite")
    return a


def _positive(name: str, value, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number > 0") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number > 0")
    return v


def _unit(name: str, v) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64).reshape(-1)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} = {v!r}; give three finite numbers (x, y, z)")
    norm = float(np.linalg.norm(a))
    if norm == 0.0:
        raise ValueError(f"{name} = {v!r} has zero length; give a direction")
    return a / norm


def _mask(name: str, mask, n: int) -> np.ndarray:
    m = np.asarray(mask)
    if m.dtype != bool:
        raise ValueError(f"{name} has dtype {m.dtype}; it must be a boolean mask over the {n} particles")
    if m.shape != (n,):
        raise ValueError(f"{name} has shape {m.shape}; it must be [{n}] (one flag per particle)")
    return m


# =============================================================================================
# neighbour search: cell lists by np.floor and sorting
# =============================================================================================


def _axis_offsets(periodic: bool, ncell: int, reach: int) -> tuple[int, ...]:
    # Along a periodic axis with fewer than 2 reach + 1 cells, offsets -reach..reach name some
    # cells twice; keep one offset per distinct cell.
    offs = range(-reach, reach + 1)
    if periodic and ncell < 2 * reach + 1:
        return tuple(sorted({o % ncell for o in offs}))
    return tuple(offs)


def iter_neighbour_pairs(
    points,
    cutoff: float,
    *,
    queries=None,
    domain: Domain | None = None,
    block: int = 32768,
    cells_per_cutoff: int = 2,
) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Yield, in chunks, every pair (query i, point j) closer than ``cutoff``.

    Points are binned into cubic cells of width cutoff / ``cells_per_cutoff`` (``np.floor``)
    and sorted by cell key (x, y, z order, z fastest). A query looks through the cells within
    ``cells_per_cutoff`` cells of its own; the cells of one (x, y) column are contiguous in the
    sorted order, so each column is one ``np.searchsorted`` range. Every candidate is then tested
    by distance. With two cells per cutoff a query sees 15.6 cutoff^3 of candidates instead of
    27 cutoff^3 for cells of one cutoff. About 3 s for 1e5 particles at h = 4 dx.

    Args:
        points: [N, 3] positions [m] searched.
        cutoff: Search radius [m]; pairs with |q_i - p_j| < cutoff are returned.
        queries: [M, 3] query positions [m]; ``None`` means the points themselves, and then the
            self pairs (i == j) are left out.
        domain: Periodic axes of this box wrap (minimum image); ``None``: no periodic axis.
        block: Queries per chunk (memory per chunk ~ block x candidates per query).
        cells_per_cutoff: Cells per cutoff length (1-4).

    Yields:
        (i, j, d): query indices [P], point indices [P], and d = q_i - p_j [m], shape [P, 3]
        (minimum image along periodic axes).
    """
    p = _points("points", points)
    cutoff = _positive("cutoff", cutoff, "m")
    if int(cells_per_cutoff) != cells_per_cutoff or not 1 <= cells_per_cutoff <= 4:
        raise ValueError(f"cells_per_cutoff = {cells_per_cutoff!r}; it must be an integer in 1..4")
    reach = int(cells_per_cutoff)
    self_query = queries is None
    q = p if self_query else _points("queries", queries)
    if len(p) == 0 or len(q) == 0:
        return
    periodic = np.zeros(3, dtype=bool) if domain is None else np.asarray(domain.periodic, dtype=bool)
    lower = np.minimum(p.min(axis=0), q.min(axis=0))
    upper = np.maximum(p.max(axis=0), q.max(axis=0))
    size = np.full(3, cutoff / reach)
    ncell = np.floor((upper - lower) / size).astype(np.int64) + 1
    length = np.zeros(3)
    if periodic.any():
        dl = np.asarray(domain.lower, dtype=np.float64)
        L = np.asarray(domain.size, dtype=np.float64)
        for a in np.flatnonzero(periodic):
            if 2.0 * cutoff > L[a]:
                raise ValueError(
                    f"cutoff = {cutoff!r} m is more than half the periodic length {L[a]!r} m of axis "
                    f"{'xyz'[a]}; the minimum image would be ambiguous"
                )
            length[a] = L[a]
            lower[a] = dl[a]
            ncell[a] = max(1, int(L[a] // size[a]))
            size[a] = L[a] / ncell[a]

    def cells(x):
        c = np.floor((x - lower) / size).astype(np.int64)
        for a in np.flatnonzero(periodic):
            c[:, a] %= ncell[a]
        return np.clip(c, 0, ncell - 1)

    # the column axis (contiguous ranges) must not wrap: take the last non-periodic axis
    free = [a for a in range(3) if not periodic[a]]
    col = free[-1] if free else None
    axes = [a for a in range(3) if a != col] + ([col] if col is not None else [])
    ncell_k = ncell[axes]

    def keys(c):
        return (c[:, 0] * ncell_k[1] + c[:, 1]) * ncell_k[2] + c[:, 2]

    cp = cells(p)[:, axes]
    key = keys(cp)
    order = np.argsort(key, kind="stable")
    skey = key[order]
    ps_axes = [np.ascontiguousarray(p[order, a]) for a in range(3)]
    cq = cp if self_query else cells(q)[:, axes]
    lateral = [a for a in axes if a != col] if col is not None else axes
    offsets = list(product(*(_axis_offsets(bool(periodic[a]), int(ncell[a]), reach) for a in lateral)))
    cut2 = cutoff * cutoff
    for b0 in range(0, len(q), block):
        qidx = np.arange(b0, min(b0 + block, len(q)))
        cqb = cq[qidx]
        qb = q[qidx]
        for off in offsets:
            nc = cqb.copy()
            valid = np.ones(len(qidx), dtype=bool)
            for k, a in enumerate(lateral):
                nc[:, k] += off[k]
                if periodic[a]:
                    nc[:, k] %= ncell[a]
                else:
                    valid &= (nc[:, k] >= 0) & (nc[:, k] < ncell[a])
            if col is not None:
                lo_c, hi_c = nc.copy(), nc.copy()
                lo_c[:, 2] = np.maximum(cqb[:, 2] - reach, 0)
                hi_c[:, 2] = np.minimum(cqb[:, 2] + reach, ncell_k[2] - 1)
                start = np.searchsorted(skey, keys(lo_c), side="left")
                stop = np.searchsorted(skey, keys(hi_c), side="right")
            else:
                k = keys(nc)
                start = np.searchsorted(skey, k, side="left")
                stop = np.searchsorted(skey, k, side="right")
            counts = np.where(valid, stop - start, 0)
            total = int(counts.sum())
            if total == 0:
                continue
            js = np.arange(total) + np.repeat(start - (np.cumsum(counts) - counts), counts)
            # per-axis 1-D repeats and gathers: much faster than gathering [K, 3] rows
            comp = []
            r2 = np.zeros(total)
            for a in range(3):
                da = np.repeat(qb[:, a], counts)
                da -= ps_axes[a][js]
                if periodic[a]:
                    da -= length[a] * np.rint(da / length[a])
                r2 += da * da
                comp.append(da)
            keep = np.flatnonzero(r2 < cut2)
            i = qidx[np.repeat(np.arange(len(qidx)), counts)[keep]]
            j = order[js[keep]]
            d = np.stack([c[keep] for c in comp], axis=1)
            if self_query:
                ns = i != j
                i, j, d = i[ns], j[ns], d[ns]
            if len(i):
                yield i, j, d


def neighbour_pairs(
    points,
    cutoff: float,
    *,
    queries=None,
    domain: Domain | None = None,
    half: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All pairs closer than ``cutoff``, concatenated (see :func:`iter_neighbour_pairs`).

    Args:
        half: With ``queries=None``, keep each unordered pair once (i < j).

    Returns:
        (i, j, d): indices [P], [P] and d = x_i - x_j [m], shape [P, 3], sorted by (i, j).
    """
    if half and queries is not None:
        raise ValueError("half=True needs queries=None (pairs among the points themselves)")
    chunks = list(iter_neighbour_pairs(points, cutoff, queries=queries, domain=domain))
    if not chunks:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((0, 3))
    i = np.concatenate([c[0] for c in chunks])
    j = np.concatenate([c[1] for c in chunks])
    d = np.concatenate([c[2] for c in chunks])
    if half:
        k = i < j
        i, j, d = i[k], j[k], d[k]
    s = np.lexsort((j, i))
    return i[s], j[s], d[s]


def connected_components(points, link: float, *, domain: Domain | None = None) -> np.ndarray:
    """Cluster labels of points joined by chains of links shorter than ``link`` [m].

    Returns:
        [N] int labels, 0 for the largest cluster, 1 for the next, ... (ties: lowest index first).
    """
    p = _points("points", points)
    n = len(p)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    i, j, _ = neighbour_pairs(p, link, domain=domain, half=True)
    parent = np.arange(n)
    while len(i):
        ri, rj = parent[i], parent[j]
        cross = ri != rj
        if not cross.any():
            break
        i, j, ri, rj = i[cross], j[cross], ri[cross], rj[cross]
        # hook the larger root under the smaller one, then compress every path to its root
        np.minimum.at(parent, np.maximum(ri, rj), np.minimum(ri, rj))
        while True:
            up = parent[parent]
            if np.array_equal(up, parent):
                break
            parent = up
    roots, inverse, counts = np.unique(parent, return_inverse=True, return_counts=True)
    rank = np.lexsort((roots, -counts))  # biggest first, then by lowest index
    label_of_root = np.empty(len(roots), dtype=np.int64)
    label_of_root[rank] = np.arange(len(roots))
    return label_of_root[inverse.reshape(-1)]


def cluster_link(params: Parameters) -> float:
    """The default link length [m] of the liquid's clusters (:func:`detect_film`): max(1.5 dx, 0.6 h).

    A relaxed liquid of this model is not a lattice: its particles gather in small clumps well inside dx of each
    other (:func:`nearest_neighbour_distances`), and the gaps between clumps exceed 1.5 dx. A 1 uL sessile droplet
    relaxed at h/dx = 4 (CPU, validation/REPORT.md) has a median nearest-neighbour distance of 0.54 dx and falls
    apart at a 1.5 dx link into two interpenetrating clusters of 610 and 390 particles; it is one cluster at 2 dx.
    At h/dx = 5 (0.48 dx) it holds 703 + 297 at 1.5 dx, and at 2 dx in three of five samples; it is one at 2.5 dx.
    0.6 h (2.4 dx at h/dx = 4, 3 dx at 5) leaves a margin over both; on the lattice, or at h/dx = 3 where the
    liquid clumps less, 1.5 dx joins it.
    """
    return max(1.5 * params.dx, 0.6 * params.h)


def nearest_neighbour_distances(snapshot, params: Parameters, *, mask=None, domain: Domain | None = None) -> np.ndarray:
    """Distance [m] from each selected fluid particle to its nearest selected fluid neighbour.

    A measure of the liquid's structure: dx everywhere on the start lattice; in a liquid whose particles pair up or
    clump, well below dx (see :func:`cluster_link`). inf for a particle with no neighbour within h.

    Args:
        mask: Restrict to these particles (default: all fluid particles).
        domain: Periodic box (default ``params.domain``).

    Returns:
        [M] distances [m], M the number of selected particles, in their order in the snapshot.
    """
    x = np.asarray(snapshot.positions, dtype=np.float64)[_select(snapshot, params, mask)]
    dom = _domain(params, domain)
    dist = np.full(len(x), np.inf)
    # a short search first (almost every particle has a neighbour within 1.5 dx), then h for the rest
    near = min(1.5 * params.dx, params.h)
    for i, _, d in iter_neighbour_pairs(x, near, domain=dom):  # self pairs are left out
        np.minimum.at(dist, i, np.sqrt(np.einsum("ij,ij->i", d, d)))
    rest = np.flatnonzero(~np.isfinite(dist))
    if rest.size and near < params.h:
        far = np.full(rest.size, np.inf)
        for i, j, d in iter_neighbour_pairs(x, params.h, queries=x[rest], domain=dom):
            keep = rest[i] != j
            np.minimum.at(far, i[keep], np.sqrt(np.einsum("ij,ij->i", d[keep], d[keep])))
        dist[rest] = far
    return dist


def kernel_number_density(
    positions,
    h: float,
    *,
    normalisation: KernelNormalisation = KernelNormalisation.EXACT,
    domain: Domain | None = None,
    queries=None,
) -> np.ndarray:
    """Summation number density n_i = sum_j W(r_ij, h), self included (model.md sec. 2) [m^-3].

    The same sum the engine does, for synthetic frames (lattice tests) and checks.

    Args:
        positions: [N, 3] all particles (fluid and solid) [m].
        h: Kernel support [m].
        queries: [M, 3] where to evaluate (default: at the particles, self term included).

    Returns:
        [N] (or [M]) number densities [m^-3].
    """
    h = _positive("h", h, "m")
    p = _points("positions", positions)
    a = kernel_constant(h, KernelNormalisation(normalisation))
    m = len(p) if queries is None else len(_points("queries", queries))
    n = np.zeros(m)
    for i, _, d in iter_neighbour_pairs(p, h, queries=queries, domain=domain):
        n += np.bincount(i, weights=_quintic_w_numpy(np.sqrt(np.einsum("ij,ij->i", d, d)), h, a), minlength=m)
    if queries is None:
        n += _quintic_w_numpy(np.zeros(1), h, a)[0]
    return n


# =============================================================================================
# walls, masses, centre of mass, footprint
# =============================================================================================


@dataclass(frozen=True)
class WallPlane:
    """A flat wall: a point on the plane [m] and the unit normal pointing into the fluid.

    For a lattice wall, put the plane half a spacing above the top solid centres (see
    :func:`wall_plane_from_solids`).
    """

    point: tuple[float, float, float]
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)

    def __post_init__(self):
        p = np.asarray(self.point, dtype=np.float64).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"WallPlane.point = {self.point!r}; give three finite numbers (x, y, z)")
        object.__setattr__(self, "point", tuple(float(v) for v in p))
        object.__setattr__(self, "normal", tuple(float(v) for v in _unit("WallPlane.normal", self.normal)))

    @classmethod
    def horizontal(cls, z_wall: float) -> "WallPlane":
        """The plane z = z_wall [m] with normal +z."""
        return cls((0.0, 0.0, float(z_wall)), (0.0, 0.0, 1.0))

    def height(self, positions) -> np.ndarray:
        """Signed distance above the plane [m], shape [N]."""
        return (np.asarray(positions, dtype=np.float64) - np.asarray(self.point)) @ np.asarray(self.normal)

    def frame(self, flow_direction=(1.0, 0.0, 0.0)) -> np.ndarray:
        """Rows e_xi (flow direction projected on the plane), e_eta = n x e_xi, n: shape [3, 3]."""
        n = np.asarray(self.normal)
        f = _unit("flow_direction", flow_direction)
        e1 = f - (f @ n) * n
        if np.linalg.norm(e1) < 1e-9:
            raise ValueError(
                f"flow_direction = {tuple(flow_direction)!r} is normal to the wall {self.normal!r}; "
                "give a direction in the wall plane"
            )
        e1 /= np.linalg.norm(e1)
        return np.stack([e1, np.cross(n, e1), n])

    def coordinates(self, positions, flow_direction=(1.0, 0.0, 0.0)) -> np.ndarray:
        """(xi, eta, zeta) of the points in the wall frame [m], shape [N, 3]."""
        return (np.asarray(positions, dtype=np.float64) - np.asarray(self.point)) @ self.frame(flow_direction).T


def _as_wall(wall, snapshot, params: Parameters) -> WallPlane:
    if wall is None:
        return wall_plane_from_solids(snapshot, params)
    if isinstance(wall, WallPlane):
        return wall
    try:
        return WallPlane.horizontal(float(wall))
    except (TypeError, ValueError):
        raise ValueError(f"wall = {wall!r}; give a WallPlane, a height z_wall [m], or None (from the solids)") from None


def wall_plane_from_solids(snapshot, params: Parameters, *, normal=(0.0, 0.0, 1.0)) -> WallPlane:
    """The plane of a flat lattice wall: top solid centres plus dx/2 along ``normal`` [m].

    Uses the solid particles (types that are :class:`~warpsph.params.SolidType`). For two walls
    (an aperture) pass the lower wall's particles only, or give the plane explicitly.
    """
    n = _unit("normal", normal)
    solid = np.isin(np.asarray(snapshot.types), params.solid_type_ids)
    if not solid.any():
        raise ValueError("the snapshot has no solid particles; give the wall plane explicitly (wall=z_wall)")
    x = np.asarray(snapshot.positions, dtype=np.float64)[solid]
    top = int(np.argmax(x @ n))
    return WallPlane(tuple(x[top] + 0.5 * params.dx * n), tuple(n))


def particle_masses(types, params: Parameters) -> np.ndarray:
    """m_i = rho0 / n0 of each particle's type [kg], shape [N]."""
    t = np.asarray(types)
    table = np.array([params.type_mass(k) for k in range(params.type_count)])
    if t.size and (t.min() < 0 or t.max() >= params.type_count):
        raise ValueError(f"types has values in [{t.min()}, {t.max()}]; valid type indices are 0..{params.type_count - 1}")
    return table[t]


def fluid_mask(snapshot, params: Parameters) -> np.ndarray:
    """True for fluid particles, shape [N].

    A particle type that ``params`` does not have (other than a source reserve's, -1 or ``type_count``) is a
    ValueError: the snapshot and the parameters are of different runs. (A snapshot with exactly one type more
    than ``params`` reads as reserves there, so that mismatch goes unseen.)
    """
    t = np.asarray(snapshot.types)
    bad = np.unique(t[(t < -1) | (t > params.type_count)])
    if bad.size:
        raise ValueError(f"the snapshot has particle types {bad.tolist()} and the parameters only types "
                         f"0-{params.type_count - 1}: are they of the same run?")
    return np.isin(t, params.fluid_type_ids)


def _domain(params: Parameters, domain):
    return params.domain if domain is None else domain


def _select(snapshot, params: Parameters, mask) -> np.ndarray:
    fl = fluid_mask(snapshot, params)
    if mask is not None:
        fl = fl & _mask("mask", mask, len(fl))
    if not fl.any():
        raise ValueError("no fluid particles selected (check mask and types)")
    _check_finite("positions", np.asarray(snapshot.positions)[fl])
    return fl


def _check_finite(name: str, rows: np.ndarray) -> None:
    """ValueError naming how many of the selected fluid particles have a non-finite ``name`` (a NaN would
    otherwise come out of every mean and fit as a NaN result, or as a misleading error further on)."""
    rows = np.asarray(rows, dtype=np.float64)
    if rows.size == 0:
        return
    bad = ~np.isfinite(rows.reshape(len(rows), -1)).all(axis=1)
    if bad.any():
        raise ValueError(f"{int(bad.sum())} of the {len(rows)} selected fluid particles have non-finite {name} "
                         "(a frame of a run that blew up?)")


def _periodic_mean(x: np.ndarray, w: np.ndarray, domain: Domain | None) -> np.ndarray:
    c = (w[:, None] * x).sum(axis=0) / w.sum()
    if domain is not None:
        for a in range(3):
            if domain.periodic[a]:
                # circular mean: right however the droplet straddles the periodic boundary
                L = domain.size[a]
                ang = 2.0 * math.pi * (x[:, a] - domain.lower[a]) / L
                s, co = (w * np.sin(ang)).sum(), (w * np.cos(ang)).sum()
                mean = math.atan2(s, co) % (2.0 * math.pi)
                c0 = domain.lower[a] + mean * L / (2.0 * math.pi)
                d = x[:, a] - c0
                d -= L * np.rint(d / L)
                c[a] = c0 + (w * d).sum() / w.sum()
    return c


def _unwrapped(x: np.ndarray, centre: np.ndarray, domain: Domain | None) -> np.ndarray:
    if domain is None:
        return x
    x = x.copy()
    for a in range(3):
        if domain.periodic[a]:
            L = domain.size[a]
            x[:, a] = centre[a] + (x[:, a] - centre[a]) - L * np.rint((x[:, a] - centre[a]) / L)
    return x


def centre_of_mass(snapshot, params: Parameters, *, mask=None, domain: Domain | None = None) -> np.ndarray:
    """Centre of mass of the (selected) fluid particles [m], shape [3].

    Along periodic axes of ``domain`` (default ``params.domain``) the circular mean is used, so
    a droplet crossing the boundary keeps a continuous centre.
    """
    sel = _select(snapshot, params, mask)
    x = np.asarray(snapshot.positions, dtype=np.float64)[sel]
    w = particle_masses(np.asarray(snapshot.types)[sel], params)
    return _periodic_mean(x, w, _domain(params, domain))


def centre_of_mass_velocity(snapshot, params: Parameters, *, mask=None) -> np.ndarray:
    """Mass-weighted mean velocity of the (selected) fluid particles [m/s], shape [3]."""
    sel = _select(snapshot, params, mask)
    v = np.asarray(snapshot.velocities, dtype=np.float64)[sel]
    _check_finite("velocities", v)
    w = particle_masses(np.asarray(snapshot.types)[sel], params)
    return (w[:, None] * v).sum(axis=0) / w.sum()


@dataclass(frozen=True)
class DropletGeometry:
    """Footprint and size of a droplet on a wall (lengths [m]).

    Attributes:
        centre_of_mass: [3] centre of mass [m] (world frame).
        height: H, highest fluid centre above the wall plus dx/2 [m].
        contact_length: Extent of the contact layer along the flow direction, plus dx [m].
        contact_width: Extent of the contact layer across the flow direction, plus dx [m].
        contact_radius: Area-equivalent radius sqrt(A / pi) of the contact layer, A = N_1 dx^2 [m].
        contact_count: N_1, fluid particles in the contact layer (zeta < dx).
        volume: Fluid volume N / n0 [m^3].
    """

    centre_of_mass: np.ndarray
    height: float
    contact_length: float
    contact_width: float
    contact_radius: float
    contact_count: int
    volume: float


def droplet_geometry(
    snapshot,
    params: Parameters,
    *,
    wall=None,
    flow_direction=(1.0, 0.0, 0.0),
    mask=None,
    domain: Domain | None = None,
) -> DropletGeometry:
    """Height, contact length and width (perpendicular to motion), contact radius, centre of mass.

    The contact layer is the fluid within one spacing of the wall plane (0 <= zeta < dx); each
    particle stands for a cube dx^3, so extents add dx and the wetted area is N_1 dx^2.

    Args:
        wall: :class:`WallPlane`, a height z_wall [m], or ``None`` (from the solids).
        flow_direction: Direction of motion (projected on the wall plane).
        mask: Restrict to these particles (e.g. the droplet body from :func:`detect_film`).
    """
    plane = _as_wall(wall, snapshot, params)
    sel = _select(snapshot, params, mask)
    dom = _domain(params, domain)
    com = centre_of_mass(snapshot, params, mask=sel, domain=dom)
    x = _unwrapped(np.asarray(snapshot.positions, dtype=np.float64)[sel], com, dom)
    c = plane.coordinates(x, flow_direction)
    dx = params.dx
    layer = (c[:, 2] >= 0.0) & (c[:, 2] < dx)
    n1 = int(layer.sum())
    if n1 == 0:
        length = width = radius = 0.0
    else:
        length = float(np.ptp(c[layer, 0]) + dx)
        width = float(np.ptp(c[layer, 1]) + dx)
        radius = math.sqrt(n1 * dx * dx / math.pi)
    return DropletGeometry(
        centre_of_mass=com,
        height=float(c[:, 2].max() + 0.5 * dx),
        contact_length=length,
        contact_width=width,
        contact_radius=radius,
        contact_count=n1,
        volume=float(sel.sum() / params.number_density0),
    )


# =============================================================================================
# free-surface particles
# =============================================================================================


def _half_space_fraction(h: float, samples: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    # f(d): share of the kernel inside the half-space z < d, for a particle a depth d below a
    # flat free surface: f = 1/2 + int_0^d W1(z) dz with the plane integral
    # W1(z) = 2 pi int_|z|^h W(r) r dr. The ratio does not depend on the kernel constant.
    r = np.linspace(0.0, h, samples)
    w = _quintic_w_numpy(r, h, kernel_constant(h))
    g = w * r
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(r))])
    w1 = 2.0 * math.pi * (cum[-1] - cum)  # at z = r
    f = 0.5 + np.concatenate([[0.0], np.cumsum(0.5 * (w1[1:] + w1[:-1]) * np.diff(r))])
    return r, f / f[-1]


def deficit_layer_depth(beta: float, h: float) -> float:
    """Depth below a flat free surface down to which n < beta n0 (continuum, half-space) [m].

    This is the thickness of the layer that the number-density criterion of
    :func:`free_surface_mask` marks: 0.295 h for beta = 0.9 (1.2 dx at h = 4 dx). A convex
    surface marks a slightly thicker layer (fewer neighbours outside than for a plane).

    Args:
        beta: Threshold n / n0 in (0.5, 1).
        h: Kernel support [m].
    """
    if not 0.5 < beta < 1.0:
        raise ValueError(f"beta = {beta!r}; the number-density threshold n/n0 must be in (0.5, 1)")
    h = _positive("h", h, "m")
    d, f = _half_space_fraction(h)
    return float(np.interp(beta, f, d))


def _centroid_offset_flat(d: np.ndarray, h: float) -> np.ndarray:
    # Uniform neighbours within h of a particle a depth d below a flat surface: the ball cut by
    # z < d. First moment -pi/4 (h^2 - d^2)^2, volume pi (h^2 d - d^3/3 + 2 h^3 / 3).
    d = np.clip(d, 0.0, h)
    return 0.25 * (h * h - d * d) ** 2 / (h * h * d - d**3 / 3.0 + 2.0 * h**3 / 3.0)


def centroid_offset_layer_depth(threshold: float, h: float) -> float:
    """Depth below a flat free surface down to which the neighbour centroid is offset by more
    than ``threshold * h`` (continuum, uniform neighbours within h) [m].

    The offset is 3 h / 8 at the surface and falls to 0 at depth h.

    Args:
        threshold: Offset threshold as a fraction of h, in (0, 3/8).
        h: Kernel support [m].
    """
    if not 0.0 < threshold < 0.375:
        raise ValueError(f"threshold = {threshold!r}; the centroid offset threshold (in units of h) must be in (0, 0.375)")
    h = _positive("h", h, "m")
    d = np.linspace(0.0, h, 4001)
    off = _centroid_offset_flat(d, h) / h  # decreasing in d
    return float(np.interp(threshold, off[::-1], d[::-1]))


def neighbour_centroid_offset(
    positions,
    h: float,
    *,
    queries: np.ndarray | None = None,
    domain: Domain | None = None,
) -> np.ndarray:
    """|x_i - mean of x_j over neighbours r_ij < h| [m], shape [N] (0 where i has no neighbour).

    Args:
        positions: [N, 3] all particles, fluid and solid [m] (a wall fills in what a fluid
            particle next to it misses, so it is not marked as surface).
        queries: Boolean [N]: evaluate only these particles (others get NaN).
    """
    p = _points("positions", positions)
    n = len(p)
    qmask = np.ones(n, dtype=bool) if queries is None else _mask("queries", queries, n)
    qidx = np.flatnonzero(qmask)
    s = np.zeros((len(qidx), 3))
    cnt = np.zeros(len(qidx))
    for i, j, d in iter_neighbour_pairs(p, h, queries=p[qidx], domain=domain):
        self_pair = qidx[i] == j
        i, d = i[~self_pair], d[~self_pair]
        cnt += np.bincount(i, minlength=len(qidx))
        for a in range(3):
            s[:, a] += np.bincount(i, weights=d[:, a], minlength=len(qidx))
    out = np.full(n, np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        off = np.linalg.norm(s, axis=1) / cnt
    out[qidx] = np.where(cnt > 0, off, 0.0)
    return out


def free_surface_mask(
    snapshot,
    params: Parameters,
    *,
    method: str = "centroid",
    beta: float = 0.9,
    centroid_threshold: float = 0.22,
    number_density: np.ndarray | None = None,
    domain: Domain | None = None,
) -> np.ndarray:
    """Fluid particles at the free surface, shape [N] (solids are never marked).

    Criteria:

    - ``"number_density"``: n_i < beta n0 with n the summation density over fluid and solid
      neighbours (model.md sec. 2), n0 = ``params.number_density0``. Marks the layer of depth
      :func:`deficit_layer_depth` below a flat surface (0.295 h at beta = 0.9). Cheap: it uses
      the snapshot's n.
    - ``"centroid"``: |x_i - <x_j>| > centroid_threshold * h, the mean over all neighbours
      within h (fluid and solid). Marks the layer of depth :func:`centroid_offset_layer_depth`
      (0.29 h at the default 0.22, chosen to match beta = 0.9). Independent of the density, so
      it also works where the bulk is compressed or the snapshot holds no n.
    - ``"either"`` / ``"both"``: union / intersection of the two.

    The default is the centroid criterion: after a relaxation the surface layer of a droplet is
    compressed to n/n0 >= 0.97 (measured on sessile droplets at h = 3 dx), so the density
    criterion finds no surface at all there.

    Args:
        number_density: [N] n [m^-3] to use instead of ``snapshot.number_density``.
        domain: Periodic box (default ``params.domain``), for the centroid criterion.
    """
    methods = ("number_density", "centroid", "either", "both")
    if method not in methods:
        raise ValueError(f"method = {method!r}; choose one of {methods}")
    fl = fluid_mask(snapshot, params)
    n_part = len(fl)
    marks = []
    if method in ("number_density", "either", "both"):
        if not 0.0 < beta < 1.0:
            raise ValueError(f"beta = {beta!r}; the threshold n/n0 must be in (0, 1)")
        n = np.asarray(snapshot.number_density if number_density is None else number_density, dtype=np.float64)
        if n.shape != (n_part,):
            raise ValueError(f"number_density has shape {n.shape}; it must be [{n_part}]")
        if fl.any() and not np.all(n[fl] > 0.0):
            bad = int(np.flatnonzero(fl & ~(n > 0.0))[0])
            raise ValueError(
                f"number_density[{bad}] = {n[bad]!r} m^-3 for a fluid particle; the snapshot holds no "
                "summation density (compute it with kernel_number_density)"
            )
        marks.append(fl & (n < beta * params.number_density0))
    if method in ("centroid", "either", "both"):
        if not 0.0 < centroid_threshold < 0.375:
            raise ValueError(f"centroid_threshold = {centroid_threshold!r}; it must be in (0, 0.375) (units of h)")
        off = neighbour_centroid_offset(snapshot.positions, params.h, queries=fl, domain=_domain(params, domain))
        marks.append(fl & (np.nan_to_num(off) > centroid_threshold * params.h))
    if method == "both":
        return marks[0] & marks[1]
    if method == "either":
        return marks[0] | marks[1]
    return marks[0]


# =============================================================================================
# sphere and circle fits, contact angles
# =============================================================================================


@dataclass(frozen=True)
class SphereFit:
    """Algebraic least-squares sphere (or circle) fit.

    Attributes:
        centre: [D] centre [m].
        radius: Radius [m].
        rms_residual: sqrt(mean (|x - c| - R)^2) [m], the geometric misfit.
        parameters: [D + 1] fitted (c, k) with |x|^2 = 2 c.x + k, k = R^2 - |c|^2 (in the
            frame centred on ``origin``).
        covariance: [D + 1, D + 1] covariance of ``parameters``.
        origin: [D] the point mean the fit was centred on [m].
        count: Points used.
    """

    centre: np.ndarray
    radius: float
    rms_residual: float
    parameters: np.ndarray
    covariance: np.ndarray
    origin: np.ndarray
    count: int


CircleFit = SphereFit


def _algebraic_fit(x: np.ndarray) -> SphereFit:
    dim = x.shape[1]
    m = len(x)
    if m < dim + 2:
        raise ValueError(f"{m} points cannot fit a {'sphere' if dim == 3 else 'circle'}; need at least {dim + 2}")
    origin = x.mean(axis=0)
    y = x - origin
    A = np.hstack([2.0 * y, np.ones((m, 1))])
    b = np.einsum("ij,ij->i", y, y)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    c = sol[:dim]
    r2 = sol[dim] + c @ c
    if not r2 > 0.0:
        raise ValueError("the points do not lie on a sphere/circle (fitted R^2 <= 0); check the selection")
    resid = b - A @ sol
    dof = max(m - (dim + 1), 1)
    cov = (resid @ resid / dof) * np.linalg.pinv(A.T @ A)
    radius = math.sqrt(r2)
    geo = np.linalg.norm(y - c, axis=1) - radius
    return SphereFit(c + origin, radius, float(np.sqrt(np.mean(geo**2))), sol, cov, origin, m)


def _geometric_refine(x: np.ndarray, fit: SphereFit, iterations: int = 50) -> SphereFit:
    # Gauss-Newton on the geometric residuals |x - c| - R, started from the algebraic fit: the
    # algebraic (Kasa) fit shrinks the circle of a short, noisy arc.
    dim = x.shape[1]
    c, R = fit.centre.copy(), fit.radius
    for _ in range(iterations):
        d = x - c
        dist = np.linalg.norm(d, axis=1)
        dist = np.where(dist > 0.0, dist, 1e-300)
        J = np.hstack([-d / dist[:, None], -np.ones((len(x), 1))])
        res = dist - R
        step, *_ = np.linalg.lstsq(J, -res, rcond=None)
        c, R = c + step[:dim], R + step[dim]
        if np.all(np.abs(step) <= 1e-12 * max(R, 1e-300)):
            break
    d = x - c
    dist = np.linalg.norm(d, axis=1)
    J = np.hstack([-d / dist[:, None], -np.ones((len(x), 1))])
    res = dist - R
    cov_cr = (res @ res / max(len(x) - dim - 1, 1)) * np.linalg.pinv(J.T @ J)
    # express in the (c - origin, k = R^2 - |c - origin|^2) parameters of SphereFit
    y = c - fit.origin
    T = np.zeros((dim + 1, dim + 1))
    T[:dim, :dim] = np.eye(dim)
    T[dim, :dim] = -2.0 * y
    T[dim, dim] = 2.0 * R
    params_ = np.concatenate([y, [R * R - y @ y]])
    return SphereFit(c, float(abs(R)), float(np.sqrt(np.mean(res**2))), params_, T @ cov_cr @ T.T, fit.origin, len(x))


def fit_sphere(points) -> SphereFit:
    """Algebraic least-squares sphere through [M, 3] points [m]: |x|^2 = 2 c.x + (R^2 - |c|^2).

    Linear in (c, k), so no start value or iteration; the points are centred first for
    conditioning. The covariance is sigma^2 (A^T A)^-1 with sigma^2 the mean square algebraic
    residual: a statistical error that ignores the (correlated) lattice roughness.
    """
    return _algebraic_fit(_points("points", points))


def fit_circle(points, *, geometric: bool = True) -> CircleFit:
    """Least-squares circle through [M, 2] points [m].

    The algebraic fit of :func:`fit_sphere`, then (``geometric``, default) Gauss-Newton on the
    geometric distances |x - c| - R: on a short arc with lattice noise the algebraic fit alone
    is biased to small circles, which tilts the angle at the arc's end by several degrees.
    """
    x = np.asarray(points, dtype=np.float64)
    if x.ndim != 2 or x.shape[1] != 2:
        raise ValueError(f"points has shape {x.shape}; it must be [count, 2]")
    fit = _algebraic_fit(x)
    return _geometric_refine(x, fit) if geometric else fit


def _cap_angle(height_of_centre: float, radius: float) -> float:
    # liquid inside the sphere, wall at zeta = 0: cos theta = -zeta_c / R
    return math.degrees(math.acos(max(-1.0, min(1.0, -height_of_centre / radius))))


def _angle_and_error(fit: SphereFit, centre_height, radius_offset: float) -> tuple[float, float]:
    # theta(p) with p the algebraic parameters; the error is linear propagation of their covariance
    dim = len(fit.centre)

    def theta(p):
        c = p[:dim] + fit.origin
        return _cap_angle(centre_height(c), math.sqrt(max(p[dim] + p[:dim] @ p[:dim], 0.0)) + radius_offset)

    p0 = fit.parameters
    t0 = theta(p0)
    g = np.zeros_like(p0)
    step = np.sqrt(np.maximum(np.diag(fit.covariance), 0.0)) * 1e-2 + 1e-12 * (1.0 + np.abs(p0))
    for k in range(len(p0)):
        e = np.zeros_like(p0)
        e[k] = step[k]
        g[k] = (theta(p0 + e) - theta(p0 - e)) / (2.0 * step[k])
    return t0, float(math.sqrt(max(g @ fit.covariance @ g, 0.0)))


@dataclass(frozen=True)
class ContactAngle:
    """A measured contact angle.

    Attributes:
        theta: Contact angle through the liquid [degrees].
        error: 1-sigma statistical error of the fit [degrees] (lattice bias not included).
        method: ``"cap_fit"`` or ``"height_radius"``.
        radius: Radius of the fitted sphere, offset included [m] (cap fit), else nan.
        centre: [3] fitted sphere centre [m] (cap fit), else nan.
        rms_residual: Geometric rms misfit of the surface particles [m] (cap fit), else nan.
        height: Cap height H [m].
        contact_radius: Contact radius a [m] (cap fit: sqrt(R^2 - zeta_c^2)).
        count: Particles used.
    """

    theta: float
    error: float
    method: str
    radius: float
    centre: np.ndarray
    rms_residual: float
    height: float
    contact_radius: float
    count: int


def contact_angle_cap_fit(
    snapshot,
    params: Parameters,
    *,
    wall=None,
    surface: np.ndarray | None = None,
    mask=None,
    exclude_height: float | None = None,
    radius_offset: float | None = None,
    domain: Domain | None = None,
) -> ContactAngle:
    """Static contact angle by a spherical-cap fit to the free-surface particles above the wall.

    The sphere |x - c| = R is fitted (algebraic least squares, :func:`fit_sphere`) to the
    free-surface fluid particles higher than ``exclude_height`` above the wall plane; the contact
    angle through the liquid follows from the height zeta_c of the centre above the plane:

        cos theta = -zeta_c / (R + radius_offset)

    The marked surface particles fill a layer of depth d below the liquid's surface
    (:func:`deficit_layer_depth`), so their sphere is smaller than the droplet by about d / 2;
    ``radius_offset`` adds that back. On lattice caps of equivalent radius 10-12 dx (h = 3-5 dx,
    several lattice phases) this leaves |theta error| <= 1.6 degrees over 30-150 degrees (3
    degrees for 8 dx at h = 5 dx); without it the error grows to 8 degrees at 150 degrees,
    where cos theta = -zeta_c / R is most sensitive to R.

    Args:
        wall: :class:`WallPlane`, a height z_wall [m], or ``None`` (from the solids).
        surface: Boolean [N] free-surface mask; default :func:`free_surface_mask` (centroid criterion,
            beta = 0.9). With another mask, pass its layer depth / 2 as ``radius_offset``.
        mask: Restrict to these particles (e.g. the droplet body, without films or satellites).
        exclude_height: Leave out particles lower than this above the plane [m]; default dx,
            which drops the contact layer whose shape the wall force distorts.
        radius_offset: See above [m]; default deficit_layer_depth(0.9, h) / 2 = 0.148 h.
    """
    plane = _as_wall(wall, snapshot, params)
    sel = _select(snapshot, params, mask)
    if surface is None:
        surface = free_surface_mask(snapshot, params)
    surf = sel & _mask("surface", surface, len(sel))
    dx = params.dx
    exclude = dx if exclude_height is None else float(exclude_height)
    offset = 0.5 * deficit_layer_depth(0.9, params.h) if radius_offset is None else float(radius_offset)
    dom = _domain(params, domain)
    com = centre_of_mass(snapshot, params, mask=sel, domain=dom)
    x_all = _unwrapped(np.asarray(snapshot.positions, dtype=np.float64)[sel], com, dom)
    x_s = _unwrapped(np.asarray(snapshot.positions, dtype=np.float64)[surf], com, dom)
    zeta = plane.height(x_s)
    pts = x_s[zeta > exclude]
    if len(pts) < 5:
        raise ValueError(
            f"only {len(pts)} free-surface particles lie above exclude_height = {exclude!r} m; "
            "the droplet is too small or too flat for a cap fit"
        )
    fit = fit_sphere(pts)
    theta, err = _angle_and_error(fit, lambda c: float(plane.height(c[None, :])[0]), offset)
    R = fit.radius + offset
    zc = float(plane.height(fit.centre[None, :])[0])
    return ContactAngle(
        theta=theta,
        error=err,
        method="cap_fit",
        radius=R,
        centre=fit.centre,
        rms_residual=fit.rms_residual,
        height=float(plane.height(x_all).max() + 0.5 * dx),
        contact_radius=math.sqrt(max(R * R - zc * zc, 0.0)),
        count=len(pts),
    )


def contact_angle_height_radius(
    snapshot,
    params: Parameters,
    *,
    wall=None,
    mask=None,
    extrapolate: bool = True,
    domain: Domain | None = None,
) -> ContactAngle:
    """Contact angle theta = 2 atan(H / a) of a spherical cap of height H and contact radius a.

    H is the highest fluid centre above the plane plus dx/2. a is the area-equivalent radius
    sqrt(N_k dx^2 / pi) of a layer of N_k particles: of the contact layer (0 <= zeta < dx), or,
    with ``extrapolate`` (default), extrapolated linearly to zeta = 0 from the first two layers,
    a = a_1 - (a_2 - a_1) / 2, which removes most of the bias of measuring a half a spacing above
    the wall (for theta = 150 degrees that layer is 10 % wider than the contact circle).

    The error is that of H and a being known to +-dx/2 each, propagated.
    """
    plane = _as_wall(wall, snapshot, params)
    sel = _select(snapshot, params, mask)
    dom = _domain(params, domain)
    com = centre_of_mass(snapshot, params, mask=sel, domain=dom)
    x = _unwrapped(np.asarray(snapshot.positions, dtype=np.float64)[sel], com, dom)
    zeta = plane.height(x)
    dx = params.dx
    n1 = int(np.count_nonzero((zeta >= 0.0) & (zeta < dx)))
    if n1 == 0:
        raise ValueError("no fluid particle within one spacing of the wall plane; is the droplet on the wall?")
    a1 = math.sqrt(n1 * dx * dx / math.pi)
    a = a1
    if extrapolate:
        n2 = int(np.count_nonzero((zeta >= dx) & (zeta < 2.0 * dx)))
        if n2 > 0:
            a = max(a1 - 0.5 * (math.sqrt(n2 * dx * dx / math.pi) - a1), 0.5 * dx)
    H = float(zeta.max() + 0.5 * dx)
    theta = 2.0 * math.degrees(math.atan2(H, a))
    # d theta = 2 (a dH - H da) / (a^2 + H^2), dH, da ~ dx/2 independent
    err = math.degrees(2.0 * math.hypot(a, H) * 0.5 * dx / (a * a + H * H))
    nan3 = np.full(3, np.nan)
    return ContactAngle(theta, err, "height_radius", math.nan, nan3, math.nan, H, a, int(sel.sum()))


@dataclass(frozen=True)
class DynamicContactAngles:
    """Front (advancing) and rear (receding) contact angles in the symmetry plane [degrees].

    Attributes:
        advancing, receding: Angles through the liquid at the front / rear contact point [deg].
        advancing_error, receding_error: 1-sigma fit errors [deg].
        front, rear: Contact-point positions xi along the flow direction [m] (wall frame, from
            the local fit; the frame's origin is the wall plane's point).
        front_count, rear_count: Surface particles in each local fit.
        method: ``"circle"`` or ``"line"``.
    """

    advancing: float
    receding: float
    advancing_error: float
    receding_error: float
    front: float
    rear: float
    front_count: int
    rear_count: int
    method: str


def _local_angle(xz: np.ndarray, side: int, method: str) -> tuple[float, float, float]:
    # side = +1 front (liquid at smaller xi), -1 rear (liquid at larger xi)
    if method == "circle":
        fit = fit_circle(xz)
        theta, err = _angle_and_error(fit, lambda c: float(c[1]), 0.0)
        zc = fit.centre[1]
        half = math.sqrt(max(fit.radius**2 - zc * zc, 0.0))
        return theta, err, float(fit.centre[0] + side * half)
    # line xi = x0 + b zeta; the upward tangent (b, 1) against the wall direction into the
    # liquid (-side, 0): cos theta = -side b / sqrt(1 + b^2)
    z = xz[:, 1]
    A = np.stack([np.ones_like(z), z], axis=1)
    sol, *_ = np.linalg.lstsq(A, xz[:, 0], rcond=None)
    resid = xz[:, 0] - A @ sol
    cov = (resid @ resid / max(len(z) - 2, 1)) * np.linalg.pinv(A.T @ A)
    b = sol[1]
    theta = math.degrees(math.acos(-side * b / math.sqrt(1.0 + b * b)))
    err = math.degrees(math.sqrt(cov[1, 1]) / (1.0 + b * b))
    return theta, err, float(sol[0])


def _slab_profile(xi: np.ndarray, zeta: np.ndarray, side: int, xi_mid: float, xi_ref: float, dx: float) -> np.ndarray:
    # Outline of one side of a droplet's cross-section from the particles of a slab: per layer
    # of height dx the outermost particle (shifted dx/2 outward), per column of width dx the
    # highest one (shifted dx/2 up). Each is one sample of the surface of the particle volumes;
    # this removes the staircase band that the marked surface particles form on a lattice.
    # Only particles more than dx beyond the split xi_mid count, so the other side's columns
    # never leak in. Column edges lie half a spacing from the particle at xi_ref (and layer
    # edges at multiples of dx above the wall plane), so lattice particles never sit on an edge.
    pts = []
    s = side * (xi - xi_mid)
    on_side = s > dx
    layer = np.floor(zeta / dx).astype(np.int64)
    for k in np.unique(layer[on_side & (zeta >= 0.0)]):
        m = on_side & (layer == k)
        i = np.flatnonzero(m)[np.argmax(s[m])]
        pts.append((xi[i] + 0.5 * side * dx, zeta[i]))
    col = np.floor((xi - xi_ref) / dx + 0.5).astype(np.int64)
    # a column the cut splits (some of its particles within dx of the split) is left out: its highest particle
    # on this side can lie deep inside the droplet (its top is on the other side of the cut), a point far off
    # the surface that pulls the circle fit (a sessile droplet at rest read 131 deg on one side, 87 on the other)
    split = np.unique(col[~on_side])
    for k in np.setdiff1d(np.unique(col[on_side]), split):
        m = on_side & (col == k)
        i = np.flatnonzero(m)[np.argmax(zeta[m])]
        pts.append((xi[i], zeta[i] + 0.5 * dx))
    return np.unique(np.round(np.asarray(pts) / (1e-6 * dx)), axis=0) * (1e-6 * dx) if pts else np.zeros((0, 2))


def advancing_receding_angles(
    snapshot,
    params: Parameters,
    *,
    wall=None,
    flow_direction=(1.0, 0.0, 0.0),
    mask=None,
    slab_half_width: float | None = None,
    fit_radius: float | None = None,
    exclude_height: float | None = None,
    method: str = "circle",
    domain: Domain | None = None,
) -> DynamicContactAngles:
    """Advancing (front) and receding (rear) contact angles in the droplet's symmetry plane.

    Takes the fluid particles in the slab |eta - eta_0| < slab_half_width (eta_0 that of the
    particle nearest the centre of mass; the plane spanned by the flow direction and the wall
    normal) and extracts the
    outline of each half of the cross-section (per layer of height dx the outermost particle
    + dx/2, per column of width dx the highest + dx/2; one outline per row of width dx, pooled).
    The halves meet at the middle of the contact length in the slab (a gap of dx is left out).
    The contact point of each side is the outermost point of the contact layer; the outline
    points of that half within ``fit_radius`` of it and higher than ``exclude_height`` are
    fitted:

    - ``"circle"`` (default): a circle, liquid inside; cos theta = -zeta_c / rho where it
      crosses the wall;
    - ``"line"``: a line xi = xi_0 + b zeta; the angle between it and the wall. This is a
      secant angle, biased towards 90 degrees by the curvature over the fitted height; use a
      small ``fit_radius`` with it.

    Args:
        wall: :class:`WallPlane`, a height z_wall [m], or ``None`` (from the solids).
        flow_direction: Direction of motion; its front is the advancing side.
        mask: Restrict to these particles (e.g. the droplet body).
        slab_half_width: Half thickness of the symmetry slab [m]; default 1.5 dx.
        fit_radius: Radius around each contact point [m]; default: the whole half-outline
            (a local fit over a short arc is ill-conditioned on a lattice: the outline is a
            staircase of +-dx/2).
        exclude_height: Default dx (drops the contact layer).
    """
    if method not in ("circle", "line"):
        raise ValueError(f"method = {method!r}; choose 'circle' or 'line'")
    plane = _as_wall(wall, snapshot, params)
    sel = _select(snapshot, params, mask)
    dx = params.dx
    half = 1.5 * dx if slab_half_width is None else _positive("slab_half_width", slab_half_width, "m")
    rfit = math.inf if fit_radius is None else _positive("fit_radius", fit_radius, "m")
    exclude = dx if exclude_height is None else float(exclude_height)
    dom = _domain(params, domain)
    com = centre_of_mass(snapshot, params, mask=sel, domain=dom)
    x = _unwrapped(np.asarray(snapshot.positions, dtype=np.float64)[sel], com, dom)
    c = plane.coordinates(x, flow_direction)
    com_c = plane.coordinates(com[None, :], flow_direction)[0]
    # the slab and its rows are centred on the particle nearest the centre of mass, so slab
    # and row edges fall half a spacing between lattice rows
    ref = int(np.argmin(np.hypot(c[:, 0] - com_c[0], c[:, 1] - com_c[1])))
    eta0 = c[ref, 1]
    slab = np.abs(c[:, 1] - eta0) < half
    contact = slab & (c[:, 2] >= 0.0) & (c[:, 2] < dx)
    if not contact.any():
        raise ValueError("no fluid particle of the symmetry slab touches the wall; is the droplet on the wall?")
    out = {}
    row = np.floor((c[:, 1] - eta0) / dx + 0.5).astype(np.int64)
    xi_mid = 0.5 * (c[contact, 0].max() + c[contact, 0].min())
    for side, name in ((1, "front"), (-1, "rear")):
        # one outline per row of the slab (rows of width dx): their staircases are out of phase,
        # so pooling them averages the lattice noise
        prof = np.concatenate(
            [_slab_profile(c[slab & (row == k), 0], c[slab & (row == k), 2], side, xi_mid, c[ref, 0], dx) for k in np.unique(row[slab])]
        )
        edge = c[contact, 0].max() if side == 1 else c[contact, 0].min()
        xi0 = edge + 0.5 * side * dx
        near = (prof[:, 1] > exclude) & (np.hypot(prof[:, 0] - xi0, prof[:, 1]) < rfit)
        pts = prof[near]
        if len(pts) < 4:
            raise ValueError(
                f"only {len(pts)} outline points near the {name} contact point (fit_radius = {rfit!r} m); "
                "widen fit_radius or slab_half_width"
            )
        out[name] = _local_angle(pts, side, method) + (len(pts),)
    return DynamicContactAngles(
        advancing=out["front"][0],
        receding=out["rear"][0],
        advancing_error=out["front"][1],
        receding_error=out["rear"][1],
        front=out["front"][2],
        rear=out["rear"][2],
        front_count=out["front"][3],
        rear_count=out["rear"][3],
        method=method,
    )


# =============================================================================================
# time series: terminal velocity, oscillation
# =============================================================================================


def _series(times, values) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    if t.shape != v.shape:
        raise ValueError(f"times has {t.size} entries and values {v.size}; they must match")
    if t.size < 8:
        raise ValueError(f"the series has {t.size} samples; at least 8 are needed")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise ValueError("the series contains non-finite values")
    if np.any(np.diff(t) <= 0.0):
        k = int(np.flatnonzero(np.diff(t) <= 0.0)[0])
        raise ValueError(f"times must increase strictly; times[{k + 1}] = {t[k + 1]!r} s follows {t[k]!r} s")
    return t, v


@dataclass(frozen=True)
class Plateau:
    """Terminal value of a time series.

    Attributes:
        value: Mean over the last window [units of the series].
        reached: True when the last window is flat and agrees with the window before it,
            both within ``rel_tol`` of |value|.
        spread: Standard deviation about the linear trend in the last window.
        drift: Linear change over the last window (slope times its length).
        window_start: Time the last window starts [s].
        asymptote: U_inf of the least-squares fit U = U_inf - A exp(-t / tau) to the whole
            series (nan if it failed); the estimate when no plateau was reached.
        tau: Relaxation time of that fit [s].
    """

    value: float
    reached: bool
    spread: float
    drift: float
    window_start: float
    asymptote: float
    tau: float


def _exponential_approach(t: np.ndarray, v: np.ndarray) -> tuple[float, float]:
    # U = U_inf - A exp(-(t - t0)/tau): linear in (U_inf, A) for given tau; golden section in log tau
    t0 = t[0]
    span = t[-1] - t0

    def solve(logtau):
        e = np.exp(-(t - t0) / math.exp(logtau))
        M = np.stack([np.ones_like(t), -e], axis=1)
        sol, *_ = np.linalg.lstsq(M, v, rcond=None)
        r = v - M @ sol
        return r @ r, sol[0]

    grid = np.linspace(math.log(span * 1e-3), math.log(span * 10.0), 60)
    costs = [solve(g)[0] for g in grid]
    k = int(np.argmin(costs))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    gr = (math.sqrt(5.0) - 1.0) / 2.0
    a, b = lo, hi
    for _ in range(80):
        c1, c2 = b - gr * (b - a), a + gr * (b - a)
        if solve(c1)[0] < solve(c2)[0]:
            b = c2
        else:
            a = c1
    lt = 0.5 * (a + b)
    return float(solve(lt)[1]), math.exp(lt)


def plateau_samples(window: float = 0.2) -> int:
    """The fewest evenly spaced samples with which :func:`terminal_velocity` surely judges a plateau: its last
    ``window`` fraction of the time span and the window before it must hold 3 samples each (14 for 0.2; a sample
    on a window's edge counts to it). Every larger count suffices too."""
    if not 0.0 < window <= 0.5:
        raise ValueError(f"window = {window!r}; the plateau window must be a fraction in (0, 0.5]")
    n = 8  # _series' least
    while True:
        d = np.arange(n)[::-1] / (n - 1)  # distance from the end, as a fraction of the span
        last = d <= window * (1.0 + 1e-12)
        prev = (d <= 2.0 * window * (1.0 + 1e-12)) & ~last
        if last.sum() >= 3 and prev.sum() >= 3:
            return n
        n += 1


def terminal_velocity(times, velocities, *, window: float = 0.2, rel_tol: float = 0.02) -> Plateau:
    """Terminal (plateau) value of a velocity series, e.g. the centre-of-mass speed of a droplet.

    The last ``window`` fraction of the time span is the candidate plateau. It counts as reached
    when (a) its linear drift and (b) the change of its mean from the window before are both
    within ``rel_tol * |mean|`` (and the mean is not zero). An exponential approach
    U_inf (1 - exp(-t / tau)) passes once the run lasts about ln(1 / rel_tol) / (1 - window)
    relaxation times (4.9 tau for the defaults); the asymptote of an exponential fit to the
    whole series is returned either way, as the estimate for runs that stop short of it.

    Args:
        times: [T] times [s], strictly increasing.
        velocities: [T] values [m/s] (any unit works).
        window: Fraction of the time span in (0, 0.5].
        rel_tol: Relative flatness tolerance in (0, 1).
    """
    t, v = _series(times, velocities)
    if not 0.0 < window <= 0.5:
        raise ValueError(f"window = {window!r}; the plateau window must be a fraction in (0, 0.5]")
    if not 0.0 < rel_tol < 1.0:
        raise ValueError(f"rel_tol = {rel_tol!r}; it must be in (0, 1)")
    span = t[-1] - t[0]
    w0 = t[-1] - window * span
    edge = 1e-9 * span  # a sample on a window's edge belongs to the window, whatever the round-off
    last = t >= w0 - edge
    prev = (t >= w0 - window * span - edge) & ~last
    if last.sum() < 3 or prev.sum() < 3:
        raise ValueError(f"{t.size} samples: window = {window!r} leaves {int(last.sum())} in the last window and "
                         f"{int(prev.sum())} in the one before, and each needs 3 (evenly spaced, take at least "
                         f"{plateau_samples(window)}; or a wider window)")
    tl, vl = t[last], v[last]
    slope, icpt = np.polyfit(tl - tl.mean(), vl, 1)
    spread = float(np.std(vl - (slope * (tl - tl.mean()) + icpt)))
    drift = float(slope * (tl[-1] - tl[0]))
    mean = float(vl.mean())
    change = abs(mean - float(v[prev].mean()))
    tol = rel_tol * abs(mean)
    reached = bool(mean != 0.0 and abs(drift) <= tol and change <= tol)
    try:
        asym, tau = _exponential_approach(t, v)
    except np.linalg.LinAlgError:
        asym, tau = math.nan, math.nan
    return Plateau(mean, reached, spread, drift, float(w0), asym, tau)


def l2_shape_measure(positions, *, axis=(0.0, 0.0, 1.0), masses=None) -> np.ndarray | float:
    """Signed l = 2 deformation of a droplet along ``axis`` from its second moments.

        D = (I_aa - (tr I - I_aa) / 2) / tr I,   I = sum_i m_i (x_i - x_c)(x_i - x_c)^T

    0 for a sphere, > 0 prolate along the axis, < 0 oblate. For r = R (1 + eps P2(cos vartheta))
    (to first order the volume-preserving stretch 1 + eps along the axis) D = eps + O(eps^2), so D(t) oscillates at the mode frequency itself (an unsigned
    anisotropy, e.g. from eigenvalues, would oscillate at twice it).

    Args:
        positions: [N, 3] fluid positions [m], or [T, N, 3] frames (returns [T]).
        axis: The deformation axis (that of the initial stretch).
        masses: [N] masses [kg]; equal if omitted.
    """
    x = np.asarray(positions, dtype=np.float64)
    single = x.ndim == 2
    if single:
        x = x[None]
    if x.ndim != 3 or x.shape[2] != 3 or x.shape[1] < 2:
        raise ValueError(f"positions has shape {np.shape(positions)}; it must be [N, 3] or [T, N, 3] with N >= 2")
    e = _unit("axis", axis)
    w = np.ones(x.shape[1]) if masses is None else np.asarray(masses, dtype=np.float64)
    if w.shape != (x.shape[1],):
        raise ValueError(f"masses has shape {w.shape}; it must be [{x.shape[1]}]")
    c = np.einsum("n,tnk->tk", w, x) / w.sum()
    y = x - c[:, None, :]
    tr = np.einsum("n,tnk,tnk->t", w, y, y)
    ia = np.einsum("n,tn->t", w, (y @ e) ** 2)
    d = (ia - 0.5 * (tr - ia)) / tr
    return float(d[0]) if single else d


@dataclass(frozen=True)
class OscillationFit:
    """Period of a (damped) oscillation.

    Attributes:
        period: T = 2 pi / omega_d [s] (the observed, damped period).
        damping_rate: gamma [1/s] of the amplitude envelope exp(-gamma t) (fit only, else nan).
        amplitude, phase, offset: of s(t) = offset + amplitude exp(-gamma (t - t0)) cos(omega (t - t0) + phase).
        period_error: 1-sigma statistical error of the period [s] (fit), else the spread.
        method: ``"fit"``, ``"zero_crossing"`` or ``"fft"``.
        cycles: Oscillation cycles covered by the data.
    """

    period: float
    damping_rate: float
    amplitude: float
    phase: float
    offset: float
    period_error: float
    method: str
    cycles: float


def _noise_level(s: np.ndarray) -> float:
    # white-noise std from second differences (a smooth signal's are ~0): var(d2) = 6 var(noise)
    d2 = np.diff(s, 2)
    return float(np.median(np.abs(d2 - np.median(d2))) * 1.4826 / math.sqrt(6.0)) if len(d2) else 0.0


def _zero_crossing_period(t: np.ndarray, s: np.ndarray) -> tuple[float, float, np.ndarray]:
    y = s - s.mean()
    # hysteresis: the sign only flips once |y| exceeds 3 noise levels on the other side, so
    # noise near a crossing does not count as extra crossings
    thr = 3.0 * _noise_level(s)
    state = 0
    last_flip = 0
    tc = []
    for k in range(len(y)):
        if state == 0:
            if abs(y[k]) > thr:
                state, last_flip = (1 if y[k] > 0 else -1), k
            continue
        if state * y[k] < -thr:
            # the crossing is the last sign change between the previous flip and this one
            seg = y[last_flip : k + 1]
            ch = np.flatnonzero(np.signbit(seg[:-1]) != np.signbit(seg[1:]))
            i = last_flip + int(ch[-1])
            tc.append(t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i]))
            state, last_flip = -state, k
    tc = np.asarray(tc)
    if len(tc) < 3:
        raise ValueError(f"the signal crosses its mean {len(tc)} times; at least 3 crossings (one period) are needed")
    half = np.diff(tc)
    # first-to-last crossing over the number of half periods: robust to noise in each crossing
    period = 2.0 * (tc[-1] - tc[0]) / (len(tc) - 1)
    err = 2.0 * float(np.std(half)) / math.sqrt(len(half)) if len(half) > 1 else math.nan
    return period, err, tc


def _fft_period(t: np.ndarray, s: np.ndarray) -> float:
    dt = np.diff(t)
    if np.ptp(dt) > 1e-6 * dt.mean():
        raise ValueError("method 'fft' needs uniformly sampled times; use 'fit' or 'zero_crossing'")
    y = (s - s.mean()) * np.hanning(len(s))
    nfft = 16 * len(s)  # zero padding interpolates the spectrum
    spec = np.abs(np.fft.rfft(y, nfft))
    freq = np.fft.rfftfreq(nfft, dt.mean())
    k = int(np.argmax(spec[1:])) + 1
    if 1 <= k < len(spec) - 1:
        a, b, c = np.log(spec[k - 1 : k + 2] + 1e-300)
        k = k + 0.5 * (a - c) / (a - 2.0 * b + c)
    return 1.0 / (k * (freq[1] - freq[0]))


def _check_period(T: float, span: float, what: str) -> None:
    if not (math.isfinite(T) and 0.0 < T <= span):
        raise ValueError(f"no oscillation found: the {what} is {float(T):.4g} s over a record of {float(span):.4g} s "
                         "(a period must be positive and fit in the record)")


def oscillation_period(times, signal, *, method: str = "fit") -> OscillationFit:
    """Period of an oscillating signal, e.g. :func:`l2_shape_measure` of a free droplet.

    - ``"zero_crossing"``: crossings of the mean, linearly interpolated, with a hysteresis of
      three noise levels (from second differences); T = 2 (t_last - t_first) / (crossings - 1).
    - ``"fft"``: peak of the Hann-windowed, zero-padded spectrum with parabolic interpolation
      (uniform sampling; accuracy limited by the record length, ~1 % for 5 cycles).
    - ``"fit"`` (default): least-squares fit of s = c + A exp(-gamma t) cos(omega t + phi),
      started from the spectral (or, for uneven sampling, zero-crossing) period and refined by
      Levenberg-Marquardt; its period error is the 1-sigma of the fit.

    A period the record does not hold (not finite, not positive, or longer than the record: a monotone ramp or a
    decay without a swing) is a ValueError rather than a result; ``"zero_crossing"`` needs three crossings.

    Args:
        times: [T] strictly increasing [s], at least ~1.5 periods.
        signal: [T] values.
    """
    t, s = _series(times, signal)
    methods = ("fit", "zero_crossing", "fft")
    if method not in methods:
        raise ValueError(f"method = {method!r}; choose one of {methods}")
    span = t[-1] - t[0]
    if not np.ptp(s) > 0.0:
        raise ValueError("the signal is constant; it has no oscillation")
    if method == "fft":
        T = _fft_period(t, s)
        _check_period(T, span, "spectral peak")
        return OscillationFit(T, math.nan, math.nan, math.nan, float(s.mean()), math.nan, method, span / T)
    if method == "zero_crossing":
        T0, err0, _ = _zero_crossing_period(t, s)
        return OscillationFit(T0, math.nan, math.nan, math.nan, float(s.mean()), err0, method, span / T0)
    dt = np.diff(t)
    T0 = _fft_period(t, s) if np.ptp(dt) <= 1e-6 * dt.mean() else _zero_crossing_period(t, s)[0]
    if not (math.isfinite(T0) and 0.0 < T0 < 2.0 * span):
        raise ValueError(f"no oscillation found (start period {float(T0):.4g} s over a record of {float(span):.4g} s)")
    t0 = t[0]
    tt = t - t0
    w0 = 2.0 * math.pi / T0
    # start: linear least squares for (c, a, b) at omega0 with a rough envelope from the peaks
    y = s - s.mean()
    first = np.abs(y[tt <= T0]).max()
    lastp = np.abs(y[tt >= span - T0]).max()
    g0 = max(math.log(max(first, 1e-300) / max(lastp, 1e-300)) / max(span - T0, 1e-300), 0.0) if span > 2 * T0 else 0.0
    env = np.exp(-g0 * tt)
    M = np.stack([np.ones_like(tt), env * np.cos(w0 * tt), env * np.sin(w0 * tt)], axis=1)
    (c0, a0, b0), *_ = np.linalg.lstsq(M, s, rcond=None)
    p = np.array([c0, math.hypot(a0, b0), g0, w0, math.atan2(-b0, a0)])

    def model(p):
        return p[0] + p[1] * np.exp(-p[2] * tt) * np.cos(p[3] * tt + p[4])

    def jac(p):
        e = np.exp(-p[2] * tt)
        cph, sph = np.cos(p[3] * tt + p[4]), np.sin(p[3] * tt + p[4])
        return np.stack(
            [np.ones_like(tt), e * cph, -p[1] * tt * e * cph, -p[1] * tt * e * sph, -p[1] * e * sph], axis=1
        )

    lam = 1e-3
    r = s - model(p)
    cost = r @ r
    for _ in range(200):
        J = jac(p)
        A = J.T @ J
        g = J.T @ r
        step = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-300), g)
        pn = p + step
        rn = s - model(pn)
        cn = rn @ rn
        if cn < cost:
            converged = cost - cn < 1e-14 * max(cost, 1e-300) or np.all(np.abs(step) <= 1e-12 * (np.abs(p) + 1e-300))
            p, r, cost = pn, rn, cn
            lam = max(lam / 3.0, 1e-12)
            if converged:
                break
        else:
            lam *= 4.0
            if lam > 1e12:
                break
    J = jac(p)
    dof = max(len(s) - 5, 1)
    cov = (cost / dof) * np.linalg.pinv(J.T @ J)
    if p[1] < 0.0:
        p[1], p[4] = -p[1], p[4] + math.pi
    T = 2.0 * math.pi / p[3]
    _check_period(T, span, "fitted period")
    Terr = T * math.sqrt(max(cov[3, 3], 0.0)) / p[3]
    phase = (p[4] + math.pi) % (2.0 * math.pi) - math.pi
    return OscillationFit(float(T), float(p[2]), float(p[1]), float(phase), float(p[0]), float(Terr), method, span / T)


def l2_period(surface_tension: float, density: float, radius: float, *, viscosity: float = 0.0) -> float:
    """Period of the l = 2 mode of a free droplet [s] (Rayleigh; Lamb's weak damping).

        omega0^2 = 8 sigma / (rho R^3),  gamma = 5 nu / R^2,  T = 2 pi / sqrt(omega0^2 - gamma^2)
    """
    sigma = _positive("surface_tension", surface_tension, "N/m")
    rho = _positive("density", density, "kg/m^3")
    R = _positive("radius", radius, "m")
    if not (math.isfinite(viscosity) and viscosity >= 0.0):
        raise ValueError(f"viscosity = {viscosity!r} Pa s; it must be finite and >= 0")
    gamma = 5.0 * viscosity / (rho * R * R)
    w2 = 8.0 * sigma / (rho * R**3) - gamma * gamma
    if w2 <= 0.0:
        raise ValueError(f"the l = 2 mode is overdamped (gamma = {gamma:.4g} 1/s >= omega0); no period")
    return 2.0 * math.pi / math.sqrt(w2)


def sigma_from_l2_period(period: float, density: float, radius: float, *, damping_rate: float = 0.0) -> float:
    """Surface tension [N/m] from the measured l = 2 period of a free droplet.

        sigma = rho R^3 (omega_d^2 + gamma^2) / 8,   omega_d = 2 pi / T

    with gamma the measured amplitude decay rate (:attr:`OscillationFit.damping_rate`): the
    undamped omega0^2 = omega_d^2 + gamma^2 of a weakly damped oscillator. R is the radius of
    the undeformed droplet, (3 V / 4 pi)^(1/3) with V = N / n0.
    """
    T = _positive("period", period, "s")
    rho = _positive("density", density, "kg/m^3")
    R = _positive("radius", radius, "m")
    if not (math.isfinite(damping_rate) and damping_rate >= 0.0):
        raise ValueError(f"damping_rate = {damping_rate!r} 1/s; it must be finite and >= 0")
    wd = 2.0 * math.pi / T
    return rho * R**3 * (wd * wd + damping_rate * damping_rate) / 8.0


# =============================================================================================
# mechanical pressure: EOS plus pair-force virial
# =============================================================================================

_K = 1.5 * math.pi
#: P_pf = COSINE_VIRIAL_CONSTANT * s n^2 h^4 for phi = cos(3 pi r / (2 h)) in a uniform continuum:
#: (2 pi / 3) int_0^1 q^3 cos(3 pi q / 2) dq = (2 pi / 3) (6 + 6 k - k^3) / k^4, k = 3 pi / 2.
COSINE_VIRIAL_CONSTANT = (2.0 * math.pi / 3.0) * (6.0 + 6.0 * _K - _K**3) / _K**4


def pair_force_profile(r, params: Parameters) -> np.ndarray:
    """phi(r) of F_ij = s_ab phi(r_ij) e_ij (model.md sec. 5; > 0 repulsive), zero for r >= h.

    Cosine: cos(3 pi r / (2 h)). Kernel difference: h^3 [A W(r, h0) - B W(r, h)].
    """
    r = np.asarray(r, dtype=np.float64)
    h = params.h
    if params.profile is InteractionProfile.COSINE:
        phi = np.cos(1.5 * math.pi * r / h)
    else:
        h0 = params.kd_h0_ratio * h
        wa = _quintic_w_numpy(r, h0, kernel_constant(h0, params.kernel_normalisation))
        wb = _quintic_w_numpy(r, h, kernel_constant(h, params.kernel_normalisation))
        phi = h**3 * (params.kd_amplitude_a * wa - params.kd_b * wb)
    return np.where(r < h, phi, 0.0)


def pair_virial_constant(params: Parameters) -> float:
    """C of the continuum pair virial pressure P_pf = C s n^2 h^4 of the chosen profile.

    For a uniform fluid of number density n (model.md sec. 3), with F = s phi(r) e:

        P_pf = (1 / (6 V)) sum_i sum_j r_ij . F_ij = (n^2 / 6) int s phi(r) r 4 pi r^2 dr
             = (2 pi / 3) n^2 s int_0^h r^3 phi(r) dr

    C = -0.29888 for the cosine (:data:`COSINE_VIRIAL_CONSTANT`); evaluated by quadrature
    (Simpson, 4001 points) for the kernel difference.
    """
    if params.profile is InteractionProfile.COSINE:
        return COSINE_VIRIAL_CONSTANT
    h = params.h
    q = np.linspace(0.0, 1.0, 4001)
    f = q**3 * pair_force_profile(q * h, params)
    wts = np.ones_like(q)
    wts[1:-1:2], wts[2:-1:2] = 4.0, 2.0
    return float((2.0 * math.pi / 3.0) * (wts @ f) * (q[1] - q[0]) / 3.0)


@dataclass(frozen=True)
class ProbePressure:
    """Mechanical pressure in a probe (a ball, or a cylinder across a periodic axis), and its parts [Pa].

    Attributes:
        total: eos + pair_virial + kinetic [Pa].
        eos: (1/V) sum_i P_i / n_i, the volume-weighted mean EOS pressure [Pa].
        pair_virial: (1/(6V)) sum_i sum_j r_ij . F_ij [Pa] (negative for a cohesive fluid).
        kinetic: (1/(3V)) sum_i m_i |v_i - v_mean|^2 [Pa].
        volume: V [m^3].
        count: Fluid particles in the probe.
        centre: [3] probe centre [m]; radius: probe radius [m].
        axis: None for a ball; 0, 1 or 2 for a cylinder of ``radius`` about the line through
            ``centre`` along that (periodic) axis, spanning the whole box along it.
    """

    total: float
    eos: float
    pair_virial: float
    kinetic: float
    volume: float
    count: int
    centre: np.ndarray
    radius: float
    axis: int | None = None


def in_probe(positions, centre, radius: float, *, axis: int | None = None, domain: Domain | None = None) -> np.ndarray:
    """Boolean [N]: positions within ``radius`` [m] of ``centre`` (minimum image along periodic
    axes of ``domain``). ``axis`` given: the distance leaves that axis out, so the probe is a
    cylinder spanning the box along it; the axis must then be periodic in ``domain``."""
    d = np.asarray(positions, dtype=np.float64) - np.asarray(centre, dtype=np.float64).reshape(3)
    if axis is not None:
        if isinstance(axis, bool) or not isinstance(axis, (int, np.integer)) or axis not in (0, 1, 2):
            raise ValueError(f"axis = {axis!r}; a cylindrical probe runs along axis 0, 1 or 2")
        axis = int(axis)
        if domain is None or not domain.periodic[axis]:
            raise ValueError(f"a cylindrical probe along axis {axis} needs a domain periodic along it")
    if domain is not None:
        for a in range(3):
            if domain.periodic[a]:
                d[:, a] -= domain.size[a] * np.rint(d[:, a] / domain.size[a])
    if axis is not None:
        d[:, axis] = 0.0
    return np.einsum("ij,ij->i", d, d) < radius * radius


def probe_pressure(
    snapshot,
    params: Parameters,
    *,
    radius: float,
    centre=None,
    volume: str = "particles",
    include_kinetic: bool = True,
    interaction_scale: float = 1.0,
    domain: Domain | None = None,
    pair_virials: np.ndarray | None = None,
    axis: int | None = None,
) -> ProbePressure:
    """Mechanical pressure in a probe (a ball, or a cylinder across a periodic axis): EOS part plus
    the pair-force virial.

    The momentum equation (model.md sec. 4) has two conservative pair forces. The pressure
    term is the SPH discretisation of -grad P / rho: its virial in a uniform region equals P
    itself (sum_j r W'(r) = -3 n there), so it enters as the probe average of the EOS pressure,
    each particle weighted by its volume 1/n_i. The pairwise force F_ij = s_ab phi(r_ij) e_ij
    (sec. 5, the force on i from j, > 0 repulsive) enters through its virial (Irving-Kirkwood,
    counting the pairs with i in the probe and any j, fluid or solid):

        P_mech = (1/V) sum_{i in V} P_i / n_i
               + (1/(6V)) sum_{i in V} sum_j r_ij . F_ij
               + (1/(3V)) sum_{i in V} m_i |v_i - v_mean|^2

    with r_ij = x_i - x_j, so attraction (phi < 0 for h/3 < r < h) gives a negative pressure
    (written with the force on j instead, F_ji = -F_ij, the same term reads -(1/(6V)) sum r_ij . F_ji);
    in a uniform fluid P_pf = C s n^2 h^4, C = -0.29888 for the cosine
    (:func:`pair_virial_constant`). For a droplet (Laplace test, model.md sec. 8) the outside
    pressure is 0, so P_mech in a central probe is 2 sigma / R (sigma / R in a liquid column of
    radius R across a periodic axis, probed by a cylinder, ``axis``).

    Args:
        radius: Probe radius [m]; particles with |x_i - centre| < radius are in the probe (the
            distance across ``axis`` only, if given: :func:`in_probe`).
        centre: Probe centre [m]; default the fluid centre of mass.
        volume: ``"particles"``: V = sum_{i in V} 1/n_i (needs the snapshot's n); ``"geometric"``
            (or its older name ``"sphere"``): the probe's geometric volume, 4/3 pi radius^3 (a
            cylinder: pi radius^2 L, L the box's length along ``axis``).
        include_kinetic: Add the kinetic (thermal) part.
        interaction_scale: Factor on s_ab (the ramp value if measured during the ramp).
        domain: Periodic box (default ``params.domain``).
        pair_virials: Per-particle sum_j r_ij . F_ij of the pairwise force [N m], aligned with the
            snapshot (:meth:`warpsph.Simulation.pair_virials`, computed on the device with the
            applied ramp): used instead of the host neighbour search (``interaction_scale`` must
            then stay 1).
        axis: None (a ball) or the periodic axis a cylindrical probe runs along.
    """
    radius = _positive("radius", radius, "m")
    if volume not in ("particles", "geometric", "sphere"):
        raise ValueError(f"volume = {volume!r}; choose 'particles' or 'geometric'")
    dom = _domain(params, domain)
    x = np.asarray(snapshot.positions, dtype=np.float64)
    types = np.asarray(snapshot.types)
    fl = fluid_mask(snapshot, params)
    _check_finite("positions", x[fl])
    c = centre_of_mass(snapshot, params, domain=dom) if centre is None else np.asarray(centre, dtype=np.float64).reshape(3)
    idx = np.flatnonzero(fl & in_probe(x, c, radius, axis=axis, domain=dom))
    if len(idx) == 0:
        where = f"centre {c.tolist()}" if axis is None else f"the line through {c.tolist()} along {'xyz'[int(axis)]}"
        raise ValueError(f"no fluid particle within radius = {radius!r} m of {where}")
    n = np.asarray(snapshot.number_density, dtype=np.float64)[idx]
    P = np.asarray(snapshot.pressure, dtype=np.float64)[idx]
    _check_finite("pressure", P)
    _check_finite("number density", n)
    if include_kinetic:
        _check_finite("velocities", np.asarray(snapshot.velocities, dtype=np.float64)[idx])
    if not np.all(n > 0.0):
        bad = int(idx[np.flatnonzero(~(n > 0.0))[0]])
        raise ValueError(f"number_density[{bad}] = {snapshot.number_density[bad]!r} m^-3 in the probe; it must be > 0")
    if volume == "particles":
        V = float(np.sum(1.0 / n))
    else:
        V = 4.0 / 3.0 * math.pi * radius**3 if axis is None else math.pi * radius**2 * dom.size[axis]
    eos = float(np.sum(P / n)) / V
    if pair_virials is not None:
        if interaction_scale != 1.0:
            raise ValueError(f"interaction_scale = {interaction_scale!r} with pair_virials: the device virials carry the "
                             "applied ramp already")
        pv = np.asarray(pair_virials, dtype=np.float64)
        if pv.shape != (len(x),):
            raise ValueError(f"pair_virials has shape {pv.shape}; it must be ({len(x)},), one value per snapshot particle")
        _check_finite("pair virials", pv[idx])
        virial = float(np.sum(pv[idx]))
    else:
        s = np.asarray(params.interaction, dtype=np.float64) * float(interaction_scale)
        virial = 0.0
        for i, j, dij in iter_neighbour_pairs(x, params.h, queries=x[idx], domain=dom):
            gi = idx[i]
            keep = gi != j
            gi, j, dij = gi[keep], j[keep], dij[keep]
            r = np.sqrt(np.einsum("ij,ij->i", dij, dij))
            # r_ij . F_ij = s phi(r) r
            virial += float(np.sum(s[types[gi], types[j]] * pair_force_profile(r, params) * r))
    pf = virial / (6.0 * V)
    kin = 0.0
    if include_kinetic:
        m = particle_masses(types[idx], params)
        v = np.asarray(snapshot.velocities, dtype=np.float64)[idx]
        vm = (m[:, None] * v).sum(axis=0) / m.sum()
        kin = float(np.sum(m * np.einsum("ij,ij->i", v - vm, v - vm))) / (3.0 * V)
    return ProbePressure(eos + pf + kin, eos, pf, kin, V, len(idx), c, radius, axis)


# =============================================================================================
# films
# =============================================================================================


@dataclass(frozen=True)
class Film:
    """Fluid left on the wall outside the droplet body.

    Attributes:
        film: Boolean [N]: film particles.
        body: Boolean [N]: the main droplet body (largest thick cluster and its thin rim).
        mass: Film mass [kg].
        thickness: Mean thickness of the film columns [m] (top centre + dx/2).
        extent: Span of the film along the flow direction [m] (centre span + dx).
        covered_length: Length along the flow direction that film covers [m]: occupied slices
            of width dx, so gaps between patches do not count.
        mass_per_length: Mean film mass per unit length along the flow, mass / covered_length
            [kg/m] (the paper's "mass lost per distance" when the film is a trail).
        bin_edges: [B + 1] xi bin edges along the flow direction [m] (wall frame).
        profile: [B] film mass per unit length in each bin [kg/m].
    """

    film: np.ndarray
    body: np.ndarray
    mass: float
    thickness: float
    extent: float
    covered_length: float
    mass_per_length: float
    bin_edges: np.ndarray
    profile: np.ndarray


def detect_film(
    snapshot,
    params: Parameters,
    *,
    wall=None,
    flow_direction=(1.0, 0.0, 0.0),
    layers: int = 2,
    link: float | None = None,
    margin: float | None = None,
    bin_width: float | None = None,
    domain: Domain | None = None,
) -> Film:
    """Film particles: fluid in thin columns (at most ``layers`` lattice layers) on the wall,
    away from the main droplet body; and the film mass per unit length along the flow.

    1. A fluid particle is *thin* if it lies below ``layers`` dx above the wall plane and so does
       the highest fluid particle of its column (lateral distance < 0.75 dx in the wall plane).
    2. The *core* is the largest connected cluster (links < ``link``) of the other fluid
       particles; other thick clusters are satellites, not film.
    3. Film = thin particles farther than ``margin`` (lateral) from every core particle: the
       droplet's own thin rim near its contact line is not film.
    4. The *body* is the cluster of non-film fluid that holds the core (core plus rim, and any
       film closer than ``margin``): pass it as ``mask`` to the droplet measures.

    Args:
        wall: :class:`WallPlane`, a height z_wall [m], or ``None`` (from the solids).
        flow_direction: Direction of motion; the profile is binned along it.
        layers: Film thickness limit in lattice layers (1 or 2 in the paper's sense).
        link: Cluster link length [m]; default :func:`cluster_link` (max(1.5 dx, 0.6 h)).
        margin: Lateral distance from the body beyond which thin fluid is film [m]; default 2 h.
        bin_width: Profile bin width [m]; default h.
        domain: Periodic box (default ``params.domain``); periodic axes must lie in the wall
            plane. The profile is not unwrapped: a film across the periodic boundary along the
            flow gives a profile spanning the box.
    """
    if int(layers) != layers or layers < 1:
        raise ValueError(f"layers = {layers!r}; it must be an integer >= 1")
    plane = _as_wall(wall, snapshot, params)
    dx, h = params.dx, params.h
    link = cluster_link(params) if link is None else _positive("link", link, "m")
    margin = 2.0 * h if margin is None else _positive("margin", margin, "m")
    bin_width = h if bin_width is None else _positive("bin_width", bin_width, "m")
    dom = _domain(params, domain)
    fl = fluid_mask(snapshot, params)
    fidx = np.flatnonzero(fl)
    nall = len(fl)
    empty = np.zeros(nall, dtype=bool)
    if len(fidx) == 0:
        raise ValueError("the snapshot has no fluid particles")
    x = np.asarray(snapshot.positions, dtype=np.float64)[fidx]
    c = plane.coordinates(x, flow_direction)
    frame = plane.frame(flow_direction)
    # lateral coordinates (height dropped); a periodic box is only handled when its periodic
    # axes lie in the wall plane (then the projection keeps them)
    lateral = c.copy()
    lateral[:, 2] = 0.0
    lat_dom = None
    if dom is not None and any(dom.periodic):
        aligned = all(not dom.periodic[a] or abs(frame[2, a]) < 1e-12 for a in range(3))
        if not aligned:
            raise ValueError("a periodic axis is not parallel to the wall plane; detect_film cannot unwrap it")
        lat_dom = dom
        lateral = x - np.outer(plane.height(x), frame[2])  # world frame, on the plane
    low = c[:, 2] < layers * dx
    top = c[:, 2].copy()
    li = np.flatnonzero(low)
    for i, j, _ in iter_neighbour_pairs(lateral, 0.75 * dx, queries=lateral[li], domain=lat_dom):
        np.maximum.at(top, li[i], c[j, 2])
    thin = low & (top < layers * dx)
    thick = np.flatnonzero(~thin)
    core = np.zeros(len(fidx), dtype=bool)
    if len(thick):
        labels = connected_components(x[thick], link, domain=dom)
        core[thick[labels == 0]] = True
    film_local = thin.copy()
    bidx = np.flatnonzero(core)
    tidx = np.flatnonzero(thin)
    if len(bidx) and len(tidx):
        for i, _, _ in iter_neighbour_pairs(lateral[bidx], margin, queries=lateral[tidx], domain=lat_dom):
            film_local[tidx[i]] = False
    # the body: the core with whatever non-film fluid hangs on to it (its thin rim)
    body_local = np.zeros(len(fidx), dtype=bool)
    rest = np.flatnonzero(~film_local)
    if len(bidx):
        labels = connected_components(x[rest], link, domain=dom)
        body_local[rest[labels == labels[np.searchsorted(rest, bidx[0])]]] = True
    film = empty.copy()
    film[fidx[film_local]] = True
    body = empty.copy()
    body[fidx[body_local]] = True
    m = particle_masses(np.asarray(snapshot.types)[fidx], params)
    mass = float(m[film_local].sum())
    if film_local.any():
        xi = c[film_local, 0]
        thickness = float(np.mean(top[film_local] + 0.5 * dx))
        extent = float(np.ptp(xi) + dx)
        # bins start at the rear face of the rearmost particle's volume, so on a lattice a bin
        # of k dx holds exactly k columns
        lo = float(xi.min()) - 0.5 * dx
        nb = max(1, int(math.ceil((float(xi.max()) + 0.5 * dx - lo) / bin_width - 1e-9)))
        edges = lo + bin_width * np.arange(nb + 1)
        prof = np.histogram(xi, bins=edges, weights=m[film_local])[0] / bin_width
        covered = len(np.unique(np.floor((xi - lo) / dx).astype(np.int64))) * dx
    else:
        thickness = extent = covered = 0.0
        edges = np.zeros(1)
        prof = np.zeros(0)
    return Film(film, body, mass, thickness, extent, covered, mass / covered if covered > 0 else 0.0, edges, prof)


# =============================================================================================
# dimensionless numbers
# =============================================================================================


def _finite(name: str, value, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number (a run that blew up?)")
    return v


def capillary_number(viscosity: float, velocity: float, surface_tension: float) -> float:
    """Ca = mu U / sigma (mu [Pa s], U [m/s], sigma [N/m])."""
    mu = _positive("viscosity", viscosity, "Pa s")
    sigma = _positive("surface_tension", surface_tension, "N/m")
    return mu * _finite("velocity", velocity, "m/s") / sigma


def bond_number(density: float, gravity: float, volume: float, surface_tension: float) -> float:
    """Bo = rho g V^(2/3) / sigma (Podgorski et al. 2001; rho [kg/m^3], g [m/s^2], V [m^3])."""
    rho = _positive("density", density, "kg/m^3")
    g = _positive("gravity", gravity, "m/s^2")
    V = _positive("volume", volume, "m^3")
    sigma = _positive("surface_tension", surface_tension, "N/m")
    return rho * g * V ** (2.0 / 3.0) / sigma


def reynolds_number(density: float, velocity: float, length: float, viscosity: float) -> float:
    """Re = rho U L / mu."""
    rho = _positive("density", density, "kg/m^3")
    L = _positive("length", length, "m")
    mu = _positive("viscosity", viscosity, "Pa s")
    return rho * _finite("velocity", velocity, "m/s") * L / mu


def dimensionless_numbers(
    info: Mapping[str, Any] | None = None,
    *,
    velocity: float | None = None,
    length: float | None = None,
    rho: float | None = None,
    mu: float | None = None,
    sigma: float | None = None,
    g: float | Sequence[float] | None = None,
    volume: float | None = None,
) -> dict[str, float]:
    """Ca, Bo and Re of a run.

    Values come from ``info``, overridden by the explicit keywords. ``info`` is either a flat
    dict with keys ``rho``, ``mu``, ``sigma``, ``g``, ``volume`` (SI; optionally ``velocity``,
    ``length``) or a :attr:`warpsph.scene.Scene.info` (``fluid.rho_kg_m3``, ``fluid.mu_pa_s``,
    ``fluid.sigma_target_n_m``, ``gravity_m_s2``, ``fluid_volume_ul``). A scene records the
    *target* sigma; pass the calibrated one as ``sigma`` once it is measured. g may be a vector
    (its magnitude is used). L defaults to V^(1/3), the length of Bo.

    Returns:
        {"Ca": mu U / sigma, "Bo": rho g V^(2/3) / sigma, "Re": rho U L / mu}; Ca and Re need
        the velocity U [m/s], Bo does not (nan when a value it needs is missing).
    """
    vals: dict[str, Any] = dict(info or {})
    fluid = vals.get("fluid")
    if isinstance(fluid, Mapping):  # the layout of Scene.info
        for key, src_key in (("rho", "rho_kg_m3"), ("mu", "mu_pa_s"), ("sigma", "sigma_target_n_m")):
            if vals.get(key) is None and fluid.get(src_key) is not None:
                vals[key] = fluid[src_key]
        if vals.get("g") is None and vals.get("gravity_m_s2") is not None:
            vals["g"] = vals["gravity_m_s2"]
        if vals.get("volume") is None and vals.get("fluid_volume_ul") is not None:
            vals["volume"] = float(vals["fluid_volume_ul"]) * 1e-9
    for k, v in (("velocity", velocity), ("length", length), ("rho", rho), ("mu", mu), ("sigma", sigma), ("g", g), ("volume", volume)):
        if v is not None:
            vals[k] = v
    if vals.get("g") is not None and np.ndim(vals["g"]) > 0:
        vals["g"] = float(np.linalg.norm(np.asarray(vals["g"], dtype=np.float64)))
    if vals.get("length") is None and vals.get("volume") is not None:
        vals["length"] = float(vals["volume"]) ** (1.0 / 3.0)
    out = {"Ca": math.nan, "Bo": math.nan, "Re": math.nan}

    def have(*keys):
        return all(vals.get(k) is not None for k in keys)

    if have("mu", "velocity", "sigma"):
        out["Ca"] = capillary_number(vals["mu"], vals["velocity"], vals["sigma"])
    if have("rho", "g", "volume", "sigma"):
        out["Bo"] = bond_number(vals["rho"], vals["g"], vals["volume"], vals["sigma"])
    if have("rho", "velocity", "length", "mu"):
        out["Re"] = reynolds_number(vals["rho"], vals["velocity"], vals["length"], vals["mu"])
    missing = [k for k in ("rho", "mu", "sigma") if vals.get(k) is None]
    if all(math.isnan(v) for v in out.values()):
        raise ValueError(f"no number can be formed; missing {missing + [k for k in ('velocity', 'g', 'volume') if vals.get(k) is None]}")
    return out
