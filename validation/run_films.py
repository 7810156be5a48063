"""Trailing films (model.md sec. 9 test 4) as one ensemble run, one lane per wall wetting.

    PYTHONPATH=. python validation/run_films.py [--device cpu] [--angles 30 45 60 90]

The lanes (strips along y, each with its own non-interacting fluid type, as in
``run_sliding_gpu.py``) share one flat periodic wall; lane k's liquid has its own s_fs with it,
the first guess (Young-Dupre) for the lane's target angle. Every lane holds the same droplet at the
same inclination, started as a spherical cap at its lane's target angle. Every ``--sample``
seconds, per lane: the droplet's centre of mass along the slope (unwrapped) and velocity, and
``analysis.detect_film`` (fluid in at most two lattice layers on the wall, more than 2 h from
the droplet body): film mass, mean film thickness and the length it covers. At the end the mass
lost per distance travelled = film mass / distance of the body's centre of mass. Written to
``films_<device>.json`` under ``--out`` after every sample.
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

from warpsph import Simulation, analysis, heightfield
from warpsph.calibration import subset_snapshot
from warpsph.scene import SceneBuilder, cap_radius, first_guess_s_fs_ratio, lattice_domain, water_parameters

from run_sliding_gpu import lane_parameters  # noqa: E402 (a sibling script)


def build(dx, h_over_dx, volume_ul, inclination, angles, viscosity, **options):
    h = h_over_dx * dx
    wettest = min(angles)
    R = cap_radius(volume_ul * 1e-9, wettest)
    foot = R * math.sin(math.radians(wettest)) if wettest < 90.0 else R
    width = 2.0 * foot + 6.0 * h
    length = 5.0 * foot + 6.0 * h
    height = max(cap_radius(volume_ul * 1e-9, a) * (1.0 - math.cos(math.radians(a))) for a in angles)
    n = len(angles)
    dom = lattice_domain(dx, (0.0, 0.0, -2.0 * h - 2.0 * dx), (length, width * n, height + 10.0 * h),
                         periodic=(True, True, False))
    base = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=90.0, gravity=9.81, domain=dom, **options)
    s_ff = base.interaction[0][0]
    s_fs = [s_ff * first_guess_s_fs_ratio(a) for a in angles]
    params = lane_parameters(base, [inclination] * n, viscosity, s_fs=s_fs)
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True), solid=n)
    lane_w = dom.size[1] / n
    for k, a in enumerate(angles):
        b.add_droplet(x=foot + 3.0 * h, y=(k + 0.5) * lane_w, volume_ul=volume_ul, contact_angle=a, fluid=k)
    return b.build("film_lanes", t_end=1.0), s_fs


def lane_state(snap, params, k, wall_z, dom):
    sel = np.asarray(snap.types) == k
    sub = subset_snapshot(snap, sel)
    film = analysis.detect_film(sub, params, wall=wall_z, domain=dom)
    body = film.body
    com = analysis.centre_of_mass(sub, params, mask=body, domain=dom)[0]  # periodic mean along x
    u = float(np.asarray(sub.velocities)[body, 0].mean()) if body.any() else math.nan
    z = np.asarray(sub.positions, dtype=np.float64)[:, 2] - wall_z
    return {"below_wall_plane": int((z < 0.0).sum()), "lowest_over_dx": float(z.min() / params.dx),
            "com_x": float(com), "u_body": u, "body_count": int(body.sum()), "film_count": int(film.film.sum()),
            "film_mass": float(film.mass), "film_thickness": float(film.thickness),
            "film_covered_length": float(film.covered_length), "film_mass_per_length": float(film.mass_per_length)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=1.0e-4)
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--volume", type=float, default=1.0, help="droplet volume [uL]")
    ap.add_argument("--inclination", type=float, default=60.0, help="[degrees]")
    ap.add_argument("--angles", type=float, nargs="+", default=[30.0, 45.0, 60.0, 90.0], help="lane target angles [deg]")
    ap.add_argument("--viscosity", type=float, default=1.0e-3, help="[Pa s]")
    ap.add_argument("--t-end", type=float, default=5.0e-3, help="physical time [s] after the relaxation")
    ap.add_argument("--sample", type=float, default=5.0e-4)
    ap.add_argument("--clamp", action="store_true", help="clamp negative pressures (model.md sec. 3 option)")
    ap.add_argument("--wall-repulsion", type=float, default=None,
                    help="Parameters.wall_repulsion k (0: off; default: the scene builders' 0.01)")
    ap.add_argument("--tag", default="", help="suffix of the output file name")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))
    a = ap.parse_args(argv)
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    scene, s_fs = build(a.dx, a.h_over_dx, a.volume, a.inclination, a.angles, a.viscosity,
                        **({"clamp_negative_pressure": True} if a.clamp else {}),
                        **({"wall_repulsion": a.wall_repulsion} if a.wall_repulsion is not None else {}))
    params = scene.params
    dom = params.domain
    sim = Simulation(params, scene.particles, device=a.device)
    dev = wp.get_device(a.device)
    n = len(a.angles)
    rec = {"device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""), "dx": a.dx, "h_over_dx": a.h_over_dx,
           "volume_ul": a.volume, "inclination_deg": a.inclination, "viscosity": a.viscosity, "clamp_negative_pressure": a.clamp, "wall_repulsion": params.wall_repulsion, "options": params.options(), "angles_deg": a.angles,
           "s_fs_over_s_ff": [v / params.interaction[0][0] for v in s_fs], "particles": sim.particle_count,
           "counts": [int((scene.particles.types == k).sum()) for k in range(n)],
           "particle_mass": params.type_mass(0), "relax_steps": params.relax_steps, "samples": []}
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"films_{dev.alias.split(':')[0]}{a.tag}.json"
    sim.run(steps=params.relax_steps)
    snap = sim.snapshot()
    wall_z = float(np.asarray(snap.positions)[np.asarray(snap.types) == n, 2].max()) + 0.5 * a.dx
    rec["wall_plane_z"] = wall_z
    start = [lane_state(snap, params, k, wall_z, dom) for k in range(n)]
    rec["samples"].append({"time": snap.time, "step": snap.step, "lanes": start})
    travelled = [0.0] * n
    last = [s["com_x"] for s in start]
    L = dom.size[0]
    while sim.time < a.t_end - 1e-12:
        sim.run(t_end=min(a.t_end, sim.time + a.sample))
        snap = sim.snapshot()
        row = [lane_state(snap, params, k, wall_z, dom) for k in range(n)]
        for k in range(n):  # unwrap the periodic centre of mass
            step = (row[k]["com_x"] - last[k] + 0.5 * L) % L - 0.5 * L
            travelled[k] += step
            last[k] = row[k]["com_x"]
            row[k]["travelled"] = travelled[k]
        rec["samples"].append({"time": snap.time, "step": snap.step, "lanes": row})
        rec["wall_s"] = round(time.time() - t0, 1)
        path.write_text(json.dumps(rec, indent=1) + "\n")
    final = rec["samples"][-1]["lanes"]
    for k in range(n):
        f = final[k]
        gained = f["film_mass"] - start[k]["film_mass"]
        f["mass_lost_per_distance"] = gained / f["travelled"] if f["travelled"] > 0 else math.nan
        print(f"{a.angles[k]:g} deg (s_fs/s_ff {rec['s_fs_over_s_ff'][k]:.3f}): travelled {f['travelled'] * 1e3:.3f} mm, "
              f"film {f['film_count']} particles ({f['film_mass'] * 1e9:.4g} ug), thickness {f['film_thickness'] / a.dx:.2f} dx, "
              f"lost {f['mass_lost_per_distance'] * 1e6:.4g} mg/m", flush=True)
    path.write_text(json.dumps(rec, indent=1) + "\n")
    print(f"wrote {path} ({time.time() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
