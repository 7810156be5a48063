"""Shear flow of the bulk liquid alone, with no wall and no free surface: does the model liquid have a yield stress?

    PYTHONPATH=. python validation/run_bulk_shear.py [--device cpu] [--stress 4 17 67]

The films of validation/run_film_nusselt.py stop at wall shear stresses where a Newtonian film would flow, and the
arrest could sit at the wall (the first layer in the pockets of the wall lattice), at the free surface or in the
bulk. This run leaves only the bulk: a box periodic on every axis (``--cell`` h x ``--cell`` h across, L =
``--length`` h along z), filled on the lattice, its lower half (z < L/2) one liquid driven by a body force +f along
x, its upper half the same liquid driven by -f (two fluid types with equal s_ff among and between them, no solid
particle). A Newtonian liquid of kinematic viscosity nu settles to the antisymmetric square-wave Kolmogorov flow

    u(z) = f z (L/2 - z) / (2 nu)        for 0 <= z <= L/2 (and -u(z - L/2) above),

whose mean over a half is U = f L^2 / (48 nu) and whose largest shear stress, at the planes z = 0 and L/2 between
the halves, is tau = rho f L / 4. ``--stress`` gives tau [Pa] (one run each), from which f = 4 tau / (rho L). The
start-up's slowest mode decays with L^2 / (4 pi^2 nu); each run lasts ``--time-constants`` of those. U is the
mean of the two halves' mean speeds (the lower's minus the upper's, halved) over the last quarter of the samples;
``--no-pairwise`` (s_ff = 0) is the control. Written to validation/data/bulk_shear_{device}_hdx{h/dx}{tag}.json.

The box starts on the lattice, which the pairwise liquid holds like a crystal. ``--anneal-ms T --anneal-mach M``
appends a Langevin anneal of T ms (noise M c per component, its temperature falling linearly to 0,
``Parameters.anneal_steps``) and ``--quench-steps`` damped steps to the relaxation, before the force acts: does the
yield stress outlive the lattice? ``--anneal-seed`` draws another noise, for repeats of one run near a threshold.
Each run records the lattice order (:func:`lattice_order`) when the relaxation ends and when the run ends. The
anneal's random walk mixes the halves, so after it each particle is driven by the half it is in (its type set again
from z); ``mixed_end`` is the fraction of the lower half's particles found in the upper half at the end.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis
from warpsph.params import FluidType
from warpsph.scene import SceneBuilder, lattice_domain, water_parameters

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from run_calibration_gpu import check_positive  # noqa: E402
from run_film_nusselt import film_speed, output_path  # noqa: E402
from run_sliding_gpu import command_line  # noqa: E402


DENSITY = FluidType().density  # [kg/m^3], the liquid's (water's) rest density


def box_length(dx: float, h_over_dx: float, length_h: float) -> float:
    """L [m]: ``length_h`` h rounded to an even number (>= 4) of spacings, so each half is whole lattice planes."""
    return 2 * max(2, int(round(0.5 * length_h * h_over_dx))) * dx


def kolmogorov_mean(force: float, length: float, nu: float) -> float:
    """Mean speed [m/s] of one half of the square-wave Kolmogorov flow: U = f L^2 / (48 nu)."""
    return force * length * length / (48.0 * nu)


def lattice_order(positions: np.ndarray, dx: float) -> float:
    """Order of the particles on the start lattice: the mean over the three axes of |<exp(2 pi i x_a / dx)>|,
    the lattice's structure factor at its first reciprocal vector, normalised (1 on the lattice wherever it has
    moved as a whole, about N^-1/2 for a liquid without order)."""
    phase = np.exp(2j * math.pi * np.asarray(positions, dtype=float) / dx)
    return float(np.abs(phase.mean(axis=0)).mean())


def mixed_fraction(positions: np.ndarray, lower: np.ndarray, length: float) -> float:
    """Fraction of the particles driven as the lower half (``lower``, a mask) that are now in the upper half
    (z mod L >= L/2): 0 while the halves hold their planes, 1/2 when the two liquids have mixed."""
    z = np.asarray(positions)[:, 2] % length
    return float(np.mean(z[lower] >= 0.5 * length))


def pair_cohesion_scale(params) -> float:
    """|P_pf| = |C| s_ff n0^2 h^4 [Pa] (model.md sec. 3), the pairwise forces' cohesive pressure of the liquid: the
    stress scale the yield stress is read against."""
    s_ff = params.interaction[0][0]
    return abs(analysis.pair_virial_constant(params)) * s_ff * params.number_density0 ** 2 * params.h ** 4


def build(dx: float, h_over_dx: float, viscosity: float, force: float, length_h: float, cell_h: float,
          pairwise: bool = True):
    """The periodic box: lower half liquid "lower" under +``force`` [m/s^2] along x, upper half "upper" under
    -``force``; returns the scene (L from :func:`box_length`)."""
    h = h_over_dx * dx
    nz = int(round(box_length(dx, h_over_dx, length_h) / dx))
    dom = lattice_domain(dx, (0.0, 0.0, 0.0), (cell_h * h, cell_h * h, nz * dx), periodic=(True, True, True))
    liquid = FluidType(viscosity=viscosity)
    base = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=90.0, gravity=0.0, domain=dom, fluid=liquid)
    s_ff = base.interaction[0][0] if pairwise else 0.0
    types = (FluidType("lower", viscosity=viscosity, gravity=(force, 0.0, 0.0)),
             FluidType("upper", viscosity=viscosity, gravity=(-force, 0.0, 0.0)), base.types[1])
    s = ((s_ff, s_ff, 0.0), (s_ff, s_ff, 0.0), (0.0, 0.0, 0.0))
    params = base.replace(types=types, interaction=s)  # c stays the pairwise liquid's: the control differs in s only
    b = SceneBuilder(params)
    half = 0.5 * nz * dx
    b.add_box((0.0, 0.0, 0.0), (dom.size[0], dom.size[1], half - 0.5 * dx), fluid=0)
    b.add_box((0.0, 0.0, half), (dom.size[0], dom.size[1], nz * dx - 0.5 * dx), fluid=1)
    return b.build("bulk_shear", t_end=1.0)


def run_one(stress: float, a, dev) -> dict:
    t0 = time.time()
    nu = a.viscosity / DENSITY
    length = box_length(a.dx, a.h_over_dx, a.length)
    force = 4.0 * stress / (DENSITY * length)
    scene = build(a.dx, a.h_over_dx, a.viscosity, force, a.length, a.cell, not a.no_pairwise)
    params = scene.params
    if a.anneal_ms > 0.0:
        steps = max(1, int(round(a.anneal_ms * 1e-3 / params.nominal_dt())))
        params = params.with_anneal(steps, a.anneal_mach * params.sound_speed, a.quench_steps).replace(
            anneal_seed=a.anneal_seed)
    sim = Simulation(params, scene.particles, device=dev)
    types = np.asarray(scene.particles.types)
    t_end = a.time_constants * length * length / (4.0 * math.pi ** 2 * nu)
    sim.run(steps=params.relax_steps)
    snap = sim.snapshot()
    if params.anneal_steps:
        # the anneal's random walk mixed the two halves' particles: drive them by where they are now
        upper_now = (np.asarray(snap.positions)[:, 2] % length) >= 0.5 * length
        sim.restore(dataclasses.replace(snap, types=np.where(upper_now, 1, 0).astype(np.int32), accelerations=None))
        types = np.asarray(sim.snapshot().types)
    lower, upper = types == 0, types == 1
    order_start = lattice_order(snap.positions, a.dx)
    times, speeds, profiles = [], [], []
    nbins = int(round(length / a.dx))
    while sim.time < t_end - 1e-12:
        sim.run(t_end=min(t_end, sim.time + t_end / a.samples))
        snap = sim.snapshot()
        v = np.asarray(snap.velocities)[:, 0]
        z = np.asarray(snap.positions)[:, 2] % length
        times.append(float(snap.time))
        speeds.append(float(0.5 * (v[lower].mean() - v[upper].mean())))
        k = np.clip((z / a.dx).astype(int), 0, nbins - 1)
        profiles.append([float(v[k == i].mean()) if (k == i).any() else math.nan for i in range(nbins)])
    expected = kolmogorov_mean(force, length, nu)
    u, drift = film_speed(speeds, expected)
    half = len(profiles) // 2
    zc = (np.arange(nbins) + 0.5) * a.dx
    newton = np.where(zc < 0.5 * length, force * zc * (0.5 * length - zc), -force * (zc - 0.5 * length) * (length - zc)) / (2.0 * nu)
    return {"stress": stress, "force": force, "length": length, "particles": sim.particle_count, "t_end": t_end,
            "steps": int(snap.step), "times": times, "u_mean": speeds, "u_final": u, "u_newtonian": expected,
            "ratio": u / expected, "drift": drift,
            "profile": [float(np.nanmean(c)) for c in zip(*profiles[half:])], "profile_newtonian": newton.tolist(),
            "profile_z": zc.tolist(), "pair_cohesion_scale": pair_cohesion_scale(params),
            "relax_steps": params.relax_steps, "anneal_steps": params.anneal_steps, "anneal_speed": params.anneal_speed,
            "quench_steps": params.quench_steps, "order_start": order_start,
            "order_end": lattice_order(snap.positions, a.dx),
            "mixed_end": mixed_fraction(snap.positions, lower, length),
            "wall_s": round(time.time() - t0, 1)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 allow_abbrev=False)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=1.0e-4)
    ap.add_argument("--h-over-dx", type=float, default=3.0)
    ap.add_argument("--viscosity", type=float, default=0.05, help="[Pa s]")
    ap.add_argument("--stress", type=float, nargs="+", default=[4.0, 17.0, 67.0],
                    help="largest Newtonian shear stress rho f L / 4 [Pa], one run each")
    ap.add_argument("--length", type=float, default=8.0, help="box length L along z [h] (two halves)")
    ap.add_argument("--cell", type=float, default=3.0, help="box side across [h] (at least 3)")
    ap.add_argument("--time-constants", type=float, default=5.0, help="run length in L^2 / (4 pi^2 nu)")
    ap.add_argument("--samples", type=int, default=80)
    ap.add_argument("--no-pairwise", action="store_true", help="control: s_ff = 0")
    ap.add_argument("--anneal-ms", type=float, default=0.0, help="Langevin anneal appended to the relaxation [ms]")
    ap.add_argument("--anneal-mach", type=float, default=0.13, help="RMS noise speed at the anneal's start / c")
    ap.add_argument("--quench-steps", type=int, default=0, help="damped relaxation steps after the anneal")
    ap.add_argument("--anneal-seed", type=int, default=0, help="seed of the anneal's noise (repeats near a threshold)")
    ap.add_argument("--tag", default="")
    ap.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    ap.add_argument("--out", default=str(HERE / "data"))
    a = ap.parse_args(argv)
    check_positive(ap, a, ("dx", "h_over_dx", "viscosity", "length", "time_constants"))
    if not all(0.0 < s < float("inf") for s in a.stress):
        ap.error(f"--stress {a.stress}: every stress must be a finite number of Pa > 0")
    if a.cell < 3.0 or a.length < 3.0:
        ap.error(f"--cell {a.cell:g} / --length {a.length:g}: a periodic axis must be at least 3 h long")
    if not (a.anneal_ms >= 0.0 and a.anneal_mach > 0.0 and a.quench_steps >= 0) or (a.quench_steps and not a.anneal_ms):
        ap.error(f"--anneal-ms {a.anneal_ms:g} --anneal-mach {a.anneal_mach:g} --quench-steps {a.quench_steps}: the anneal "
                 "lasts >= 0 ms at a Mach number > 0, and a quench (>= 0 steps) needs an anneal")
    if a.anneal_seed < 0 or (a.anneal_seed and not a.anneal_ms):
        ap.error(f"--anneal-seed {a.anneal_seed}: a seed is >= 0 and only acts with --anneal-ms")
    if a.samples < 8:
        ap.error(f"--samples {a.samples}: take at least 8 samples")
    wp.config.quiet = True
    wp.init()
    dev = wp.get_device(a.device)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = output_path(out, "bulk_shear", dev, a.h_over_dx, a.tag, a.overwrite)
    rec = {"command": command_line(sys.argv[1:] if argv is None else argv, "validation/run_bulk_shear.py"),
           "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""), "dx": a.dx, "h_over_dx": a.h_over_dx,
           "viscosity": a.viscosity, "density": DENSITY, "pairwise": not a.no_pairwise, "cell_h": a.cell,
           "length_h": a.length, "time_constants": a.time_constants, "samples": a.samples, "anneal_ms": a.anneal_ms,
           "anneal_mach": a.anneal_mach, "quench_steps": a.quench_steps, "anneal_seed": a.anneal_seed, "runs": []}
    for s in a.stress:
        r = run_one(s, a, dev)
        rec["runs"].append(r)
        path.write_text(json.dumps(rec, indent=1) + "\n")
        print(f"tau = {s:g} Pa: U = {r['u_final']:.4g} m/s, Newtonian {r['u_newtonian']:.4g} m/s, ratio {r['ratio']:.3f}, "
              f"drift {r['drift']:+.3f}, order {r['order_start']:.3f} -> {r['order_end']:.3f}, {r['steps']} steps, "
              f"{r['wall_s']:.0f} s", flush=True)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
