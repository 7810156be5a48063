"""The ``warpsph`` command: ``warpsph run SCENE.py [options]``, ``warpsph summarize OUT``, ``warpsph calibrate``
and ``warpsph info``.

``warpsph run`` loads the scene script from its file, calls its ``build(resolution=..., **options)``
(``--set NAME=VALUE``; ``--sweep NAME=V1,V2,...`` runs every combination, each into its own folder,
with a table in ``OUT/sweep.json``) and runs the scene with :func:`warpsph.runner.run_scene` (the
same path a scene script's own ``main_for_scene`` takes). Exit status: 0 done, 1 the simulation
blew up (the frames written before are kept and readable), 2 bad arguments, scene file, output
directory or checkpoint (for a sweep: the largest of its runs').

``warpsph calibrate`` measures sigma(s_ff) (Laplace test, by default under constant Langevin noise:
:func:`warpsph.calibration.measure_laplace_thermal`) and theta(s_fs / s_ff) (sessile droplets)
per h/dx with :mod:`warpsph.calibration` and writes ``calibration_hdx{H}.json`` per
h/dx and ``calibration.png`` (needs matplotlib) into ``--out``.
"""

from __future__ import annotations

import argparse
import importlib.util
import platform
import sys
from pathlib import Path
from typing import Callable, Sequence

from .runner import _add_run_arguments, _quiet_warp, _run_from_args

__all__ = ["main", "load_scene_build"]


def _defines_build(path: Path) -> bool:
    """Whether the script binds the name ``build`` outside any function or class body (a def, an import, an
    assignment, a loop or ``with`` target, a ``match`` capture), read from its source without running it; a
    script that does not parse is left to the import to report."""
    import ast

    try:
        tree = ast.parse(path.read_bytes(), filename=str(path))
    except (SyntaxError, ValueError):
        return True

    def binds(node) -> bool:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                if child.name == "build":
                    return True
                continue  # names bound inside a def or class are not the module's
            if isinstance(child, ast.Lambda):
                continue
            if isinstance(child, ast.alias) and (child.asname or child.name.split(".")[0]) in ("build", "*"):
                return True
            if isinstance(child, ast.Name) and child.id == "build" and isinstance(child.ctx, ast.Store):
                return True
            if isinstance(child, (ast.MatchAs, ast.MatchStar)) and child.name == "build":
                return True
            if binds(child):
                return True
        return False

    return binds(tree)


