"""The per-lane record of the sliding ensemble (validation/run_sliding_gpu.py), on a built scene
with velocities set by hand: the far-film test must find the film ahead of and behind the droplet
and only there, even where the film's side edges bead up into rims above the bulk cut."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import load_validation_script

from warpsph import analysis
from warpsph.particles import Snapshot

DX = 2.0e-4  # m: a coarse lane (about 10^4 particles) so that the scene builds in a second


@pytest.fixture(scope="module")
def lanes_module():
    return load_validation_script("run_sliding_gpu")


@pytest.fixture(scope="module")
def prewetted_scene(lanes_module):
    """One dry lane and one prewetted lane (one layer), 10 uL at 30 deg, h/dx = 3."""
    scene, lanes, _, _ = lanes_module.build(DX, 3.0, [10.0], [30.0], prewetted=[(10.0, 30.0, 1)])
    p = scene.particles
    x = np.asarray(p.positions, dtype=np.float64)
    types = np.asarray(p.types)
    wall_z = float(x[types == len(lanes), 2].max()) + 0.5 * DX
    return scene.params, x, types, wall_z


def snapshot(x, types, v) -> Snapshot:
    n = len(x)
    z = np.zeros(n)
    return Snapshot(time=0.0, step=0, dt=0.0, positions=x, velocities=v, types=types.astype(np.int32),
                    ids=np.arange(n), density=z, pressure=z, number_density=z)


def test_far_film_ignores_side_rims_and_the_footprint(lanes_module, prewetted_scene):
    """Film particles get u = 1 m/s far from the droplet and 5 m/s within 2 h of its footprint, the
    bulk 2 m/s, side rims (film within 2 h of the film's side edges, lifted 2 dx above the cut)
    3 m/s, and two bulk particles splashed far ahead: the far film's mean must be exactly 1 m/s,
    and the footprint the droplet's."""
    params, x, types, wall_z = prewetted_scene
    k = 1  # the prewetted lane
    x = x.copy()
    sel = types == k
    z = x[:, 2] - wall_z
    bulk = sel & (z > 2.5 * DX)
    film = sel & ~bulk
    assert film.sum() > 100 and bulk.sum() > 100
    length = params.domain.size[0]
    xc = x[bulk, 0].mean()
    dxp = np.abs((x[:, 0] - xc + 0.5 * length) % length - 0.5 * length)
    radius = dxp[bulk].max()  # before the splash below
    # rims: the film's outermost 2 h on either side, lifted above the bulk cut all along the lane
    y = x[:, 1]
    y_lo, y_hi = y[film].min(), y[film].max()
    rim = film & ((y < y_lo + 2.0 * params.h) | (y > y_hi - 2.0 * params.h))
    x[rim, 2] += 2.0 * DX
    # a splash: two bulk particles thrown half a lane length ahead, in the lane's middle
    splash = np.flatnonzero(bulk)[:2]
    x[splash, 0] = (xc + 0.45 * length) % length
    x[splash, 1] = 0.5 * (y_lo + y_hi)
    near = film & ~rim & (dxp <= radius + 2.0 * params.h)
    v = np.zeros_like(x)
    v[film, 0] = 1.0
    v[near, 0] = 5.0
    v[bulk, 0] = 2.0
    v[rim, 0] = 3.0
    rec = lanes_module.lane_record(snapshot(x, types, v), params, k, DX, wall_z, layers=1)
    assert rec["film_count"] > 0
    assert rec["u_film"] == pytest.approx(1.0, abs=1e-12)
    # the footprint is the droplet's, not stretched by the rims over the whole lane
    assert radius - 2.0 * DX <= rec["footprint_half_length"] <= radius + 1e-12
    assert rec["u_bulk"] != pytest.approx(1.0)  # the rims entered the bulk (mean of 2 and 3 m/s)
    assert 2.0 < rec["u_bulk"] < 3.0
    # the body leaves out the rims and the splash: the droplet's speed, its footprint, the same far film
    assert rec["u_body"] == pytest.approx(2.0, abs=1e-12)
    assert radius - 2.0 * DX <= rec["body_half_length"] <= radius + 0.1 * DX  # centred on the band part
    assert rec["u_far_film"] == pytest.approx(1.0, abs=1e-12)


def test_body_leaves_out_lifted_film_patches(lanes_module, prewetted_scene):
    """A film patch far from the droplet lifted 2.5 dx (above the cut; 7 m/s) is bulk, and enough of it to stretch the
    99.5th-percentile footprint to the patch; the body (largest linked cluster of the band's bulk) leaves it out, so
    that its half length stays the droplet's, u_body is the droplet's 2 m/s, and the far film beyond it is exactly
    the unlifted film at 1 m/s."""
    params, x, types, wall_z = prewetted_scene
    k = 1
    x = x.copy()
    sel = types == k
    z = x[:, 2] - wall_z
    bulk = sel & (z > 2.5 * DX)
    film = sel & ~bulk
    length = params.domain.size[0]
    xc = x[bulk, 0].mean()
    dxp = np.abs((x[:, 0] - xc + 0.5 * length) % length - 0.5 * length)
    radius = dxp[bulk].max()
    gap = 0.5 * length - radius  # from the droplet's edge to the lane's far point
    assert gap > 6.0 * params.h
    patch = film & (dxp > 0.5 * length - 0.4 * gap)  # the film's far stretch, more than 0.6 gap from the droplet
    x[patch, 2] += 2.5 * DX
    v = np.zeros_like(x)
    v[film, 0] = 1.0
    v[patch, 0] = 7.0
    v[bulk, 0] = 2.0
    rec = lanes_module.lane_record(snapshot(x, types, v), params, k, DX, wall_z, layers=1)
    assert rec["footprint_half_length"] > radius + 0.5 * gap  # the percentile footprint reaches the patch
    assert radius - 2.0 * DX <= rec["body_half_length"] <= radius + 0.1 * DX  # centred on the band part
    assert rec["u_body"] == pytest.approx(2.0, abs=1e-12)
    assert rec["body_count"] <= int(bulk.sum())
    assert rec["far_film_count"] > 0
    assert rec["u_far_film"] == pytest.approx(1.0, abs=1e-12)


def test_far_film_undetermined_without_bulk_in_the_band(lanes_module, prewetted_scene):
    """A lane whose droplet has gone (every particle in the film layer) records no film fields; one whose
    only bulk lies at the lane's side edges, outside the band, records film_count None (not 0)."""
    params, x, types, wall_z = prewetted_scene
    k = 1
    x = x.copy()
    sel = types == k
    x[sel, 2] = np.minimum(x[sel, 2], wall_z + 1.0 * DX)
    rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, k, DX, wall_z, layers=1)
    assert rec["bulk_count"] == 0 and "film_count" not in rec
    # bulk only at the lane's side edges (rims), none in the band: the test cannot run
    y = x[:, 1]
    x[sel & (y < y[sel].min() + params.h), 2] = wall_z + 3.0 * DX
    rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, k, DX, wall_z, layers=1)
    assert rec["bulk_count"] > 0
    assert rec["film_count"] is None and math.isnan(rec["u_film"])


