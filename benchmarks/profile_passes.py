"""Where a step's time goes: seconds per solver pass and how often the neighbour list is rebuilt.

    python benchmarks/profile_passes.py --device cuda --sizes 1000000

A periodic block as in ``throughput.py`` (h = 4 dx, random velocities) runs ``--warmup`` steps,
then each pass is timed alone (eager launches, synchronised): grid build, grid + neighbour list,
density (with the packed pair data), forces (with max |a|), reorder; then the full
graph-captured step. Over ``--count-steps`` further eager steps the neighbour-list rebuilds are
counted, which gives the amortised list cost per step.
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


def count_rebuilds(sim: ws.Simulation, steps: int) -> int:
    """List rebuilds over ``steps`` eager steps (capture_if reads the flag on the host)."""
    s = sim.solver
    calls = [0]
    build = s.build_neighbour_list

    def counting(state):
        calls[0] += 1
        build(state)

    s.build_neighbour_list = counting
    try:
        sim._graphs.clear()
        sim.use_graph = False
        sim.step(steps)
    finally:
        s.build_neighbour_list = build
    return calls[0]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default=None)
    ap.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    ap.add_argument("--h-ratio", type=float, default=4.0)
    ap.add_argument("--skin", type=float, default=None, help="Verlet skin / h (default: Parameters' default)")
    ap.add_argument("--warmup", type=int, default=200)
    ap.add_argument("--count-steps", type=int, default=100)
    args = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    dev = wp.get_device(args.device)
    for size in args.sizes:
        n_side = round(size ** (1.0 / 3.0))
        params, ps = periodic_block(n_side, 1e-4, args.h_ratio)
        if args.skin is not None:
            params = params.replace(neighbour_skin=args.skin)
        sim = ws.Simulation(params, ps, device=dev)
        sim.step(args.warmup)
        s, st = sim.solver, sim.state
        passes = {
            "grid": lambda: s.build_grid(st),
            "list": lambda: s.build_neighbour_list(st),
            "density": lambda: s.compute_density(st),
            "forces": lambda: s.compute_acceleration(st),
            "reorder": lambda: s.reorder(st),
        }
        row = {name: timed(fn, dev) for name, fn in passes.items()}
        s.build_grid(st)  # the reorders permuted the particles: grid and list for the new order
        s.build_neighbour_list(st)
        sim.step(1)
        row["step"] = timed(lambda: sim.step(1), dev, repeat=50)
        rebuilds = count_rebuilds(sim, args.count_steps)
        interval = params.reorder_interval
        print(f"{dev} n={sim.particle_count} skin={params.neighbour_skin:g} h: "
              + ", ".join(f"{k} {v * 1e3:.3f} ms" for k, v in row.items()))
        print(f"  list rebuilds: {rebuilds} in {args.count_steps} steps (reorders every {interval} force one); "
              f"amortised list {row['list'] * rebuilds / args.count_steps * 1e3:.3f} ms/step")
        print(f"  neighbours listed: mean {s.neighbour_count.numpy().mean():.1f}, capacity {4 * s.neighbours.shape[0]}")


if __name__ == "__main__":
    main()
