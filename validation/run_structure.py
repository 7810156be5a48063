"""How the model liquid's particles arrange themselves: lattice, amorphous liquid, or clumps?

    PYTHONPATH=. python validation/run_structure.py --case sessile --h-over-dx 4 [--device cpu]
    PYTHONPATH=. python validation/run_structure.py --case bulk --h-over-dx 4

Two cases, each at one h/dx:

- ``sessile``: the default scene ``scenes/sessile_droplet.py`` (1 uL of water, 90 degrees, g = 9.81 m/s^2,
  dx = 100 um) relaxed with its own schedule, then ``--t-end`` of physical time; ``--eos-ramp`` ramps the EOS
  with s (``Parameters.eos_ramp``; the scene at h/dx = 5 is flung apart in its ramp without it); ``--profile
  kernel_difference`` swaps the pairwise force's cosine for the difference of kernels (model.md sec. 5) at the
  scene's s_ff (a different sigma and theta: a test of the structure only).
- ``bulk``: the periodic box of ``run_bulk_shear.py`` with no drive (``--cell`` h on a side, no wall, no free
  surface), every particle moved off its lattice site by a normal deviate of ``--jitter`` dx per component, then
  ``--hot-steps`` undamped steps (the disorder grows) and ``--cold-steps`` damped ones (the relaxation's damping).

At each sample: the fluid particles' nearest-neighbour distances (``analysis.nearest_neighbour_distances``;
5th/50th/95th percentiles, in dx), how many neighbours each has within 0.75 dx (a histogram: 0, 1, 2, ... ;
particles in clumps have several), the largest clusters at links of 1.5, 2.0, 2.5 dx and
``analysis.cluster_link`` (``analysis.connected_components``), n / n0 percentiles and the lattice order of
``run_bulk_shear.lattice_order`` (1 on the start lattice); particles with no neighbour within h count as
``isolated`` and stay out of the distances. Written to
validation/data/structure_{case}_{device}_hdx{h/dx}{tag}.json.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.util
import json
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis
from warpsph.params import InteractionProfile

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from run_bulk_shear import box_length, build as build_box, lattice_order  # noqa: E402
from run_calibration_gpu import check_positive  # noqa: E402
from run_sliding_gpu import command_line  # noqa: E402

CLUMP_DISTANCE = 0.75  # [dx]: neighbours closer than this count as one clump's
LINKS = (1.5, 2.0, 2.5)  # [dx]: cluster links sampled beside analysis.cluster_link


def structure(snap, params) -> dict:
    """The fluid's structure in one frame (module docstring); distances in dx."""
    dx = params.dx
    fl = analysis.fluid_mask(snap, params)
    x = np.asarray(snap.positions, dtype=np.float64)[fl]
    nn = analysis.nearest_neighbour_distances(snap, params) / dx
    isolated = int(np.sum(~np.isfinite(nn)))  # no neighbour within h
    nn = nn[np.isfinite(nn)]
    i, _, d = analysis.neighbour_pairs(x, CLUMP_DISTANCE * dx, domain=params.domain)
    partners = np.bincount(i, minlength=len(x))
    links = {f"{L:g}": np.bincount(analysis.connected_components(x, L * dx, domain=params.domain))[:3].tolist()
             for L in LINKS}
    link = analysis.cluster_link(params)
    n = np.asarray(snap.number_density)[fl] / params.number_density0
    return {"time": float(snap.time), "step": int(snap.step), "relaxing": bool(snap.relaxing), "fluid": int(fl.sum()),
            "nn_percentiles_dx": [round(float(v), 4) for v in np.percentile(nn, [5, 50, 95])] if nn.size else None,
            "isolated": isolated,
            "partners_histogram": np.bincount(partners).tolist(),
            "clusters": links, "cluster_link_dx": link / dx,
            "clusters_at_cluster_link": np.bincount(analysis.connected_components(x, link, domain=params.domain))[:3].tolist(),
            "n_over_n0_percentiles": [round(float(v), 4) for v in np.percentile(n, [5, 50, 95])],
            "lattice_order": round(lattice_order(x, dx), 4)}


