"""Scene building: wall layers, fluid placement, droplet volumes, films, parameters, errors (warpsph.scene)."""

import math

import numpy as np
import pytest

from warpsph import heightfield as hf
from warpsph import scene as sc
from warpsph.params import lattice_number_density

DX = 1.0e-4  # lattice spacing [m]
NCOL = 32  # lattice columns per side of the test domains


def make_builder(*, z_lower=-1.5e-3, z_upper=2.5e-3, h_over_dx=3.0, contact_angles=90.0, periodic=True, n=NCOL, **kw):
    dom = sc.lattice_domain(DX, (0.0, 0.0, z_lower), (n * DX, n * DX, z_upper), periodic=(periodic, periodic, False))
    p = sc.water_parameters(DX, h_over_dx=h_over_dx, contact_angles=contact_angles, domain=dom, **kw)
    return sc.SceneBuilder(p)


def lattice_index(b, positions):
    return np.rint((positions - b.origin) / b.params.dx).astype(np.int64)


def split(scene):
    fluid = np.isin(scene.particles.types, scene.params.fluid_type_ids)
    return scene.particles.positions[~fluid], scene.particles.positions[fluid]


SURFACES = {
    "flat": lambda: hf.flat(NCOL, NCOL, DX, height=0.37 * DX, periodic=True),
    # max slope 2 pi A / lambda = 3.8 (75 degrees): the steep case of the no-gap rule
    "steep_sinusoid": lambda: hf.sinusoid(4 * NCOL, 4 * NCOL, DX / 4, amplitude=5e-4, wavelength=(8 * DX, 16 * DX)),
    "rough": lambda: hf.self_affine(2 * NCOL, 2 * NCOL, DX / 2, rms=1.5e-4, hurst=0.75, seed=3),
}


