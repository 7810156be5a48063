"""Does a Langevin anneal give sessile droplets one contact angle from either start?

    PYTHONPATH=. python validation/run_anneal.py --device cpu --h-over-dx 3 --radius 8 \
        --ratios 0.7 --speeds 0 1 --tag _cpu_h3

Each s_fs/s_ff is started 30 degrees below and above its Young-Dupre angle; every droplet of
one anneal speed runs in one batch (``calibration.measure_contact_angles``): 300 damped steps
(s ramp over the first 200), then ``--anneal-ms`` of Langevin anneal (the end of the relaxation,
``Parameters.anneal_steps``), ``--settle-ms`` undamped, and a ``--window-ms`` window of 4
cap-fit samples. Speed 0 runs the same schedule with plain damping in place of the anneal.
Written to validation/data/anneal{tag}.json (appends runs of other speeds / ratios).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import warp as wp

from warpsph.calibration import RelaxationSchedule, measure_contact_angles
from warpsph.params import FluidType
from warpsph.scene import first_guess_contact_angle, water_parameters


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--h-over-dx", type=float, default=3.0)
    ap.add_argument("--dx", type=float, default=1e-4, help="lattice spacing [m]")
    ap.add_argument("--radius", type=float, default=8.0, help="equivalent radius / dx")
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.7])
    ap.add_argument("--speeds", type=float, nargs="+", default=[0.0, 1.0], help="anneal_speed [m/s]")
    ap.add_argument("--offsets", type=float, nargs="+", default=[-30.0, 30.0], help="starts about Young-Dupre [deg]")
    ap.add_argument("--starts", type=float, nargs="+", default=None,
                    help="absolute start angles [deg], used for every ratio instead of --offsets")
    ap.add_argument("--anneal-ms", type=float, default=3.0)
    ap.add_argument("--settle-ms", type=float, default=2.0)
    ap.add_argument("--window-ms", type=float, default=1.0)
    ap.add_argument("--viscosity", type=float, default=1e-3, help="[Pa s]")
    ap.add_argument("--tag", default="")
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    fluid = FluidType("water", viscosity=a.viscosity)
    p = water_parameters(a.dx, h_over_dx=a.h_over_dx, gravity=0.0, fluid=fluid)
    dt = p.nominal_dt()
    if a.starts:
        ratios = [q for q in a.ratios for _ in a.starts]
        starts = [t for _ in a.ratios for t in a.starts]
    else:
        ratios = [q for q in a.ratios for _ in a.offsets]
        starts = [first_guess_contact_angle(q) + o for q in a.ratios for o in a.offsets]
    path = Path(__file__).resolve().parent / "data" / f"anneal{a.tag}.json"
    out = json.loads(path.read_text()) if path.exists() else {"runs": []}
    for u in a.speeds:
        anneal = round(a.anneal_ms * 1e-3 / dt)
        sch = RelaxationSchedule(
            relax_steps=300 + anneal, relax_damping=0.02, ramp_steps=200, anneal_steps=anneal if u > 0 else 0,
            anneal_speed=u, settle_steps=round(a.settle_ms * 1e-3 / dt), measure_steps=round(a.window_ms * 1e-3 / dt),
            samples=4,
        )
        t0 = time.time()
        pts = measure_contact_angles(ratios=ratios, initial_angles=starts, h_over_dx=a.h_over_dx, dx=a.dx,
                                     radius_over_dx=a.radius, schedule=sch, device=a.device, fluid=fluid)
        wall = time.time() - t0
        run = {"device": str(wp.get_device(a.device)) + f" ({wp.get_device(a.device).name})", "h_over_dx": a.h_over_dx,
               "dx": a.dx, "radius_over_dx": a.radius, "viscosity": a.viscosity, "anneal_speed": u,
               "schedule": dataclasses.asdict(sch), "dt": dt, "wall_s": round(wall, 1),
               "angles": [dataclasses.asdict(q) for q in pts]}
        out["runs"].append(run)
        path.write_text(json.dumps(out, indent=1) + "\n")
        for q in pts:
            print(f"h/dx {a.h_over_dx:g} u {u:g} m/s: ratio {q.ratio:g} from {q.initial_angle:.0f}: theta {q.theta:.1f} "
                  f"+- {q.theta_error:.1f} (lowest {q.lowest_height / a.dx:.2f} dx) [{wall:.0f} s]", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
