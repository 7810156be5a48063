"""Seconds per solver pass (grid, density, acceleration, full step, reorder) for a periodic block.

    python benchmarks/profile_passes.py --device cuda --sizes 100000 1000000
"""

from __future__ import annotations

import argparse
import time

import warp as wp

import warpsph as ws
from throughput import periodic_block


def timed(fn, device, repeat=10):
    fn()
    wp.synchronize_device(device)
    t0 = time.perf_counter()
    for _ in range(repeat):
        fn()
    wp.synchronize_device(device)
    return (time.perf_counter() - t0) / repeat


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default=None)
    ap.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    ap.add_argument("--h-ratio", type=float, default=4.0)
    args = ap.parse_args(argv)
    wp.config.quiet = True
    dev = wp.get_device(args.device)
    for size in args.sizes:
        n_side = round(size ** (1.0 / 3.0))
        params, ps = periodic_block(n_side, 1e-4, args.h_ratio)
        sim = ws.Simulation(params, ps, device=dev, use_graph=False)
        sim.step(20)
        s, st = sim.solver, sim.state
        row = {name: timed(lambda: getattr(s, name)(st), dev) for name in
               ("build_grid", "compute_density", "compute_acceleration", "step", "reorder")}
        print(f"{dev} n={sim.particle_count}: " + ", ".join(f"{k} {v * 1e3:.3f} ms" for k, v in row.items()))
        print(f"  neighbours mean {s.neighbour_count.numpy().mean():.1f}, capacity {s.neighbours.shape[0]}")


if __name__ == "__main__":
    main()
