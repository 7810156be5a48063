"""Transient VTKHDF output (warpsph.output.vtkhdf): layout read back with h5py (and VTK if present)."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

import warpsph as ws
from warpsph.output import VTKHDFWriter

DX = 1.0e-4


def params(**kw):
    return ws.Parameters(
        dx=DX,
        h=3 * DX,
        sound_speed=1.0,
        types=(ws.FluidType("water"), ws.SolidType("wall")),
        interaction=((0.0, 0.0), (0.0, 0.0)),
        **kw,
    )


def snapshots(counts, *, walls=25, seed=0):
    rng = np.random.default_rng(seed)
    wall_x = rng.random((walls, 3)).astype(np.float32) * 1e-3
    out = []
    for k, nf in enumerate(counts):
        n = walls + nf
        x = (rng.random((n, 3)) * 1e-3).astype(np.float32)
        x[:walls] = wall_x
        out.append(
            ws.Snapshot(
                time=1e-4 * k,
                step=11 * k,
                dt=1e-6 * (k + 1),
                positions=x,
                velocities=rng.normal(size=(n, 3)).astype(np.float32),
                types=np.r_[np.ones(walls, np.int32), np.zeros(nf, np.int32)],
                ids=np.arange(n, dtype=np.int32),
                density=rng.uniform(990.0, 1010.0, n).astype(np.float32),
                pressure=rng.normal(size=n).astype(np.float32),
                number_density=rng.random(n).astype(np.float32),
            )
        )
    return out


def write(path, snaps, **kw):
    kw.setdefault("chunk_points", 16)  # several chunks per frame even for these small frames
    with VTKHDFWriter(path, params(), **kw) as w:
        for s in snaps:
            w.write(s)
    return w


def frame_slice(f, k):
    st = f["VTKHDF/Steps"]
    off = int(st["PointOffsets"][k])
    n = int(f["VTKHDF/NumberOfPoints"][int(st["PartOffsets"][k])])
    return slice(off, off + n)


def test_layout_offsets_and_values(tmp_path):
    counts = [30, 45, 17, 60]
    snaps = snapshots(counts)
    w = write(tmp_path / "drop.vtkhdf", snaps)
    with h5py.File(w.path, "r") as f:
        root = f["VTKHDF"]
        assert root.attrs["Type"] == b"PolyData"
        assert root.attrs["Type"].dtype.kind == "S"  # fixed-length ASCII, as VTK reads it
        assert tuple(root.attrs["Version"]) == (2, 0)
        st = root["Steps"]
        assert st.attrs["NSteps"] == 4
        np.testing.assert_array_equal(st["Values"][:], [s.time for s in snaps])
        assert st["Values"].attrs["units"] == "s"
        np.testing.assert_array_equal(root["NumberOfPoints"][:], counts)
        np.testing.assert_array_equal(st["PointOffsets"][:], np.r_[0, np.cumsum(counts)[:-1]])
        np.testing.assert_array_equal(st["PartOffsets"][:], np.arange(4))
        np.testing.assert_array_equal(st["NumberOfParts"][:], np.ones(4))
        np.testing.assert_array_equal(st["CellOffsets"][:, 0], np.r_[0, np.cumsum(counts)[:-1]])
        np.testing.assert_array_equal(st["CellOffsets"][:, 1:], 0)
        np.testing.assert_array_equal(st["ConnectivityIdOffsets"][:, 0], np.r_[0, np.cumsum(counts)[:-1]])
        for name in ("Velocity", "Density", "Pressure", "NumberDensity", "Type", "Id"):
            np.testing.assert_array_equal(st["PointDataOffsets"][name][:], st["PointOffsets"][:])
        verts = root["Vertices"]
        np.testing.assert_array_equal(verts["NumberOfCells"][:], counts)
        assert verts["Offsets"].shape == (sum(counts) + len(counts),)
        assert root["Points"].shape == (sum(counts), 3)
        for topo in ("Lines", "Polygons", "Strips"):
            np.testing.assert_array_equal(root[topo]["NumberOfCells"][:], 0)
            assert root[topo]["Connectivity"].shape == (0,)
        for k, s in enumerate(snaps):
            fl = s.types == 0
            sl = frame_slice(f, k)
            np.testing.assert_array_equal(root["Points"][sl], s.positions[fl])
            np.testing.assert_array_equal(root["PointData/Velocity"][sl], s.velocities[fl])
            np.testing.assert_array_equal(root["PointData/Density"][sl], s.density[fl])
            np.testing.assert_array_equal(root["PointData/Pressure"][sl], s.pressure[fl])
            np.testing.assert_array_equal(root["PointData/Id"][sl], s.ids[fl])
            n = counts[k]
            o = int(st["CellOffsets"][k, 0]) + int(st["PartOffsets"][k])
            np.testing.assert_array_equal(verts["Offsets"][o : o + n + 1], np.arange(n + 1))
            c = int(st["ConnectivityIdOffsets"][k, 0])
            np.testing.assert_array_equal(verts["Connectivity"][c : c + n], np.arange(n))
        # chunked, gzip + shuffle, resizable; units; parameters stored with the data
        pts = root["Points"]
        assert pts.chunks is not None and pts.compression == "gzip" and pts.shuffle and pts.maxshape[0] is None
        assert pts.attrs["units"] == "m"
        assert root["PointData/Velocity"].attrs["units"] == "m/s"
        assert root["PointData/Pressure"].attrs["units"] == "Pa"
        assert root["PointData/Density"].attrs["units"] == "kg/m^3"
        meta = f["warpsph"]
        assert ws.Parameters.from_dict(json.loads(meta.attrs["parameters"])) == params()
        assert meta.attrs["warpsph_version"] == ws.__version__
        np.testing.assert_array_equal(meta["Step"][:], [s.step for s in snaps])
    # the walls went once into a static file beside it
    with h5py.File(tmp_path / "drop_walls.vtkhdf", "r") as f:
        assert "Steps" not in f["VTKHDF"]
        np.testing.assert_array_equal(f["VTKHDF/Points"][:], snaps[0].positions[:25])
        np.testing.assert_array_equal(f["VTKHDF/PointData/Type"][:], 1)


def test_repeated_times_of_the_relaxation_stay_separate_steps(tmp_path):
    snaps = snapshots([5, 5, 5, 5])
    for s in snaps[:3]:
        s.time = 0.0
    w = write(tmp_path / "drop.vtkhdf", snaps)
    with h5py.File(w.path, "r") as f:
        values = f["VTKHDF/Steps/Values"][:]
        assert np.all(np.diff(values) > 0) and values[2] < 1e-300 and values[3] == snaps[3].time
        np.testing.assert_array_equal(f["warpsph/Time"][:], [0.0, 0.0, 0.0, snaps[3].time])


def test_solids_every_frame_and_omit(tmp_path):
    snaps = snapshots([10, 12])
    w = write(tmp_path / "a.vtkhdf", snaps, solids="every_frame")
    with h5py.File(w.path, "r") as f:
        np.testing.assert_array_equal(f["VTKHDF/NumberOfPoints"][:], [35, 37])
        np.testing.assert_array_equal(f["VTKHDF/Points"][frame_slice(f, 1)], snaps[1].positions)
    assert not (tmp_path / "a_walls.vtkhdf").exists()
    w = write(tmp_path / "b.vtkhdf", snaps, solids="omit")
    with h5py.File(w.path, "r") as f:
        np.testing.assert_array_equal(f["VTKHDF/NumberOfPoints"][:], [10, 12])
    assert not (tmp_path / "b_walls.vtkhdf").exists()


def test_keep_frames_truncates_and_appends(tmp_path):
    path = tmp_path / "drop.vtkhdf"
    first = snapshots([10, 20, 30, 40], seed=1)
    write(path, first)
    again = snapshots([7, 8], seed=2)
    for k, s in enumerate(again):
        s.time = (2 + k) * 1e-4
    w = write(path, again, keep_frames=2)
    assert w.frame_count == 4
    with h5py.File(path, "r") as f:
        st = f["VTKHDF/Steps"]
        np.testing.assert_array_equal(f["VTKHDF/NumberOfPoints"][:], [10, 20, 7, 8])
        np.testing.assert_array_equal(st["PointOffsets"][:], [0, 10, 30, 37])
        np.testing.assert_array_equal(st["Values"][:], [0.0, 1e-4] + [s.time for s in again])
        assert f["VTKHDF/Points"].shape == (45, 3)
        assert f["VTKHDF/Vertices/Offsets"].shape == (45 + 4,)
        np.testing.assert_array_equal(f["VTKHDF/Points"][frame_slice(f, 1)], first[1].positions[first[1].types == 0])
        np.testing.assert_array_equal(f["VTKHDF/Points"][frame_slice(f, 3)], again[1].positions[again[1].types == 0])
        assert f["warpsph/Step"].shape == f["warpsph/Time"].shape == (4,)


def test_a_killed_writer_leaves_the_frames_readable(tmp_path):
    """Each frame is flushed as it is written: SIGKILL after three frames keeps all three."""
    path = tmp_path / "drop.vtkhdf"
    code = f"""
