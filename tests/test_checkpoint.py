"""Checkpoint/restart (warpsph.checkpoint): round trip, errors, atomic writes, bit-identical restart."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import warpsph as ws
import warpsph.checkpoint as ck
from warpsph.checkpoint import CheckpointError, read_checkpoint, write_checkpoint

DX = 1.0e-4
needs_engine = pytest.mark.skipif(not hasattr(ws, "Simulation"), reason="warpsph.Simulation is not there yet")


def _engine_devices():
    import warp as wp

    wp.init()
    return [d for d, ok in (("cpu", wp.is_cpu_available()), ("cuda", wp.is_cuda_available())) if ok]


def params(**kw):
    kw = {"sound_speed": 1.0, **kw}
    return ws.Parameters(
        dx=DX, h=3 * DX, types=(ws.FluidType("water"), ws.SolidType("wall")), interaction=((0.0, 0.0), (0.0, 0.0)), **kw
    )


class FakeSim:
    """What write_checkpoint needs of a Simulation: params and snapshot(order=...)."""

    def __init__(self, n=50, seed=0, step=1234):
        rng = np.random.default_rng(seed)
        self.params = params()
        self.snap = ws.Snapshot(
            time=0.1 + 1e-17 * seed,  # an exact float64 to keep
            step=step,
            dt=float(np.float32(3.3e-6)),
            positions=rng.random((n, 3)).astype(np.float32),
            velocities=rng.normal(size=(n, 3)).astype(np.float32),
            types=(rng.random(n) < 0.3).astype(np.int32),
            ids=rng.permutation(n).astype(np.int32),
            density=rng.uniform(990, 1010, n).astype(np.float32),
            pressure=rng.normal(size=n).astype(np.float32),
            number_density=rng.random(n).astype(np.float32),
        )

    def snapshot(self, *, order="id"):  # noqa: ARG002
        assert order == "device"  # checkpoints must keep the device order
        return self.snap


def assert_same_state(a, b):
    for k in ("positions", "velocities", "types", "ids", "density", "pressure", "number_density"):
        x, y = np.asarray(getattr(a, k)), np.asarray(getattr(b, k))
        assert x.dtype == y.dtype, k
        np.testing.assert_array_equal(x, y, err_msg=k)
    assert (a.time, a.step, a.dt) == (b.time, b.step, b.dt)


def test_round_trip_keeps_every_bit_and_the_dtype(tmp_path):
    sim = FakeSim()
    path = write_checkpoint(tmp_path / "c.h5", sim, metadata={"frame": 7, "note": "x"})
    p, snap = read_checkpoint(path, params=sim.params)
    assert p == sim.params
    assert_same_state(snap, sim.snap)
    assert snap.positions.dtype == np.float32
    assert snap.extra["metadata"] == {"frame": 7, "note": "x"}
    with h5py.File(path, "r") as f:
        assert f.attrs["format_version"] == ck.FORMAT_VERSION
        assert f.attrs["warpsph_version"] == ws.__version__
        assert f["positions"].fletcher32
    assert [q.name for q in tmp_path.iterdir()] == ["c.h5"]  # no temporary file left


def test_errors_name_the_problem(tmp_path):
    sim = FakeSim()
    good = write_checkpoint(tmp_path / "good.h5", sim)
    with pytest.raises(ValueError, match="does not exist"):
        read_checkpoint(tmp_path / "missing.h5")
    junk = tmp_path / "junk.h5"
    junk.write_bytes(b"not an HDF5 file at all" * 100)
    with pytest.raises(ValueError, match="truncated or damaged"):
        read_checkpoint(junk)
    cut = tmp_path / "cut.h5"
    cut.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(ValueError, match="truncated or damaged"):
        read_checkpoint(cut)
    # one flipped byte inside the positions: the Fletcher-32 checksum catches it
    bad = tmp_path / "bad.h5"
    with h5py.File(good, "r") as f:
        offset = f["positions"].id.get_offset() or f["positions"].id.get_chunk_info(0).byte_offset
    data = bytearray(good.read_bytes())
    data[offset + 5] ^= 0xFF
    bad.write_bytes(bytes(data))
    with pytest.raises(ValueError, match="truncated or damaged"):
        read_checkpoint(bad)
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f.attrs["format"] = "something-else"
    with pytest.raises(CheckpointError, match="not a warpsph checkpoint"):
        read_checkpoint(other)
    for attr, value, message in (
        ("warpsph_version", "0.0.1", "written by warpsph 0.0.1"),
        ("format_version", 99, "format version 99"),
        ("complete", False, "incomplete"),
    ):
        path = tmp_path / f"{attr}.h5"
        path.write_bytes(good.read_bytes())
        with h5py.File(path, "r+") as f:
            f.attrs[attr] = value
        with pytest.raises(ValueError, match=message):
            read_checkpoint(path)
    _, snap = read_checkpoint(tmp_path / "warpsph_version.h5", check_version=False)
    assert snap.extra["warpsph_version"] == "0.0.1"
    with pytest.raises(CheckpointError, match=r"other parameters[\s\S]*sound_speed: 1.0 != 2.0"):
        read_checkpoint(good, params=sim.params.replace(sound_speed=2.0))


def test_a_failed_write_leaves_the_previous_checkpoint(tmp_path, monkeypatch):
    path = tmp_path / "c.h5"
    write_checkpoint(path, FakeSim(step=100))

    def crash(f, params, snap, metadata, arrays):
        f.create_dataset("positions", data=snap.positions)  # half-written ...
        raise OSError("disk full (simulated)")

    monkeypatch.setattr(ck, "_write_contents", crash)
    with pytest.raises(OSError, match="simulated"):
        write_checkpoint(path, FakeSim(step=200, seed=1))
    _, snap = read_checkpoint(path)
    assert snap.step == 100
    assert_same_state(snap, FakeSim(step=100).snap)
    assert [q.name for q in tmp_path.iterdir()] == ["c.h5"]


def test_a_killed_writer_leaves_a_complete_checkpoint(tmp_path):
    """SIGKILL a process that rewrites a 2e5-particle checkpoint in a loop: the file always reads."""
    path = tmp_path / "c.h5"
    here = Path(__file__).resolve().parent
    code = f"""
