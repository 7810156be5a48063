"""Sliding, critical and prewetted droplets (model.md sec. 9 tests 2, 3, 5) as one ensemble run.

    python validation/run_sliding_gpu.py --device cuda --out validation/data

Every (volume, inclination) pair is its own *lane*: a strip of one flat periodic wall along y,
with its own fluid type whose gravity is rotated by that lane's inclination
(``FluidType.gravity``; the wall stays horizontal, the droplet slides along +x through the
periodic length). Fluid types of different lanes do not interact (s = 0) and stay more than
h apart, so the lanes are independent experiments that share the device: one run of ~10^5
particles per lane would leave a GPU idle. Prewetted lanes (``--prewetted V:ALPHA:LAYERS ...``,
default one: 10 uL at 50 deg on one layer) repeat a droplet on a wall covered by a film of its
own liquid, LAYERS lattice layers thick (test 5); the dry lane of the same volume and
inclination is its twin.

Recorded every ``--sample`` seconds per lane: the mean x velocity of the droplet bulk
(particles more than LAYERS + 1.5 dx above the wall, LAYERS = 0 on a dry lane: the film and the
trailing film are left out), its
centre of mass along x (periodic mean) and the particles left in the first layer far behind;
at the end the advancing/receding angles in the symmetry plane. The liquid is 5x as viscous as
water (mu = 5 mPa s) so that Re stays ~10 (Podgorski et al. 2001 used silicone oils); sigma and
the contact angle are the first-guess targets (the measured values come from the calibration).
``--viscosity`` changes it (a more viscous liquid reaches its terminal velocity sooner, at lower
Re). Written to ``sliding_gpu{--tag}.json`` under ``--out`` after every sample.
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from warpsph import Simulation, analysis, calibration, heightfield
from warpsph.params import FluidType
from warpsph.runner import write_json  # atomic: a file without final_angles is a run stopped before its end
from warpsph.scene import SceneBuilder, cap_radius, inclined_gravity, lattice_domain, water_parameters

VOLUMES_UL = [5.0, 10.0]
INCLINATIONS = [10.0, 20.0, 35.0, 50.0, 70.0]
PREWETTED = ["10:50:1"]  # volume [uL] : inclination [deg] : film layers, one lane each
CONTACT_ANGLE = 90.0
VISCOSITY = 5.0e-3  # [Pa s]


def lane_parameters(base, inclinations, viscosity: float, s_fs=None):
    """``base`` (one liquid, one wall) with one liquid per lane instead: lane k's liquid has its own
    gravity inclined by ``inclinations[k]`` [degrees], s_ff with itself, s_fs with the wall (the
    last type; ``s_fs[k]`` [N] per lane if given, else base's) and no interaction with the other
    lanes' liquids."""
    s_ff = base.interaction[0][0]
    s_fs = [base.interaction[0][1]] * len(inclinations) if s_fs is None else list(s_fs)
    g = math.sqrt(sum(c * c for c in base.gravity))
    fluids = tuple(FluidType(f"lane{k}", viscosity=viscosity, gravity=inclined_gravity(g, a))
                   for k, a in enumerate(inclinations))
    n = len(fluids)
    s = np.zeros((n + 1, n + 1))
    for k in range(n):
        s[k, k] = s_ff
        s[k, n] = s[n, k] = s_fs[k]
    return base.replace(types=fluids + (base.types[1],), interaction=tuple(map(tuple, s)))


def prewetted_lane(spec: str) -> tuple[float, float, int]:
    """``"V:ALPHA:LAYERS"`` -> (volume [uL], inclination [deg], film layers >= 1)."""
    try:
        v, a, n = spec.split(":")
        lane = (float(v), float(a), int(n))
    except ValueError:
        raise argparse.ArgumentTypeError(f"prewetted lane {spec!r}: expected VOLUME_UL:INCLINATION_DEG:LAYERS, e.g. 10:50:1")
    if not (lane[0] > 0 and 0 <= lane[1] <= 90 and lane[2] >= 1):
        raise argparse.ArgumentTypeError(f"prewetted lane {spec!r}: need volume > 0 uL, inclination in 0-90 deg, layers >= 1")
    return lane


def build(dx: float, h_over_dx: float, volumes, inclinations, prewetted=(), viscosity: float = VISCOSITY,
          contact_angle: float = CONTACT_ANGLE, lane_length: float = 4.0, **options):
    """The lane scene: one dry lane per (volume, inclination) and one per ``prewetted`` entry
    (volume [uL], inclination [deg], film layers), on a wall of target ``contact_angle`` [deg]; each lane is
    ``lane_length`` footprint radii of the largest droplet plus 6 h long (periodic). Returns (scene, lanes as
    (V, alpha, layers), droplet centres, extra record fields)."""
    if not (math.isfinite(lane_length) and lane_length >= 4.0):
        raise ValueError(f"lane_length = {lane_length!r}; a lane must be at least 4 footprint radii long")
    lanes = [(v, a, 0) for v in volumes for a in inclinations] + [tuple(p) for p in prewetted]
    h = h_over_dx * dx
    vmax = max(v for v, _, _ in lanes)
    R = cap_radius(vmax * 1e-9, contact_angle)
    foot = R * math.sin(math.radians(contact_angle)) if contact_angle < 90.0 else R
    width = 2.0 * foot + 6.0 * h
    length = lane_length * foot + 6.0 * h
    height = R * (1.0 - math.cos(math.radians(contact_angle)))
    dom = lattice_domain(dx, (0.0, 0.0, -2.0 * h - 2.0 * dx), (length, width * len(lanes), height + max(R, 10.0 * h)),
                         periodic=(True, True, False))
    base = water_parameters(dx, h_over_dx=h_over_dx, contact_angles=contact_angle, gravity=9.81, domain=dom, **options)
    s_ff, s_fs = base.interaction[0][0], base.interaction[0][1]
    params = lane_parameters(base, [a for _, a, _ in lanes], viscosity)
    n = len(lanes)
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True), solid=n)
    lane_w = dom.size[1] / n
    centres = []
    for k, (v, _, layers) in enumerate(lanes):
        if layers:
            b.add_film(layers * dx, region=(0.0, dom.size[0], k * lane_w + 2.0 * h, (k + 1) * lane_w - 2.0 * h), fluid=k)
        xc, yc = foot + 3.0 * h, (k + 0.5) * lane_w
        b.add_droplet(x=xc, y=yc, volume_ul=v, contact_angle=contact_angle, fluid=k)
        centres.append((xc, yc))
    scene = b.build("sliding_lanes", t_end=1.0)
    return scene, lanes, centres, {"s_ff": s_ff, "s_fs": s_fs, "length": dom.size[0], "lane_width": lane_w}


