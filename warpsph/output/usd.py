"""USD particle caches for usdview, Omniverse, Houdini and Blender.

One ``UsdGeom.Points`` prim per particle type. Fluid types are time-sampled, one layer per
frame, and stitched together with value clips (``UsdUtils.StitchClips``), so writing frame k
costs the same as writing frame 0, memory stays flat, and a crash loses at most the frame being
written. Solid (wall) types do not move: they are written once, without time samples.

Files written for ``UsdWriter("out/drop.usdc", params)``::

    out/drop.usdc                           root layer: open this one
    out/drop_usd/clips.usdc                 value-clip metadata on /World/Fluids
    out/drop_usd/clips.topology.usdc        prims and attributes of the frames (StitchClips)
    out/drop_usd/clips.manifest.usdc        attributes the clips provide (StitchClips)
    out/drop_usd/walls.usdc                 solid types, no time samples
    out/drop_usd/frames/drop.00000.usdc     frame 0: samples at time code 0, ...

Time code k is frame k. ``timeCodesPerSecond`` is 1 / (frame interval in simulated seconds), so
``velocities`` [m/s] agree with the motion between samples (viewers extrapolate points with
them for motion blur and sub-frame sampling); ``framesPerSecond`` (default 24) is only the
playback rate. Units are SI: ``metersPerUnit = 1``, ``upAxis = Z``. The physical time of each
frame is the time-sampled attribute ``/World/Fluids.warpsph:time`` [s].

When the clip stage is stitched: after each of the first 50 frames, then whenever the frames
written since the last stitch reach 2 % of all frames (stitching reads every frame layer, so
this keeps its cost per frame bounded), and always on :meth:`UsdWriter.close`. After a crash
every completed frame layer is on disk; :func:`stitch_usd` rebuilds the clip stage from them.
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np
from pxr import Sdf, Tf, UsdUtils, Vt

__all__ = ["UsdWriter", "stitch_usd"]

_FLT_MAX = float(np.finfo(np.float32).max)
_PLAYBACK_FPS = 24.0

# Display colours per type index (fluids blue-ish, solids grey-ish); only a viewing aid.
_FLUID_COLOURS = ((0.12, 0.45, 0.85), (0.85, 0.33, 0.10), (0.20, 0.65, 0.30), (0.60, 0.25, 0.70))
_SOLID_COLOURS = ((0.55, 0.55, 0.55), (0.40, 0.36, 0.30), (0.70, 0.68, 0.62))


def _warpsph_version() -> str:
    import warpsph

    return getattr(warpsph, "__version__", "unknown")


def _prim_name(name: str, used: set[str]) -> str:
    base = Tf.MakeValidIdentifier(str(name)) or "type"
    out, k = base, 1
    while out in used:
        k += 1
        out = f"{base}_{k}"
    used.add(out)
    return out


def _extent(points: np.ndarray, radius: float) -> Vt.Vec3fArray:
    """Axis-aligned bounds of spheres of ``radius`` around ``points``; the empty box if none."""
    if len(points) == 0:
        return Vt.Vec3fArray([(_FLT_MAX,) * 3, (-_FLT_MAX,) * 3])
    lo = points.min(axis=0) - radius
    hi = points.max(axis=0) + radius
    return Vt.Vec3fArray.FromNumpy(np.stack([lo, hi]).astype(np.float32))


def _f32(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float32)


class _Paths:
    """File names of one cache (see the module docstring)."""

    def __init__(self, path: str | os.PathLike):
        self.root = Path(path)
        self.ext = self.root.suffix.lower()
        if self.ext not in (".usd", ".usdc", ".usda"):
            raise ValueError(f"USD path {str(self.root)!r} must end in .usdc, .usda or .usd")
        self.stem = self.root.stem
        self.dir = self.root.with_name(f"{self.stem}_usd")
        self.frames = self.dir / "frames"
        self.clips = self.dir / f"clips{self.ext}"
        self.topology = Path(UsdUtils.GenerateClipTopologyName(str(self.clips)))
        self.walls = self.dir / f"walls{self.ext}"
        self._frame_re = re.compile(rf"^{re.escape(self.stem)}\.(\d+){re.escape(self.ext)}$")

    def frame(self, index: int) -> Path:
        return self.frames / f"{self.stem}.{index:05d}{self.ext}"

    def existing_frames(self) -> dict[int, Path]:
        if not self.frames.is_dir():
            return {}
        out = {}
        for p in self.frames.iterdir():
            m = self._frame_re.match(p.name)
            if m:
                out[int(m.group(1))] = p
        return out


def _export_atomic(layer: Sdf.Layer, path: Path):
    """Write ``layer`` to ``path`` through a temporary file in the same folder and a rename."""
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
    try:
        if not layer.Export(str(tmp)):
            raise OSError(f"could not write USD layer {str(path)!r}")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    held = Sdf.Layer.Find(str(path))
    if held is not None:  # a stage in this process still holds the old file: refresh it
        held.Reload(True)


def _attr(prim: Sdf.PrimSpec, name: str, type_name, *, custom: bool = False, interpolation: str | None = None):
    a = Sdf.AttributeSpec(prim, name, type_name, Sdf.VariabilityVarying, custom)
    if interpolation is not None:
        a.SetInfo("interpolation", interpolation)
    return a


def _def_prim(layer: Sdf.Layer, path: str, type_name: str) -> Sdf.PrimSpec:
    spec = Sdf.CreatePrimInLayer(layer, path)
    spec.specifier = Sdf.SpecifierDef
    spec.typeName = type_name
    return spec


class UsdWriter:
    """Write :class:`warpsph.Snapshot` frames as a USD particle cache (see the module docstring).

    Args:
        path: Root layer to create, ``*.usdc`` (binary, recommended) or ``*.usda`` (text; every
            layer of the cache then uses that format).
        params: The run's :class:`warpsph.Parameters` (type names, dx for the point widths; the
            parameters are stored as JSON in the root layer's ``customLayerData``).
        frame_interval: Simulated time between frames [s]; sets ``timeCodesPerSecond``. When
            ``None`` it is taken from the times of the first and last frame written.
        frames_per_second: Playback rate written as ``framesPerSecond``.
        keep_frames: Keep frames 0 .. keep_frames-1 already in the cache (a resumed run) and
            continue at frame ``keep_frames``; other frame layers there are removed. 0 starts afresh.
        info: Free-form scene description stored as JSON in ``customLayerData``.

    Use as a context manager, or call :meth:`close`, so the last frames are stitched.
    """

    # Stitch after each of the first _eager_frames frames, then every n / _eager_frames frames.
    _eager_frames = 50

    def __init__(
        self,
        path: str | os.PathLike,
        params,
        *,
        frame_interval: float | None = None,
        frames_per_second: float = _PLAYBACK_FPS,
        keep_frames: int = 0,
        info: dict | None = None,
    ):
        self._paths = _Paths(path)
        if frame_interval is not None and not (math.isfinite(frame_interval) and frame_interval > 0.0):
            raise ValueError(f"frame_interval = {frame_interval!r} s; it must be a finite number > 0")
        if int(keep_frames) != keep_frames or keep_frames < 0:
            raise ValueError(f"keep_frames = {keep_frames!r}; it must be an integer >= 0")
        self._params = params
        self._frame_interval = frame_interval
        self._fps = float(frames_per_second)
        self._info = dict(info or {})
        self._radius = 0.5 * float(params.dx)
        used: set[str] = set()
        self._names = {k: _prim_name(t.name, used) for k, t in enumerate(params.types)}
        self._fluids = list(params.fluid_type_ids)
        self._solids = list(params.solid_type_ids)
        self._closed = False

        p = self._paths
        p.frames.mkdir(parents=True, exist_ok=True)
        self._times: dict[int, float] = {}
        for k, f in sorted(p.existing_frames().items()):
            if k < keep_frames:
                self._times[k] = _read_frame_time(f)
            else:
                f.unlink()
        self._next = int(keep_frames)
        self._walls_written = keep_frames > 0 and p.walls.exists()
        self._stitched_count = 0
        if not self._walls_written and p.walls.exists():
            p.walls.unlink()

    # -- public -------------------------------------------------------------------------------

    @property
    def path(self) -> Path:
        """The root layer [file]."""
        return self._paths.root

    @property
    def frame_count(self) -> int:
        """Frames in the cache (kept ones included)."""
        return len(self._times)

    @property
    def files(self) -> list[Path]:
        """Every file of the cache written so far (root first)."""
        p = self._paths
        out = [p.root, p.clips, p.topology, Path(UsdUtils.GenerateClipManifestName(str(p.clips)))]
        if p.walls.exists():
            out.append(p.walls)
        out += [p.frame(k) for k in sorted(self._times)]
        return [f for f in out if f.exists()]

    def write(self, snapshot) -> int:
        """Append one frame; returns its index (its time code)."""
        if self._closed:
            raise ValueError(f"UsdWriter for {str(self.path)!r} is closed")
        k = self._next
        types = np.asarray(snapshot.types)
        if not self._walls_written:
            self._write_walls(snapshot, types)
        self._write_frame(k, snapshot, types)
        self._times[k] = float(snapshot.time)
        self._next = k + 1
        n, e = len(self._times), self._eager_frames
        if n <= e or n - self._stitched_count >= max(1, n // e):
            self._stitch()
        return k

    def close(self):
        """Stitch every frame into the clip stage; further writes are refused."""
        if self._closed:
            return
        self._closed = True
        if self._times:
            self._stitch()

    def __enter__(self) -> "UsdWriter":
        return self

    def __exit__(self, *exc):
        self.close()

    # -- internals ----------------------------------------------------------------------------

    def _time_codes_per_second(self) -> float:
        if self._frame_interval is not None:
            return 1.0 / self._frame_interval
        return _infer_tcps(self._times)

    @staticmethod
    def _picker(types: np.ndarray, k: int):
        """A function selecting the rows of type ``k`` (no copy when every row is of it)."""
        mask = types == k
        if mask.all():
            return np.asarray
        return lambda a: np.asarray(a)[mask]

    def _points_prim(self, layer, path, snapshot, types, k, *, time=None):
        """Author one Points prim for type ``k``: samples at ``time``, or defaults if ``None``."""
        pick = self._picker(types, k)
        x = _f32(pick(snapshot.positions))
        n = len(x)
        spec = _def_prim(layer, path, "Points")
        values = {
            ("points", Sdf.ValueTypeNames.Point3fArray, None): Vt.Vec3fArray.FromNumpy(x),
            ("widths", Sdf.ValueTypeNames.FloatArray, "vertex"): Vt.FloatArray.FromNumpy(
                np.full(n, 2.0 * self._radius, dtype=np.float32)
            ),
            ("ids", Sdf.ValueTypeNames.Int64Array, None): Vt.Int64Array.FromNumpy(
                np.ascontiguousarray(pick(snapshot.ids), dtype=np.int64)
            ),
            ("extent", Sdf.ValueTypeNames.Float3Array, None): _extent(x, self._radius),
            ("primvars:type", Sdf.ValueTypeNames.IntArray, "vertex"): Vt.IntArray.FromNumpy(
                np.ascontiguousarray(pick(snapshot.types), dtype=np.int32)
            ),
            ("primvars:density", Sdf.ValueTypeNames.FloatArray, "vertex"): Vt.FloatArray.FromNumpy(
                _f32(pick(snapshot.density))
            ),
            ("primvars:pressure", Sdf.ValueTypeNames.FloatArray, "vertex"): Vt.FloatArray.FromNumpy(
                _f32(pick(snapshot.pressure))
            ),
        }
        if time is not None:
            values[("velocities", Sdf.ValueTypeNames.Vector3fArray, None)] = Vt.Vec3fArray.FromNumpy(
                _f32(pick(snapshot.velocities))
            )
        for (name, tn, interp), v in values.items():
            a = _attr(spec, name, tn, interpolation=interp)
            if time is None:
                a.default = v
            else:
                layer.SetTimeSample(a.path, time, v)
        # Unsampled in every frame, so it lands in the clip topology: a viewing aid only.
        fluid = self._params.types[k].is_fluid
        palette = _FLUID_COLOURS if fluid else _SOLID_COLOURS
        colour = palette[(self._fluids if fluid else self._solids).index(k) % len(palette)]
        a = _attr(spec, "primvars:displayColor", Sdf.ValueTypeNames.Color3fArray, interpolation="constant")
        a.default = Vt.Vec3fArray([colour])
        return spec

    def _write_frame(self, index: int, snapshot, types: np.ndarray):
        p = self._paths
        layer = Sdf.Layer.CreateAnonymous(f"frame{p.ext}")
        t = float(index)
        layer.startTimeCode = t
        layer.endTimeCode = t
        if self._frame_interval is not None:
            layer.timeCodesPerSecond = 1.0 / self._frame_interval
        layer.customLayerData = {"warpsph:time": float(snapshot.time), "warpsph:step": int(snapshot.step)}
        with Sdf.ChangeBlock():
            _def_prim(layer, "/World", "Xform")
            fl = _def_prim(layer, "/World/Fluids", "Scope")
            a = _attr(fl, "warpsph:time", Sdf.ValueTypeNames.Double, custom=True)
            layer.SetTimeSample(a.path, t, float(snapshot.time))
            a = _attr(fl, "warpsph:step", Sdf.ValueTypeNames.Int64, custom=True)
            layer.SetTimeSample(a.path, t, int(snapshot.step))
            for k in self._fluids:
                self._points_prim(layer, f"/World/Fluids/{self._names[k]}", snapshot, types, k, time=t)
        _export_atomic(layer, p.frame(index))

    def _write_walls(self, snapshot, types: np.ndarray):
        p = self._paths
        layer = Sdf.Layer.CreateAnonymous(f"walls{p.ext}")
        with Sdf.ChangeBlock():
            _def_prim(layer, "/World", "Xform")
            _def_prim(layer, "/World/Walls", "Scope")
            for k in self._solids:
                self._points_prim(layer, f"/World/Walls/{self._names[k]}", snapshot, types, k)
        _export_atomic(layer, p.walls)
        self._walls_written = True

    def _stitch(self):
        _stitch(
            self._paths,
            times=self._times,
            tcps=self._time_codes_per_second(),
            fps=self._fps,
            custom={
                "warpsph:version": _warpsph_version(),
                "warpsph:parameters": json.dumps(self._params.to_dict(), sort_keys=True),
                "warpsph:info": json.dumps(self._info, sort_keys=True, default=str),
                "warpsph:frameInterval": 1.0 / self._time_codes_per_second(),
            },
        )
        self._stitched_count = len(self._times)


def _infer_tcps(times: dict[int, float]) -> float:
    if len(times) >= 2:
        k0, k1 = min(times), max(times)
        dt = (times[k1] - times[k0]) / (k1 - k0)
        if math.isfinite(dt) and dt > 0.0:
            return 1.0 / dt
    return _PLAYBACK_FPS


def _read_frame_time(path: Path) -> float:
    layer = Sdf.Layer.FindOrOpen(str(path))
    if layer is None:
        raise ValueError(f"USD frame layer {str(path)!r} cannot be read")
    return float(layer.customLayerData.get("warpsph:time", math.nan))


def _stitch(paths: _Paths, *, times: dict[int, float], tcps: float, fps: float, custom: dict[str, Any]):
    """(Re)build the clip layers and the root layer from the frame layers listed in ``times``."""
    frames = [str(paths.frame(k)) for k in sorted(times)]
    clips = Sdf.Layer.FindOrOpen(str(paths.clips)) or Sdf.Layer.CreateNew(str(paths.clips))
    if not UsdUtils.StitchClips(clips, frames, Sdf.Path("/World/Fluids")):
        raise OSError(f"UsdUtils.StitchClips failed for {str(paths.clips)!r}")
    # StitchClips leaves timeCodesPerSecond unauthored on the layers it writes; a sublayer whose
    # rate differs from the root's is rescaled by USD, so author the root's rate on both.
    for f in (paths.clips, paths.topology):
        layer = Sdf.Layer.FindOrOpen(str(f))
        layer.timeCodesPerSecond = tcps
        layer.framesPerSecond = fps
        layer.Save()

    root = Sdf.Layer.CreateAnonymous(f"root{paths.ext}")
    root.startTimeCode = float(min(times))
    root.endTimeCode = float(max(times))
    root.timeCodesPerSecond = tcps
    root.framesPerSecond = fps
    root.pseudoRoot.SetInfo("metersPerUnit", 1.0)
    root.pseudoRoot.SetInfo("upAxis", "Z")
    root.defaultPrim = "World"
    root.documentation = "warpsph particle cache: time code k is frame k; SI units (metres, seconds)"
    root.customLayerData = custom
    rel = os.path.relpath(paths.dir, paths.root.parent).replace(os.sep, "/")
    subs = [f"./{rel}/{paths.clips.name}"]
    if paths.walls.exists():
        subs.append(f"./{rel}/{paths.walls.name}")
    root.subLayerPaths = subs
    _def_prim(root, "/World", "Xform")
    _export_atomic(root, paths.root)


def stitch_usd(path: str | os.PathLike) -> int:
    """Rebuild the clip stage of the cache rooted at ``path`` from its frame layers on disk.

    For recovery after a crash (a finished :class:`UsdWriter` has already done this). Returns the
    number of frames stitched. Metadata of an existing root layer is kept.
    """
    p = _Paths(path)
    found = p.existing_frames()
    if not found:
        raise ValueError(f"no frame layers found under {str(p.frames)!r}")
    times = {k: _read_frame_time(f) for k, f in found.items()}
    custom: dict[str, Any] = {}
    if p.root.exists():
        old = Sdf.Layer.FindOrOpen(str(p.root))
        if old is not None:
            custom = dict(old.customLayerData)
    frame_interval = custom.get("warpsph:frameInterval")
    tcps = 1.0 / frame_interval if frame_interval else _infer_tcps(times)
    _stitch(p, times=times, tcps=tcps, fps=_PLAYBACK_FPS, custom=custom)
    return len(times)
