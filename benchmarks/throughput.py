"""Throughput of the full warpsph step, against Warp's own SPH example kernels on the same particles.

    python benchmarks/throughput.py --device cuda --sizes 100000 1000000
    python benchmarks/throughput.py --device cpu --sizes 8000

For each size: a periodic box filled with fluid on a cubic lattice at h = 4 dx (about 250
neighbours), random velocities, 200 steps of motion so the initial order is disturbed, then
``--steps`` timed steps. Printed per size: particles, neighbours per particle, seconds per step,
particle-steps/s and fluid pair interactions per second. A pair interaction is one (particle,
neighbour) pair within h, counted once per step however many passes visit it; the unordered
count (each {i, j} once) is half of that and is printed too. Then the same figures for the
density and acceleration kernels of ``warp.examples.core.example_sph`` (plus their grid build)
on the same positions at the same h, and the ratio.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import warp as wp

import warpsph as ws


def periodic_block(n_side: int, dx: float, h_ratio: float, seed: int = 0, neighbour_capacity=None):
    """A fully periodic box of n_side^3 fluid particles and parameters for it."""
    L = n_side * dx
    g = (np.arange(n_side) + 0.5) * dx
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    rng = np.random.default_rng(seed)
    c = 20.0
    v = rng.normal(scale=0.02 * c, size=x.shape)
    h = h_ratio * dx
    s_ff = 2e-7
    params = ws.Parameters(
        dx=dx,
        h=h,
        sound_speed=c,
        types=(ws.FluidType(),),
        interaction=((s_ff,),),
        gravity=(0.0, 0.0, 0.0),
        domain=ws.Domain((0.0, 0.0, 0.0), (L, L, L), (True, True, True)),
        ramp_steps=0,
        neighbour_capacity=neighbour_capacity,
    )
    ps = ws.ParticleSet()
    ps.add(x, type=0, velocities=v)
    return params, ps


def time_warpsph(sim: ws.Simulation, steps: int) -> float:
    sim.step(1)  # graph capture / first launch outside the timing
    wp.synchronize_device(sim.device)
    t0 = time.perf_counter()
    sim.step(steps)
    wp.synchronize_device(sim.device)
    return (time.perf_counter() - t0) / steps


def time_warp_example(sim: ws.Simulation, steps: int) -> float:
    """Grid build + example_sph.compute_density + example_sph.get_acceleration per step."""
    from warp.examples.core import example_sph as ex

    dev = sim.device
    st = sim.state
    n = st.particle_count
    h = sim.params.h
    grid = wp.HashGrid(*ws.solver.grid_dimensions(sim.domain, h), device=dev)
    x = wp.clone(st.positions)
    v = wp.clone(st.velocities)
    rho = wp.zeros(n, dtype=float, device=dev)
    a = wp.zeros(n, dtype=wp.vec3, device=dev)
    mass = sim.params.type_mass(0)
    dens_norm = 315.0 * mass / (64.0 * np.pi * h**9)
    p_norm = -45.0 * mass / (np.pi * h**6)
    v_norm = 45.0 * 1e-3 * mass / (np.pi * h**6)

    def one():
        grid.build(x, h)
        wp.launch(ex.compute_density, dim=n, inputs=[grid.id, x, rho, dens_norm, h], device=dev)
        wp.launch(
            ex.get_acceleration,
            dim=n,
            inputs=[grid.id, x, v, rho, a, 400.0, 1000.0, 0.0, p_norm, v_norm, h],
            device=dev,
        )

    graph = None
    if dev.is_cuda:
        grid.reserve(n)
        with wp.ScopedCapture(device=dev) as cap:
            one()
        graph = cap.graph
    else:
        one()
    wp.synchronize_device(dev)
    t0 = time.perf_counter()
    for _ in range(steps):
        if graph is not None:
            wp.capture_launch(graph)
        else:
            one()
    wp.synchronize_device(dev)
    return (time.perf_counter() - t0) / steps


@wp.kernel
def _count_within(
    c: ws.kernels.SPHConstants,
    positions: wp.array[wp.vec3],
    neighbours: wp.array2d[wp.vec4i],
    listed: wp.array[wp.int32],
    out: wp.array[wp.int32],
):
    i = wp.tid()
    x = positions[i]
    m = int(0)
    for k in range(wp.min(listed[i], 4 * neighbours.shape[0])):
        j = ws.kernels.neighbours.listed_neighbour(neighbours, k, i)
        d = ws.kernels.neighbours.minimum_image(x - positions[j], c.box, c.periodic)
        if wp.dot(d, d) < c.h * c.h:
            m += 1
    out[i] = m


def neighbour_count(sim: ws.Simulation) -> np.ndarray:
    """Neighbours within h of each particle (self excluded), from a freshly built list."""
    s, st = sim.solver, sim.state
    s.build_grid(st)
    s.build_neighbour_list(st)
    out = wp.zeros(st.particle_count, dtype=wp.int32, device=sim.device)
    wp.launch(_count_within, dim=st.particle_count, inputs=[s.constants, st.positions, s.neighbours, s.neighbour_count, out], device=sim.device)
    if (s.neighbour_count.numpy() > 4 * s.neighbours.shape[0]).any():
        raise RuntimeError("neighbour list overflowed; the pair count would be short")
    return out.numpy()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default=None)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1_000_000], help="approximate particle counts")
    ap.add_argument("--h-ratio", type=float, default=4.0, help="h / dx")
    ap.add_argument("--warmup", type=int, default=200, help="steps of motion before timing")
    ap.add_argument("--steps", type=int, default=50, help="timed steps")
    ap.add_argument("--grid-only", action="store_true", help="also time the force pass scanning the grid (no neighbour list)")
    ap.add_argument("--cell-ratios", type=float, nargs="*", default=[], help="also time these grid cell widths / h")
    ap.add_argument("--skins", type=float, nargs="*", default=[], help="also time these Verlet skins (fraction of h)")
    ap.add_argument("--reorder-intervals", type=int, nargs="*", default=[], help="also time these steps between cell reorders")
    ap.add_argument("--block-dims", type=int, nargs="*", default=[], help="also time these threads per block for the neighbour passes")
    ap.add_argument("--no-fast-math", action="store_true", help="compile warpsph's neighbour kernels without CUDA fast math")
    args = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    if args.no_fast_math:
        for m in (ws.kernels.neighbours, ws.kernels.density, ws.kernels.forces):
            wp.set_module_options({"fast_math": False}, module=m)
    dev = wp.get_device(args.device)
    name = dev.name if dev.is_cpu else f"{dev.name} ({dev.alias})"
    print(f"device: {name}; warp {wp.__version__}; h/dx = {args.h_ratio}" + ("" if dev.is_cpu else "; no fast math" if args.no_fast_math else "; fast math"))
    hdr = f"{'code':<12}{'particles':>10}{'nbrs':>8}{'s/step':>12}{'p-steps/s':>12}{'pairs/s':>12}{'{i,j}/s':>12}"
    print(hdr)
    for size in args.sizes:
        n_side = max(8, round(size ** (1.0 / 3.0)))
        params, ps = periodic_block(n_side, 1.0e-4, args.h_ratio)
        sim = ws.Simulation(params, ps, device=dev)
        sim.step(args.warmup)
        wp.synchronize_device(dev)
        nb = neighbour_count(sim)
        pairs = float(nb.sum())
        n = sim.particle_count
        sim._graphs.clear()  # the count above ran eagerly
        t_ours = time_warpsph(sim, args.steps)
        t_ex = time_warp_example(sim, args.steps)
        rows = [("warpsph", t_ours), ("warp-example", t_ex)]
        if args.grid_only:
            g = ws.Simulation(params.replace(neighbour_capacity=0), ps, device=dev)
            g.restore(sim.snapshot(order="device"))
            rows.insert(1, ("warpsph-grid", time_warpsph(g, args.steps)))
            del g
        for skin in args.skins:
            g = ws.Simulation(params.replace(neighbour_skin=skin), ps, device=dev)
            g.restore(sim.snapshot(order="device"))
            rows.insert(1, (f"skin={skin:g}h", time_warpsph(g, args.steps)))
            del g
        for every in args.reorder_intervals:
            g = ws.Simulation(params.replace(reorder_interval=every), ps, device=dev)
            g.restore(sim.snapshot(order="device"))
            rows.insert(1, (f"reorder={every}", time_warpsph(g, args.steps)))
            del g
        for bd in args.block_dims:
            g = ws.Simulation(params, ps, device=dev)
            g.solver.block_dim = bd
            g.restore(sim.snapshot(order="device"))
            rows.insert(1, (f"block={bd}", time_warpsph(g, args.steps)))
            del g
        for ratio in args.cell_ratios:
            g = ws.Simulation(params, ps, device=dev, cell_ratio=ratio)
            g.restore(sim.snapshot(order="device"))
            rows.insert(1, (f"cell={ratio:g}h", time_warpsph(g, args.steps)))
            del g
        for label, t in rows:
            print(f"{label:<12}{n:>10d}{nb.mean():>8.1f}{t:>12.4e}{n / t:>12.3e}{pairs / t:>12.3e}{0.5 * pairs / t:>12.3e}")
        print(f"ratio warpsph / warp-example pair rate: {t_ex / t_ours:.3f}  (full step vs example density+acceleration+grid)")
        d = sim.diagnostics()
        print(f"  after {sim.step_count} steps: max speed {d.max_speed:.3g} m/s, rho {d.density_min:.1f}..{d.density_max:.1f} kg/m^3")
        del sim


if __name__ == "__main__":
    main()