def sessile(a, dev) -> tuple[dict, list[dict]]:
    spec = importlib.util.spec_from_file_location("sessile_droplet", HERE.parent / "scenes" / "sessile_droplet.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    scene = mod.build(h_over_dx=a.h_over_dx, t_end=a.t_end)
    params = scene.params.replace(eos_ramp=a.eos_ramp, profile=a.profile)
    sim = Simulation(params, scene.particles, device=dev)
    samples = [structure(sim.snapshot(), params)]
    sim.run(steps=params.relax_steps)
    samples.append(structure(sim.snapshot(), params))
    for k in range(a.samples):
        sim.run(t_end=(k + 1) * a.t_end / a.samples)
        samples.append(structure(sim.snapshot(), params))
    return {"relax_steps": params.relax_steps, "eos_ramp": params.eos_ramp, "profile": params.profile.value,
            "t_end": a.t_end}, samples


def bulk(a, dev) -> tuple[dict, list[dict]]:
    dx = 1e-4
    scene = build_box(dx, a.h_over_dx, 1e-3, 0.0, a.cell, a.cell, True)
    base = scene.params
    rng = np.random.default_rng(a.seed)
    x0 = np.asarray(scene.particles.positions)
    jittered = x0 + a.jitter * dx * rng.standard_normal(x0.shape)
    samples = []
    sim = None
    for phase, steps, relax in (("hot", a.hot_steps, 0), ("cold", a.cold_steps, 10 ** 9)):
        params = base.replace(relax_steps=relax, ramp_steps=0)
        state = sim.snapshot() if sim is not None else None
        sim = Simulation(params, scene.particles, device=dev)
        start = sim.snapshot()
        if state is None:
            sim.restore(dataclasses.replace(start, positions=jittered, accelerations=None))
            samples.append({"phase": "start", **structure(sim.snapshot(), params)})
        else:
            sim.restore(dataclasses.replace(start, positions=state.positions, velocities=state.velocities,
                                            accelerations=None))
        for k in range(a.samples):
            sim.run(steps=int(round((k + 1) * steps / a.samples)) - int(round(k * steps / a.samples)))
            samples.append({"phase": phase, **structure(sim.snapshot(), params)})
    return {"cell_h": a.cell, "jitter_dx": a.jitter, "hot_steps": a.hot_steps, "cold_steps": a.cold_steps,
            "seed": a.seed, "relax_damping": base.relax_damping}, samples


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", choices=("sessile", "bulk"), required=True)
    ap.add_argument("--h-over-dx", type=float, required=True)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--t-end", type=float, default=2e-3, help="sessile: physical time after the relaxation [s]")
    ap.add_argument("--eos-ramp", action="store_true", help="sessile: Parameters.eos_ramp")
    ap.add_argument("--profile", choices=[q.value for q in InteractionProfile], default="cosine",
                    help="sessile: the pairwise force's profile (Parameters.profile; s_ff as the scene sets it)")
    ap.add_argument("--cell", type=float, default=4.0, help="bulk: box side [h]")
    ap.add_argument("--jitter", type=float, default=0.1, help="bulk: start jitter [dx]")
    ap.add_argument("--hot-steps", type=int, default=1200)
    ap.add_argument("--cold-steps", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--samples", type=int, default=4, help="samples per phase")
    ap.add_argument("--tag", default="", help="appended to the file name (runs of other settings)")
    ap.add_argument("--out", default=str(HERE / "data"))
    a = ap.parse_args(argv)
    check_positive(ap, a, ("h_over_dx", "t_end", "cell"))
    if not 0.0 <= a.jitter < 1.0:
        ap.error(f"--jitter {a.jitter!r}: it must be a finite number of dx in [0, 1)")
    for name in ("hot_steps", "cold_steps"):
        if getattr(a, name) < 0:
            ap.error(f"--{name.replace('_', '-')} {getattr(a, name)}: it must be >= 0")
    if a.samples < 1:
        ap.error(f"--samples {a.samples}: take at least 1 sample per phase")
    if a.case == "bulk" and min(a.cell, box_length(1.0, a.h_over_dx, a.cell) / a.h_over_dx) < 3.0:
        ap.error(f"--cell {a.cell:g}: a periodic axis must be at least 3 h long (the box's z side is {a.cell:g} h "
                 "rounded to an even number of spacings)")
    if not Path(a.out).is_dir():
        ap.error(f"--out {a.out!r}: no such folder")
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    setup, samples = (sessile if a.case == "sessile" else bulk)(a, a.device)
    out = {"case": a.case, "h_over_dx": a.h_over_dx, "device": a.device, "device_name": wp.get_device(a.device).name,
           "command": command_line(sys.argv[1:] if argv is None else argv, "validation/run_structure.py"),
           **setup, "clump_distance_dx": CLUMP_DISTANCE, "samples": samples, "wall_s": round(time.time() - t0, 1)}
    path = Path(a.out) / f"structure_{a.case}_{a.device}_hdx{a.h_over_dx:g}{a.tag}.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    for s in samples:
        print(f"{s.get('phase', 'relaxing' if s['relaxing'] else 't')} t={s['time']:.4g} step {s['step']}: nn "
              f"{s['nn_percentiles_dx']} dx, partners {s['partners_histogram'][:6]}, clusters {s['clusters']}, "
              f"order {s['lattice_order']}", flush=True)
    print(f"wrote {path} ({out['wall_s']} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