def test_dry_lane_counts_its_trailing_film_not_a_film(lanes_module, prewetted_scene):
    """A dry lane has no film fields; what it leaves in the contact layer far behind the droplet is its trailing film
    (test 4): none on the built lane, and exactly the particles put there by hand, on the lane's middle and more
    than the footprint plus 2 h behind the droplet (liquid in the contact layer closer behind it is the droplet's foot)."""
    params, x, types, wall_z = prewetted_scene
    v = np.zeros_like(x)
    v[types == 0, 0] = 0.25
    rec = lanes_module.lane_record(snapshot(x, types, v), params, 0, DX, wall_z, layers=0)
    assert "film_count" not in rec and rec["trail_count"] == 0 and math.isnan(rec["u_trail"])
    assert rec["u_bulk"] == pytest.approx(0.25) and rec["bulk_count"] == int((types == 0).sum()) - rec["layer_count"]
    drop = x[types == 0]
    xc, yc = drop[:, 0].mean(), drop[:, 1].mean()
    foot = rec["footprint_half_length"]
    behind = xc - foot - 2.0 * params.h - DX * np.arange(1, 6)
    near = np.array([xc - foot + DX, xc - foot])  # within the footprint plus 2 h: part of the droplet's foot
    trail = np.stack([np.concatenate([behind, near]), np.full(7, yc), np.full(7, wall_z + 0.5 * DX)], axis=1)
    x2 = np.concatenate([x, trail])
    t2 = np.concatenate([types, np.zeros(7, dtype=types.dtype)])
    v2 = np.concatenate([v, np.full((7, 3), 0.01)])
    rec = lanes_module.lane_record(snapshot(x2, t2, v2), params, 0, DX, wall_z, layers=0)
    assert rec["trail_count"] == 5 and rec["u_trail"] == pytest.approx(0.01)


