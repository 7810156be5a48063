"""Surface tension from the l = 2 oscillation of free droplets (model.md sec. 8 (b)).

    python validation/run_oscillation_gpu.py --device cuda --h-over-dx 4 --radii 6 --out validation/data

Each droplet (radius R/h as given, all in one closed box, g = 0, s_ff = the first guess for
0.0728 N/m) relaxes under damping; then every droplet gets the l = 2 velocity field
v = A (-(x - x_c), -(y - y_c), 2 (z - z_c)) with A = eps omega (eps = 5 %, omega from the Laplace
C = 0.0216 of the GPU table), and the shape measure D(t) (``analysis.l2_shape_measure``) is
sampled 40 times per expected period for ``--periods`` periods. ``analysis.oscillation_period``
fits a damped cosine; sigma = rho R^3 (omega_d^2 + gamma^2) / 8 (``analysis.sigma_from_l2_period``),
with R = (3 N / (4 pi n0))^(1/3). Written to ``oscillation_gpu_hdx{H}.json``.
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

from warpsph import Simulation, analysis
from warpsph.scene import SceneBuilder, lattice_domain, water_parameters

GUESS_C = 0.0216  # Laplace C at h/dx = 4 on the GPU: only sets the sampling and the kick


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--radii", type=float, nargs="+", default=[6.0], help="droplet radii / h")
    ap.add_argument("--dx", type=float, default=1.0e-4)
    ap.add_argument("--periods", type=float, default=2.0)
    ap.add_argument("--relax-steps", type=int, default=1500, help="damped relaxation steps")
    ap.add_argument("--settle-steps", type=int, default=0, help="undamped steps between the relaxation and the kick")
    ap.add_argument("--tag", default="", help="suffix of the output file name")
    ap.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                    help="a water_parameters override (eos=tait, clamp_negative_pressure=1, profile=kernel_difference, "
                         "max_speed=4.0, ...); repeatable")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    dx, hdx = a.dx, a.h_over_dx
    h = hdx * dx
    Rs = [r * h for r in a.radii]
    side = 2.0 * max(Rs) * 1.3 + 8.0 * h
    centres, x0 = [], 4.0 * h
    for R in Rs:
        centres.append(x0 + 1.3 * R)
        x0 += 2.6 * R + 4.0 * h
    dom = lattice_domain(dx, (0.0, 0.0, 0.0), (x0 + 4.0 * h, side, side))
    overrides = {}
    for kv in a.param:
        key, _, val = kv.partition("=")
        if not _:
            raise SystemExit(f"--param {kv!r}: give KEY=VALUE")
        overrides[key] = float(val) if key == "max_speed" else (val not in ("0", "false", "False") if key.startswith("clamp") else val)
    params = water_parameters(dx, h_over_dx=hdx, gravity=0.0, domain=dom, relax_steps=a.relax_steps,
                              ramp_steps=min(200, max(a.relax_steps, 1)), **overrides)
    b = SceneBuilder(params)
    for xc, R in zip(centres, Rs):
        b.add_droplet(x=xc, y=0.5 * side, z=0.5 * side, radius=R)
    scene = b.build("oscillation", t_end=1.0)
    sim = Simulation(scene.params, scene.particles, device=a.device)
    x_init = np.asarray(scene.particles.positions)
    label = np.argmin(np.abs(x_init[:, :1] - np.array(centres)[None, :]), axis=1)
    rho = params.types[0].density
    n0 = params.number_density0
    sigma_guess = GUESS_C * params.interaction[0][0] * n0**2 * h**5
    sim.run(steps=params.relax_steps + a.settle_steps)
    snap = sim.snapshot()
    v = np.zeros_like(snap.positions)
    info = []
    periods = []
    for k, R in enumerate(Rs):
        m = label[snap.ids] == k
        N = int(m.sum())
        R_eq = (3.0 * N / (4.0 * math.pi * n0)) ** (1.0 / 3.0)
        T = 2.0 * math.pi * math.sqrt(rho * R_eq**3 / (8.0 * sigma_guess))
        periods.append(T)
        A = 0.05 * 2.0 * math.pi / T
        c = snap.positions[m].mean(axis=0)
        y = snap.positions[m] - c
        v[m] = A * np.stack([-y[:, 0], -y[:, 1], 2.0 * y[:, 2]], axis=1)
        info.append({"radius_over_h": a.radii[k], "count": N, "radius": R_eq, "expected_period": T, "kick_rate": A})
    snap.velocities = v.astype(np.float32)
    snap.accelerations = None
    sim.restore(snap)
    dt_sample = min(periods) / 40.0
    t_stop = a.periods * max(periods)
    times, shapes = [], []
    t_phys0 = sim.time
    while sim.time - t_phys0 < t_stop:
        sim.run(t_end=sim.time + dt_sample)
        s = sim.snapshot()
        times.append(sim.time - t_phys0)
        shapes.append([float(analysis.l2_shape_measure(s.positions[label[s.ids] == k])) for k in range(len(Rs))])
    shapes = np.array(shapes)
    rec = {"device": str(wp.get_device(a.device)), "h_over_dx": hdx, "dx": dx, "density": rho,
           "s_ff": params.interaction[0][0], "relax_steps": params.relax_steps, "settle_steps": a.settle_steps,
           "options": params.options(), "sound_speed": params.sound_speed, "overrides": a.param,
           "times": times,
           "droplets": []}
    for k, d in enumerate(info):
        entry = dict(d, shape=shapes[:, k].tolist())
        try:
            fit = analysis.oscillation_period(np.array(times), shapes[:, k])
            sig = analysis.sigma_from_l2_period(fit.period, rho, d["radius"],
                                                damping_rate=fit.damping_rate if math.isfinite(fit.damping_rate) else 0.0)
            from warpsph.calibration import reduced_surface_tension

            sh = reduced_surface_tension(sig, dx=dx, h_over_dx=hdx)
            entry.update(period=fit.period, period_error=fit.period_error, damping_rate=fit.damping_rate,
                         amplitude=fit.amplitude, cycles=fit.cycles, sigma=sig, coefficient=sh / params.interaction[0][0])
        except ValueError as e:
            entry["error"] = str(e)
        rec["droplets"].append(entry)
        print(f"R = {d['radius_over_h']:g} h (N = {d['count']}): " + (
            f"T = {entry['period'] * 1e3:.3f} +- {entry['period_error'] * 1e3:.3f} ms (expected {d['expected_period'] * 1e3:.2f}), "
            f"gamma = {entry['damping_rate']:.3g} 1/s, sigma = {entry['sigma']:.4g} N/m, C = {entry['coefficient']:.4g}"
            if "period" in entry else entry["error"]), flush=True)
    rec["wall_s"] = round(time.time() - t0, 1)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"oscillation_{'gpu' if 'cuda' in str(a.device) else 'cpu'}_hdx{hdx:g}{a.tag}.json"
    path.write_text(json.dumps(rec, indent=1) + "\n")
    print(f"wrote {path} ({rec['wall_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