def force_groups(snap, lanes: int, dx: float, wall_z, layer_counts) -> np.ndarray:
    """The groups of ``Simulation.pair_forces_by_group`` for the lane records: 0 the wall (every solid), 1 the bulk of
    each lane (its particles more than (layers + 1.5) dx above the wall plane ``wall_z`` [m], or above the wall surface
    under each particle where ``wall_z`` is an array over the particles; as in ``lane_record``), 2 the rest of
    each lane (its film and the droplet's foot). The lanes' liquids start more than h apart (films 4 h, droplets 6 h),
    so a lane's particles feel only their own lane's (tests/test_validation_lanes.py checks the balance); three groups
    keep the output at 3 x 4 vectors a particle however many lanes there are."""
    types = np.asarray(snap.types)
    z = np.asarray(snap.positions)[:, 2] - wall_z
    group = np.zeros(types.size, dtype=np.int32)
    for k in range(lanes):
        sel = types == k
        group[sel] = np.where(z[sel] > (layer_counts[k] + 1.5) * dx, 1, 2)
    return group


FORCE_TERMS = ("pressure", "viscous", "pairwise", "repulsion")
"""The terms of ``Simulation.pair_forces_by_group``, in its order."""


def lane_forces(forces: np.ndarray, group: np.ndarray, types: np.ndarray, k: int) -> dict:
    """Along the lane (x, down the slope) [N], term by term (``FORCE_TERMS``): the wall's force on lane k's bulk
    (``fx_wall_bulk``), its rest's (film and foot) on the bulk (``fx_rest_bulk``) and the wall's on the rest
    (``fx_wall_rest``). In a steady slide the drive N m g sin(alpha) of the lane's liquid is balanced by the wall's
    forces on bulk and rest; the bulk's own pairs cancel."""
    lane = np.asarray(types) == k
    bulk, rest = lane & (group == 1), lane & (group == 2)
    return {"fx_wall_bulk": forces[bulk, 0, :, 0].sum(axis=0).tolist(),
            "fx_rest_bulk": forces[bulk, 2, :, 0].sum(axis=0).tolist(),
            "fx_wall_rest": forces[rest, 0, :, 0].sum(axis=0).tolist()}


PROFILE_SLICES = 5  # height slices of the droplet body in u_profile


