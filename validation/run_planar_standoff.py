"""How far a flat liquid layer rests above the wall, per s_fs / s_ff: the stand-off with no contact line.

The calibration calls a sessile droplet lifted off when its lowest particle stands more than
``AnglePoint.LIFT_OFF`` (0.5 dx) above the wall plane (the top solid centres plus dx / 2, where the
first lattice layer of liquid starts). At low ratios the full-size droplets rest at or past that cut
(ratio 0.25 at h/dx 5: 0.52-0.53 dx at R = 16 dx, 0.37-0.41 at R = 10 dx), and the cut is set in dx, not
in h. This run measures the same height without a droplet: a liquid slab filling a box periodic along
x and y (no contact line, no curvature, so no Laplace pressure; g = 0 as in the sessile runs, or
``--gravity`` along -z, whose weight per area presses the slab on the wall as a droplet's Laplace pressure
presses its base) on a flat wall of the given ratio, through the sessile runs' phases (damped relaxation, an anneal at
``--anneal-mach`` c cooling to 0 over ``--anneal-ms``, undamped settling, a window). Per sample it
records, above the wall plane: the lowest fluid particle (the droplets' ``lowest_height``), the mean
and spread of the lowest layer (the lowest n_col particles, n_col the number of lattice columns), and
the fluid below the plane (seeped into the wall).

    python validation/run_planar_standoff.py --device cpu --dx 2e-4 --h-over-dx 5 --ratios 0.2 0.25 0.3 \
        --viscosity 0.02 --tag _cpuA --out validation/data

writes ``planar_standoff{tag}.json`` (one entry per ratio, rewritten after each ratio). With ``--droplet R START``
one sessile droplet (sphere-equivalent radius R dx, started as a cap of START degrees) takes the slab's place
in its own periodic box, through the same phases, and its base is recorded ring by ring about its axis
(``base_profile``), to set beside the slab of its ratio.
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

from warpsph import FluidType, Simulation, analysis, heightfield
from warpsph.calibration import lowest_height_and_seepage
from warpsph.scene import (SCENE_WALL_REPULSION, SceneBuilder, cap_radius, droplet_domain, lattice_domain, wall_depth,
                           water_parameters)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_calibration_gpu import check_positive  # noqa: E402
from run_sliding_gpu import command_line  # noqa: E402

SETTLE_MS = 10.0
"""[ms] of undamped settling after the anneal, before the window (``--settle-ms``)."""


def slab_scene(ratio: float, *, dx: float, h_over_dx: float, side_h: float, thickness_h: float, viscosity: float,
               wall_repulsion: float, anneal_ms: float, anneal_mach: float, relax_steps: int, ramp_steps: int,
               gravity: float = 0.0, droplet: tuple[float, float] | None = None):
    """A slab of round(thickness_h h / dx) layers over a flat wall, periodic along x and y (side_h h each),
    s_fs = ratio s_ff, g = ``gravity`` [m/s^2] along -z; relaxation = ``relax_steps`` damped steps then an anneal
    of ``anneal_ms`` (in nominal steps; noise u0 = ``anneal_mach`` c, :meth:`Parameters.with_anneal`). Returns
    (scene, lattice columns of the wall); ``scene.params.anneal_steps`` is the anneal's step count.

    ``droplet`` = (R [dx], start angle [deg]): in place of the slab, one sessile droplet of the volume of a
    sphere of radius R dx started as a cap of that angle, in its own periodic box
    (:func:`warpsph.scene.droplet_domain`), for the same measurement of its base."""
    h = h_over_dx * dx
    depth = max(2.0 * h, h + dx)
    thick = thickness_h * h
    if droplet is None:
        dom = lattice_domain(dx, (0.0, 0.0, -depth - 2.0 * dx), (side_h * h, side_h * h, thick + 8.0 * h),
                             periodic=(True, True, False))
    else:
        volume = 4.0 / 3.0 * math.pi * (droplet[0] * dx) ** 3
        dom = droplet_domain(dx, h, volume, droplet[1])
    fluid = FluidType("water", viscosity=viscosity)
    params = water_parameters(dx, h_over_dx=h_over_dx, gravity=gravity, domain=dom, fluid=fluid,
                              wall_repulsion=wall_repulsion, relax_steps=relax_steps, ramp_steps=ramp_steps)
    anneal = round(anneal_ms * 1e-3 / params.nominal_dt())
    if anneal > 0:
        params = params.with_anneal(anneal, anneal_mach * params.sound_speed)
    s = np.array(params.interaction)
    s[0, 1] = s[1, 0] = ratio * s[0, 0]
    params = params.replace(interaction=tuple(map(tuple, s)))
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True), depth=wall_depth(params))
    if droplet is None:
        b.add_film(thick)
    else:
        b.add_droplet(x=0.5 * dom.size[0], y=0.5 * dom.size[1], volume_ul=volume * 1e9, contact_angle=droplet[1])
    return b.build("planar_standoff", t_end=1.0), nx * ny


def layer_row(snap, params, columns: int) -> tuple[float, float, float, int]:
    """(lowest height, lowest layer's mean and standard deviation [m] above the wall plane, particles below it)."""
    plane = analysis.wall_plane_from_solids(snap, params)
    zeta = plane.height(np.asarray(snap.positions, dtype=np.float64))[analysis.fluid_mask(snap, params)]
    low, inside = lowest_height_and_seepage(zeta)
    layer = np.sort(zeta[zeta >= 0.0])[:columns]
    return low, float(layer.mean()), float(layer.std()), inside


def base_profile(snap, params, *, bin_dx: float = 1.0) -> dict:
    """A droplet's base, ring by ring about its axis (the fluid's mean x, y: the droplet sits mid-box).

    Rings of ``bin_dx`` dx in r (the horizontal distance from the axis); per ring, heights above the wall plane
    [m]: the lowest particle, and the mean of the lowest n particles, n = round(ring area / dx^2) (one layer's
    worth, as the slab's lowest layer), with ``cover``, the fraction of those n found below 1.25 dx (the ring
    lies under the droplet's base). Also the lowest particle's r [m]."""
    dx = params.dx
    plane = analysis.wall_plane_from_solids(snap, params)
    fl = analysis.fluid_mask(snap, params)
    x = np.asarray(snap.positions, dtype=np.float64)[fl]
    zeta = plane.height(x)
    up = zeta >= 0.0
    x, zeta = x[up], zeta[up]
    r = np.hypot(x[:, 0] - x[:, 0].mean(), x[:, 1] - x[:, 1].mean())
    edges = np.arange(0.0, r.max() + bin_dx * dx, bin_dx * dx)
    low, mean, cover = [], [], []
    for r0, r1 in zip(edges[:-1], edges[1:]):
        z = np.sort(zeta[(r >= r0) & (r < r1)])
        n = max(1, round(math.pi * (r1 * r1 - r0 * r0) / (dx * dx)))
        low.append(float(z[0]) if z.size else math.nan)
        mean.append(float(z[:n].mean()) if z.size else math.nan)
        cover.append(float(np.count_nonzero(z[:n] < 1.25 * dx)) / n)
    k = int(np.argmin(zeta))
    return {"r_edges_m": edges.tolist(), "lowest_m": low, "layer_mean_m": mean, "cover": cover,
            "lowest_r_m": float(r[k])}


def measure_slab(ratio: float, *, device, dx: float, h_over_dx: float, side_h: float, thickness_h: float,
                 viscosity: float, wall_repulsion: float, anneal_ms: float, anneal_mach: float, settle_ms: float,
                 window_ms: float, samples: int, trace_ms: float, gravity: float = 0.0,
                 droplet: tuple[float, float] | None = None) -> dict:
    """One slab (or, with ``droplet``, one sessile droplet: see :func:`slab_scene`) through relaxation, anneal,
    settling and window (see the module docstring); its record. A droplet's record adds its base ring by ring
    (:func:`base_profile`, window means) and its lowest layer is that of as many particles as the wall has
    columns under its initial contact disc."""
    scene, columns = slab_scene(ratio, dx=dx, h_over_dx=h_over_dx, side_h=side_h, thickness_h=thickness_h,
                                viscosity=viscosity, wall_repulsion=wall_repulsion, anneal_ms=anneal_ms,
                                anneal_mach=anneal_mach, relax_steps=300, ramp_steps=200, gravity=gravity,
                                droplet=droplet)
    params = scene.params
    dt, anneal = params.nominal_dt(), params.anneal_steps
    fluid = np.isin(np.asarray(scene.particles.types), params.fluid_type_ids)
    area = params.domain.size[0] * params.domain.size[1]
    if droplet is not None:  # one layer's worth: the lattice columns under the initial cap's contact disc
        foot = cap_radius(4.0 / 3.0 * math.pi * (droplet[0] * dx) ** 3, droplet[1]) * math.sin(math.radians(droplet[1]))
        columns = max(1, round(math.pi * foot * foot / (dx * dx)))
    trace_every = max(1, round(trace_ms * 1e-3 / dt))
    settle = trace_every * max(1, round(settle_ms / trace_ms))
    window = max(samples, round(window_ms * 1e-3 / dt))
    sim = Simulation(params, scene.particles, device=device)
    t0 = time.time()
    sim.run(steps=params.relax_steps)
    trace = []
    for _ in range(settle // trace_every):
        sim.run(steps=trace_every)
        trace.append((sim.time, *layer_row(sim.snapshot(), params, columns)))
    rows, profiles = [], []
    for k in range(1, samples + 1):
        sim.run(steps=settle + params.relax_steps + window * k // samples - sim.step_count)
        snap = sim.snapshot()
        rows.append(layer_row(snap, params, columns))
        if droplet is not None:
            profiles.append(base_profile(snap, params))
    v = np.array(rows)
    extra = {}
    if droplet is not None:
        n = min(len(p["lowest_m"]) for p in profiles)
        extra = {"droplet": {"radius_dx": droplet[0], "start_deg": droplet[1],
                             "r_edges_m": profiles[0]["r_edges_m"][:n + 1],
                             **{key: np.mean([p[key][:n] for p in profiles], axis=0).tolist()
                                for key in ("lowest_m", "layer_mean_m", "cover")},
                             "lowest_r_m": [p["lowest_r_m"] for p in profiles]}}
    return {
        "ratio": ratio,
        "fluid_count": int(np.count_nonzero(fluid)),
        "gravity": gravity,
        # the slab's weight per wall area: the pressure gravity adds at its base [Pa]
        "base_pressure_pa": float(np.count_nonzero(fluid) * params.type_mass(0) * gravity / area),
        "columns": columns,
        "sound_speed": params.sound_speed,
        "steps": {"relax": params.relax_steps, "anneal": anneal, "settle": settle, "window": window,
                  "trace_every": trace_every},
        "lowest_height_m": float(v[:, 0].mean()),
        "layer_mean_m": float(v[:, 1].mean()),
        "layer_std_m": float(v[:, 2].mean()),
        "layer_mean_spread_m": float(v[:, 1].std(ddof=1)) if len(v) > 1 else 0.0,
        "in_wall": int(v[-1, 3]),
        "window": [list(map(float, r)) for r in rows],
        "trace": [{"time_s": t, "lowest_height_m": lo, "layer_mean_m": m, "layer_std_m": s, "in_wall": int(n)}
                  for t, lo, m, s, n in trace],
        **extra,
        "wall_s": round(time.time() - t0, 1),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dx", type=float, default=2e-4, help="lattice spacing [m]")
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--ratios", type=float, nargs="+", required=True, help="s_fs / s_ff, one slab each (in turn)")
    ap.add_argument("--side-h", type=float, default=4.0, help="periodic length along x and y [h]")
    ap.add_argument("--thickness-h", type=float, default=2.5, help="slab thickness [h]")
    ap.add_argument("--droplet", type=float, nargs=2, metavar=("R_DX", "START_DEG"),
                    help="measure one sessile droplet instead (sphere-equivalent radius [dx], initial cap angle [deg]): "
                         "its base ring by ring, for the comparison with the slab")
    ap.add_argument("--viscosity", type=float, default=0.02, help="[Pa s]")
    ap.add_argument("--wall-repulsion", type=float, default=SCENE_WALL_REPULSION)
    ap.add_argument("--gravity", type=float, default=0.0,
                    help="|g| along -z [m/s^2]: presses the slab on the wall with its weight per area (0: none, as the sessile runs)")
    ap.add_argument("--anneal-ms", type=float, default=14.0)
    ap.add_argument("--anneal-mach", type=float, default=0.13)
    ap.add_argument("--settle-ms", type=float, default=SETTLE_MS)
    ap.add_argument("--window-ms", type=float, default=5.0)
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--trace-ms", type=float, default=0.5)
    ap.add_argument("--tag", default="")
    ap.add_argument("--out", type=Path, default=Path("validation/data"))
    a = ap.parse_args(argv)
    check_positive(ap, a, ("dx", "h_over_dx", "side_h", "thickness_h", "settle_ms", "window_ms", "trace_ms"))
    if a.side_h <= 2.0:
        ap.error(f"--side-h {a.side_h!r}: the periodic length must exceed 2 h (the kernel support on both sides)")
    if a.thickness_h <= 1.0:
        ap.error(f"--thickness-h {a.thickness_h!r}: the slab must be thicker than h, so its lowest layer has bulk liquid above")
    if a.samples < 1:
        ap.error(f"--samples {a.samples!r}: take at least one sample")
    if not (0.0 <= a.gravity < float("inf")):
        ap.error(f"--gravity {a.gravity!r}: give a finite |g| >= 0 [m/s^2]")
    if not (0.0 <= a.anneal_ms < float("inf")):
        ap.error(f"--anneal-ms {a.anneal_ms!r}: give a finite anneal time >= 0 (0: no anneal)")
    if a.anneal_ms > 0.0 and not (0.0 < a.anneal_mach < float("inf")):
        ap.error(f"--anneal-mach {a.anneal_mach!r}: an anneal needs a noise speed u0 / c > 0")
    if a.droplet is not None and not (0.0 < a.droplet[0] < float("inf") and 0.0 < a.droplet[1] <= 180.0):
        ap.error(f"--droplet {a.droplet!r}: give a radius > 0 [dx] and a start angle in (0, 180] degrees")
    for q in a.ratios:
        if not (math.isfinite(q) and q >= 0.0):
            ap.error(f"--ratios: {q!r} is not a finite s_fs / s_ff >= 0")
    out = a.out / f"planar_standoff{a.tag}.json"
    a.out.mkdir(parents=True, exist_ok=True)
    dev = wp.get_device(a.device)
    rec = {
        "command": command_line(sys.argv[1:] if argv is None else argv, "validation/run_planar_standoff.py"),
        "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
        "dx_m": a.dx, "h_over_dx": a.h_over_dx, "side_h": a.side_h, "thickness_h": a.thickness_h,
        "viscosity": a.viscosity, "wall_repulsion": a.wall_repulsion, "gravity": a.gravity, "anneal_ms": a.anneal_ms,
        "anneal_mach": a.anneal_mach, "settle_ms": a.settle_ms, "window_ms": a.window_ms, "samples": a.samples,
        "kind": "slab" if a.droplet is None else "droplet",
        "points": [],
    }
    for q in a.ratios:
        p = measure_slab(q, device=a.device, dx=a.dx, h_over_dx=a.h_over_dx, side_h=a.side_h, thickness_h=a.thickness_h,
                         viscosity=a.viscosity, wall_repulsion=a.wall_repulsion, anneal_ms=a.anneal_ms,
                         anneal_mach=a.anneal_mach, settle_ms=a.settle_ms, window_ms=a.window_ms, samples=a.samples,
                         trace_ms=a.trace_ms, gravity=a.gravity,
                         droplet=None if a.droplet is None else (a.droplet[0], a.droplet[1]))
        rec["points"].append(p)
        out.write_text(json.dumps(rec, indent=1, allow_nan=True))
        print(f"ratio {q:g}, base pressure {p['base_pressure_pa']:.3g} Pa: lowest {p['lowest_height_m'] / a.dx:.3f} dx, "
              f"lowest layer {p['layer_mean_m'] / a.dx:.3f} +- {p['layer_std_m'] / a.dx:.3f} dx, {p['in_wall']} in the wall ({p['wall_s']:.0f} s)", flush=True)
    print(f"wrote {out}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