def check_wall(b, scene, surface, side="lower"):
    """Every lattice point on the solid side within h of a free lattice point is solid, and
    each column's layer is at least h thick."""
    p = b.params
    h = p.h
    solid, _ = split(scene)
    solid = solid[solid[:, 2] <= surface.height_at(solid[:, 0], solid[:, 1]) + 1e-9 * DX]  # this wall only
    sidx = lattice_index(b, solid)
    nx, ny, nz = b.shape
    key = lambda i: (i[:, 2] * ny + i[:, 1]) * nx + i[:, 0]
    skeys = np.sort(key(sidx))
    X, Y = b.column_coordinates()
    zs = surface.height_at(X, Y)
    kz = (zs - b.origin[2]) / DX
    # Per column: a contiguous layer ending at the surface, at least h thick.
    cnt = np.zeros((ny, nx), dtype=np.int64)
    np.add.at(cnt, (sidx[:, 1], sidx[:, 0]), 1)
    kmax = np.full((ny, nx), -1)
    np.maximum.at(kmax, (sidx[:, 1], sidx[:, 0]), sidx[:, 2])
    kmin = np.full((ny, nx), nz)
    np.minimum.at(kmin, (sidx[:, 1], sidx[:, 0]), sidx[:, 2])
    assert np.all(kmax - kmin + 1 == cnt), "a column of the wall has a hole"
    assert cnt.min() * DX >= h
    if side == "lower":
        assert np.all(kmax <= kz + 1e-9) and np.all(kmax > kz - 1.0 - 1e-9)
    # Free points near the surface, and every solid-side point within h of them.
    k = np.arange(nz)
    K = k[None, None, :]
    below = K <= kz[:, :, None] + 1e-9
    near = np.abs(K - kz[:, :, None]) * DX <= 2 * h + (surface.max - surface.min)
    jj, ii, kk = np.nonzero(~below & near)
    free = np.stack([ii, jj, kk], axis=1)
    r = int(math.ceil(h / DX))
    o = np.stack(np.meshgrid(*(np.arange(-r, r + 1),) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    o = o[(o**2).sum(axis=1) * DX * DX < h * h]
    pts = (free[:, None, :] + o[None, :, :]).reshape(-1, 3)
    pts[:, 0] %= nx
    pts[:, 1] %= ny
    pts = pts[(pts[:, 2] >= 0) & (pts[:, 2] < nz)]
    pts = pts[pts[:, 2] <= kz[pts[:, 1], pts[:, 0]] + 1e-9]
    missing = ~np.isin(np.unique(key(pts)), skeys)
    assert not missing.any(), f"{int(missing.sum())} wall points missing within h of the fluid side"


@pytest.mark.parametrize("name", sorted(SURFACES))
def test_wall_is_at_least_h_thick_and_fluid_stays_out(name):
    surface = SURFACES[name]()
    b = make_builder()
    b.add_wall(surface)
    N = b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5, contact_angle=90.0)
    b.add_film(2 * DX, region=(0.0, 6 * DX, 0.0, 32 * DX))
    scene = b.build(name, t_end=1e-3)
    check_wall(b, scene, surface)
    solid, fluid = split(scene)
    # No fluid particle inside the wall: above the surface at its own (x, y), on no solid site.
    assert np.all(fluid[:, 2] > surface.height_at(fluid[:, 0], fluid[:, 1]))
    fk, sk = (lattice_index(b, a) for a in (fluid, solid))
    kf = {tuple(v) for v in fk.tolist()}
    assert not kf & {tuple(v) for v in sk.tolist()}
    # Positions are exactly on the lattice.
    np.testing.assert_allclose(b.positions(fk), fluid, atol=1e-12)
    assert scene.info["bodies"][0]["count"] == N


def test_steep_sinusoid_is_thickened_where_flat_rule_would_leave_gaps():
    surface = SURFACES["steep_sinusoid"]()
    assert surface.max_slope > 3.0
    b = make_builder()
    n = b.add_wall(surface)
    # A plain vertical layer of depth h + dx would hold about (h + dx) / dx points per column.
    assert n > 1.5 * NCOL * NCOL * (b.params.h + DX) / DX


def test_upper_wall_of_a_fracture_and_fluid_between():
    lower = hf.self_affine(NCOL, NCOL, DX, rms=1e-4, seed=1)
    upper = hf.fracture_pair(lower, 8e-4, mismatch_length=NCOL * DX / 4, seed=2)
    b = make_builder(z_lower=-1.2e-3, z_upper=2.2e-3)
    b.add_wall(lower, side="lower")
    b.add_wall(upper, side="upper")
    b.add_box((0.0, 0.0, -1e-3), (10 * DX, NCOL * DX, 2e-3))
    scene = b.build("fracture", t_end=1e-3)
    check_wall(b, scene, lower)
    _, fluid = split(scene)
    assert np.all(fluid[:, 2] > lower.height_at(fluid[:, 0], fluid[:, 1]))
    assert np.all(fluid[:, 2] < upper.height_at(fluid[:, 0], fluid[:, 1]))
    # The box fills the gap: its volume is the mean aperture times the area, to within a layer.
    vol = scene.info["bodies"][0]["volume_ul"] * 1e-9
    area = 10 * DX * NCOL * DX  # the box [0, 10 dx] covers the columns at 0.5 dx .. 9.5 dx
    assert abs(vol / area - 8e-4) < 1.5 * DX
    assert len(scene.info["walls"]) == 2 and scene.info["walls"][1]["side"] == "upper"


@pytest.mark.parametrize("volume", [0.2, 0.5, 1.0, 2.0, 5.0])
@pytest.mark.parametrize("theta", [30.0, 90.0, 150.0, 180.0])
def test_droplet_volume_from_count_within_2_percent(volume, theta):
    b = make_builder(n=64, z_upper=3.0e-3)
    b.add_wall(hf.flat(8, 8, DX))
    N = b.add_droplet(x=31.3 * DX, y=30.0 * DX, volume_ul=volume, contact_angle=theta)
    assert abs(N * DX**3 * 1e9 / volume - 1.0) < 0.02
    scene = b.build("drop", t_end=1e-3)
    d = scene.info["bodies"][0]
    assert abs(d["volume_ul"] / volume - 1.0) < 0.02
    _, fluid = split(scene)
    # A cap of curvature radius R and angle theta: height R (1 - cos theta), base one layer
    # above the top wall particle.
    R = sc.cap_radius(volume * 1e-9, theta)
    height = fluid[:, 2].max() - fluid[:, 2].min() + DX
    assert abs(height - R * (1 - math.cos(math.radians(theta)))) <= 1.01 * DX
    assert fluid[:, 2].min() == pytest.approx(0.5 * DX, abs=1e-12)


@pytest.mark.parametrize("theta", [30.0, 90.0, 140.0])
def test_droplet_domain_holds_the_cap_clear_of_its_images(theta):
    volume, h = 2.0e-9, 4.0 * DX  # m^3, m
    R = sc.cap_radius(volume, theta)
    a = sc.cap_half_width(volume, theta)
    assert a == pytest.approx(R * math.sin(math.radians(theta)) if theta < 90.0 else R, rel=1e-12)
    dom = sc.droplet_domain(DX, h, volume, theta)
    size = np.subtract(dom.upper, dom.lower)
    assert dom.periodic == (True, True, False)
    for axis in (0, 1):  # whole lattice spacings within half a spacing of 2 a + 6 h
        assert size[axis] / DX == pytest.approx(round(size[axis] / DX), abs=1e-9)
        assert abs(size[axis] - (2.0 * a + 6.0 * h)) <= 0.5 * DX + 1e-15
    assert dom.lower[2] == pytest.approx(-2.0 * h - 2.0 * DX)
    assert dom.upper[2] == pytest.approx(R * (1.0 - math.cos(math.radians(theta))) + max(R, 10.0 * h))
    long = sc.droplet_domain(DX, h, volume, theta, length=5.0e-3, width=4.0e-3)
    assert (long.upper[0], long.upper[1]) == pytest.approx((5.0e-3, 4.0e-3), abs=0.5 * DX)


def test_droplet_by_radius_and_free_sphere():
    b = make_builder(n=48)
    b.add_wall(hf.flat(4, 4, DX, height=-0.9e-3))
    N = b.add_droplet(x=24 * DX, y=24 * DX, radius=8 * DX, z=1e-3)
    assert abs(N * DX**3 / (4 / 3 * math.pi * (8 * DX) ** 3) - 1) < 0.02
    scene = b.build("sphere", t_end=1e-3)
    _, fluid = split(scene)
    centre = fluid.mean(axis=0)
    np.testing.assert_allclose(centre, [24 * DX, 24 * DX, 1e-3], atol=0.3 * DX)
    assert np.linalg.norm(fluid - centre, axis=1).max() <= 8 * DX * 1.02


def test_column_across_a_periodic_axis():
    """A liquid column: the same M = round(pi R^2 / dx^2) nearest points in every lattice plane
    across y, all within R + dx / 2 of its axis; only along a periodic axis, and clear of walls."""
    b = make_builder(n=40)
    b.add_wall(hf.flat(4, 4, DX, height=-0.9e-3))
    R = 9.3 * DX
    N = b.add_column(axis=1, centre=(20 * DX, 0.0, 0.6e-3), radius=R)
    M = round(math.pi * (R / DX) ** 2)
    assert N == 40 * M
    scene = b.build("column", t_end=1e-3)
    _, fluid = split(scene)
    assert len(fluid) == N
    for j in range(40):  # every plane the same cross-section
        plane = fluid[np.isclose(fluid[:, 1], (j + 0.5) * DX)]
        assert len(plane) == M
    r = np.hypot(fluid[:, 0] - 20 * DX, fluid[:, 2] - 0.6e-3)
    assert r.max() <= R + 0.5 * DX
    body = scene.info["bodies"][-1]
    assert body["kind"] == "column" and body["radius_m"] == pytest.approx(R, rel=0.01) and body["count"] == N
    with pytest.raises(ValueError, match="periodic along"):
        make_builder(periodic=False).add_column(axis=0, centre=(16 * DX, 16 * DX, 0.5e-3), radius=5 * DX)
    with pytest.raises(ValueError, match="intersects a wall"):
        b.add_column(axis=0, centre=(0.0, 20 * DX, -0.8e-3), radius=5 * DX)
    with pytest.raises(ValueError, match="radius"):
        b.add_column(axis=1, centre=(20 * DX, 0.0, 0.6e-3), radius=DX)


def test_droplet_rests_on_the_surface_whatever_its_height():
    for z0 in (-0.73e-3, 0.0, 0.41e-3, 1.26e-3):
        b = make_builder(z_lower=-2e-3, z_upper=3.5e-3)
        b.add_wall(hf.flat(4, 4, DX, height=z0))
        b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5, contact_angle=90.0)
        scene = b.build("d", t_end=1e-3)
        solid, fluid = split(scene)
        top = solid[:, 2].max()
        assert fluid[:, 2].min() == pytest.approx(top + DX, abs=1e-12)
        assert top <= z0 < top + DX


