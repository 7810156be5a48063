"""USD particle caches (warpsph.output.usd): read back with pxr, metadata, clips, validation."""

import json

import numpy as np
import pytest

pxr = pytest.importorskip("pxr", reason="usd-core (pxr) is not installed")
from pxr import Sdf, Usd, UsdGeom  # noqa: E402

import warpsph as ws  # noqa: E402
from warpsph.output.usd import UsdWriter, stitch_usd  # noqa: E402

DX = 1.0e-4
DT_FRAME = 2.5e-4


def params():
    return ws.Parameters(
        dx=DX,
        h=3 * DX,
        sound_speed=1.0,
        types=(ws.FluidType("water"), ws.SolidType("rock wall"), ws.FluidType("oil", density=900.0)),
        interaction=((0.0,) * 3,) * 3,
    )


def snapshots(counts, *, walls=30, seed=0):
    """Frames with ``counts[k]`` water particles (the count changes), a fixed wall and 5 oil."""
    rng = np.random.default_rng(seed)
    wall_x = rng.random((walls, 3)).astype(np.float32) * 1e-3
    out = []
    for k, nw in enumerate(counts):
        n = nw + walls + 5
        types = np.r_[np.zeros(nw, np.int32), np.ones(walls, np.int32), np.full(5, 2, np.int32)]
        x = (rng.random((n, 3)) * 1e-3).astype(np.float32)
        x[nw : nw + walls] = wall_x
        v = rng.normal(size=(n, 3)).astype(np.float32)
        v[nw : nw + walls] = 0.0
        out.append(
            ws.Snapshot(
                time=k * DT_FRAME + 1e-7 * k,
                step=7 * k,
                dt=1e-5,
                positions=x,
                velocities=v,
                types=types,
                ids=np.arange(n, dtype=np.int32) + 1000,
                density=rng.uniform(990, 1010, n).astype(np.float32),
                pressure=rng.normal(size=n).astype(np.float32),
                number_density=rng.random(n).astype(np.float32),
            )
        )
    return out


def validate(path):
    """Errors of the USD validators (UsdUtils.ComplianceChecker where it still exists)."""
    from pxr import UsdUtils

    if hasattr(UsdUtils, "ComplianceChecker"):
        checker = UsdUtils.ComplianceChecker()
        checker.CheckCompliance(str(path))
        return list(checker.GetErrors()) + list(checker.GetFailedChecks())
    from pxr import UsdValidation

    ctx = UsdValidation.ValidationContext(UsdValidation.ValidationRegistry().GetOrLoadAllValidators())
    errors = ctx.Validate(Usd.Stage.Open(str(path)))
    return [f"{e.GetName()}: {e.GetMessage()}" for e in errors if e.GetType() == UsdValidation.ValidationErrorType.Error]


def write(path, snaps, **kw):
    with UsdWriter(path, params(), **kw) as w:
        for s in snaps:
            w.write(s)
    return w


