"""Checkpoint and restart: the full state of a run in one HDF5 file, written atomically.

A checkpoint holds what :meth:`warpsph.Simulation.restore` needs to continue a run exactly:
positions [m] and velocities [m/s] at the engine's precision (the arrays of the
:class:`warpsph.Snapshot`, unchanged), types, ids, the time t [s], the step count and the last
time step dt [s], plus the resolved parameters (``Parameters.to_dict()`` as JSON), the warpsph
version and a format version. Density, pressure and number density are kept for inspection;
the engine recomputes them. The accelerations a(t) [m/s^2] of the device state are kept too:
they cannot be recomputed exactly (see :func:`restore`).

The file is first written to a temporary file in the same folder, flushed to disk (fsync) and
then renamed over the old checkpoint (``os.replace``), so a writer killed at any point leaves
the previous checkpoint intact. Every dataset carries an HDF5 Fletcher-32 checksum, so a
damaged file is reported instead of read.

    write_checkpoint("out/drop.checkpoint.h5", sim)
    params, snapshot = read_checkpoint("out/drop.checkpoint.h5", params=sim.params)
    restore(sim, snapshot)      # sim.restore plus the saved accelerations
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
import h5py
import numpy as np

from .params import Parameters
from .particles import Snapshot

__all__ = ["FORMAT_VERSION", "CheckpointError", "write_checkpoint", "read_checkpoint", "restore", "parameter_differences"]

FORMAT_VERSION = 1
_FORMAT_NAME = "warpsph-checkpoint"
_ARRAYS = ("positions", "velocities", "types", "ids", "density", "pressure", "number_density")


class CheckpointError(ValueError):
    """A checkpoint that cannot resume this run: missing, damaged, of another format or version, or
    written by another run (other parameters, or, for the runners that keep their own state in its
    metadata, another protocol). A ``ValueError``, so callers that catch those keep working; a caller
    that must tell "move the checkpoint away" from other bad input catches this class."""


def _warpsph_version() -> str:
    import warpsph

    return getattr(warpsph, "__version__", "unknown")


def _fsync_dir(path: Path):
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return  # some platforms cannot open a folder; the rename is still atomic there
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _write_contents(f: h5py.File, params: Parameters, snap: Snapshot, metadata: dict, metadata_arrays: dict):
    f.attrs["format"] = _FORMAT_NAME
    f.attrs["format_version"] = np.int64(FORMAT_VERSION)
    f.attrs["warpsph_version"] = _warpsph_version()
    f.attrs["parameters"] = json.dumps(params.to_dict(), sort_keys=True)
    f.attrs["metadata"] = json.dumps(metadata, sort_keys=True, default=str)
    f.attrs["time"] = np.float64(snap.time)
    f.attrs["step"] = np.int64(snap.step)
    f.attrs["dt"] = np.float64(snap.dt)
    f.attrs["relaxing"] = bool(snap.relaxing)
    n = len(np.asarray(snap.positions))
    f.attrs["particle_count"] = np.int64(n)
    for name in _ARRAYS:
        a = np.ascontiguousarray(getattr(snap, name))
        if a.shape[:1] != (n,):
            raise ValueError(f"snapshot.{name} has shape {a.shape}; expected {n} rows (one per particle)")
        chunks = (max(1, min(n, 1 << 16)),) + a.shape[1:] if n else None
        f.create_dataset(name, data=a, chunks=chunks, fletcher32=n > 0)
    acc = metadata_arrays.get("accelerations")
    if acc is not None:
        acc = np.ascontiguousarray(acc)
        if acc.shape != (n, 3):
            raise ValueError(f"accelerations have shape {acc.shape}; expected ({n}, 3)")
        f.create_dataset("accelerations", data=acc, chunks=(max(1, min(n, 1 << 16)), 3) if n else None, fletcher32=n > 0)
    f.attrs["complete"] = True


def write_checkpoint(path: str | os.PathLike, sim, *, snapshot: Snapshot | None = None, metadata: dict | None = None) -> Path:
    """Write the full state of ``sim`` to ``path`` atomically; returns the path.

    Args:
        path: Checkpoint file to create or replace.
        sim: The :class:`warpsph.Simulation` (its ``params`` and ``snapshot()`` are used).
        snapshot: A snapshot of ``sim`` already taken at this step (in device order,
            ``sim.snapshot(order="device")``), to save a second copy from the device.
        metadata: JSON-able extras kept with the state (the runner stores its frame counter).
    """
    path = Path(path)
    # device order: restoring it reproduces the run bit for bit (see Simulation.restore)
    snap = sim.snapshot(order="device") if snapshot is None else snapshot
    arrays = {}
    state = getattr(sim, "state", None)
    if state is not None and hasattr(state, "accelerations"):
        arrays["accelerations"] = state.accelerations.numpy()
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with h5py.File(tmp, "w") as f:
            _write_contents(f, sim.params, snap, dict(metadata or {}), arrays)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    _fsync_dir(path.parent)
    return path


def restore(sim, snapshot: Snapshot) -> None:
    """Put the state of ``snapshot`` (from :func:`read_checkpoint`) into ``sim``, exactly.

    The saved accelerations a(t) [m/s^2] travel in ``snapshot.extra["accelerations"]``, which
    :meth:`warpsph.Simulation.restore` uses: their viscous part depends on the half-step
    velocities of the step that produced them, so recomputing them would not continue the run
    bit for bit.
    """
    sim.restore(snapshot)


def parameter_differences(a: Parameters, b: Parameters) -> list[str]:
    """Fields in which two parameter sets differ, as ``"name: a != b"`` lines (empty if equal)."""
    da, db = a.to_dict(), b.to_dict()
    out = []
    for k in sorted(set(da) | set(db)):
        if da.get(k) != db.get(k):
            out.append(f"{k}: {da.get(k)!r} != {db.get(k)!r}")
    return out


def read_checkpoint(
    path: str | os.PathLike, *, params: Parameters | None = None, check_version: bool = True
) -> tuple[Parameters, Snapshot]:
    """Read a checkpoint written by :func:`write_checkpoint`.

    Args:
        path: The checkpoint file.
        params: When given, the parameters of the run being resumed: any difference from the
            checkpoint's raises :class:`CheckpointError` naming the fields.
        check_version: Refuse a checkpoint written by another warpsph version (a restart is
            only bit-identical with the code that wrote it).

    Returns:
        ``(parameters, snapshot)``; the runner's metadata is in ``snapshot.extra["metadata"]``.

    Raises:
        CheckpointError: (a ``ValueError``) the file is missing, truncated or damaged, is not a warpsph checkpoint, has
            another format or warpsph version, or its parameters differ from ``params``.
    """
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist")
    try:
        with h5py.File(path, "r") as f:
            attrs = dict(f.attrs)
            fmt = attrs.get("format")
            if isinstance(fmt, bytes):
                fmt = fmt.decode()
            if fmt != _FORMAT_NAME:
                raise CheckpointError(f"{str(path)!r} is not a warpsph checkpoint (format attribute {fmt!r})")
            fv = int(attrs.get("format_version", -1))
            if fv != FORMAT_VERSION:
                raise CheckpointError(
                    f"checkpoint {str(path)!r} has format version {fv}; this warpsph reads format version "
                    f"{FORMAT_VERSION}"
                )
            if not attrs.get("complete", False):
                raise CheckpointError(f"checkpoint {str(path)!r} is incomplete (its writer did not finish)")
            version = str(attrs.get("warpsph_version"))
            if check_version and version != _warpsph_version():
                raise CheckpointError(
                    f"checkpoint {str(path)!r} was written by warpsph {version}; this is warpsph "
                    f"{_warpsph_version()} (a restart is only exact with the version that wrote it; "
                    "pass check_version=False to read it anyway)"
                )
            missing = [k for k in _ARRAYS if k not in f]
            if missing:
                raise CheckpointError(f"checkpoint {str(path)!r} lacks the datasets {missing}")
            arrays = {k: f[k][()] for k in _ARRAYS}
            accelerations = f["accelerations"][()] if "accelerations" in f else None
    except OSError as e:
        raise CheckpointError(f"checkpoint {str(path)!r} cannot be read (truncated or damaged file): {e}") from None

    try:
        saved = Parameters.from_dict(json.loads(attrs["parameters"]))
        metadata = json.loads(attrs.get("metadata", "{}"))
    except (KeyError, TypeError, ValueError) as e:
        raise CheckpointError(f"checkpoint {str(path)!r} has unreadable parameters: {e}") from None
    n = int(attrs.get("particle_count", -1))
    for k, a in arrays.items():
        if a.shape[:1] != (n,):
            raise CheckpointError(f"checkpoint {str(path)!r}: dataset {k!r} has shape {a.shape}, expected {n} rows")
    for k in ("positions", "velocities"):
        if arrays[k].shape != (n, 3):
            raise CheckpointError(f"checkpoint {str(path)!r}: {k} has shape {arrays[k].shape}, expected ({n}, 3)")
    time, dt = float(attrs["time"]), float(attrs["dt"])
    if not (math.isfinite(time) and math.isfinite(dt)):
        raise CheckpointError(f"checkpoint {str(path)!r} holds time = {time!r} s, dt = {dt!r} s; both must be finite")
    if n and (arrays["types"].min() < 0 or arrays["types"].max() >= saved.type_count):
        raise CheckpointError(
            f"checkpoint {str(path)!r} has particle types outside 0..{saved.type_count - 1} of its parameters"
        )
    if params is not None:
        diff = parameter_differences(saved, params)
        if diff:
            raise CheckpointError(
                f"checkpoint {str(path)!r} was written with other parameters than this run; differing "
                "fields (checkpoint != run):\n  " + "\n  ".join(diff)
            )
    snap = Snapshot(
        time=time,
        step=int(attrs["step"]),
        dt=dt,
        relaxing=bool(attrs.get("relaxing", False)),
        extra={"metadata": metadata, "warpsph_version": version, "path": str(path), "accelerations": accelerations},
        **arrays,
    )
    return saved, snap

