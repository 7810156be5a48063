"""Static contact angles with an undamped (viscous) settling phase, with theta(t) traces.

The damped relaxation of run_calibration.py leaves the contact line where it started (see
run_hysteresis.py); here each droplet gets 300 damped steps, then runs in physical time with
water's viscosity, and theta is traced every 500 steps. Saved to
validation/data/undamped_hdx3.json (a CalibrationTable; its meta holds the traces).

    PYTHONPATH=. python validation/run_undamped.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import warp as wp

from warpsph.calibration import CalibrationTable, RelaxationSchedule, calibrate, measure_contact_angle

PATH = Path(__file__).resolve().parent / "data" / "undamped_hdx3.json"
SCHEDULE = RelaxationSchedule(relax_steps=300, relax_damping=0.02, ramp_steps=200, settle_steps=6000,
                              measure_steps=2000, samples=4, trace_every=500)
RUNS = [(0.3, 150.0), (0.5, 90.0), (0.7, 90.0)]  # (s_fs/s_ff, initial cap angle [deg])


def main() -> int:
    wp.config.quiet = True
    wp.init()
    table = CalibrationTable.load(PATH) if PATH.exists() else calibrate(h_over_dx=3.0, device="cpu", schedule=SCHEDULE)
    table.meta.setdefault("traces", [])
    done = {(round(a.ratio, 9), a.initial_angle) for a in table.angles}
    for q, th0 in RUNS:
        if (round(q, 9), th0) in done:
            continue
        t0 = time.time()
        trace: list = []
        pt = measure_contact_angle(ratio=q, h_over_dx=3.0, initial_angle=th0, schedule=SCHEDULE, device="cpu", trace=trace)
        table.angles.append(pt)
        table.meta["traces"].append({
            "ratio": q, "initial_angle": th0,
            "step": [s for s, _, _ in trace], "time_s": [t for _, t, _ in trace],
            "theta_deg": [v[0] for _, _, v in trace], "lowest_height_m": [v[3] for _, _, v in trace],
        })
        table.save(PATH)
        print(f"undamped ratio={q:g} from {th0:g}: theta={pt.theta:.2f}+-{pt.theta_error:.2f} "
              f"trace {[round(v[0], 1) for _, _, v in trace]} ({time.time() - t0:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
