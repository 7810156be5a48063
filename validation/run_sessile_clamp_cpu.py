"""Does the negative-pressure clamp remove the contact-angle hysteresis? A reduced CPU check.

    PYTHONPATH=. python validation/run_sessile_clamp_cpu.py --clamp 1   # and --clamp 0

Sessile droplets of R = 8 dx at h/dx = 3 (water, g = 0) for s_fs/s_ff = 0.5 and 0.7, each
started 30 degrees below and above its Young-Dupre angle, one batch
(``calibration.measure_contact_angles``): 300 damped steps, 10 ms of physical time, then a 2 ms
window with 4 cap-fit samples. Written to validation/data/sessile_cpu_clamp{0,1}.json.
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
from warpsph.scene import first_guess_contact_angle, water_parameters


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--clamp", type=int, choices=(0, 1), required=True)
    ap.add_argument("--device", default="cpu")
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    p = water_parameters(1e-4, h_over_dx=3.0, gravity=0.0)
    dt = min(p.dt_limit_sound(), p.dt_limit_viscous())
    sch = RelaxationSchedule(relax_steps=300, relax_damping=0.02, ramp_steps=200, settle_steps=round(0.010 / dt),
                             measure_steps=round(0.002 / dt), samples=4)
    ratios = [0.5, 0.5, 0.7, 0.7]
    starts = [first_guess_contact_angle(q) + o for q, o in zip(ratios, (-30.0, 30.0, -30.0, 30.0))]
    t0 = time.time()
    pts = measure_contact_angles(ratios=ratios, initial_angles=starts, h_over_dx=3.0, radius_over_dx=8.0, schedule=sch,
                                 device=a.device, clamp_negative_pressure=bool(a.clamp))
    out = {"device": a.device, "clamp_negative_pressure": bool(a.clamp), "schedule": dataclasses.asdict(sch),
           "wall_s": round(time.time() - t0, 1), "angles": [dataclasses.asdict(q) for q in pts]}
    path = Path(__file__).resolve().parent / "data" / f"sessile_cpu_clamp{a.clamp}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    for q in pts:
        print(f"clamp {a.clamp}: ratio {q.ratio:g} from {q.initial_angle:.0f}: theta {q.theta:.1f} +- {q.theta_error:.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
