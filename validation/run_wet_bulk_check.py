"""Does the prewetted lane's bulk speed measure the droplet? (CPU check of `run_sliding_gpu.lane_record`.)

On a prewetted lane the bulk is every lane particle more than (layers + 1.5) dx above the wall plane, and its
footprint (the 99.5th percentile of |x - x_c| in the lane's middle band) spans the whole lane on the GPU runs: some
liquid lies above the cut far from the droplet. If that liquid were slow film lifted above the cut, the wet
droplet's U would be biased low, and with it the prewetted / dry ratio of issue 5. This runs one dry and one
prewetted lane (``run_sliding_gpu.build``) and, every ``--every-ms``, splits the wet lane's bulk at the dry twin's
footprint radius plus 2 h (r = the distance from the bulk's centre of mass in the wall plane; the dry radius is the
99.5th percentile of the dry bulk's r): counts, mean x velocity and heights of the near and far parts, beside the
lane record's u_bulk. Writes ``validation/data/wet_bulk_check{tag}.json``.

    python validation/run_wet_bulk_check.py --dx 2e-4 --h-over-dx 3 --inclination 50 --t-end 0.03 --tag _cpuA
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

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_sliding_gpu as lanes_script  # noqa: E402

from warpsph import Simulation  # noqa: E402
from run_calibration_gpu import check_positive  # noqa: E402


def split_bulk(snap, params, k, layers, wall_z, dx, radius, lane_count):
    """(near, far) parts of lane k's bulk at plane distance ``radius`` [m] from its centre of mass: count, mean x
    velocity [m/s] and the 10/50/90th percentiles of the far part's height above the wall plane [dx]; plus the
    bulk's 99.5th-percentile plane radius [m]."""
    rec = lanes_script.lane_record(snap, params, k, dx, wall_z, layers=layers)
    x, v = np.asarray(snap.positions), np.asarray(snap.velocities)
    sel = np.asarray(snap.types) == k
    z = x[sel, 2] - wall_z
    bulk = z > (layers + 1.5) * dx
    length = params.domain.size[0]
    dxp = (x[sel, 0][bulk] - rec["com_x"] + 0.5 * length) % length - 0.5 * length
    dy = x[sel, 1][bulk] - params.domain.lower[1] - (k + 0.5) * params.domain.size[1] / lane_count
    r = np.hypot(dxp, dy)
    u = v[sel, 0][bulk]
    far = r > radius
    mean = lambda a: float(a.mean()) if a.size else math.nan
    return {"u_bulk_record": rec["u_bulk"], "footprint_half_length": rec.get("footprint_half_length", math.nan),
            "bulk_count": int(bulk.sum()), "near_count": int((~far).sum()), "far_count": int(far.sum()),
            "u_near": mean(u[~far]), "u_far": mean(u[far]),
            "far_height_dx": (np.percentile(z[bulk][far] / dx, [10, 50, 90]).tolist() if far.any() else None),
            "radius_995": float(np.quantile(r, 0.995)) if r.size else math.nan}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=2e-4, help="lattice spacing [m]")
    ap.add_argument("--h-over-dx", type=float, default=3.0)
    ap.add_argument("--volume", type=float, default=10.0, help="droplet volume [uL]")
    ap.add_argument("--inclination", type=float, default=50.0, help="[deg]")
    ap.add_argument("--contact-angle", type=float, default=lanes_script.CONTACT_ANGLE, help="wall target angle [deg]")
    ap.add_argument("--viscosity", type=float, default=lanes_script.VISCOSITY, help="[Pa s]")
    ap.add_argument("--layers", type=int, default=1, help="film layers of the prewetted lane")
    ap.add_argument("--t-end", type=float, default=0.03, help="physical time after the relaxation [s]")
    ap.add_argument("--every-ms", type=float, default=5.0)
    ap.add_argument("--tag", default="")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "data")
    a = ap.parse_args(argv)
    check_positive(ap, a, ("dx", "volume", "t_end", "every_ms", "viscosity"))
    if a.layers < 1:
        ap.error(f"--layers {a.layers}: the prewetted lane needs a film of at least one layer")
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    scene, lanes, _, _ = lanes_script.build(a.dx, a.h_over_dx, [a.volume], [a.inclination],
                                            prewetted=[(a.volume, a.inclination, a.layers)], viscosity=a.viscosity,
                                            contact_angle=a.contact_angle)
    params = scene.params
    x0, types0 = np.asarray(scene.particles.positions), np.asarray(scene.particles.types)
    wall_z = float(x0[types0 == len(lanes), 2].max()) + 0.5 * a.dx
    sim = Simulation(params, scene.particles, device=a.device)
    sim.run(steps=params.relax_steps)
    start, samples = sim.time, []
    while sim.time < start + a.t_end - 1e-12:
        sim.run(t_end=min(start + a.t_end, sim.time + a.every_ms * 1e-3))
        snap = sim.snapshot()
        dry = split_bulk(snap, params, 0, 0, wall_z, a.dx, math.inf, len(lanes))
        radius = dry["radius_995"] + 2.0 * params.h
        wet = split_bulk(snap, params, 1, a.layers, wall_z, a.dx, radius, len(lanes))
        samples.append({"time_s": sim.time - start, "split_radius_m": radius, "dry": dry, "wet": wet})
        print(f"t = {(sim.time - start) * 1e3:.1f} ms: dry U {dry['u_near'] * 1e3:.2f} mm/s (radius {dry['radius_995'] * 1e3:.2f} mm); "
              f"wet bulk {wet['bulk_count']}: near {wet['near_count']} at {wet['u_near'] * 1e3:.2f}, far {wet['far_count']} at "
              f"{wet['u_far'] * 1e3:.2f} mm/s (heights {wet['far_height_dx']} dx); record U {wet['u_bulk_record'] * 1e3:.2f} mm/s, "
              f"footprint {wet['footprint_half_length'] * 1e3:.2f} mm", flush=True)
    out = {"command": lanes_script.command_line(sys.argv[1:] if argv is None else argv, "validation/run_wet_bulk_check.py"),
           "device": str(sim.device), "dx": a.dx, "h_over_dx": a.h_over_dx, "volume_ul": a.volume,
           "inclination_deg": a.inclination, "target_contact_angle": a.contact_angle, "viscosity": a.viscosity,
           "layers": a.layers, "lane_length": params.domain.size[0], "samples": samples,
           "wall_s": round(time.time() - t0, 1)}
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / f"wet_bulk_check{a.tag}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
