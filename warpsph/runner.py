"""Run a scene: frames to USD and VTKHDF, checkpoints, a progress bar and a summary.

:func:`run_scene` is what ``warpsph run SCENE.py`` and every scene script (through
:func:`main_for_scene`) end up calling::

    # scenes/drop.py
    def build(resolution: float = 1.0, **options) -> Scene: ...

    if __name__ == "__main__":
        raise SystemExit(main_for_scene(build))

Output, for a scene named ``drop`` in ``--out out``: ``out/drop.usdc`` (USD particle cache,
:mod:`warpsph.output.usd`), ``out/drop.vtkhdf`` (+ ``out/drop_walls.vtkhdf``; ParaView,
:mod:`warpsph.output.vtkhdf`) and ``out/drop.checkpoint.h5`` (:mod:`warpsph.checkpoint`).

Frames are evenly spaced targets in simulated time (or in steps) from the start of the run;
frame j is taken at the first step at or after its target (``Simulation.run``). A checkpoint
is written every ``checkpoint_every`` frames and at the end; ``resume=`` continues from one,
keeps the frames written before it and lands later frames on the same targets as an
uninterrupted run, so the output is the same.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import logging
import math
import os
import sys
import tempfile
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .checkpoint import read_checkpoint, restore, write_checkpoint
from .particles import Snapshot
from .progress import Progress, progress_mode
from .sweep import (
    RESOLUTION, describe_options, folder_name, parse_set, parse_sweep, plan_runs, safe_name, scene_defaults,
)

__all__ = ["RunResult", "run_scene", "main_for_scene", "parse_formats"]

log = logging.getLogger("warpsph.runner")

_FORMATS = {"usd": "usd", "usdc": "usd", "usda": "usda", "hdf5": "hdf5", "vtkhdf": "hdf5", "h5": "hdf5"}
# progress updates per run at least (sub-targets between frames; they do not change the steps)
_PROGRESS_UPDATES = 100


@dataclass
class RunResult:
    """What a run did.

    Attributes:
        name: Scene name.
        particle_count, fluid_count: Particles simulated.
        step_start, step_end: Step count at the start and end of this invocation.
        time_start, time_end: Simulated time t [s] at the start and end.
        wall_time: Seconds the invocation took.
        frames_written: Frames written by this invocation.
        files: Output files (root files of each format, then the checkpoint).
        checkpoint: Last checkpoint written, if any; checkpoint_step: its step count.
        error: The exception that stopped the run (a blow-up), else ``None``.
    """

    name: str
    particle_count: int = 0
    fluid_count: int = 0
    step_start: int = 0
    step_end: int = 0
    time_start: float = 0.0
    time_end: float = 0.0
    wall_time: float = 0.0
    frames_written: int = 0
    files: list[Path] = field(default_factory=list)
    checkpoint: Path | None = None
    checkpoint_step: int | None = None
    error: BaseException | None = None

    @property
    def steps(self) -> int:
        """Steps taken by this invocation."""
        return self.step_end - self.step_start


def parse_formats(formats: str | Sequence[str]) -> tuple[str, ...]:
    """Normalise ``"usd,hdf5"`` or ``("usd", "hdf5")`` to a tuple of "usd", "usda", "hdf5"."""
    items = formats.split(",") if isinstance(formats, str) else list(formats)
    out: list[str] = []
    for item in items:
        key = str(item).strip().lower()
        if not key:
            continue
        if key not in _FORMATS:
            raise ValueError(f"unknown output format {item!r}; use any of usd, usda, hdf5 (comma-separated)")
        fmt = _FORMATS[key]
        if fmt in ("usd", "usda") and ({"usd", "usda"} - {fmt}) & set(out):
            raise ValueError("give one of usd (binary .usdc) or usda (text), not both")
        if fmt not in out:
            out.append(fmt)
    return tuple(out)


def _file_stem(name: str) -> str:
    return safe_name(name, "scene")


def _check_output_dir(out: str | os.PathLike) -> Path:
    """Create ``out`` and prove it writable, before anything runs."""
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise PermissionError(f"cannot create the output directory {str(out)!r}: {e.strerror or e}") from None
    if not out.is_dir():
        raise PermissionError(f"the output path {str(out)!r} exists and is not a directory")
    try:
        with tempfile.NamedTemporaryFile(dir=out, prefix=".warpsph-write-test-"):
            pass
    except OSError as e:
        raise PermissionError(f"the output directory {str(out)!r} is not writable: {e.strerror or e}") from None
    return out


def _by_id(snap: Snapshot, type_count: int) -> Snapshot:
    """``snap`` (device order) permuted into id order, for output (source reserves, of type
    ``type_count``, left out)."""
    perm = np.argsort(np.asarray(snap.ids), kind="stable")
    perm = perm[np.asarray(snap.types)[perm] < type_count]
    arrays = {
        k: np.asarray(getattr(snap, k))[perm]
        for k in ("positions", "velocities", "types", "ids", "density", "pressure", "number_density")
    }
    return Snapshot(time=snap.time, step=snap.step, dt=snap.dt, relaxing=snap.relaxing, extra=dict(snap.extra), **arrays)


class _Plan:
    """Frame targets of a run: absolute, so a resumed run lands on the same ones."""

    def __init__(self, *, by_steps: bool, start: float, end: float, frames: int):
        self.by_steps = by_steps
        self.start = start
        self.end = end
        self.frames = frames

    def target(self, j: float) -> float:
        if self.frames == 0:
            return self.end
        if self.by_steps:
            return self.start + math.floor((self.end - self.start) * j / self.frames)
        return self.start + (self.end - self.start) * j / self.frames

    def metadata(self) -> dict:
        return {"by_steps": self.by_steps, "start": self.start, "end": self.end, "frames": self.frames}


def _make_plan(scene, sim, *, t_end, steps, frames, meta: dict | None) -> _Plan:
    if t_end is not None and steps is not None:
        raise ValueError("give t_end (s) or steps, not both")
    if frames is not None and (int(frames) != frames or frames < 0):
        raise ValueError(f"frames = {frames!r}; it must be an integer >= 0")
    if steps is not None and (int(steps) != steps or steps < 0):
        raise ValueError(f"steps = {steps!r}; it must be an integer >= 0")
    if t_end is not None and not (math.isfinite(t_end) and t_end >= 0.0):
        raise ValueError(f"t_end = {t_end!r} s; it must be a finite time >= 0")
    old = (meta or {}).get("plan")
    if old is None:  # a fresh run
        by_steps = steps is not None
        start = float(sim.step_count if by_steps else sim.time)
        end = float(sim.step_count + int(steps)) if by_steps else float(scene.t_end if t_end is None else t_end)
        return _Plan(by_steps=by_steps, start=start, end=end, frames=int(scene.frames if frames is None else frames))
    # a resumed run: the original targets, unless extended (t_end / steps count from its start)
    by_steps = bool(old["by_steps"])
    if (steps is not None and not by_steps) or (t_end is not None and by_steps):
        raise ValueError(
            f"the checkpoint's run was measured in {'steps' if by_steps else 'simulated time'}; "
            f"resume it with {'--steps' if by_steps else '--t-end'}"
        )
    start, end0, n0 = float(old["start"]), float(old["end"]), int(old["frames"])
    end = end0
    if by_steps and steps is not None:
        end = start + int(steps)
    elif not by_steps and t_end is not None:
        end = float(t_end)
    n = n0
    spaced = end0 > start and n0 > 0  # the checkpoint's run has a frame spacing to keep
    if frames is not None and (int(frames) == 0 or not spaced):
        n = int(frames)  # 0: no frames after the checkpoint; a run without a spacing takes any count
    elif spaced:
        # the frames written before the checkpoint keep their times, and a USD cache has one time code per frame
        # interval, so a resumed run keeps the checkpoint's frame spacing: its end must lie a whole number of
        # intervals after the start (less than a step off it, where the run counts steps)
        unit = "steps" if by_steps else "s"
        gap = (end0 - start) / n0
        ratio = (end - start) / gap
        n = max(int(round(ratio)), 1)
        off = abs(ratio - round(ratio)) * gap
        if ratio >= 0.5 and (off >= 1.0 - 1e-9 if by_steps else not math.isclose(ratio, round(ratio), rel_tol=1e-9)):
            lo, hi = start + math.floor(ratio) * gap, start + math.ceil(ratio) * gap
            what, lo_hi = (("steps", f"{round(lo):d} or {round(hi):d}") if by_steps
                           else ("t_end", f"{lo:.6g} or {hi:.6g} s"))
            raise ValueError(f"{what} = {end:.6g} {unit} ends the resumed run {ratio:.4g} frame intervals after its "
                             f"start, not a whole number; a resumed run keeps its frames {gap:.6g} {unit} apart (the "
                             f"frames written keep their times, a USD cache has one time code per interval): give "
                             f"{what} = {lo_hi}")
        if frames is not None and int(frames) != n:
            raise ValueError(f"frames = {int(frames)} on a resumed run would space its frames {(end - start) / int(frames):.6g} "
                             f"{unit} apart, where the checkpoint's run has them {gap:.6g} {unit} apart; a resumed run "
                             f"keeps its frame spacing: leave --frames out (it then writes {n} frames to the end)")
    return _Plan(by_steps=by_steps, start=start, end=end, frames=n)


def _open_writers(fmts, out: Path, stem: str, scene, plan: _Plan, keep: int):
    writers = []
    params = scene.params
    for fmt in fmts:
        if fmt in ("usd", "usda"):
            from .output.usd import UsdWriter

            interval = None
            if plan.frames > 0 and plan.end > plan.start:
                if not plan.by_steps:
                    interval = (plan.end - plan.start) / plan.frames
                elif params.dt is not None:
                    interval = (plan.end - plan.start) / plan.frames * params.dt
            ext = ".usda" if fmt == "usda" else ".usdc"
            writers.append(
                UsdWriter(out / f"{stem}{ext}", params, frame_interval=interval, keep_frames=keep, info=scene.info)
            )
        else:
            from .output.vtkhdf import VTKHDFWriter
            from .params import WallPressure

            solids = "every_frame" if params.wall_pressure is WallPressure.SUMMATION else "separate"
            writers.append(
                VTKHDFWriter(out / f"{stem}.vtkhdf", params, solids=solids, keep_frames=keep, info=scene.info)
            )
    return writers


def run_scene(
    scene,
    *,
    device=None,
    out: str | os.PathLike = "out",
    t_end: float | None = None,
    steps: int | None = None,
    frames: int | None = None,
    formats: str | Sequence[str] = ("usd", "hdf5"),
    resume: str | os.PathLike | None = None,
    checkpoint_every: int | None = None,
    progress: bool = True,
) -> RunResult:
    """Simulate ``scene`` and write its frames, checkpoints and a summary.

    Args:
        scene: A :class:`warpsph.scene.Scene` (name, params, particles, info, t_end, frames).
        device: Warp device (``"cpu"``, ``"cuda"``, ...); Warp's default if ``None``.
        out: Output directory; created if missing, checked writable before the run starts.
        t_end: Simulated end time [s] (default ``scene.t_end``); counted from t = 0.
        steps: Run this many steps instead of to ``t_end``.
        frames: Output frames after the first (default ``scene.frames``): frame 0 is the start,
            frames 1..frames are evenly spaced to the end; 0 writes none.
        formats: Any of ``"usd"`` (binary .usdc), ``"usda"`` (text) and ``"hdf5"`` (VTKHDF).
        resume: Checkpoint to continue from. Its parameters must equal the scene's; the frames
            before it are kept, and so is their spacing (``frames`` must then be left out or give
            that spacing); ``t_end``/``steps`` still count from the original start.
        checkpoint_every: Write a checkpoint every this many frames (always one at the end).
        progress: Show the progress bar (a line per 10 % where stderr is not a terminal or
            ``CI`` is set).

    Returns:
        A :class:`RunResult`. A blow-up (``warpsph.SimulationError``) is re-raised after the
        frames written so far are closed and readable and the summary is printed.

    Raises:
        PermissionError: ``out`` cannot be created or written (nothing is written then).
        ValueError: bad arguments, a device that is not there, or a bad checkpoint (missing, damaged,
            another version, other parameters); nothing is written then, and an output directory
            this call created is removed again.
    """
    import warpsph

    fmts = parse_formats(formats)
    if {"usd", "usda"} & set(fmts):
        if importlib.util.find_spec("pxr") is None:
            raise ValueError("USD output needs usd-core (pip install usd-core); without it use --format hdf5")
    if checkpoint_every is not None and (int(checkpoint_every) != checkpoint_every or checkpoint_every < 1):
        raise ValueError(f"checkpoint_every = {checkpoint_every!r}; it must be a whole number of frames >= 1")
    missing = [d for d in (Path(out), *Path(out).parents) if not d.exists()]  # the folders this call creates
    out = _check_output_dir(out)
    try:
        stem = _file_stem(scene.name)
        saved: Snapshot | None = None
        meta: dict = {}
        if resume is not None:
            _, saved = read_checkpoint(resume, params=scene.params)
            meta = saved.extra.get("metadata", {})
            if meta.get("plan") is None or "frame" not in meta:
                raise ValueError(f"checkpoint {str(resume)!r} was not written by the runner (no frame plan in it)")

        wall0 = _time.perf_counter()
        sim = warpsph.Simulation(scene.params, scene.particles, device=device)
        if saved is not None:
            restore(sim, saved)
            log.info("resumed from %s at step %d, t = %.6g s (frame %d)", resume, saved.step, saved.time, meta["frame"])
        plan = _make_plan(scene, sim, t_end=t_end, steps=steps, frames=frames, meta=meta)
    except BaseException:
        for d in missing:  # refused before anything was written: leave no empty folder behind
            with contextlib.suppress(OSError):  # not empty (another writer), or gone: leave it
                d.rmdir()
        raise
    frame0 = int(meta["frame"]) if saved is not None else 0
    result = RunResult(
        name=scene.name,
        particle_count=sim.particle_count,
        fluid_count=sim.fluid_count,
        step_start=sim.step_count,
        step_end=sim.step_count,
        time_start=sim.time,
        time_end=sim.time,
    )
    ckpt_path = out / f"{stem}.checkpoint.h5"
    bar = Progress(
        plan.end,
        start=float(sim.step_count if plan.by_steps else sim.time),
        by_steps=plan.by_steps,
        label=scene.name,
        mode=progress_mode(enabled=progress),
    )
    error_type = getattr(warpsph, "SimulationError", RuntimeError)
    writers = []

    def checkpoint(frame: int, snap_device: Snapshot | None = None):
        meta_out = {"frame": frame, "plan": plan.metadata(), "scene": scene.name, "formats": list(fmts)}
        result.checkpoint = write_checkpoint(ckpt_path, sim, snapshot=snap_device, metadata=meta_out)
        result.checkpoint_step = sim.step_count
        log.debug("checkpoint at step %d -> %s", sim.step_count, ckpt_path)

    def frame(j: int):
        due = checkpoint_every is not None and j > frame0 and j % checkpoint_every == 0
        last = j == plan.frames
        snap_dev = sim.snapshot(order="device")
        snap = _by_id(snap_dev, len(scene.params.types))
        for w in writers:
            w.write(snap)
        result.frames_written += 1
        if due or last:
            checkpoint(j, snap_dev)

    def advance_to(value: float):
        if plan.by_steps:
            n = int(value) - sim.step_count
            if n > 0:
                sim.run(steps=n)
        elif value > sim.time:
            sim.run(t_end=value)
        bar.update(time=sim.time, step=sim.step_count)

    stopped: BaseException | None = None
    completed = False
    try:
        with bar.redirect_logging():
            writers = _open_writers(fmts, out, stem, scene, plan, keep=frame0 + 1 if saved is not None else 0)
            bar.update(time=sim.time, step=sim.step_count)
            if plan.frames > 0:
                if saved is None:
                    frame(0)
                sub = max(1, math.ceil(_PROGRESS_UPDATES / plan.frames))
                for j in range(frame0 + 1, plan.frames + 1):
                    for s in range(1, sub + 1):
                        advance_to(plan.target(j - 1 + s / sub))
                    frame(j)
            else:
                for s in range(1, _PROGRESS_UPDATES + 1):
                    advance_to(plan.start + (plan.end - plan.start) * s / _PROGRESS_UPDATES)
            advance_to(plan.end)  # a no-op unless a resumed run has fewer frames than it had
            if result.checkpoint is None or result.checkpoint_step != sim.step_count:
                checkpoint(max(plan.frames, frame0))
        completed = True
    except error_type as e:
        stopped = e
        result.error = e
        bar.close()  # end the bar's line before the message
        log.error("simulation stopped: %s", e)
        raise
    finally:
        for w in writers:
            try:
                w.close()
            except Exception as e:  # noqa: BLE001 - report, never mask the run's own error
                log.error("closing %s failed: %s", getattr(w, "path", w), e)
        bar.close()
        result.step_end = sim.step_count
        result.time_end = sim.time if stopped is None else (getattr(stopped, "time", None) or sim.time)
        result.wall_time = _time.perf_counter() - wall0
        result.files = [w.path for w in writers] + ([result.checkpoint] if result.checkpoint else [])
        if completed or stopped is not None:
            _print_summary(result, writers)
    return result


def _print_summary(r: RunResult, writers, stream=None):
    stream = sys.stdout if stream is None else stream
    rate = r.steps / r.wall_time if r.wall_time > 0 else 0.0
    head = f"warpsph: {r.name} finished" if r.error is None else f"warpsph: {r.name} STOPPED: {r.error}"
    lines = [
        head,
        f"  particles  {r.particle_count:,} ({r.fluid_count:,} fluid)",
        f"  steps      {r.steps:,} (step {r.step_start:,} -> {r.step_end:,}), "
        f"t = {r.time_start:.6g} -> {r.time_end:.6g} s",
        f"  wall time  {r.wall_time:.2f} s ({rate:,.0f} steps/s)",
        f"  frames     {r.frames_written} written",
    ]
    entries = []
    for w in writers:
        kind = "USD" if type(w).__name__ == "UsdWriter" else "VTKHDF"
        entries.append((w.path, f"{kind}, {w.frame_count} frames"))
        walls = getattr(w, "walls_path", None)
        if walls is not None and walls.exists():
            entries.append((walls, f"{kind}, walls, static"))
    if r.checkpoint is not None:
        entries.append((r.checkpoint, f"checkpoint, step {r.checkpoint_step:,}"))
    for i, (f, what) in enumerate(entries):
        lines.append(f"  {'files' if i == 0 else '':9}  {f}  ({what})")
    print("\n".join(lines), file=stream, flush=True)


# -- command line -----------------------------------------------------------------------------


def _add_run_arguments(parser: argparse.ArgumentParser):
    parser.add_argument("--device", default=None, help="Warp device: cpu, cuda, cuda:1 (default: Warp's)")
    parser.add_argument("--out", default="out", help="output directory (default: out)")
    parser.add_argument("--resolution", type=float, default=1.0, help="scene resolution factor passed to build()")
    length = parser.add_mutually_exclusive_group()
    length.add_argument("--t-end", type=float, default=None, help="simulated end time [s] (default: the scene's)")
    length.add_argument("--steps", type=int, default=None, help="run this many steps instead")
    parser.add_argument("--frames", type=int, default=None, help="output frames after the first (default: the scene's)")
    parser.add_argument("--format", default="usd,hdf5", help="comma-separated: usd, usda, hdf5 (default: usd,hdf5)")
    parser.add_argument("--resume", default=None, metavar="CHECKPOINT", help="continue from a checkpoint file")
    parser.add_argument("--checkpoint-every", type=int, default=None, metavar="N", help="checkpoint every N frames")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar or progress lines")
    parser.add_argument("-v", "--verbose", action="store_true", help="debug logging")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="a scene option passed to build(), e.g. --set inclination=30 (repeatable; VALUE is a "
                             "number, true/false, none, a JSON list or a string)")
    parser.add_argument("--sweep", action="append", default=[], metavar="NAME=V1,V2,...",
                        help="run the scene once per value (several --sweep: every combination), each into its own "
                             "folder OUT/NAME-V1[_NAME2-W1...] with a table of the runs in OUT/sweep.json")
    parser.add_argument("--resume-sweep", action="store_true",
                        help="continue the sweep recorded in OUT/sweep.json: skip its finished (and blown-up) runs, "
                             "resume the others from their checkpoints where they have one")
    parser.add_argument("--options", action="store_true", help="list the scene's options and defaults, and exit")


def _setup_logging(verbose: bool):
    root = logging.getLogger()
    if not root.handlers:
        logging.basicConfig(level=logging.DEBUG if verbose else logging.INFO, format="%(levelname)s %(name)s: %(message)s")
    elif verbose:
        root.setLevel(logging.DEBUG)
    _quiet_warp(not verbose)


def _quiet_warp(quiet: bool = True):
    """Silence Warp's start-up banner (``config.log_level`` in Warp >= 1.1x, ``quiet`` before)."""
    import warp as wp

    if hasattr(wp.config, "log_level"):
        wp.config.log_level = logging.WARNING if quiet else logging.INFO
    else:
        wp.config.quiet = quiet


