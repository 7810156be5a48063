"""Transient VTKHDF output for ParaView (VTKHDF 2.0 temporal PolyData, one vertex per particle).

ParaView opens the file with its VTKHDF reader and shows the physical time [s] of every frame.
Each frame appends its particles to flat, chunked, gzip+shuffle datasets and records where they
start in the ``/VTKHDF/Steps`` group, so particle counts may change from frame to frame and a
run can be appended to (a resumed run) without rewriting earlier frames.

Point arrays (all SI, the unit is the ``units`` attribute of each dataset):
``Velocity`` [m/s] (vectors), ``Density`` [kg/m^3], ``Pressure`` [Pa], ``NumberDensity``
[m^-3], ``Type`` (index into ``Parameters.types``) and ``Id`` (persistent particle id).

Walls do not move, so by default (``solids="separate"``) solid particles are written once into
a static PolyData file beside the transient one (``drop.vtkhdf`` -> ``drop_walls.vtkhdf``);
``solids="every_frame"`` keeps them in every frame instead (useful with wall pressures that
change, ``WallPressure.SUMMATION``), ``solids="omit"`` drops them.

The resolved parameters (``Parameters.to_dict()`` as a JSON string), the warpsph version and the
exact time, step number and time step of each frame are kept in the ``/warpsph`` group, outside
``/VTKHDF`` where VTK ignores it. ``Steps/Values`` must increase for ParaView, so frames taken
during the relaxation (all at t = 0) are listed one ulp apart there.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

__all__ = ["VTKHDFRun", "VTKHDFWriter", "read_vtkhdf"]

_VERSION = (2, 0)
_TOPOLOGIES = ("Vertices", "Lines", "Polygons", "Strips")
# name, units, components, dtype, Snapshot field, VTK "Attribute"
_POINT_ARRAYS = (
    ("Velocity", "m/s", 3, np.float32, "velocities", "Vectors"),
    ("Density", "kg/m^3", 1, np.float32, "density", "Scalars"),
    ("Pressure", "Pa", 1, np.float32, "pressure", None),
    ("NumberDensity", "m^-3", 1, np.float32, "number_density", None),
    ("Type", "1", 1, np.int32, "types", None),
    ("Id", "1", 1, np.int64, "ids", None),
)
_SOLIDS = ("separate", "every_frame", "omit")


def _warpsph_version() -> str:
    import warpsph

    return getattr(warpsph, "__version__", "unknown")


def _ascii_attr(obj, name: str, value: str):
    """Fixed-length ASCII string attribute (what the VTK reader expects for ``Type``)."""
    data = value.encode("ascii")
    obj.attrs.create(name, data, dtype=h5py.string_dtype("ascii", len(data)))


class _Appender:
    """Creates resizable datasets and appends rows to them."""

    def __init__(self, compression: int | None, chunk: int):
        self.compression = compression
        self.chunk = chunk

    def create(self, group, name, dtype, components=1, *, big=True, units=None):
        shape = (0,) if components == 1 else (0, components)
        maxshape = (None,) if components == 1 else (None, components)
        rows = self.chunk if big else 256
        chunks = (rows,) if components == 1 else (rows, components)
        kw = {}
        if big and self.compression:
            kw = {"compression": "gzip", "compression_opts": int(self.compression), "shuffle": True}
        ds = group.create_dataset(name, shape=shape, maxshape=maxshape, dtype=dtype, chunks=chunks, **kw)
        if units is not None:
            ds.attrs["units"] = units
        return ds

    @staticmethod
    def append(ds, values):
        values = np.asarray(values, dtype=ds.dtype)
        n = ds.shape[0]
        ds.resize(n + len(values), axis=0)
        if len(values):
            ds[n:] = values


def _write_polydata_skeleton(root, app: _Appender, *, transient: bool):
    """Create the /VTKHDF groups and empty datasets of a (temporal) PolyData."""
    root.attrs.create("Version", np.array(_VERSION, dtype=np.int64))
    _ascii_attr(root, "Type", "PolyData")
    app.create(root, "NumberOfPoints", np.int64, big=False)
    app.create(root, "Points", np.float32, 3, units="m")
    for topo in _TOPOLOGIES:
        g = root.create_group(topo)
        app.create(g, "NumberOfCells", np.int64, big=False)
        app.create(g, "NumberOfConnectivityIds", np.int64, big=False)
        app.create(g, "Offsets", np.int64, big=topo == "Vertices")
        app.create(g, "Connectivity", np.int64, big=topo == "Vertices")
    pd = root.create_group("PointData")
    for name, units, comp, dtype, _, attribute in _POINT_ARRAYS:
        ds = app.create(pd, name, dtype, comp, units=units)
        if attribute is not None:
            _ascii_attr(ds, "Attribute", attribute)
            _ascii_attr(pd, attribute, name)
    root.create_group("CellData")
    root.create_group("FieldData")
    if transient:
        st = root.create_group("Steps")
        st.attrs["NSteps"] = np.int64(0)
        app.create(st, "Values", np.float64, big=False, units="s")
        app.create(st, "PartOffsets", np.int64, big=False)
        app.create(st, "NumberOfParts", np.int64, big=False)
        app.create(st, "PointOffsets", np.int64, big=False)
        app.create(st, "CellOffsets", np.int64, 4, big=False)
        app.create(st, "ConnectivityIdOffsets", np.int64, 4, big=False)
        pdo = st.create_group("PointDataOffsets")
        for name, *_ in _POINT_ARRAYS:
            app.create(pdo, name, np.int64, big=False)
        st.create_group("CellDataOffsets")
        st.create_group("FieldDataOffsets")


def _append_part(root, app: _Appender, fields: dict[str, np.ndarray]):
    """Append one part (a frame's particles): points, vertex cells and point arrays."""
    x = fields["positions"]
    n = len(x)
    app.append(root["Points"], x)
    for name, _, _, _, field, _ in _POINT_ARRAYS:
        app.append(root["PointData"][name], fields[field])
    v = root["Vertices"]
    app.append(v["Offsets"], np.arange(n + 1, dtype=np.int64))
    app.append(v["Connectivity"], np.arange(n, dtype=np.int64))
    app.append(v["NumberOfConnectivityIds"], [n])
    app.append(v["NumberOfCells"], [n])
    for topo in _TOPOLOGIES[1:]:
        g = root[topo]
        app.append(g["Offsets"], [0])
        app.append(g["NumberOfConnectivityIds"], [0])
        app.append(g["NumberOfCells"], [0])
    app.append(root["NumberOfPoints"], [n])


def _select(snapshot, mask) -> dict[str, np.ndarray]:
    names = ["positions"] + [f for *_, f, _ in _POINT_ARRAYS]
    out = {}
    for f in names:
        a = np.asarray(getattr(snapshot, f))
        out[f] = a if mask is None else a[mask]
    return out


class VTKHDFWriter:
    """Append :class:`warpsph.Snapshot` frames to a transient VTKHDF PolyData file.

    Args:
        path: File to write (``*.vtkhdf``, ``*.hdf`` or ``*.h5``).
        params: The run's :class:`warpsph.Parameters` (stored as JSON; tells solids from fluids).
        solids: ``"separate"`` (walls once into ``<stem>_walls<suffix>``), ``"every_frame"`` or
            ``"omit"``.
        keep_frames: Keep the first ``keep_frames`` frames of an existing file (a resumed run)
            and append after them; later frames there are discarded. 0 starts a new file.
        compression: gzip level 1-9 for the particle datasets (with the shuffle filter); 0 or
            ``None`` for none.
        chunk_points: Rows per HDF5 chunk of the particle datasets.
        info: Free-form scene description stored as JSON.

    Every frame is flushed to disk when :meth:`write` returns; use as a context manager or call
    :meth:`close`.
    """

    def __init__(
        self,
        path: str | os.PathLike,
        params,
        *,
        solids: str = "separate",
        keep_frames: int = 0,
        compression: int | None = 4,
        chunk_points: int = 65536,
        info: dict | None = None,
    ):
        if solids not in _SOLIDS:
            raise ValueError(f"solids = {solids!r}; it must be one of {_SOLIDS}")
        if int(keep_frames) != keep_frames or keep_frames < 0:
            raise ValueError(f"keep_frames = {keep_frames!r}; it must be an integer >= 0")
        if compression and not 1 <= int(compression) <= 9:
            raise ValueError(f"compression = {compression!r}; give a gzip level 1-9, or 0 for none")
        self.path = Path(path)
        self.walls_path = self.path.with_name(f"{self.path.stem}_walls{self.path.suffix}")
        self._params = params
        self._solids = solids
        self._fluid_ids = np.array(params.fluid_type_ids, dtype=np.int64)
        self._app = _Appender(compression, int(chunk_points))
        self._info = dict(info or {})
        if keep_frames > 0 and self.path.exists():
            self._file = h5py.File(self.path, "r+")
            self._truncate(int(keep_frames))
        else:
            self._file = h5py.File(self.path, "w")
            self._create()
        self._nsteps = int(self._file["VTKHDF/Steps"].attrs["NSteps"])
        self._walls_done = solids != "separate" or (keep_frames > 0 and self.walls_path.exists())
        if not self._walls_done or (solids != "separate" and keep_frames == 0):
            if self.walls_path.exists():  # an earlier run's: it would be read back as this run's walls
                self.walls_path.unlink()

    # -- public -------------------------------------------------------------------------------

    @property
    def frame_count(self) -> int:
        """Frames in the file (kept ones included)."""
        return self._nsteps

    @property
    def files(self) -> list[Path]:
        """The files written (transient file first)."""
        return [self.path] + ([self.walls_path] if self.walls_path.exists() else [])

    def write(self, snapshot) -> int:
        """Append one frame; returns its step index."""
        if self._file is None:
            raise ValueError(f"VTKHDFWriter for {str(self.path)!r} is closed")
        types = np.asarray(snapshot.types)
        fluid = np.isin(types, self._fluid_ids)
        if not self._walls_done:
            self._write_walls(_select(snapshot, ~fluid))
        mask = None if self._solids == "every_frame" else fluid
        if mask is not None and mask.all():
            mask = None
        root = self._file["VTKHDF"]
        st = root["Steps"]
        step = int(st.attrs["NSteps"])
        parts = root["NumberOfPoints"].shape[0]
        points = root["Points"].shape[0]
        cells = [0] * len(_TOPOLOGIES)
        if step > 0:  # cells before this step: the previous step's offset plus its own cells
            prev, last = st["CellOffsets"][step - 1], parts - 1
            cells = [int(prev[j]) + int(root[t]["NumberOfCells"][last]) for j, t in enumerate(_TOPOLOGIES)]
        conn = [root[t]["Connectivity"].shape[0] for t in _TOPOLOGIES]
        _append_part(root, self._app, _select(snapshot, mask))
        app = self._app
        t = float(snapshot.time)
        if step > 0:
            # ParaView needs increasing step times; frames of the relaxation all have t = 0, so
            # such a repeat is moved up by one ulp (the exact time stays in /warpsph/Time)
            t = max(t, float(np.nextafter(st["Values"][step - 1], np.inf)))
        app.append(st["Values"], [t])
        app.append(st["PartOffsets"], [parts])
        app.append(st["NumberOfParts"], [1])
        app.append(st["PointOffsets"], [points])
        app.append(st["CellOffsets"], [cells])
        app.append(st["ConnectivityIdOffsets"], [conn])
        for name, *_ in _POINT_ARRAYS:
            app.append(st["PointDataOffsets"][name], [points])
        meta = self._file["warpsph"]
        app.append(meta["Time"], [float(snapshot.time)])
        app.append(meta["Step"], [int(snapshot.step)])
        app.append(meta["TimeStep"], [float(snapshot.dt)])
        st.attrs["NSteps"] = np.int64(step + 1)
        self._file.flush()
        self._nsteps = step + 1
        return step

    def close(self):
        """Close the file (it stays readable after any later failure of the run)."""
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> "VTKHDFWriter":
        return self

    def __exit__(self, *exc):
        self.close()

    # -- internals ----------------------------------------------------------------------------

    def _describe(self, group):
        group.attrs["solids"] = self._solids
        group.attrs["parameters"] = json.dumps(self._params.to_dict(), sort_keys=True)
        group.attrs["warpsph_version"] = _warpsph_version()
        group.attrs["info"] = json.dumps(self._info, sort_keys=True, default=str)
        group.attrs["units"] = json.dumps(
            {"length": "m", "time": "s", "velocity": "m/s", "density": "kg/m^3", "pressure": "Pa"}
        )

    def _create(self):
        f = self._file
        _write_polydata_skeleton(f.create_group("VTKHDF"), self._app, transient=True)
        meta = f.create_group("warpsph")
        self._describe(meta)
        self._app.create(meta, "Time", np.float64, big=False, units="s")
        self._app.create(meta, "Step", np.int64, big=False)
        self._app.create(meta, "TimeStep", np.float64, big=False, units="s")

    def _truncate(self, keep: int):
        """Drop every frame from ``keep`` on, so appending continues after frame keep-1."""
        f = self._file
        if "VTKHDF/Steps" not in f or "warpsph" not in f:
            raise ValueError(f"{str(self.path)!r} is not a transient VTKHDF file written by warpsph")
        root = f["VTKHDF"]
        st = root["Steps"]
        nsteps = int(st.attrs["NSteps"])
        self._describe(f["warpsph"])
        if keep >= nsteps:
            return
        parts = int(st["PartOffsets"][keep])
        points = int(st["PointOffsets"][keep])
        cells = st["CellOffsets"][keep]
        conn = st["ConnectivityIdOffsets"][keep]
        root["NumberOfPoints"].resize(parts, axis=0)
        root["Points"].resize(points, axis=0)
        for name, *_ in _POINT_ARRAYS:
            root["PointData"][name].resize(points, axis=0)
        for j, topo in enumerate(_TOPOLOGIES):
            g = root[topo]
            for name in ("NumberOfCells", "NumberOfConnectivityIds"):
                g[name].resize(parts, axis=0)
            g["Offsets"].resize(int(cells[j]) + parts, axis=0)
            g["Connectivity"].resize(int(conn[j]), axis=0)
        for ds in list(st.values()) + list(st["PointDataOffsets"].values()) + [f["warpsph/" + k] for k in ("Time", "Step", "TimeStep")]:
            if isinstance(ds, h5py.Dataset):
                ds.resize(keep, axis=0)
        st.attrs["NSteps"] = np.int64(keep)
        f.flush()

    def _write_walls(self, fields: dict[str, np.ndarray]):
        self._walls_done = True
        if len(fields["positions"]) == 0:
            return
        tmp = self.walls_path.with_name(f".{self.walls_path.name}.tmp{os.getpid()}")
        try:
            with h5py.File(tmp, "w") as f:
                root = f.create_group("VTKHDF")
                _write_polydata_skeleton(root, self._app, transient=False)
                _append_part(root, self._app, fields)
                self._describe(f.create_group("warpsph"))
            os.replace(tmp, self.walls_path)
        finally:
            if tmp.exists():
                tmp.unlink()


# -- reading back ---------------------------------------------------------------------------------


def _read_part(root, start: int, count: int) -> dict[str, np.ndarray]:
    out = {"positions": np.asarray(root["Points"][start : start + count], dtype=np.float64)}
    for name, _, _, dtype, field, _ in _POINT_ARRAYS:
        a = root["PointData"][name][start : start + count]
        out[field] = np.asarray(a, dtype=np.float64 if np.issubdtype(dtype, np.floating) else dtype)
    return out


@dataclass
class VTKHDFRun:
    """A transient VTKHDF file written by :class:`VTKHDFWriter`, read back for analysis.

    Attributes:
        path: The transient file.
        params: The run's :class:`warpsph.Parameters` (from the file's JSON).
        info: The scene's description (``Scene.info``: options, bodies, ...).
        times: [F] exact physical time of every frame [s] (0 during the relaxation).
        steps: [F] step number of every frame.
        dts: [F] time step of every frame [s].
        walls: The static solid particles of ``<stem>_walls<suffix>`` (``solids="separate"``) as
            Snapshot fields, or None (walls in every frame, or none written).

    ``run.frame(k)`` (or iterating over ``run``) gives frame k as a :class:`warpsph.Snapshot` in id
    order, walls included, so :mod:`warpsph.analysis` takes it as it takes a live run's snapshot;
    ``run.frames(ks)`` gives several from one opening of the file.
    Positions and the point arrays are stored in float32: lengths come back to about 1e-7 of the
    domain size. Frames are read one at a time from the file.
    """

    path: Path
    params: object
    info: dict
    times: np.ndarray
    steps: np.ndarray
    dts: np.ndarray
    walls: dict | None

    def __len__(self) -> int:
        return len(self.times)

    def __iter__(self):
        return self.frames()

    def frame(self, k: int, *, walls: bool = True):
        """Frame ``k`` (negative counts from the end) as a Snapshot; ``walls=False`` leaves the wall file's
        solids out."""
        k = self._index(k)
        with self._open() as f:
            try:
                return self._snapshot(f["VTKHDF"], k, walls)
            except (OSError, KeyError) as e:
                raise self._damaged(k, e) from None

    def frames(self, indices=None, *, walls: bool = True):
        """Frames ``indices`` (default: all, in order; negative counts from the end) as Snapshots, one at a time,
        from one opening of the file (``frame(k)`` in a loop opens it once per frame)."""
        ks = range(len(self)) if indices is None else [self._index(k) for k in indices]
        with self._open() as f:
            root = f["VTKHDF"]
            for k in ks:
                try:
                    snap = self._snapshot(root, k, walls)
                except (OSError, KeyError) as e:
                    raise self._damaged(k, e) from None
                yield snap

    def _open(self):
        """The file, opened for reading; a file that is gone or cannot be opened is a ValueError naming it."""
        try:
            return h5py.File(self.path, "r", locking=False)
        except OSError as e:
            raise ValueError(f"{str(self.path)!r} cannot be opened (moved, deleted or damaged since it was read?): "
                             f"{e}") from None

    def _damaged(self, k: int, e: Exception) -> ValueError:
        """The error for frame ``k`` that h5py could not read: the file is damaged (or was cut short) there; the
        frames before it may still read."""
        return ValueError(f"frame {k} of {str(self.path)!r} cannot be read (the file is damaged or was cut short "
                          f"there; frames 0-{k - 1} may still read): {e}" if k else
                          f"frame 0 of {str(self.path)!r} cannot be read (the file is damaged): {e}")

    def _index(self, k: int) -> int:
        n = len(self)
        if not -n <= k < n:
            raise IndexError(f"frame {k} of {str(self.path)!r}, which holds {n} frames")
        return k % n

    def _snapshot(self, root, k: int, walls: bool):
        from ..particles import Snapshot

        st = root["Steps"]
        part = int(st["PartOffsets"][k])
        fields = _read_part(root, int(st["PointOffsets"][k]), int(root["NumberOfPoints"][part]))
        if walls and self.walls is not None:
            fields = {key: np.concatenate([fields[key], self.walls[key]]) for key in fields}
        order = np.argsort(fields["ids"], kind="stable")
        fields = {key: v[order] for key, v in fields.items()}
        return Snapshot(time=float(self.times[k]), step=int(self.steps[k]), dt=float(self.dts[k]),
                        relaxing=bool(self.steps[k] < self.params.relax_steps), **fields)


def read_vtkhdf(path: str | os.PathLike) -> VTKHDFRun:
    """Open a transient VTKHDF file of a warpsph run (``out/NAME.vtkhdf``) for analysis: its parameters,
    scene info and frame times now, the frames on demand (:class:`VTKHDFRun`). A file that warpsph did not
    write, or that is damaged, is a ValueError naming it."""
    from ..params import Parameters

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{str(path)!r} does not exist")
    try:
        with h5py.File(path, "r", locking=False) as f:  # also while the run still writes it (NSteps comes last)
            if "warpsph" not in f or "VTKHDF/Steps" not in f:
                raise ValueError(f"{str(path)!r} is not a transient VTKHDF file written by warpsph")
            meta = f["warpsph"]
            params = Parameters.from_dict(json.loads(meta.attrs["parameters"]))
            info = json.loads(meta.attrs["info"]) if "info" in meta.attrs else {}
            solids = meta.attrs.get("solids", "separate")  # files before the attribute: walls file if there
            n = int(f["VTKHDF/Steps"].attrs["NSteps"])
            times, steps, dts = (np.asarray(meta[key][:n]) for key in ("Time", "Step", "TimeStep"))
    except OSError as e:
        raise ValueError(f"{str(path)!r} cannot be read as HDF5 (truncated or damaged?): {e}") from None
    walls = None
    walls_path = path.with_name(f"{path.stem}_walls{path.suffix}")
    if solids == "separate" and walls_path.is_file():
        try:
            with h5py.File(walls_path, "r", locking=False) as f:
                walls = _read_part(f["VTKHDF"], 0, int(f["VTKHDF/Points"].shape[0]))
        except (OSError, KeyError) as e:
            raise ValueError(f"{str(walls_path)!r} cannot be read as the run's wall file: {e}") from None
    return VTKHDFRun(path=path, params=params, info=info, times=times, steps=steps.astype(np.int64), dts=dts,
                     walls=walls)