import os, signal
import test_output_vtkhdf as t
from warpsph.output import VTKHDFWriter
w = VTKHDFWriter({str(path)!r}, t.params())
for s in t.snapshots([5, 6, 7]):
    w.write(s)
os.kill(os.getpid(), signal.SIGKILL)
"""
    here = Path(__file__).resolve().parent
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(here.parent), str(here), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.run([sys.executable, "-c", code], cwd=here, env=env, capture_output=True, text=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    with h5py.File(path, "r") as f:
        assert f["VTKHDF/Steps"].attrs["NSteps"] == 3
        np.testing.assert_array_equal(f["VTKHDF/NumberOfPoints"][:], [5, 6, 7])
        assert f["VTKHDF/Points"].shape == (18, 3)


def test_a_closed_writer_refuses_frames(tmp_path):
    w = write(tmp_path / "drop.vtkhdf", snapshots([5]))
    with pytest.raises(ValueError, match="closed"):
        w.write(snapshots([5])[0])


def test_bad_arguments_name_the_value(tmp_path):
    with pytest.raises(ValueError, match="solids"):
        VTKHDFWriter(tmp_path / "a.vtkhdf", params(), solids="sometimes")
    with pytest.raises(ValueError, match="compression"):
        VTKHDFWriter(tmp_path / "a.vtkhdf", params(), compression=12)


def test_vtk_reader_sees_times_vectors_and_changing_counts(tmp_path):
    vtk = pytest.importorskip("vtk", reason="VTK is not installed (optional check with the real reader)")
    from vtk.util.numpy_support import vtk_to_numpy

    counts = [30, 45, 17]
    snaps = snapshots(counts)
    w = write(tmp_path / "drop.vtkhdf", snaps)
    r = vtk.vtkHDFReader()
    r.SetFileName(str(w.path))
    r.UpdateInformation()
    times = r.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    np.testing.assert_allclose(times, [s.time for s in snaps], rtol=0, atol=0)
    for k, s in enumerate(snaps):
        r.SetStep(k)
        r.Update()
        out = r.GetOutput()
        fl = s.types == 0
        assert out.GetNumberOfPoints() == counts[k] and out.GetNumberOfVerts() == counts[k]
        np.testing.assert_array_equal(vtk_to_numpy(out.GetPoints().GetData()), s.positions[fl])
        pd = out.GetPointData()
        assert pd.GetVectors().GetName() == "Velocity"
        np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray("Velocity")), s.velocities[fl])
        np.testing.assert_array_equal(vtk_to_numpy(pd.GetArray("Pressure")), s.pressure[fl])


@pytest.mark.parametrize("solids", ["separate", "every_frame"])
def test_read_back_gives_the_written_snapshots(tmp_path, solids):
    from warpsph.output import read_vtkhdf

    snaps = snapshots([30, 42, 17])
    for s in snaps[1:]:  # walls do not change (the wall file holds the first frame's)
        for name in ("velocities", "density", "pressure", "number_density"):
            getattr(s, name)[:25] = getattr(snaps[0], name)[:25]
    for s in snaps[1:]:  # device order: ids shuffled, as a reordered run writes them
        perm = np.random.default_rng(1).permutation(len(s.ids))
        for name in ("positions", "velocities", "types", "ids", "density", "pressure", "number_density"):
            setattr(s, name, getattr(s, name)[perm])
    write(tmp_path / "run.vtkhdf", snaps, solids=solids, info={"note": "read back"})
    run = read_vtkhdf(tmp_path / "run.vtkhdf")
    assert len(run) == 3 and run.info == {"note": "read back"}
    assert run.params.to_dict() == params().to_dict()
    np.testing.assert_array_equal(run.times, [s.time for s in snaps])
    np.testing.assert_array_equal(run.steps, [s.step for s in snaps])
    np.testing.assert_array_equal(run.dts, [s.dt for s in snaps])
    assert (run.walls is not None) == (solids == "separate")
    for want, got in zip(snaps, run):
        order = np.argsort(want.ids)
        np.testing.assert_array_equal(got.ids, np.sort(want.ids))
        for name in ("positions", "velocities", "types", "density", "pressure", "number_density"):
            np.testing.assert_array_equal(getattr(got, name), np.asarray(getattr(want, name))[order], err_msg=name)
        assert got.positions.dtype == np.float64
    fluid_only = run.frame(-1, walls=False)
    assert len(fluid_only.ids) == (17 if solids == "separate" else 42)
    with pytest.raises(IndexError, match="holds 3 frames"):
        run.frame(3)


@pytest.mark.parametrize("solids", ["every_frame", "omit"])
def test_an_earlier_runs_wall_file_is_not_read_as_this_runs(tmp_path, solids):
    from warpsph.output import read_vtkhdf

    snaps = snapshots([30, 42])
    write(tmp_path / "run.vtkhdf", snaps, solids="separate")
    assert (tmp_path / "run_walls.vtkhdf").exists()
    write(tmp_path / "run.vtkhdf", snaps, solids=solids)  # a new run into the same folder
    assert not (tmp_path / "run_walls.vtkhdf").exists()
    run = read_vtkhdf(tmp_path / "run.vtkhdf")
    assert run.walls is None
    last = run.frame(-1)
    assert len(np.unique(last.ids)) == len(last.ids) == (25 + 42 if solids == "every_frame" else 42)


def test_read_back_refuses_other_files(tmp_path):
    from warpsph.output import read_vtkhdf

    with pytest.raises(ValueError, match="does not exist"):
        read_vtkhdf(tmp_path / "none.vtkhdf")
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = [1]
    with pytest.raises(ValueError, match="not a transient VTKHDF file written by warpsph"):
        read_vtkhdf(tmp_path / "other.h5")
    (tmp_path / "junk.vtkhdf").write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 64)
    with pytest.raises(ValueError, match="truncated or damaged"):
        read_vtkhdf(tmp_path / "junk.vtkhdf")


def test_a_frame_damaged_mid_file_is_named_and_the_frames_before_it_read(tmp_path):
    """Garbage over the last frame's compressed positions: reading that frame is a ValueError naming it and the
    file, not h5py's raw OSError; the frames before it still read."""
    from warpsph.output import read_vtkhdf

    path = tmp_path / "run.vtkhdf"
    snaps = snapshots([40, 40, 40])
    write(path, snaps, solids="every_frame")
    with h5py.File(path, "r") as f:
        ds = f["VTKHDF/Points"]
        last = frame_slice(f, 2)
        chunk = ds.id.get_chunk_info_by_coord((last.stop - 1, 0))
    with open(path, "r+b") as fh:
        fh.seek(chunk.byte_offset)
        fh.write(b"\xff" * chunk.size)
    run = read_vtkhdf(path)
    assert np.allclose(run.frame(0).positions.min(), np.asarray(snaps[0].positions).min())
    with pytest.raises(ValueError, match=r"frame 2 of .*run\.vtkhdf' cannot be read \(the file is damaged or was cut short there; frames 0-1 may still read\)"):
        run.frame(2)
    got = []
    with pytest.raises(ValueError, match="frame 2 of"):
        for s in run.frames():
            got.append(s.step)
    assert got == [0, 11]
    path.rename(tmp_path / "moved.vtkhdf")  # gone since it was read: no frame is to blame
    for read in (lambda: run.frame(0), lambda: next(run.frames())):
        with pytest.raises(ValueError, match=r"run\.vtkhdf' cannot be opened \(moved, deleted or damaged"):
            read()
