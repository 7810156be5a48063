"""Laplace test at constant temperature (``calibration.measure_laplace_thermal``).

    PYTHONPATH=. python validation/run_laplace_thermal.py --device cpu --h-over-dx 3 --radii 3 4 --mach 0.02

A relaxed droplet at rest is solid-like and its probe pressure is no Laplace pressure
(validation/REPORT.md); here the free droplets of one batch stay under the anneal's Langevin
noise at RMS speed ``--mach`` c per component while P_mech (kinetic part included) is sampled,
so the liquid can flow and <P_mech> = 2 sigma(T) / R. One run per noise speed; each is written to
validation/data/laplace_thermal_{device}_hdx{H}_m{mach}[_s{scale}][_cyl{L}].json (a CalibrationTable: Laplace
points plus the settings in its meta) as soon as it finishes. ``--geometry cylinder``: liquid columns of
radius R across a box periodic along y of length L = ``--column-length`` h, P = sigma / R (a column of
R = 20 h, L = 4 h has 15 % of the particles of a droplet of that radius, and about 3.7 times its sigma error
in the same window: ``calibration.measure_laplace_batch``).
"""

from __future__ import annotations

import argparse
import datetime
import json
import sys
import time
from pathlib import Path

import h5py
import warp as wp

from warpsph.calibration import (LAPLACE_GEOMETRIES, REFERENCE_DX, CalibrationTable, check_column_length,
                                 measure_laplace_thermal)
