"""What a run, or every run of a sweep, ended with: ``warpsph summarize OUT`` (a table, and a CSV with ``--csv``).

Per run, from its VTKHDF file (:func:`warpsph.output.read_vtkhdf`), over the frames after the relaxation:

- ``t_last`` [s] and ``n_frames``: time of the last frame, and the frames after the relaxation;
- ``u_x`` [m/s]: the liquid's centre-of-mass velocity along +x (down the slope in the incline scenes, where
  gravity's component along the wall points along +x) in the last frame, and ``u_z`` [m/s] normal to the wall;
- ``u_terminal`` [m/s] and ``plateau``: :func:`warpsph.analysis.terminal_velocity` of u_x (the mean of the last
  20 % of the frames, and whether it is flat; needs ``analysis.plateau_samples()`` (14) evenly spaced frames or
  more, else blank with the reason in ``note``);
- ``theta``, ``theta_error`` [degrees]: contact angle by the spherical-cap fit
  (:func:`warpsph.analysis.contact_angle_cap_fit`) in the last frame (on a sliding droplet, a mean over its
  advancing and receding sides);
- ``width``, ``height`` [m]: contact width and height of the liquid (:func:`warpsph.analysis.droplet_geometry`).
- ``nn_dx``: the liquid's median nearest-neighbour distance in the last frame, in dx
  (:func:`warpsph.analysis.nearest_neighbour_distances`, over the particles with a neighbour within h; blank if
  none has one): 1 on the start lattice, about 0.7 for the relaxed liquid
  at h = 3 dx and 0.5 where it gathers in clumps, as it does from h = 4 dx (validation/REPORT.md, "How the
  liquid's particles arrange themselves").

The angle and footprint are those of a droplet on one flat wall below it: they are left blank, with the reason in
``note``, for a run still in its relaxation, with no wall, with walls above the liquid too (an aperture), or whose
liquid spans the periodic box (a film). On a rough wall they are taken against the plane through its highest solid
(said in ``note``). For a sweep folder (``sweep.json``) every run is a row with its options and status; a run that
did not finish gets its status and no measurements. The printed table rounds to 4 digits, the CSV does not.
"""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path

import numpy as np

from . import analysis
from .output.vtkhdf import read_vtkhdf

__all__ = ["COLUMNS", "summarize", "summarize_run", "write_csv"]

COLUMNS = ("t_last", "n_frames", "u_x", "u_z", "u_terminal", "plateau", "theta", "theta_error", "width", "height",
           "nn_dx")


def _run_file(folder: Path) -> Path:
    files = sorted(p for p in folder.glob("*.vtkhdf") if not p.stem.endswith("_walls"))
    if not files:
        raise ValueError(f"{str(folder)!r} holds no VTKHDF file of a run (run with --format hdf5)")
    if len(files) > 1:
        raise ValueError(f"{str(folder)!r} holds several runs' VTKHDF files ({', '.join(p.name for p in files)}); "
                         "give one of them")
    return files[0]


def summarize_run(path: str | os.PathLike) -> dict:
    """The measurements of the module docstring for one run: ``path`` is its VTKHDF file or its folder."""
    path = Path(path)
    run = read_vtkhdf(_run_file(path) if path.is_dir() else path)
    row: dict = {"file": str(run.path), **{c: math.nan for c in COLUMNS}, "plateau": "", "note": ""}
    steps = np.asarray(run.steps)
    keep = [k for k in range(len(run)) if steps[k] >= run.params.relax_steps]
    if not keep:
        row.update(n_frames=0, note=f"still relaxing (no frame at or after step {run.params.relax_steps})")
        return row
    notes = []
    last = run.frame(keep[-1])
    row.update(t_last=float(last.time), n_frames=len(keep))
    u = np.array([analysis.centre_of_mass_velocity(snap, run.params) for snap in run.frames(keep, walls=False)])
    row.update(u_x=float(u[-1, 0]), u_z=float(u[-1, 2]))
    nn = analysis.nearest_neighbour_distances(last, run.params)
    nn = nn[np.isfinite(nn)]  # particles with no neighbour within h (spray, a lone particle) do not count
    row["nn_dx"] = float(np.median(nn)) / run.params.dx if nn.size else math.nan
    need = analysis.plateau_samples()
    if len(keep) >= need:
        try:
            p = analysis.terminal_velocity([float(run.times[k]) for k in keep], u[:, 0])
            row.update(u_terminal=float(p.value), plateau="yes" if p.reached else "no")
        except ValueError as e:  # unevenly spaced frames (a resumed run) can still leave a window short
            notes.append(f"terminal velocity: {e}")
    else:
        notes.append(f"{len(keep)} frames after the relaxation: too few for a plateau ({need})")
    why_not = _not_a_droplet_on_a_wall(last, run.params)
    if why_not:
        notes.append(why_not)
    else:
        if _rough(last, run.params):
            notes.append("rough wall: angle and height against the plane through its highest solid")
        for name, measure in (("contact angle", _angle), ("geometry", _geometry)):
            try:
                row.update(measure(last, run.params))
            except ValueError as e:
                notes.append(f"{name}: {e}")
    row["note"] = "; ".join(notes)
    return row


