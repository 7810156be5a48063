"""Steady film flow on an inclined wall against Nusselt's solution, from one to many particle layers.

    PYTHONPATH=. python validation/run_film_nusselt.py [--device cpu] [--layers 1 2 3 4 6 8 12]

A uniform film of N lattice layers covers a flat wall that is periodic in x and y (3 h x 3 h, ``--cell``), and
flows under gravity inclined by alpha (water_parameters: the first-guess s_ff, s_fs for the
target contact angle; viscosity ``--viscosity``, raised above water's so the films reach their
steady state in a few thousand steps). Each N is its own run: 1500 damped relaxation steps, then
t_end = ``--time-constants`` x 4 delta^2 / (pi^2 nu) of flow (the slowest mode of the start-up
decays with that time constant), at least ``--min-time``, sampled ``--samples`` times (default 40).

Nusselt (no slip at the wall, no stress at the free surface): u(z) = g sin(alpha) (2 delta z - z^2)
/ (2 nu). As in the Poiseuille test (tests/test_physics.py) the no-slip plane is the top layer of
wall particles, half a spacing below the film's first cell, so delta = (N + 1/2) dx and the film's
particles sit at z_k = k dx, k = 1..N; the expected mean particle velocity is the mean of u(z_k).
U is the mean over the last quarter of the samples (:func:`film_speed`); the wall shear stress of
the Nusselt film is rho g sin(alpha) delta. ``--gravity`` scales |g| to probe a yield stress. Written to validation/data/film_nusselt_{device}_hdx{h/dx}.json.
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

from warpsph import Simulation, heightfield
from warpsph.params import FluidType, InteractionProfile
from warpsph.scene import SceneBuilder, lattice_domain, water_parameters

G = 9.81  # [m/s^2]


def nusselt_mean(layers: int, dx: float, g_slope: float, nu: float) -> float:
    """Mean of Nusselt's u(z_k) = g_slope (2 delta z_k - z_k^2) / (2 nu) over z_k = k dx, k = 1..layers, with
    delta = (layers + 1/2) dx [m/s]."""
    delta = (layers + 0.5) * dx
    z = dx * np.arange(1, layers + 1)
    return float(np.mean(g_slope * (2.0 * delta * z - z * z) / (2.0 * nu)))


def film_speed(u_mean, u_nusselt: float) -> tuple[float, float]:
    """(U [m/s]: the mean of the last quarter of the sampled mean speeds ``u_mean``, at least one period of the
    films' swing; drift: U minus the mean of the third quarter, over ``u_nusselt``)."""
    u = np.asarray(u_mean)
    q = len(u) // 4
    return float(u[3 * q:].mean()), float((u[3 * q:].mean() - u[2 * q:3 * q].mean()) / u_nusselt)


def build(layers: int, dx: float, h_over_dx: float, inclination: float, contact_angle: float, viscosity: float,
          gravity: float = G, pairwise: bool = True, wall_repulsion: float | None = None,
          anneal: tuple[float, int] | None = None, cell: float = 3.0, profile: str = "cosine",
          sound_speed_factor: float = 1.0):
    """A periodic ``cell`` h x ``cell`` h wall covered by a film of ``layers`` lattice layers (``pairwise=False``: s_ff = s_fs = 0,
    a control); returns the scene. ``anneal = (u0 / c, steps)``: the relaxation ends with that many steps of
    Langevin noise cooling from u0 to 0 (:attr:`warpsph.Parameters.anneal_steps`) and 500 damped steps, so the film
    starts from a disordered arrangement instead of the lattice. ``profile``: the pairwise force's phi(r)
    (:class:`warpsph.params.InteractionProfile`; s_ff stays the first guess, made for the cosine);
    ``sound_speed_factor``: c as a multiple of c_min (a stiffer EOS against the same pair forces)."""
    h = h_over_dx * dx
    side = cell * h
    dom = lattice_domain(dx, (0.0, 0.0, -2.0 * h - 2.0 * dx), (side, side, (layers + 1) * dx + 4.0 * h),
                         periodic=(True, True, False))
    params = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=contact_angle, inclination=inclination, domain=dom,
                              fluid=FluidType(viscosity=viscosity), gravity=gravity, profile=profile)
    if sound_speed_factor != 1.0:
        params = params.replace(sound_speed=sound_speed_factor * params.sound_speed)
    if wall_repulsion is not None:
        params = params.replace(wall_repulsion=wall_repulsion)
    if anneal is not None:
        mach, steps = anneal
        params = params.with_anneal(steps, mach * params.sound_speed, 500)
    if not pairwise:
        params = params.replace(interaction=tuple(tuple(0.0 for _ in row) for row in params.interaction))
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    b.add_film(layers * dx)
    return b.build(f"film_{layers}", t_end=1.0)