def test_lane_length_option(lanes_module):
    """--lane-length: the periodic lane is that many footprint radii of the largest droplet plus 6 h long."""
    short = lanes_module.build(DX, 3.0, [10.0], [30.0])[3]["length"]
    long_ = lanes_module.build(DX, 3.0, [10.0], [30.0], lane_length=8.0)[3]["length"]
    foot = (short - 6.0 * 3.0 * DX) / 4.0
    assert long_ == pytest.approx(8.0 * foot + 6.0 * 3.0 * DX, abs=DX)
    with pytest.raises(ValueError, match="at least 4 footprint radii"):
        lanes_module.build(DX, 3.0, [10.0], [30.0], lane_length=3.0)


def test_body_shape_of_a_built_hemisphere(lanes_module):
    """A 10 uL droplet built as a 90-degree cap is a hemisphere of R = (3V / 2 pi)^(1/3) (at dx = 100 um, 17 dx):
    its body's height is R within 1.5 dx, on the prewetted lane too, and the cap on the cut plane c = (layers + 1.5)
    dx with the body's volume and height stands within 10 degrees of that of the hemisphere cut at c (volume
    2/3 pi R^3 - pi (R^2 c - c^3 / 3), height R - c; the lattice droplet is not an exact hemisphere). A body
    flattened to half its height stands lower by more than 20 degrees."""
    dx = 1.0e-4
    scene, lanes, _, _ = lanes_module.build(dx, 3.0, [10.0], [30.0], prewetted=[(10.0, 30.0, 1)])
    params = scene.params
    x = np.asarray(scene.particles.positions, dtype=np.float64)
    types = np.asarray(scene.particles.types)
    wall_z = float(x[types == len(lanes), 2].max()) + 0.5 * dx
    radius = (3.0 * 10.0e-9 / (2.0 * math.pi)) ** (1.0 / 3.0)
    for k, layers in ((0, 0), (1, 1)):
        rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, k, dx, wall_z, layers=layers)
        assert rec["bulk_height"] == pytest.approx(radius, abs=1.5 * dx)
        c = (layers + 1.5) * dx
        vol, hc = 2.0 / 3.0 * math.pi * radius**3 - math.pi * (radius**2 * c - c**3 / 3.0), radius - c
        a = math.sqrt((6.0 * vol / (math.pi * hc) - hc * hc) / 3.0)
        assert rec["body_cap_angle"] == pytest.approx(2.0 * math.degrees(math.atan2(hc, a)), abs=10.0), k
    flat = x.copy()
    sel = types == 0
    flat[sel, 2] = wall_z + 0.5 * (flat[sel, 2] - wall_z)
    dry = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, 0, dx, wall_z)
    low = lanes_module.lane_record(snapshot(flat, types, np.zeros_like(x)), params, 0, dx, wall_z)
    assert low["bulk_height"] < 0.6 * dry["bulk_height"] and low["body_cap_angle"] < dry["body_cap_angle"] - 20.0