def test_film_layers_and_droplet_on_film():
    b = make_builder()
    b.add_wall(hf.flat(4, 4, DX))
    nf = b.add_film(2.2 * DX)
    assert nf == 2 * NCOL * NCOL
    b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5, contact_angle=90.0)
    scene = b.build("prewetted", t_end=1e-3)
    film, drop = scene.info["bodies"]
    assert film["layers"] == 2 and film["thickness_m"] == pytest.approx(2 * DX)
    # The droplet keeps its full count; the film gives up the sites under it.
    assert drop["count"] == round(0.5e-9 / DX**3)
    assert film["count"] + drop["count"] < nf + round(0.5e-9 / DX**3)
    _, fluid = split(scene)
    assert len({tuple(v) for v in lattice_index(b, fluid).tolist()}) == len(fluid)


def test_wall_mask_gives_patches():
    b = make_builder(contact_angles={"wetting": 30.0, "repellent": 120.0})
    wet, rep = b.params.type_index("wetting"), b.params.type_index("repellent")
    b.add_wall(hf.flat(4, 4, DX), mask=lambda x, y: np.where(x < 8 * DX, rep, wet))
    b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.3)
    scene = b.build("patches", t_end=1e-3)
    t = scene.particles.types
    x = scene.particles.positions[:, 0]
    assert np.all(x[t == rep] < 8 * DX) and np.all(x[t == wet] > 8 * DX)
    assert (t == rep).sum() * 24 == (t == wet).sum() * 8
    with pytest.raises(ValueError, match="not a solid type"):
        b2 = make_builder()
        b2.add_wall(hf.flat(4, 4, DX), mask=np.zeros(b2.column_shape, dtype=int))
    with pytest.raises(ValueError, match=r"\(3, 3\)"):
        make_builder().add_wall(hf.flat(4, 4, DX), mask=np.ones((3, 3), dtype=int))


