"""Is a relaxed droplet a liquid? Particle mobility of a free droplet after the damped relaxation.

    PYTHONPATH=. python validation/run_arrest.py [--device cpu]

A free droplet (R = 3 h, h = 3 dx, g = 0, water_parameters) relaxes (1500 damped steps) and then
runs undamped. Recorded: the mean displacement from the initial lattice site after the relaxation
and after each further block of undamped steps, and the spread of the nearest-neighbour spacing
(its distance to the closest other particle). A liquid keeps rearranging (its mean-square
displacement grows linearly in time); a solid-like, arrested packing does not. After the
relaxation the EOS pressure of the free-surface particles and of the bulk is set beside the
pair-force cohesion scale |P_pf| = 0.299 s_ff n0^2 h^4 (model.md sec. 3). Written to
validation/data/arrest_cpu.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis
from warpsph.scene import SceneBuilder, lattice_domain, water_parameters


def nearest_spacing(x: np.ndarray, dx: float) -> np.ndarray:
    i, j, d = analysis.neighbour_pairs(x, 2.0 * dx)
    r = np.linalg.norm(d, axis=1)
    keep = i != j
    out = np.full(len(x), np.inf)
    np.minimum.at(out, i[keep], r[keep])
    return out


def pressure_split(snap, params) -> dict:
    """EOS pressure [Pa] of the free-surface particles against the bulk, beside the scale of the
    pair-force cohesion |P_pf| = 0.299 s_ff n0^2 h^4 (model.md sec. 3) that it should be small against."""
    surface = analysis.free_surface_mask(snap, params)
    P = np.asarray(snap.pressure, dtype=np.float64)
    n = np.asarray(snap.number_density, dtype=np.float64)
    s_ff = params.interaction[0][0]
    p_pf = abs(analysis.pair_virial_constant(params)) * s_ff * params.number_density0**2 * params.h**4

    def stats(m):
        return {"count": int(m.sum()), "P_median": float(np.median(P[m])), "P_p10": float(np.percentile(P[m], 10)),
                "P_p90": float(np.percentile(P[m], 90)), "n_over_n0_median": float(np.median(n[m]) / params.number_density0)}

    return {"surface": stats(surface), "bulk": stats(~surface), "pair_cohesion_scale": float(p_pf)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--blocks", type=int, default=3)
    ap.add_argument("--block-steps", type=int, default=1000)
    ap.add_argument("--clamp", action="store_true", help="clamp negative pressures (model.md sec. 3 option)")
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    dx, hdx = 1.0e-4, 3.0
    h = hdx * dx
    R = 3.0 * h
    L = 2.0 * R + 8.0 * h
    dom = lattice_domain(dx, (0.0, 0.0, 0.0), (L, L, L))
    p = water_parameters(dx, h_over_dx=hdx, gravity=0.0, domain=dom, clamp_negative_pressure=a.clamp)
    b = SceneBuilder(p)
    b.add_droplet(x=0.5 * L, y=0.5 * L, z=0.5 * L, radius=R)
    scene = b.build("arrest", t_end=1.0)
    sim = Simulation(scene.params, scene.particles, device=a.device)
    x0 = np.asarray(scene.particles.positions, dtype=np.float64)
    t0 = time.time()
    rows = []
    sim.run(steps=p.relax_steps)
    xr = np.asarray(sim.snapshot().positions, dtype=np.float64)

    def row(label, x):
        s = nearest_spacing(x, dx) / dx
        d0 = np.linalg.norm(x - x0, axis=1) / dx
        dr = np.linalg.norm(x - xr, axis=1) / dx
        rows.append({"label": label, "step": sim.step_count, "time": sim.time,
                     "mean_displacement_from_lattice_dx": float(d0.mean()),
                     "msd_since_relaxation_dx2": float((dr**2).mean()),
                     "nearest_spacing_mean_dx": float(s.mean()), "nearest_spacing_std_dx": float(s.std())})
        print(rows[-1], flush=True)

    row("after relaxation", xr)
    rows[-1]["pressure"] = pressure_split(sim.snapshot(), scene.params)
    print(rows[-1]["pressure"], flush=True)
    for k in range(a.blocks):
        sim.run(steps=a.block_steps)
        row(f"+{(k + 1) * a.block_steps} undamped steps", np.asarray(sim.snapshot().positions, dtype=np.float64))
    out = {"device": str(wp.get_device(a.device)), "clamp_negative_pressure": a.clamp, "h_over_dx": hdx, "dx": dx, "radius_over_h": 3.0,
           "count": int(len(x0)), "relax_steps": p.relax_steps, "rows": rows, "wall_s": round(time.time() - t0, 1)}
    path = Path(__file__).resolve().parent / "data" / f"arrest_cpu{'_clamp' if a.clamp else ''}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
