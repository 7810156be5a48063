"""Does the static angle depend on the start? Sessile droplets at h/dx = 3 started as 90-degree caps.

The calibration runs start each droplet at the Young-Dupre angle of its ratio; if the contact
line stayed pinned on the lattice during the damped relaxation, they would only return their
start. These runs start from 90 degrees instead and are saved to validation/data/start90_hdx3.json.

    PYTHONPATH=. python validation/run_hysteresis.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import warp as wp

from warpsph.calibration import RelaxationSchedule, calibrate, measure_contact_angle

PATH = Path(__file__).resolve().parent / "data" / "start90_hdx3.json"


def main() -> int:
    wp.config.quiet = True
    wp.init()
    sch = RelaxationSchedule()
    table = calibrate(h_over_dx=3.0, device="cpu", schedule=sch)
    table.meta["initial_angle_deg"] = 90.0
    for q in (0.3, 0.7):
        t0 = time.time()
        pt = measure_contact_angle(ratio=q, h_over_dx=3.0, initial_angle=90.0, schedule=sch, device="cpu")
        table.angles.append(pt)
        table.save(PATH)
        print(f"start 90: ratio={q:g}: theta={pt.theta:.2f}+-{pt.theta_error:.2f} ({time.time() - t0:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