def load_scene_build(path: str | Path) -> Callable:
    """The ``build`` function of the scene script at ``path`` (imported from the file)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"scene file {str(path)!r} does not exist")
    if not _defines_build(path):  # before the script runs: one without build() may run a whole simulation on import
        raise ValueError(f"scene script {str(path)!r} defines no build(resolution=1.0, **options) function at its top "
                         "level (README.md, 'Writing a scene')")
    name = "warpsph_scene_" + "".join(c if c.isalnum() else "_" for c in path.stem)
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ValueError(f"{str(path)!r} is not a Python scene script")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    build = getattr(module, "build", None)
    if not callable(build):
        raise ValueError(f"scene script {str(path)!r} defines no build(resolution=1.0, **options) function")
    return build


def _info() -> int:
    import h5py
    import numpy as np
    import warp as wp

    _quiet_warp()
    wp.init()
    import warpsph
    try:
        from pxr import Usd

        usd = ".".join(str(v) for v in Usd.GetVersion())
    except ImportError:
        usd = "not installed (USD output unavailable)"
    print(f"warpsph   {warpsph.__version__}")
    print(f"Python    {platform.python_version()} ({sys.executable})")
    print(f"Warp      {wp.__version__}")
    print(f"numpy     {np.__version__}")
    print(f"h5py      {h5py.__version__} (HDF5 {h5py.version.hdf5_version})")
    print(f"usd-core  {usd}")
    print("devices:")
    for d in wp.get_devices():
        line = f"  {d.alias:8} {d.name}"
        if d.is_cpu:
            line += f" ({platform.processor() or platform.machine()})"
        if d.is_cuda:
            mem = getattr(d, "total_memory", 0) / 2**30
            line += f"  ({mem:.1f} GiB, sm_{d.arch})"
        print(line)
    return 0


def _summarize(args: argparse.Namespace) -> int:
    from .summary import format_table, summarize, write_csv

    try:
        rows = summarize(args.path)
        if args.csv:
            write_csv(rows, args.csv)
    except (ValueError, OSError) as e:
        print(f"warpsph: error: {e}", file=sys.stderr)
        return 2
    print(format_table(rows))
    return 0


def _floats(text: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give comma-separated numbers, e.g. 0.1,0.5,0.9") from None


def _report_start_spread(table) -> None:
    """Name the ratios whose starts ended farther apart than ``START_SPREAD_TOL`` (no established angle)."""
    from .calibration import START_SPREAD_TOL, unsettled_ratios

    try:
        wide = unsettled_ratios(table)
    except ValueError:
        return  # fewer than 2 ratios with an angle: nothing to compare
    if wide:
        print(f"  starts more than {START_SPREAD_TOL:g} degrees apart (no established static angle; ratio_for_angle "
              "warns there): " + ", ".join(f"s_fs/s_ff {r:g} ({d:.1f} degrees)" for r, d in sorted(wide.items())))


def _calibrate(args: argparse.Namespace) -> int:
    import warp as wp

    from .calibration import REFERENCE_DX, RelaxationSchedule, calibrate, check_calibration_inputs, plot_tables
    from .params import FluidType
    from .scene import water_parameters
    from .simulation import resolve_device

    _quiet_warp()
    wp.init()
    out = Path(args.out)
    if args.quick:
        # CPU-sized: small droplets, short relaxation (minutes on a laptop; not the model.md sizes)
        schedule = RelaxationSchedule(relax_steps=300, relax_damping=0.02, ramp_steps=150,
                                      settle_steps=args.settle_steps if args.settle_steps is not None else 1500,
                                      measure_steps=500, samples=4)
        radii = args.radii if args.radii is not None else [2.5]
        ratios = args.ratios if args.ratios is not None else [0.2, 0.5, 0.8]
        hdx = args.h_over_dx if args.h_over_dx is not None else [3.0]
        drop = args.droplet_radius if args.droplet_radius is not None else 8.0
    else:
        schedule = RelaxationSchedule(relax_steps=args.relax_steps, relax_damping=args.relax_damping,
                                      settle_steps=args.settle_steps if args.settle_steps is not None else 20000,
                                      measure_steps=4000, samples=8)
        radii = args.radii if args.radii is not None else [6.0, 10.0, 14.0, 20.0]
        ratios = args.ratios if args.ratios is not None else [0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 1.1]
        hdx = args.h_over_dx if args.h_over_dx is not None else [3.0, 4.0, 5.0]
        drop = args.droplet_radius if args.droplet_radius is not None else 32.0
    offsets = args.start_offsets if args.start_offsets is not None else ([0.0] if args.quick else [-30.0, 30.0])
    lap_window = args.laplace_window_steps if args.laplace_window_steps is not None else (2000 if args.quick else 20000)
    lap_noise = dict(laplace_noise=args.laplace_noise, laplace_window_steps=lap_window, laplace_geometry=args.laplace_geometry,
                     laplace_equilibrate_steps=500 if args.quick else 3000)
    extra = {}
    tables = []
    try:
        if args.viscosity is not None:
            extra["fluid"] = FluidType("water", viscosity=args.viscosity)
        for h in hdx:  # every h/dx and input is checked before the first table runs
            water_parameters(REFERENCE_DX, h_over_dx=h, gravity=0.0, **extra)
        check_calibration_inputs(radii, [1.0], ratios, drop, offsets)
        resolve_device(args.device)
        out.mkdir(parents=True, exist_ok=True)
        for h in hdx:
            # the same physical anneal at every h/dx (its dt and c differ)
            p = water_parameters(REFERENCE_DX, h_over_dx=h, gravity=0.0, **extra)
            sch = schedule.with_anneal(p, args.anneal_ms * 1e-3, args.anneal_mach, args.quench_steps)
            if sch.anneal_steps:
                print(f"h/dx = {h:g}: {sch.anneal_steps} anneal steps ({args.anneal_ms:g} ms) at u0 = {sch.anneal_speed:.3g} m/s"
                      + (f", then {sch.quench_steps} damped steps" if sch.quench_steps else ""))
            t = calibrate(h_over_dx=h, radii=radii, ratios=ratios, droplet_radius_over_dx=drop, schedule=sch,
                          start_offsets=offsets, device=args.device, progress=print, **lap_noise, **extra)
            path = t.save(out / f"calibration_hdx{h:g}.json")
            print(f"wrote {path}  (C = {t.sigma_coefficient:.4g} +- {t.sigma_coefficient_scatter:.2g})")
            _report_start_spread(t)
            tables.append(t)
    except ValueError as e:
        print(f"warpsph calibrate: error: {e}", file=sys.stderr)
        return 2
    try:
        print(f"wrote {plot_tables(tables, out / 'calibration.png')}")
    except ImportError:
        print("matplotlib is not installed: no plot (pip install matplotlib)", file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``warpsph`` console script."""
    from .calibration import LAPLACE_GEOMETRIES

    parser = argparse.ArgumentParser(prog="warpsph", description="Pairwise-force SPH on NVIDIA Warp.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene script", description="Run a scene script (scenes/NAME.py).")
    run.add_argument("scene", help="path of the scene script; it must define build(resolution=1.0, **options)")
    _add_run_arguments(run)
    sub.add_parser("info", help="versions and devices")
    summ = sub.add_parser(
        "summarize",
        help="what a run or a sweep ended with (speed, contact angle, footprint)",
        description="One row per run (of a sweep folder, a run folder or a run's .vtkhdf file): end time, liquid "
                    "velocity, terminal velocity, contact angle, contact width and height (warpsph.summary).",
    )
    summ.add_argument("path", help="a sweep's --out folder (with sweep.json), a run's --out folder or its .vtkhdf file")
    summ.add_argument("--csv", default=None, metavar="FILE", help="also write the table as CSV")
    cal = sub.add_parser(
        "calibrate",
        help="measure sigma(s_ff) and theta(s_fs/s_ff) tables",
        description="Laplace test and sessile droplets (model.md sec. 8); one JSON table per h/dx and a plot.",
    )
    cal.add_argument("--out", default="calibration", help="output directory (default: calibration)")
    cal.add_argument("--device", default=None, help="Warp device (cpu, cuda, cuda:1); Warp's default if omitted")
    cal.add_argument("--h-over-dx", type=_floats, default=None, help="comma-separated h/dx values (default 3,4,5)")
    cal.add_argument("--ratios", type=_floats, default=None, help="comma-separated s_fs/s_ff values (default 0.1..1.1)")
    cal.add_argument("--radii", type=_floats, default=None, help="comma-separated Laplace radii R/h (default 6,10,14,20)")
    cal.add_argument("--droplet-radius", type=float, default=None, help="sessile droplet equivalent radius [dx] (default 32)")
    cal.add_argument("--relax-steps", type=int, default=1500, help="damped relaxation steps (default 1500)")
    cal.add_argument(
        "--settle-steps", type=int, default=None,
        help="undamped (viscous) steps before the measuring window (default 20000, --quick 1500); the damped "
             "relaxation alone leaves contact lines where they started",
    )
    cal.add_argument("--relax-damping", type=float, default=0.02, help="velocity fraction removed per relaxation step")
    cal.add_argument("--anneal-ms", type=float, default=0.0,
                     help="Langevin anneal appended to the sessile droplets' relaxation [ms] (default 0: none). Without "
                          "it a relaxed droplet's angle stays near its start; on a GPU, 56 ms of it brought starts 60 "
                          "degrees apart within 5 degrees for R = 16 dx (28 ms did not; validation/REPORT.md)")
    cal.add_argument("--anneal-mach", type=float, default=0.13,
                     help="RMS noise speed per component at the anneal's start, as a fraction of the sound speed c "
                          "(default 0.13)")
    cal.add_argument("--quench-steps", type=int, default=0,
                     help="damped relaxation steps after the sessile droplets' anneal (default 0): they damp out the "
                          "sound the anneal leaves (the Laplace droplets of this command are not annealed)")
    cal.add_argument("--laplace-noise", type=float, default=0.02,
                     help="Laplace test at constant temperature: RMS noise speed per component as a fraction of c "
                          "(default 0.02, where P_mech followed 2 sigma / R over R = 3-5 h at s_ff x 0.5, 1, 2; "
                          "validation/REPORT.md); 0: the relaxed droplets at rest, whose probe pressure holds a frozen "
                          "stress and is no Laplace pressure")
    cal.add_argument("--laplace-window-steps", type=int, default=None,
                     help="steps of the constant-noise Laplace window (default 20000, --quick 2000), after 3000 "
                          "(--quick 500) steps under the noise; --quick's droplet (R = 2.5 h) and window are below "
                          "every validated size (R = 3-16 h, 10000-20000 steps): a smoke test, not a sigma")
    cal.add_argument("--laplace-geometry", choices=LAPLACE_GEOMETRIES, default="sphere",
                     help="Laplace bodies: free droplets (default; P = 2 sigma / R) or liquid columns across a periodic "
                          "length of 4 h (P = sigma / R): 15 %% of a droplet's particles at R = 20 h, but about 3.7 "
                          "times its sigma error in the same window (validation/REPORT.md)")
    cal.add_argument("--start-offsets", type=_floats, default=None,
                     help="sessile starts relative to the first-guess angle [degrees] (default -30,30: from both sides; --quick 0)")
    cal.add_argument("--viscosity", type=float, default=None,
                     help="liquid viscosity [Pa s] of the calibration runs (default water's 1e-3); static states do not "
                          "depend on it, a larger one damps the ringing of the contact angle sooner")
    cal.add_argument("--quick", action="store_true", help="CPU-sized: small droplets, short relaxation (minutes)")
    args = parser.parse_args(argv)
    if args.command == "calibrate":
        import math

        if not (math.isfinite(args.anneal_ms) and args.anneal_ms >= 0.0):
            parser.error(f"--anneal-ms {args.anneal_ms!r}: the anneal's length must be a finite number >= 0 ms")
        if not (math.isfinite(args.anneal_mach) and args.anneal_mach > 0.0):
            parser.error(f"--anneal-mach {args.anneal_mach!r}: the noise speed / c must be a finite number > 0")
        if args.quench_steps < 0 or (args.quench_steps > 0 and args.anneal_ms == 0.0):
            parser.error(f"--quench-steps {args.quench_steps!r}: the quench is a number >= 0 of damped steps after an "
                         "anneal (give --anneal-ms too)")
        if not (math.isfinite(args.laplace_noise) and args.laplace_noise >= 0.0):
            parser.error(f"--laplace-noise {args.laplace_noise!r}: the noise speed / c must be a finite number >= 0 "
                         "(0: no noise)")
        if args.laplace_window_steps is not None and args.laplace_noise == 0.0:
            parser.error("--laplace-window-steps: the relaxed Laplace test (--laplace-noise 0) has no noise window; "
                         "its window is the schedule's")
        if args.laplace_window_steps is not None and args.laplace_window_steps < 200:
            parser.error(f"--laplace-window-steps {args.laplace_window_steps!r}: the window needs >= 200 steps "
                         "(200 samples in blocks of 10)")
    if args.command == "info":
        return _info()
    if args.command == "summarize":
        return _summarize(args)
    if args.command == "calibrate":
        return _calibrate(args)
    try:
        build = load_scene_build(args.scene)
    except ValueError as e:
        print(f"warpsph: error: {e}", file=sys.stderr)
        return 2
    return _run_from_args(build, args, "warpsph")


if __name__ == "__main__":
    raise SystemExit(main())
