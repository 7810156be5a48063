"""The rough-wall ensemble (validation/run_rough_gpu.py): its lanes' patches, the wall surface it measures heights
from, and the lane record on a rough wall, on built scenes without a run."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from warpsph import heightfield
from warpsph.particles import Snapshot
from warpsph.scene import SceneBuilder, lattice_domain, water_parameters

DX = 2.5e-4  # m: coarse, so that a scene builds in about a second
VALIDATION = Path(__file__).resolve().parents[1] / "validation"


@pytest.fixture(scope="module")
def rough():
    sys.path.insert(0, str(VALIDATION))  # the script imports its sibling run_sliding_gpu
    try:
        spec = importlib.util.spec_from_file_location("run_rough_gpu", VALIDATION / "run_rough_gpu.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    finally:
        sys.path.remove(str(VALIDATION))
    return mod


def snapshot(x, types) -> Snapshot:
    n = len(x)
    z = np.zeros(n)
    return Snapshot(time=0.0, step=0, dt=0.0, positions=np.asarray(x), velocities=np.zeros((n, 3)),
                    types=np.asarray(types, dtype=np.int32), ids=np.arange(n), density=z, pressure=z, number_density=z)


def test_wenzel_angle(rough):
    assert rough.wenzel_angle(60.0, 1.0) == pytest.approx(60.0, abs=1e-12)
    assert rough.wenzel_angle(60.0, 1.2) == pytest.approx(math.degrees(math.acos(0.6)), abs=1e-12)
    assert rough.wenzel_angle(90.0, 1.5) == pytest.approx(90.0, abs=1e-12)  # Wenzel leaves 90 degrees alone
    assert rough.wenzel_angle(30.0, 1.5) == 0.0  # r cos(theta) > 1: full wetting
    assert rough.wenzel_angle(150.0, 1.5) == 180.0


def test_lanes_of_one_seed_carry_the_same_patch_scaled(rough):
    lanes = [(50.0, 0.0, None, 60.0), (50.0, 4e-5, 0, 60.0), (50.0, 8e-5, 0, 40.0), (70.0, 8e-5, 1, 60.0)]
    wall, patches = rough.lane_surfaces(8e-3, 4e-3, 1e-4, lanes, hurst=0.75, rolloff=2e-3, cutoff=4e-4)
    assert patches[0].rms == 0.0 and patches[0].area_ratio == 1.0
    assert [p.rms for p in patches[1:]] == pytest.approx([4e-5, 8e-5, 8e-5], rel=1e-12)
    np.testing.assert_allclose(patches[2].values, 2.0 * patches[1].values, rtol=0, atol=1e-12 * 8e-5)
    assert not np.allclose(patches[3].values, patches[2].values)  # another seed, another surface
    assert 1.0 < patches[1].area_ratio < patches[2].area_ratio
    # the wall is the patches stacked along y, one lane wide each, periodic over the whole width
    assert wall.shape == (4 * patches[0].shape[0], patches[0].shape[1])
    assert wall.size == pytest.approx((8e-3, 16e-3), rel=1e-12)
    np.testing.assert_array_equal(wall.values[2 * patches[0].shape[0]: 3 * patches[0].shape[0]], patches[2].values)


def test_column_surface_follows_the_heightfield(rough):
    # A sinusoidal wall: the top wall particle of each column lies within dx / 2 below the surface, so the column
    # surface (top + dx / 2) is within dx / 2 of z_s(x, y) in every column.
    dom = lattice_domain(DX, (0.0, 0.0, -3e-3), (32 * DX, 16 * DX, 3e-3), periodic=(True, True, False))
    params = water_parameters(DX, h_over_dx=3.0, domain=dom)
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    surface = heightfield.sinusoid(nx, ny, DX, amplitude=3.3 * DX, wavelength=16 * DX, periodic=True)
    b.add_wall(surface)
    b.add_droplet(x=16 * DX, y=8 * DX, radius=3 * DX, z=2e-3)
    scene = b.build("wall", t_end=1.0)
    x = np.asarray(scene.particles.positions, dtype=np.float64)
    solid = np.asarray(scene.particles.types) == 1
    cs = rough.ColumnSurface(x[solid], DX, dom.size[:2])
    assert cs.shape == (ny, nx)
    X, Y = b.column_coordinates()
    zs = surface.height_at(X, Y)
    assert np.abs(cs.height - zs).max() <= 0.5 * DX * (1 + 1e-9)
    assert np.ptp(cs.height) > 5 * DX  # it follows the waves, it is not a plane
    # looked up under points anywhere in a column, periodic images included
    probe = np.array([[X[2, 5] + 0.4 * DX, Y[2, 5] - 0.4 * DX, 0.0], [X[2, 5] + dom.size[0], Y[2, 5], 0.0]])
    np.testing.assert_allclose(cs.under(probe), cs.height[2, 5])


def test_lane_record_on_a_rough_wall_measures_from_the_surface_under_each_particle(rough):
    # A film that follows the rough surface half a spacing above it: measured from the surface under each particle it
    # is all contact layer and none of it is in the wall; against the lane's mean plane, part of it would be "bulk"
    # (over the asperities) and part "in the wall" (over the hollows).
    lane_record = sys.modules["run_sliding_gpu"].lane_record  # the sibling script run_rough_gpu imports
    scene, patches, extra = rough.build(DX, 3.0, 5.0, [(50.0, 0.0, None, 60.0), (50.0, 1.5 * DX, 0, 60.0)], rolloff_radii=1.0,
                                        cutoff=4 * DX)
    params = scene.params
    x = np.asarray(scene.particles.positions, dtype=np.float64)
    types = np.asarray(scene.particles.types)
    wall = x[types == 2]
    cs = rough.ColumnSurface(wall, DX, params.domain.size[:2])
    lane_w = extra["lane_width"]
    y0 = params.domain.lower[1]
    cols_y = cs.origin[1] + DX * np.arange(cs.shape[0])
    cols_x = cs.origin[0] + DX * np.arange(cs.shape[1])
    rows = np.nonzero((cols_y >= y0 + lane_w + 2 * DX) & (cols_y < y0 + 2 * lane_w - 2 * DX))[0]
    J, I = np.meshgrid(rows, np.arange(cs.shape[1]), indexing="ij")
    film = np.stack([cols_x[I].ravel(), cols_y[J].ravel(), cs.height[J, I].ravel() + 0.5 * DX], axis=1)
    pos = np.concatenate([wall, film])
    tp = np.concatenate([np.full(len(wall), 2), np.full(len(film), 1)])
    snap = snapshot(pos, tp)
    rec = lane_record(snap, params, 1, DX, cs.under(pos))
    assert rec["bulk_count"] == 0 and rec["layer_count"] == len(film) and rec["in_wall_count"] == 0
    plane = cs.mean_in(y0 + lane_w, y0 + 2 * lane_w)
    flat = lane_record(snap, params, 1, DX, plane)
    assert flat["bulk_count"] > 0 and flat["in_wall_count"] > 0
    # the smooth lane's surface is its plane: the same record either way
    smooth = cs.height[(cols_y >= y0) & (cols_y < y0 + lane_w)]
    assert np.ptp(smooth) == 0.0
    drop = np.concatenate([wall, x[types == 0]])
    t0 = np.concatenate([np.full(len(wall), 2), np.zeros(int((types == 0).sum()), dtype=int)])
    snap0 = snapshot(drop, t0)
    assert lane_record(snap0, params, 0, DX, cs.under(drop)) == lane_record(snap0, params, 0, DX, float(smooth[0, 0]))


def test_start_angles_set_each_droplet_and_size_angle_gives_runs_the_same_patches(rough):
    # a droplet started at 40 deg is wider and flatter than one at 80; the lanes are sized for the flattest
    scene, _, extra = rough.build(DX, 3.0, 5.0, [(0.0, 0.0, None, 40.0), (0.0, 0.0, None, 80.0)])
    x = np.asarray(scene.particles.positions)
    types = np.asarray(scene.particles.types)
    span = [np.ptp(x[types == k, 1]) for k in range(2)]
    tall = [np.ptp(x[types == k, 2]) for k in range(2)]
    assert span[0] > span[1] and tall[0] < tall[1]
    foot40 = rough.cap_radius(5e-9, 40.0) * math.sin(math.radians(40.0))
    assert extra["footprint_radius"] == pytest.approx(foot40) and extra["size_angle"] == 40.0
    # the roll-off follows the target angle (60 deg), not the sizing
    assert extra["rolloff_m"] == pytest.approx(rough.cap_radius(5e-9, 60.0) * math.sin(math.radians(60.0)))
    # a run of 80-degree starts sized for 40 degrees carries the 40-degree run's patches; sized for itself it does not
    lane = [(0.0, 1.5 * DX, 0, 80.0)]
    _, alike, e80 = rough.build(DX, 3.0, 5.0, lane, size_angle=40.0)
    _, ref, _ = rough.build(DX, 3.0, 5.0, [(0.0, 1.5 * DX, 0, 40.0)])
    _, own, _ = rough.build(DX, 3.0, 5.0, lane)
    assert e80["footprint_radius"] == pytest.approx(foot40)
    np.testing.assert_array_equal(alike[0].values, ref[0].values)
    assert own[0].shape != ref[0].shape


def test_bad_lanes_are_errors_naming_them(rough):
    with pytest.raises(ValueError, match="cutoff"):
        rough.build(DX, 3.0, 5.0, [(50.0, 1e-4, 0, 60.0)], cutoff=DX)
    with pytest.raises(ValueError, match="RMS"):
        rough.build(DX, 3.0, 5.0, [(50.0, -1e-4, 0, 60.0)])
    with pytest.raises(ValueError, match="inclination"):
        rough.build(DX, 3.0, 5.0, [(95.0, 1e-4, 0, 60.0)])
    with pytest.raises(ValueError, match="size_angle"):
        rough.build(DX, 3.0, 5.0, [(0.0, 1e-4, 0, 60.0)], size_angle=0.0)
    with pytest.raises(ValueError, match="start angle"):
        rough.build(DX, 3.0, 5.0, [(0.0, 1e-4, 0, 0.0)])
