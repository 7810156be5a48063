"""Tests of warpsph.analysis on synthetic frames whose answers are known.

Lattice droplets are cut from a cubic lattice (spacing dx) by exact spheres; their surface is a
staircase of +-dx/2, which sets every geometric tolerance below. Pure numpy: no device needed.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from warpsph import analysis as A
from warpsph.params import Domain, FluidType, Parameters, SolidType, _quintic_w_numpy, kernel_constant
from warpsph.particles import Snapshot

DX = 1.0e-4  # m


def make_params(ratio: float = 4.0, s_ff: float = 1.0e-6, **kw) -> Parameters:
    return Parameters(
        dx=DX,
        h=ratio * DX,
        sound_speed=200.0,
        types=(FluidType(), SolidType()),
        interaction=((s_ff, 0.5 * s_ff), (0.5 * s_ff, 0.0)),
        **kw,
    )


def make_snapshot(x, types, *, number_density=None, pressure=None, velocities=None) -> Snapshot:
    n = len(x)
    z = np.zeros(n)
    return Snapshot(
        time=0.0,
        step=0,
        dt=0.0,
        positions=np.asarray(x, dtype=np.float64),
        velocities=np.zeros((n, 3)) if velocities is None else velocities,
        types=np.asarray(types, dtype=np.int32),
        ids=np.arange(n),
        density=z.copy(),
        pressure=z.copy() if pressure is None else pressure,
        number_density=z.copy() if number_density is None else number_density,
    )


def with_fluid_density(x, types, params: Parameters) -> Snapshot:
    """Snapshot with the summation number density at the fluid particles (solids: 0, mirrored)."""
    fl = types == 0
    n = np.zeros(len(x))
    n[fl] = A.kernel_number_density(x, params.h, queries=x[fl])
    return make_snapshot(x, types, number_density=n)


def lattice_ball(radius_cells: float, centre=(0.0, 0.0, 0.0)) -> np.ndarray:
    k = int(math.ceil(radius_cells)) + 1
    ax = np.arange(-k, k + 1) * DX
    g = np.stack(np.meshgrid(ax, ax, ax, indexing="ij"), axis=-1).reshape(-1, 3) + np.round(centre) * DX
    return g[np.linalg.norm(g - np.asarray(centre) * DX, axis=1) <= radius_cells * DX]


def wall_block(half_width: float, params: Parameters, *, y_half_width=None) -> np.ndarray:
    """Solid lattice below z = 0 (top centres at -dx/2), thicker than h."""
    kx = int(math.ceil(half_width / DX))
    ky = kx if y_half_width is None else int(math.ceil(y_half_width / DX))
    layers = int(math.ceil(params.h / DX)) + 1
    g = np.stack(
        np.meshgrid(np.arange(-kx, kx + 1) * DX, np.arange(-ky, ky + 1) * DX, -(np.arange(layers) + 0.5) * DX, indexing="ij"),
        axis=-1,
    ).reshape(-1, 3)
    return g


def cap_radius(theta_deg: float, equivalent_radius: float) -> float:
    """Sphere radius of a cap of contact angle theta with the volume of a sphere of the given radius."""
    c = math.cos(math.radians(theta_deg))
    return equivalent_radius / ((2.0 - 3.0 * c + c**3) / 4.0) ** (1.0 / 3.0)


def lattice_caps(params: Parameters, pieces, *, centre_xy=(0.3, 0.1)):
    """Fluid lattice points (z = dx/2 + k dx) inside caps on the wall z = 0, and the wall under them.

    pieces: list of (theta_deg, R, selector) where selector(x_rel) picks the half it owns.
    """
    c0 = np.array([centre_xy[0] * DX, centre_xy[1] * DX])
    reach = max(R for _, R, _ in pieces)
    top = max(R * (1.0 - math.cos(math.radians(t))) for t, R, _ in pieces)
    k = int(math.ceil(reach / DX)) + 2
    ax = np.arange(-k, k + 1) * DX
    g = np.stack(np.meshgrid(ax, ax, (np.arange(int(top / DX) + 2) + 0.5) * DX, indexing="ij"), axis=-1).reshape(-1, 3)
    keep = np.zeros(len(g), dtype=bool)
    for theta, R, sel in pieces:
        zc = -R * math.cos(math.radians(theta))
        d = g - np.array([c0[0], c0[1], zc])
        keep |= sel(g[:, 0] - c0[0]) & (np.linalg.norm(d, axis=1) <= R)
    fluid = g[keep]
    wall = wall_block(reach + params.h + DX, params)
    wall = wall[np.hypot(wall[:, 0] - c0[0], wall[:, 1] - c0[1]) <= reach + params.h + DX]
    x = np.vstack([fluid, wall])
    types = np.r_[np.zeros(len(fluid), dtype=np.int32), np.ones(len(wall), dtype=np.int32)]
    return x, types


def sessile_cap(params, theta_deg, equivalent_radius_cells, *, centre_xy=(0.3, 0.1)):
    R = cap_radius(theta_deg, equivalent_radius_cells * DX)
    return lattice_caps(params, [(theta_deg, R, lambda u: np.ones_like(u, dtype=bool))], centre_xy=centre_xy)


# ----------------------------------------------------------------------------------------------
# neighbour search, number density, clusters
# ----------------------------------------------------------------------------------------------


def test_neighbour_pairs_match_brute_force_with_periodic_axis():
    rng = np.random.default_rng(7)
    dom = Domain((0.0, 0.0, 0.0), (1.0e-3, 6.0e-4, 8.0e-4), periodic=(True, False, True))
    x = rng.uniform(dom.lower, dom.upper, size=(700, 3))
    cut = 1.9e-4
    i, j, d = A.neighbour_pairs(x, cut, domain=dom)
    D = x[:, None, :] - x[None, :, :]
    for a in (0, 2):
        D[..., a] -= dom.size[a] * np.rint(D[..., a] / dom.size[a])
    r = np.linalg.norm(D, axis=-1)
    bi, bj = np.nonzero((r < cut) & ~np.eye(len(x), dtype=bool))
    assert len(i) == len(bi)
    assert np.array_equal(np.lexsort((j, i)), np.arange(len(i)))
    assert np.array_equal(i, bi) and np.array_equal(j, bj)
    assert np.allclose(d, D[bi, bj], rtol=0, atol=1e-15)
    # queries and the half list agree with the full list
    hi, hj, _ = A.neighbour_pairs(x, cut, domain=dom, half=True)
    assert 2 * len(hi) == len(i) and np.all(hi < hj)
    qi, qj, _ = A.neighbour_pairs(x, cut, queries=x[:50], domain=dom)
    assert np.sum(bi < 50) + 50 == len(qi)  # self pairs are kept for explicit queries


def test_kernel_number_density_of_lattice_is_n0():
    p = make_params(4.0)
    x = lattice_ball(8.0)
    n = A.kernel_number_density(x, p.h)
    centre = np.linalg.norm(x, axis=1) < 1e-12
    # interior: the lattice sum equals Parameters.number_density0 to round-off, and W dx^3 sums to 1
    assert n[centre][0] == pytest.approx(p.number_density0, rel=1e-12)
    assert n[centre][0] * DX**3 == pytest.approx(1.0, abs=2e-3)


def test_connected_components_rank_clusters_by_size():
    a = lattice_ball(3.0)
    b = lattice_ball(2.0, centre=(20.0, 0.0, 0.0))
    c = np.array([[0.0, 40.0 * DX, 0.0]])
    labels = A.connected_components(np.vstack([c, b, a]), 1.5 * DX)
    assert np.all(labels[0] == 2)
    assert np.all(labels[1 : 1 + len(b)] == 1)
    assert np.all(labels[1 + len(b) :] == 0)


# ----------------------------------------------------------------------------------------------
# free surface
# ----------------------------------------------------------------------------------------------


def _sphere_layer_radius(kind: str, threshold: float, R: float, h: float) -> float:
    """Continuum radius r* inside a ball of radius R where the criterion switches on.

    A shell of radius s around a point at radius r lies inside the ball for the share
    (1 + u0) / 2 of its area, u0 = (R^2 - r^2 - s^2) / (2 r s) clipped to [-1, 1], with first
    moment s (u0^2 - 1) / 4 along the outward radius.
    """
    s = np.linspace(0.0, h, 2001)[1:]
    rs = np.linspace(R - h, R, 1001)
    u0 = np.clip((R * R - rs[:, None] ** 2 - s**2) / (2.0 * rs[:, None] * s), -1.0, 1.0)
    if kind == "number_density":
        w = _quintic_w_numpy(s, h, kernel_constant(h)) * s * s
        val = np.trapezoid(w * (1.0 + u0) / 2.0, s, axis=1) / np.trapezoid(w, s)
        return float(rs[np.argmin(np.abs(val - threshold))])
    num = np.trapezoid(s**3 * (u0 * u0 - 1.0) / 4.0, s, axis=1)
    den = np.trapezoid(s * s * (1.0 + u0) / 2.0, s, axis=1)
    return float(rs[np.argmin(np.abs(np.abs(num / den) - threshold * h))])


@pytest.mark.parametrize("method, threshold", [("number_density", 0.9), ("centroid", 0.22)])
def test_free_surface_of_lattice_sphere_matches_analytic_shell(method, threshold):
    p = make_params(4.0)
    x = lattice_ball(12.0)
    snap = make_snapshot(x, np.zeros(len(x), dtype=np.int32), number_density=A.kernel_number_density(x, p.h))
    surf = A.free_surface_mask(snap, p, method=method)
    R_eff = (3.0 * len(x) / (4.0 * math.pi)) ** (1.0 / 3.0) * DX  # volume-equivalent surface
    r_star = _sphere_layer_radius(method, threshold, R_eff, p.h)
    shell = 4.0 / 3.0 * math.pi * (R_eff**3 - r_star**3) / DX**3
    # lattice shells of equal radius switch on together, so the count is within ~5 % of the
    # continuum shell (8 % allowed); nothing deeper than r* - dx and all beyond r* + dx marked
    assert surf.sum() == pytest.approx(shell, rel=0.08)
    r = np.linalg.norm(x, axis=1)
    assert not surf[r < r_star - DX].any()
    assert surf[r > r_star + DX].all()
    # the flat-surface depth is the right scale (the curved layer is a little thicker)
    flat = A.deficit_layer_depth(0.9, p.h) if method == "number_density" else A.centroid_offset_layer_depth(threshold, p.h)
    assert 0.9 * flat < R_eff - r_star < 1.5 * flat


def test_free_surface_next_to_wall_is_not_marked():
    p = make_params(4.0)
    x, types = sessile_cap(p, 90.0, 8.0)
    snap = with_fluid_density(x, types, p)
    surf = A.free_surface_mask(snap, p, method="both")
    fl = types == 0
    rho = np.hypot(x[:, 0] - 0.3 * DX, x[:, 1] - 0.1 * DX)
    # contact-layer particles well inside the footprint have the wall below them: not surface
    assert not surf[fl & (x[:, 2] < DX) & (rho < 4.0 * DX)].any()
    assert not surf[~fl].any()


def test_deficit_layer_depth_values():
    h = 4.0 * DX
    assert A.deficit_layer_depth(0.9, h) == pytest.approx(0.2953 * h, rel=1e-3)
    assert A.deficit_layer_depth(0.5 + 1e-9, h) == pytest.approx(0.0, abs=1e-3 * h)
    assert A.centroid_offset_layer_depth(0.22, h) == pytest.approx(0.2922 * h, rel=1e-3)
    with pytest.raises(ValueError, match="beta = 1.2"):
        A.deficit_layer_depth(1.2, h)


# ----------------------------------------------------------------------------------------------
# contact angles and footprint
# ----------------------------------------------------------------------------------------------

THETAS = (30.0, 60.0, 90.0, 120.0, 150.0)


@pytest.fixture(scope="module")
def caps():
    # equivalent radius 10 dx at h = 4 dx: R = 10-43 dx, 4,200 fluid particles each
    p = make_params(4.0)
    return p, {t: with_fluid_density(*sessile_cap(p, t, 10.0), p) for t in THETAS}


@pytest.mark.parametrize("theta", THETAS)
def test_cap_fit_recovers_lattice_cap_angle(caps, theta):
    p, snaps = caps
    ca = A.contact_angle_cap_fit(snaps[theta], p, wall=0.0)
    # Tolerance 2.5 degrees: the cut lattice surface is a staircase of +-dx/2; over caps of
    # R = 10-43 dx the fit's bias measured <= 1.6 degrees for h = 3-5 dx and four lattice
    # phases. A wrong frame or a missing radius offset misses by 5-8 degrees at 150.
    assert ca.theta == pytest.approx(theta, abs=2.5)
    assert 0.0 < ca.error < 1.0  # the statistical error is small; the lattice bias dominates
    assert ca.rms_residual < 0.5 * DX
    R = cap_radius(theta, 10.0 * DX)
    # R itself is ill-determined for a flat cap (R and the centre height trade off along
    # constant theta), hence 6 %
    assert ca.radius == pytest.approx(R, rel=0.06)
    assert ca.contact_radius == pytest.approx(R * math.sin(math.radians(theta)), abs=1.0 * DX)


@pytest.mark.parametrize("theta", THETAS)
def test_height_radius_angle_of_lattice_cap(caps, theta):
    p, snaps = caps
    ca = A.contact_angle_height_radius(snaps[theta], p, wall=0.0)
    # H and a are known to +-dx/2 each (propagated error ~3 degrees); measured bias <= 1.9
    assert ca.theta == pytest.approx(theta, abs=3.0)
    assert ca.error == pytest.approx(2.0 * math.degrees(0.5 * DX / math.hypot(ca.height, ca.contact_radius)), rel=1e-9)


def test_cap_fit_in_a_tilted_frame_equals_the_flat_one(caps):
    p, snaps = caps
    snap = snaps[60.0]
    # the same surface particles in both frames (the centroid criterion sees the periodic box)
    surf = A.free_surface_mask(snap, p)
    flat = A.contact_angle_cap_fit(snap, p, wall=0.0, surface=surf)
    flat_ar = A.advancing_receding_angles(snap, p, wall=0.0)
    # rotate the whole frame by 35 degrees about y: wall, particles and flow direction
    a = math.radians(35.0)
    Q = np.array([[math.cos(a), 0.0, math.sin(a)], [0.0, 1.0, 0.0], [-math.sin(a), 0.0, math.cos(a)]])
    off = np.array([1e-3, -2e-3, 5e-4])
    rot = make_snapshot(snap.positions @ Q.T + off, snap.types, number_density=snap.number_density)
    wall = A.WallPlane(tuple(off), tuple(Q @ [0.0, 0.0, 1.0]))
    tilted = A.contact_angle_cap_fit(rot, p, wall=wall, surface=surf)
    tilted_ar = A.advancing_receding_angles(rot, p, wall=wall, flow_direction=Q @ [1.0, 0.0, 0.0])
    assert tilted.theta == pytest.approx(flat.theta, abs=1e-6)
    assert tilted_ar.advancing == pytest.approx(flat_ar.advancing, abs=1e-6)
    assert tilted_ar.receding == pytest.approx(flat_ar.receding, abs=1e-6)
    # the wall plane from the solids is the one the caps were built on
    plane = A.wall_plane_from_solids(snap, p)
    assert plane.point[2] == pytest.approx(0.0, abs=1e-15) and plane.normal == (0.0, 0.0, 1.0)


def test_droplet_geometry_of_hemisphere(caps):
    p, snaps = caps
    g = A.droplet_geometry(snaps[90.0], p, wall=0.0)
    R = cap_radius(90.0, 10.0 * DX)
    assert g.height == pytest.approx(R, abs=0.5 * DX)
    assert g.contact_length == pytest.approx(2.0 * R, abs=1.0 * DX)
    assert g.contact_width == pytest.approx(2.0 * R, abs=1.0 * DX)
    assert g.contact_radius == pytest.approx(R, abs=0.5 * DX)
    assert g.volume == pytest.approx(2.0 / 3.0 * math.pi * R**3, rel=0.02)
    assert g.centre_of_mass[2] == pytest.approx(3.0 / 8.0 * R, rel=0.03)  # hemisphere centroid


@pytest.mark.parametrize("theta", THETAS)
def test_advancing_receding_of_symmetric_cap(theta):
    p = make_params(4.0)
    x, types = sessile_cap(p, theta, 16.0)
    ar = A.advancing_receding_angles(make_snapshot(x, types), p, wall=0.0)
    # Half-outline circle fits through the staircase profile of a 16 dx droplet: worst error
    # measured 2.1 degrees over four lattice phases, so 3 degrees.
    assert ar.advancing == pytest.approx(theta, abs=3.0)
    assert ar.receding == pytest.approx(theta, abs=3.0)
    a = cap_radius(theta, 16.0 * DX) * math.sin(math.radians(theta))
    assert ar.front - 0.3 * DX == pytest.approx(a, abs=1.0 * DX)
    assert ar.rear - 0.3 * DX == pytest.approx(-a, abs=1.0 * DX)


@pytest.mark.parametrize("theta", (60.0, 90.0, 120.0))
def test_advancing_receding_of_a_jittered_cap_agree_on_both_sides(theta):
    """A relaxed droplet is no lattice: with its fluid particles displaced by up to 0.3 dx (seeded), a column of the
    symmetry slab can straddle the cut that separates the two sides. Such columns used to give outline points deep
    inside the droplet (a sessile droplet at rest read 131 deg on one side and 87 on the other); now both sides of
    a symmetric cap read its angle in every direction along the wall."""
    p = make_params(4.0)
    x, types = sessile_cap(p, theta, 16.0)
    worst = 0.0
    for seed in range(4):
        xj = x.copy()
        fluid = types == 0
        xj[fluid] += np.random.default_rng(seed).uniform(-0.3, 0.3, size=(int(fluid.sum()), 3)) * DX
        xj[fluid, 2] = np.maximum(xj[fluid, 2], 0.2 * DX)  # none pushed into the wall
        for d in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 0.0)):
            ar = A.advancing_receding_angles(make_snapshot(xj, types), p, wall=0.0, flow_direction=d)
            worst = max(worst, abs(ar.advancing - theta), abs(ar.receding - theta))
    assert worst < 4.0  # measured 1.8-2.7 deg (before the fix: failed at 60, 90 and 120 deg)


@pytest.mark.parametrize("front, rear", [(110.0, 70.0), (100.0, 60.0), (80.0, 40.0)])
def test_advancing_receding_of_asymmetric_droplet(front, rear):
    # front half (x > x_c) a cap of angle `front`, rear half one of angle `rear`, both on the
    # same contact circle of radius 18 dx: a pinned droplet with known angles on each side
    p = make_params(4.0)
    a = 18.0 * DX
    pieces = [
        (front, a / math.sin(math.radians(front)), lambda u: u >= 0.0),
        (rear, a / math.sin(math.radians(rear)), lambda u: u < 0.0),
    ]
    x, types = lattice_caps(p, pieces)
    ar = A.advancing_receding_angles(make_snapshot(x, types), p, wall=0.0)
    # worst error measured 4.0 degrees over four lattice phases (the half-outlines are shorter)
    assert ar.advancing == pytest.approx(front, abs=5.0)
    assert ar.receding == pytest.approx(rear, abs=5.0)
    assert ar.advancing - ar.receding == pytest.approx(front - rear, abs=6.0)
    line = A.advancing_receding_angles(make_snapshot(x, types), p, wall=0.0, method="line", fit_radius=2.0 * p.h)
    assert line.advancing > line.receding  # the secant angles order the same way


# ----------------------------------------------------------------------------------------------
# terminal velocity, oscillation
# ----------------------------------------------------------------------------------------------


def test_terminal_velocity_plateau_of_exponential_approach():
    rng = np.random.default_rng(3)
    U, tau = 2.0e-2, 1.0e-2
    t = np.linspace(0.0, 10.0 * tau, 400)
    u = U * (1.0 - np.exp(-t / tau)) + rng.normal(0.0, 1e-3 * U, t.size)
    pl = A.terminal_velocity(t, u)
    assert pl.reached
    assert pl.value == pytest.approx(U, rel=2e-3)
    assert pl.asymptote == pytest.approx(U, rel=2e-3)
    assert pl.tau == pytest.approx(tau, rel=0.03)
    # two relaxation times: still 13 % short and rising, so no plateau; the fit extrapolates
    short = t <= 2.0 * tau
    pl2 = A.terminal_velocity(t[short], u[short])
    assert not pl2.reached
    assert pl2.value < 0.9 * U
    assert pl2.asymptote == pytest.approx(U, rel=0.01)


def test_terminal_velocity_rejects_bad_series():
    with pytest.raises(ValueError, match="increase strictly"):
        A.terminal_velocity([0, 1, 1, 2, 3, 4, 5, 6, 7], np.ones(9))
    with pytest.raises(ValueError, match="window = 0.9"):
        A.terminal_velocity(np.arange(20.0), np.ones(20), window=0.9)


@pytest.mark.parametrize("window", [0.1, 0.2, 0.25, 0.3, 0.5])
def test_plateau_samples_is_the_fewest_evenly_spaced_samples_that_suffice(window):
    """With plateau_samples(window) or more evenly spaced samples over any span terminal_velocity judges the plateau
    (a sample on a window's edge counts to it whatever the round-off); with one fewer it says how many it needs."""
    n = A.plateau_samples(window)
    for t0, span in ((0.0, 1.0), (0.0123, 3.7e-3), (5.0, 7.3)):
        for m in range(n, n + 51):
            t = np.linspace(t0, t0 + span, m)
            A.terminal_velocity(t, 1.0 - np.exp(-t), window=window)
        if n > 8:
            t = np.linspace(t0, t0 + span, n - 1)
            with pytest.raises(ValueError, match=rf"{n - 1} samples: .*take at least {n}"):
                A.terminal_velocity(t, 1.0 - np.exp(-t), window=window)
    assert A.plateau_samples(0.2) == 14


@pytest.mark.parametrize("method, tol", [("fit", 0.01), ("zero_crossing", 0.01), ("fft", 0.01)])
def test_oscillation_period_of_damped_signal(method, tol):
    rng = np.random.default_rng(11)
    T, gamma = 2.3e-3, 250.0
    t = np.linspace(0.0, 5.0 * T, 400)
    s = 0.01 + 0.08 * np.exp(-gamma * t) * np.cos(2.0 * math.pi * t / T + 0.7) + rng.normal(0.0, 1e-3, t.size)
    osc = A.oscillation_period(t, s, method=method)
    assert osc.period == pytest.approx(T, rel=tol)
    if method == "fit":
        assert osc.period == pytest.approx(T, rel=1e-3)
        assert osc.damping_rate == pytest.approx(gamma, rel=0.02)
        assert osc.period_error < 1e-3 * T


def test_l2_period_of_oscillating_lattice_droplet_gives_sigma():
    # a lattice droplet stretched along z by the l = 2 mode, eps(t) = eps0 exp(-gamma t) cos(omega t),
    # with the Rayleigh-Lamb period of water at R = 1 mm
    rho, sigma, mu = 1000.0, 0.0728, 1.0e-3
    x = lattice_ball(10.0)
    R = (3.0 * len(x) / (4.0 * math.pi)) ** (1.0 / 3.0) * DX
    T = A.l2_period(sigma, rho, R, viscosity=mu)
    gamma = 5.0 * mu / (rho * R * R)
    t = np.linspace(0.0, 4.0 * T, 160)
    eps = 0.1 * np.exp(-gamma * t) * np.cos(2.0 * math.pi * t / T)
    frames = np.stack([x * np.array([(1 + e) ** -0.5, (1 + e) ** -0.5, 1 + e]) for e in eps])
    D = A.l2_shape_measure(frames)
    assert D[0] == pytest.approx(0.1, rel=0.02)  # D = eps to first order
    assert A.l2_shape_measure(x) == pytest.approx(0.0, abs=1e-12)
    osc = A.oscillation_period(t, D)
    assert osc.period == pytest.approx(T, rel=0.01)
    sig = A.sigma_from_l2_period(osc.period, rho, R, damping_rate=osc.damping_rate)
    assert sig == pytest.approx(sigma, rel=0.01)
    # undamped inversion: omega^2 = 8 sigma / (rho R^3) exactly
    assert A.sigma_from_l2_period(A.l2_period(sigma, rho, R), rho, R) == pytest.approx(sigma, rel=1e-12)


# ----------------------------------------------------------------------------------------------
# mechanical pressure
# ----------------------------------------------------------------------------------------------


def test_cosine_virial_constant():
    # (2 pi / 3) int_0^1 q^3 cos(3 pi q / 2) dq by brute quadrature
    q = np.linspace(0.0, 1.0, 200001)
    c = 2.0 * math.pi / 3.0 * np.trapezoid(q**3 * np.cos(1.5 * math.pi * q), q)
    assert A.COSINE_VIRIAL_CONSTANT == pytest.approx(c, rel=1e-9)
    assert A.COSINE_VIRIAL_CONSTANT == pytest.approx(-0.29888, abs=1e-5)  # model.md: -0.299
    assert A.pair_virial_constant(make_params(4.0)) == A.COSINE_VIRIAL_CONSTANT


@pytest.mark.parametrize("ratio, lattice_constant", [(3.0, -0.28542), (4.0, -0.30208), (5.0, -0.29746)])
def test_pair_virial_of_uniform_lattice(ratio, lattice_constant):
    s_ff = 2.0e-7
    p = make_params(ratio, s_ff=s_ff)
    k = int(3 * ratio) + 2
    ax = np.arange(-k, k + 1) * DX
    x = np.stack(np.meshgrid(ax, ax, ax, indexing="ij"), axis=-1).reshape(-1, 3)
    n = 1.0 / DX**3
    N = len(x)
    rng = np.random.default_rng(5)
    v = rng.normal(0.0, 1e-3, (N, 3))
    snap = make_snapshot(x, np.zeros(N, dtype=np.int32), number_density=np.full(N, n), pressure=np.full(N, 40.0), velocities=v)
    pr = A.probe_pressure(snap, p, radius=1.5 * p.h, centre=(0.0, 0.0, 0.0))
    # every probe particle sees a full lattice: the virial is the per-particle lattice sum
    # (n / 6) sum_j s phi(r_j) r_j, against the continuum C s n^2 h^4 with C = -0.29888
    c_lat = pr.pair_virial / (s_ff * n * n * p.h**4)
    assert c_lat == pytest.approx(lattice_constant, abs=5e-5)
    assert c_lat == pytest.approx(A.COSINE_VIRIAL_CONSTANT, rel=0.05 if ratio == 3.0 else 0.015)
    assert pr.eos == pytest.approx(40.0, rel=1e-12)
    inside = np.linalg.norm(x, axis=1) < 1.5 * p.h
    m = p.type_mass(0)
    dv = v[inside] - v[inside].mean(axis=0)
    assert pr.kinetic == pytest.approx(m * np.sum(dv * dv) / (3.0 * inside.sum() / n), rel=1e-9)
    assert pr.total == pytest.approx(pr.eos + pr.pair_virial + pr.kinetic, rel=1e-12)
    assert pr.count == inside.sum() and pr.volume == pytest.approx(inside.sum() / n, rel=1e-12)


def test_cylindrical_probe_across_a_periodic_axis():
    """A cylinder probe spanning a periodic y reads the uniform lattice's pressure exactly as a
    ball does (every probe particle has the same full lattice sum), its geometric volume is
    pi r^2 L, and it is refused along an axis that is not periodic."""
    ratio, s_ff = 3.0, 2.0e-7
    k, ny = 12, 12  # L = 12 dx = 4 h
    dom = Domain((-(k + 0.5) * DX, 0.0, -(k + 0.5) * DX), ((k + 0.5) * DX, ny * DX, (k + 0.5) * DX), (False, True, False))
    p = make_params(ratio, s_ff=s_ff, domain=dom)
    ax = np.arange(-k, k + 1) * DX
    X, Y, Z = np.meshgrid(ax, (np.arange(ny) + 0.5) * DX, ax, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    n = 1.0 / DX**3
    N = len(x)
    snap = make_snapshot(x, np.zeros(N, dtype=np.int32), number_density=np.full(N, n), pressure=np.full(N, 40.0))
    r = 1.5 * p.h
    cyl = A.probe_pressure(snap, p, radius=r, centre=(0.0, 0.3 * DX, 0.0), axis=1)
    ball = A.probe_pressure(snap, p, radius=r, centre=(0.0, 6.5 * DX, 0.0))
    inside = np.hypot(x[:, 0], x[:, 2]) < r
    assert cyl.count == inside.sum() > ball.count and cyl.axis == 1 and ball.axis is None
    assert cyl.pair_virial == pytest.approx(ball.pair_virial, rel=1e-9)
    assert cyl.pair_virial / (s_ff * n * n * p.h**4) == pytest.approx(-0.28542, abs=5e-5)  # the h/dx = 3 lattice sum
    assert cyl.eos == pytest.approx(40.0, rel=1e-12)
    geo = A.probe_pressure(snap, p, radius=r, centre=(0.0, 0.0, 0.0), axis=1, volume="geometric")
    assert geo.volume == pytest.approx(math.pi * r * r * ny * DX, rel=1e-12)
    old = A.probe_pressure(snap, p, radius=r, centre=(0.0, 0.0, 0.0), axis=1, volume="sphere")  # the older name
    assert (old.volume, old.eos, old.pair_virial) == (geo.volume, geo.eos, geo.pair_virial)
    assert A.in_probe(x, (0.0, 0.0, 0.0), r, axis=1, domain=dom).sum() == inside.sum()
    with pytest.raises(ValueError, match="periodic along"):
        A.probe_pressure(snap, p, radius=r, centre=(0.0, 0.0, 0.0), axis=0)


def test_pair_virial_sign_follows_interaction():
    # a purely attractive neighbour shell (h/3 < r < h) gives negative pressure, repulsive positive
    p = make_params(4.0, s_ff=1.0e-6)
    x = np.array([[0.0, 0.0, 0.0], [0.5 * p.h, 0.0, 0.0], [0.0, 0.2 * p.h, 0.0]])
    snap = make_snapshot(x[:2], np.zeros(2, dtype=np.int32), number_density=np.full(2, 1.0 / DX**3))
    assert A.probe_pressure(snap, p, radius=0.1 * p.h, centre=(0, 0, 0)).pair_virial < 0.0
    snap = make_snapshot(x[[0, 2]], np.zeros(2, dtype=np.int32), number_density=np.full(2, 1.0 / DX**3))
    assert A.probe_pressure(snap, p, radius=0.1 * p.h, centre=(0, 0, 0)).pair_virial > 0.0


# ----------------------------------------------------------------------------------------------
# films
# ----------------------------------------------------------------------------------------------


def test_film_behind_droplet_is_detected_and_weighed():
    p = make_params(4.0)
    theta, R0 = 60.0, 10.0
    R = cap_radius(theta, R0 * DX)
    a = R * math.sin(math.radians(theta))
    c0 = np.array([0.3 * DX, 0.1 * DX, -R * math.cos(math.radians(theta))])
    drop, _ = sessile_cap(p, theta, R0)
    drop = drop[drop[:, 2] > 0.0]
    # one-layer trailing film, 9 rows wide, from the rear of the droplet back 40 dx (joined to it)
    rows = 9
    xs = np.arange(-int(a / DX) - 40, 0) * DX
    ys = (np.arange(rows) - rows // 2) * DX
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    film = np.stack([X.ravel(), Y.ravel(), np.full(X.size, 0.5 * DX)], axis=1)
    film = film[np.linalg.norm(film - c0, axis=1) > R]  # where the droplet is not
    # a two-layer patch ahead of the droplet, well separated
    px, py, pz = np.meshgrid(np.arange(3) * DX + a + 20 * DX, np.arange(3) * DX, np.array([0.5, 1.5]) * DX, indexing="ij")
    patch = np.stack([px.ravel(), py.ravel(), pz.ravel()], axis=1)
    wall = wall_block(a + 50 * DX, p, y_half_width=12 * DX)
    x = np.vstack([drop, film, patch, wall])
    types = np.r_[np.zeros(len(drop) + len(film) + len(patch), dtype=np.int32), np.ones(len(wall), dtype=np.int32)]
    f = A.detect_film(make_snapshot(x, types), p, wall=0.0)
    idx = np.flatnonzero(f.film)
    nd, nf = len(drop), len(film)
    assert not np.any(idx < nd)  # no droplet particle, not even of its thin rim, is film
    assert np.all(f.body[:nd])  # the body holds the whole droplet
    assert np.all(f.film[nd + nf : nd + nf + len(patch)])  # the separate patch is film
    # every film particle farther than margin (2 h) + 1 dx from the droplet's footprint is found
    far = np.hypot(film[:, 0] - c0[0], film[:, 1] - c0[1]) > a + 2.0 * p.h + DX
    assert np.all(f.film[nd : nd + nf][far])
    m = p.type_mass(0)
    assert f.mass == pytest.approx(m * len(idx), rel=1e-12)
    # mass per unit length: 9 particles per dx of length in the trail, one layer thick
    trail = f.profile[: 30 // 4]  # the first 7 bins of h = 4 dx lie wholly in the trail
    assert np.allclose(trail, rows * m / DX, rtol=1e-12)
    # columns one layer thick (trail) and two (patch): thickness dx and 2 dx
    n_trail = int(np.sum(f.film[nd : nd + nf]))
    assert f.thickness == pytest.approx((n_trail * DX + len(patch) * 2 * DX) / len(idx), rel=1e-9)
    one_layer = A.detect_film(make_snapshot(x, types), p, wall=0.0, layers=1)
    assert not np.any(one_layer.film[nd + nf : nd + nf + len(patch)])  # two layers: not a one-layer film


def _relaxed_sessile():
    """A 1 uL water droplet of scenes/sessile_droplet.py at h/dx = 4, 2 ms after its relaxation (CPU run; fluid only,
    the wall plane at z = 0)."""
    d = np.load(Path(__file__).parent / "data" / "relaxed_sessile_hdx4.npz")
    x = d["positions"].astype(np.float64)
    return make_snapshot(x, np.zeros(len(x), dtype=np.int32)), make_params(4.0)


def test_nearest_neighbour_distances_on_the_lattice_and_a_pair():
    p = make_params(4.0)
    g = np.stack(np.meshgrid(*(np.arange(6) * DX,) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    assert np.allclose(A.nearest_neighbour_distances(make_snapshot(g, np.zeros(len(g))), p), DX, rtol=1e-12)
    x = np.vstack([g, g[:1] + [0.3 * DX, 0.0, 0.0]])  # a particle 0.3 dx from a corner
    d = A.nearest_neighbour_distances(make_snapshot(x, np.zeros(len(x))), p)
    assert d[0] == pytest.approx(0.3 * DX) and d[-1] == pytest.approx(0.3 * DX)
    lone = A.nearest_neighbour_distances(make_snapshot(np.array([[0.0, 0.0, 0.0], [2.0 * p.h, 0.0, 0.0]]), [0, 0]), p)
    assert np.all(np.isinf(lone))  # no neighbour within h


def test_relaxed_droplet_is_clumped_and_one_body_at_the_cluster_link():
    snap, p = _relaxed_sessile()
    nn = A.nearest_neighbour_distances(snap, p) / DX
    assert np.median(nn) < 0.6  # clumps, not the lattice's dx
    x = snap.positions
    assert np.bincount(A.connected_components(x, 1.5 * DX))[0] < 0.7 * len(x)  # the old link split it
    assert A.cluster_link(p) == pytest.approx(0.6 * p.h)
    assert A.cluster_link(make_params(2.0)) == pytest.approx(1.5 * DX)
    assert np.all(A.connected_components(x, A.cluster_link(p)) == 0)
    film = A.detect_film(snap, p, wall=0.0)
    assert film.body.all() and not film.film.any()  # a droplet on a dry wall: all body, no film


# ----------------------------------------------------------------------------------------------
# dimensionless numbers
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("microlitres, bo", [(5, 0.39), (10, 0.63), (20, 0.99), (50, 1.83)])
def test_bond_numbers_of_water_droplets(microlitres, bo):
    info = {"rho": 1000.0, "mu": 1.0e-3, "sigma": 0.0728, "g": (0.0, 0.0, -9.81), "volume": microlitres * 1e-9}
    out = A.dimensionless_numbers(info, velocity=5e-3)
    assert out["Bo"] == pytest.approx(bo, abs=0.006)  # model.md sec. 9 table
    assert out["Ca"] == pytest.approx(1e-3 * 5e-3 / 0.0728, rel=1e-12)
    assert out["Re"] == pytest.approx(1000.0 * 5e-3 * (microlitres * 1e-9) ** (1 / 3) / 1e-3, rel=1e-12)


def test_dimensionless_numbers_from_scene_info_layout():
    info = {
        "fluid": {"rho_kg_m3": 1000.0, "mu_pa_s": 1.0e-3, "sigma_target_n_m": 0.0728},
        "gravity_m_s2": 9.81,
        "fluid_volume_ul": 10.0,
    }
    out = A.dimensionless_numbers(info, velocity=1e-2)
    assert out["Bo"] == pytest.approx(0.63, abs=0.006)
    # an explicit (calibrated) sigma overrides the scene's target
    assert A.dimensionless_numbers(info, velocity=1e-2, sigma=0.0364)["Bo"] == pytest.approx(2.0 * out["Bo"], rel=1e-12)


def test_dimensionless_numbers_name_bad_values():
    assert math.isnan(A.dimensionless_numbers({"rho": 1e3, "sigma": 0.07, "g": 9.81, "volume": 1e-9})["Ca"])
    with pytest.raises(ValueError, match="surface_tension = -0.07"):
        A.capillary_number(1e-3, 1e-3, -0.07)
    with pytest.raises(ValueError, match="missing"):
        A.dimensionless_numbers({"rho": 1e3})
    for f, args in ((A.capillary_number, (1e-3, math.nan, 0.07)), (A.reynolds_number, (1e3, math.inf, 1e-3, 1e-3))):
        with pytest.raises(ValueError, match="velocity = (nan|inf) m/s; it must be a finite number"):
            f(*args)


def test_a_non_finite_particle_is_named_not_averaged(caps):
    """One NaN position or velocity among the fluid particles is an error that counts them, not a NaN result."""
    p, snaps = caps
    snap = snaps[90.0]
    x = np.array(snap.positions, dtype=np.float64)
    fluid = np.flatnonzero(np.asarray(snap.types) == 0)
    x[fluid[3], 2] = np.nan
    bad = make_snapshot(x, snap.types)
    for f in (A.centre_of_mass, A.droplet_geometry, A.contact_angle_cap_fit):
        with pytest.raises(ValueError, match=r"1 of the \d+ selected fluid particles have non-finite positions"):
            f(bad, p, wall=0.0) if f is not A.centre_of_mass else f(bad, p)
    v = np.zeros_like(x)
    v[fluid[0], 0] = np.inf
    with pytest.raises(ValueError, match="non-finite velocities"):
        A.centre_of_mass_velocity(make_snapshot(np.asarray(snap.positions), snap.types, velocities=v), p)
    # the probe pressure: a NaN pressure, number density or velocity in the probe, or a NaN position anywhere
    good = np.asarray(snap.positions)
    centre = good[fluid].mean(axis=0)
    n0 = np.full(len(good), 1.0 / DX**3)
    for field, match in (("pressure", "pressure"), ("number_density", "number density"), ("velocities", "velocities")):
        kw = {"number_density": n0.copy(), "pressure": np.zeros(len(good)), "velocities": np.zeros_like(good)}
        nearest = fluid[np.argmin(np.linalg.norm(good[fluid] - centre, axis=1))]
        kw[field][nearest] = np.nan
        with pytest.raises(ValueError, match=rf"1 of the \d+ selected fluid particles have non-finite {match}"):
            A.probe_pressure(make_snapshot(good, snap.types, **kw), p, radius=p.h, centre=centre)
    with pytest.raises(ValueError, match="non-finite positions"):
        A.probe_pressure(make_snapshot(x, snap.types, number_density=n0), p, radius=p.h, centre=centre)
    with pytest.raises(ValueError, match="no fluid particle"):  # no fluid at all: named, not a numpy error
        A.probe_pressure(make_snapshot(good, np.ones(len(good)), number_density=n0), p, radius=p.h, centre=centre)


@pytest.mark.parametrize("method", ["fit", "zero_crossing", "fft"])
def test_oscillation_period_refuses_a_signal_without_a_period(method):
    """A monotone ramp, a decay without a swing and a constant have no period: every method says so (the fft's
    spectral peak and the fit used to return a period for them); a coarsely sampled sine, a strongly damped one of
    1.5 periods and a noisy damped one still get theirs."""
    t = np.linspace(0.0, 1e-2, 200)
    for s, match in ((3.0 * t, "crosses its mean 1 times|no oscillation found"),
                     (np.exp(-t / 3e-3), "crosses its mean 1 times|no oscillation found"),
                     (np.full_like(t, 0.2), "constant")):
        with pytest.raises(ValueError, match=match):
            A.oscillation_period(t, s, method=method)
    if method == "fit":
        T = 1.0
        for t, s, tol in ((np.arange(0.0, 5.0, T / 6.0), np.cos(2.0 * math.pi * np.arange(0.0, 5.0, T / 6.0)), 1e-6),
                          (np.linspace(0.0, 1.5, 60), 2.0 + np.exp(-np.linspace(0.0, 1.5, 60) / 0.3)
                           * np.cos(2.0 * math.pi * np.linspace(0.0, 1.5, 60) + math.pi / 2.0), 1e-6)):
            assert A.oscillation_period(t, s).period == pytest.approx(T, rel=tol)
        rng = np.random.default_rng(0)
        t = np.linspace(0.0, 5.0, 200)
        s = 2.0 + np.exp(-t) * np.cos(2.0 * math.pi * t) + 0.3 * rng.normal(size=t.size)
        assert A.oscillation_period(t, s).period == pytest.approx(T, rel=0.1)  # measured: 1.044 T


def test_a_snapshot_with_types_the_parameters_lack_is_refused():
    """Parameters of another run (fewer types than the snapshot's) are named, not read as 'no fluid'."""
    p = make_params(4.0)  # types 0 (water) and 1 (wall)
    x = np.zeros((3, 3)) + np.arange(3)[:, None] * DX
    with pytest.raises(ValueError, match=r"particle types \[3\] and the parameters only types 0-1"):
        A.centre_of_mass(make_snapshot(x, [0, 1, 3]), p)
    assert A.fluid_mask(make_snapshot(x, [0, 1, -1]), p).tolist() == [True, False, False]  # a source reserve