def height_profile(z: np.ndarray, u: np.ndarray, bottom: float, top: float, slices: int = PROFILE_SLICES) -> list:
    """Mean of ``u`` [m/s] over the particles in each of ``slices`` equal slices of height ``z`` [m] from ``bottom``
    to ``top`` (the lowest slice first; NaN where a slice holds none; z at or beyond the ends counts in the end
    slices). A body sliding as one rigid plug has the same speed in every slice; a Newtonian film on a no-slip
    wall, u ~ 2 z H - z^2, has slice means rising from the wall up, top over mean 1.48 with 5 slices from z = 0 to H."""
    if not top > bottom:
        return [math.nan] * slices
    i = np.clip(((z - bottom) / (top - bottom) * slices).astype(int), 0, slices - 1)
    n = np.bincount(i, minlength=slices)
    s = np.bincount(i, weights=u, minlength=slices)
    return [float(s[j] / n[j]) if n[j] else math.nan for j in range(slices)]


def lane_record(snap, params, k, dx, wall_z, layers=0):
    """Lane k's droplet: bulk = its particles more than (layers + 1.5) dx above the wall plane ``wall_z`` [m] (or, an
    array over the particles, above the wall surface under each: a rough wall, ``run_rough_gpu.py``). Also the liquid in
    the contact layer far from the droplet: on a prewetted lane the film (``film_count``, its mean x velocity ``u_film``),
    on a dry lane the trailing film the droplet left (``trail_count``, ``u_trail``; test 4); ``footprint_half_length``:
    the 99.5th percentile of the bulk's |x - x_c| in the band that selects them; the count None where the band holds
    no bulk). The body's flow: ``u_profile``, its mean x velocity in ``PROFILE_SLICES`` height slices from the cut
    to its top (``height_profile``), and ``u_foot``, that of the contact layer under its footprint (below the cut:
    the film it rides on, or on a dry lane its own first layers).

    The *body* (``body_fields``): the largest cluster, joined by links shorter than ``analysis.cluster_link`` (0.6 h;
    1.5 dx before session 36, which split a clumped liquid into interpenetrating parts), of the bulk in the band,
    so that liquid lifted above the cut in patches away from the droplet, splashed off it, or beaded into rims at the
    lane's sides is left out: ``body_count``, ``u_body`` (its mean x velocity: the droplet's middle, without its sides
    beyond the band) and ``body_half_length`` (the largest |x - x_b| of its particles, x_b their centre along x); and
    the far-film test again beyond that length plus 2 h: ``far_{name}_count``, ``u_far_{name}``. The liquid's
    columns along the lane, in the band (``column_profile``: h-wide columns' counts, heights and speeds)."""
    x = np.asarray(snap.positions)
    sel = np.asarray(snap.types) == k
    z = x[sel, 2] - (wall_z[sel] if np.ndim(wall_z) else wall_z)
    cut = (layers + 1.5) * dx  # the bulk cut above the wall plane
    bulk = z > cut
    v = np.asarray(snap.velocities)[sel]
    in_bulk = sel.copy()
    in_bulk[sel] = bulk
    # the lane's middle band, 4 h from its sides (the film ends 2 h from them, and its edges may bead up into rims that
    # reach above the cut all along the lane)
    length, lane_w = params.domain.size[0], params.domain.size[1] / len(params.fluid_type_ids)
    y = x[sel, 1] - params.domain.lower[1]
    band = np.abs(y - (k + 0.5) * lane_w) < 0.5 * lane_w - 4.0 * params.h
    # periodic (circular) mean along x
    com = analysis.centre_of_mass(snap, params, mask=in_bulk) if bulk.any() else np.full(3, math.nan)
    out = {
        "u_bulk": float(v[bulk, 0].mean()) if bulk.any() else math.nan,
        "u_all": float(v[:, 0].mean()),
        "com_x": float(com[0]),
        "bulk_count": int(bulk.sum()),
        "layer_count": int((~bulk).sum()),
        # below the wall plane: liquid that seeped into the wall (the sessile measurements' rule)
        "in_wall_count": calibration.lowest_height_and_seepage(z)[1],
    }
    if bulk.any():
        # the droplet body's shape, to compare wet and dry twins: its height above the wall plane (99.5th percentile of
        # the bulk's heights plus dx/2, so that a few splashed particles do not lift it), and the angle of the spherical
        # cap on the cut plane that has the body's volume V = N / n0 and height H' above that plane:
        # V = pi H' (3 a^2 + H'^2) / 6, theta = 2 atan(H' / a). The film can lift in patches above the cut, so the
        # body's footprint is not measured directly.
        top = float(np.quantile(z[bulk], 0.995) + 0.5 * dx)
        hc = top - cut
        a2 = (6.0 * bulk.sum() / params.number_density0 / (math.pi * hc) - hc * hc) / 3.0 if hc > 0 else math.nan
        angle = math.degrees(2.0 * math.atan2(hc, math.sqrt(a2))) if a2 > 0 else math.nan
        out.update(bulk_height=top, body_cap_angle=angle, u_profile=height_profile(z[bulk], v[bulk, 0], cut, top))
    if bulk.any():
        # the film away from the droplet (on a dry lane: the trailing film it left): lane particles below the bulk
        # cut, in the middle band, and more than 2 h ahead of or behind the bulk in that band (the footprint's half
        # length: the 99.5th percentile of the bulk's |x - x_c| there, so that a few particles splashed above the cut
        # do not stretch it over the lane)
        dxp = (x[sel, 0] - com[0] + 0.5 * length) % length - 0.5 * length
        foot = float(np.quantile(np.abs(dxp[bulk & band]), 0.995)) if (bulk & band).any() else math.nan
        name = "film" if layers else "trail"
        if math.isfinite(foot):
            far = ~bulk & band & (np.abs(dxp) > foot + 2.0 * params.h)
            # the contact layer under the droplet (below the cut, within the footprint): on a prewetted lane the film
            # the droplet rides on, on a dry lane the droplet's own first layers
            under = ~bulk & band & (np.abs(dxp) <= foot)
            out.update({f"{name}_count": int(far.sum()), f"u_{name}": float(v[far, 0].mean()) if far.any() else math.nan,
                        "footprint_half_length": foot,
                        "u_foot": float(v[under, 0].mean()) if under.any() else math.nan})
        else:  # no bulk in the band: the test cannot run
            out.update({f"{name}_count": None, f"u_{name}": math.nan, "footprint_half_length": math.nan,
                        "u_foot": math.nan})
        out.update(body_fields(snap, sel, bulk, band, params, dx, name))
    if sel.any():
        out.update(column_profile(x[sel, 0][band] - params.domain.lower[0], z[band], v[band, 0], length, params.h, dx))
    return out


