"""Scene-building time for 256 x 256 heightfield fractures on the CPU (the bar: under 10 s).

    python benchmarks/scene_build.py [--grid 256] [--repeat 3]

Times, best of ``repeat``: the self-affine heightfield alone; the rough-fracture scene (one
self-affine wall under a droplet) with a grid x grid heightfield on grid x grid lattice
columns; and the two-wall fracture-aperture scene on the same grid.
"""

from __future__ import annotations

import argparse
import importlib.util
import time
from pathlib import Path

from warpsph import heightfield

ROOT = Path(__file__).resolve().parent.parent


def load_scene(name: str):
    spec = importlib.util.spec_from_file_location(f"scene_{name}", ROOT / "scenes" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def best_of(repeat: int, fn):
    best, result = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t)
    return best, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().split("\n")[0])
    ap.add_argument("--grid", type=int, default=256, help="heightfield points (and lattice columns) per side")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n = args.grid
    dx = 1.0e-4
    t, _ = best_of(args.repeat, lambda: heightfield.self_affine(n, n, dx, rms=1e-4, seed=0))
    print(f"self_affine heightfield {n} x {n}: {t:.3f} s")
    rough = load_scene("rough_fracture")
    t, s = best_of(args.repeat, lambda: rough.build(grid=n, side=n * dx))
    print(f"rough_fracture scene, {n} x {n} heightfield on {n} x {n} columns: {t:.3f} s ({len(s.particles):,} particles)")
    frac = load_scene("fracture_aperture")
    t, s = best_of(args.repeat, lambda: frac.build(grid=n, length=n * dx, width=n * dx))
    print(
        f"fracture_aperture scene (two walls), {n} x {n} heightfields on {n} x {n} columns: {t:.3f} s "
        f"({len(s.particles):,} particles)"
    )


if __name__ == "__main__":
    main()