def test_water_parameters_follow_the_first_guess_rules():
    dom = sc.lattice_domain(DX, (0, 0, -1e-3), (3e-3, 3e-3, 2e-3), periodic=(True, True, False))
    p = sc.water_parameters(DX, contact_angles={"a": 60.0, "b": 120.0}, inclination=30.0, domain=dom)
    n0 = lattice_number_density(DX, 4 * DX)
    s_ff = p.interaction[0][0]
    assert 0.0424 * s_ff * n0**2 * p.h**5 / 3 == pytest.approx(0.0728, rel=1e-12)
    assert p.interaction[0][1] / s_ff == pytest.approx(0.75)
    assert p.interaction[0][2] / s_ff == pytest.approx(0.25)
    assert sc.target_contact_angles(p) == pytest.approx({"a": 60.0, "b": 120.0})
    assert sc.target_surface_tension(p) == pytest.approx(0.0728)
    assert p.sound_speed == pytest.approx(p.min_sound_speed())
    np.testing.assert_allclose(p.gravity, [9.81 * 0.5, 0.0, -9.81 * math.sqrt(3) / 2])
    assert sc.inclination_angle(p) == pytest.approx(30.0)
    fast = sc.water_parameters(DX, domain=dom, max_speed=5.0)
    assert fast.sound_speed == pytest.approx(50.0) and fast.sound_speed > fast.min_sound_speed()
    assert p.relax_steps > 0


def test_scene_info_describes_the_experiment():
    b = make_builder(inclination=25.0)
    b.add_wall(hf.flat(4, 4, DX))
    b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5)
    s = b.build("info", t_end=2e-3, frames=7, info={"note": "x"})
    i = s.info
    assert i["inclination_deg"] == pytest.approx(25.0)
    assert i["fluid"]["rho_kg_m3"] == 1000.0 and i["fluid"]["mu_pa_s"] == 1e-3
    assert i["fluid"]["sigma_target_n_m"] == pytest.approx(0.0728)
    d = i["bodies"][0]
    V = d["volume_ul"] * 1e-9
    assert d["bond_number"] == pytest.approx(1000 * 9.81 * V ** (2 / 3) / 0.0728)
    assert d["slice"][1] - d["slice"][0] == d["count"] == len(s.particles) - i["walls"][0]["count"]
    assert (s.t_end, s.frames, i["note"]) == (2e-3, 7, "x")


# -- errors --------------------------------------------------------------------------------------