def test_lane_forces_are_the_bulks_momentum_balance(lanes_module, prewetted_scene):
    """On the built scene after a few steps: the wall's and the rest's forces on a lane's bulk along x are the bulk's
    m sum (a - g) (its own pairs cancel, the lanes do not touch), and the groups follow the bulk cut."""
    import warpsph as ws

    params, x, types, wall_z = prewetted_scene
    scene_p = ws.ParticleSet()
    for t in np.unique(types):
        scene_p.add(x[types == t], type=int(t))
    sim = ws.Simulation(params, scene_p, device="cpu")
    sim.run(steps=3)
    sn = sim.snapshot()
    layers = [0, 1]
    group = lanes_module.force_groups(sn, 2, DX, wall_z, layers)
    z = sn.positions[:, 2] - wall_z
    for k in range(2):
        sel = sn.types == k
        assert np.array_equal(group[sel] == 1, z[sel] > (layers[k] + 1.5) * DX)
        assert np.all(np.isin(group[sel], (1, 2)))
    assert np.all(group[sn.types == 2] == 0)
    forces = sim.pair_forces_by_group(group)
    for k in range(2):
        rec = lanes_module.lane_forces(forces, group, sn.types, k)
        bulk = (group == 1) & (sn.types == k)
        m = params.type_mass(k)
        g = params.type_gravity(k)[0] if sn.step > params.relax_steps else 0.0
        want = m * (sn.accelerations[bulk, 0] - g).sum()
        scale = m * np.abs(sn.accelerations[bulk, 0]).sum()
        assert abs(sum(rec["fx_wall_bulk"]) + sum(rec["fx_rest_bulk"]) - want) < 1e-4 * scale
        assert scale > 0.0 and rec["fx_rest_bulk"][3] == 0.0  # no repulsion between fluid particles


def test_liquid_below_the_wall_plane_is_counted(lanes_module, prewetted_scene):
    params, x, types, wall_z = prewetted_scene
    k = 1
    rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, k, DX, wall_z, layers=1)
    assert rec["in_wall_count"] == 0  # the built film lies on the wall
    x = x.copy()
    sunk = np.flatnonzero(types == k)[:3]
    x[sunk, 2] = wall_z - 0.5 * DX  # into the top wall layer's row
    rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, k, DX, wall_z, layers=1)
    assert rec["in_wall_count"] == 3


def test_body_profile_and_foot_speed(lanes_module, prewetted_scene):
    """u_profile: on the dry lane, a body whose speed is its height above the wall (u = z / 1 s) has in each of the
    height slices between the cut and its top the mean height of the particles there, rising from slice to slice; a
    rigid plug has one speed in every slice. u_foot: the contact layer under the footprint, set to 0.3 m/s, while the
    contact layer farther along the lane (0.9 m/s) stays out of it."""
    params, x, types, wall_z = prewetted_scene
    sel = types == 0
    z = x[:, 2] - wall_z
    cut = 1.5 * DX
    bulk = sel & (z > cut)
    v = np.zeros_like(x)
    v[bulk, 0] = z[bulk]
    v[sel & ~bulk, 0] = 0.9
    length = params.domain.size[0]
    com_x = analysis.centre_of_mass(snapshot(x, types, v), params, mask=bulk)[0]
    dxp = (x[:, 0] - com_x + 0.5 * length) % length - 0.5 * length
    foot = lanes_module.lane_record(snapshot(x, types, v), params, 0, DX, wall_z, layers=0)["footprint_half_length"]
    v[sel & ~bulk & (np.abs(dxp) <= foot), 0] = 0.3
    rec = lanes_module.lane_record(snapshot(x, types, v), params, 0, DX, wall_z, layers=0)
    prof = rec["u_profile"]
    assert len(prof) == lanes_module.PROFILE_SLICES
    assert all(b > a for a, b in zip(prof, prof[1:]))
    top = rec["bulk_height"]
    edges = np.linspace(cut, top, lanes_module.PROFILE_SLICES + 1)
    zb = z[bulk]
    for j, u in enumerate(prof):
        inside = (zb >= edges[j]) & (zb < edges[j + 1]) if j < len(prof) - 1 else zb >= edges[j]
        assert u == pytest.approx(zb[inside].mean(), rel=1e-9)
    assert rec["u_foot"] == pytest.approx(0.3)
    v[bulk, 0] = 0.7
    plug = lanes_module.lane_record(snapshot(x, types, v), params, 0, DX, wall_z, layers=0)["u_profile"]
    assert plug == pytest.approx([0.7] * lanes_module.PROFILE_SLICES)