import sys
import test_checkpoint as t
from warpsph.checkpoint import write_checkpoint
for step in range(10**6):
    write_checkpoint({str(path)!r}, t.FakeSim(n=200_000, step=step))
    if step == 0:
        print("first", flush=True)
"""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(here.parent), str(here), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=here, env=env, stdout=subprocess.PIPE, text=True)
    try:
        for line in proc.stdout:  # skip whatever Warp prints when it starts
            if line.strip() == "first":
                break
        time.sleep(0.37)  # somewhere inside a later write
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    _, snap = read_checkpoint(path)
    assert snap.step >= 0
    assert_same_state(snap, FakeSim(n=200_000, step=snap.step).snap)


# -- with the engine ------------------------------------------------------------------------


def small_system():
    """A water block with surface tension on a wall slab: every force term is active."""
    g = (np.arange(6) + 0.5) * DX
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    fluid = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    g2 = (np.arange(-3, 9) + 0.5) * DX
    X, Y, Z = np.meshgrid(g2, g2, -(np.arange(3) + 0.5) * DX, indexing="ij")
    wall = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    s = 2e-7
    p = params(sound_speed=100.0).replace(
        interaction=((s, 0.5 * s), (0.5 * s, 0.0)),
        domain=ws.Domain((-8 * DX, -8 * DX, -8 * DX), (14 * DX, 14 * DX, 14 * DX)),
        reorder_interval=7,
        ramp_steps=10,
    )
    p = p.replace(sound_speed=max(p.min_sound_speed(), 2.0))
    ps = ws.ParticleSet()
    ps.add(wall, type=1)
    ps.add(fluid, type=0, velocities=(0.01, -0.02, 0.0))
    return p, ps


@needs_engine
@pytest.mark.parametrize("device", _engine_devices() if hasattr(ws, "Simulation") else [])
def test_restart_is_bit_identical(tmp_path, device):
    """2N steps == N steps + checkpoint + new Simulation + restore + N steps, bit for bit (CPU, CUDA)."""
    n = 30
    p, ps = small_system()
    ref = ws.Simulation(p, ps, device=device)
    ref.run(steps=2 * n)
    a = ws.Simulation(p, ps, device=device)
    a.run(steps=n)
    write_checkpoint(tmp_path / "c.h5", a)
    p2, saved = read_checkpoint(tmp_path / "c.h5", params=p)
    b = ws.Simulation(p2, ps, device=device)
    ck.restore(b, saved)
    assert (b.step_count, b.time, b.dt) == (a.step_count, a.time, a.dt)
    b.run(steps=n)
    sr, sb = ref.snapshot(), b.snapshot()
    assert sb.step == 2 * n
    np.testing.assert_array_equal(sb.positions, sr.positions)
    np.testing.assert_array_equal(sb.velocities, sr.velocities)
    assert (sb.time, sb.dt) == (sr.time, sr.dt)
    # the run moved: this is not a comparison of two untouched states
    assert np.abs(sr.positions - saved.positions[np.argsort(saved.ids)]).max() > 1e-3 * DX