def column_profile(x, z, u, length, width, dx) -> dict:
    """The liquid along a periodic lane of ``length`` [m] in floor(length / width) equal columns (at least ``width``
    [m] wide): ``column_count``, ``column_top`` (the 90th percentile of the heights ``z`` above the wall [m], in dx;
    None in an empty column) and ``column_u`` (the mean of ``u`` [m/s]; None where empty), for particles at ``x`` [m]
    from the lane's start. What lies far from the droplet, a film of some thickness or nothing, and how fast it goes,
    whatever the bulk cut makes of it."""
    nb = max(1, int(length // width))
    b = np.minimum((np.mod(x, length) / length * nb).astype(int), nb - 1)
    n = np.bincount(b, minlength=nb)
    su = np.bincount(b, weights=u, minlength=nb)
    order = np.lexsort((z, b))  # by column, then height
    start = np.concatenate([[0], np.cumsum(n)[:-1]])
    top = [float(z[order[start[i] + int(0.9 * (n[i] - 1))]] / dx) if n[i] else None for i in range(nb)]
    return {"column_count": n.tolist(), "column_top": [None if t is None else round(t, 3) for t in top],
            "column_u": [float(su[i] / n[i]) if n[i] else None for i in range(nb)]}


def body_fields(snap, sel, bulk, band, params, dx, name) -> dict:
    """``lane_record``'s body and the far film beyond it, for the lane's particles ``sel`` (a mask over ``snap``) with
    its ``bulk`` and middle ``band`` masks (over the lane's particles): the body is the largest cluster of the bulk in
    the band with links < ``analysis.cluster_link(params)`` (``analysis.connected_components``, periodic as the domain
    is); the far film
    (``far_{name}_*``) is the lane's liquid below the cut in the band farther than the body's half length plus 2 h
    from the body's centre of mass along x."""
    x = np.asarray(snap.positions)[sel]
    v = np.asarray(snap.velocities)[sel]
    core = bulk & band
    if not core.any():
        return {"body_count": 0, "u_body": math.nan, "body_half_length": math.nan, f"far_{name}_count": None,
                f"u_far_{name}": math.nan}
    labels = analysis.connected_components(x[core], analysis.cluster_link(params), domain=params.domain)
    body = np.flatnonzero(core)[labels == 0]
    in_body = np.zeros(len(sel), dtype=bool)
    in_body[np.flatnonzero(sel)[body]] = True
    xb = analysis.centre_of_mass(snap, params, mask=in_body)[0]  # periodic along the lane
    length = params.domain.size[0]
    dxp = (x[:, 0] - xb + 0.5 * length) % length - 0.5 * length
    half = float(np.abs(dxp[body]).max())
    far = ~bulk & band & (np.abs(dxp) > half + 2.0 * params.h)
    return {"body_count": int(body.size), "u_body": float(v[body, 0].mean()), "body_half_length": half,
            f"far_{name}_count": int(far.sum()), f"u_far_{name}": float(v[far, 0].mean()) if far.any() else math.nan}


def command_line(argv, script: str = "validation/run_sliding_gpu.py") -> str:
    """The run's command line as recorded, without ``--out`` (a path of the machine that ran it)."""
    args, skip = [], False
    for x in argv:
        if skip or x.startswith("--out="):
            skip = False
            continue
        if x == "--out":
            skip = True
            continue
        args.append(x)
    return shlex.join([script, *args])


def ensemble_arguments(ap: argparse.ArgumentParser, viscosity: float, contact_angle: float, lane_length_help: str) -> None:
    """The options every lane ensemble (this script, ``run_rough_gpu.py``) takes: device, resolution, run length and
    sampling, liquid and wall, wall repulsion, lane length, output."""
    ap.add_argument("--device", default="cuda")
    ap.add_argument("--dx", type=float, default=8.0e-5)
    ap.add_argument("--h-over-dx", type=float, default=4.0)
    ap.add_argument("--t-end", type=float, default=0.030, help="physical time [s] after the relaxation")
    ap.add_argument("--sample", type=float, default=5.0e-4, help="sampling interval [s]")
    ap.add_argument("--viscosity", type=float, default=viscosity, help="liquid viscosity [Pa s]")
    ap.add_argument("--contact-angle", type=float, default=contact_angle,
                    help="target (first-guess) contact angle of the wall and the droplets' start [deg]")
    ap.add_argument("--wall-repulsion", type=float, default=None, metavar="K",
                    help="strength k of the short-range fluid-solid repulsion (Parameters.wall_repulsion; default: the "
                         "scene builders' 0.01; 0 turns it off)")
    ap.add_argument("--lane-length", type=float, default=4.0, help=lane_length_help)
    ap.add_argument("--tag", default="", help="suffix of the output file name")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))