def write_json(path: Path, record: dict) -> None:
    """``record`` to ``path`` as JSON through a temporary file renamed over it, so a run stopped while writing
    leaves the last whole record."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(record, indent=1) + "\n")
    os.replace(tmp, path)


def _write_sweep_table(path: Path, common: dict, rows: list[dict]) -> None:
    write_json(path, {**common, "runs": rows})


def _run_one(build: Callable, args: argparse.Namespace, run: dict, out, formats, prog: str, *,
             resume_own: bool = False) -> tuple[int, str]:
    """Build the scene with the options of ``run`` (``resolution`` among them) and run it into ``out``;
    (exit status, what happened). ``resume_own``: continue from the checkpoint the scene's run left in ``out``,
    if there is one (a sweep's run that was stopped)."""
    import warpsph

    options = dict(run)
    resolution = options.pop(RESOLUTION)
    try:
        scene = build(resolution=resolution, **options)
    except (ValueError, TypeError) as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2, f"not built: {e}"
    resume = args.resume
    if resume_own:
        own = Path(out) / f"{_file_stem(scene.name)}.checkpoint.h5"
        resume = own if own.is_file() else None
        if resume is not None:
            print(f"{prog}: resuming from {resume}", flush=True)
    error_type = getattr(warpsph, "SimulationError", RuntimeError)
    try:
        run_scene(
            scene,
            device=args.device,
            out=out,
            t_end=args.t_end,
            steps=args.steps,
            frames=args.frames,
            formats=formats,
            resume=resume,
            checkpoint_every=args.checkpoint_every,
            progress=not args.no_progress,
        )
    except error_type as e:
        print(f"{prog}: simulation stopped: {e}", file=sys.stderr)
        return 1, f"simulation stopped: {e}"
    except (ValueError, OSError) as e:
        hint = f" (delete {resume} to start this run over)" if resume_own and resume is not None else ""
        print(f"{prog}: error: {e}{hint}", file=sys.stderr)
        return 2, f"error: {e}{hint}"
    return 0, "finished"


def _run_from_args(build: Callable, args: argparse.Namespace, prog: str) -> int:
    """Build the scene (or each scene of a sweep) from parsed arguments and run it; returns the exit status
    (a sweep's: the largest of its runs')."""
    _setup_logging(args.verbose)
    try:
        formats = parse_formats(args.format)
        sweeps = [parse_sweep(t) for t in args.sweep]
        runs = plan_runs([parse_set(t) for t in args.set], sweeps, scene_defaults(build), args.resolution)
        if sweeps and args.resume is not None:
            raise ValueError("--resume continues one run; run it without --sweep, with --set for its options "
                             "(--resume-sweep continues a sweep)")
        if args.resume_sweep and not sweeps:
            raise ValueError("--resume-sweep continues a sweep: give the sweep's --sweep and --set arguments again")
    except ValueError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    if args.options:
        print("\n".join(describe_options(build)))
        return 0
    if not sweeps:
        try:
            return _run_one(build, args, runs[0], args.out, formats, prog)[0]
        except KeyboardInterrupt:
            print(f"{prog}: interrupted; the frames written so far are closed and readable", file=sys.stderr)
            return 130
    return _run_sweep(build, args, runs, [n for n, _ in sweeps], formats, prog)


def _earlier_sweep(table: Path, common: dict, rows: list[dict], resume: bool) -> set[int]:
    """Indices of ``rows`` that an earlier sweep in the same folder ended for good (finished, or blew up: a rerun
    would repeat it), with their status and outcome copied in. Without ``resume`` an earlier table is refused
    (its runs' output would be overwritten); with it, the earlier sweep must be this one (same runs, settings)."""
    if not table.exists():
        if resume:
            raise ValueError(f"--resume-sweep: there is no {table} to continue")
        return set()
    if not resume:
        raise ValueError(f"{table.parent} holds a sweep already ({table}); pass --resume-sweep to continue it, or "
                         "give another --out")
    try:
        old = json.loads(table.read_text())
    except ValueError as e:
        raise ValueError(f"--resume-sweep: {table} is not readable: {e}") from None
    mine = [(r["folder"], json.loads(json.dumps(r["options"]))) for r in rows]
    theirs = [(r.get("folder"), r.get("options")) for r in old.get("runs", [])]
    settings = {k: old.get(k) for k in common}
    if mine != theirs or settings != json.loads(json.dumps(common)):
        raise ValueError(f"--resume-sweep: {table} records another sweep (another scene, other runs, or other "
                         "--t-end, --steps, --frames, --format or --device; or a table from an older warpsph); give "
                         "the same arguments, or another --out")
    done = set()
    for k, r in enumerate(old["runs"]):
        if r.get("status") in (0, 1):
            rows[k]["status"], rows[k]["outcome"] = r["status"], r["outcome"]
            done.add(k)
    return done


def _run_sweep(build: Callable, args: argparse.Namespace, runs: list[dict], swept: list[str], formats, prog: str) -> int:
    """Every run of a sweep into its own folder under ``args.out``, with ``sweep.json`` rewritten before and after
    each run (so it is current if the sweep is stopped); a run that fails, however, is recorded and the next one
    starts. Every run's scene is built once before the first run starts, so a run whose values the scene refuses
    is recorded as not built (and said so) at the start, not when its turn comes."""
    try:
        root = _check_output_dir(args.out)
    except PermissionError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    rows = [{"folder": folder_name(r, swept), "options": r, "status": None, "outcome": "not run"} for r in runs]
    script = getattr(build, "__globals__", {}).get("__file__")
    common = {"scene": Path(script).name if script else getattr(build, "__module__", None), "swept": swept,
              "device": args.device, "t_end": args.t_end, "steps": args.steps, "frames": args.frames,
              "formats": list(formats)}
    table = root / "sweep.json"
    try:
        done = _earlier_sweep(table, common, rows, args.resume_sweep)
    except ValueError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return 2
    for k, row in enumerate(rows):
        if k in done:
            continue
        options = dict(row["options"])
        try:
            build(resolution=options.pop(RESOLUTION), **options)
        except KeyboardInterrupt:
            print(f"{prog}: sweep interrupted while its scenes were being built; nothing ran", file=sys.stderr)
            return 130
        except Exception as e:  # noqa: BLE001 - as in the run loop below: recorded, and the sweep goes on
            why = f"not built: {e}" if isinstance(e, (ValueError, TypeError)) else f"error: {type(e).__name__}: {e}"
            print(f"{prog}: error: sweep run {k + 1} of {len(rows)} ({row['folder']}) cannot be built ({why}); it is "
                  "recorded and the other runs go on", file=sys.stderr)
            row["status"], row["outcome"] = 2, why
            done.add(k)
    _write_sweep_table(table, common, rows)
    for k, row in enumerate(rows):
        if k in done:
            print(f"{prog}: sweep run {k + 1} of {len(rows)}: {row['folder']} {row['outcome']}", flush=True)
            continue
        print(f"{prog}: sweep run {k + 1} of {len(rows)}: "
              + ", ".join(f"{n} = {row['options'][n]!r}" for n in swept) + f" -> {root / row['folder']}", flush=True)
        row["status"], row["outcome"] = None, "running (or stopped while running)"
        _write_sweep_table(table, common, rows)
        try:
            row["status"], row["outcome"] = _run_one(build, args, row["options"], root / row["folder"], formats, prog,
                                                     resume_own=args.resume_sweep)
        except KeyboardInterrupt:
            row["status"], row["outcome"] = 130, "interrupted (its frames so far are closed and readable)"
            _write_sweep_table(table, common, rows)
            print(f"{prog}: sweep interrupted at run {k + 1} of {len(rows)}; {table} lists the runs", file=sys.stderr)
            return 130
        except Exception as e:  # noqa: BLE001 - one run's failure must not end the sweep
            print(f"{prog}: error in sweep run {k + 1}: {type(e).__name__}: {e}", file=sys.stderr)
            row["status"], row["outcome"] = 2, f"error: {type(e).__name__}: {e}"
        _write_sweep_table(table, common, rows)
    failed = [r for r in rows if r["status"]]
    print(f"{prog}: sweep done: {len(rows) - len(failed)} of {len(rows)} runs finished"
          + (f"; not finished: {', '.join(r['folder'] for r in failed)}" if failed else "")
          + f" (table: {table})", flush=True)
    return max(r["status"] for r in rows)


def main_for_scene(build: Callable, argv: Sequence[str] | None = None) -> int:
    """Command line of a scene script: parse options, ``build(resolution=...)``, :func:`run_scene`.

    Returns 0 on success and raises ``SystemExit`` with a nonzero status on failure (1: the
    simulation blew up, 2: bad arguments, output directory or checkpoint).
    """
    prog = Path(sys.argv[0]).name if argv is None else "scene"
    parser = argparse.ArgumentParser(prog=prog, description=(build.__doc__ or "").strip().split("\n")[0] or None)
    _add_run_arguments(parser)
    args = parser.parse_args(argv)
    code = _run_from_args(build, args, prog)
    if code:
        raise SystemExit(code)
    return 0
