"""Rough vs smooth walls (model.md sec. 9 test 6) as one ensemble run, one lane per RMS amplitude.

    PYTHONPATH=. python validation/run_rough.py [--device cpu] [--rms 0 0.5 1 2]

The lanes (strips along y, each with its own non-interacting fluid type, as in
``run_sliding_gpu.py``) share one wall whose heightfield is, per lane, one self-affine patch (H = 0.75, seed 0) scaled
to the lane's RMS amplitude (in dx; 0 is the smooth wall). Every lane
holds the same droplet at the same inclination; every lane's surface is the same unit-RMS patch
scaled to its amplitude, so only the amplitude differs; the mean x velocity of each droplet and its
centre of mass are recorded every ``--sample`` seconds; the effective contact angle is
2 atan(H / a) at the end. Written to ``rough_<device>.json`` under ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis, heightfield
from warpsph.scene import SceneBuilder, cap_radius, lattice_domain, wall_depth, water_parameters

from run_sliding_gpu import lane_parameters  # noqa: E402 (a sibling script)


def build(dx, h_over_dx, volume_ul, inclination, rms_dx, theta=90.0):
    h = h_over_dx * dx
    R = cap_radius(volume_ul * 1e-9, theta)
    foot = R * math.sin(math.radians(theta)) if theta < 90.0 else R
    width = 2.0 * foot + 6.0 * h
    length = 3.0 * foot + 6.0 * h
    top = max(rms_dx) * 3.0 * dx
    height = R * (1.0 - math.cos(math.radians(theta)))
    n = len(rms_dx)
    dom = lattice_domain(dx, (0.0, 0.0, -2.0 * h - 2.0 * dx - top), (length, width * n, height + top + max(R, 10.0 * h)),
                         periodic=(True, True, False))
    base = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=theta, gravity=9.81, domain=dom)
    params = lane_parameters(base, [inclination] * n, base.types[0].viscosity)
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    lane_w = dom.size[1] / n
    # one unit-RMS self-affine patch the size of a lane (same seed: every lane has the same shape),
    # scaled per lane to its RMS amplitude; the patches are stacked along y
    gx, gy = 2 * nx, max(2, int(round(2 * ny / n)))
    unit = heightfield.self_affine(gx, gy, (dom.size[0] / gx, lane_w / gy), rms=1.0, hurst=0.75, seed=0)
    values = np.concatenate([unit.values * (r * dx) for r in rms_dx], axis=0)
    surface = heightfield.Heightfield(values, unit.dx, unit.dy, dom.lower[0], dom.lower[1], periodic=True)
    b.add_wall(surface, solid=n, depth=wall_depth(params))
    for k in range(n):
        b.add_droplet(x=foot + 3.0 * h, y=(k + 0.5) * lane_w, volume_ul=volume_ul, contact_angle=theta, fluid=k)
    return b.build("rough_lanes", t_end=1.0), lane_w


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=1.0e-4)
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--volume", type=float, default=1.0, help="droplet volume [uL]")
    ap.add_argument("--inclination", type=float, default=60.0, help="[degrees]")
    ap.add_argument("--rms", type=float, nargs="+", default=[0.0, 0.5, 1.0, 2.0], help="RMS amplitudes [dx]")
    ap.add_argument("--t-end", type=float, default=5.0e-3, help="physical time [s] after the relaxation")
    ap.add_argument("--sample", type=float, default=2.5e-4)
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    scene, lane_w = build(a.dx, a.h_over_dx, a.volume, a.inclination, a.rms)
    params = scene.params
    sim = Simulation(params, scene.particles, device=a.device)
    dev = wp.get_device(a.device)
    n = len(a.rms)
    rec = {"device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""), "dx": a.dx, "h_over_dx": a.h_over_dx,
           "volume_ul": a.volume, "inclination_deg": a.inclination, "rms_dx": a.rms, "hurst": 0.75, "seed": 0,
           "particles": sim.particle_count, "counts": [int((scene.particles.types == k).sum()) for k in range(n)],
           "relax_steps": params.relax_steps, "samples": []}
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"rough_{dev.alias.split(':')[0]}.json"
    sim.run(steps=params.relax_steps)
    while sim.time < a.t_end - 1e-12:
        sim.run(t_end=min(a.t_end, sim.time + a.sample))
        snap = sim.snapshot()
        row = []
        for k in range(n):
            sel = np.asarray(snap.types) == k
            com = analysis.centre_of_mass(snap, params, mask=sel)
            row.append({"u": float(analysis.centre_of_mass_velocity(snap, params, mask=sel)[0]), "com_x": float(com[0])})
        rec["samples"].append({"time": snap.time, "step": snap.step, "lanes": row})
        rec["wall_s"] = round(time.time() - t0, 1)
        path.write_text(json.dumps(rec, indent=1) + "\n")
    final = []
    for k in range(n):
        sel = np.asarray(snap.types) == k
        try:
            hr = analysis.contact_angle_height_radius(snap, params, mask=sel, wall=0.0)
            final.append({"theta_2atan": float(hr.theta)})
        except (ValueError, TypeError) as e:
            final.append({"error": str(e)})
    rec["final"] = final
    path.write_text(json.dumps(rec, indent=1) + "\n")
    for k in range(n):
        print(f"rms {a.rms[k]:g} dx: U = {rec['samples'][-1]['lanes'][k]['u']:.4g} m/s, {final[k]}", flush=True)
    print(f"wrote {path} ({time.time() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