def run_one(layers: int, a, dev) -> dict:
    t0 = time.time()
    scene = build(layers, a.dx, a.h_over_dx, a.inclination, a.contact_angle, a.viscosity, a.gravity, not a.no_pairwise,
                  a.wall_repulsion, a.anneal, a.cell, a.profile, a.sound_speed_factor)
    params = scene.params
    sim = Simulation(params, scene.particles, device=dev)
    fluid = np.asarray(scene.particles.types) == 0
    rho = params.types[0].density
    nu = a.viscosity / rho
    delta = (layers + 0.5) * a.dx
    t_end = max(a.min_time, a.time_constants * 4.0 * delta * delta / (math.pi ** 2 * nu))
    sim.run(steps=params.relax_steps)
    snap = sim.snapshot()
    wall_z = float(np.asarray(snap.positions)[~fluid, 2].max())
    times, speeds, profiles, nusselt_measured = [], [], [], []
    g_slope = a.gravity * math.sin(math.radians(a.inclination))
    while sim.time < t_end - 1e-12:
        sim.run(t_end=min(t_end, sim.time + t_end / a.samples))
        snap = sim.snapshot()
        times.append(float(snap.time))
        v = np.asarray(snap.velocities)[fluid, 0]
        z = np.asarray(snap.positions)[fluid, 2] - wall_z
        speeds.append(float(v.mean()))
        layer = np.clip(np.rint(z / a.dx).astype(int), 1, layers) - 1  # nearest lattice layer above the wall
        profiles.append([float(v[layer == k].mean()) if (layer == k).any() else math.nan for k in range(layers)])
        # Nusselt over the particles' own heights, the free surface half a spacing above the highest
        d = z.max() + 0.5 * a.dx
        nusselt_measured.append(float(np.mean(g_slope * (2.0 * d * z - z * z) / (2.0 * nu))))
    expected = nusselt_mean(layers, a.dx, g_slope, nu)
    half = len(speeds) // 2
    u, drift = film_speed(speeds, expected)
    return {"layers": layers, "particles": sim.particle_count, "fluid_particles": int(fluid.sum()),
            "delta": delta, "t_end": t_end, "steps": int(snap.step), "times": times, "u_mean": speeds,
            "u_final": u, "u_nusselt": expected, "ratio": u / expected, "drift": drift,
            "u_nusselt_measured_heights": float(np.mean(nusselt_measured[half:])),
            "layer_profile": [float(np.nanmean(c)) for c in zip(*profiles[half:])],  # mean u per layer, second half
            "layer_u": profiles,  # mean u per layer at every sample [m/s] (nan: an empty layer bin)
            "z_over_dx_min": float(z.min() / a.dx), "z_over_dx_max": float(z.max() / a.dx),
            "wall_s": round(time.time() - t0, 1)}


def output_path(out: Path, stem: str, dev, h_over_dx: float, tag: str, overwrite: bool) -> Path:
    """``out/{stem}_{device}_hdx{h/dx}{tag}.json``; stops the run before it starts if that file exists and
    ``overwrite`` is off (a measured file is never replaced by accident)."""
    path = out / f"{stem}_{dev.alias.split(':')[0]}_hdx{h_over_dx:g}{tag}.json"
    if path.exists() and not overwrite:
        raise SystemExit(f"{path.name} exists in {out}: give the run its own --tag, or --overwrite to replace it")
    return path


