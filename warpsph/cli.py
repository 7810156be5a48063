"""The ``warpsph`` command: ``warpsph run SCENE.py [options]`` and ``warpsph info``.

``warpsph run`` loads the scene script from its file, calls its ``build(resolution=...)`` and
runs the scene with :func:`warpsph.runner.run_scene` (the same path a scene script's own
``main_for_scene`` takes). Exit status: 0 done, 1 the simulation blew up (the frames written
before are kept and readable), 2 bad arguments, scene file, output directory or checkpoint.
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


def load_scene_build(path: str | Path) -> Callable:
    """The ``build`` function of the scene script at ``path`` (imported from the file)."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"scene file {str(path)!r} does not exist")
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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``warpsph`` console script."""
    parser = argparse.ArgumentParser(prog="warpsph", description="Pairwise-force SPH on NVIDIA Warp.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene script", description="Run a scene script (scenes/NAME.py).")
    run.add_argument("scene", help="path of the scene script; it must define build(resolution=1.0, **options)")
    _add_run_arguments(run)
    sub.add_parser("info", help="versions and devices")
    args = parser.parse_args(argv)
    if args.command == "info":
        return _info()
    try:
        build = load_scene_build(args.scene)
    except ValueError as e:
        print(f"warpsph: error: {e}", file=sys.stderr)
        return 2
    return _run_from_args(build, args, "warpsph")


if __name__ == "__main__":
    raise SystemExit(main())