def _not_a_droplet_on_a_wall(snap, params) -> str:
    """Why the last frame has no droplet on one wall below it ('' if it has one)."""
    types = np.asarray(snap.types)
    fluid = np.isin(types, params.fluid_type_ids)
    solid = ~fluid
    if not solid.any():
        return "no wall: no contact angle or footprint"
    x = np.asarray(snap.positions)
    if (x[solid, 2] > x[fluid, 2].max()).any():
        return "walls above the liquid too (an aperture): no single wall for an angle or footprint"
    d = params.domain
    for axis, name in ((0, "x"), (1, "y")):
        if d.periodic[axis]:
            span = np.ptp(x[fluid][:, axis])
            if span >= d.upper[axis] - d.lower[axis] - 2.0 * params.dx:
                return f"the liquid spans the periodic box along {name} (a film): no droplet angle or footprint"
    return ""


def _rough(snap, params) -> bool:
    """Whether the wall's top solids lie more than one spacing apart in height."""
    solid = ~np.isin(np.asarray(snap.types), params.fluid_type_ids)
    x = np.asarray(snap.positions)[solid]
    cols = np.floor(x[:, :2] / params.dx).astype(np.int64)
    _, inverse = np.unique(cols, axis=0, return_inverse=True)
    top = np.full(inverse.max() + 1, -np.inf)
    np.maximum.at(top, inverse.ravel(), x[:, 2])
    return bool(np.ptp(top) > 1.01 * params.dx)


def _angle(snap, params) -> dict:
    a = analysis.contact_angle_cap_fit(snap, params)
    return {"theta": float(a.theta), "theta_error": float(a.error)}


def _geometry(snap, params) -> dict:
    g = analysis.droplet_geometry(snap, params)
    return {"width": float(g.contact_width), "height": float(g.height)}


def summarize(path: str | os.PathLike) -> list[dict]:
    """One row per run: of a sweep folder (``sweep.json``: each run's options and status first), a run folder or a
    run's VTKHDF file. ValueError names a path that holds none."""
    path = Path(path)
    table = path / "sweep.json"
    if not (path.is_dir() and table.is_file()):
        return [summarize_run(path)]
    rows = []
    for r in _sweep_runs(table):
        row = {"folder": r["folder"], **r["options"], "status": r["status"]}
        if r["status"] == 0:
            try:
                row.update(summarize_run(path / r["folder"]))
            except ValueError as e:
                row["note"] = str(e)
        else:
            row["note"] = r["outcome"]
        rows.append(row)
    return rows


def _sweep_runs(table: Path) -> list[dict]:
    """The ``runs`` of a sweep table, each with the keys ``summarize`` reads; ValueError names the file and what it
    lacks (a damaged table, or one that is not warpsph's)."""
    try:
        runs = json.loads(table.read_text()).get("runs")
    except (ValueError, AttributeError) as e:
        raise ValueError(f"{str(table)!r} is not a sweep table (a JSON object with a list 'runs'): {e}") from None
    if not isinstance(runs, list):
        raise ValueError(f"{str(table)!r} has no list 'runs' of the sweep's runs: not a sweep table of warpsph's")
    need = ("folder", "options", "status", "outcome")
    for k, r in enumerate(runs):
        missing = [key for key in need if not isinstance(r, dict) or key not in r]
        if missing:
            raise ValueError(f"{str(table)!r}: run {k + 1} lacks {', '.join(map(repr, missing))} "
                             f"(each run needs {', '.join(need)})")
        if not isinstance(r["options"], dict):
            raise ValueError(f"{str(table)!r}: run {k + 1}'s 'options' is not an object of option names and values")
    return runs


def _fmt(v, *, full: bool = False) -> str:
    """A cell: blank for nan and None, floats to 4 digits (in full for the CSV)."""
    if isinstance(v, float):
        return "" if math.isnan(v) else (repr(v) if full else f"{v:.4g}")
    return "" if v is None else str(v)


def format_table(rows: list[dict]) -> str:
    """The rows as aligned text columns (every key of any row, ``note`` last)."""
    keys = [k for k in dict.fromkeys(k for r in rows for k in r) if k not in ("note", "file")] + ["note"]
    cells = [[_fmt(r.get(k)) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[j]) for c in cells)) for j, k in enumerate(keys)]
    lines = ["  ".join(k.ljust(w) for k, w in zip(keys, widths)).rstrip()]
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in cells]
    return "\n".join(lines)


def write_csv(rows: list[dict], path: str | os.PathLike) -> None:
    """The rows as CSV (every key of any row; blanks for what a row lacks; numbers in full)."""
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: _fmt(r.get(k), full=True) for k in keys})
