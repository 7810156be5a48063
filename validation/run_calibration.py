"""Run the CPU-sized calibration (model.md sec. 8) and save one table per h/dx under validation/data/.

Each point is appended and the table rewritten as soon as it is measured, so a run that is
stopped keeps what it measured. Sizes (CPU, 2 cores): Laplace droplets of R = 2.5-4 h,
sessile droplets of equivalent radius 10 dx; see validation/REPORT.md for why these are below
model.md's R >= 6 h (Laplace) and R >= 8 h (sessile).

    PYTHONPATH=. python validation/run_calibration.py [--plan default|h5] [--device cpu]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import warp as wp

from warpsph.calibration import (
    CalibrationTable,
    RelaxationSchedule,
    calibrate,
    measure_contact_angle,
    measure_laplace,
)

DATA = Path(__file__).resolve().parent / "data"

# (h/dx, Laplace (R/h, s_ff scale) points, sessile ratios)
PLANS = {
    "default": [
        (3.0, [(3.0, 1.0), (4.0, 1.0), (3.0, 2.0)], [0.1, 0.3, 0.5, 0.7, 0.9]),
        (4.0, [(2.5, 1.0)], [0.1, 0.3, 0.7, 0.9]),
    ],
    "h5": [(5.0, [], [0.3, 0.7])],
    # after the EOS-form probe was found biased: Laplace again with the exact pressure-term virial
    "rest": [
        (3.0, [(3.0, 1.0), (4.0, 1.0), (3.0, 2.0)], []),
        (4.0, [], [0.1, 0.3, 0.7]),
    ],
}
PLANS["more"] = [(4.0, [(3.0, 1.0)], [0.1]), (5.0, [], [0.3, 0.7]), (5.0, [(2.5, 1.0)], [])]
LAPLACE_SCHEDULE = RelaxationSchedule(measure_steps=600, samples=12)


def load_or_new(path: Path, hdx: float, device: str) -> CalibrationTable:
    if not path.exists():
        return calibrate(h_over_dx=hdx, device=device, schedule=RelaxationSchedule())
    d = json.loads(path.read_text())
    old = [p for p in d.get("laplace", []) if "pressure_virial" not in p]
    if old:  # points of the first (EOS-form) estimator: keep them as a record, not as calibration
        d.setdefault("meta", {})["laplace_eos_form_estimator"] = old
        d["laplace"] = [p for p in d["laplace"] if "pressure_virial" in p]
        path.write_text(json.dumps(d, indent=1) + "\n")
    return CalibrationTable.load(path)


def table_path(h_over_dx: float) -> Path:
    return DATA / f"calibration_hdx{h_over_dx:g}.json"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--plan", default="rest", choices=sorted(PLANS))
    ap.add_argument("--device", default="cpu")
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    schedule = RelaxationSchedule()
    for hdx, lap, ratios in PLANS[a.plan]:
        path = table_path(hdx)
        table = load_or_new(path, hdx, a.device)
        table.meta["laplace_radii_over_h"] = sorted({r for r, _ in lap} | set(table.meta.get("laplace_radii_over_h", [])))
        for r, sc in lap:
            t0 = time.time()
            p = measure_laplace(radius_over_h=r, h_over_dx=hdx, s_ff_scale=sc, schedule=LAPLACE_SCHEDULE, device=a.device)
            table.meta["laplace_schedule"] = dataclasses.asdict(LAPLACE_SCHEDULE)
            table.laplace.append(p)
            table.save(path)
            print(f"h/dx={hdx:g} R={r:g}h s_ff x{sc:g}: N={p.count} P={p.pressure:.4g}+-{p.pressure_error:.2g} Pa "
                  f"sigma={p.sigma:.4g} N/m C={p.coefficient:.4g} ({time.time() - t0:.0f} s)", flush=True)
        for q in ratios:
            t0 = time.time()
            try:
                pt = measure_contact_angle(ratio=q, h_over_dx=hdx, schedule=schedule, device=a.device)
            except ValueError as e:  # a droplet that spread flat or detached: record why
                table.meta.setdefault("failed", []).append({"ratio": q, "error": str(e)})
                table.save(path)
                print(f"h/dx={hdx:g} ratio={q:g}: FAILED {e}", flush=True)
                continue
            table.angles.append(pt)
            table.save(path)
            print(f"h/dx={hdx:g} ratio={q:g}: theta={pt.theta:.2f}+-{pt.theta_error:.2f} deg "
                  f"(2atan(H/a) {pt.theta_height_radius:.2f}) N={pt.count} ({time.time() - t0:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