@pytest.mark.parametrize("ext", [".usdc", ".usda"])
def test_points_and_velocities_read_back_at_the_same_time_codes(tmp_path, ext):
    counts = [40, 55, 31, 48]
    snaps = snapshots(counts)
    w = write(tmp_path / f"drop{ext}", snaps, frame_interval=DT_FRAME)
    stage = Usd.Stage.Open(str(w.path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    assert water
    pts, vel = water.GetPointsAttr(), water.GetVelocitiesAttr()
    assert pts.GetTimeSamples() == [0.0, 1.0, 2.0, 3.0]
    assert vel.GetTimeSamples() == pts.GetTimeSamples()
    assert water.GetExtentAttr().GetTimeSamples() == pts.GetTimeSamples()
    for k, s in enumerate(snaps):
        m = s.types == 0
        assert len(pts.Get(k)) == counts[k]
        np.testing.assert_array_equal(np.asarray(pts.Get(k)), s.positions[m])
        np.testing.assert_array_equal(np.asarray(vel.Get(k)), s.velocities[m])
        np.testing.assert_array_equal(np.asarray(water.GetIdsAttr().Get(k)), s.ids[m])
        np.testing.assert_array_equal(np.asarray(water.GetWidthsAttr().Get(k)), np.full(counts[k], np.float32(DX)))
        pv = UsdGeom.PrimvarsAPI(water.GetPrim())
        np.testing.assert_array_equal(np.asarray(pv.GetPrimvar("density").Get(k)), s.density[m])
        np.testing.assert_array_equal(np.asarray(pv.GetPrimvar("pressure").Get(k)), s.pressure[m])
        np.testing.assert_array_equal(np.asarray(pv.GetPrimvar("type").Get(k)), np.zeros(counts[k]))
        assert pv.GetPrimvar("density").GetInterpolation() == "vertex"
        # the authored extent is the bound of the spheres; USD's own computation agrees
        ext_k = np.asarray(water.GetExtentAttr().Get(k))
        lo, hi = s.positions[m].min(axis=0) - DX / 2, s.positions[m].max(axis=0) + DX / 2
        np.testing.assert_allclose(ext_k, [lo, hi], rtol=0, atol=1e-9)
        usd_ext = UsdGeom.Points.ComputeExtent(pts.Get(k), water.GetWidthsAttr().Get(k))
        np.testing.assert_allclose(np.asarray(usd_ext), ext_k, rtol=0, atol=1e-9)
        assert stage.GetPrimAtPath("/World/Fluids").GetAttribute("warpsph:time").Get(k) == pytest.approx(s.time)
    # the second fluid type is its own prim; the wall is written once, without samples
    oil = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/oil"))
    assert len(oil.GetPointsAttr().Get(2)) == 5
    wall = UsdGeom.Points(stage.GetPrimAtPath("/World/Walls/rock_wall"))
    assert wall.GetPointsAttr().GetTimeSamples() == []
    np.testing.assert_array_equal(np.asarray(wall.GetPointsAttr().Get()), snaps[0].positions[snaps[0].types == 1])
    if ext == ".usda":
        assert w.path.read_text().startswith("#usda")
        assert all(f.read_bytes().startswith(b"#usda") for f in w.files)
    else:
        assert all(f.read_bytes().startswith(b"PXR-USDC") for f in w.files)


def test_stage_metadata_and_validators_clean(tmp_path):
    w = write(tmp_path / "drop.usdc", snapshots([20, 20, 20]), frame_interval=DT_FRAME)
    stage = Usd.Stage.Open(str(w.path))
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert stage.GetTimeCodesPerSecond() == pytest.approx(1.0 / DT_FRAME)
    assert stage.GetFramesPerSecond() == 24.0
    assert (stage.GetStartTimeCode(), stage.GetEndTimeCode()) == (0.0, 2.0)
    assert stage.GetDefaultPrim().GetPath() == Sdf.Path("/World")
    custom = stage.GetRootLayer().customLayerData
    assert ws.Parameters.from_dict(json.loads(custom["warpsph:parameters"])) == params()
    assert custom["warpsph:version"] == ws.__version__
    assert validate(w.path) == []
    # no absolute machine path in any layer: the folder can be moved
    for f in w.files:
        layer = Sdf.Layer.FindOrOpen(str(f))
        assert str(tmp_path) not in layer.ExportToString()


def test_velocities_match_the_motion_between_samples(tmp_path):
    """timeCodesPerSecond = 1 / frame interval, so p(k+1) = p(k) + v dt in stage time units."""
    s0 = snapshots([10])[0]
    s1 = ws.Snapshot(**{**s0.__dict__, "time": DT_FRAME, "positions": s0.positions + DT_FRAME * s0.velocities})
    w = write(tmp_path / "drop.usdc", [s0, s1])  # interval inferred from the snapshot times
    stage = Usd.Stage.Open(str(w.path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    tcps = stage.GetTimeCodesPerSecond()
    assert tcps == pytest.approx(1.0 / DT_FRAME)
    p0, p1 = np.asarray(water.GetPointsAttr().Get(0)), np.asarray(water.GetPointsAttr().Get(1))
    v0 = np.asarray(water.GetVelocitiesAttr().Get(0))
    np.testing.assert_allclose(p0 + v0 * (1.0 / tcps), p1, rtol=0, atol=1e-9)


def test_unclosed_writer_leaves_a_readable_cache_and_stitch_recovers(tmp_path):
    snaps = snapshots([12, 13, 14, 15, 16])
    w = UsdWriter(tmp_path / "drop.usdc", params(), frame_interval=DT_FRAME)
    for s in snaps[:3]:
        w.write(s)
    # a crash here: no close(); every frame so far is already stitched
    stage = Usd.Stage.Open(str(w.path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    assert water.GetPointsAttr().GetTimeSamples() == [0.0, 1.0, 2.0]
    assert len(water.GetPointsAttr().Get(2)) == 14
    del w, stage, water
    assert stitch_usd(tmp_path / "drop.usdc") == 3
    stage = Usd.Stage.Open(str(tmp_path / "drop.usdc"))
    assert stage.GetTimeCodesPerSecond() == pytest.approx(1.0 / DT_FRAME)
    assert stage.GetEndTimeCode() == 2.0


def test_keep_frames_continues_a_cache(tmp_path):
    first = snapshots([10, 11, 12, 13, 14], seed=1)
    write(tmp_path / "drop.usdc", first, frame_interval=DT_FRAME)
    again = snapshots([20, 21, 22], seed=2)
    w = write(tmp_path / "drop.usdc", again, frame_interval=DT_FRAME, keep_frames=2)
    assert w.frame_count == 5
    stage = Usd.Stage.Open(str(w.path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    assert [len(water.GetPointsAttr().Get(k)) for k in range(5)] == [10, 11, 20, 21, 22]
    np.testing.assert_array_equal(np.asarray(water.GetPointsAttr().Get(1)), first[1].positions[first[1].types == 0])
    # a fresh cache (keep_frames=0) removes the frames of an earlier run
    w = write(tmp_path / "drop.usdc", snapshots([5, 6]), frame_interval=DT_FRAME)
    assert len(list((tmp_path / "drop_usd" / "frames").iterdir())) == 2
    del stage, water  # else USD serves the layers still held in memory
    assert Usd.Stage.Open(str(w.path)).GetEndTimeCode() == 1.0


def test_bad_arguments_name_the_value(tmp_path):
    with pytest.raises(ValueError, match="must end in .usdc, .usda or .usd"):
        UsdWriter(tmp_path / "drop.txt", params())
    with pytest.raises(ValueError, match="frame_interval"):
        UsdWriter(tmp_path / "drop.usdc", params(), frame_interval=0.0)
    w = write(tmp_path / "drop.usdc", snapshots([3]))
    with pytest.raises(ValueError, match="closed"):
        w.write(snapshots([3])[0])


def test_long_runs_stitch_in_batches_and_close_stitches_all(tmp_path, monkeypatch):
    """Past the first frames the clip stage is restitched every n/50 frames; close() stitches the rest."""
    monkeypatch.setattr(UsdWriter, "_eager_frames", 5)  # 50 in use; 5 keeps the test short
    snaps = snapshots([3] * 2, walls=2)
    w = UsdWriter(tmp_path / "drop.usdc", params(), frame_interval=DT_FRAME)
    ends = []
    for k in range(31):
        w.write(snaps[k % 2])
        ends.append(Sdf.Layer.OpenAsAnonymous(str(w.path)).endTimeCode)
    assert ends[:5] == list(range(5))  # every frame stitched at first
    lag = np.arange(31) - np.array(ends)
    n = np.arange(1, 32)
    assert np.all(lag <= np.maximum(n // 5 - 1, 0)) and lag.max() == 4  # under n // 5 frames behind
    w.close()
    assert Sdf.Layer.OpenAsAnonymous(str(w.path)).endTimeCode == 30
    stage = Usd.Stage.Open(str(w.path))
    water = UsdGeom.Points(stage.GetPrimAtPath("/World/Fluids/water"))
    assert len(water.GetPointsAttr().GetTimeSamples()) == 31
