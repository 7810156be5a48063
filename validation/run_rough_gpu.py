"""Rough vs smooth walls (model.md sec. 9 test 6) as one ensemble run: sliding droplets on self-affine walls.

    python validation/run_rough_gpu.py --device cuda --out validation/data

One lane per (inclination, RMS amplitude [um], seed, start angle), as in ``run_sliding_gpu.py``: a strip of one periodic wall along y
with its own liquid, whose gravity is rotated by the lane's inclination, so that the lanes are independent
experiments on one device. Each lane's strip of the wall is a self-affine patch (``heightfield.self_affine``: Hurst
exponent ``--hurst``, power spectrum |k|^(-2(1+H)) between the roll-off wavelength and the cut-off, rescaled to the
lane's RMS amplitude); lanes of one seed carry the same patch scaled, so that only the amplitude differs between
them, and RMS 0 is the smooth wall, the lanes' reference. The roll-off (``--rolloff``, in footprint radii of a
droplet at the target angle; the spectrum is flat above it) keeps wavelengths longer than the droplet from tilting
the lane: a rough patch then holds asperities and hollows under the droplet, not a slope that adds to the
inclination. The lanes are sized for the flattest of the target, the start angles and ``--size-angle``; the patch
of a seed depends on the lane's size, so two runs carry the same patches only where their lanes are sized alike
(``--size-angle`` makes them so). Each droplet starts perched as ``SceneBuilder.add_droplet`` places it on a rough
wall, its lowest layer one level above the highest wall particle under its footprint: the hollows under it start
empty (a Cassie-like start), and the droplet settles into them once the relaxation ends.

Recorded every ``--sample`` seconds per lane, as in ``run_sliding_gpu.py`` but with heights measured from the wall
surface under each particle (the top wall particle of its lattice column plus dx / 2: on the smooth lane its wall
plane, which lies within dx / 2 of z = 0 as the lattice falls):
the bulk's mean x velocity (particles more than 1.5 dx above the surface), its centre of mass, the contact layer's
count and the wall's forces term by term. At the end: the advancing and receding angles in the symmetry plane,
against the mean plane of the lane's surface (apparent angles). Per lane, Wenzel's roughness ratio r of its patch
(``Heightfield.area_ratio``) and the Wenzel angle acos(r cos theta) of the smooth wall's target angle theta, for
the report to set beside the apparent angles (r of the continuous patch, not of the lattice staircase the
particles see). The liquid is 20x as viscous as water (as the ``_mu20`` sliding
runs) and the wall's target angle 60 deg (on a 90-degree wall Wenzel's law predicts no change).
Written to ``rough_gpu{--tag}.json`` under ``--out`` after every sample.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis, heightfield
from warpsph.runner import write_json
from warpsph.scene import SceneBuilder, cap_radius, lattice_domain, wall_depth, water_parameters

from run_sliding_gpu import (  # noqa: E402 (a sibling script)
    FORCE_TERMS, check_run_length, command_line, droplet_angles, ensemble_arguments, lane_parameters, sample_lanes)

RMS_UM = [0.0, 40.0, 80.0, 160.0]  # [um]: 0.5-2 dx at the full size (dx = 80 um), 0.25-1 dx at 160 um
CUTOFF_UM = 640.0  # [um]: 8 dx at the full size, 4 dx at 160 um: both resolutions carry the same spectrum
INCLINATIONS = [70.0]
CONTACT_ANGLE = 60.0
VISCOSITY = 0.02  # [Pa s]


def lane_surfaces(length: float, lane_width: float, dx: float, lanes, hurst: float, rolloff: float,
                  cutoff: float) -> tuple[heightfield.Heightfield, list[heightfield.Heightfield]]:
    """The wall: one patch per lane (``lanes``: (inclination, RMS [m], seed, ...) each), stacked along y into one periodic
    heightfield on a grid of about dx / 2. A seed's patch is one unit-RMS self-affine surface, scaled per lane.
    Returns (the wall, each lane's patch)."""
    gx = 2 * int(round(length / dx))
    gy = max(2, 2 * int(round(lane_width / dx)))
    spacing = (length / gx, lane_width / gy)
    units = {}
    patches = []
    for _, rms, seed, *_ in lanes:
        if rms > 0.0 and seed not in units:
            units[seed] = heightfield.self_affine(gx, gy, spacing, rms=1.0, hurst=hurst, rolloff_length=rolloff,
                                                  cutoff_length=cutoff, seed=seed)
        patches.append(units[seed].scaled(rms) if rms > 0.0 else heightfield.flat(gx, gy, spacing, periodic=True))
    values = np.concatenate([p.values for p in patches], axis=0)
    return heightfield.Heightfield(values, spacing[0], spacing[1], 0.0, 0.0, periodic=True), patches


class ColumnSurface:
    """The wall surface of a lattice wall, column by column: the top wall particle of each (x, y) lattice column plus
    dx / 2 [m] (on a flat wall, ``run_sliding_gpu.py``'s wall plane), looked up under any particle by its nearest
    column (periodic in x and y)."""

    def __init__(self, wall_positions: np.ndarray, dx: float, size_xy):
        x = np.asarray(wall_positions, dtype=np.float64)
        self.dx = dx
        self.origin = x[:, 0].min(), x[:, 1].min()
        self.shape = int(round(size_xy[1] / dx)), int(round(size_xy[0] / dx))  # (ny, nx)
        i, j = self._columns(x[:, 0], x[:, 1])
        top = np.full(self.shape, -np.inf)
        np.maximum.at(top, (j, i), x[:, 2])
        if not np.isfinite(top).all():
            raise ValueError("ColumnSurface: a lattice column without wall particles (the wall does not cover the domain)")
        self.height = top + 0.5 * dx

    def _columns(self, x, y):
        i = np.rint((np.asarray(x) - self.origin[0]) / self.dx).astype(np.int64) % self.shape[1]
        j = np.rint((np.asarray(y) - self.origin[1]) / self.dx).astype(np.int64) % self.shape[0]
        return i, j

    def under(self, positions: np.ndarray) -> np.ndarray:
        """The surface height [m] under each of ``positions`` [N, 3]."""
        x = np.asarray(positions)
        i, j = self._columns(x[:, 0], x[:, 1])
        return self.height[j, i]

    def mean_in(self, y_lo: float, y_hi: float) -> float:
        """Mean surface height [m] over the columns with y in [y_lo, y_hi) (one lane's strip)."""
        y = self.origin[1] + self.dx * np.arange(self.shape[0])
        rows = (y >= y_lo) & (y < y_hi)
        return float(self.height[rows].mean())


def build(dx: float, h_over_dx: float, volume: float, lanes, viscosity: float = VISCOSITY,
          contact_angle: float = CONTACT_ANGLE, lane_length: float = 4.0, hurst: float = 0.75,
          rolloff_radii: float = 1.0, cutoff: float = CUTOFF_UM * 1e-6, size_angle: float | None = None, **options):
    """The lane scene: one droplet of ``volume`` [uL] per lane (``lanes``: (inclination [deg], RMS [m], seed, start
    angle [deg]): a cap of that angle) on its patch of a wall of target ``contact_angle`` [deg]; lanes 2 footprint
    radii plus 6 h wide and ``lane_length`` footprint radii plus 6 h long (periodic), for the footprint of a cap at the
    flattest of the target, the starts and ``size_angle`` [deg]; the patches' spectra roll off at ``rolloff_radii``
    footprint radii of a cap at the target angle and end at wavelength ``cutoff`` [m].
    Returns (scene, the lanes' patches, extra record fields)."""
    if not (math.isfinite(lane_length) and lane_length >= 4.0):
        raise ValueError(f"lane_length = {lane_length!r}; a lane must be at least 4 footprint radii long")
    for a, rms, _, start in lanes:
        if not (0.0 <= a <= 90.0 and math.isfinite(rms) and rms >= 0.0 and 0.0 < start <= 180.0):
            raise ValueError(f"lane (inclination {a!r} deg, RMS {rms!r} m, start {start!r} deg): need an inclination in "
                             f"0-90 deg, RMS >= 0 and a start angle in (0, 180] deg")
    if size_angle is not None and not 0.0 < size_angle <= 180.0:
        raise ValueError(f"size_angle = {size_angle!r} deg; it must be in (0, 180]")
    h = h_over_dx * dx

    def footprint(theta):
        R = cap_radius(volume * 1e-9, theta)
        return R * math.sin(math.radians(theta)) if theta < 90.0 else R

    R = cap_radius(volume * 1e-9, contact_angle)
    sizing = min([contact_angle, *(start for *_, start in lanes)] + ([] if size_angle is None else [size_angle]))
    foot = footprint(sizing)
    rolloff = rolloff_radii * footprint(contact_angle)
    width = 2.0 * foot + 6.0 * h
    length = lane_length * foot + 6.0 * h
    height = max(cap_radius(volume * 1e-9, start) * (1.0 - math.cos(math.radians(start))) for *_, start in lanes)
    n = len(lanes)
    probe = lattice_domain(dx, (0.0, 0.0, 0.0), (length, width * n, 1.0), periodic=(True, True, False))
    lane_w = probe.size[1] / n
    if not (math.isfinite(cutoff) and cutoff >= 2.0 * dx):
        raise ValueError(f"cutoff = {cutoff!r} m; the shortest wavelength must be at least 2 dx = {2 * dx!r} m (the lattice)")
    surface, patches = lane_surfaces(probe.size[0], lane_w, dx, lanes, hurst, rolloff, cutoff)
    base = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=contact_angle, gravity=9.81, domain=probe, **options)
    depth = wall_depth(base)
    dom = lattice_domain(dx, (0.0, 0.0, surface.min - depth - 2.0 * dx),
                         (probe.size[0], probe.size[1], surface.max + height + max(R, 10.0 * h)), periodic=(True, True, False))
    base = base.replace(domain=dom)
    params = lane_parameters(base, [lane[0] for lane in lanes], viscosity)
    b = SceneBuilder(params)
    b.add_wall(surface, solid=n, depth=depth)
    for k in range(n):
        b.add_droplet(x=foot + 3.0 * h, y=(k + 0.5) * lane_w, volume_ul=volume, contact_angle=lanes[k][3], fluid=k)
    scene = b.build("rough_lanes", t_end=1.0)
    return scene, patches, {"s_ff": base.interaction[0][0], "s_fs": base.interaction[0][1], "length": dom.size[0],
                            "lane_width": lane_w, "footprint_radius": foot, "size_angle": sizing, "rolloff_m": rolloff}