def check_run_length(a: argparse.Namespace, script: str) -> None:
    """--t-end and --sample must be > 0 (else no sample is taken): a clear exit before the run is built."""
    if not (a.t_end > 0.0 and a.sample > 0.0):
        raise SystemExit(f"{script}: --t-end {a.t_end!r} and --sample {a.sample!r} must be > 0 s")


def sample_lanes(sim: Simulation, rec: dict, path: Path, dx: float, layer_counts, t_end: float, sample: float,
                 t0: float, wall):
    """Run from the end of the relaxation to ``t_end`` [s], appending every ``sample`` seconds each lane's record
    (``lane_record`` and ``lane_forces``) to ``rec["samples"]`` and writing ``rec`` to ``path``. ``wall``: the wall
    plane [m], or a callable snapshot -> the wall surface's height under each particle [m] (a rough wall). Returns
    the last snapshot."""
    params = sim.params
    lanes = len(layer_counts)
    t_start = time.time()
    snap = None
    while sim.time < t_end - 1e-12:
        sim.run(t_end=min(t_end, sim.time + sample))
        snap = sim.snapshot()
        wall_z = wall(snap) if callable(wall) else wall
        group = force_groups(snap, lanes, dx, wall_z, layer_counts)
        forces = sim.pair_forces_by_group(group)
        rec["samples"].append({"time": snap.time, "step": snap.step,
                               "lanes": [{**lane_record(snap, params, k, dx, wall_z, layer_counts[k]),
                                          **lane_forces(forces, group, snap.types, k)} for k in range(lanes)]})
        rec["wall_s"] = round(time.time() - t0, 1)
        rec["steps_per_s"] = (snap.step - params.relax_steps) / max(time.time() - t_start, 1e-9)
        write_json(path, rec)
    return snap