def test_wet_bulk_check_splits_the_bulk_at_a_plane_radius(prewetted_scene):
    """run_wet_bulk_check.split_bulk: the prewetted lane's bulk inside a plane radius r0 of its centre of mass moves at
    2 m/s, outside it (film lifted above the cut, set here) at 0.5 m/s; the split recovers both means and counts."""
    check = load_validation_script("run_wet_bulk_check")
    params, x, types, wall_z = prewetted_scene
    k, layers = 1, 1
    x = x.copy()
    sel = types == k
    cut = (layers + 1.5) * DX
    film = sel & (x[:, 2] - wall_z <= cut)
    length = params.domain.size[0]
    bulk0 = sel & ~film
    xc = x[bulk0, 0].mean()
    dxp = np.abs((x[:, 0] - xc + 0.5 * length) % length - 0.5 * length)
    lifted = film & (dxp > 0.4 * length)  # film far ahead and behind, lifted above the cut
    x[lifted, 2] += 2.5 * DX
    v = np.zeros_like(x)
    v[bulk0, 0] = 2.0
    v[lifted, 0] = 0.5
    lane_w = params.domain.size[1] / 2
    r = np.hypot(dxp, x[:, 1] - params.domain.lower[1] - (k + 0.5) * lane_w)
    r0 = r[bulk0].max() + 2.0 * params.h  # the lifted film lies beyond 0.4 L, well outside
    out = check.split_bulk(snapshot(x, types, v), params, k, layers, wall_z, DX, r0, 2)
    assert out["near_count"] == int(bulk0.sum()) and out["far_count"] == int(lifted.sum()) > 0
    assert out["u_near"] == pytest.approx(2.0) and out["u_far"] == pytest.approx(0.5)
    n = out["near_count"] + out["far_count"]
    assert out["u_bulk_record"] == pytest.approx((2.0 * out["near_count"] + 0.5 * out["far_count"]) / n)


def test_column_profile_counts_heights_and_speeds(lanes_module):
    """Columns at least 1 mm wide on a 4.5 mm periodic lane (4 columns of 1.125 mm): 10 particles at heights 1..10 dx in
    column 0 (90th percentile: the 9th, 9 dx), 2 in column 2 at 0.5 dx moving at 1 and 3 m/s (mean 2), one at
    x = -0.2 mm that wraps into the last column, and column 1 empty (None)."""
    dx = 1.0e-4
    x = np.concatenate([np.full(10, 0.5e-3), [2.3e-3, 2.4e-3], [-0.2e-3]])
    z = np.concatenate([dx * np.arange(1, 11), [0.5 * dx, 0.5 * dx], [2.0 * dx]])
    u = np.concatenate([np.full(10, 0.5), [1.0, 3.0], [-1.0]])
    c = lanes_module.column_profile(x, z, u, 4.5e-3, 1.0e-3, dx)
    assert c["column_count"] == [10, 0, 2, 1]
    assert c["column_top"] == [pytest.approx(9.0), None, pytest.approx(0.5), pytest.approx(2.0)]
    assert c["column_u"] == [pytest.approx(0.5), None, pytest.approx(2.0), pytest.approx(-1.0)]


def test_lane_record_columns_hold_the_band(lanes_module, prewetted_scene):
    """The prewetted lane's columns hold exactly its band's particles, and the built film (one layer) is one layer
    thick away from the droplet while the droplet's column is the highest."""
    params, x, types, wall_z = prewetted_scene
    rec = lanes_module.lane_record(snapshot(x, types, np.zeros_like(x)), params, 1, DX, wall_z, layers=1)
    sel = types == 1
    lane_w = params.domain.size[1] / len(params.fluid_type_ids)
    y = x[sel, 1] - params.domain.lower[1]
    band = np.abs(y - 1.5 * lane_w) < 0.5 * lane_w - 4.0 * params.h
    assert sum(rec["column_count"]) == int(band.sum())
    tops = np.array([math.nan if t is None else t for t in rec["column_top"]])
    assert np.nanmax(tops) > 5.0 and np.nanmin(tops) < 1.0