def wenzel_angle(theta: float, r: float) -> float:
    """Wenzel's apparent angle [deg]: cos(theta_w) = r cos(theta), clipped to [0, 180] (full wetting / drying)."""
    return math.degrees(math.acos(max(-1.0, min(1.0, r * math.cos(math.radians(theta))))))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 allow_abbrev=False)
    ensemble_arguments(ap, VISCOSITY, CONTACT_ANGLE, "lane length in footprint radii, plus 6 h")
    ap.add_argument("--volume", type=float, default=10.0, help="droplet volume [uL]")
    ap.add_argument("--inclinations", type=float, nargs="+", default=INCLINATIONS, help="[deg]")
    ap.add_argument("--rms", type=float, nargs="+", default=RMS_UM, help="RMS amplitudes [um] (0: the smooth wall)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[0], help="patch seeds (each RMS > 0 gets one lane per seed)")
    ap.add_argument("--hurst", type=float, default=0.75)
    ap.add_argument("--rolloff", type=float, default=1.0, help="roll-off wavelength [footprint radii]")
    ap.add_argument("--cutoff", type=float, default=CUTOFF_UM, help="shortest wavelength [um]")
    ap.add_argument("--start-angles", type=float, nargs="+", default=None, metavar="DEG",
                    help="initial cap angles, one lane each (default: the target): starts from both sides bracket "
                         "the apparent angle that the roughness pins")
    ap.add_argument("--size-angle", type=float, default=None, metavar="DEG",
                    help="size the lanes for a cap of this angle if it is flatter than the target and the starts "
                         "(runs sized alike carry the same patches)")
    a = ap.parse_args(argv)
    check_run_length(a, "run_rough_gpu")
    lanes = [(al, rms * 1e-6, seed, start) for al in a.inclinations for rms in a.rms
             for seed in (a.seeds if rms > 0 else [None]) for start in (a.start_angles or [a.contact_angle])]
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    try:
        scene, patches, extra = build(a.dx, a.h_over_dx, a.volume, lanes, a.viscosity, a.contact_angle, a.lane_length,
                                      a.hurst, a.rolloff, a.cutoff * 1e-6, a.size_angle,
                                      **({} if a.wall_repulsion is None else {"wall_repulsion": a.wall_repulsion}))
    except ValueError as e:
        raise SystemExit(f"run_rough_gpu: {e}") from None
    params = scene.params
    n = len(lanes)
    sim = Simulation(params, scene.particles, device=a.device)
    dev = wp.get_device(a.device)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"rough_gpu{a.tag}.json"
    rec = {
        "command": command_line(sys.argv[1:] if argv is None else argv, "validation/run_rough_gpu.py"),
        "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
        "dx": a.dx, "h_over_dx": a.h_over_dx, "viscosity": a.viscosity, "density": 1000.0, "options": params.options(),
        "target_surface_tension": 0.0728, "target_contact_angle": a.contact_angle, "t_end": a.t_end,
        "volume_ul": a.volume, "hurst": a.hurst, "rolloff_footprint_radii": a.rolloff, "cutoff_um": a.cutoff,
        "relax_steps": params.relax_steps, "particles": sim.particle_count,
        "lanes": [{"volume_ul": a.volume, "inclination_deg": al, "rms_um": rms * 1e6, "rms_dx": rms / a.dx, "seed": seed,
                   "start_angle": start,
                   "rms_m": patches[k].rms, "rms_slope": patches[k].rms_slope, "area_ratio": patches[k].area_ratio,
                   "wenzel_angle": wenzel_angle(a.contact_angle, patches[k].area_ratio),
                   "count": int((np.asarray(scene.particles.types) == k).sum()), "particle_mass": params.type_mass(k)}
                  for k, (al, rms, seed, start) in enumerate(lanes)],
        **extra, "force_terms": list(FORCE_TERMS), "samples": [],
    }
    sim.run(steps=params.relax_steps)
    snap = sim.snapshot()
    types = np.asarray(snap.types)
    surface = ColumnSurface(np.asarray(snap.positions)[types == n], a.dx, params.domain.size[:2])
    lane_w = extra["lane_width"]
    planes = [surface.mean_in(params.domain.lower[1] + k * lane_w, params.domain.lower[1] + (k + 1) * lane_w)
              for k in range(n)]
    rec["mean_plane_z"] = planes
    snap = sample_lanes(sim, rec, path, a.dx, [0] * n, a.t_end, a.sample, t0, lambda s: surface.under(s.positions))
    final = []
    surface_particles = analysis.free_surface_mask(snap, params)
    for k in range(n):
        sel = np.asarray(snap.types) == k
        entry = {}
        try:  # the apparent static angle against the lane's mean plane (a spherical cap fitted to the free surface)
            cap = analysis.contact_angle_cap_fit(snap, params, wall=planes[k], surface=surface_particles, mask=sel)
            entry.update(cap_angle=float(cap.theta), cap_angle_error=float(cap.error))
        except ValueError as e:
            entry["cap_error"] = str(e)
        entry.update(droplet_angles(snap, params, sel, planes[k]))
        final.append(entry)
    rec["final_angles"] = final
    write_json(path, rec)
    last = rec["samples"][-1]["lanes"]
    for k, (al, rms, seed, start) in enumerate(lanes):
        print(f"lane {k}: {a.volume:g} uL at {al:g} deg, RMS {rms * 1e6:g} um (seed {seed}, r = {rec['lanes'][k]['area_ratio']:.3f}): "
              f"u_bulk {last[k]['u_bulk']:.4g} m/s, angles {final[k]}", flush=True)
    print(f"wrote {path} ({time.time() - t0:.0f} s, {rec['steps_per_s']:.0f} steps/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