from warpsph.checkpoint import CheckpointError
from warpsph.scene import WATER_SURFACE_TENSION, water_parameters


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--h-over-dx", type=float, default=3.0)
    ap.add_argument("--radii", type=float, nargs="+", default=[3.0, 4.0], help="droplet radii / h")
    ap.add_argument("--mach", type=float, nargs="+", default=[0.02], help="RMS noise speed per component / c")
    ap.add_argument("--s-ff-scale", type=float, default=1.0,
                    help="s_ff / its first guess for water (the file name gets _s{scale} when it is not 1)")
    ap.add_argument("--geometry", choices=LAPLACE_GEOMETRIES, default="sphere",
                    help="free droplets (P = 2 sigma / R) or liquid columns across a periodic y (P = sigma / R); "
                         "columns go to files named ..._cyl{L}.json")
    ap.add_argument("--column-length", type=float, default=None,
                    help="periodic length of the columns [h] (default 4; at least 3, below 0.8 x 2 pi R)")
    ap.add_argument("--relax-steps", type=int, default=1500)
    ap.add_argument("--equilibrate-steps", type=int, default=3000)
    ap.add_argument("--window-steps", type=int, default=20000)
    ap.add_argument("--sample-every", type=int, default=100)
    ap.add_argument("--block", type=int, default=10, help="samples per block of the error estimate")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data"))
    ap.add_argument("--merge", action="store_true",
                    help="add the points to the file of the same device, h/dx and speed if it is there (its settings must match)")
    ap.add_argument("--checkpoint-dir", default=None,
                    help="keep each run's state and samples here (every 20 samples); a run killed by a time limit "
                         "continues from its file when called again with the same arguments (its wall_s is then the "
                         "run time up to the last save plus the last call's)")
    a = ap.parse_args(argv)
    a.mach = list(dict.fromkeys(a.mach))  # a speed given twice would merge into its own fresh file
    wp.config.quiet = True
    wp.init()
    dev = wp.get_device(a.device)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    # options and c only (c_min depends on s_ff, so on the scale)
    probe = water_parameters(REFERENCE_DX, h_over_dx=a.h_over_dx, sigma=WATER_SURFACE_TENSION * a.s_ff_scale, gravity=0.0)
    scale = f"_s{a.s_ff_scale:g}" if a.s_ff_scale != 1.0 else ""
    if a.geometry == "cylinder":
        a.column_length = 4.0 if a.column_length is None else a.column_length
        try:
            check_column_length(a.column_length, a.radii)
        except ValueError as e:
            raise SystemExit(f"--column-length: {e}") from None
        scale += f"_cyl{a.column_length:g}"
    elif a.column_length is not None:
        raise SystemExit("--column-length needs --geometry cylinder")
    body = {"geometry": "cylinder", "column_length_over_h": a.column_length} if a.geometry == "cylinder" else {}

    def settings(m):
        return {"mach": m, **({"s_ff_scale": a.s_ff_scale} if a.s_ff_scale != 1.0 else {}),
                "anneal_speed": m * probe.sound_speed, "relax_steps": a.relax_steps,
                "equilibrate_steps": a.equilibrate_steps, "window_steps": a.window_steps,
                "sample_every": a.sample_every, "block": a.block, **body}

    # refuse before any run what could not be written (nothing computed is lost, nothing kept is overwritten)
    paths = {m: out / f"laplace_thermal_{dev.alias.split(':')[0]}_hdx{a.h_over_dx:g}_m{m:g}{scale}.json" for m in a.mach}
    for m, path in paths.items():
        if not path.exists():
            continue
        if not a.merge:
            raise SystemExit(f"{path} exists; pass --merge to add these radii to it, or move it away")
        old = CalibrationTable.load(path)
        if old.meta.get("thermal") != settings(m) or old.options != probe.options():
            raise SystemExit(f"{path} holds other settings ({old.meta.get('thermal')}, not {settings(m)}); nothing run")
    for m in a.mach:
        t0 = time.time()
        ckpt = None
        if a.checkpoint_dir is not None:
            Path(a.checkpoint_dir).mkdir(parents=True, exist_ok=True)
            ckpt = Path(a.checkpoint_dir) / f"{paths[m].stem}_R{'_'.join(f'{r:g}' for r in a.radii)}.h5"
            if ckpt.exists():
                try:
                    with h5py.File(ckpt, "r") as f:  # the run time up to its last save
                        done = json.loads(f.attrs["metadata"])["laplace_thermal"]
                    taken, elapsed = len(done["taken"]), float(done.get("elapsed_s", 0.0))
                except (OSError, KeyError, TypeError, ValueError) as e:
                    raise SystemExit(f"{ckpt} is no thermal Laplace checkpoint ({e!r}); move it away to start afresh") from None
                t0 -= elapsed  # wall_s: the run time up to the last save plus this call's
                print(f"found {ckpt}: {taken} samples taken in {elapsed:.0f} s; continuing if it holds this run", flush=True)
        try:
            pts = measure_laplace_thermal(checkpoint=ckpt, radii_over_h=a.radii, mach=m, h_over_dx=a.h_over_dx,
                                          s_ff_scale=a.s_ff_scale, relax_steps=a.relax_steps,
                                          equilibrate_steps=a.equilibrate_steps, window_steps=a.window_steps,
                                          sample_every=a.sample_every, block=a.block, device=dev, **body)
        except CheckpointError as e:
            raise SystemExit(f"{e}\nmove {ckpt} away to start this run afresh (u0 = {m:g} c was not run)") from None
        table = CalibrationTable(h_over_dx=a.h_over_dx, options=probe.options(), laplace=pts, meta={
            "device": str(dev.alias) + (f" ({dev.name})" if dev.is_cuda else ""),
            "thermal": settings(m),
            "dx_m": REFERENCE_DX,
            "created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "wall_s": round(time.time() - t0, 1),
            "run_radii": [[p.radius_over_h for p in pts]],  # R / h of each run merged into the table
        })
        path = paths[m]
        if path.exists() and a.merge:  # settings checked above
            old = CalibrationTable.load(path)
            old.laplace.extend(pts)
            runs = len(old.meta["wall_s"]) if isinstance(old.meta["wall_s"], list) else 1
            devices = old.meta["device"] if isinstance(old.meta["device"], list) else [old.meta["device"]] * runs
            devices.append(table.meta["device"])
            old.meta["device"] = devices[0] if len(set(devices)) == 1 else devices  # one entry per run where they differ
            old.meta["run_radii"] = [*old.meta.get("run_radii", [[p.radius_over_h for p in old.laplace[:len(old.laplace) - len(pts)]]]),
                                     *table.meta["run_radii"]]
            old.meta["wall_s"] = [*(old.meta["wall_s"] if isinstance(old.meta["wall_s"], list) else [old.meta["wall_s"]]),
                                  table.meta["wall_s"]]
            old.meta["created"] = [*(old.meta["created"] if isinstance(old.meta["created"], list) else [old.meta["created"]]),
                                   table.meta["created"]]
            table = old
        table.save(path)
        if ckpt is not None:
            ckpt.unlink()  # its points are kept now
        for p in pts:
            print(f"u0 = {m:g} c, R = {p.radius_over_h:g} h: P = {p.pressure:.4g} +- {p.pressure_error:.2g} Pa, "
                  f"drift {p.pressure_drift:+.2g} Pa, sigma = {p.sigma:.4g} N/m, C = {p.coefficient:.4g}", flush=True)
        print(f"wrote {path} ({time.time() - t0:.0f} s)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