def anneal_option(text: str) -> tuple[float, int]:
    """``MACH:STEPS`` of ``--anneal``."""
    try:
        mach, steps = text.split(":")
        mach, steps = float(mach), int(steps)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give MACH:STEPS, e.g. 0.05:4000") from None
    if not (math.isfinite(mach) and mach > 0.0 and steps > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: MACH must be > 0 and STEPS a whole number > 0")
    return mach, steps


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 allow_abbrev=False)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=1.0e-4)
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--layers", type=int, nargs="+", default=[1, 2, 3, 4, 6, 8, 12])
    ap.add_argument("--inclination", type=float, default=30.0, help="[degrees]")
    ap.add_argument("--contact-angle", type=float, default=30.0, help="target (first-guess) contact angle [degrees]")
    ap.add_argument("--viscosity", type=float, default=0.05, help="[Pa s]")
    ap.add_argument("--gravity", type=float, default=G, help="|g| [m/s^2] (larger: a larger driving stress)")
    ap.add_argument("--time-constants", type=float, default=5.0, help="run length in 4 delta^2 / (pi^2 nu)")
    ap.add_argument("--min-time", type=float, default=5.0e-3, help="shortest run [s] (thin films rearrange slowly)")
    ap.add_argument("--wall-repulsion", type=float, default=None,
                    help="Parameters.wall_repulsion k (default: the scene builders' 0.01; 0: off)")
    ap.add_argument("--anneal", type=anneal_option, default=None, metavar="MACH:STEPS",
                    help="end the relaxation with STEPS steps of noise cooling from MACH c, then 500 damped steps")
    ap.add_argument("--cell", type=float, default=3.0, help="side of the periodic wall [h] (default 3)")
    ap.add_argument("--profile", choices=[p.value for p in InteractionProfile], default=InteractionProfile.COSINE.value,
                    help="phi(r) of the pairwise force (s_ff stays the cosine's first guess)")
    ap.add_argument("--sound-speed-factor", type=float, default=1.0,
                    help="c as a multiple of c_min (>= 1: a stiffer EOS against the same pair forces)")
    ap.add_argument("--no-pairwise", action="store_true", help="control: s_ff = s_fs = 0 (no cohesion, no adhesion)")
    ap.add_argument("--samples", type=int, default=40, help="samples over the flow time (at least 8)")
    ap.add_argument("--tag", default="", help="suffix of the output file name")
    ap.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))
    a = ap.parse_args(argv)
    if not a.cell >= 3.0:
        raise SystemExit(f"--cell {a.cell}: the periodic wall must be at least 3 h wide (warpsph.Parameters' least periodic length)")
    if not (math.isfinite(a.sound_speed_factor) and a.sound_speed_factor >= 1.0):
        raise SystemExit(f"--sound-speed-factor {a.sound_speed_factor}: c must be a finite multiple >= 1 of c_min (model.md sec. 3)")
    if a.samples < 8:
        raise SystemExit(f"--samples {a.samples}: take at least 8 samples of the flow")
    if any(n < 1 for n in a.layers):
        raise SystemExit(f"--layers {a.layers}: every film needs at least one layer")
    wp.config.quiet = True
    wp.init()
    dev = wp.get_device(a.device)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = output_path(out, "film_nusselt", dev, a.h_over_dx, a.tag, a.overwrite)
    probe = build(1, a.dx, a.h_over_dx, a.inclination, a.contact_angle, a.viscosity, a.gravity, not a.no_pairwise,
                  a.wall_repulsion, a.anneal, a.cell, a.profile, a.sound_speed_factor).params
    # cell_h: the side as built (lattice_domain rounds it to whole dx)
    rec = {"device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""), "dx": a.dx, "h_over_dx": a.h_over_dx,
           "inclination_deg": a.inclination, "contact_angle_deg": a.contact_angle, "viscosity": a.viscosity, "gravity": a.gravity, "pairwise": not a.no_pairwise,
           "density": probe.types[0].density, "s_fs_over_s_ff": probe.interaction[0][1] / probe.interaction[0][0] if probe.interaction[0][0] else math.nan,
           "options": probe.options(), "relax_steps": probe.relax_steps,
           "anneal": {"mach": a.anneal[0], "steps": a.anneal[1], "quench_steps": 500} if a.anneal else None,
           "cell_h": probe.domain.size[0] / probe.h, "sound_speed": probe.sound_speed,
           "sound_speed_factor": a.sound_speed_factor, "time_constants": a.time_constants, "min_time": a.min_time, "samples": a.samples,
           "films": []}
    for n in a.layers:
        r = run_one(n, a, dev)
        rec["films"].append(r)
        path.write_text(json.dumps(rec, indent=1) + "\n")
        print(f"N = {n}: U = {r['u_final']:.4g} m/s, Nusselt {r['u_nusselt']:.4g} m/s, ratio {r['ratio']:.3f}, "
              f"drift {r['drift']:+.3f}, "
              f"{r['steps']} steps, {r['wall_s']:.0f} s", flush=True)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