def test_errors_name_the_value():
    b = make_builder()
    b.add_wall(hf.flat(4, 4, DX))
    with pytest.raises(ValueError, match="volume_ul = 50.0 uL"):
        b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=50.0)  # wider than the domain
    with pytest.raises(ValueError, match="intersects a wall"):
        b.add_droplet(x=16 * DX, y=16 * DX, radius=5 * DX, z=2 * DX)
    with pytest.raises(ValueError, match="does not fit"):
        b.add_droplet(x=16 * DX, y=16 * DX, radius=6 * DX, z=2.2e-3)  # through the domain top
    with pytest.raises(ValueError, match="thickness = 0.003 m"):
        b.add_film(3e-3)
    with pytest.raises(ValueError, match="1e-05"):
        b.add_film(1e-5)
    with pytest.raises(ValueError, match="only 1 particles"):
        b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=1e-3)
    with pytest.raises(ValueError, match="volume_ul = -1.0"):
        b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=-1.0)
    with pytest.raises(ValueError, match="contact_angle = 0.0"):
        b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5, contact_angle=0.0)
    b.add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5)
    with pytest.raises(ValueError, match="before fluid"):
        b.add_wall(hf.flat(4, 4, DX))
    with pytest.raises(ValueError, match="below the domain"):
        make_builder(z_lower=-2e-4).add_wall(hf.flat(4, 4, DX))
    with pytest.raises(ValueError, match="depth = 0.0001 m"):
        make_builder().add_wall(hf.flat(4, 4, DX), depth=1e-4)
    with pytest.raises(ValueError, match="no lower wall"):
        make_builder().add_droplet(x=16 * DX, y=16 * DX, volume_ul=0.5)
    from warpsph.params import Domain

    dom = Domain((0, 0, 0), (3.05e-3, 3e-3, 3e-3), (True, True, False))
    with pytest.raises(ValueError, match="0.00305 m"):
        sc.SceneBuilder(sc.water_parameters(DX, domain=dom))
    with pytest.raises(ValueError, match="period along x"):
        make_builder().add_wall(hf.self_affine(20, 20, DX, rms=1e-5))


def test_lattice_domain_rounds_periodic_lengths_and_options_are_checked():
    d = sc.lattice_domain(DX, (0.0, 0.0, -1e-3), (3.04e-3, 2.96e-3, 1.234e-3), periodic=(True, True, False))
    assert d.size[0] == pytest.approx(30 * DX) and d.size[1] == pytest.approx(30 * DX)
    assert d.upper[2] == 1.234e-3
    assert sc.SceneBuilder(sc.water_parameters(DX, domain=d)).shape == (30, 30, 22)
    assert sc.scene_options("s", {"a": 1, "b": 2}, {"b": 3}) == {"a": 1, "b": 3}
    with pytest.raises(ValueError, match="'c'"):
        sc.scene_options("s", {"a": 1}, {"c": 3})
    assert sc.lattice_spacing(1e-4, 2) == pytest.approx(5e-5)
    p = sc.water_parameters(DX, domain=d, dt=1e-7, eos="tait")
    assert p.dt == 1e-7 and p.eos.value == "tait"
    with pytest.raises(ValueError, match="dt = 0.001 s"):
        sc.water_parameters(DX, domain=d, dt=1e-3)


@pytest.mark.parametrize("dx, h_over_dx, match", [
    (0.0, 4.0, r"dx \(lattice spacing\) = 0.0 m"), (float("nan"), 4.0, r"dx \(lattice spacing\) = nan m"),
    (-1e-4, 4.0, r"dx \(lattice spacing\) = -0.0001 m"), (1e-4, 0.0, r"h_over_dx \(kernel support / dx\) = 0.0;"),
    (1e-4, 8.0, r"h/dx = 8; h/dx must be in \[2, 6\]")])
def test_a_bad_spacing_is_named_before_it_is_used(dx, h_over_dx, match):
    """dx and h/dx are checked before the first guess of s_ff divides by them (a zero dx was a ZeroDivisionError)."""
    from warpsph.scene import lattice_domain, water_parameters

    with pytest.raises(ValueError, match=match):
        water_parameters(dx, h_over_dx=h_over_dx)
    if h_over_dx == 4.0:
        with pytest.raises(ValueError, match=r"dx \(lattice spacing\)"):
            lattice_domain(dx, (0.0, 0.0, 0.0), (1e-3, 1e-3, 1e-3), periodic=(True, True, False))
