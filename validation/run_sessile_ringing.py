"""Sessile droplets after the anneal, traced densely through a long settling (model.md sec. 8, test 1).

The anneal56 calibration runs (``run_calibration_gpu.py --viscosity 0.001 --anneal-ms 56``) settle 6 ms and
average the cap fit over a 6 ms window. At water's viscosity the shape oscillation of a 1.6 mm droplet
(free l = 2 period 2 pi sqrt(rho R^3 / (8 sigma)) ~ 10 ms at sigma = 0.21 N/m) decays only over
rho R^2 / (5 mu) ~ 0.5 s, so that window is shorter than one swing. This script (the calibration's
schedule, ``run_calibration_gpu.sessile_schedule``, at any dx) traces 2 atan(H/a) every ``--trace-ms``
through ``--settle-ms`` of settling and cap-fits ``--samples`` times over a ``--window-ms`` window, so
that the swing, its period and the mean over whole periods can be read off.

    python validation/run_sessile_ringing.py --device cpu --dx 2e-4 --radius-dx 8 --ratio 0.3 \
        --starts 83.6 143.6 --out validation/data --tag _cpuA

writes ``sessile_ringing{tag}.json``: the schedule, the window's points and the trace
(t [s], 2 atan(H/a) [deg], lowest fluid height on or above the wall plane [m] and the number of
fluid particles below it, seeped into the wall, per droplet; files before session 28 hold no such count and
their lowest height is of all the droplet's particles).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import warp as wp

from warpsph import FluidType
from warpsph.calibration import measure_contact_angles
from warpsph.scene import SCENE_WALL_REPULSION

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_calibration_gpu import _water, check_positive, sessile_schedule  # noqa: E402
from run_sliding_gpu import command_line  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=1e-4, help="lattice spacing [m]")
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--radius-dx", type=float, default=16.0, help="equivalent sphere radius of each droplet [dx]")
    ap.add_argument("--ratio", type=float, required=True, help="s_fs / s_ff of every droplet")
    ap.add_argument("--starts", type=float, nargs="+", required=True, help="initial cap angles [deg], one droplet each")
    ap.add_argument("--viscosity", type=float, default=0.001, help="[Pa s]")
    ap.add_argument("--wall-repulsion", type=float, default=SCENE_WALL_REPULSION)
    ap.add_argument("--anneal-ms", type=float, default=56.0)
    ap.add_argument("--anneal-mach", type=float, default=0.13)
    ap.add_argument("--settle-ms", type=float, default=40.0)
    ap.add_argument("--window-ms", type=float, default=10.0)
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--trace-ms", type=float, default=0.5)
    ap.add_argument("--tag", default="")
    ap.add_argument("--out", type=Path, default=Path("validation/data"))
    a = ap.parse_args(argv)
    check_positive(ap, a, ("dx", "radius_dx", "settle_ms", "window_ms", "trace_ms"))
    if a.samples < 1:
        ap.error(f"--samples {a.samples!r}: take at least one cap-fit sample")
    out = a.out / f"sessile_ringing{a.tag}.json"
    a.out.mkdir(parents=True, exist_ok=True)
    sch = sessile_schedule(a.h_over_dx, a.viscosity, a.settle_ms * 1e-3, window_time=a.window_ms * 1e-3, samples=a.samples,
                           trace_time=a.trace_ms * 1e-3, dx=a.dx).with_anneal(
        _water(a.h_over_dx, a.viscosity, a.dx), a.anneal_ms * 1e-3, a.anneal_mach)
    print(f"{sch.relax_steps} relaxation steps ({sch.anneal_steps} annealed), {sch.settle_steps} settling, "
          f"{sch.measure_steps} in the window", flush=True)
    traces: list = []
    t0 = time.time()
    pts = measure_contact_angles(ratios=[a.ratio] * len(a.starts), initial_angles=a.starts, h_over_dx=a.h_over_dx,
                                 radius_over_dx=a.radius_dx, dx=a.dx, schedule=sch, device=a.device, traces=traces,
                                 fluid=FluidType("water", viscosity=a.viscosity), wall_repulsion=a.wall_repulsion)
    dev = wp.get_device(a.device)
    rec = {
        "command": command_line(sys.argv[1:] if argv is None else argv, "validation/run_sessile_ringing.py"),
        "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
        "dx_m": a.dx, "h_over_dx": a.h_over_dx, "radius_dx": a.radius_dx, "ratio": a.ratio,
        "viscosity": a.viscosity, "wall_repulsion": a.wall_repulsion,
        "anneal_ms": a.anneal_ms, "anneal_mach": a.anneal_mach,
        "schedule": dataclasses.asdict(sch),
        "points": [dataclasses.asdict(p) for p in pts],
        "trace": [{"step": s, "time_s": t, "theta_deg": [v[0] for v in vals], "lowest_height_m": [v[3] for v in vals],
                   "in_wall": [v[5] for v in vals]}
                  for s, t, vals in traces],
        "wall_s": round(time.time() - t0, 1),
    }
    out.write_text(json.dumps(rec, indent=1, allow_nan=True))
    for p in pts:
        print(f"start {p.initial_angle:.1f} deg: window theta = {p.theta:.2f} +- {p.theta_error:.2f} deg "
              f"(2 atan(H/a) {p.theta_height_radius:.2f})", flush=True)
    print(f"wrote {out} ({rec['wall_s']:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