def droplet_angles(snap, params, sel: np.ndarray, wall: float) -> dict:
    """A lane's droplet at the end: contact length and width, height, and the advancing and receding angles in the
    symmetry plane against the wall plane ``wall`` [m]; ``error`` names what could not be measured."""
    entry = {}
    try:
        geo = analysis.droplet_geometry(snap, params, mask=sel, wall=wall)
        entry.update(contact_length=geo.contact_length, contact_width=geo.contact_width, height=geo.height)
        d = analysis.advancing_receding_angles(snap, params, mask=sel, wall=wall)
        entry.update(advancing=float(d.advancing), receding=float(d.receding),
                     advancing_error=float(d.advancing_error), receding_error=float(d.receding_error))
    except ValueError as e:
        entry["error"] = str(e)
    return entry


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                                 allow_abbrev=False)
    ensemble_arguments(ap, VISCOSITY, CONTACT_ANGLE, "lane length in footprint radii of the largest droplet, plus 6 h "
                       "(default 4; longer lanes leave room for the far-film test of prewetted lanes)")
    ap.add_argument("--volumes", type=float, nargs="+", default=VOLUMES_UL)
    ap.add_argument("--inclinations", type=float, nargs="+", default=INCLINATIONS)
    ap.add_argument("--prewetted", type=prewetted_lane, nargs="+", default=[prewetted_lane(s) for s in PREWETTED],
                    metavar="V:ALPHA:LAYERS", help="prewetted lanes: volume [uL], inclination [deg], film layers")
    ap.add_argument("--no-prewetted", action="store_true")
    ap.add_argument("--clamp", action="store_true", help="clamp negative pressures (model.md sec. 3 option)")
    a = ap.parse_args(argv)
    check_run_length(a, "run_sliding_gpu")
    wp.config.quiet = True
    wp.init()
    t0 = time.time()
    try:
        scene, lanes, centres, extra = build(a.dx, a.h_over_dx, a.volumes, a.inclinations,
                                             () if a.no_prewetted else a.prewetted, a.viscosity, a.contact_angle,
                                             a.lane_length, **({"clamp_negative_pressure": True} if a.clamp else {}),
                                             **({} if a.wall_repulsion is None else {"wall_repulsion": a.wall_repulsion}))
    except ValueError as e:
        raise SystemExit(f"run_sliding_gpu: {e}") from None
    params = scene.params
    sim = Simulation(params, scene.particles, device=a.device)
    dev = wp.get_device(a.device)
    n_fluid = int(np.isin(scene.particles.types, params.fluid_type_ids).sum())
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"sliding_gpu{a.tag}.json"
    rec = {
        "command": command_line(sys.argv[1:] if argv is None else argv),
        "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
        "dx": a.dx, "h_over_dx": a.h_over_dx, "viscosity": a.viscosity, "density": 1000.0, "clamp_negative_pressure": a.clamp, "options": params.options(),
        "target_surface_tension": 0.0728, "target_contact_angle": a.contact_angle, "t_end": a.t_end,
        "relax_steps": params.relax_steps, "particles": sim.particle_count, "fluid_particles": n_fluid,
        "lanes": [{"volume_ul": v, "inclination_deg": al, "prewetted": bool(layers), "film_layers": layers,
                   "count": int((np.asarray(scene.particles.types) == k).sum()), "particle_mass": params.type_mass(k)}
                  for k, (v, al, layers) in enumerate(lanes)],
        **extra, "force_terms": list(FORCE_TERMS), "samples": [],
    }
    sim.run(steps=params.relax_steps)
    snap = sim.snapshot()
    wall_z = float(np.asarray(snap.positions)[np.asarray(snap.types) == len(lanes), 2].max()) + 0.5 * a.dx
    rec["wall_plane_z"] = wall_z
    snap = sample_lanes(sim, rec, path, a.dx, [x[2] for x in lanes], a.t_end, a.sample, t0, wall_z)
    # prewetted lanes: the film is part of the lane's liquid, so there is no droplet contact line
    final = [{} if rec["lanes"][k]["prewetted"] else droplet_angles(snap, params, np.asarray(snap.types) == k, wall_z)
             for k in range(len(lanes))]
    rec["final_angles"] = final
    write_json(path, rec)
    last = rec["samples"][-1]["lanes"]
    for k, (v, al, layers) in enumerate(lanes):
        print(f"lane {k}: {v:g} uL at {al:g} deg{f' (film of {layers} layers)' if layers else ''}: u_bulk {last[k]['u_bulk']:.4g} m/s, "
              f"angles {final[k]}", flush=True)
    print(f"wrote {path} ({time.time() - t0:.0f} s, {rec['steps_per_s']:.0f} steps/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
