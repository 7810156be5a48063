"""Time writing one frame of 1M particles to a USD particle cache on the CPU (bar: under 1 s).

    python benchmarks/usd_write.py [--particles 1000000] [--frames 5] [--usda]

Writes ``--frames`` frames of a fluid of N particles (positions, velocities, ids, widths,
extent, type, density and pressure primvars) through :class:`warpsph.output.UsdWriter` into a
temporary folder and prints the time per frame (the first frame also writes the static wall
layer, so it is reported apart), the frame file size and the peak memory growth.
"""

from __future__ import annotations

import argparse
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

import warpsph as ws
from warpsph.output.usd import UsdWriter


def make_snapshot(n: int, walls: int, k: int, rng) -> ws.Snapshot:
    total = n + walls
    x = rng.random((total, 3), dtype=np.float32) * 1e-2
    return ws.Snapshot(
        time=1e-4 * k,
        step=100 * k,
        dt=1e-6,
        positions=x,
        velocities=rng.standard_normal((total, 3), dtype=np.float32),
        types=np.r_[np.zeros(n, np.int32), np.ones(walls, np.int32)],
        ids=np.arange(total, dtype=np.int32),
        density=rng.random(total, dtype=np.float32) + 999.5,
        pressure=rng.standard_normal(total, dtype=np.float32),
        number_density=rng.random(total, dtype=np.float32),
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--particles", type=int, default=1_000_000, help="fluid particles per frame")
    ap.add_argument("--walls", type=int, default=100_000, help="wall particles (written once)")
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--usda", action="store_true", help="text layers instead of binary .usdc")
    args = ap.parse_args()

    params = ws.Parameters(
        dx=1e-5, h=3e-5, sound_speed=1.0, types=(ws.FluidType("water"), ws.SolidType("wall")),
        interaction=((0.0, 0.0), (0.0, 0.0)),
    )
    rng = np.random.default_rng(0)
    snaps = [make_snapshot(args.particles, args.walls, k, rng) for k in range(min(args.frames, 2))]
    rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    times = []
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / ("bench.usda" if args.usda else "bench.usdc")
        with UsdWriter(path, params, frame_interval=1e-4) as w:
            for k in range(args.frames):
                t0 = time.perf_counter()
                w.write(snaps[k % len(snaps)])
                times.append(time.perf_counter() - t0)
        size = (Path(d) / "bench_usd" / "frames" / f"bench.00001{path.suffix}").stat().st_size
    rss1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    later = times[1:] or times
    print(f"USD write, {args.particles:,} fluid particles per frame, {path.suffix} (CPU):")
    print(f"  first frame (+ {args.walls:,} wall particles once): {times[0]:.3f} s")
    print(f"  later frames: median {np.median(later):.3f} s, max {max(later):.3f} s  (bar: < 1 s)")
    print(f"  frame file {size / 2**20:.1f} MiB; peak memory growth {(rss1 - rss0) / 2**10:.0f} MiB")


if __name__ == "__main__":
    main()
