"""The GPU (full-size) sections of validation/REPORT.md, from validation/data/*gpu*.json.

Used by ``make_report.py``; nothing is simulated here. Each function appends Markdown lines
through ``w`` and returns what it measured, so the bar table can quote the same numbers.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from warpsph import analysis
from warpsph.calibration import AnglePoint, CalibrationTable, reduced_surface_tension
from warpsph.scene import KIRKWOOD_BUFF_COEFFICIENT, SCENE_WALL_REPULSION, first_guess_contact_angle, water_parameters

from run_bulk_shear import pair_cohesion_scale  # noqa: E402 (a sibling script)
from run_film_nusselt import film_speed  # noqa: E402 (a sibling script)
from run_planar_standoff import SETTLE_MS  # noqa: E402 (a sibling script)

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
FIRST_GUESS_C = KIRKWOOD_BUFF_COEFFICIENT / 3.0
G_EARTH = 9.81  # [m/s^2]
WATER_SIGMA = 0.0728  # [N/m], the target the scene builders' first guess aims at


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, name, dpi: int = 120) -> None:
    """Lay out ``fig``, write it to validation/``name`` and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(HERE / name, dpi=dpi)
    plt.close(fig)


def load(tag: str = "") -> dict[float, CalibrationTable]:
    out = {}
    for hdx in (3.0, 4.0, 5.0):
        p = DATA / f"calibration_gpu_hdx{hdx:g}{tag}.json"
        if p.exists():
            out[hdx] = CalibrationTable.load(p)
    return out


def laplace_log_points() -> dict[float, list[dict]]:
    """Laplace points whose JSON did not come back from the GPU host, read from its log lines."""
    import re

    out: dict[float, list[dict]] = {}
    p = DATA / "gpu_logs" / "laplace_call2.log"
    if not p.exists():
        return out
    pat = re.compile(r"h/dx=(\S+) laplace R=(\S+)h s_ff x1: P=(\S+)\+-(\S+) Pa sigma=(\S+) N/m C=(\S+)")
    for line in p.read_text().splitlines():
        m = pat.search(line)
        if m:
            hdx, r, P, e, s, c = (float(v) for v in m.groups())
            out.setdefault(hdx, []).append({"radius_over_h": r, "pressure": P, "pressure_error": e, "sigma": s, "coefficient": c})
    return out


@dataclass
class LaplaceSummary:
    coefficient: dict[float, list[float]] = field(default_factory=dict)

    def mean(self, hdx: float) -> float:
        c = self.coefficient.get(hdx, [])
        return float(np.mean(c)) if c else math.nan


def laplace_section(w, tables: dict[float, CalibrationTable]) -> LaplaceSummary:
    """Laplace points of the GPU tables (and of the log where the JSON is missing) and a plot."""
    plt = _plt()
    logs = laplace_log_points()
    summary = LaplaceSummary()
    w("### Surface tension: Laplace test (GPU, R = 6-14 h)")
    w("")
    w("All radii of one h/dx in one run (`calibration.measure_laplace_batch`): 1500 damped steps, then 600 undamped")
    w("steps sampled 6 times; P_mech = exact pressure-term virial + pair virial + kinetic in a probe of radius R/2;")
    w("sigma = P_mech R / 2, C = sigma / (s_ff n0^2 h^5). s_ff is the first guess for 0.0728 N/m.")
    w("")
    w("| h/dx | R/h | N | probe N | P_mech [Pa] | pressure-term virial [Pa] | pair virial [Pa] | sigma [N/m] | C | source |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    fig, ax = plt.subplots(figsize=(5.8, 4.2))
    for hdx in (3.0, 4.0, 5.0):
        rows = []
        t = tables.get(hdx)
        if t is not None and t.laplace:
            for p in t.laplace:
                rows.append((p.radius_over_h, p.radius, p.pressure, p.pressure_error, p.coefficient))
                w(f"| {hdx:g} | {p.radius_over_h:g} | {p.count} | {p.probe_count} | {p.pressure:.4g} +- {p.pressure_error:.2g} | "
                  f"{p.pressure_virial:.5g} | {p.pair_virial:.5g} | {p.sigma:.4g} | {p.coefficient:.4g} | table |")
        else:
            for p in logs.get(hdx, []):
                R = p["radius_over_h"] * hdx * 1e-4
                rows.append((p["radius_over_h"], R, p["pressure"], p["pressure_error"], p["coefficient"]))
                w(f"| {hdx:g} | {p['radius_over_h']:g} | | | {p['pressure']:.4g} +- {p['pressure_error']:.2g} | | | "
                  f"{p['sigma']:.4g} | {p['coefficient']:.4g} | log line (JSON not returned) |")
        if not rows:
            continue
        summary.coefficient[hdx] = [r[4] for r in rows]
        inv = np.array([1.0 / r[1] for r in rows])
        ax.errorbar(inv * 1e-3, [r[2] for r in rows], yerr=[r[3] for r in rows], marker="o", ls="none", capsize=3,
                    label=f"h/dx = {hdx:g}")
    w("")
    for hdx, cs in summary.coefficient.items():
        w(f"- h/dx = {hdx:g}: C = " + ", ".join(f"{c:.4g}" for c in cs) + f" (R/h ascending); first guess {FIRST_GUESS_C:.4g}, "
          f"Kirkwood-Buff {KIRKWOOD_BUFF_COEFFICIENT}.")
    w("")
    x = np.linspace(0.0, 1.0 / (6 * 3e-4) * 1.1, 20)
    for C, ls in ((FIRST_GUESS_C, ":"), (0.0216, "--")):
        sig = WATER_SIGMA * C / FIRST_GUESS_C
        ax.plot(x * 1e-3, 2.0 * sig * x, ls, color="gray", lw=1, label=f"2 sigma / R, C = {C:.4g} (sigma = {sig:.3g} N/m)")
    ax.set_xlabel("1 / R [1/mm]")
    ax.set_ylabel("probe pressure P_mech [Pa]")
    ax.set_title("Laplace test on the GPU (g = 0, dx = 0.1 mm)")
    ax.legend(fontsize=7)
    save_figure(fig, "laplace_gpu.png")
    w("![Laplace GPU](laplace_gpu.png)")
    w("")
    return summary


SESSILE_TAGS = ("", "_water", "_water_wr", "_water_anneal28", "_water_anneal56", "_water_anneal56lo", "_water_anneal112lo",
                "_water_anneal56lo_R24", "_mu20_anneal56_long", "_mu20_anneal56_long_wet", "_mu20_anneal56_long_wet2",
                "_mu20_anneal56lo_R24")
"""File tags (calibration_gpu_hdx{H}{tag}.json) of the GPU sessile runs, in the report's order. Files of one protocol
(the same viscosity, h/dx and schedule: ``run_key``) are one table in the convergence rows, their ratios pooled; a
later file's ratio replaces an earlier one's (``_wet2``, queued, reruns ``_wet``'s ratios 1.0-1.2 with bracketing
starts)."""


def _sessile_water(t: CalibrationTable, hdx: float):
    from warpsph.params import FluidType
    from warpsph.scene import water_parameters

    mu = t.meta.get("sessile_fluid", {}).get("viscosity", 1e-3)
    return water_parameters(t.meta.get("sessile_dx_m", 1e-4), h_over_dx=hdx, gravity=0.0, fluid=FluidType("water", viscosity=mu))


def anneal_of(t: CalibrationTable, hdx: float) -> str:
    """'T at u' of a sessile table's anneal ('' for none), T in ms from the schedule's steps, u in m/s."""
    sch = t.meta.get("sessile_schedule", {})
    if not sch.get("anneal_steps"):
        return ""
    dt = _sessile_water(t, hdx).nominal_dt()
    return f"{sch['anneal_steps'] * dt * 1e3:.0f} at {sch['anneal_speed']:.2f}"


def anneal_label(t: CalibrationTable, hdx: float) -> str:
    """'annealed T ms at u0 = M c' of a sessile table ('' for none): the same at every h/dx for one protocol."""
    if not anneal_of(t, hdx):
        return ""
    mach = t.meta["sessile_schedule"]["anneal_speed"] / _sessile_water(t, hdx).sound_speed
    return f"annealed {anneal_of(t, hdx).split(' at ')[0]} ms at u0 = {mach:.2g} c"


def sessile_radius_dx(t: CalibrationTable) -> float:
    """Equivalent radius of a sessile table's droplets in spacings (files before it was recorded: 16)."""
    return float(t.meta.get("sessile_sessile_equivalent_radius_dx", 16.0))


def settle_window_ms(t: CalibrationTable, hdx: float) -> tuple[float, float]:
    """(settling, window) of a sessile table's schedule [ms]."""
    sch = t.meta.get("sessile_schedule", {})
    dt = _sessile_water(t, hdx).nominal_dt()
    return sch.get("settle_steps", 0) * dt * 1e3, sch.get("measure_steps", 0) * dt * 1e3


def run_key(t: CalibrationTable, hdx: float) -> tuple:
    """(viscosity, h/dx[, what else sets the run apart]) of a sessile table."""
    mu = t.meta.get("sessile_fluid", {}).get("viscosity", math.nan)
    parts = []
    if t.options.get("wall_repulsion"):
        parts.append(f"wall repulsion k = {t.options['wall_repulsion']:g}")
    if t.options.get("eos_ramp"):
        parts.append("EOS ramped with s")
    if anneal_of(t, hdx):
        parts.append(anneal_label(t, hdx))
    if anneal_of(t, hdx) and sessile_radius_dx(t) != 16.0:  # the annealed protocol's droplets are R = 16 dx unless said
        parts.append(f"R = {sessile_radius_dx(t):g} dx")
    settle, window = settle_window_ms(t, hdx)
    if anneal_of(t, hdx) and (round(settle) != 6 or round(window) != 6):  # and settle 6 ms, then a 6 ms window
        parts.append(f"settled {settle:.0f} ms, window {window:.0f} ms")
    return (mu, hdx, ", ".join(parts)) if parts else (mu, hdx)


@dataclass
class SessileSummary:
    # (viscosity, h/dx) -> {ratio: (theta from the low start, theta from the high start)}
    pairs: dict[tuple[float, float], dict[float, tuple[float, float]]] = field(default_factory=dict)
    # same keys -> ratios left out of ``pairs`` because a droplet lifted off the wall
    lifted: dict[tuple, list[float]] = field(default_factory=dict)
    # same keys -> ratios in ``pairs`` whose two starts both lie below (or both above) the angles they end at: the
    # angle is approached from one side only, so the starts meeting does not establish it
    one_sided: dict[tuple, list[float]] = field(default_factory=dict)

    def convergence(self, viscosity: float, label: str | None = None) -> tuple[float, float, list[float]] | None:
        """(max |mean5 - mean4|, max start spread, ratios) over ratios with 30-150 degree means."""
        key = lambda hdx: (viscosity, hdx) if label is None else (viscosity, hdx, label)
        a, b = self.pairs.get(key(4.0)), self.pairs.get(key(5.0))
        if not a or not b:
            return None
        common = [q for q in sorted(set(a) & set(b)) if 30.0 <= np.mean(a[q]) <= 150.0]
        if not common:
            return None
        d = max(abs(np.mean(b[q]) - np.mean(a[q])) for q in common)
        spread = max(max(abs(a[q][1] - a[q][0]), abs(b[q][1] - b[q][0])) for q in common)
        return d, spread, common


def _one_sided(lo, hi) -> str:
    """"below" or "above" when both starts of a ratio lie on one side of the two angles they end at, else ""."""
    ends = (lo.theta, hi.theta)
    return "below" if hi.initial_angle < min(ends) else "above" if lo.initial_angle > max(ends) else ""


SESSILE_FINDINGS = """Findings on the 20 mPa s rows (written from the table above, as measured; H200, sessions 23-24, 29
and 31; H100, session 26).

- Under the protocol the reduced-size CPU runs chose (`sessile_ringing_cpuA-L`: the 56 ms anneal at 0.13 c, then
  40 ms of settling at 20 mPa s, where the l = 2 swing decays over 26 ms, and a 10 ms window of 10 cap fits), the
  full-size droplets (R = 16 dx) had stopped swinging: no cap-fit window of the 16 droplets of session 23 spans more
  than 3 deg, and none of the 18 of session 24 (ratios 0.5-1.2) more than 0.22 deg.
- Ratio 0.3: 120.4 / 120.6 deg (low / high start) at h/dx 4 and 123.2 / 121.1 at h/dx 5; ratio 0.4: 104.2 / 107.9
  and 104.3 / 105.1. The starts end within 0.2-3.6 deg of each other, and the means of h/dx 4 and 5 are 1.6 and 1.3
  deg apart: both ratios meet the bar's 5 deg. Water's 56 ms tables, measured mid-swing, gave means of 128.7 (h/dx 4) and 133.1
  deg (h/dx 5) at ratio 0.3, with starts 8-12 deg apart. At reduced size (R = 8 dx) the same protocol gave 122.6 / 122.8 (h/dx 4)
  and 122.2 / 122.3 (h/dx 5) at 0.3 and 105.0 / 105.3 at 0.4 (h/dx 4): within 2.6 deg of full size.
- The wetting side (session 24). Ratio 0.5: 88.6 / 93.4 deg at h/dx 4 (starts 4.8 apart, just inside the 5 deg),
  89.3 / 89.3 at h/dx 5; 0.7: 69.9 / 70.1 and 69.7 / 70.2; 0.9: 54.8 / 58.6 and 55.9 / 57.5. The means of h/dx 4
  and 5 are 1.7, 0.0 and 0.0 deg apart. At h/dx 4 alone, session 24 started ratios 1.0-1.2 at 20 and 30 deg
  (the default offsets of -30 / +30 deg from a first guess of 0, clipped at 20), both below the angles they
  ended at (48.8 / 49.8, 43.4 / 44.7, 36.1 / 35.6 deg). Session 26 (`sesswet4b`, H100) started them at 20 and 60
  deg, from both sides, as water's tables did: 48.5 / 52.2 deg at 1.0, 42.8 / 45.1 at 1.1 and 36.2 / 35.5 at 1.2
  (these pairs replace session 24's in the table). The starts end 3.7, 2.3 and 0.7 deg apart, so the angles are
  established at h/dx 4, and the start from above lands within 2.5 deg of session 24's from below (52.2 against
  49.8, 45.1 against 44.7, 35.5 against 35.6). At reduced size (R = 8 dx, 200 um, no bar) the same protocol
  started at 20 and 60 deg ends ratio 1.2 at 31.9 / 30.8 deg at h/dx 4 (`sessile_ringing_cpuM`) and 30.3 / 29.9
  at h/dx 5 (`_cpuN`, session 26), means 1.3 deg apart, and ratio 1.0 at 50.5 / 50.4 at h/dx 4 (`_cpuP`) and
  51.8 / 50.3 at h/dx 5 (`_cpuO`), means 0.6 deg apart.
  The h/dx 5 run of all six ratios stopped at step 41 of its relaxation with a particle out of the box
  (`session24_call2_sesswet5.log`); ratios 0.5-0.9 then ran alone, and 1.0-1.2 alone as `sesswet5b` (starts 20
  and 60 deg): session 26's try was stopped by the call's budget after 533 s on an H100 beside three other runs;
  session 29's, alone on an H200 (436 s), gives 50.0 / 51.4 deg at 1.0, 42.3 / 42.4 at 1.1 and 31.1 / 31.0 at 1.2,
  the starts 1.4, 0.1 and 0.1 deg apart, no particle detached or in the wall, lowest particle 0.20 dx. The means
  are 0.4, 1.6 and 4.8 deg from h/dx 4's (50.7 against 50.4, 42.3 against 43.9, 31.0 against 35.9): inside the
  bar's 5 deg, at 1.2 only just. At reduced size the two resolutions were 1.3 deg apart at 1.2 (31.3 and 30.1):
  there the full-size h/dx 5 angle (31.0) lies on the reduced-size ones, and the full-size h/dx 4 angle (35.9) 4.5
  deg above the reduced-size h/dx 4 one. In a scratch rerun of that scene on this machine's CPU (its log is not kept), the
  same particle id ran away: a rim particle on the second layer of ratio
  1.1's 30-degree start, with one in-layer neighbour (n / n0 = 0.46), was pulled in by the EOS at full strength
  while the s ramp stood at 0.15 %, reached 0.8 c by step 5, was thrown about by the wall repulsion at up to 3.2 c
  (step 9) and was below the wall plane by step 22. Whether a lattice-cut cap has such a particle depends on where
  its centre falls on the lattice. `Parameters.eos_ramp` (the EOS ramped with s, model.md sec. 5) holds a small
  copy of that rim under 0.3 c (0.22 c measured on the CPU) where the plain start blows up (`tests/test_physics.py`);
  the tables above were made without it. Alone, ratios 1.0-1.2 at h/dx 5 passed their first 60 relaxation steps in
  the same kind of CPU rerun, with starts of 20 / 30 and of 20 / 60 deg (largest speeds 0.72 and 0.80 c within the
  first 12 steps, 0.24 c at step 60).
- Against water's 56 ms tables the means agree within 3.6 deg over ratios 0.5-1.0 (h/dx 4: +3.2, +0.1, +0.3 and +3.6
  deg at 0.5, 0.7, 0.9, 1.0, the last from session 26's starts, +2.5 from session 24's; h/dx 5: +2.5, -1.5, -0.5 at
  0.5-0.9) and part at the most wetting ratios: +7.1 deg at 1.1 and +10.2 deg at 1.2 (h/dx 4, session 24's
  starts); at h/dx 5 (session 29) +5.4, +7.1 and +7.5 deg at 1.0, 1.1 and 1.2 (means 50.7, 42.3 and 31.0 against
  water's 45.4, 35.3 and 23.5). Session 26's starts from both sides keep the gap: +7.0 and +10.2 deg at 1.1 and 1.2 (means 43.9 and
  35.9 against water's 36.9 and 25.6). At 1.2
  water's starts (20 and 60 deg) end at 27.4 / 23.8 deg and the 20 mPa s starts (20 and 60) at 36.2 / 35.5: both
  protocols bracket their own angle, and the two angles lie 8-12 deg apart. So the angle a wetting droplet comes
  to rest at depends on the protocol (the two differ in viscosity, settling and window), not only on the ratio,
  by more than the bar's 5 deg; our reading is that the contact line's pinning on the lattice wall (model.md
  sec. 6) leaves it where the protocol's dynamics stopped it. The library's table (`ratio_for_angle`) is still water's.
- Ratio 0.25: 132.9 / 130.0 deg at h/dx 4 (lowest particle 0.40 / 0.41 dx above the wall plane) and 133.7 / 133.4
  at h/dx 5, where the lowest particle sat at 0.46 / 0.52 dx: the high start is past the 0.5 dx by which the
  calibration calls a droplet lifted off (`AnglePoint.LIFT_OFF`, set from droplets in contact at 0.19-0.33
  dx), so the ratio is left out of the bar. Its means would be 2.1 deg apart. At reduced size the h/dx 5
  droplet sat on the same edge (0.46 / 0.50 dx, `_cpuH`). At R = 24 dx (session 29, the 150-degree start alone,
  `sessile_ringing_gpuA` / `_gpuB`) the h/dx 5 droplet sat higher, at 0.60 dx (lifted off by the criterion; cap fit
  132.7 deg), and the h/dx 4 one stayed in contact (0.42 dx) at 135.4 deg, 5.5 deg above its R = 16 dx angle.
  Settled 80-100 ms instead of 40 at reduced size (R = 10 dx, session 30, `_cpuW` / `_cpuY` / `_cpuX`), the h/dx 5
  ring decays and the droplets rest in contact (0.37-0.40 dx) at 131.9 / 132.2 deg from the 90 / 150-degree starts,
  against 132.6 / 132.0 at h/dx 4 (`_cpuZ`, session 31 / `_cpuX`; means 0.3 deg apart). At full size the same
  long settling (R = 16 dx, 100 ms, both starts; session 31, H200, `sessile_ringing_gpuC` / `_gpuD`) does not
  bring the h/dx 5 droplet down: its ring dies (swing of 2 atan(H/a) 0.5-0.8 deg over 80-100 ms) with the lowest
  particle steady at 0.52-0.53 dx, a rest just past the cut, not a swing; cap fits 133.1 / 133.3 deg (0.6 / 0.2
  below the 40 ms table's). h/dx 4 rests in contact (0.38 / 0.45 dx) at 132.7 / 130.1 (within 0.2 of the table's);
  the means are 1.8 deg apart. So at h/dx 5 and dx = 100 um the stand-off at rest grows with the droplet's size:
  0.52-0.53 dx at R = 16 dx, 0.60 at 24 (40 ms); at R = 10 dx and dx = 200 um (CPU) it was 0.37-0.40 (size in
  spacings and spacing both differ there). At h/dx 4 it stays at 0.38-0.45 in all of these.
  In units of h the R = 16 dx stand-offs at rest overlap (0.103 / 0.107 h at h/dx 5, 0.095 / 0.113 h at h/dx 4): the
  cut is 0.5 dx, a smaller fraction of h at h/dx 5 (0.100 h) than at 4 (0.125 h). The cut was set before these runs
  and is left as it is; the bar counts ratio 0.25 at h/dx 5 as off the wall.
  Across the table the lowest particle rises as the ratio falls, alike at both h/dx: 0.20-0.26 dx at 0.5-1.2,
  0.23-0.30 at 0.4, 0.32-0.34 at 0.3, 0.40-0.52 at 0.25 (0.42 / 0.60 at R = 24 dx) and 0.84-1.24 at 0.2. The
  layer of liquid next to the wall stands off it further and further down to 0.25, with no jump, and jumps by
  about a factor 2 between 0.25 and 0.2; the 0.5 dx cut of `AnglePoint.LIFT_OFF` falls inside ratio 0.25's spread
  at h/dx 5, on the continuous part, not in the jump.
  A flat layer with no contact line (planar stand-off runs, session 32, CPU, `planar_standoff_cpuA` / `_cpuB`,
  g = 0, dx = 200 um) rests with its lowest particle at 0.44 / 0.46 dx (h/dx 5 / 4) at 0.3, 0.75 / 0.67 at 0.25
  and 1.02 / 0.88 at 0.2 (lowest layer 0.60 / 0.60, 0.85 / 0.74 and 1.10 / 0.92 dx), and alike at dx = 100 um,
  the full-size droplets' spacing (h/dx 4, 0.25: 0.67, `_cpuG`; GPU, session 33, `_gpuB` / `_gpuA`: lowest particle
  0.46 / 0.46, 0.73 / 0.67 and 1.01 / 0.86 dx at 0.3, 0.25 and 0.2, lowest layer 0.58 / 0.59, 0.81 / 0.73 and
  1.10 / 0.90, h/dx 5's at 0.25 still falling through the window, 0.82 -> 0.79 dx; settled 60 ms, session 34, it
  comes to rest by 50 ms at a lowest layer of 0.71 dx, lowest particle 0.62, and h/dx 4's at 0.75 / 0.65: `_gpuG` /
  `_gpuI`; at 200 um h/dx 5's falls later and slower, to 0.776 / 0.66 by 120 ms and not yet at rest, h/dx 4's holds at
  0.72-0.74 / 0.65: `_cpuQ` / `_cpuR`). So on walls of ratio 0.25 and below liquid at rest stands past the 0.5 dx cut
  with nothing lifting it: there the cut does not tell liquid on the wall from liquid off it. Pressing the layer
  lowers it (h/dx 4, 0.25: lowest particle 0.67 -> 0.49 dx over 0-110 Pa), and the ratio-0.25 droplets rest
  lower still: lowest particle 0.37-0.60 dx at h/dx 5 and 0.38-0.45 at 4, each below the flat layer of its h/dx;
  R = 10 dx droplets through the slabs' schedule keep their whole base 0.1-0.3 dx below it (`_cpuC` / `_cpuH`),
  and R = 16 dx ones at full size keep theirs 0.09-0.17 / 0.12-0.14 dx below it within 10 / 8 dx of the axis
  (`_gpuC` / `_gpuD`: 0.56-0.64 / 0.66-0.69 dx there, the rim rising above it; lowest particle 0.40 / 0.49 dx);
  settled 30-60 ms (`_gpuH` / `_gpuF`, `_gpuK`) their bases lie at 0.606 / 0.653-0.655 dx inside a / 2 (h/dx 5's the
  same at 30 and 60 ms; h/dx 4's run to 30 ms only, up from 0.594 at 10 ms), 0.13-0.14 / 0.06 dx below the flat
  layer at rest of their h/dx, lowest particle 0.42 / 0.48-0.49 dx.
  At h/dx 5 the ratio-0.25 droplets' lowest particle falls with their Laplace pressure as a pressed layer's does
  (0.60, 0.52-0.53 and 0.37-0.42 dx at 2 dx / R_cap = 0.08, 0.12 and 0.20 for R = 24, 16 and 10 dx; the layer 0.75
  -> 0.50 dx over 0-0.2 sigma/dx with the cold sigma, `_cpuI`): the growth of the stand-off with the droplet's size
  goes with the fall of its Laplace pressure. At h/dx 4 the droplets stay at 0.38-0.45 dx over the same pressures.
  At 0.2 the droplets' lowest particle (0.84-1.24 dx at full size, 0.60-1.09 at R = 8-10 dx) lies about at the
  flat layer's. With the flat layer as the reference in place of the cut, ratio 0.25 at h/dx 5 would count as
  on the wall, its full-size means (R = 16 dx, 100 ms) 1.8 deg from h/dx 4's, and the converged range would
  reach 133 deg; at 0.2 the h/dx 5 droplet still balls up (2 atan(H/a) 176-177 deg at R = 10 dx) where h/dx 4's
  does not, so 150 deg is not reached either way. The cut is left as it is, and the bar is read by it.
- Ratio 0.2 hovers at both h/dx (lowest particle 0.84-1.24 dx) at 140-144 deg, as at reduced size at h/dx 4
  (0.62-0.68 dx, 141 deg); at reduced size at h/dx 5 its droplets bounce (`_cpuU`: 140-176 deg, no contact layer
  for 2 ms, 0.83-0.88 dx in the window): at this ratio the wall no longer holds a contact layer.
  Settled 100 ms at R = 10 dx (session 31, the 156.9-degree start alone): at h/dx 4 (`_cpuAB`) the droplet comes to
  rest standing off the wall, lowest particle 0.71-0.74 dx over 40-100 ms, 2 atan(H/a) 140.8 deg (swing 0.9 over
  80-100 ms), cap fit 142.7, and from the 96.9-degree start (`_cpuAC`, 80 ms) at 0.74-0.77 dx, cap fit 142.0; at
  h/dx 5 (`_cpuAA`) it balls up (2 atan(H/a) 176.3-177.1 deg from 20 ms on) and hovers
  at 0.8-1.09 dx. So at ratio 0.2 the two resolutions do not give the same droplet, with long settling or without.
  At h/dx 4 the R = 10 dx droplets' 0.71-0.77 dx is the height a flat layer of liquid rests at on that wall under
  their Laplace pressure (lowest particle 0.70 dx at 110 Pa, 2 dx / R_cap = 0.2 sigma/dx with the cold sigma;
  `planar_standoff_cpuK`): they rest on the wall as liquid on it does, past the cut.
- So the 20 mPa s protocol gives established angles, converged between h/dx 4 and 5, over 31-122 deg (ratios
  0.3-1.2; the largest difference 4.8 deg at 1.2, the rest 1.7 deg or less). The bar's 30-150 deg is not covered:
  above 122 deg the ratios that would give it (0.25 and below) leave the wall at h/dx 5 (0.25 at rest 0.52-0.53 dx
  above it after 100 ms, just past the lift-off cut; 0.2 hovering). A flat layer on those walls rests past the
  cut too (planar stand-off, lowest particle 0.62-0.66 dx at 0.25 after the longest settling), so at 0.25 it is the cut, not the droplet, that leaves it out.
- R = 24 dx at h/dx 4 with the lower anneal (56 ms at 0.066 c, 40 ms of settling; session 31, H200, table
  `_mu20_anneal56lo_R24`): the starts do not meet: 129.3 / 139.4 deg at 0.25 (10.1 apart), 118.4 / 131.0 at 0.3
  (12.6 apart); ratio 0.2 lifted off (lowest particle 1.21 / 0.90 dx). The 0.13 c anneal at R = 16 dx brought the
  starts of 0.25 and 0.3 within 3 deg (h/dx 4): at R = 24 dx the 0.066 c anneal does not erase the start. Its h/dx 5 run
  (sess5r24) was stopped by the call's budget beside it; its checkpoint went back with the machine.
- The h/dx 5 run of it (session 33, H200, `calibration_gpu_hdx5_mu20_anneal56lo_R24`; 535 s, the first 258 beside
  the R = 20 h Laplace run, until the call's budget stopped it, then 361 s alone from its checkpoint; 880 s by its own
  count): there the starts meet, 135.6 / 137.3 deg at 0.25 (1.7 apart) and 123.9 / 126.7 at 0.3 (2.8 apart), where
  h/dx 4's stay 10-13 deg apart. So at R = 24 dx with the 0.066 c anneal the start is erased at h/dx 5 and not at 4,
  and h/dx 4 gives no established angle to compare (its means, 134.4 deg at 0.25 and 124.7 at 0.3, lie 2.1 / 0.6 deg
  from h/dx 5's 136.4 / 125.3, between starts 10-13 deg apart). The 0.25 droplets rest with their lowest particle at
  0.51 / 0.61 dx, past the 0.5 dx cut (the table counts them lifted off) and 0.02-0.12 dx below the lowest particle of
  a flat layer at rest on that wall at h/dx 5 and dx = 100 um (0.62 dx, `planar_standoff_gpuG`; 0.66 at 200 um
  after 120 ms, still falling, `_cpuQ`); ratio 0.2 lifted off (1.46 /
  1.07 dx) and its cap gives no 2 atan(H/a): balled up, as at R = 10 dx."""
"""Findings on the GPU sessile tables at 20 mPa s, written from the table as measured."""

SIGMA_RING = 0.22
"""N/m: sigma of the water parameters at u0 = 0.02 c, h/dx = 4 (the Laplace fit over R = 6-20 h, 0.220 +- 0.0073), for the swing period
the sessile section quotes."""
WINDOW_SWING_DEG = 3.0
"""deg: a sessile droplet whose cap-fit samples in the window span more than this was still moving when measured."""


def window_swings(t: CalibrationTable) -> list[tuple[float, float, float, float] | None]:
    """Per angle point of ``t``: (first, highest, lowest, last) cap-fit sample of its window [deg], read from the
    settling traces (the entries after the relaxation and settling); ``None`` where the window has fewer than two
    samples with a number (lifted-off droplets give none)."""
    tr = t.meta.get("sessile_traces") or []
    sch = t.meta.get("sessile_schedule") or {}
    if not tr or "relax_steps" not in sch:
        return [None] * len(t.angles)
    return trace_window_swings(tr, sch["relax_steps"] + sch.get("settle_steps", 0), len(t.angles))


def trace_window_swings(trace: list[dict], settle_end: int, n: int) -> list[tuple[float, float, float, float] | None]:
    """(first, highest, lowest, last) cap-fit sample [deg] of each of ``n`` droplets over the trace entries after step
    ``settle_end`` (the window); ``None`` where fewer than two of them have a number."""
    win = [e["theta_deg"] for e in trace if e["step"] > settle_end]
    out = []
    for k in range(n):
        v = [x[k] for x in win if x[k] is not None and math.isfinite(x[k])]
        out.append((v[0], max(v), min(v), v[-1]) if len(v) >= 2 else None)
    return out


def sessile_section(w, runs: list[tuple[str, dict[float, CalibrationTable]]]) -> SessileSummary:
    plt = _plt()
    summary = SessileSummary()
    w("### Static contact angles (GPU, R = 4 h, starts from both sides)")
    w("")
    w("One run per h/dx and viscosity (`calibration.measure_contact_angles`): every ratio twice, started 30 degrees")
    w("below and above its Young-Dupre angle (clipped to 20-160), droplets of the volume of a sphere of R = 4 h, 300")
    w("damped steps, 30 ms of physical time to settle, then a 6 ms window with 4 cap-fit samples (g = 0). A static")
    w("angle is established where the two starts end at the same angle.")
    w("")
    w("Annealed runs (anneal column): the relaxation ends with a Langevin anneal of that length (see \"Annealed sessile")
    w("droplets\" below), then 6 ms of settling and the window; droplets of R = 16 dx at every h/dx (R = 24 dx where the")
    w("label says so); ratios >= 1 (first")
    w("guess 0 deg) and the h/dx = 3 run start -30 and +60 deg from the first guess (`run_calibration_gpu.py --start-offsets`).")
    w("")
    w("| mu [Pa s] | wall repulsion k | anneal [ms] at u0 [m/s] | h/dx | s_fs/s_ff | Young-Dupre [deg] | from low start [deg] | from high start [deg] | high - low [deg] | 2 atan(H/a), low / high [deg] | N | detached |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    import textwrap

    ncol = min(4, max(1, len(runs)))
    nrow = -(-max(1, len(runs)) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.6 * ncol, 4.4 * nrow), squeeze=False)
    for ax in axes.flat[len(runs):]:
        ax.set_visible(False)
    for (label, tables), ax in zip(runs, axes.flat):
        q = np.linspace(0.0, 1.25, 200)
        ax.plot(q, [first_guess_contact_angle(v) for v in q], "k--", lw=1, label="Young-Dupre")
        for hdx, t in sorted(tables.items()):
            if not t.angles:
                continue
            mu = t.meta.get("sessile_fluid", {}).get("viscosity", math.nan)
            anneal = anneal_of(t, hdx)
            by = {}
            for a in t.angles:
                by.setdefault(round(a.ratio, 9), []).append(a)
            pairs, side = {}, []
            for r, pts in sorted(by.items()):
                pts = sorted(pts, key=lambda p: p.initial_angle)
                lo, hi = pts[0], pts[-1]
                off = [p for p in (lo, hi) if p.lifted_off]
                one_side = ""
                if off:
                    summary.lifted.setdefault(run_key(t, hdx), []).append(r)
                else:
                    pairs[r] = (lo.theta, hi.theta)
                    one_side = _one_sided(lo, hi)
                    if one_side:
                        side.append(r)
                w(f"| {mu:g} | {t.options.get('wall_repulsion', 0.0):g} | {anneal or '-'} | {hdx:g} | {r:g} | {first_guess_contact_angle(r):.1f} | "
                  f"{lo.theta:.1f} (start {lo.initial_angle:.0f}) | "
                  f"{hi.theta:.1f} (start {hi.initial_angle:.0f}) | {hi.theta - lo.theta:.1f} | "
                  f"{lo.theta_height_radius:.1f} / {hi.theta_height_radius:.1f} | {lo.count} | "
                  f"{lo.detached} / {hi.detached}" + ("; lifted off, lowest particle " + " / ".join(
                      f"{p.lowest_height / p.dx:.2f} dx" for p in (lo, hi)) if off else "")
                  + (f"; both starts {one_side} the angles they end at (approached from one side)" if one_side else "")
                  + " |")
            summary.pairs.setdefault(run_key(t, hdx), {}).update(pairs)
            # a later file of the protocol that runs a ratio again replaces its pair, and its flag with it
            flagged = summary.one_sided.setdefault(run_key(t, hdx), [])
            flagged[:] = [q for q in flagged if q not in pairs] + side
            rs = sorted(pairs)
            lo_t = np.array([pairs[r][0] for r in rs])
            hi_t = np.array([pairs[r][1] for r in rs])
            line = ax.plot(rs, 0.5 * (lo_t + hi_t), marker="o", label=f"h/dx = {hdx:g}, mean of the starts")[0]
            ax.fill_between(rs, lo_t, hi_t, color=line.get_color(), alpha=0.2)
        ax.set_xlabel("s_fs / s_ff [-]")
        ax.set_ylabel("contact angle after settling theta [degrees]")
        ax.set_ylim(0, 180)
        ax.set_title("\n".join(textwrap.wrap(f"Sessile droplets, {label} (band: the two starts)", 60)), fontsize=9)
        ax.legend(fontsize=7)
    w("")
    save_figure(fig, "contact_angle_gpu.png")
    w("![contact angles GPU](contact_angle_gpu.png)")
    w("")
    if SESSILE_FINDINGS:
        w(SESSILE_FINDINGS)
        w("")
    # traces of the settling (2 atan(H/a)), one panel per run and h/dx
    panels = [(label, hdx, t) for label, tables in runs for hdx, t in sorted(tables.items()) if t.meta.get("sessile_traces")]
    if panels:
        ncol = min(5, len(panels))
        nrow = -(-len(panels) // ncol)
        fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol, 4.2 * nrow), squeeze=False)
        for ax in axes.flat[len(panels):]:
            ax.set_visible(False)
        for (label, hdx, t), ax in zip(panels, axes.flat):
            tr = t.meta["sessile_traces"]
            time = np.array([e["time_s"] for e in tr]) * 1e3
            th = np.array([e["theta_deg"] for e in tr], dtype=float)
            for k, a in enumerate(t.angles):
                ax.plot(time, th[:, k], marker=".", lw=1, label=f"{a.ratio:g} from {a.initial_angle:.0f}")
            ax.set_xlabel("t [ms]")
            ax.set_ylabel("2 atan(H/a) [degrees]")
            ax.set_title("\n".join(textwrap.wrap(f"{label}, h/dx = {hdx:g}", 50)), fontsize=8)
            ax.set_ylim(0, 180)
            ax.legend(fontsize=5, ncol=2)
        save_figure(fig, "contact_angle_traces_gpu.png", dpi=110)
        w("Settling traces (2 atan(H/a) every 3 ms; the window's cap fit is in the table):")
        w("")
        w("![traces](contact_angle_traces_gpu.png)")
        w("")
        moving = [(label, hdx, t.angles[k], sw) for label, hdx, t in panels for k, sw in enumerate(window_swings(t))
                  if sw is not None and sw[1] - sw[2] > WINDOW_SWING_DEG]
        if moving:
            ring = sorted({(t.meta.get("sessile_fluid", {}).get("viscosity", math.nan), a.equivalent_radius)
                           for _, _, t in panels for a in t.angles})
            ring = [(mu, R) for mu, R in ring if any(m[2].equivalent_radius == R for m in moving)]
            w(f"Droplets whose cap-fit samples in the window span more than {WINDOW_SWING_DEG:g} deg (first, highest, lowest,")
            w("last sample): the angle was still swinging when it was measured, so the window mean is a point on the swing,")
            w("not the static angle. The l = 2 shape mode of a droplet of radius R decays over rho R^2 / (5 mu) ("
              + "; ".join(f"{1e3 * 1000.0 * R**2 / (5.0 * mu):.0f} ms at mu = {mu:g} Pa s, R = {R * 1e3:.2f} mm"
                          for mu, R in ring if mu > 0)
              + "); a free droplet of that R swings with the period 2 pi sqrt(rho R^3 / (8 sigma)) ("
              + ", ".join(f"{1e3 * 2.0 * math.pi * math.sqrt(1000.0 * R**3 / (8.0 * SIGMA_RING)):.1f} ms"
                          for R in sorted({R for _, R in ring}))
              + f" at sigma = {SIGMA_RING:g} N/m, the Laplace fit at h/dx = 4), longer than the window of the annealed")
            w("runs (6 ms). See \"Ringing after the anneal\" below.")
            w("")
            for label, hdx, a, (first, hi, lo, last) in moving:
                w(f"- {label}, h/dx = {hdx:g}, ratio {a.ratio:g} from {a.initial_angle:.0f} deg: {first:.1f}, {hi:.1f}, "
                  f"{lo:.1f}, {last:.1f} deg")
            w("")
    return summary


@dataclass
class SlidingSummary:
    r2: dict[str, float] = field(default_factory=dict)
    threshold: dict[str, float] = field(default_factory=dict)
    runs: int = 0
    volumes: int = 0
    angles: int = 0
    wet_dry: list[dict] = field(default_factory=list)  # per prewetted lane with a dry twin: V, alpha, layers, end, asymptote
    critical: list[str] = field(default_factory=list)
    k_note: str = ""
    re_max: float = math.nan
    reached: int = 0
    label: str = ""
    k: float = math.nan  # mean of k_verge where every volume is bracketed and every k determined
    k_verge: list[float] = field(default_factory=list)  # k at the verge lane of each bracketed volume (nan: undetermined)
    bracketed: bool = False  # every volume has a pinned lane below a sliding one
    reduced: bool = False  # a reduced-size CPU run: shown, but enters no bar
    tag: str = ""  # the file's: sliding_gpu{tag}.json
    k_fit: tuple[float, float, float] | None = None  # force balance of every pinned droplet: k and its 1-sigma range
    trails: list[str] = field(default_factory=list)  # per dry lane with a trailing-film record (test 4): one line each
    run: dict | None = None  # what the wet-dry overview compares between files: device, dx, h/dx, lane length, ...


PINNED_SPEED = 1.0e-3
"""m/s: a droplet whose U(end), or whose mean speed over the run's last 10 %, is at most this is pinned (critical
droplets, prewetted pairs)."""


def _end_speeds(r: dict) -> str:
    return (f"U(end) = {r['u_end'] * 1e3:.2f} mm/s"
            + (f", {r['u_last'] * 1e3:.2f} mm/s over the last 10 %" if "u_last" in r else ""))


def is_pinned(r: dict) -> bool:
    """A lane's droplet is pinned when U(end) (the mean over the last 20 % of the run) or its mean over the last 10 %
    ("u_last") is at most ``PINNED_SPEED``: one that stops inside the U(end) window is pinned, not sliding."""
    return r["u_end"] <= PINNED_SPEED or r.get("u_last", r["u_end"]) <= PINNED_SPEED


def sliding_runs() -> list[str]:
    """Tags of the sliding ensembles on file: "" (sliding_gpu.json) first, then the others."""
    tags = [p.stem[len("sliding_gpu"):] for p in sorted(DATA.glob("sliding_gpu*.json"))]
    return sorted(tags, key=lambda t: (t != "", t))


def sliding_section(w, sigma: float, tag: str = "") -> SlidingSummary | None:
    """One sliding ensemble (sliding_gpu{tag}.json): lane table and traces, then the Podgorski fit where two or more
    dry lanes slide, the critical droplets unless the run is a study of prewetted pairs, and every prewetted pair."""
    p = DATA / f"sliding_gpu{tag}.json"
    if not p.exists():
        return None
    d = json.loads(p.read_text())
    s = SlidingSummary()
    t = np.array([e["time"] for e in d["samples"]])
    dry_volumes = {lane["volume_ul"] for lane in d["lanes"] if not lane["prewetted"]}
    pairs_only = any(lane["prewetted"] for lane in d["lanes"]) and len(dry_volumes) < 2  # a prewetted study
    s.label = _sliding_label(d, pairs_only, tag)
    s.reduced = d["device"].startswith("cpu")
    s.tag = tag
    _sliding_intro(w, d, tag, sigma, t, s.label)
    rows = _sliding_table(w, d, t, sigma, tag)
    if "final_angles" not in d:  # written after every sample: a run stopped before its end
        w("")
        w(f"This run stopped at {t[-1] * 1e3:.1f} ms" + (f" of {d['t_end'] * 1e3:.0f} ms" if "t_end" in d else "")
          + " (no final angles): its table is shown, and it enters no bar.")
        w("")
        w(f"![sliding traces](sliding_traces_gpu{tag}.png)")
        w("")
        return s
    dry = [r for r in rows if not r["lane"]["prewetted"]]
    moving = [r for r in dry if not is_pinned(r)]
    s.runs = len(moving)
    s.volumes = len({r["lane"]["volume_ul"] for r in moving})
    s.angles = len({r["lane"]["inclination_deg"] for r in moving})
    s.reached = sum(1 for r in moving if r["reached"])
    s.re_max = max((r["re"] for r in moving if math.isfinite(r["re"])), default=math.nan)
    if not pairs_only and len(moving) >= 3:  # a line through two points says nothing
        _podgorski_fit(w, s, moving, d["viscosity"], sigma, tag)
    if not pairs_only:
        _critical_droplets(w, s, dry, d["density"], sigma)
    _wet_dry(w, s, rows, dry, t)
    _trailing_films(w, s, dry, d)
    s.run = {"device": d["device"], "dx": d["dx"], "h_over_dx": d["h_over_dx"], "lane_length": d["length"],
             "t_end": float(t[-1]), "wall_repulsion": (d.get("options") or {}).get("wall_repulsion", 0.0),
             "target": d.get("target_contact_angle", 90.0), "viscosity": d["viscosity"]}
    if pairs_only:
        _pairs_summary(w, s.wet_dry)
    if tag in SLIDING_FINDINGS:
        w("")
        w(SLIDING_FINDINGS[tag])
    w("")
    if s.r2:
        w(f"![Podgorski](podgorski_gpu{tag}.png)")
        w("")
    w(f"![sliding traces](sliding_traces_gpu{tag}.png)")
    w("")
    return s


def _sliding_label(d: dict, pairs_only: bool, tag: str = "") -> str:
    """The ensemble's label: viscosity and what differs from the defaults (clamp, target angle, wall repulsion); a study
    of prewetted pairs also names its data file (there may be several)."""
    label = f"mu = {d['viscosity']:g} Pa s" + (", negative-pressure clamp" if d.get("clamp_negative_pressure") else "")
    theta = d.get("target_contact_angle", 90.0)
    if theta != 90.0:
        label += f", target {theta:g} deg"
    wall_repulsion = (d.get("options") or {}).get("wall_repulsion", 0.0)  # files before the option ran without it
    if wall_repulsion:
        label += f", wall repulsion k = {wall_repulsion:g}"
    if d["device"].startswith("cpu"):
        label += f", CPU reduced size (dx = {d['dx'] * 1e6:.0f} um, h = {d['h_over_dx']:g} dx)"
    return label + (f", prewetted pairs of sliding_gpu{tag}.json" if pairs_only else "")


def _sliding_intro(w, d: dict, tag: str, sigma: float, t: np.ndarray, label: str) -> None:
    mu, rho = d["viscosity"], d["density"]
    clamp = d.get("clamp_negative_pressure", False)
    theta = d.get("target_contact_angle", 90.0)
    w(f"### Sliding, critical and prewetted droplets ({'' if d['device'].startswith('cpu') else 'GPU ensemble, '}{label})")
    w("")
    command = d.get("command", f"validation/run_sliding_gpu.py{' --viscosity %g' % mu if tag else ''}{' --clamp' if clamp else ''}")
    w(f"`{command}`: {len(d['lanes'])} lanes in one run ({d['particles']} particles, {d['fluid_particles']} fluid; "
      f"{d['device']}; {d['wall_s']:.0f} s, {d['steps_per_s']:.0f} steps/s), dx = {d['dx'] * 1e6:.0f} um, h = {d['h_over_dx']:g} dx, "
      f"liquid rho = {rho:g} kg/m^3, mu = {mu:g} Pa s, wall target {theta:g} degrees (s_fs/s_ff = {d['s_fs'] / d['s_ff']:.3g}), "
      f"{t[-1] * 1e3:.0f} ms after a {d['relax_steps']}-step relaxation. U is the mean x velocity of the particles more than")
    w(f"1.5 dx above the wall (above the film plus 1.5 dx on a prewetted lane). Ca = mu U / sigma and Bo = rho g V^(2/3) / sigma use sigma = {sigma:.4g} N/m (the GPU Laplace")
    w("C at h/dx = 4 times the first-guess target 0.0728 N/m over the first-guess C); Re = rho U w / mu with w the contact width."
      + (f" This run is at h = {d['h_over_dx']:g} dx, so its Bo, Ca and Re on that sigma are only indicative."
         if d["device"].startswith("cpu") and d["h_over_dx"] != 4.0 else ""))
    w("`analysis.terminal_velocity` gives the plateau test (last 20 % of the run flat within 2 %) and the asymptote")
    w(f"U_inf of an exponential fit. A droplet is pinned when U(end) or its mean speed over the last 10 % of the run is at most "
      f"{PINNED_SPEED * 1e3:g} mm/s (one that stops inside the U(end) window is pinned), sliding otherwise.")
    w("")


def _sliding_table(w, d: dict, t: np.ndarray, sigma: float, tag: str) -> list[dict]:
    """The lane table and the traces figure; returns one row dict per lane (speeds, fits, counts)."""
    plt = _plt()
    mu, rho = d["viscosity"], d["density"]
    w("| V [uL] | alpha [deg] | film [layers] | Bo sin(alpha) | U(end) [m/s] | U_inf [m/s] | tau [ms] | plateau | Ca(U_inf) | Re | adv / rec [deg] | w [mm] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    rows = []
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    finals = d.get("final_angles", [{}] * len(d["lanes"]))
    for k, lane in enumerate(d["lanes"]):
        rec = [e["lanes"][k] for e in d["samples"]]
        u = np.array([e["u_bulk"] for e in rec])
        bulk = np.array([e["bulk_count"] for e in rec])
        rest = lane["count"] - bulk  # film and the droplet's foot
        u_rest = np.where(rest > 0, (np.array([e["u_all"] for e in rec]) * lane["count"] - u * bulk) / np.maximum(rest, 1), math.nan)
        pl = analysis.terminal_velocity(t, u)
        u_last = float(np.mean(u[t >= t[-1] - 0.1 * (t[-1] - t[0])]))  # the last 10 %: a droplet stopping in the window
        bo = rho * G_EARTH * (lane["volume_ul"] * 1e-9) ** (2.0 / 3.0) / sigma * math.sin(math.radians(lane["inclination_deg"]))
        fa = finals[k]
        width = fa.get("contact_width", math.nan)
        re = rho * max(pl.asymptote, pl.value) * width / mu if math.isfinite(width) else math.nan
        u_film = np.array([e.get("u_film", math.nan) for e in rec])  # recorded on prewetted lanes since session 7
        # the far-film test ran (film_count recorded) and which one: since session 8 a band clear of the lane's sides
        film_seen = max((e["film_count"] for e in rec if e.get("film_count") is not None), default=None)
        film_band = any("footprint_half_length" in e for e in rec)
        # the body's shape (recorded since session 12): height above the wall plane, angle of the cap on the cut plane
        shape = {key: np.array([e.get(key, math.nan) for e in rec]) for key in ("bulk_height", "body_cap_angle")}
        # the body (largest linked cluster of the band's bulk, recorded since session 25) and the far film beyond it
        body = {key: np.array([math.nan if e.get(key) is None else e[key] for e in rec], float) for key in BODY_KEYS}
        # the liquid's columns along the lane (recorded since session 25): first and last sample
        columns = [(e["column_count"], e["column_top"], e["column_u"]) for e in (rec[0], rec[-1]) if "column_top" in e]
        rows.append(dict(lane=lane, u_end=pl.value, u_last=u_last, u_inf=pl.asymptote, tau=pl.tau, reached=pl.reached, bo=bo, fa=fa, re=re,
                         u=u, bulk=bulk, u_rest=u_rest, u_film=u_film, film_seen=film_seen, film_band=film_band, body=body, t=t,
                         columns=columns, half_lane=0.5 * d["length"], **shape))
        ang = f"{fa['advancing']:.1f} / {fa['receding']:.1f}" if "advancing" in fa else "-"
        w(f"| {lane['volume_ul']:g} | {lane['inclination_deg']:g} | {film_layers(lane) or 'no'} | {bo:.3f} | "
          f"{pl.value:.4g} | {pl.asymptote:.4g} | {pl.tau * 1e3:.1f} | {'yes' if pl.reached else 'no'} | "
          f"{mu * pl.asymptote / sigma:.3g} | {_or_dash(re, '{:.3g}')} | {ang} | {_or_dash(width * 1e3, '{:.2f}')} |")
        ax.plot(t * 1e3, u, label=f"{lane['volume_ul']:g} uL, {lane['inclination_deg']:g} deg"
                + (f" film {film_layers(lane)}" if lane["prewetted"] else ""))
        rows[-1]["forces"] = lane_force_fractions(d, k, t)
        # the trailing film (dry lanes, recorded since session 16: run_sliding_gpu.lane_record's trail_count)
        trail = [e.get("trail_count") for e in rec]
        rows[-1]["trail"] = None if all(x is None for x in trail) else np.array([math.nan if x is None else x for x in trail], float)
        rows[-1]["u_trail"] = np.array([e.get("u_trail", math.nan) for e in rec], float)
        com = np.unwrap(np.array([e["com_x"] for e in rec]), period=d["length"])
        rows[-1]["distance"] = float(com[-1] - com[0])  # the bulk's centre of mass, over the recorded samples
        rows[-1]["in_wall"] = np.array([e.get("in_wall_count", 0) for e in rec])
    w("")
    seeped = [r for r in rows if r["in_wall"].any()]
    for r in seeped:
        lane = r["lane"]
        w(f"- Liquid inside the wall (below the wall plane): {lane['volume_ul']:g} uL at {lane['inclination_deg']:g} deg"
          f"{f', film of {film_layers(lane)} layer(s)' if lane['prewetted'] else ''}: {int(r['in_wall'][0])} particles at "
          f"{t[0] * 1e3:.1f} ms, {int(r['in_wall'].max())} at most, {int(r['in_wall'][-1])} at the end (of {lane['count']}).")
    if seeped:
        w("")
    _force_table(w, rows)
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("droplet bulk velocity along the slope U [m/s]")
    ax.set_title("Sliding droplets (one lane each, one run)")
    ax.legend(fontsize=6, ncol=2)
    save_figure(fig, f"sliding_traces_gpu{tag}.png")
    return rows


FORCE_KEYS = ("fx_wall_bulk", "fx_rest_bulk", "fx_wall_rest")
"""The lane records' forces along the lane (run_sliding_gpu.lane_forces): wall on bulk, rest (film and foot) on bulk,
wall on rest; each per term (the file's ``force_terms``: pressure, viscous, pairwise, repulsion)."""


def lane_force_fractions(d: dict, k: int, t: np.ndarray) -> dict | None:
    """Lane k's forces along the lane (``FORCE_KEYS``, per term) at the end of the run, the mean over its last 20 %,
    in units of the lane's drive D = N m g sin(alpha) (N the lane's particles, m theirs: the file's particle_mass,
    else rho dx^3, within 2e-5 of it in these scenes). In a steady slide the wall's forces on bulk and rest add up
    to -1; the rest's on the bulk is what the film and foot pass on. None where the file has no forces or the lane
    no drive (0 deg)."""
    lane = d["lanes"][k]
    rec = [e["lanes"][k] for e in d["samples"]]
    if not all(key in rec[0] for key in FORCE_KEYS):
        return None
    m = lane.get("particle_mass", d["density"] * d["dx"] ** 3)
    drive = lane["count"] * m * G_EARTH * math.sin(math.radians(lane["inclination_deg"]))
    if abs(drive) < 1e-12 * lane["count"] * m * G_EARTH:
        return None
    end = t >= t[-1] - 0.2 * (t[-1] - t[0])
    return {key: np.array([e[key] for e in rec], dtype=float)[end].mean(axis=0) / drive for key in FORCE_KEYS}


def _force_table(w, rows: list[dict]) -> None:
    """The lanes' forces along the lane at the end of the run, in units of their drive (``lane_force_fractions``)."""
    have = [r for r in rows if r.get("forces") is not None]
    if not have:
        return
    w("Forces along the lane at the end of the run (mean over its last 20 %), in units of the lane's drive N m g sin(alpha) "
      "(`Simulation.pair_forces_by_group`; negative: against the motion). The bulk's own pairs cancel; in a steady "
      "slide the wall's forces on bulk and rest add up to -1. \"rest\": the lane's particles below the bulk cut (film and "
      "the droplet's foot).")
    w("")
    w("| V [uL] | alpha [deg] | film [layers] | wall on bulk | of it pressure / viscous / pairwise / repulsion | rest on bulk | "
      "wall on rest | of it pressure / viscous / pairwise / repulsion | wall in all |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    def terms(v):
        return " / ".join(f"{x:+.3f}" for x in v)

    for r in have:
        f, lane = r["forces"], r["lane"]
        w(f"| {lane['volume_ul']:g} | {lane['inclination_deg']:g} | {film_layers(lane) or 'no'} | "
          f"{f['fx_wall_bulk'].sum():+.3f} | {terms(f['fx_wall_bulk'])} | {f['fx_rest_bulk'].sum():+.3f} | "
          f"{f['fx_wall_rest'].sum():+.3f} | {terms(f['fx_wall_rest'])} | "
          f"{f['fx_wall_bulk'].sum() + f['fx_wall_rest'].sum():+.3f} |")
    w("")


def _trailing_films(w, s: SlidingSummary, dry: list[dict], d: dict) -> None:
    """Test 4 on the dry lanes that record it: the liquid a droplet left in the contact layer more than its footprint
    plus 2 h from its bulk (``trail_count``, within the lane's middle band), at the end of the run, as a mass and per
    distance its bulk's centre moved."""
    have = [r for r in dry if r["trail"] is not None]
    if not have:
        return
    w("")
    w("Trailing films (test 4): the lane's liquid left in the contact layer (below the bulk cut) more than the droplet's "
      "footprint plus 2 h from it, in the lane's middle band (`run_sliding_gpu.lane_record`), at the end of the run.")
    w("")
    w("| V [uL] | alpha [deg] | U(end) [m/s] | distance [mm] | trail particles (end) | most | trail mass [ug] | per distance [mg/m] | "
      "trail speed / U(end) |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in have:
        lane = r["lane"]
        m = lane.get("particle_mass", d["density"] * d["dx"] ** 3)
        n_end = r["trail"][-1]
        mass = n_end * m if math.isfinite(n_end) else math.nan
        moved = r["distance"] > 2.0 * d["dx"]
        per = mass / r["distance"] if moved else math.nan
        ratio = _ratio(r["u_trail"][-1], r["u_end"])
        w(f"| {lane['volume_ul']:g} | {lane['inclination_deg']:g} | {r['u_end']:.4g} | {r['distance'] * 1e3:.2f} | "
          f"{_or_dash(n_end, '{:.0f}')} | {_or_dash(float(np.nanmax(r['trail'])), '{:.0f}')} | {_or_dash(mass * 1e9, '{:.3g}')} | "
          f"{_or_dash(per * 1e6, '{:.3g}') if moved else '- (moved < 2 dx)'} | {_or_dash(ratio, '{:.2f}')} |")
        s.trails.append(f"{lane['volume_ul']:g} uL at {lane['inclination_deg']:g} deg: {_or_dash(n_end, '{:.0f}')} trail "
                        f"particles after {r['distance'] * 1e3:.2f} mm")
    w("")


def _or_dash(x: float, fmt: str) -> str:
    return fmt.format(x) if math.isfinite(x) else "-"


def _podgorski_fit(w, s: SlidingSummary, moving: list[dict], mu: float, sigma: float, tag: str) -> None:
    """Ca = mu U / sigma against Bo sin(alpha) over the sliding dry lanes, on the end-of-run speeds and the asymptotes."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.8, 4.2))
    for kind, key, mk in (("U at the end of the run", "u_end", "o"), ("U_inf (exponential fit)", "u_inf", "s")):
        X = np.array([r["bo"] for r in moving])
        Y = np.array([mu * r[key] / sigma for r in moving])
        A = np.polyfit(X, Y, 1)
        r2 = 1.0 - float(((Y - np.polyval(A, X)) ** 2).sum() / ((Y - Y.mean()) ** 2).sum())
        s.r2[kind], s.threshold[kind] = r2, float(-A[1] / A[0])
        line = ax.plot(X, Y, mk, label=f"{kind}: R^2 = {r2:.3f}")[0]
        xx = np.linspace(0.0, X.max() * 1.05, 10)
        ax.plot(xx, np.polyval(A, xx), "--", color=line.get_color(), lw=1,
                label=f"Ca = {A[0]:.3g} (Bo sin alpha - {-A[1] / A[0]:.3g})")
        w(f"- Podgorski fit, {kind}: Ca = {A[0]:.4g} Bo sin(alpha) {A[1]:+.4g} over {len(X)} runs ({s.volumes} volumes, "
          f"{s.angles} inclinations): R^2 = {r2:.4f}, threshold Bo sin(alpha) = {-A[1] / A[0]:.4g}.")
    ax.set_xlabel("Bo sin(alpha) [-]")
    ax.set_ylabel("Ca = mu U / sigma [-]")
    ax.set_title("Podgorski collapse (Ca ~ Bo sin(alpha) - threshold)")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=7)
    save_figure(fig, f"podgorski_gpu{tag}.png")


# written from an ensemble's table when it was measured (the table itself regenerates from the data)
SLIDING_FINDINGS = {"_mu20_crit60": """Findings (written from the table above, as measured; H200, session 8).

- On the 60-degree wall (s_fs/s_ff = 0.75) at 20 mPa s no droplet of 5 or 10 uL slid at 4-14 degrees within
  30 ms: every lane's bulk speed at the end is below 0.4 mm/s. The critical inclination is above 14 degrees
  (Bo sin(alpha) > 0.063 at 5 uL, > 0.099 at 10 uL), so the verge of sliding, where the bar's k is defined,
  was not reached. On the 90-degree wall at 20 mPa s (the ensemble above) 5 uL slid from 20 and 10 uL from 10
  degrees.
- The advancing and receding angles of all twelve lie at 57.5-63.8 degrees; dcos = cos(rec) - cos(adv) is
  -0.07 to +0.07 with errors of 0.014-0.037 per lane, as large as the 0.01-0.05 that the force balance asks at
  k = 1. A pinned droplet's contact line carries its weight, F = k sigma w dcos: the weighted fit over the
  twelve gives 1/k = 0.70 +- 0.20 (k = 1.42, one-sigma range 1.10-1.99; chi^2 = 15 for 11 degrees of
  freedom) with the sigma = 0.111 N/m of these sections, and k = 0.72 with the constant-temperature sigma of
  h/dx = 4 (0.220 N/m). This is a check of the force balance below the verge, not the bar's retention factor.
- What holds the droplets is not resolved. Per lane, dcos exceeds two errors only at 10 uL and 14 degrees
  (0.074 +- 0.024); the twelve together resolve it (1/k 3.5 errors from 0), small as it is, and the
  noise-free liquid also resists slow shear (film flow section). Next: the same lanes at 16-30 degrees (run in
  session 9: the next section).""",
    "_mu20_crit60b": """Findings (written from the table above, as measured; H200, session 9).

- At 16-30 degrees on the same 60-degree wall no lane passed the sliding test (U(end) > 1 mm/s) either. The
  largest U(end) is 0.55 mm/s (5 uL at 30 degrees); every centre of mass moved 11-40 um in 30 ms (about half a
  lattice spacing at most), and the 10 uL lanes at 16 and 20 degrees end moving backwards (U(end) -0.08 and
  -0.15 mm/s). Two lanes did not stop, though: 5 uL at 30 degrees moved at 0.47-0.83 mm/s over the last 14 ms
  (its centre of mass at 0.61 mm/s) and 10 uL at 30 degrees at 0.36-0.39 mm/s, with no decay; a slow creep
  that 30 ms cannot tell from the start of sliding. So by the test the critical Bo sin(alpha) is above 0.129
  (5 uL) and 0.205 (10 uL), where on the 90-degree wall 10 uL slid at 0.071, the lowest value tried there. The
  verge of sliding, and with it the bar's k, is still not bracketed (it is in `_mu20_crit60e`, session 23).
- Angles 55.7-66.2 degrees; dcos = -0.069 to +0.072 with errors of 0.024-0.048 per lane. The 10 uL lanes all have
  dcos > 0 (0.030-0.072), two of them beyond two errors; the 5 uL lanes are within two errors of 0. The
  force-balance fit over these eight gives 1/k = 0.47 +- 0.13 (k = 2.12, one-sigma range 1.65-2.96; chi^2 = 9.5
  for 7 degrees of freedom) with sigma = 0.111 N/m (k = 1.07 with the constant-temperature 0.220 N/m), against
  1/k = 0.70 +- 0.20 at 4-14 degrees: the two agree within one combined error.
- Next: steeper inclinations (40-70 degrees) or larger volumes, to find where a 60-degree droplet slides.
- Session 10 ran 33-70 degrees on an H100; its data files were lost before they were fetched (runs without
  data, above). By the call's printed tail 10 uL slid from 33 degrees (2.9 mm/s) and 5 uL stayed below
  1 mm/s up to 60 degrees and slid at 70 (4.8 mm/s); with no file these do not enter the bar. The same
  lanes ran again in session 23 as `_mu20_crit60e` (its section below).""",
    "_mu20_crit60g": """Findings (written from the tables above, as measured; H100, session 36).

- `_mu20_crit60e`'s eight lanes run again (294 s on an H100; crit60e took 301 s on an H200) to measure their
  advancing and receding angles with the fixed `analysis.advancing_receding_angles` (session 35). Every lane's bulk
  speed is the same as crit60e's in all 60 samples, bit for bit (largest difference 0.0): the H100 and the H200 give
  this run alike, so the pinned and sliding lanes and the critical brackets are crit60e's.
- The angles move: advancing 57.9-63.2 deg and receding 55.7-59.3 (fit errors 0.5-2.0) on the eight lanes, where
  crit60e read 59.0-79.6 and 56.7-67.0. The largest changes are the ones the old split columns made: 10 uL at 70 deg
  advancing 79.6 -> 61.4, 10 uL at 30 deg advancing 69.0 -> 63.2, 5 uL at 60 deg receding 67.0 -> 56.3. The
  hysteresis (advancing minus receding) is -1.1 to 6.5 deg over the lanes, largest on the pinned 10 uL droplet at
  30 deg.
- The bar's k at the verge: 10 uL at 30 deg now has dcos = 0.098 +- 0.023 and k = 1.11 (0.90-1.46 over dcos' 1-sigma
  range), where crit60e's angles gave 0.57; 5 uL at 60 deg has dcos = 0.046 +- 0.027, within 2 sigma of 0, so k is
  undetermined, as in crit60e. So with the fixed angles the bar is still not met: 1.11, below 1.2-1.8, for 10 uL,
  and none for 5 uL.
- The force balance of the four pinned droplets, the check beside the bar: k = 1.92 (1.52-2.62), chi^2 = 6.9 for
  3 degrees of freedom (p = 0.074), against crit60e's 1.85 (1.33-3.01) with chi^2 p = 1.7e-6: with the fixed angles
  the pinned lanes are consistent with one k; the verge droplet's 1/k = 0.90 lies 2.7 of the fit's 1/k errors
  (0.139) above its 0.521.""",
    "_mu20_wet_len8_body2": """Findings (written from the tables above, as measured; H100, session 36).

- `_mu20_wet_len8_body`'s four lanes run again (224 s on an H100; 228 s for the first) with the body taken at
  `analysis.cluster_link` (0.6 h = 2.4 dx) instead of 1.5 dx, after the liquid was found to clump at h/dx 4 ("How
  the liquid's particles arrange themselves"). Speeds, bulk counts and footprints are the same bit for bit in all
  60 samples (largest difference 0.0), so only the body and the far film beyond it change.
- The dry bodies: 16,621 and 16,649 particles at the end (95 % of the bulk in every sample, against 72 % at the
  1.5 dx link), half length 1.60 / 1.62 mm beside the bulk's footprint of 1.56 mm, moving at the bulk's speed
  (u_body 10.30 / 32.11 mm/s, bulk 10.28 / 32.15).
- The wet bodies span the lane from 7-10.5 ms on (the last sample short of it, or with film beyond it, at 6.5 ms
  for 20 deg and 10.0 ms for 50 deg; before that the 50-deg body's half length is 1.6-2.3 mm, with about 5,000-6,000
  far-film particles): 19,498 / 19,538 of 19,955 / 19,979 bulk particles at the end (88-98 % of the bulk over the
  run, against 59-94 % before), half length 7.68 mm, the lane's own. The film "beyond the body" of
  `_mu20_wet_len8_body` (2,989 / 3,053 particles at the end) and its reading that the wet body stands apart from the
  film at full size came from the 1.5 dx link splitting the clumped liquid: at 0.6 h no film lies beyond the body
  at the end, and the body speeds wet / dry over the last 20 % of the run are 0.599 and 0.596, the bulk's ratios
  (0.598, 0.596), not 0.632 and 0.605.
- The final angles of the dry lanes (advancing 90.2 / 92.0, receding 86.9 / 86.0 deg) are the fixed measure's;
  `_mu20_wet_len8_body` read 90.1 / 92.3 and 87.3 / 87.3 on the same droplets: 0.1-0.4 deg apart, but for the
  50-deg receding side (1.3 deg; fit errors 1.5 and 1.3).""",
    "_mu20_crit60e": """Findings (written from the tables above, as measured; H200, session 23).

- The lanes lost in session 10, run again (8 lanes, 301 s). 10 uL: pinned at 30 deg (0.32-0.59 mm/s over each 5 ms
  window from 15 ms; fitted asymptote -0.14 mm/s), sliding from 33 deg (2.0-3.6 mm/s over the same windows, 3.58 mm/s
  at the end), 7.5 and 9.4 mm/s at 60 and 70 deg. 5 uL: pinned at 30, 33 and 60 deg (U(end) 0.15, 0.27, 0.69 mm/s)
  and over the sliding test's 1 mm/s at 70 (U(end) 1.30 mm/s). The 5 uL verge rests on a creep, though: over the
  5 ms windows from 15 ms the 60-degree lane moved at 0.44-0.74 mm/s and the 70-degree one at 1.22-1.82, slowing
  (its fitted asymptote 0.83 mm/s): a factor of 2-3 between them, where the 10 uL pair differs by 3-11 times. Session 10's printed tail
  gave 4.8 mm/s for 5 uL at 70 deg, with the kernels of that session. In a separate 60 ms run (`_mu20_crit60f`,
  session 24) the 5 uL droplet slides at 65-80 deg (the 70-degree lane at 3.2-4.3 mm/s over 20-60 ms).
- Critical Bo sin(alpha): 5 uL in (0.224, 0.243], 10 uL in (0.205, 0.224]. The brackets are adjacent: 10 uL
  slides at 0.2236 (33 deg) where 5 uL is pinned at 0.2240 (60 deg), so the 5 uL value is the higher, by 0 to
  0.038 (up to 17 %). That is consistent with the critical Bo sin(alpha) being the same for both volumes, as
  model.md sec. 9 (test 2) asks, but these brackets do not test it more sharply than that.
- The bar's k at the verge: the steepest pinned 10 uL droplet (30 deg) has advancing / receding 69.0 +- 1.8 /
  56.7 +- 1.2 deg, dcos = 0.19 +- 0.03, so k = rho g V sin(alpha) / (sigma w dcos) = 0.57 (about 0.48-0.69 over
  dcos's one-sigma range) with sigma = 0.111 N/m, or 0.29 with the constant-temperature sigma of h/dx = 4 (0.220
  N/m): below 1.2-1.8 with either. The steepest pinned 5 uL droplet (60 deg) has its receding angle above its
  advancing one (67.0 +- 3.1 / 60.3 +- 1.5 deg): no k. The k bar is not met.
- The force balance over the four pinned droplets gives k = 1.85 (1.33-3.01), but with chi^2 = 29.5 for 3 degrees
  of freedom the lanes do not agree with one k: the 10 uL verge lane's dcos is about three times what that fit
  asks.
- Four sliding runs (2 volumes, 3 inclinations) are too few for the Podgorski bar; none reached its plateau.
  The bodies slide as plugs (the body-flow table: slices 0.91-1.16 U, contact layer 0.78-0.89 U), and no lane
  left a trailing film (0 particles beyond the footprint plus 2 h).""",
    "_mu20_wet60": """Findings (written from the tables above, as measured; H200, session 23).

- The dry twins repeat `_mu20_crit60e` where they overlap: 5 uL pinned at 40 and 60 deg (U(end) 0.63, 0.34 mm/s),
  10 uL sliding at 40 and 60 deg (3.0 and 7.0 mm/s at the end; crit60e's identical 10 uL lane at 60 deg averaged
  7.45 mm/s over 15-30 ms where this one averaged 6.89, an 8 % difference between two runs of the same lane).
- The one-layer film speeds the droplets. 10 uL: at 40 deg 10.7 mm/s at the end against 3.0 (3.54
  times), at 60 deg 11.4 against 7.0 (1.64 times; 1.15 by the asymptotes). Both wet droplets were still
  accelerating at 30 ms (means over 15-20, 20-25 and 25-30 ms 6.1, 7.4, 10.7 mm/s at 40 deg and 6.1, 7.0, 11.6 at
  60, the last samples 12.5 and 14.7) while the dry ones were not (3.4, 3.4, 3.1, last 1.9; 4.9, 8.9, 6.9, last 5.6), so the end ratios are of a run still under way, and the
  40-degree asymptote (12.7, from a 295 ms time constant) is an extrapolation. 5 uL at 60 deg: the wet droplet passes the sliding
  test beside its pinned dry twin (1.46 mm/s at the end, asymptote 1.06), but it is slowing (means over 15-20,
  20-25, 25-30 ms 3.62, 1.53, 1.40 mm/s; its centre of mass at 0.95 mm/s over the last 5 ms), and its bulk loses
  5.4 % of its particles meanwhile, so part of that speed is a change of what the bulk holds: it is not shown to
  stay free. At 40 deg the wet 5 uL droplet moved backwards over 15-25 ms (-0.31 and -0.28 mm/s) and crept at
  1.45 mm/s at the end, with an asymptote of 0.18 mm/s: not shown to slide.
- The wet droplet is not the dry one on a film: it spreads over the film and feeds it. Its bulk loses 1.8-1.9 %
  (10 uL) and 5.3-5.4 % (5 uL) of its particles, its height falls 1.13-1.14 -> 0.97 mm (10 uL) and 0.89 -> 0.70-0.71
  mm (5 uL), and the angle of its cap on the cut plane 47-48 -> 36 deg and 46 -> 29-30 deg; the dry twins keep
  48-51 deg. On the 90-degree wall the wet bulk instead takes film up (+5 to +27 % on the GPU).
- The wall's forces on the wet 10 uL lanes add up to -0.91 of the drive (not in balance: accelerating). Through
  the film and foot its pressure pushes them forward (+0.79 and +0.37 of the drive at 40 and 60 deg) against
  viscous -0.58 / -0.42, pairwise -0.28 / -0.23 and repulsion -0.82 / -0.61; the dry lanes' wall pressure holds
  them back (-0.31 / -0.35).
- So at full size on the partially wetting wall the film speeds both 10 uL droplets at 30 ms, and a 5 uL droplet
  that the dry wall pins passes the sliding test on the film, slowing. At reduced size on this wall (160 um, `_cpuT`, `_cpuX`) the wet lead faded after 20 ms
  and the pair ended at 0.66 at 60 ms. The 10 uL pairs run to 60 ms (`_mu20_wet60_60ms`, session 24, its section
  below) end at 2.51 (40 deg) and 0.70 (60 deg).""",
    "_mu20_crit60f": """Findings (written from the tables above, as measured; H200, session 24).

- The 5 uL verge on the 60-degree wall over 60 ms (4 lanes, 266 s). Every lane slides: U(end) 3.76, 3.27, 3.37 and
  2.24 mm/s at 65, 70, 75 and 80 deg, 0.16-0.21 mm in 60 ms. The motion sticks and slips: over 10 ms windows from
  10 ms the lanes move at 1.97, 1.49, 0.44, 1.72, 4.27 mm/s (65 deg), 1.38-4.26 (70), 2.41-4.53 (75) and 1.23-4.76
  (80); the 65-degree lane nearly stopped over 30-40 ms and went on. The speed does not grow with the inclination
  over this range (Bo sin(alpha) 0.234-0.255, 9 % apart), so the Podgorski fit of these four (R^2 0.71, a negative
  slope) says nothing.
- This is a separate run, not a continuation of `_mu20_crit60e`. Its 70-degree lane moves at 3.2-4.3 mm/s over
  20-60 ms, where crit60e's identical lane had slowed to 1.30 mm/s at 30 ms (asymptote 0.83); the two runs of that
  lane part by 20 ms (3.5 against 1.0 mm/s then, 4.1 against 1.2-1.3 over 20-30 ms). So the 5 uL droplet slides at
  70 deg in one run and creeps in the other. Taken with crit60e's 5 uL lane pinned at 60 deg (0.224) the verge
  would lie in (0.224, 0.234], next to 10 uL's (0.205, 0.224]; but this run's 65-degree lane crept at 0.44 mm/s
  over 30-40 ms, the speed of that "pinned" 60-degree lane (0.44-0.74 mm/s over its 30 ms), so the run-to-run
  spread does not resolve the lower end.
- No lane is pinned, so this run gives no k. The sliding droplets' angles are 60.9-62.7 / 57.2-59.9 deg (advancing /
  receding): a hysteresis of 2.8-4.1 deg. The wall's forces add up to -0.99 to -1.03 of the drive, a balance on
  average; the bodies slide as plugs (slices 0.94-1.05 U, contact layer 0.85-0.91 U) and leave no trailing film.""",
    "_mu20_wet60_60ms": """Findings (written from the tables above, as measured; H200, session 24).

- `_mu20_wet60`'s 10 uL pairs (40 and 60 deg, one layer) run to 60 ms in a run of their own (4 lanes, 356 s). The
  dry droplet at 60 deg slides steadily from 30 ms (7.85, 8.03, 7.97 mm/s over 30-40, 40-50, 50-60 ms); the one at
  40 deg creeps at 1.2-3.7 mm/s over 10 ms windows (U(end) 2.06 mm/s), near its verge (10 uL slides from 33 deg in
  `_mu20_crit60e`).
- At 40 deg the wet droplet is ahead in every 10 ms window (7.00, 4.83, 4.07, 3.40, 5.11 and 5.16 mm/s), though
  not at every sample (0.68-0.77 at 28.6-30.6 ms): U_wet / U_dry = 2.51 at the end (2.00 by the asymptotes). At 60
  deg it is ahead until 31 ms (10.88, 8.66, 13.96 mm/s over the first three windows), behind over 30-40 ms (6.25),
  ahead again over 40-50 ms (8.99 against 8.03) and behind at the end (5.15 over 50-60 ms; 0.70 at the end,
  decelerating, no asymptote); over the whole run it moved further than its twin (0.54 against 0.43 mm).
- The two runs of the same lanes differ by more than the lead: over 20-30 ms the wet droplet at 40 deg moved at 4.07
  mm/s here and at 7.40 and 10.70 mm/s over 20-25 and 25-30 ms in `_mu20_wet60`, and the 30 ms ratios there (3.54, 1.64)
  are not this run's (0.68 and 1.31 at 30 ms). A ratio of one run at one time is not resolved to better than these
  differences.
- The wet droplets keep spreading and feeding the film: bulk -1.7 % (40 deg) and -3.8 % (60 deg), height 1.13-1.14
  -> 0.95 and 0.91 mm, cap angle on the cut plane 47-48 -> 35 and 33 deg; the dry ones keep 50 deg. The wall's
  forces on the wet lanes add up to -1.00 and -1.02 of the drive: the wet droplets at 60 ms are held in balance by
  the wall repulsion (-0.64 and -0.52), the pairwise (-0.32 and -0.18) and the viscous forces (-0.18 and -0.18) on
  the film and foot.
- So at 60 ms on the 60-degree wall the film speeds the droplet whose dry twin creeps near its verge (40 deg, 2.51)
  and ends slower than the one whose dry twin slides steadily (60 deg, 0.70), one pair each.""",
    "_mu20_wet_len8": """Findings (written from the tables above, as measured; H200, session 24).

- `_mu20_wet_film`'s pairs (10 uL at 20 and 50 deg, one layer, 90-degree wall) on lanes 1.78 times as long
  (15.4 mm against 8.6: 8 footprint radii and 6 h against 4 and 6 h; 4 lanes, 109 s). The dry twins repeat the short lanes' speeds (10.29 and 32.23 mm/s at the end against 10.26 and
  32.21); the wet droplets end at 6.15 and 19.20 mm/s (6.30 and 23.36 on the short lanes): U_wet / U_dry = 0.60 and
  0.60. They lead first (up to 1.74 and 1.32 times, until 13.0 and 9.5 ms), as on the short lanes.
- The wet bulk takes up 23 % more particles (+12 % on the short lanes) at 2.0-2.2 % of the drive on average: the
  longer lane holds 1.78 times the film, and taking it up costs too little momentum to explain the lag.
- The far-film test found no film beyond the footprint at the end: the footprint (99.5th percentile of |x - x_c|
  of the bulk) spans 7.0-7.6 mm of the lane's 7.7 mm half length from 6.5 ms, so the longer lane did not give the
  test room. That film particles scattered above the cut set it is our reading; the files hold no per-particle
  positions.""",
    "_mu20_wet_len8_body": """Findings (written from the tables above, as measured; H100, session 26).

- Caveat (session 36): the body here is the largest cluster at a 1.5 dx link, and at h/dx 4 the relaxed liquid
  gathers in clumps whose gaps exceed 1.5 dx ("How the liquid's particles arrange themselves" below: a 1 uL droplet
  fell apart at that link into 610 + 390 interpenetrating clusters). So the body counts and half lengths below may
  be those of a part of the droplet, not the whole; the speeds of such a part need not differ from the droplet's.
  The files hold no per-particle positions to take the body again; `_mu20_wet_len8_body2` (session 36) ran these
  lanes again with `analysis.cluster_link` (0.6 h): there the dry bodies hold 95 % of the bulk, not 72 %, and the
  wet bodies span the lane with no film beyond them, so the wet bodies' half lengths, far-film counts and body
  speeds below are the 1.5 dx link's, not the droplets'.

- `_mu20_wet_len8`'s four lanes run again with the lane record's body (largest linked cluster of the middle band's
  bulk) and columns (h-wide, along the lane), on an H100 beside three other runs (228 s; 109 s alone on the H200).
  Every field the two files share is the same in all 60 samples on all four lanes (speeds, counts, footprints,
  forces; the final angles' fit errors differ in the 13th digit): the H100 and the H200 give this run bit for bit.
  So the speeds and ratios above are `_mu20_wet_len8`'s; what is new is the body and the columns.
- The dry bodies are the droplets: 12,440-12,535 particles, half length 1.44-1.49 mm beside the bulk's footprint
  of 1.54-1.57 mm, moving at 0.995-1.016 U from 1 ms on. No liquid lies beyond them.
- The wet bodies stand apart from the film at full size, where at reduced size (`_cpuY`, `_cpuZ`) the body
  spanned the lane: 11,150-11,800 particles (15,150-15,700 in 4 samples at 0.5-5 ms, where it linked with a
  patch of film), half length 1.45-1.6 mm at 1-2.5 ms, growing to 2.0 mm by 6.5-7 ms, peaking at 4.7 mm (20 deg,
  8 ms) and 3.0 mm (50 deg, 7.5 ms), and 2.4-2.6 mm from 10 ms on, against the bulk's footprint of 7.2-7.6 mm and the lane's
  half length of 7.68 mm. So at full size the far-film test has room: beyond the body's half length plus 2 h lie
  6,190 / 6,060 particles (20 / 50 deg) at 0.5 ms and 2,990 / 3,050 at the end, moving at 0.58 / 0.83 U at the
  end (0.26-0.77 / 0.30-0.88 U from 10 ms on).
- The body moves at 0.94-1.15 U (20 deg) and 0.99-1.13 U (50 deg) from 3.5 ms on, 1.057 and 1.015 U over the last
  20 % of the run. Over that window (the one U_wet / U_dry is taken over) the body speeds wet / dry are 0.632 (20
  deg) and 0.605 (50 deg), against 0.598 and 0.596 by the bulk. Leaving the film out of U raises the ratio by 0.03
  and 0.01 and does not bring the wet droplet near its dry twin's speed.
- The one-layer film is not one layer at full size either, from the first sample on: at 0.5 ms no column of the
  48 is under 1.5 dx (90th-percentile heights from 1.67-1.70 dx; the far half 1.97-2.16 dx). The far half stays
  at 1.7-2.7 dx to 2.5 ms; its highest columns reach 4.4-4.6 dx by 10 ms, and it spans 3.9-6.2 dx from 15 ms on, a sheet over the whole
  lane (no column empty or one layer thick in any sample), moving at 0.59 and 0.88 U at the end (0.52-0.91 U from
  15 ms; between -0.63 and 1.00 U before). The wet body holds 6 % fewer particles than its dry twin's (11,755 /
  11,788 against 12,517 / 12,532), its bulk cut lying a film layer (1 dx) higher.""",
    "_mu20_wet_k0": """Findings (written from the tables above, as measured; H200, session 23).

- `_mu20_wet_film`'s pairs (10 uL at 20 and 50 deg, one layer) without the wall repulsion. The wet droplet ends at
  0.80 (20 deg) and 0.94 (50 deg) of its dry twin (asymptotes 0.78, 1.00), against 0.61-0.70 and 0.71-0.73 with the
  repulsion (`_mu20_wet`, `_mu20_wet_film`). It leads by at most 1.07 times, until 4 ms, at 20 deg and by 1.10
  times, until 24 ms, at 50 deg. The dry twins are
  faster too without it (12.6 and 37.1 mm/s at the end against 10.3-10.4 and 32.2-32.7), the wet ones more so
  (10.1 and 35.0 against 6.3-7.3 and 23.4). So the repulsion deepens the wet droplets' lag but does not make it: on
  the 90-degree wall the wet droplet ends slower with it and without it.
- Liquid sinks into the wall without the repulsion: 536 and 552 particles below the wall plane at 0.5 ms (13-14 %
  of the 4006 film particles), 489 and 473 at the end. At reduced size (200 um, h = 4 dx, `_cpuK`) 374 of 1229 (30 %)
  did.
- The bulk takes film up (+7.6 and +9.3 %; dry +0.9 %), taking 0.2-0.5 % of the drive on average. The dry bodies are
  plugs on a contact layer at 0.97 U; the wet ones shear a little at the bottom (lowest slice 0.87-0.88 U, contact
  layer 0.74 U), the largest Newtonian stress of the body-flow table's full-size rows (0.14 Pa at 50 deg), still under 2 % of the
  8.4 Pa driving stress.""",
    "_mu20_wet_film2": """Findings (written from the table above, as measured; H200, session 9).

- The same four lanes as `sliding_gpu_mu20_wet_film.json`, rerun with the band-based far-film test: every lane's
  bulk speed in all 60 samples is bit for bit the earlier run's (same code path, same card type), so the speed
  ratios above are the earlier ones.
- The far film was measured only at the start: at 0.5 ms 1383 / 1476 film particles (20 / 50 degrees) lay more
  than 2 h ahead of or behind the droplet, moving at -1.2 / -2.1 mm/s (against a bulk at 2.3 / 4.3 mm/s). The
  bulk's footprint (99.5th percentile of |x - x_c| in the band) then grew from 2.3-2.4 mm to 3.7 mm by 2.5 ms and
  4.0-4.2 mm by 4 ms, and the test's region (beyond the footprint plus 2 h) is empty once the footprint passes
  the lane's half length of 4.32 mm less 2 h, 3.68 mm: from 2.5-3 ms the test has nowhere to look. That says
  little about the film itself: 0.5 % of the band's bulk particles (tens of them) far from the droplet set
  that percentile, and the bulk gained only about 830 of the 4006 film particles by 3 ms (about 1950 by 30 ms),
  so most of the film still lay below the cut. A far-film speed needs a longer lane (or a footprint that
  ignores scattered particles above the cut).""",
    "_cpuA": """Findings (written from the table above, as measured; this machine's CPU, session 12; reduced size, no bar).

- On the 90-degree wall the dry droplet glides with little hysteresis (advancing / receding 91.0 / 86.3 deg at
  the end). Both wet droplets are faster for the first 3-5.5 ms and slower from then on: 0.82 (one layer) and
  0.59 (three layers) times the dry speed at 30 ms, as in the full-size GPU pairs on the 90-degree wall (0.29-0.98).
- The wet bodies flatten while the dry one keeps its shape: body height 1.53 -> 1.32 mm (one layer) and
  1.53 -> 1.27 mm (three layers) against 1.58 -> 1.55 mm dry, and the angle of the cap with the body's volume and
  height falls by 26 and 20 deg (63 -> 37 and 44 -> 24) against 1 deg dry. (That angle is not a contact angle:
  it depends on where the cut plane lies, one film thickness higher on a wet lane, so only its change compares;
  the one-layer body also gains half its particles, some perhaps film lifted above the cut.) The droplet spreads
  over the film of its own liquid. The same pairs at rest (`_cpuC`, 0 deg) flatten just as far (1.31 and
  1.28 mm): the spreading is the film's, not the sliding's.
- The slower wet droplets are the flatter ones. That the spreading is what slows them (a thinner body over a
  larger footprint dissipates more for the same speed) is the reading these numbers suggest, not a measurement:
  the viscous dissipation was not computed. The GPU pairs of `_mu20_wet_len8` record the same shape fields at
  full size.""",
    "_cpuB": """Findings (written from the table above, as measured; this machine's CPU, session 12; reduced size, no bar).

- On the 60-degree wall the dry 10 uL droplet at 50 deg is pinned (U(end) 0.14 mm/s; advancing / receding 63.2 /
  59.0 deg). Its wet twin still moves at 30 ms but is slowing: from 10.5 ms its speed averages 3.1 mm/s (the dry
  one's 0.16), swings between 0.68 and 6.8 mm/s, and falls steadily over its last 10 samples, 2.7 -> 0.68 mm/s;
  its fitted asymptote is negative. Its body's centre moves 83 um from 10.5 to 30 ms (the dry one's -3 um), but
  the bulk loses particles to the film meanwhile (367 -> 266), so part of that is a change of what the bulk holds.
- The wet body flattens (height 1.07 -> 0.82 mm, cap angle 35 -> 18 deg; dry 1.10 -> 1.12 mm, 40 -> 42 deg).
- Whether the film frees a droplet that the dry wall pins is not established by this run: the wet droplet had
  not stopped by its end, and it was stopping. The same run carried on to 60 ms (`_cpuD`) shows it stop.
  `_mu20_wet60` (session 23, its section below) is the full-size run of both volumes on this wall.""",
    "_cpuD": """Findings (written from the table above, as measured; this machine's CPU, session 12; reduced size, no bar).

- `_cpuB` run on to 60 ms (every sample up to 29.6 ms is bit for bit `_cpuB`'s; its last sample stopped at 30 ms).
- The wet droplet stops: its speed averages 3.2, 3.0 and 1.3 mm/s over 10.5-30, 30-45 and 45-60 ms, and its last
  10 samples lie within -0.35 to 0.66 mm/s; its centre moves 83, 48 and 11 um over those windows. The dry one
  stays pinned (0.16, 0.17 and 0.01 mm/s; -3, 5 and 1 um).
- Its U(end), the mean over the last 20 % of the run (48-60 ms), is 1.30 mm/s and the fit's asymptote 1.38 mm/s,
  both just above the 1 mm/s limit: the stop falls inside that window. The report's rule (since session 13) also
  asks the mean over the last 10 %, 0.45 mm/s here, so it reads the wet droplet as pinned too (before, it read it
  as sliding, with U_wet / U_dry > 1 without bound). A film of one layer delays the pinning on the 60-degree wall
  by some tens of ms at this size but does not prevent it. (This run enters no bar.) The wet body ends flatter
  (0.81 mm, cap angle 18 deg) than its dry twin (1.12 mm, 42 deg).""",
    "_cpuC": """Findings (written from the table above, as measured; this machine's CPU, session 12; reduced size, no bar).

- The pairs of `_cpuA` with nothing driving them along the wall (gravity normal to it). The dry droplet keeps its
  shape (body height 1.58 -> 1.54 mm, cap angle 71 -> 70 deg; it rocks along x at up to 9 mm/s, so its speeds are
  not a drift). Both wet droplets flatten to a body height of 1.31 mm (one layer) and 1.28 mm (three layers), their
  cap angles falling 63 -> 38 and 44 -> 25 deg, within 0.05 mm and 2 deg of the sliding wet droplets of `_cpuA` at
  30 ms.
- So the film flattens the droplet whether or not it slides.""",
    "_cpuE": """Findings (written from the table above, as measured; this machine's CPU, session 12; reduced size, no bar).

- The pair of `_cpuB` at 70 deg. At this size the dry droplet is pinned even there (U(end) 0.90 mm/s; from
  10.5 ms its speed averages 1.1 mm/s and its centre moves 20 um; advancing / receding 63.1 / 56.3 deg).
- The wet one keeps moving: from 10.5 ms its speed averages 5.6 mm/s (1.1-10.9 mm/s, no steady fall: 5.1 -> 1.9
  -> 3.4 mm/s over the last 10 samples) and its centre moves 171 um, while its bulk loses particles to the film
  (367 -> 270). Its body flattens as on the other walls (1.07 -> 0.82 mm, cap angle 35 -> 18 deg; dry 1.10 ->
  1.11 mm, 40 -> 42 deg).
- The report's rule gives no ratio here: the exponential fit, pulled down by the start's transient (both droplets
  peak at 22-23 mm/s at 3-4.5 ms), has a negative asymptote. Read from the traces, the wet droplet creeps at a few
  mm/s beside a pinned twin; a run long enough for a plateau would show whether it stays on.""",
    "_cpuF": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuA`'s dry and one-layer lanes as a pair of their own (two lanes, so not bit for bit `_cpuA`): the wet droplet
  ends at 0.80 of the dry one's speed (42.3 against 52.7 mm/s; `_cpuA` 0.82), and flattens as there.
- Where the resistance comes from, summed over bulk and rest (units of each lane's drive N m g sin(alpha); the wet
  lane's N counts its film, 2225 particles against the dry lane's 1250): dry, viscous -0.59, pressure -0.21, pairwise
  -0.13, wall repulsion -0.07 (in all -1.00: a steady slide); wet, viscous -0.54, pairwise -0.12, repulsion -0.29,
  pressure -0.02 (in all -0.97). The wall never reaches the wet bulk (it lies more than h above the wall): all of
  the wet lane's resistance acts on its film and foot.
- The wall repulsion (k = 0.01, acting within dx of a wall particle, where the film lies) carries 0.29 of the wet
  lane's drive against 0.07 of the dry one's. `_cpuH` is this pair without it.
- Per unit bulk speed, the viscous drag of the wall in newtons is 2.0 times the dry lane's on the wet lane, whose
  drive is 1.78 times the dry lane's (its film weighs 0.78 times the droplet): the film, moving at 0.90 U at the end,
  spreads the wall's viscous drag over the whole lane.""",
    "_cpuG": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuE` rerun with the forces recorded: every speed and shape in the tables is `_cpuE`'s bit for bit (same
  lanes, same code path; the force pass only reads the state).
- The pinned dry droplet is held by the wall's pressure (-0.78 of its drive) and the wall repulsion (-0.24); the
  viscous and pairwise terms are -0.01 each (in all -1.05). The wet droplet, creeping at a few mm/s, is held back
  through its film by the pairwise term (-0.57) and the repulsion (-0.41); viscous -0.03, pressure -0.02.
- So on this wall the resistance is almost all static (the fluid held in the wall lattice's hollows by pressure,
  pairwise attraction and repulsion), not viscous. `_cpuI` is this pair without the repulsion.""",
    "_cpuH": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuF` without the wall repulsion (`--wall-repulsion 0`; the seepage into the wall that it prevents was seen at
  h >= 4 dx, and whether liquid entered the wall here was not recorded): the dry droplet slides as with it (52.8 against 52.7 mm/s), the wet one faster (50.1 against 42.3 mm/s), so
  U_wet / U_dry at the end rises from 0.80 to 0.95. The wet droplet leads its twin until 21.6 ms (with the repulsion
  until 6.5 ms). It flattens as with the repulsion (1.53 -> 1.35 mm, cap angle 62 -> 42 deg).
- Resistance without the repulsion: dry, viscous -0.60, pressure -0.22, pairwise -0.11 (in all -0.93, still
  accelerating); wet, viscous -0.67, pairwise -0.17, pressure -0.03 (in all -0.87). Per unit bulk speed the wall's
  viscous drag in newtons is 2.1 times the dry lane's on the wet lane, against a drive 1.78 times: the mobile film
  (0.90 U at the end) still leaves the wet droplet slower, by less.
- The repulsion's share of `_cpuF`'s wet resistance (0.29 of the drive) is thus a cost of that option, and the
  GPU pairs that ran with it (`_mu20_wet`, `_mu20_wet_film`) carry it; the GPU pair without it (mu = 0.02 Pa s,
  one layer, 50 deg) ended at 0.94.""",
    "_cpuI": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuG` without the wall repulsion. The dry droplet, pinned with the repulsion (0.90 mm/s), slides without it:
  U(end) 6.2 mm/s (from 10.5 ms 5.1 mm/s on average). The wet one moves at 5.9 mm/s at the end (10.4 on average from
  10.5 ms, slowing: it led its twin until 25 ms), so U_wet / U_dry at the end is 0.95, as on the 90-degree wall.
- Resistance: dry, pressure -0.60, pairwise -0.38, viscous -0.07; wet, pairwise -0.63, pressure -0.29, viscous -0.11
  (in all -1.05 and -1.04: both slowing). As with the repulsion, the 60-degree wall resists mostly through the
  static terms.
- At this size, on both walls, the repulsion option is what pins the dry droplet here and what widens the gap of
  the wet one; without it the prewetted ratio is 0.95, still below 1.""",
    "_cpuJ": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuF` at h = 4 dx (same dx = 200 um, wall repulsion k = 0.01): here the wet droplet is the faster one. It
  leads its dry twin from about 5 ms on, by 1.17-1.28 times, and ends at 1.18 times its speed (77.9 against
  65.7 mm/s; 1.16 by the asymptotes), the ratio falling slowly from its 1.29 at 10 ms; neither droplet has reached a
  plateau. At h = 3 dx the same pair ended at 0.80 (`_cpuF`), and the full-size GPU pairs with one layer (dx =
  80 um, h = 4 dx, k = 0.01) at 0.61-0.74: the ratio changes with h / dx and with dx, and no full-size run on the
  90-degree wall has it above 1.
- The wet body hardly flattens at this h (height 1.39 -> 1.37 mm, cap angle 50 -> 38 deg; dry 1.55 -> 1.46 mm,
  69 -> 64 deg).
- Resistance: dry, viscous -0.52, pressure -0.23, repulsion -0.18, pairwise -0.02 (in all -0.95); wet, viscous -0.64,
  repulsion -0.29, pairwise -0.009, pressure -0.003 (in all -0.94). The pairwise term, -0.12 on both lanes at
  h = 3 dx, is nearly gone at h = 4 dx.""",
    "_cpuK": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuJ` without the wall repulsion. At h = 4 dx the film does not stay on the wall: 374 of its 1229 particles lay
  below the wall plane after the relaxation (255 at the end), as the repulsion was brought in to prevent. The
  dry lane kept all its liquid out of the wall.
- Without the repulsion the dry droplet ends faster than with it (74.7 against 65.7 mm/s) and the wet one too
  (90.0 against 77.9 mm/s): U_wet / U_dry 1.21 (`_cpuJ` 1.18). With part of its film inside the wall, the wet
  lane here is not the prewetted wall of the test; it shows what the repulsion costs a dry droplet at h = 4 dx
  (its -0.18 of the drive in `_cpuJ`).""",
    "_cpuM": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuF` (h = 3 dx) on a lane twice as long (`--lane-length 8`: 17.0 mm against 10.4 mm; 1734 film particles
  against 975). The dry droplet is unchanged (51.9 against 52.8 mm/s at the end); the wet one is a little slower
  (40.9 against 42.4 mm/s): U_wet / U_dry = 0.79 (`_cpuF` 0.80). Its bulk took up 478 particles (642 -> 1120)
  against 306 on the short lane, and still ends slower.
- So the short lane, with less film on it, is not what makes the wet droplet slower at h = 3 dx: with twice the
  film it is a little slower still.""",
    "_cpuN": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuJ` (h = 4 dx) on a lane twice as long (18.2 mm against 11.6 mm; 2054 film particles against 1229). The dry
  droplet is unchanged (65.8 against 65.7 mm/s at the end); the wet one is a little slower (73.8 against 77.9
  mm/s) while its bulk took up 674 particles (690 -> 1364) against 443: U_wet / U_dry = 1.12 at the end (`_cpuJ`
  1.18), 1.08 by the asymptotes. At this size and h = 4 dx the wet droplet stays the faster one on the long lane.
- Both lane lengths give the same sign at each h / dx (`_cpuM` / `_cpuF` below 1, `_cpuN` / `_cpuJ` above): the
  sign follows h / dx and dx, not the lane length (the side-by-side table below).""",
    "_cpuY": """Findings (written from the tables above, as measured; this machine's CPU, session 25; reduced size, no bar).

- `_cpuM` run again (h = 3 dx, 17.0 mm lane) to record the lane's body (largest linked cluster of the band's bulk)
  and columns (h-wide, along the lane). Every sample's bulk speed is bit for bit `_cpuM`'s, on both lanes.
- The one-layer film does not stay one layer. Over 0.5-4 ms, 9-13 of the lane's 28 columns (9-12 of the far
  half's 13) are one layer thick (90th-percentile height under 1.5 dx); none are from 9 ms. At 10 ms the far
  half's liquid is a sheet 2.6-3.3 dx high (90th percentile; 2.5-3.9 dx later), its top above the bulk cut (2.5
  dx), joined to the droplet: the body spans the lane (half length 8.49 of the lane's 8.5 mm at 10 ms). The
  far-film test finds nothing from 8 ms on, when the body's half length plus 2 h passes the lane's half length:
  from then on it has nowhere to look.
- Once formed, the sheet moves with the droplet: 0.72 U at 10 ms, 0.84 at 15 ms, 0.90 at 20 ms and 0.92 at 30
  ms (over 2.5-9.5 ms the far liquid moved at 0.18-0.64 U). The body moves at U (1.000 U at the end), so
  leaving the sheet's scattered parts out does not change the wet speed.""",
    "_cpuZ": """Findings (written from the tables above, as measured; this machine's CPU, session 25; reduced size, no bar).

- `_cpuN` run again (h = 4 dx, 18.2 mm lane) with the body and column records. Every sample's bulk speed is bit for
  bit `_cpuN`'s.
- At h = 4 dx the one-layer film is already 2.3-2.4 dx high (90th percentile) at the first sample, after the
  relaxation, and its top rises above the bulk cut by 2.5 ms (2.6-2.9 dx). From then on the body spans the lane
  (half length 9.04-9.10 of 9.1 mm), and the far-film test has nowhere to look.
- The far half's sheet moves at 0.75-0.87 U over 7.6-30 ms (0.86 at the end). The body moves at 1.003 U at the
  end.
- Together with `_cpuY`: at this size the film far from the droplet is neither at rest nor a single layer once
  the sheet has formed (by 2.5 ms at h = 4 dx, by 9-10 ms at h = 3 dx). It is a sheet about 3 dx high (2.5-3.9
  dx) that moves at 0.7-0.9 U. Whether this holds at full size is what
  `wetbody` in the GPU queue measures.""",
    "_cpuO": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuJ` at dx = 160 um instead of 200 (h = 4 dx; the droplet's radius 8.4 dx instead of 6.7). The wet droplet
  leads until 23 ms (by up to 1.38 times at 8.5 ms; 1.15 on average over 10.5-20 ms) and then falls behind: U_wet /
  U_dry = 0.94 at the end (55.1 against 58.3 mm/s), 0.90 by the asymptotes, 0.97 on average over 20-30 ms. At
  200 um the same pair ended at 1.18.
- The wall's resistance, in units of each lane's drive: wet, viscous -0.68 and repulsion -0.28 on the film and
  foot (next to nothing on the bulk); dry, viscous -0.61 (-0.57 on the foot, -0.03 on the bulk), pressure -0.18,
  repulsion -0.10.""",
    "_cpuP": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuJ` at dx = 133 um (R = 10.0 dx; 2732 s on this CPU). The wet droplet leads until 17.6 ms (by up to 1.24 times
  at 8 ms; 1.05 on average over 10.5-20 ms) and ends behind: U_wet / U_dry = 0.90 at the end (44.6 against 49.6
  mm/s) and by the asymptotes, 0.92 on average over 20-30 ms.
- With `_cpuJ` (200 um) and `_cpuO` (160 um), at h = 4 dx and k = 0.01: U_wet / U_dry at the end falls with the
  spacing, 1.18 -> 0.94 -> 0.90 at R = 6.7 / 8.4 / 10.0 dx, and the full-size GPU pair of the same droplet and
  incline (`_mu20_wet_film`, dx = 80 um, R = 16.7 dx) ended at 0.73. The wet droplet's lead above 1 at the
  coarsest spacing does not survive refinement: it is a property of the coarse lattice, not of a prewetted wall.
- The wall repulsion takes a like share of the wet lane's drive at every spacing (-0.25 to -0.32 on the film and
  foot, against -0.10 to -0.20 on a dry lane).""",
    "_cpuQ": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuO` (dx = 160 um, h = 4 dx) without the wall repulsion. As at 200 um (`_cpuK`), the film does not stay on
  the wall: 380 of its 1565 particles lay below the wall plane after the relaxation (284 at the end); the dry
  lane kept its liquid out (1 particle). The film that sank no longer moves (the film away from the droplet at
  0.01 U), and the wall now resists the wet lane through pressure (-0.39 of its drive) and viscosity (-0.51).
- U_wet / U_dry = 0.93 at the end (57.8 against 61.9 mm/s; 0.88 by the asymptotes), against 0.94 with the repulsion:
  at this spacing the repulsion hardly changes the ratio, while it slows the dry droplet by 6 % (61.9 -> 58.3 mm/s).""",
    "_cpuR": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuJ` at 20 degrees (dx = 200 um, h = 4 dx). The dry droplet barely slides (15.3 mm/s at the end; the wall's
  pressure takes -0.55 of its drive, the lattice holding it), the wet one moves at 25.3 mm/s: U_wet / U_dry = 1.65
  at the end, 1.54 by the asymptotes. The full-size GPU pairs at 20 degrees ended at 0.61-0.70.""",
    "_cpuS": """Findings (written from the tables above, as measured; this machine's CPU, session 14; reduced size, no bar).

- `_cpuR` at dx = 160 um (R = 8.4 dx): U_wet / U_dry = 1.19 at the end (18.9 against 15.8 mm/s), 1.28 by the
  asymptotes, the ratio falling from 1.58 at 15 ms to 1.10 in the last sample. At 20 degrees the ratio falls with
  refinement as at 50 (1.65 -> 1.19, against the GPU pairs' 0.61-0.70 at 16.7 dx), but is still above 1 at
  160 um.""",
    "_cpuT": """Findings (written from the tables above, as measured; this machine's CPU, session 15; reduced size, no bar).

- `_cpuO`'s pair (dx = 160 um, h = 4 dx, k = 0.01) on the partially wetting 60-degree wall at 70 degrees. At h = 3 dx
  and 200 um the dry droplet pinned there (`_cpuE`); here it slides (25.5 mm/s at the end; advancing / receding
  68.4 / 63.2 deg).
- The wet droplet leads from 2 ms, by up to 1.84 times at 10 ms and 1.47 times on average over 10.5-20 ms; then its
  lead goes: 1.08 over 20-25 ms, 1.00 over 25-30 ms, 0.96 in the last sample. U_wet / U_dry = 1.03 at the end (the
  mean over the last 20 %), 1.27 by the asymptotes (the fit is pulled up by the early lead).
- Unlike on the 90-degree wall, the wet droplet gives liquid to the film rather than taking it up (bulk 1131 -> 968
  particles, -14 %) and flattens (cap angle 36 -> 16 deg; dry 46 -> 48 deg).
- The wall holds the wet lane through its film and foot: repulsion -0.49 of the drive, viscous -0.36, pairwise
  -0.16; the dry one through its foot: pressure -0.30, viscous -0.28, repulsion -0.25. The repulsion's share on the
  wet lane is about twice that on the 90-degree wall (-0.25 to -0.32): the more wetting film is pulled closer to the
  wall, into the repulsion's range.
- Run on to 60 ms (`_cpuX`), the wet droplet keeps slowing and the pair ends at 0.66.""",
    "_cpuU": """Findings (written from the tables above, as measured; this machine's CPU, session 15; reduced size, no bar).

- `_cpuT` on a vertical wall (90 degrees). The dry droplet reaches its plateau (28.6 mm/s at the end; advancing /
  receding 76.6 / 61.1 deg). The wet one leads until 19 ms (by up to 1.88 times at 11 ms; 1.31 on average over
  10.5-20 ms) and then falls behind: 0.93 over 20-25 ms and 0.94 over 25-30 ms. U_wet / U_dry = 0.95 at the end,
  1.16 by the asymptotes.
- As at 70 degrees the wet bulk loses liquid to the film (1131 -> 987, -13 %) and flattens (36 -> 16 deg), and the
  repulsion takes -0.53 of the wet lane's drive (viscous -0.37, pairwise -0.15).
- So on the 60-degree wall at this size the film speeds the droplet for the first 20 ms and not after: the end ratio
  is 1.03 at 70 degrees and 0.95 at 90, both still falling or flat, as on the 90-degree wall at this spacing
  (`_cpuO`: 0.94).""",
    "_cpuV": """Findings (written from the tables above, as measured; this machine's CPU, session 15; reduced size, no bar).

- `_cpuT`'s pair on a wetting wall (target 30 degrees) at 50 degrees. Both droplets spread flat (body height
  0.62-0.66 mm; the dry one's advancing / receding 33.2 / 29.5 deg at the end).
- The dry droplet is pinned: 6.6, 1.6, 0.6, 0.23 and 0.08 mm/s on average over 0-5, 5-10.5, 10.5-20, 20-25 and
  25-30 ms; the wall holds it by pressure (-0.69 of its drive) and repulsion (-0.25), not by viscosity (-0.004).
- The wet droplet creeps on: 4.4 mm/s over 10.5-20 ms, 1.9 over 20-25, 2.4 over 25-30, its last 10 samples rising
  from 1.7 to 3.6 mm/s (its centre moves 16 um in the last 5 ms, the dry one's 3 um). The report's rule gives no
  ratio (its exponential fit, pulled down by the start, has a negative asymptote). The wall holds it through the film
  by pressure -0.33, repulsion -0.32, pairwise -0.26 and viscosity -0.15.
- As on the 60-degree wall at h = 3 dx (`_cpuB`, `_cpuD`), the film keeps a droplet moving beside a pinned dry twin
  for the 30 ms of the run; there it stopped by about 55 ms, and whether it stops here is not shown.""",
    "_cpuW": """Findings (written from the tables above, as measured; this machine's CPU, session 15; reduced size, no bar).

- `_cpuV` at 20 degrees. Both droplets pin. The dry one is at 0.28 mm/s on average over 10.5-20 ms and 0.03 over
  25-30 ms; the wet one is at 2.9 mm/s over 10.5-20 ms, then stops (its last 10 samples fall from 1.2 to
  -0.55 mm/s; its centre moves 3 um in the last 5 ms). No ratio.""",
    "_cpuX": """Findings (written from the tables above, as measured; this machine's CPU, session 15; reduced size, no bar).

- `_cpuT` run on to 60 ms (every sample up to 30 ms is `_cpuT`'s bit for bit). The dry droplet keeps a steady slide
  (25.3, 25.4, 25.5 and 24.8 mm/s on average over 20-30, 30-40, 40-50 and 50-60 ms); the wet one keeps slowing
  (26.4, 19.8, 17.9, 16.1 mm/s): U_wet / U_dry over those windows 1.04, 0.78, 0.71, 0.65, and 0.66 at the end.
- The wet bulk keeps feeding the film (1131 -> 947 particles, -16 %), and the wall repulsion takes -0.60 of the wet
  lane's drive at the end (viscous -0.24, pairwise -0.16) against -0.26 of the dry one's.
- So `_cpuT`'s 1.03 at 30 ms was the tail of the early lead: on the 60-degree wall at this size, too, the wet
  droplet ends well behind its dry twin.""",
    "_cpuL": """Findings (written from the tables above, as measured; this machine's CPU, session 13; reduced size, no bar).

- `_cpuJ` run on to 60 ms (every sample up to 29.5 ms is `_cpuJ`'s bit for bit). Both droplets come to a steady
  slide: the dry one reaches its plateau (70.9 mm/s), the wet one stays within 80.2-80.8 mm/s over its last 10
  samples (its plateau test not passed; asymptote 81.9 mm/s), and the wall's forces balance the drive (-1.01 and
  -1.02).
- The wet droplet stays ahead: U_wet / U_dry averages 1.22, 1.18 and 1.15 over 10.5-30, 30-45 and 45-60 ms, and is
  1.14 at the end (1.15 by the asymptotes). At this size and h = 4 dx a one-layer film speeds the droplet up, as
  the test expects; at h = 3 dx (`_cpuF`) and at full size on the GPU (90-degree wall) it slows it.
- At the steady slide the wall resists the wet lane through viscosity (-0.69 of its drive) and the repulsion
  (-0.32), the dry lane through viscosity (-0.57), the repulsion (-0.20) and pressure (-0.22).""" }


def _dcos(fa: dict) -> tuple[float, float]:
    """cos(receding) - cos(advancing) of a lane's final angles and its error (from the angles' errors)."""
    rec, adv = math.radians(fa["receding"]), math.radians(fa["advancing"])
    err = math.hypot(math.sin(rec) * math.radians(fa["receding_error"]), math.sin(adv) * math.radians(fa["advancing_error"]))
    return math.cos(rec) - math.cos(adv), err


def _contact_line_load(r: dict, rho: float, sigma: float) -> float:
    """rho g V sin(alpha) / (sigma w) of a lane: the weight along the slope per unit sigma and contact width w."""
    lane = r["lane"]
    return (rho * G_EARTH * lane["volume_ul"] * 1e-9 * math.sin(math.radians(lane["inclination_deg"]))
            / (sigma * r["fa"]["contact_width"]))


def pinned_force_balance(pinned: list[dict], rho: float, sigma: float) -> tuple[float, float, float, int] | None:
    """Weighted fit through 0 of dcos = (1 / k) F / (sigma w) over pinned droplets (F = rho g V sin(alpha), w the contact
    width): a pinned droplet's contact line holds its weight, F = k sigma w dcos. Returns (1 / k, its standard error,
    chi^2, lanes), or None with fewer than two lanes."""
    x, y, e = [], [], []
    for r in pinned:
        d, err = _dcos(r["fa"])
        x.append(_contact_line_load(r, rho, sigma))
        y.append(d)
        e.append(max(err, 1e-12))
    if len(x) < 2:
        return None
    x, y, wgt = np.array(x), np.array(y), 1.0 / np.array(e) ** 2
    slope = float((wgt * x * y).sum() / (wgt * x * x).sum())
    return slope, float(1.0 / math.sqrt((wgt * x * x).sum())), float((wgt * (y - slope * x) ** 2).sum()), len(x)


ANGLE_FIX_NOTE = (
    "the advancing / receding angles of the committed sliding runs (their `final_angles`) were measured before "
    "session 35's fix of `analysis.advancing_receding_angles` (slab columns split by the cut between the two sides "
    "gave outline points inside the droplet: on a relaxed 1 uL sessile droplet, 100 um, CPU, one side read up to "
    "131 deg where the cap fit gave 90), so these angles and every k from them can be off on either side by up to "
    "that much; they wait for the runs again")
"""Said beside every k of the report that comes from a run made before the fix (not in ``AFTER_ANGLE_FIX``)."""
ANGLE_FIX_SHORT = ("angles measured before session 35's fix of `analysis.advancing_receding_angles`: they, and what is "
                   "computed from them, wait for the runs again")
AFTER_ANGLE_FIX = ("_mu20_crit60g", "_mu20_wet_len8_body2")
"""Tags of the sliding runs made after session 35's fix of the angle measure (session 36 on): their `final_angles`
are the fixed measure's."""
ANGLE_FIXED_NOTE = ("angles measured with the fixed `analysis.advancing_receding_angles` (a run made after session 35's "
                    "fix)")


def angle_caveat(tag: str, short: bool = False) -> str:
    """What the report says beside the angles and k of the sliding run ``tag``: fixed, or measured before the fix."""
    return ANGLE_FIXED_NOTE if tag in AFTER_ANGLE_FIX else (ANGLE_FIX_SHORT if short else ANGLE_FIX_NOTE)


def _angles_text(fa: dict, dcos: float, err: float) -> str:
    return (f"advancing {fa['advancing']:.1f} +- {fa['advancing_error']:.1f}, receding {fa['receding']:.1f} +- "
            f"{fa['receding_error']:.1f} deg, cos(rec) - cos(adv) = {dcos:.4f} +- {err:.4f}")


def retention_factor(r: dict, rho: float, sigma: float) -> tuple[float, float, float]:
    """k = rho g V sin(alpha) / (sigma w (cos(rec) - cos(adv))) of a pinned lane, with dcos and its error; k is nan
    where dcos is within two errors of 0 (no resolved hysteresis to divide by)."""
    dcos, err = _dcos(r["fa"])
    k = _contact_line_load(r, rho, sigma) / dcos if abs(dcos) > 2 * err else math.nan
    return k, dcos, err


def _critical_droplets(w, s: SlidingSummary, dry: list[dict], rho: float, sigma: float) -> None:
    """Per volume, the steepest pinned lane below the gentlest sliding one (the verge of sliding) and that sliding
    lane. The bar's k is each volume's k at its verge lane (``s.k_verge``; ``s.k`` their mean where every volume is
    bracketed and every k determined); the force balance of all pinned droplets is a check beside it. A lane pinned
    above the gentlest sliding one is named and leaves its volume unbracketed (no monotonic verge)."""
    s.bracketed = True
    verge_notes = []
    for vol in sorted({r["lane"]["volume_ul"] for r in dry}):
        rv = sorted((r for r in dry if r["lane"]["volume_ul"] == vol), key=lambda r: r["lane"]["inclination_deg"])
        pinned = [r for r in rv if is_pinned(r)]
        sliding = [r for r in rv if not is_pinned(r)]
        below = [r for r in pinned if not sliding or r["lane"]["inclination_deg"] < sliding[0]["lane"]["inclination_deg"]]
        above = [r for r in pinned if r not in below]
        lo = below[-1]["bo"] if below else 0.0
        s.bracketed &= bool(below and sliding) and not above  # a verge needs pinned below, sliding above
        bracket = (f"critical Bo sin(alpha) in ({lo:.3f}, {sliding[0]['bo']:.3f}]" if sliding else
                   f"critical Bo sin(alpha) > {lo:.3f} (no lane slid)")
        if above:
            bracket += (" (pinned again at " + ", ".join(f"{r['lane']['inclination_deg']:g}" for r in above)
                        + " deg, above the gentlest sliding lane)")
        s.critical.append(f"{vol:g} uL: {bracket}")
        w(f"- Critical droplet, {vol:g} uL: pinned at " + (", ".join(f"{r['lane']['inclination_deg']:g}" for r in pinned) + " deg"
                                                         if pinned else "no inclination")
          + ", sliding from " + (f"{sliding[0]['lane']['inclination_deg']:g} deg" if sliding else "none") + f": {bracket}.")
        if below and sliding:
            r = below[-1]
            if "advancing" not in r["fa"]:
                s.k_verge.append(math.nan)
                verge_notes.append(f"{vol:g} uL at {r['lane']['inclination_deg']:g} deg: no angles")
                continue
            k, dcos, err = retention_factor(r, rho, sigma)
            s.k_verge.append(k)
            verge_notes.append(f"{vol:g} uL at {r['lane']['inclination_deg']:g} deg (slides at "
                               f"{sliding[0]['lane']['inclination_deg']:g}): {_angles_text(r['fa'], dcos, err)}, k = "
                               + (f"{k:.3g}" if math.isfinite(k) else "undetermined (dcos within 2 sigma of 0)"))
    if s.bracketed and s.k_verge and all(math.isfinite(k) for k in s.k_verge):
        s.k = float(np.mean(s.k_verge))
    pin = [r for r in dry if is_pinned(r) and "advancing" in r["fa"]]
    if verge_notes:
        s.k_note = ("k = rho g V sin(alpha) / (sigma w dcos) at the verge (steepest pinned lane): " + "; ".join(verge_notes)
                    + (f"; mean k = {s.k:.3g}" if math.isfinite(s.k) else ""))
    elif pin:
        r = pin[-1]
        k, dcos, err = retention_factor(r, rho, sigma)
        s.k_note = (f"pinned {r['lane']['volume_ul']:g} uL droplet at {r['lane']['inclination_deg']:g} deg (below the verge): "
                    f"{_angles_text(r['fa'], dcos, err)}; k = rho g V sin(alpha) / (sigma w dcos) = "
                    + (f"{k:.3g}" if math.isfinite(k) else "undetermined (dcos within 2 sigma of 0)"))
    else:
        return
    fit = pinned_force_balance(pin, rho, sigma)
    if fit is not None:
        slope, e, chi2, n = fit
        k_txt = (f"k = {1.0 / slope:.2f} (1-sigma range {1.0 / (slope + e):.2f}-"
                 + (f"{1.0 / (slope - e):.2f})" if slope > e else "inf)") if slope > 0 else "no k (slope <= 0)")
        if slope > 0:
            s.k_fit = (1.0 / slope, 1.0 / (slope + e), 1.0 / (slope - e) if slope > e else math.inf)
        s.k_note += (f"; force balance of the {n} pinned droplets with angles (every pinned lane), weighted fit "
                     f"through 0 of dcos = (1/k) rho g V sin(alpha) / (sigma w): 1/k = {slope:.3f} +- {e:.3f}, {k_txt}, "
                     f"chi^2 = {chi2:.1f} for {n - 1} degrees of freedom"
                     + (f" (p = {chi2_exceedance(chi2, n - 1):.2g})" if n > 1 else "")
                     + f"; k scales as 1 / sigma (sigma = {sigma:.4g} N/m here)")
    w(f"- Retention factor: {s.k_note}. " + ("Caveat: " if s.tag not in AFTER_ANGLE_FIX else "")
      + f"{angle_caveat(s.tag)}.")


def film_layers(lane: dict) -> int:
    """Film thickness of a lane in lattice layers (0: dry; files before the option had one layer)."""
    return int(lane.get("film_layers", 1 if lane["prewetted"] else 0))


def film_uptake(t: np.ndarray, bulk: np.ndarray, u: np.ndarray, inclination_deg: float) -> tuple[float, float]:
    """Mean (after 1 ms) and largest ratio of the momentum a droplet spends accelerating the film it takes up to
    the weight that drives it: (dN/dt) U / (N g sin alpha), N the bulk's particle count (film particles at rest
    that join the bulk must be brought to U). A few per cent at most means the uptake cannot explain a
    prewetted droplet that is tens of per cent slower."""
    n = np.asarray(bulk, dtype=float)
    ratio = np.gradient(n, t) * np.asarray(u) / (n * G_EARTH * math.sin(math.radians(inclination_deg)))
    late = t > 1.0e-3
    if not late.any():
        return math.nan, math.nan
    return float(np.mean(ratio[late])), float(np.max(ratio[late]))


def _wet_dry(w, s: SlidingSummary, rows: list[dict], dry: list[dict], t: np.ndarray) -> None:
    """U_wet / U_dry of every prewetted lane against its dry twin (same volume and inclination), at the end, by the
    asymptotes (undetermined where a fit gives U_inf <= 0) and along the run (from 2 ms, where the twin moves)."""
    for r in (r for r in rows if r["lane"]["prewetted"]):
        twin = [q for q in dry if q["lane"]["volume_ul"] == r["lane"]["volume_ul"]
                and q["lane"]["inclination_deg"] == r["lane"]["inclination_deg"]]
        if not twin:
            continue
        q = twin[0]
        if r["lane"]["inclination_deg"] == 0.0:  # no drive along the wall: a pair at rest, compared by shape only
            shape = _shape_text(r, q)
            if shape:
                w(f"- At rest ({r['lane']['volume_ul']:g} uL, 0 deg, film of {film_layers(r['lane'])} layer(s); no speed "
                  f"ratio): {shape}; bulk {int(r['bulk'][0])} -> {int(r['bulk'][-1])} particles.")
            continue
        # a pinned dry twin (is_pinned, the critical droplets' test) has no speed to divide by: a wet droplet
        # that slides beside it (its end speed and its fitted asymptote both above that) is infinitely faster; one that
        # is pinned too, or not shown to slide (moving at the end, but U_inf <= 1 mm/s), gives no ratio
        dry_pinned = is_pinned(q)
        wet_slides = not is_pinned(r) and r["u_inf"] > PINNED_SPEED
        if dry_pinned:
            end = asym = math.inf if wet_slides else math.nan
        else:
            end = r["u_end"] / q["u_end"]
            asym = r["u_inf"] / q["u_inf"] if r["u_inf"] > 0 and q["u_inf"] > 0 else math.nan
        pair = {"volume": r["lane"]["volume_ul"], "inclination": r["lane"]["inclination_deg"],
                "layers": film_layers(r["lane"]), "end": end, "asymptote": asym, "dry_pinned": dry_pinned,
                "u_wet": r["u_end"], "u_dry": q["u_end"], "u_inf_wet": r["u_inf"], "wet_pinned": is_pinned(r),
                "peak_ratio": math.nan, "peak_ms": math.nan, "faster_until_ms": math.nan,
                "rest_end": _ratio(r["u_rest"][-1], r["u"][-1]), "rest_end_dry": _ratio(q["u_rest"][-1], q["u"][-1]),
                "film_end": _ratio(r["u_film"][-1], r["u"][-1]), "film_seen": r["film_seen"], "film_band": r["film_band"],
                "bulk_start": int(r["bulk"][0]), "bulk_end": int(r["bulk"][-1]),
                "gain": (r["bulk"][-1] - r["bulk"][0]) / r["bulk"][0] if r["bulk"][0] else math.nan,
                "gain_dry": (q["bulk"][-1] - q["bulk"][0]) / q["bulk"][0] if q["bulk"][0] else math.nan}
        pair.update(zip(("uptake_mean", "uptake_max"), film_uptake(t, r["bulk"], r["u"], r["lane"]["inclination_deg"])))
        ok = (t >= 2.0e-3) & (q["u"] > 0.1 * np.nanmax(q["u"]))
        if ok.any() and not dry_pinned:
            ratio = np.where(ok, r["u"] / np.where(ok, q["u"], 1.0), -np.inf)
            i = int(np.argmax(ratio))
            after = np.nonzero(ok & (np.arange(t.size) > i) & (ratio < 1.0))[0]
            pair.update(peak_ratio=float(ratio[i]), peak_ms=float(t[i]) * 1e3,
                        faster_until_ms=float(t[after[0]]) * 1e3 if ratio[i] > 1.0 and after.size else math.nan)
        s.wet_dry.append(pair)
        until = (f", faster until {pair['faster_until_ms']:.1f} ms" if math.isfinite(pair["faster_until_ms"]) else "")
        if dry_pinned:
            ratio_txt = (f"the dry twin is pinned ({_end_speeds(q)}) and the wet droplet "
                         + (f"slides at {r['u_end'] * 1e3:.2f} mm/s (U_inf {r['u_inf'] * 1e3:.2f} mm/s): U_wet / U_dry > 1 "
                            "without bound" if wet_slides else
                            (f"is pinned too ({_end_speeds(r)}): no ratio" if is_pinned(r)
                             else f"moves at U(end) = {r['u_end'] * 1e3:.2f} mm/s, but its fitted asymptote U_inf = "
                                  f"{r['u_inf'] * 1e3:.2f} mm/s is not above {PINNED_SPEED * 1e3:g} mm/s: not shown to "
                                  "slide, no ratio")))
        else:
            ratio_txt = (f"U_wet / U_dry = {pair['end']:.3f} at the end of the run, {_or_dash(asym, '{:.3f}')} by the "
                         f"asymptotes (exponential fits{'' if math.isfinite(asym) else '; a decelerating trace has none'}); "
                         f"largest ratio {_or_dash(pair['peak_ratio'], '{:.3f}')} at {_or_dash(pair['peak_ms'], '{:.1f}')} ms{until}")
        w(f"- Prewetted vs dry ({pair['volume']:g} uL, {pair['inclination']:g} deg, film of {pair['layers']} layer(s)): "
          f"{ratio_txt}; bulk "
          f"{pair['bulk_start']} -> {pair['bulk_end']} particles ({pair['gain']:+.1%}; dry twin {pair['gain_dry']:+.1%}); "
          f"momentum taken up with the film, (dN/dt) U / (N g sin alpha), {pair['uptake_mean']:.2%} of the drive on average "
          f"after 1 ms (at most {pair['uptake_max']:.1%}); "
          + (f"the lane's other particles (film and the droplet's foot) move at {r['u_rest'][-1] * 1e3:.2f} mm/s at the end "
             f"(the dry twin's foot at {q['u_rest'][-1] * 1e3:.2f} mm/s)"
             + (f"; the film more than 2 h outside the droplet's footprint at {r['u_film'][-1] * 1e3:.2f} mm/s"
                if math.isfinite(r["u_film"][-1]) else "")
             if dry_pinned else
             f"the lane's other particles (film and the droplet's foot) move at {pair['rest_end']:.2f} U at the end "
             f"(the dry twin's foot at {pair['rest_end_dry']:.2f} U)"
             + (f"; the film more than 2 h outside the droplet's footprint at {pair['film_end']:.2f} U"
                if math.isfinite(pair["film_end"]) else ""))
          + (f"; {shape}" if (shape := _shape_text(r, q)) else "")
          + (f"; {body}" if (body := _body_text(r, q)) else "")
          + (f"; {cols}" if (cols := _column_text(r)) else "") + ".")


def card(device: str) -> str:
    """"CPU", or the GPU's name from a run's device string ("cuda:0 (NVIDIA H200)" -> "NVIDIA H200")."""
    return "CPU" if device.startswith("cpu") else device.split("(")[-1].rstrip(")")


def wet_dry_pair_key(x: SlidingSummary, p: dict) -> tuple | None:
    """What makes two prewetted pairs the same run (resolution, droplet, film and both speeds), so that a bit-for-bit
    rerun is listed once; None for a pair without a sliding dry twin or a file without run settings."""
    if x.run is None or p.get("dry_pinned"):
        return None
    return (x.run["dx"], x.run["h_over_dx"], p["volume"], p["inclination"], p["layers"], p["u_wet"], p["u_dry"])


def wet_dry_overview(w, slis: list[SlidingSummary]) -> None:
    """Every prewetted pair of every ensemble (GPU and reduced-size CPU runs) in one table, with what differs between
    the runs: device, resolution (dx, h / dx, the droplet's radius in dx), wall repulsion, lane length and film."""
    rows = {}  # a bit-for-bit rerun of a run (same settings and speeds) is listed once
    for x in slis:
        for p in x.wet_dry:
            key = wet_dry_pair_key(x, p)
            if key is not None:
                rows.setdefault(key, (x, p))
    if not rows:
        return
    rows = sorted(rows.values(), key=lambda xp: (xp[0].run["device"].startswith("cpu"), -xp[0].run.get("target", 90.0), -xp[0].run["dx"],
                                                  xp[0].run["h_over_dx"], xp[0].run["lane_length"], xp[1]["volume"],
                                                  xp[1]["inclination"], xp[1]["layers"]))
    w("### Prewetted vs dry: every pair side by side")
    w("")
    w("One row per prewetted pair with a sliding dry twin, from the sections above (a bit-for-bit rerun listed once). "
      "R / dx is the radius of the droplet's volume as a sphere, in lattice spacings; the film is `layers` lattice layers "
      "of dx. CPU rows are reduced size and enter no bar.")
    w("")
    w("| file | device | wall target [deg] | dx [um] | h / dx | R / dx | wall repulsion k | lane length [mm] | film [layers] ([um]) | "
      "V [uL] | alpha [deg] | run [ms] | U_dry [mm/s] | U_wet [mm/s] | U_wet / U_dry (end) | (asymptotes) | wet bulk gain |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for x, p in rows:
        run = x.run
        radius = (3.0 * p["volume"] * 1e-9 / (4.0 * math.pi)) ** (1.0 / 3.0) / run["dx"]
        device = card(run["device"])
        w(f"| sliding_gpu{x.tag}.json | {device} | {run.get('target', 90.0):g} | {run['dx'] * 1e6:.0f} | {run['h_over_dx']:g} | {radius:.1f} | "
          f"{run['wall_repulsion']:g} | {run['lane_length'] * 1e3:.1f} | {p['layers']} ({p['layers'] * run['dx'] * 1e6:.0f}) | "
          f"{p['volume']:g} | {p['inclination']:g} | {run['t_end'] * 1e3:.0f} | {p['u_dry'] * 1e3:.2f} | {p['u_wet'] * 1e3:.2f} | {p['end']:.3f} | "
          f"{_or_dash(p['asymptote'], '{:.3f}')} | {p['gain']:+.0%} |")
    w("")
    if WET_DRY_FINDINGS:
        w(WET_DRY_FINDINGS)
        w("")


WET_DRY_FINDINGS = """Findings (written from the table above, as measured; sessions 14-15, 19-24, 26).

- On the GPU (dx = 80 um, h = 4 dx, R = 16.7 dx) every wet droplet on the 90-degree wall ends slower than its dry
  twin. With the wall repulsion (k = 0.01) a one-layer film gives 0.60-0.74 (0.60 on the lanes 1.78 times as long),
  two layers 0.70, three 0.29-0.33;
  without it (`_mu20_wet_k0`, session 23) one layer gives 0.80 (20 deg) and 0.94 (50 deg), and the three older
  pairs whose files record no options, read as k = 0, gave 0.85-0.98 (sliding_gpu.json was committed before the
  option existed; the clamp and 20 mPa s files came with the commit that added it, so their k is not certain).
- On the partially wetting 60-degree wall at full size (`_mu20_wet60`, session 23) the film speeds the droplets
  at 30 ms: 10 uL ends at 3.54 (40 deg) and 1.64 (60 deg) times its dry twin's speed, both wet droplets still
  accelerating, and a 5 uL droplet passes the sliding test on the film at 60 deg (1.46 mm/s at the end, slowing)
  where its dry twin is pinned. Run to 60 ms (`_mu20_wet60_60ms`, session 24, the 10 uL pairs in a run of their
  own) the pair at 60 deg ends at 0.70: the wet droplet was ahead until 31 ms and again over 40-50 ms, and behind a
  dry twin sliding steadily at 8 mm/s at the end. The pair at 40 deg ends at 2.51 (2.00 by the asymptotes), beside a
  dry twin that creeps at 1.2-3.7 mm/s over 10 ms windows, close to its verge (10 uL slides from 33 deg,
  `_mu20_crit60e`). These
  wet droplets spread over the film (cap angle on the cut plane 46-48 -> 29-36 deg at 30 ms, 33-35 deg at 60 ms)
  and feed it (bulk -1.7 to -5.4 %), where on the 90-degree wall the wet bulk takes film up.
- On the CPU, the sign follows the resolution, not the lane: at h = 4 dx and k = 0.01 the end ratio falls from
  1.18 (dx = 200 um, R = 6.7 dx) to 0.94 (160 um, 8.4 dx) and 0.90 (133 um, 10.0 dx), toward the GPU pair's 0.73 at
  16.7 dx; doubling the lane's length lowers it by 0.06 and 0.02 (1.18 -> 1.12, 0.80 -> 0.79). At h = 3 dx it is
  0.79-0.82 with the repulsion and 0.95 without; at h = 4 dx and 160 um 0.94 with it and 0.93 without (but a quarter
  of that film sank into the wall: `_cpuQ`).
- At 20 degrees (h = 4 dx, k = 0.01) the same refinement gives 1.65 (200 um) and 1.19 (160 um; the ratio still
  falling at the end of the run), against the GPU pairs' 0.61-0.70: falling with refinement, as at 50 degrees,
  but above 1 at both CPU spacings. The dry droplet there barely slides at 200 um (the wall's pressure holds it).
- The GPU pairs with the wall repulsion on the 90-degree wall and the CPU pairs at 50 degrees and 133-160 um all had
  the wet droplet ahead first (up to 1.24-1.76 times, until 7.5-23 ms) and behind at the end; without the repulsion
  (`_mu20_wet_k0`) the lead was at most 1.07-1.10 times.
- On the partially wetting 60-degree wall (dx = 160 um, h = 4 dx, k = 0.01; session 15) the wet droplet leads by up to
  1.84-1.88 times in the first 20 ms and is at 1.03 (70 degrees; 1.00 over the last 5 ms) and 0.95 (90 degrees) at
  30 ms, about where the 90-degree wall's pair at that spacing ends (0.94); run on to 60 ms, the 70-degree pair ends
  at 0.66 (`_cpuX`: 0.78, 0.71, 0.65 over 30-40, 40-50, 50-60 ms). There the droplet feeds the film (its bulk
  -13 to -16 %) instead of taking it up. On a wetting wall (target 30 degrees, same size) the dry droplet pins at 20
  and 50 degrees (the wall's pressure holds it); the wet one pins too at 20 degrees and still creeps at 2-4 mm/s
  at the end of 30 ms at 50 degrees (`_cpuV`, `_cpuW`; no ratio, as the table needs a sliding dry twin).
- So on the 90-degree wall every full-size pair ends with the wet droplet slower, and at both inclines the
  reduced-size ratio falls toward the full-size one as the droplet is resolved better; there the bar is not met,
  and the CPU ratios above 1 at coarse spacings are not evidence for it. On the 60-degree wall the full-size pairs
  meet it at 30 ms, and at 60 ms one of the two still does: the droplet at 40 deg, whose dry twin is near its
  verge. The one at 60 deg ends at 0.70, as the reduced-size pair on that wall did (160 um, `_cpuX`: 0.66 at 60
  ms). On that wall, one pair each, the film speeds a droplet whose dry twin creeps near its verge and ends slower
  than one whose dry twin slides steadily.
- Sessions 19-21 (CPU, no bar): the liquid of these films holds a shear stress in the bulk, with no wall or free
  surface (the bulk shear section): at h/dx = 4 and dx = 100 um it sticks and slips at 8 Pa and slides at 17 Pa
  (at h/dx = 3 the yield stress is a fixed share of the pair-force pressure, so that it grows as 1 / dx; at h/dx = 4
  and dx = 50-200 um it lies below 0.44 % of that pressure). A film of 8 layers at h/dx = 4 and 1 g moves at 0.12 of Nusselt. The driving
  stress of a 10 uL droplet's weight along the wall over its footprint is 8.4 Pa at 50 degrees on the 90-degree wall
  (a hemisphere of R = 1.68 mm). At that stress and at the GPU pairs' resolution (h/dx = 4, dx = 80 um) the bulk
  sticks and slips: after the start-up swing it rang about zero and slipped once, out to 0.58 of the Newtonian
  speed, in 9.3 ms. Whether the yield stress is what slows the wet
  droplets has not been measured.
- Session 23: wet and dry droplets alike slide as plugs on their contact layer (the body-flow table below; the one
  exception, `_cpuT`'s wet droplet at 160 um on the 60-degree wall, shears after spreading flat), and the
  dry droplet's speed falls with refinement (10 uL at 50 deg: U ~ dx^0.78 over 200-80 um; the rough runs' smooth
  lane, 10 uL at 70 deg on the 60-degree wall, from 21-24 mm/s at 160 um to 9.6 at 80 um), so neither
  configuration refined so far has a speed converged in dx.
- Session 24: on lanes 1.78 times as long (15.4 mm, `_mu20_wet_len8`) the 90-degree wall's one-layer pairs end at
  0.60 (20 deg) and 0.60 (50 deg), against 0.61 and 0.73 on the 8.6 mm lanes of `_mu20_wet_film`; the wet bulk
  takes up about twice the share of particles (+23 % against +12 %). The far-film test still has nowhere to look:
  the bulk's footprint (99.5th percentile of |x - x_c|) is 6.1-6.2 mm at 0.5 ms and 7.0-7.6 mm of the lane's 7.7 mm
  half length from 6.5 ms, by our reading (session 24) set by film particles scattered above the cut (the files
  hold no per-particle positions). Session 25's reduced-size records (`_cpuY`, `_cpuZ`: the body as a linked
  cluster, and h-wide columns) read it otherwise there: the film gathers into a sheet about 3 dx high, its top
  above the cut, joined to the droplet over the whole lane.
- Session 26, the same pairs at full size with those records (`_mu20_wet_len8_body`, H100: bit for bit
  `_mu20_wet_len8`'s H200 run). The film is a sheet there too, 1.97-2.16 dx high in the lane's far half at the first
  sample and 3.9-6.2 dx from 15 ms, over the whole lane, moving at 0.59 and 0.88 U at the end; but the droplet's body stands apart from it
  (half length 2.4-2.6 mm from 10 ms against a lane half length of 7.7 mm), and about 3,000 particles of film lie
  beyond it at the end, at 0.58 / 0.83 U. Over the last 20 % of the run the body moves at 1.057 / 1.015 U, and body
  speeds wet / dry are 0.63 (20 deg) and 0.61 (50 deg) against 0.60 and 0.60 by the bulk: the wet droplet itself
  ends slower than its dry twin, so the film's share of the bulk does not make the bar's ratio fall below 1.
- Session 36, the same pairs again (`_mu20_wet_len8_body2`, H100, bit for bit in speeds) with the body taken at
  `analysis.cluster_link` (0.6 h) instead of 1.5 dx, which split the clumped liquid ("How the liquid's particles
  arrange themselves"): from 7-10.5 ms on the wet body spans the lane (19,498 / 19,538 of 19,955 / 19,979 bulk particles, half length
  7.68 mm), no film lies beyond it at the end, and the body speeds wet / dry are 0.599 / 0.596, the bulk's. So
  session 26's body that "stands apart" from the film from 10 ms on, and its 3,000 far-film particles at the end,
  came from the link: by then the film joins the droplet over the whole lane at full size too, and the wet droplet
  still ends slower than its dry twin.
- Session 24, CPU check of the measure (`validation/run_wet_bulk_check.py`, `wet_bulk_check_cpuA/B.json`: dx = 200 um,
  h = 3 and 4 dx, 10 uL at 50 deg, one layer, 90-degree wall, 30 ms; no bar). If the liquid above the cut far from
  the droplet were slow film, the wet U would read low. Split at the dry twin's footprint radius plus 2 h, 11-20 %
  of the wet bulk lies beyond it, at 0.0-1.3 dx above the cut, and moves at 0.64-0.98 (h = 3 dx) and 0.81-1.09
  (h = 4 dx) of the part near the droplet; the lane record's U is within 7 % (h = 3 dx, at 5 ms) and 2.6 % (h = 4 dx)
  of the near part, and within 0.6 % at 30 ms, where the wet / dry ratios are 1.11 and 1.23 by the record and 1.11
  and 1.22 by the near parts. At this size the liquid above the cut away from the droplet moves with it and does
  not bias the ratio; at full size (16.7 dx against 6.7 dx here) it was not measured."""
"""Findings on the side-by-side table (``wet_dry_overview``), written from it as measured."""


def body_flow(d: dict, k: int) -> dict | None:
    """Lane k's body flow over the second half of its run (samples at or after half the last sample's time), from
    the records of ``run_sliding_gpu.lane_record``: U, the mean of u_bulk [m/s]; ``slices``, the mean of each height slice's speed
    over U (the lowest slice first); ``foot``, the contact layer under the footprint over U; ``shear``, top slice
    minus bottom slice over U (0 for a rigid plug); ``rate`` [1/s], that difference over the distance between the
    two slices' centres, and ``viscous_stress`` = mu rate [Pa], the shear stress a Newtonian liquid would carry at
    that rate. None where the run holds no profile or U is not above
    ``PINNED_SPEED`` (a pinned body has no speed to divide by)."""
    t = np.array([s["time"] for s in d["samples"]])
    if not t.size:
        return None
    recs = [s["lanes"][k] for s, ti in zip(d["samples"], t) if ti >= 0.5 * t[-1] - 1e-12]
    if any("u_profile" not in r for r in recs):
        return None
    u = float(np.nanmean([r["u_bulk"] for r in recs]))
    if not u > PINNED_SPEED:
        return None
    with np.errstate(invalid="ignore"):
        slices = np.nanmean(np.array([r["u_profile"] for r in recs], dtype=float), axis=0) / u
        foot = float(np.nanmean([r.get("u_foot", math.nan) for r in recs])) / u
    # the mean shear rate across the body: the top and bottom slices' centres lie 4/5 of the span apart
    # (``PROFILE_SLICES`` = 5) between the cut, (layers + 1.5) dx above the wall, and the body's top
    span = float(np.nanmean([r["bulk_height"] for r in recs])) - (d["lanes"][k].get("film_layers", 0) + 1.5) * d["dx"]
    shear = float(slices[-1] - slices[0])
    rate = shear * u / ((1.0 - 1.0 / slices.size) * span) if span > 0 else math.nan
    return {"u": u, "slices": [float(x) for x in slices], "foot": foot, "shear": shear, "rate": rate,
            "viscous_stress": d["viscosity"] * rate, "samples": len(recs)}


def body_flow_section(w) -> list[dict]:
    """The droplet bodies' flow, lane by lane, in every sliding ensemble that records it (``body_flow``): does a
    droplet slide as one plug on its contact layer, or shear from the wall up as a Newtonian droplet would? Returns
    the rows (file, lane, flow)."""
    rows = []
    for tag in sliding_runs():
        d = json.loads((DATA / f"sliding_gpu{tag}.json").read_text())
        for k, lane in enumerate(d["lanes"]):
            f = body_flow(d, k)
            if f is not None:
                rows.append({"file": f"sliding_gpu{tag}.json", "run": d, "lane": lane, **f})
    if not rows:
        return rows
    n = len(rows[0]["slices"])
    w("### Droplet bodies: plug or shear?")
    w("")
    w(f"Over the second half of each run: the body (the lane's liquid above the bulk cut, as in the lane table) in {n} "
      "equal height slices from the cut to its top, each slice's mean x speed over the body's U; the contact layer "
      "under the footprint (below the cut: the film a wet droplet rides on, a dry droplet's own first layers) over U; "
      "shear = top slice minus bottom slice, over U; its rate is that difference over the distance between the two "
      "slices' centres, and mu times it the shear stress that rate carries in a Newtonian liquid. A rigid plug has 1 in every slice and shear 0; a Newtonian film "
      "on a no-slip wall (u ~ 2 z H - z^2) has slice means 0.28, 0.76, 1.12, 1.36 and 1.48 of its mean over 5 slices "
      "from the wall (shear 1.2), and a droplet's body starts 1.5 dx above the wall or its film, so it shears less. "
      "Pinned lanes (U at most 1 mm/s) are left out.")
    w("")
    w("| file | device | wall target [deg] | dx [um] | h / dx | V [uL] | alpha [deg] | film [layers] | U [mm/s] | "
      "slices / U (wall up) | contact layer / U | shear | rate [1/s] | mu rate [Pa] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        d = r["run"]
        device = card(d["device"])
        w(f"| {r['file']} | {device} | {d.get('target_contact_angle', 90.0):g} | {d['dx'] * 1e6:.0f} | {d['h_over_dx']:g} | "
          f"{r['lane']['volume_ul']:g} | "
          f"{r['lane']['inclination_deg']:g} | {r['lane'].get('film_layers', 0)} | {r['u'] * 1e3:.2f} | "
          + ", ".join(_or_dash(x, "{:.2f}") for x in r["slices"])
          + f" | {_or_dash(r['foot'], '{:.2f}')} | {_or_dash(r['shear'], '{:.2f}')} | {_or_dash(r['rate'], '{:.2g}')} | "
          f"{_or_dash(r['viscous_stress'], '{:.2g}')} |")
    w("")
    if BODY_FLOW_FINDINGS:
        w(BODY_FLOW_FINDINGS)
        w("")
    return rows


BODY_FLOW_FINDINGS = """Findings (written from the table above, as measured; CPU sessions 22-23, H200 session 23).

- Every sliding body but one is a plug. Its slices move at 0.87-1.16 of its mean speed, and top minus bottom slice
  is -0.05 to 0.25 of it, against 1.2 for a Newtonian film on a no-slip wall; at full size the largest shear is that
  of the slowest body (5 uL at 70 deg on the 60-degree wall, 1.44 mm/s: 0.25). The one that shears is the wet
  droplet on the 60-degree wall at reduced size (`_cpuT`, 160 um, 70 deg), spread over its film to a body cap
  angle of 16 deg: slices 0.94-1.28, shear 0.34, mu rate 0.61 Pa.
- The speed drops at the wall, between the body and its contact layer, which moves at 0.84-0.99 U at reduced size
  (CPU, 133-200 um) and 0.74-0.97 U at full size (80 um), where dry droplets' own first layers move at 0.78-0.97 U
  and wet droplets' films at 0.74-0.88 U.
- At full size the Newtonian stress the bodies' shear would carry is at most 0.14 Pa (wet, 10 uL at 50 deg, no wall
  repulsion), 1.7 % of the 8.4 Pa by which a 10 uL droplet's weight drives it along the 90-degree wall at 50 deg. So the
  shear inside the body carries under 2 % of the drive; the resistance sits at and below the contact layer (the
  drop of 1-26 % of U to it, and the wall's terms in the force tables of each ensemble, viscous among them). Podgorski's Ca ~ Bo sin(alpha) law comes from viscous dissipation in the wedge of a no-slip
  droplet, so a collapse on it here does not test that dissipation.
- Wet and dry bodies are plugs alike whatever their speed ratio (1.18, 0.94 and 0.80 at the end on the CPU, `_cpuJ`,
  `_cpuO`, `_cpuF`; 0.80-0.94 on the GPU's 90-degree wall and 1.6-3.5 on its 60-degree wall): the body's flow does not
  tell them apart, the contact layer's speed (0.74-0.93 U wet against 0.78-0.99 U dry, both sizes) hardly does.
- The dry plug's speed depends on the resolution: 10 uL at 50 deg on the 90-degree wall, h = 4 dx, wall repulsion
  0.01, ends at 65.7, 58.3, 49.6 and 32.7 mm/s at dx = 200, 160, 133 and 80 um (`_cpuJ`, `_cpuO`, `_cpuP`,
  `_mu20_wet`): U ~ dx^0.78 by a least-squares fit in log-log over the four. The sliding speeds, and the Ca of the
  Podgorski test, are not converged in dx at the spacings run."""
"""Findings on the body-flow table (``body_flow_section``), written from it as measured."""


def _ratio(a: float, b: float) -> float:
    return a / b if b != 0.0 and math.isfinite(b) else math.nan


BODY_KEYS = ("body_count", "u_body", "body_half_length", "footprint_half_length", "far_film_count", "u_far_film")
"""The lane records' body fields (``run_sliding_gpu.body_fields``, since session 25), with the percentile footprint
beside them; NaN in a sample that has none."""


def _last_fifth_mean(t, u) -> float:
    """Mean of ``u`` over the last 20 % of the time span of ``t``: the window of ``analysis.terminal_velocity``'s
    value, which gives U_wet / U_dry "at the end of the run"."""
    t, u = np.asarray(t, float), np.asarray(u, float)
    return float(np.nanmean(u[t >= t[-1] - 0.2 * (t[-1] - t[0])]))


def _body_text(r: dict, q: dict) -> str:
    """The wet lane's body at the end (``run_sliding_gpu.body_fields``: the largest linked cluster of the band's bulk)
    against its whole bulk, and the far film beyond the body's half length plus 2 h; the dry twin's body speed
    beside it. '' for files without the body fields."""
    if "body" not in r or "body" not in q:  # rows built without the body fields
        return ""
    b, bd = r["body"], q["body"]
    if not np.isfinite(b["u_body"]).any():
        return ""
    u_end, ud_end = r["u"][-1], q["u"][-1]
    text = (f"the body (largest linked cluster of the band's bulk) holds {b['body_count'][-1]:.0f} of the "
            f"{r['bulk'][-1]} bulk particles at the end and moves at {_or_dash(_ratio(b['u_body'][-1], u_end), '{:.3f}')} U "
            f"(dry twin {_or_dash(_ratio(bd['u_body'][-1], ud_end), '{:.3f}')}; body speeds wet / dry "
            f"{_or_dash(_ratio(_last_fifth_mean(r['t'], b['u_body']), _last_fifth_mean(q['t'], bd['u_body'])), '{:.3f}')} "
            f"over the last 20 % of the run, as U_wet / U_dry); its half length is {b['body_half_length'][-1] * 1e3:.2f} mm "
            f"(the bulk's 99.5th-percentile footprint {b['footprint_half_length'][-1] * 1e3:.2f} mm"
            + (f", the lane's half length {r['half_lane'] * 1e3:.2f} mm" if "half_lane" in r else "") + ")")
    far = b["far_film_count"]
    seen = np.flatnonzero(np.isfinite(far) & (far > 0))
    if math.isfinite(far[-1]) and far[-1] > 0:
        text += (f"; the film beyond it plus 2 h: {far[-1]:.0f} particles at {_or_dash(_ratio(b['u_far_film'][-1], u_end), '{:.2f}')} U "
                 f"at the end")
    else:
        text += ("; no film beyond it plus 2 h at the end"
                 + (f" (last seen at {r['t'][seen[-1]] * 1e3:.1f} ms)" if seen.size else ""))
    return text


def far_columns(count, top, u) -> dict:
    """The lane's columns (``run_sliding_gpu.column_profile``) in the half of the lane farthest from the droplet's
    highest column (circular distance over a quarter of the lane): their 90th-percentile heights' range [dx], their
    liquid's mean speed (particle-weighted) [m/s], and how many of all columns are empty or one layer thick (top
    under 1.5 dx)."""
    nb = len(top)
    t = np.array([math.nan if x is None else x for x in top], float)
    n = np.array(count, float)
    uu = np.array([0.0 if x is None else x for x in u], float)
    if not np.isfinite(t).any():  # an empty band
        return {"peak_top": math.nan, "far_columns": 0, "far_top": None, "far_u": math.nan, "thin": nb, "columns": nb}
    peak = int(np.nanargmax(t))
    dist = np.abs((np.arange(nb) - peak + nb // 2) % nb - nb // 2)
    far = dist > nb / 4.0
    occupied = far & (n > 0)
    return {"peak_top": float(t[peak]), "far_columns": int(far.sum()),
            "far_top": (float(np.min(t[occupied])), float(np.max(t[occupied]))) if occupied.any() else None,
            "far_u": float((n[occupied] * uu[occupied]).sum() / n[occupied].sum()) if occupied.any() else math.nan,
            "thin": int(np.sum(~(t >= 1.5))), "columns": nb}


def _column_text(r: dict) -> str:
    """The wet lane's columns at the start and end (``far_columns``): the liquid far from the droplet, its thickness
    and speed against U. '' for files without the column profile."""
    if len(r.get("columns", ())) < 2:
        return ""
    parts = []
    for (count, top, u), when, speed in zip(r["columns"], ("first sample", "end"), (r["u"][0], r["u"][-1])):
        f = far_columns(count, top, u)
        far = (f"{f['far_top'][0]:.1f}-{f['far_top'][1]:.1f} dx thick at {_or_dash(_ratio(f['far_u'], speed), '{:.2f}')} U"
               if f["far_top"] else "empty")
        parts.append(f"at the {when} {far}, lane-wide ({f['thin']} of {f['columns']} columns empty or one layer thick)")
    return ("the liquid in the lane's far half (h-wide columns more than a quarter lane from the droplet's highest, "
            "90th-percentile heights) is " + ", and ".join(parts))


def _shape_text(r: dict, q: dict) -> str:
    """The wet body's height and cap angle (first -> last sample) beside its dry twin's, where recorded (session 12 on);
    '' where not. The cap angle depends on where the cut plane lies, which differs between wet and dry lanes: its
    change along the run is what compares."""
    def arrow(row, key, scale, fmt):
        a, b = row[key][0] * scale, row[key][-1] * scale
        return f"{fmt.format(a)} -> {fmt.format(b)}" if math.isfinite(a) and math.isfinite(b) else ""

    h, hd = arrow(r, "bulk_height", 1e3, "{:.2f}"), arrow(q, "bulk_height", 1e3, "{:.2f}")
    if not (h and hd):
        return ""
    c, cd = arrow(r, "body_cap_angle", 1.0, "{:.0f}"), arrow(q, "body_cap_angle", 1.0, "{:.0f}")
    return (f"body height {h} mm (dry twin {hd} mm)"
            + (f", angle of the body's cap on the cut plane {c} deg (dry twin {cd} deg)" if c and cd else ""))


def _pairs_summary(w, pairs: list[dict]) -> None:
    """One line over the prewetted pairs of a prewetted study (the pairs with a pinned dry twin are stated above, one
    by one: they have no ratio to summarise)."""
    pairs = [x for x in pairs if not x.get("dry_pinned")]
    if not pairs:
        return

    def span(key, fmt):
        v = [x[key] for x in pairs if math.isfinite(x[key])]
        if not v:
            return "-"
        lo, hi = fmt.format(min(v)), fmt.format(max(v))
        return lo if lo == hi else f"{lo} to {hi}"

    faster = sum(x["peak_ratio"] > 1.0 for x in pairs)
    slower = sum(x["end"] < 1.0 for x in pairs)
    until = span("faster_until_ms", "{:.1f}")
    w(f"- Over the {len(pairs)} pairs: the wet droplet is faster than its dry twin after 2 ms in {faster} (largest "
      f"ratios {span('peak_ratio', '{:.2f}')} at {span('peak_ms', '{:.1f}')} ms"
      + (f", faster until {until} ms" if until != "-" else "") + ")"
      + (f" and slower at the end in {slower}" if slower else " and faster at the end in all")
      + f" (ratios {span('end', '{:.2f}')}). The bulk count changes by "
      f"{span('gain', '{:+.1%}')} (dry twins {span('gain_dry', '{:+.1%}')}; the bulk starts above the film, so a thicker "
      f"film starts it smaller); the lane's particles outside the bulk move at {span('rest_end', '{:.2f}')} U at the end, "
      f"the dry twins' feet at {span('rest_end_dry', '{:.2f}')} U: most of the film moves with the droplet rather than "
      f"lying at rest" + (f" (the film away from the droplet: {span('film_end', '{:.2f}')} U)" if any(
          math.isfinite(x["film_end"]) for x in pairs) else
          " (the far film was looked for in these samples, but that run's test, outside the largest distance of any"
          " bulk particle from the droplet's centre, found none in any sample; the test now looks in a band clear of the"
          " film's side edges)" if any(x["film_seen"] == 0 and not x["film_band"] for x in pairs) else
          " (no film particle was found ahead of or behind the droplet in the band clear of the lane's sides)"
          if any(x["film_seen"] == 0 for x in pairs) else
          " (the far film was found in some samples but not in the last)" if any(x["film_seen"] for x in pairs) else
          " (these samples hold lane means only, not the film apart)") + ". Taking up the film costs "
      f"{span('uptake_mean', '{:.1%}')} of the driving weight on average after 1 ms (at most {span('uptake_max', '{:.0%}')}"
      f" for a moment)" + ((", " + ("too little to explain" if _uptake_too_small(pairs) else "comparable to the shortfall of")
                            + f" a wet droplet that ends {span('end', '{:.2f}')} times as fast as its twin.") if slower else "."))


def _uptake_too_small(pairs: list[dict]) -> bool:
    """Whether the film's momentum uptake (the mean ratio to the drive) stays below half of every slower pair's
    shortfall 1 - U_wet / U_dry at the end."""
    slow = [x for x in pairs if x["end"] < 1.0 and math.isfinite(x["uptake_mean"])]
    return bool(slow) and all(x["uptake_mean"] < 0.5 * (1.0 - x["end"]) for x in slow)


def oscillation_section(w, laplace_c4: float) -> str:
    """The l = 2 test (model.md sec. 8 (b)); returns a one-line status for the test table."""
    p = DATA / "oscillation_gpu_hdx4.json"
    if not p.exists():
        return "not run"
    plt = _plt()
    d = json.loads(p.read_text())
    t = np.array(d["times"])
    w("### l = 2 oscillation of a free droplet (GPU, h/dx = 4)")
    w("")
    w("`validation/run_oscillation_gpu.py`: a free droplet relaxes (1500 damped steps), gets the l = 2 velocity field")
    w("v = A (-x, -y, 2 z) about its centre (A = 5 % of the expected omega), and the shape measure D")
    w("(`analysis.l2_shape_measure`: 0 for a sphere, > 0 prolate) is sampled 40 times per expected period.")
    w("")
    fig, ax = plt.subplots(figsize=(5.8, 4.0))
    status = []
    for dr in d["droplets"]:
        s = np.array(dr["shape"])
        i = int(np.argmax(s))
        try:
            zc = analysis.oscillation_period(t[i:], s[i:], method="zero_crossing")
            zc_txt = f"{zc.period * 1e3:.1f} +- {zc.period_error * 1e3:.1f} ms"
            sig = analysis.sigma_from_l2_period(zc.period, d["density"], dr["radius"])
        except ValueError as e:
            zc_txt, sig = f"none ({e})", math.nan
        fit = dr.get("error") or f"T = {dr['period'] * 1e3:.2f} ms"
        w(f"- R = {dr['radius_over_h']:g} h (N = {dr['count']}, R = {dr['radius'] * 1e3:.2f} mm): expected period "
          f"{dr['expected_period'] * 1e3:.1f} ms (Laplace C = {laplace_c4:.4g}); D before the kick "
          f"{s[0]:.4f}, peak {s.max():.4f} at {t[i] * 1e3:.1f} ms, mean over the last quarter {s[3 * len(s) // 4:].mean():.4f}; "
          f"damped-cosine fit: {fit}; zero crossings after the peak: {zc_txt} "
          f"(sigma = rho R^3 omega^2 / 8 = {sig:.3g} N/m if it were the capillary mode).")
        status.append(f"R = {dr['radius_over_h']:g} h: no capillary oscillation (zero-crossing period {zc_txt} vs "
                      f"{dr['expected_period'] * 1e3:.1f} ms expected; permanent D = {s[3 * len(s) // 4:].mean():.3f})")
        ax.plot(t * 1e3, s, marker=".", label=f"R = {dr['radius_over_h']:g} h")
    w("")
    w("Without the clamp the droplet does not ring as a liquid: it overshoots once, rings at less than half the expected period, is")
    w("damped within about two cycles and keeps a permanent prolate deformation (D does not return to its")
    w("pre-kick value), and even before the kick the relaxed droplet is not a sphere (D = 0.015). The CPU checks")
    w("at R = 3 h (below) are as heavily damped; one went back to its pre-kick shape, the other kept a larger")
    w("deformation, and neither was spherical before the kick (D = 0.010-0.016). That is how an elastic or")
    w("plastic body responds: after the relaxation the particles hold a frozen arrangement that carries")
    w("shear stress. This bears on the Laplace test (its interior stress need not be the capillary pressure alone,")
    w("which would explain the factor-3 outliers at R = 6 h) and on the contact-angle hysteresis above; neither")
    w("calibration can be trusted until the relaxed state is shown to relax shear stress.")
    w("")
    pc = DATA / "oscillation_gpu_hdx4_clamp.json"
    if pc.exists():
        c = json.loads(pc.read_text())
        tt = np.array(c["times"])
        for dr in c["droplets"]:
            s_ = np.array(dr["shape"])
            i = int(np.argmax(s_))
            w(f"- With the negative-pressure clamp (same run, {c['device']}): R = {dr['radius_over_h']:g} h: D before the kick "
              f"{s_[0]:.4f}, peak {s_.max():.4f} at {tt[i] * 1e3:.1f} ms, lowest after it {s_[i:].min():.4f}, last quarter "
              f"{s_[3 * len(s_) // 4:].mean():.4f}; fit: {dr.get('error') or 'T = %.2f ms' % (dr['period'] * 1e3)}. At full size the "
              "clamp does not make the droplet ring either: it swings once just through the sphere and settles at D = 0.004 "
              "(without the clamp it stayed at 0.027).")
            status.append(f"with the clamp: one swing, no ringing (last-quarter D = {s_[3 * len(s_) // 4:].mean():.3f})")
            ax.plot(tt * 1e3, s_, marker=".", label=f"R = {dr['radius_over_h']:g} h, clamp")
        w("")
    variants = sorted(DATA.glob("oscillation_cpu_hdx3*.json"))
    if variants:
        w("Model options against the l = 2 response (CPU, h/dx = 3, `run_oscillation_gpu.py --device cpu --param ...`;")
        w("the kick and sampling as above; sigma_l2 = rho R^3 (omega^2 + gamma^2) / 8 from the damped-cosine fit after the peak):")
        w("")
        w("| options | R/h | c [m/s] | before the kick | D before | peak | lowest after the peak | last quarter | zero-crossing period [ms] | fit period [ms] | sigma_l2 [N/m] | expected period [ms] |")
        w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for q in variants:
            c = json.loads(q.read_text())
            dr = c["droplets"][0]
            s_ = np.array(dr["shape"])
            tt = np.array(c["times"])
            i = int(np.argmax(s_))
            try:
                zc = analysis.oscillation_period(tt[i:], s_[i:], method="zero_crossing")
                zt = f"{zc.period * 1e3:.2f} +- {zc.period_error * 1e3:.2f}"
            except ValueError:
                zt = "none"
            try:
                ft = analysis.oscillation_period(tt[i:], s_[i:])
                g = ft.damping_rate if math.isfinite(ft.damping_rate) else 0.0
                fp = f"{ft.period * 1e3:.2f} +- {ft.period_error * 1e3:.2f}"
                sg = f"{analysis.sigma_from_l2_period(ft.period, c['density'], dr['radius'], damping_rate=g):.3g}"
            except ValueError:
                fp, sg = "none", "-"
            opts = ", ".join(c.get("overrides", [])) or "defaults"
            before = f"{c['relax_steps']} damped" + (f" + {c.get('settle_steps', 0)} undamped" if c.get("settle_steps") else "")
            w(f"| {opts} | {dr['radius_over_h']:g} | {('%.1f' % c['sound_speed']) if 'sound_speed' in c else 'c_min'} | {before} | "
              f"{s_[0]:.4f} | {s_.max():.4f} | {s_[i:].min():.4f} | {s_[3 * len(s_) // 4:].mean():.4f} | {zt} | {fp} | {sg} | "
              f"{dr['expected_period'] * 1e3:.2f} |")
        w("")
        w("Only the negative-pressure clamp (`clamp_negative_pressure`, model.md sec. 3, off by default) gives a")
        w("liquid-like response: the droplet swings through the sphere (D < 0), rings for about four cycles and")
        w("comes to rest near D = 0 (at R = 3 h and 4 h); with every other option it stays deformed. But its periods")
        w("(3.0 ms at R = 3 h, 3.5 ms at 4 h) do not scale as R^1.5 and give sigma_l2 = 0.45 and 0.73 N/m: at these")
        w("sizes the ringing is not the capillary mode alone. The clamp is the lead to follow (full-size l = 2 and")
        w("Laplace runs with it on the GPU) before any calibration is adopted.")
        w("")
    rows = []
    for k in (0, 1):
        q = DATA / f"sessile_cpu_clamp{k}.json"
        if q.exists():
            c = json.loads(q.read_text())
            by: dict = {}
            for a in c["angles"]:
                by.setdefault(a["ratio"], []).append(a)
            for r, pts in sorted(by.items()):
                pts = sorted(pts, key=lambda p: p["initial_angle"])
                rows.append(f"| {'on' if k else 'off'} | {r:g} | {pts[0]['theta']:.1f} (start {pts[0]['initial_angle']:.0f}) | "
                            f"{pts[-1]['theta']:.1f} (start {pts[-1]['initial_angle']:.0f}) | {pts[-1]['theta'] - pts[0]['theta']:.1f} |")
    if rows:
        w("Sessile droplets with and without the clamp (CPU, `validation/run_sessile_clamp_cpu.py`: R = 8 dx, h/dx = 3,")
        w("water, starts 30 degrees either side of Young-Dupre, 10 ms of settling, 2 ms window):")
        w("")
        w("| clamp | s_fs/s_ff | from the low start [deg] | from the high start [deg] | high - low [deg] |")
        w("| --- | --- | --- | --- | --- |")
        for r in rows:
            w(r)
        w("")
        w("The clamp does not change the sessile result: at ratio 0.5 both starts meet either way, at 0.7 the")
        w("droplet started spread stays spread (34-37 deg) while the one started steep comes down to 64-66 deg.")
        w("")
    lc = DATA / "laplace_cpu_clamp_hdx3.json"
    if lc.exists():
        c = json.loads(lc.read_text())
        w("Laplace test with the clamp (CPU, h/dx = 3, one batch, same schedule as the GPU Laplace runs): " + "; ".join(
            f"R = {p['radius_over_h']:g} h (N = {p['count']}): P_mech = {p['pressure']:.4g} +- {p['pressure_error']:.2g} Pa, "
            f"sigma = {p['sigma']:.4g} N/m, C = {p['coefficient']:.4g}" for p in c["points"])
            + ". The pressure grows with R, against the Laplace law: at these sizes the clamped model does not pass it either.")
        w("")
    lt = DATA / "calibration_cpu_hdx3_clamp.json"
    if lt.exists():
        t = CalibrationTable.load(lt)
        w("The same with the clamp at the model's radii (CPU, h/dx = 3, `run_calibration_gpu.py --device cpu --clamp "
          "--radii 6 8`): " + "; ".join(
              f"R = {p.radius_over_h:g} h (N = {p.count}): P_mech = {p.pressure:.4g} +- {p.pressure_error:.2g} Pa, "
              f"sigma = {p.sigma:.4g} N/m, C = {p.coefficient:.4g}" for p in t.laplace)
          + ". Here P falls with R, but more slowly than 1/R (R P would be constant): C still differs by "
          f"{abs(t.laplace[-1].coefficient / t.laplace[0].coefficient - 1) * 100:.0f} % between the two radii.")
        w("")
    for ar in sorted(DATA.glob("arrest_cpu*.json")):
        a = json.loads(ar.read_text())
        w(f"Particle mobility of a relaxed free droplet (`validation/run_arrest.py`, {a['device']}, R = {a['radius_over_h']:g} h, "
          f"h/dx = {a['h_over_dx']:g}, {a['count']} particles, negative-pressure clamp "
          f"{'on' if a.get('clamp_negative_pressure') else 'off'}):")
        w("")
        w("| state | mean displacement from the lattice site [dx] | mean-square displacement since the relaxation [dx^2] | nearest spacing [dx] |")
        w("| --- | --- | --- | --- |")
        for r in a["rows"]:
            w(f"| {r['label']} | {r['mean_displacement_from_lattice_dx']:.3f} | {r['msd_since_relaxation_dx2']:.3f} | "
              f"{r['nearest_spacing_mean_dx']:.3f} +- {r['nearest_spacing_std_dx']:.3f} |")
        w("")
        ps = a["rows"][0].get("pressure")
        if ps:
            w(f"EOS pressure after the relaxation: free-surface particles ({ps['surface']['count']}) median "
              f"{ps['surface']['P_median']:.0f} Pa (10-90 %: {ps['surface']['P_p10']:.0f}-{ps['surface']['P_p90']:.0f}), "
              f"n/n0 = {ps['surface']['n_over_n0_median']:.3f}; bulk ({ps['bulk']['count']}) median {ps['bulk']['P_median']:.0f} Pa "
              f"({ps['bulk']['P_p10']:.0f}-{ps['bulk']['P_p90']:.0f}), n/n0 = {ps['bulk']['n_over_n0_median']:.3f}; pair-cohesion "
              f"scale |P_pf| = {ps['pair_cohesion_scale']:.0f} Pa.")
            w("")
        w("")
    w("Without the clamp the relaxation leaves the lattice (1.1 dx mean displacement) for a disordered packing")
    w("whose nearest spacing is 0.7 dx (particles pair up closer than the lattice spacing); with it the particles")
    w("stay nearer their sites (0.3 dx). In both the mean-square displacement grows ever more slowly afterwards.")
    w("An SPH liquid at rest has no thermal motion, so this mobility test does not tell liquid from solid; the")
    w("l = 2 response above does. The pressures rule out one suspect, a tensile surface layer (negative EOS")
    w("pressure where the summation density falls at the free surface): after the relaxation the pair attraction")
    w("has packed the surface layer to n = n0, its pressure is positive (about half the bulk's) with or without")
    w("the clamp, so the clamp is idle at rest. The bulk pressure scatters from particle to particle by about")
    w("+-1.5 kPa, some ten times the Laplace pressure the probe has to resolve (2 sigma / R ~ 160 Pa here).")
    w("")
    ax.set_xlabel("t after the kick [ms]")
    ax.set_ylabel("l = 2 shape measure D [-]")
    ax.set_title("Free droplet after an l = 2 kick (h/dx = 4)")
    ax.legend(fontsize=7)
    save_figure(fig, "oscillation_gpu.png")
    w("![oscillation](oscillation_gpu.png)")
    w("")
    return "; ".join(status)


def lane_data(name: str) -> dict | None:
    """validation/data/{name}_cuda.json (full size) if there, else {name}_cpu.json, else None."""
    for p in (DATA / f"{name}_cuda.json", DATA / f"{name}_cpu.json"):
        if p.exists():
            return json.loads(p.read_text())
    return None


def rough_section(w) -> str:
    """Test 6 (rough vs smooth walls) from rough_cpu.json / rough_cuda.json; returns a status line."""
    d = lane_data("rough")
    if d is None:
        return "not run"
    plt = _plt()
    if "final" not in d:
        return "run incomplete"
    t = np.array([e["time"] for e in d["samples"]])
    w(f"### Rough vs smooth walls (test 6; {d['device']}, reduced size; session 1)")
    w("")
    w(f"The first session's run, kept as measured (`validation/run_rough.py` of commit f3a9e3b, since "
      f"replaced by `run_rough_gpu.py`, above): one lane per RMS amplitude of a self-affine wall (H = {d['hurst']}, the same patch scaled), "
      f"{d['volume_ul']:g} uL water droplets ({d['counts'][0]} particles, h = {d['h_over_dx']:g} dx, dx = {d['dx'] * 1e6:.0f} um) on "
      f"a {d['inclination_deg']:g} deg incline, target angle 90 deg, {t[-1] * 1e3:.1f} ms after the relaxation ({d['wall_s']:.0f} s).")
    w("")
    w("| RMS [dx] | RMS [um] | U(end) [m/s] | U_inf [m/s] | distance [mm] | U / U_smooth (end) | 2 atan(H/a) against z = 0 at the end [deg] |")
    w("| --- | --- | --- | --- | --- | --- | --- |")
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    u_s = None
    parts = []
    for k, r in enumerate(d["rms_dx"]):
        u = np.array([e["lanes"][k]["u"] for e in d["samples"]])
        pl = analysis.terminal_velocity(t, u)
        if u_s is None:
            u_s = pl.value
        th = d["final"][k].get("theta_2atan", math.nan)
        dist = float(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(t)))
        w(f"| {r:g} | {r * d['dx'] * 1e6:.0f} | {pl.value:.4g} | {pl.asymptote:.4g} | {dist * 1e3:.2f} | {pl.value / u_s:.3f} | {th:.1f} |")
        parts.append(f"RMS {r:g} dx: U/U_smooth = {pl.value / u_s:.2f}")
        ax.plot(t * 1e3, u, label=f"RMS {r:g} dx")
    w("")
    w("At this size and run length the rough lanes are transient-dominated and say nothing yet about sliding")
    w("on rough walls: every rough-lane droplet accelerated *up* the slope (toward -x, faster for larger RMS)")
    w("for about 3 ms while the smooth-wall droplet slid down and slowed. All lanes carry the same patch")
    w("shape, so the droplets are moving to a favoured place on it (a concave region, where a fluid particle")
    w("has more wall neighbours and so more adhesion), with a force several times the downslope gravity.")
    w("2 atan(H/a) uses the contact layer above z = 0, which is not a contact angle on a rough wall.")
    w("")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("droplet centre-of-mass velocity along the slope [m/s]")
    ax.set_title("Rough vs smooth walls (one lane each, one run)")
    ax.legend(fontsize=7)
    save_figure(fig, "rough_walls.png")
    w("![rough walls](rough_walls.png)")
    w("")
    return (f"{d['device']}, reduced size ({d['volume_ul']:g} uL, {t[-1] * 1e3:.0f} ms), transient only: " + "; ".join(parts)
            + " (rough-lane droplets moved up the slope, see below)")


ROUGH_FINDINGS: dict[str, str] = {"_0": """Findings (written from the table above, as measured; H200, session 24).

- `_cpuC` / `_cpuD` at full size, on both seeds: 10 uL droplets at rest on a horizontal wall (target 60 deg),
  started at 40 and at 80 deg (14 lanes, 272 s). Every droplet's shape had settled by 15 ms: its body's cap angle
  stays within 0.6 deg over 15-30 ms. The centres of mass still drift over the second half, at up to 0.34 mm/s
  on RMS 40 um, 0.44 on 80 um and 1.32 on 160 um (0.20 on the smooth wall), and moved -0.04 to 0.14 mm in all.
- The apparent angle (cap fit against the mean plane) depends on the start on every wall. From the 40- and
  80-degree starts: smooth 39.9 and 68.3 deg (28.4 apart), RMS 40 um 41.2 / 65.2 and 41.4 / 63.8 (24.0, 22.4; seeds 0
  / 1), RMS 80 um 43.9 / 63.4 and 44.9 / 60.1 (19.5, 15.2), RMS 160 um 51.6 / 61.1 and 49.5 / 58.7 (9.5, 9.2). As at
  reduced size, the rougher the wall the closer the two starts end, but less so: `_cpuD`'s gaps were 24, 16, 3.4
  and 1.5 deg.
- Each pair brackets its patch's Wenzel angle (60.0, 59.5-59.6, 58.2-58.4 and 53.5-54.0 deg), and every bracket
  is wider than the 0.4-6.5 deg by which Wenzel's law moves the angle: without an anneal the smooth wall's own
  angle is not established here, so these runs cannot test the law. The symmetry-plane angles of one droplet
  differ by up to 23 deg on RMS 160 um (60.5 / 83.8), where the contact line sits on asperities.""",
    "_70": """Findings (written from the tables above, as measured; H200, session 23).

- At full size (dx = 80 um, h = 4 dx) every rough patch all but stopped the 10 uL droplet at 70 deg on the 60-degree
  wall by the second half of the 30 ms run (in the first 15 ms the RMS 80-160 um droplets moved 0.11-0.23 mm, as far
  as the smooth lane's 0.12 mm or farther, then stopped): over the second half it moved at 0.03 and 0.08 (RMS 40 um), 0.06 and 0.07 (80 um), 0.06 and
  -0.04 (160 um) of the smooth lane's 9.6 mm/s (seeds 0 and 1), 0.04-0.22 mm in all against 0.26 mm on the smooth
  wall. At reduced size (160 um, four seeds) RMS 40 um gave anything from a stop to the smooth speed (0.00-1.09);
  here both seeds stop it. These are not the CPU runs' patches (a seed's patch depends on its grid, about dx / 2, and on the
  lane's size; RMS slope 0.16-0.17 at 40 um, 0.32-0.33 at 80, 0.64-0.67 at 160), and the 80 um lattice resolves a
  patch in twice as many steps as the 160 um one, so the two sizes do not see the same wall.
- The smooth lane moved at 9.6 mm/s over the second half (10.5 at the end; crit60e's 10 uL lane at 70 deg: 9.4 at
  the end), against 21.4-24.4 mm/s over the second half at 160 um: as on the 90-degree wall, the dry droplet's speed falls as the lattice is refined.
- On every patch the wall's pressure holds the droplet back (-3.8 to -14.5 of the drive) and its pairwise
  attraction pushes it on (+3.0 to +13.6): at reduced size the two took these roles on one patch of four. The net
  wall force is -0.96 to -1.01 of the drive: the droplets are held, in balance.
- The apparent angles against the mean plane stay near the smooth wall's: cap fits 55.1-60.3 deg (smooth 59.0),
  advancing / receding 54.7-64.2 / 54.0-69.2 deg. Wenzel's angle for these patches is 53.5-59.6 deg; at RMS 160 um
  the cap fits (58.3 and 55.1) lie 1.1-4.8 deg above it; 58.3 lies within the smooth wall's own spread of
  advancing and receding angles (56.4-60.5), 55.1 1.3 deg below it.""",
    "_cpuA": """Findings (written from the table above, as measured; this machine's CPU, session 16; reduced size, no bar).

- Roughness slows the 10 uL droplet at 70 deg on the 60-degree wall, and from RMS 80 um (0.5 dx here, RMS slope 0.33)
  it all but stops it. Over the run's second half the smooth-wall droplet moved 0.32 mm (21.4 mm/s); on RMS 40, 80
  and 160 um it moved 0.209, 0.022 and -0.005 mm: U / U_smooth = 0.67, 0.07 and -0.01.
- The rough-lane droplets first speed up like the smooth one or faster (peaks of 29, 33 and 52 mm/s at 3-7 ms against
  its 28.5: they start on the highest asperities under them and settle into the roughness), then are caught: on RMS
  80 um the speed falls to 0 by 15.5 ms and then sticks and slips between -2 and +7 mm/s; on RMS 160 um the droplet
  stops at 10 ms, swings back (-13 mm/s at 12.5 ms) and creeps at -4 to +1 mm/s over the second half. On RMS 40 um
  it slows (9-24 mm/s in the second half) without stopping.
- What holds them: the wall's pressure pushes the droplet down the slope with 0.5, 2.1 and 7.8 times the drive (RMS 40,
  80, 160 um; on the smooth wall it resists with -0.32) and its pairwise attraction pulls it back with -1.1, -3.4 and
  -8.8 times the drive; viscous friction falls to 0 as the droplet stops. The liquid presses on the asperities' flanks
  and clings to them, and the difference of two forces several times the weight is what pins it.
- The apparent angles against the lane's mean plane open with the amplitude: advancing / receding 63.5 / 57.9 deg on
  the smooth wall (cos(rec) - cos(adv) = 0.085), 79.5 / 43.9 deg on RMS 160 um (0.54), the hysteresis that a pinned
  droplet on a rough wall should show. Wenzel's r of these patches is 1.01-1.19 (Wenzel angle 59.5-53.5 deg): the
  droplets are held by the pinning, not by a shift of the equilibrium angle.
- The same smooth droplet in `_cpuB` moved at 23.6 mm/s over the second half, 10 % faster than here: that is the
  scatter between two runs of the same lane (other lanes, other summation order), so ratios within 0.1 of 1 are not
  resolved.""",
    "_cpuB": """Findings (written from the table above, as measured; this machine's CPU, session 16; reduced size, no bar).

- `_cpuA` on another patch (seed 1). On RMS 80 and 160 um the droplets stop by 15-19 ms and stick and slip after it
  (between -2 and +5 mm/s); on RMS 40 um the droplet slows steadily from 33 mm/s at 3.5 ms and stops at 23.5 ms.
  Over the second half they moved 0.059, 0.039 and 0.025 mm (RMS 40, 80, 160 um) against 0.353 mm on the smooth wall:
  U / U_smooth = 0.15, 0.09 and 0.08.
- Between the two patches the ratio at RMS 40 um differs by a factor of four (0.67 and 0.15): in 30 ms a droplet
  moves less than a footprint radius (0.1-0.5 mm against 2.15 mm), so each lane samples one place of its patch, and
  whether it is caught depends on what lies under it. A speed on a rough wall needs longer lanes and runs, or more
  seeds, than these; the full-size runs carry two seeds (`rough_gpu_70.json`; the horizontal `rough_gpu_0.json`, session 24).
- Here too the wall's pressure pushes down the slope (+1.2, +3.5, +1.5 drives) and the pairwise attraction holds
  (-2.2, -4.3, -2.1); the hysteresis at the end is small (|cos(rec) - cos(adv)| <= 0.08): these droplets stopped where
  the pinning balanced them, not at the largest hysteresis the wall can hold.""",
    "_cpuC": """Findings (written from the table above, as measured; this machine's CPU, session 16; reduced size, no bar).

- Droplets started flat (40 deg) on a horizontal wall, on seed 0's patches sized for a 40-degree cap (so they are
  `_cpuD`'s patches, not `_cpuA`'s). On the smooth wall the droplet stays where it started (cap fit 40.8 deg after
  20 ms): a wetting droplet started spread does not retract without an anneal, as in the calibration. On the rough
  patches it ends steeper: 43.3, 50.9 and 48.4 deg on RMS 40, 80 and 160 um. The comparison with `_cpuD` is in its
  findings.""",
    "_cpuD": """Findings (written from the tables above and `_cpuC`'s, as measured; this machine's CPU, session 16; reduced size, no
bar).

- The same patches as `_cpuC`, droplets started steep (80 deg). The apparent angles (cap fit against the lane's mean
  plane) after 20 ms, from the 40- and 80-degree starts: smooth wall 40.8 and 64.6 deg (24 deg apart), RMS 40 um 43.3
  and 59.0 (16 apart), RMS 80 um 50.9 and 54.3 (3.4 apart), RMS 160 um 48.4 and 49.9 (1.5 apart). On the smooth wall
  the two starts bracket the angle and pin there; the rougher the wall, the closer the two starts end, at about
  50 deg on RMS 80-160 um.
- Wenzel's law with these patches' r (1.045 and 1.164) moves an angle of the smooth wall's bracket, 40.8-64.6 deg, to
  37.7-63.4 and 28.2-60.0 deg: the rough-wall angles lie inside, and the law cannot be tested more sharply here,
  since the smooth wall's own angle is not established (its starts stay 24 deg apart; the annealed calibration
  settles such starts, at water's viscosity and R = 16 dx).
- With no drive, every rough-lane droplet moved along the lane while it settled: its centre of mass by -0.10 to
  -0.32 mm, at up to 62 mm/s (RMS 160 um, 80-degree start), then stopped (all but one: RMS 80 um from the 40-degree
  start still crept at -4 mm/s over the second half); the smooth-lane droplets moved 0.00 and
  -0.05 mm. The patch pushes a droplet sideways toward a place it favours with forces of the order of the drive at
  70 deg, where the smooth droplet slid at 21-24 mm/s (`_cpuA`, `_cpuB`). That the droplets on rough walls unpin
  from their start and meet near one angle goes with that motion; it is the reading these runs suggest, not a
  measurement of what frees them.""",
    "_cpuE": """Findings (written from the table above, as measured; this machine's CPU, session 21; reduced size, no bar).

- `_cpuA` on a third patch (seed 2). On RMS 40 um the droplet kept up with the smooth one (1.09 over the second half,
  1.00 at the end; 16.7-33.0 mm/s over the second half against 22.8-27.9); on RMS 80 um it peaked at 14.8 mm/s at 5.5
  ms, stopped by 10 ms and stayed (-2.8 to +0.6 mm/s after it); on RMS 160 um it first swung up the slope (to -24.1
  mm/s at 7 ms), then slid down it without stopping over the second half (1.8-18.0 mm/s, 0.33). On this patch the
  larger amplitude holds the droplet less than the middle one.
- As on seeds 0 and 1, the wall's pressure pushes down the slope (+2.0, +2.9, +6.8 drives) and the pairwise
  attraction holds (-2.1, -3.7, -6.9).""",
    "_cpuF": """Findings (written from the table above, as measured; this machine's CPU, session 21; reduced size, no bar).

- `_cpuA` on a fourth patch (seed 3). Every rough-lane droplet first outran the smooth one (peaks of 40.9, 45.3 and
  56.5 mm/s at 5-8 ms, against its 28.8 at 19.5 ms) and then stopped: on RMS 80 and 160 um within 1 mm/s of zero
  from 16.5 and 25.6 ms, on RMS 40 um after swinging back up the slope (-3.6 mm/s at 18 ms) within 1 mm/s from 27.1
  ms. U / U_smooth = 0.00, 0.03 and 0.09 over the second half.
- Here the two large terms hold with the opposite signs: the wall's pressure resists (-2.4, -3.8, -7.7 drives) and the
  pairwise attraction pulls down the slope (+1.6, +3.3, +7.6); with the viscous and repulsion terms the wall's force
  again adds up to -1.00 to -1.03 drives. The three lanes carry one patch scaled, so this is one patch on which the
  two terms swap roles against seeds 0-2; why they do was not measured."""}
"""Findings per rough-lane ensemble (keyed by the file's tag), written from its table when it was measured."""

ROUGH_SEED_FINDINGS = """Findings (written from the table above, as measured; this machine's CPU, sessions 16 and 21; reduced size, no
bar).

- Over four patches, RMS 80 um (0.5 dx, RMS slope 0.29-0.33) all but stopped the droplet on every one (-0.02 to
  0.09, mean 0.04 +- 0.05). RMS 40 um (0.25 dx) gave anything from a stop to the smooth wall's speed (0.00-1.09, mean
  0.48 +- 0.50), and RMS 160 um (1 dx) a stop, a creep or a slide at a third of the smooth speed (-0.01 to 0.33,
  mean 0.12 +- 0.15). The means are not monotone in the amplitude, but the difference between 160 and 80 um (0.08)
  is within the 160 um seeds' standard deviation (0.15).
- The smooth lane of the four runs moved at 21.4-24.4 mm/s over the second half (the fastest 14 % above the
  slowest), so the rough lanes' ratios lie far outside that scatter except where they are near 1.
- At this size a droplet moves less than a footprint radius in 30 ms, so each lane samples one place of its patch;
  four seeds give the spread of what a patch does, not a speed on a rough wall. The full-size inclined run
  (`rough_gpu_70.json`, the GPU rows above: two seeds) ran in session 23; the horizontal one (`rough_gpu_0.json`)
  ran in session 24."""


ROUGH_MIN_SAMPLES = 15
"""Fewest samples a rough-lane run needs for a speed: terminal_velocity's windows need 3 samples each."""


def rough_lanes_runs() -> list[tuple[str, dict]]:
    """(tag, record) of every validation/data/rough_gpu{tag}.json (``run_rough_gpu.py``), full-size runs first."""
    runs = [(p.stem[len("rough_gpu"):], json.loads(p.read_text())) for p in sorted(DATA.glob("rough_gpu*.json"))]
    return sorted(runs, key=lambda r: (r[1]["device"].startswith("cpu"), r[0]))


def rough_lane_travel(d: dict, k: int) -> tuple[float, float]:
    """(distance [m], U(2nd half) [m/s]) of lane k of a rough-lane ensemble: how far its centre of mass moved along
    the lane over the run, and over the run's second half divided by that time (nan without two samples there)."""
    t = np.array([e["time"] for e in d["samples"]])
    x = np.array([e["lanes"][k]["com_x"] for e in d["samples"]])
    ok = np.isfinite(x)  # a sample without bulk has no centre: left out of the distance
    com = np.unwrap(x[ok], period=d["length"])
    tk = t[ok]
    half = int(np.searchsorted(tk, 0.5 * (t[0] + t[-1])))
    u_half = float((com[-1] - com[half]) / (tk[-1] - tk[half])) if half < tk.size - 1 else math.nan
    return (float(com[-1] - com[0]) if com.size else math.nan), u_half


def _rough_setup(d: dict, lane: dict) -> tuple:
    """What a rough lane's speed ratio depends on besides its patch: device kind, spacing, droplet, wall, drive, run."""
    return (d["device"].startswith("cpu"), d["dx"], d["h_over_dx"], d["volume_ul"], d["viscosity"], d["target_contact_angle"],
            round(d["t_end"], 6), lane["inclination_deg"], lane.get("start_angle", d["target_contact_angle"]))


def rough_seed_summary(w, runs: list[tuple[str, dict]]) -> str:
    """U(2nd half) / smooth of inclined rough lanes across patches (seeds) of one set-up (:func:`_rough_setup`), each
    ratio to the smooth lane of its own ensemble: per RMS amplitude the ratio of every seed, their mean and sample
    standard deviation. Set-ups with one seed are left out. Returns a status line ("" when none has two seeds)."""
    groups: dict[tuple, dict[float, dict]] = {}
    for tag, d in runs:
        if len(d["samples"]) < ROUGH_MIN_SAMPLES:
            continue
        smooth = {}
        for k, lane in enumerate(d["lanes"]):
            if lane["rms_um"] == 0.0 and lane["inclination_deg"] > 0.0:
                smooth[_rough_setup(d, lane)] = rough_lane_travel(d, k)[1]
        for k, lane in enumerate(d["lanes"]):
            key = _rough_setup(d, lane)
            if lane["rms_um"] > 0.0 and key in smooth:
                ratio = _ratio(rough_lane_travel(d, k)[1], smooth[key])
                groups.setdefault(key, {}).setdefault(lane["rms_um"], {})[lane["seed"]] = (ratio, tag)
    groups = {k: v for k, v in groups.items() if max(len(x) for x in v.values()) > 1}
    if not groups:
        return ""
    w("### Rough vs smooth walls across patches (test 6)")
    w("")
    w("The inclined rough lanes above, gathered by set-up over their patches (seeds): U(2nd half) / smooth, each to the "
      "smooth lane of its own run, with the mean and the sample standard deviation over the seeds.")
    w("")
    w("| device | dx [um] | h/dx | V [uL] | target [deg] | alpha [deg] | start [deg] | RMS [um] | U(2nd half) / smooth by seed "
      "| mean | SD | seeds |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    parts = []
    for key, by_rms in sorted(groups.items()):
        cpu, dx, hdx, vol, _mu, target, _t_end, alpha, start = key
        means = []
        for rms, by_seed in sorted(by_rms.items()):
            r = np.array([v[0] for _, v in sorted(by_seed.items())])
            sd = float(np.std(r, ddof=1)) if r.size > 1 else math.nan
            each = ", ".join(f"{v[0]:.2f} ({seed}, `{v[1]}`)" for seed, v in sorted(by_seed.items()))
            w(f"| {'CPU' if cpu else 'GPU'} | {dx * 1e6:.0f} | {hdx:g} | {vol:g} | {target:g} | {alpha:g} | {start:g} | {rms:g} | "
              f"{each} | {float(np.mean(r)):.2f} | {_or_dash(sd, '{:.2f}')} | {r.size} |")
            means.append(f"RMS {rms:g} um {float(np.mean(r)):.2f} +- {_or_dash(sd, '{:.2f}')} ({r.size} seeds)")
        parts.append(f"{'CPU' if cpu else 'GPU'}, {vol:g} uL at {alpha:g} deg: " + ", ".join(means))
    w("")
    w(ROUGH_SEED_FINDINGS)
    w("")
    return "; ".join(parts)


def rough_lanes_section(w, tag: str, d: dict) -> tuple[bool, str]:
    """Test 6 from one rough-lane ensemble (``run_rough_gpu.py``): per lane its patch (RMS, slope, Wenzel's r and the
    Wenzel angle of the wall's target), the bulk's speed at the end (the mean over the last 20 %, as for the sliding
    lanes) and over the run's second half against the smooth lane of the same inclination and start, the distance its
    centre of mass moved, the apparent angles against the lane's mean plane, and the wall's forces term by term.
    Returns (a reduced-size CPU run, a status line: speed ratios on inclined lanes, apparent angles beside Wenzel's on
    horizontal ones)."""
    plt = _plt()
    t = np.array([e["time"] for e in d["samples"]])
    cpu = d["device"].startswith("cpu")
    done = "final_angles" in d  # written after every sample: a file without them is a run stopped before its end
    finals = d.get("final_angles") or [{}] * len(d["lanes"])
    w(f"### Rough vs smooth walls (test 6): rough_gpu{tag}.json ({d['device']}{', reduced size, no bar' if cpu else ''})")
    w("")
    if t.size < ROUGH_MIN_SAMPLES:
        w(f"Only {t.size} samples ({t[-1] * 1e3 if t.size else 0:.1f} ms): the run stopped before a speed can be read.")
        w("")
        return cpu, f"rough_gpu{tag}.json: stopped after {t.size} samples"
    rolloff = d.get("rolloff_m", d["footprint_radius"])  # files before session 16's --size-angle: the same length
    w(f"`{d['command']}`: one lane per (inclination, RMS amplitude, seed, start angle), {d['volume_ul']:g} uL droplets of "
      f"mu = {d['viscosity']:g} Pa s on a wall of target angle {d['target_contact_angle']:g} deg (dx = {d['dx'] * 1e6:.0f} um, "
      f"h = {d['h_over_dx']:g} dx, {d['lanes'][0]['count']} particles a droplet), self-affine patches (H = {d['hurst']:g}, "
      f"spectrum flat above {rolloff * 1e3:.2f} mm, {d['rolloff_footprint_radii']:g} footprint radius at the target angle, "
      f"cut off below {d['cutoff_um']:g} um; Wenzel's r is the continuous patch's, not that of the lattice staircase the "
      f"particles see); lanes of one seed carry the same patch scaled. {t[-1] * 1e3:.1f} ms after "
      f"the relaxation" + (f" ({d['wall_s']:.0f} s, {d['particles']} particles)." if "wall_s" in d else "."))
    w("")
    if not done:
        w(f"This run stopped at {t[-1] * 1e3:.1f} ms of {d['t_end'] * 1e3:.0f} ms (no final angles): its table is shown "
          "as far as it got.")
        w("")
    w("U(end) is the bulk's mean speed over the last 20 % of the run (as for the sliding lanes); U(2nd half) its centre "
      "of mass's distance over the run's second half divided by that time, the steadier measure where a droplet "
      "sticks and slips. Each ratio is to the smooth lane of the same inclination and start angle (none at 0 deg).")
    w("")
    w("| alpha [deg] | RMS [um] | RMS [dx] | seed | start [deg] | RMS slope | Wenzel r | Wenzel angle [deg] | U(end) [m/s] | "
      "U(end) / smooth | U(2nd half) [m/s] | U(2nd half) / smooth | plateau | distance [mm] | contact layer (end) | "
      "trailing film (end) | adv. / rec. vs mean plane [deg] | cap fit vs mean plane [deg] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    fig, ax = plt.subplots(figsize=(5.8, 4.0))
    rows = []
    smooth = {}

    def key(lane):
        return lane["inclination_deg"], lane.get("start_angle", d["target_contact_angle"])

    for k, lane in enumerate(d["lanes"]):
        rec = [e["lanes"][k] for e in d["samples"]]
        u = np.array([e["u_bulk"] for e in rec])
        pl = analysis.terminal_velocity(t, u)
        dist, u_half = rough_lane_travel(d, k)
        rows.append(dict(lane=lane, pl=pl, dist=dist, u_half=u_half,
                         layer=rec[-1]["layer_count"], fa=finals[k], trail=rec[-1].get("trail_count"),
                         forces=lane_force_fractions(d, k, t)))
        if lane["rms_um"] == 0.0:
            smooth[key(lane)] = (pl.value, u_half)
        ax.plot(t * 1e3, u * 1e3, label=f"{lane['inclination_deg']:g} deg, RMS {lane['rms_um']:g} um"
                + (f" (seed {lane['seed']})" if lane["seed"] is not None else "")
                + (f", start {lane['start_angle']:g} deg" if "start_angle" in lane else ""))
    parts = []
    for r in rows:
        lane, pl, fa = r["lane"], r["pl"], r["fa"]
        us, uh = smooth.get(key(lane), (math.nan, math.nan)) if lane["inclination_deg"] > 0.0 else (math.nan, math.nan)
        r["ratio"], r["ratio_half"] = _ratio(pl.value, us), _ratio(r["u_half"], uh)
        ang = f"{fa['advancing']:.1f} / {fa['receding']:.1f}" if "advancing" in fa else "-"
        cap = f"{fa['cap_angle']:.1f} +- {fa['cap_angle_error']:.1f}" if "cap_angle" in fa else "-"
        start = lane.get("start_angle", d["target_contact_angle"])
        w(f"| {lane['inclination_deg']:g} | {lane['rms_um']:g} | {lane['rms_dx']:.2g} | {_or_dash_seed(lane['seed'])} | "
          f"{start:g} | {lane['rms_slope']:.3f} | {lane['area_ratio']:.4f} | {lane['wenzel_angle']:.1f} | {pl.value:.4g} | "
          f"{_or_dash(r['ratio'], '{:.3f}')} | {_or_dash(r['u_half'], '{:.4g}')} | {_or_dash(r['ratio_half'], '{:.3f}')} | "
          f"{'yes' if pl.reached else 'no'} | {_or_dash(r['dist'] * 1e3, '{:.2f}')} | "
          f"{r['layer']} | {'-' if r['trail'] is None else r['trail']} | {ang} | {cap} |")
        what = f"{lane['inclination_deg']:g} deg, RMS {lane['rms_um']:g} um (seed {_or_dash_seed(lane['seed'])}, start {start:g} deg)"
        if lane["inclination_deg"] == 0.0:  # no drive: what the lane measures is the apparent angle
            parts.append(f"{what}: cap fit {cap} deg (Wenzel {lane['wenzel_angle']:.1f})")
        elif lane["rms_um"] > 0.0:
            parts.append(f"{what}: U/U_smooth = {_or_dash(r['ratio_half'], '{:.2f}')} over the second half, "
                         f"{_or_dash(r['ratio'], '{:.2f}')} at the end")
    w("")
    w(f"adv. / rec.: {ANGLE_FIX_SHORT} (the cap fits and speeds are not affected).")
    w("")
    _rough_force_table(w, rows)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("t after the relaxation [ms]")
    ax.set_ylabel("droplet bulk velocity along the slope U [mm/s]")
    ax.set_title("Rough vs smooth walls (one lane each, one run)")
    ax.legend(fontsize=6)
    save_figure(fig, f"rough_lanes{tag}.png")
    w(f"![rough lanes](rough_lanes{tag}.png)")
    w("")
    if tag in ROUGH_FINDINGS:
        w(ROUGH_FINDINGS[tag])
        w("")
    return cpu, (f"{d['device']} ({d['volume_ul']:g} uL, {t[-1] * 1e3:.0f} ms, rough_gpu{tag}.json"
                 + ("" if done else f", stopped before its {d['t_end'] * 1e3:.0f} ms") + "): " + "; ".join(parts))


def _or_dash_seed(seed) -> str:
    return "-" if seed is None else str(seed)


def _rough_force_table(w, rows: list[dict]) -> None:
    """The wall's forces along the lane on each rough-lane droplet (bulk and contact layer together) at the end of the
    run, term by term, in units of the lane's drive."""
    have = [r for r in rows if r["forces"] is not None]
    if not have:
        return
    w("The wall's force along the lane on each droplet (bulk and contact layer together) at the end of the run (mean over "
      "its last 20 %), in units of its drive N m g sin(alpha); in a steady slide, or pinned, it adds up to -1.")
    w("")
    w("| alpha [deg] | RMS [um] | seed | pressure | viscous | pairwise | repulsion | in all |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in have:
        f, lane = r["forces"], r["lane"]
        v = f["fx_wall_bulk"] + f["fx_wall_rest"]
        w(f"| {lane['inclination_deg']:g} | {lane['rms_um']:g} | {_or_dash_seed(lane['seed'])} | "
          + " | ".join(f"{x:+.3f}" for x in v) + f" | {v.sum():+.3f} |")
    w("")


def film_nusselt_section(w) -> str:
    """Uniform films on an inclined wall against Nusselt (validation/run_film_nusselt.py); returns a status line."""
    runs = [json.loads(p.read_text()) for p in sorted(DATA.glob("film_nusselt_*.json"))]
    runs = [d for d in runs if d["films"]]
    if not runs:
        return "not run"
    plt = _plt()
    d0 = runs[0]
    w(f"### Film flow on an inclined wall against Nusselt (`validation/run_film_nusselt.py`, {d0['device']})")
    w("")
    w(f"A uniform film of N lattice layers on a flat wall, periodic over 3 h x 3 h, dx = {d0['dx'] * 1e6:.0f} um, "
      f"alpha = {d0['inclination_deg']:g} deg, mu = {d0['viscosity']:g} Pa s, wall target {d0['contact_angle_deg']:g} deg "
      f"(s_fs/s_ff = {d0['s_fs_over_s_ff']:.3g}); the relaxation runs without gravity, then the film flows for "
      f"{d0['time_constants']:g} x 4 delta^2 / (pi^2 nu), at least {d0['min_time'] * 1e3:g} ms unless a run asked for longer "
      "(its steps column; 40 samples). U: mean x velocity "
      "of the film's particles over the last quarter of the samples (at least one period of the films' swing); drift: "
      "that minus the mean of the third quarter, over U_Nusselt. U_Nusselt: the mean of u(z_k) = g sin(alpha) (2 delta z_k - z_k^2) / (2 nu) over the lattice "
      "layers z_k = k dx above the top wall layer (the no-slip plane), delta = (N + 1/2) dx; where recorded, the same over "
      "the particles' own heights with delta half a spacing above the highest (a relaxed film is thinner than its "
      "lattice). tau_w = rho g sin(alpha) delta. Runs with |g| above 9.81 m/s^2 raise the driving stress; \"no pair\" "
      "runs set s_ff = s_fs = 0 (a control).")
    w("")
    w(f"| h/dx | N | pairwise (wall repulsion if not {SCENE_WALL_REPULSION:g}; viscosity, cell, anneal, profile, c where they differ) | g [m/s^2] | tau_w [Pa] | steps | U [m/s] | U_Nusselt [m/s] (own heights) | U / U_Nusselt | drift | z range / dx | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    status, profiles = [], []
    for d in sorted(runs, key=lambda d: (d["h_over_dx"], not d.get("pairwise", True), d.get("gravity", G_EARTH), len(d["films"]))):
        g = d.get("gravity", G_EARTH)
        pair = d.get("pairwise", True)
        wr = d["options"].get("wall_repulsion", 0.0)
        an = _film_variant(d, d0)
        kind = ("yes" if pair else "no pair") + ("" if wr == SCENE_WALL_REPULSION else f", wall k = {wr:g}") + (f", {an}" if an else "")
        f = d["films"]
        tau = [d["density"] * g * math.sin(math.radians(d["inclination_deg"])) * r["delta"] for r in f]
        stats = [film_speed(r["u_mean"], r["u_nusselt"]) for r in f]  # old files hold other statistics
        for r, t, (u, drift) in zip(f, tau, stats):
            own = r.get("u_nusselt_measured_heights")
            w(f"| {d['h_over_dx']:g} | {r['layers']} | {kind} | {g:.4g} | {t:.3g} | {r['steps']} | "
              f"{u:.4g} | {r['u_nusselt']:.4g}" + (f" ({own:.4g})" if own else "") + f" | {u / r['u_nusselt']:.3f} | "
              f"{drift:+.3f} | {r['z_over_dx_min']:.2f}-{r['z_over_dx_max']:.2f} | {r['wall_s']:.0f} |")
            if "layer_profile" in r:
                profiles.append((d, r))
        colour = f"C{int(d['h_over_dx'])}"
        ax2.plot(tau, [u / r["u_nusselt"] for r, (u, _) in zip(f, stats)], "o" if pair else "x", color=colour,
                 label=f"h = {d['h_over_dx']:g} dx" if math.isclose(g, G_EARTH) and len(f) > 1 else None)
        n = [r["layers"] for r in f]
        if math.isclose(g, G_EARTH) and len(f) > 1:
            ax.plot(n, [u / r["u_nusselt"] for r, (u, _) in zip(f, stats)], "o-", color=colour, label=f"h = {d['h_over_dx']:g} dx")
        within = [r["layers"] for r, (u, dr) in zip(f, stats) if abs(u / r["u_nusselt"] - 1.0) <= 0.05 and abs(dr) <= 0.02]
        status.append(f"h/dx {d['h_over_dx']:g}{'' if pair else ' (no pairwise forces)'}{'' if wr == SCENE_WALL_REPULSION else f' (wall repulsion k = {wr:g})'}"
                      f"{f' ({an})' if an else ''}, g = {g:.4g} m/s^2: U / U_Nusselt = "
                      + ", ".join(f"{u / r['u_nusselt']:.2f}" for r, (u, _) in zip(f, stats))
                      + f" at N = {', '.join(map(str, n))} (tau_w = {min(tau):.3g}" + (f"-{max(tau):.3g}" if len(tau) > 1 else "")
                      + " Pa); within 5 % and drift within 2 % at N = " + (", ".join(map(str, within)) or "none"))
    w("")
    for a in (ax, ax2):
        a.axhline(1.0, color="k", lw=0.8, ls=":", label="Nusselt" if a is ax else None)
        a.set_ylabel("U / U_Nusselt [-]")
        a.legend(fontsize=7)
    ax.set_xlabel("film thickness N [lattice layers]")
    ax.set_title(f"Film flow against Nusselt (|g| = {G_EARTH:g} m/s^2)")
    ax2.set_xscale("log")
    ax2.set_xlabel("wall shear stress of the Nusselt film tau_w [Pa]")
    ax2.set_title("All runs (o: pairwise forces on, x: off)")
    save_figure(fig, "film_nusselt.png")
    for x in status:
        w(f"- {x}.")
    w("")
    if profiles:
        w("Layer profiles (mean x velocity per lattice layer over the second half of the samples, against Nusselt's u(z_k)):")
        w("")
        for d, r in profiles:
            g = d.get("gravity", G_EARTH)
            nu = d["viscosity"] / d["density"]
            zk = d["dx"] * np.arange(1, r["layers"] + 1)
            un = g * math.sin(math.radians(d["inclination_deg"])) * (2.0 * r["delta"] * zk - zk * zk) / (2.0 * nu)
            wr = d["options"].get("wall_repulsion", 0.0)
            w(f"- h/dx {d['h_over_dx']:g}, N = {r['layers']}, g = {g:.4g} m/s^2{'' if d.get('pairwise', True) else ', no pairwise forces'}"
              f"{'' if wr == SCENE_WALL_REPULSION else f', wall repulsion k = {wr:g}'}{f', {_film_variant(d, d0)}' if _film_variant(d, d0) else ''}: "
              "u_k [mm/s] = " + ", ".join(f"{u * 1e3:.2f}" for u in r["layer_profile"]) + "; Nusselt "
              + ", ".join(f"{u * 1e3:.2f}" for u in un) + " (k = 1 at the wall)"
              + (f"; start-up (RMS departure of each layer's speed from its late mean over the first half of the samples, "
                 f"over the top layer's): "
                 + ", ".join(f"{x:.2f}" for x in film_mode_shape(r["layer_u"], len(r["layer_u"]) // 2))
                 + f" (a shear mode of the layer: {', '.join(f'{x:.2f}' for x in _shear_mode(r['layers']))})"
                 if "layer_u" in r else "") + ".")
        w("")
    w("![film flow against Nusselt](film_nusselt.png)")
    w("")
    w(FILM_FINDINGS)
    w("")
    return "; ".join(status)


def _bulk_start(d: dict) -> str:
    """The start of a bulk shear run: "lattice", or its anneal (and its noise's seed where not 0)."""
    if not d.get("anneal_ms"):
        return "lattice"
    seed = f", seed {d['anneal_seed']}" if d.get("anneal_seed") else ""
    return f"anneal {d['anneal_ms']:g} ms at {d['anneal_mach']:g} c, quench {d['quench_steps']}{seed}"


def _bulk_key(d: dict):
    return (d["h_over_dx"], not d["pairwise"], d["dx"], -d["viscosity"], d.get("anneal_ms", 0.0), d.get("anneal_seed", 0))


def _bulk_cohesion(d: dict, r: dict) -> float:
    """|P_pf| [Pa] of a bulk shear run: as recorded, or (runs before session 20) from the liquid's parameters."""
    if "pair_cohesion_scale" in r:
        return r["pair_cohesion_scale"]
    return pair_cohesion_scale(water_parameters(d["dx"], h_over_dx=d["h_over_dx"], contact_angles=90.0, gravity=0.0))


def _bulk_label(d: dict) -> str:
    """h/dx, and what sets the run apart: its dx where not 100 um, mu where not 50 mPa s, no pairwise forces, an
    anneal."""
    extra = [f"dx = {d['dx'] * 1e6:.0f} um"] if abs(d["dx"] - 1e-4) > 1e-9 else []
    extra += [f"mu = {d['viscosity'] * 1e3:g} mPa s"] if abs(d["viscosity"] - 0.05) > 1e-9 else []
    extra += [] if d["pairwise"] else ["no pairwise forces"]
    extra += [_bulk_start(d)] if d.get("anneal_ms") else []
    return f"h/dx {d['h_over_dx']:g}" + (f" ({', '.join(extra)})" if extra else "")


def _structure_row(d: dict, s: dict, label: str) -> str:
    hist = s["partners_histogram"]
    n = sum(hist)
    share = [hist[k] / n * 100.0 if k < len(hist) else 0.0 for k in range(4)] + [sum(hist[4:]) / n * 100.0]
    clusters = " / ".join("+".join(str(c) for c in s["clusters"][k]) for k in ("1.5", "2", "2.5"))
    return (f"| {d['case']} | {d['h_over_dx']:g} | {d['device']} | {label} | {s['fluid']} | "
            + " / ".join(f"{v:.2f}" for v in s["nn_percentiles_dx"]) + " | "
            + " / ".join(f"{v:.0f}" for v in share) + f" | {clusters} | "
            + "+".join(str(c) for c in s["clusters_at_cluster_link"]) + f" | {s['lattice_order']:.2f} |")


def structure_section(w) -> str:
    """The liquid's particle arrangement (validation/run_structure.py): lattice, liquid or clumps; returns a status
    line (the relaxed droplets' median nearest-neighbour distance by h/dx)."""
    files = [json.loads(p.read_text()) for p in sorted(DATA.glob("structure_*.json"))]
    if not files:
        return "not run"
    files.sort(key=lambda d: (d["case"] != "sessile", d["device"], d["h_over_dx"]))
    w("### How the liquid's particles arrange themselves (`validation/run_structure.py`)")
    w("")
    w("Sessile: the default scene `scenes/sessile_droplet.py` (1 uL of water, 90 deg, g = 9.81 m/s^2, dx = 100 um) "
      "at each h/dx, after its relaxation and 2 ms later (h/dx 5 with `eos_ramp`: without it the scene's ramp flings "
      "a particle out of the domain at step 53). Bulk: the undriven periodic box of `run_bulk_shear.py` (its side in h "
      "in the row), every particle jittered off the lattice by the row's jitter (a normal deviate per component, in dx), "
      "then the row's undamped steps (hot: the lattice may melt) and 1000 damped ones (cold, the relaxation's damping "
      "0.02). Per sample: "
      "the fluid's nearest-neighbour distances (`analysis.nearest_neighbour_distances`, 5th / 50th / 95th "
      "percentiles in dx; 1 on the lattice); the share of particles with 0, 1, 2, 3 and 4 or more neighbours closer "
      "than 0.75 dx (a particle in a clump has several); the largest clusters at links of 1.5, 2 and 2.5 dx and at "
      "`analysis.cluster_link` (0.6 h) (`analysis.connected_components`; a+b: two clusters); the lattice order of "
      "`run_bulk_shear.lattice_order` (1 on the start lattice).")
    w("")
    w("| case | h/dx | device | sample | fluid | nearest neighbour 5 / 50 / 95 % [dx] | neighbours < 0.75 dx: 0 / 1 / 2 / 3 / 4+ [%] "
      "| largest clusters at 1.5 / 2 / 2.5 dx | at 0.6 h | order |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    status = []
    for d in files:
        ss = d["samples"]
        if d["case"] == "sessile":
            prof = d.get("profile", "cosine")
            pre = "" if prof == "cosine" else f"{prof} profile: "
            picks = [(ss[1], pre + "relaxed"), (ss[-1], pre + f"t = {ss[-1]['time'] * 1e3:.1f} ms")]
            if prof == "cosine" and d["device"] == "cpu":
                status.append(f"h/dx {d['h_over_dx']:g} {ss[-1]['nn_percentiles_dx'][1]:.2f} dx")
        else:
            hot = [s for s in ss if s["phase"] == "hot"]
            start = f"jitter {d['jitter_dx']:g} dx, box {d['cell_h']:g} h"
            picks = [(hot[-1], f"{start}: hot, {d['hot_steps']} steps"), (ss[-1], f"{start}: cold, {d['cold_steps']} steps")]
        for s, label in picks:
            w(_structure_row(d, s, label))
    w("")
    w(STRUCTURE_FINDINGS)
    w("")
    return "relaxed 1 uL droplets' median nearest-neighbour distance " + ", ".join(status)


STRUCTURE_FINDINGS = """Findings (written from the table above, as measured; this machine's CPU and an H100 (cuda rows), session 36;
one run per row).

- A relaxed droplet of this model is neither the start lattice nor a uniform liquid: from h/dx = 4 its particles
  gather in clumps. On the lattice every nearest neighbour is at dx; 2 ms after the relaxation the 1 uL droplet's
  median nearest-neighbour distance is 0.70 dx at h/dx 3, 0.52 at 4 and 0.50 at 5, and the particles with two or
  more neighbours closer than 0.75 dx are 18 %, 74 % and 95 % of the droplet (at h/dx 5, 84 % have three or more). The
  relaxation sets this: the medians at its end read the same within 0.02 dx.
- The bulk does it too, with no wall and no free surface, once its lattice has melted: damped again after its
  undamped steps, the box ends at a median of 0.80 dx at h/dx 3 (1 % with two or more close neighbours); at h/dx 4
  at 0.45 dx (59 %) from a 0.1 dx jitter and 0.61 dx (29 %) from 0.25 dx and 2000 steps; at h/dx 5 at 0.56 dx (51 %)
  from 0.25 dx. How far it clumps depends on how it got there. At h/dx 5 a 0.1 dx jitter did not melt the lattice
  in 1200 steps (order 0.88 in the 3 h box on the CPU, 0.83 in the 4 h box on the GPU) and the damping took it back
  (0.98 / 0.90; median 0.94 / 0.89 dx): the lattice holds there, the disordered liquid clumps. So the clumping
  belongs to the liquid at h/dx 4 and above, not to the wall or the free surface.
- The GPU gives the same numbers: the sessile runs at h/dx 4 and 5 and the bulk at h/dx 4 on an H100 agree with
  the CPU's rows to the table's rounding (but for the lattice order of the h/dx 4 droplet at 2 ms, 0.12 against 0.11).
- A reading, not a measurement: the kernel gradient |dW/dr| of sec. 1, which carries the pressure force, peaks at
  r = 0.253 h, that is at 0.76 dx for h/dx 3, 1.01 dx for 4 and 1.27 dx for 5. Neighbours closer than that push each
  other apart less the closer they come, the condition of the pairing instability that B-spline kernels show at
  large neighbour numbers (Dehnen & Aly 2012, MNRAS 425, 1068); the pairwise force's repulsive core (s_ff at r -> 0)
  does not stop it here. The onset between h/dx 3 and 4 fits that reading.
- A stiff repulsive core keeps the particles apart: with the kernel-difference profile (model.md sec. 5's second
  option, `--profile kernel_difference`) at the scene's s_ff the h/dx 4 droplet's nearest neighbours lie at 0.67 /
  0.75 / 1.08 dx (5 / 50 / 95 %) 2 ms after its relaxation, against the cosine's 0.35 / 0.52 / 0.76, and it is one
  cluster at 1.5 dx. But that liquid is not this model's water: at that s_ff its pair force is 118 times the
  cosine's at r -> 0 and net repulsive (virial constant +0.038 against the cosine's -0.299), so it is a test of
  the structure only; a calibrated kernel-difference liquid has not been run.
- What it changes: a cluster measure at a 1.5 dx link splits a clumped droplet (610 + 390 at h/dx 4; 703 + 297 at
  h/dx 5, at 2 dx too in three of its five samples; one cluster at 2.5 dx and at 0.6 h in every sample). `analysis.cluster_link` (max(1.5 dx, 0.6 h)) is now the
  default link of `analysis.detect_film` and of the lane records' body (`run_sliding_gpu.body_fields`); the
  committed lane records took their body at 1.5 dx (caveat in `_mu20_wet_len8_body`'s findings). A liquid of clumps
  of 3-5 particles may resolve its surface more coarsely than dx suggests; whether that is why theta does not
  converge between h/dx 4 and 5 has not been measured."""


def bulk_shear_section(w) -> str:
    """Kolmogorov shear of the bulk liquid in a fully periodic box (validation/run_bulk_shear.py); returns a status
    line."""
    files = [json.loads(p.read_text()) for p in sorted(DATA.glob("bulk_shear_*.json"))]
    files = [d for d in files if d["runs"]]
    if not files:
        return "not run"
    d0 = files[0]
    w(f"### Shear of the bulk liquid, no wall and no free surface (`validation/run_bulk_shear.py`, {d0['device']})")
    w("")
    w(f"A box periodic on every axis, {d0['cell_h']:g} h x {d0['cell_h']:g} h across and L = {d0['length_h']:g} h along z, "
      f"filled on the lattice (dx and mu as the table gives them); its lower half is driven "
      "by a body force +f along x, its upper half by -f (two fluid types with equal s_ff among and between them). A "
      "Newtonian liquid settles to u(z) = f z (L/2 - z) / (2 nu) in the lower half (antisymmetric above), whose mean "
      "over a half is U_N = f L^2 / (48 nu) and whose largest shear stress, where the halves meet, is tau = rho f L / 4. "
      "Each run lasts its time constants of L^2 / (4 pi^2 nu) after the damped relaxation (80 samples). U: the halves' "
      "mean speeds (lower minus upper, halved) over the last quarter; largest: the largest sampled |U| over U_N; drift "
      "as for the films. tau / P_pf: tau as a share of the pairwise forces' cohesive pressure |P_pf| = 0.299 s_ff "
      "n0^2 h^4 (model.md sec. 3; 5130 Pa at h/dx 3 and dx 100 um, falling as 1 / h at the first-guess s_ff). Start: the lattice, or a Langevin anneal of the given length at the given noise speed / c "
      "with its quench steps, before the force acts. Order: the lattice order (`run_bulk_shear.lattice_order`, 1 on "
      "the lattice, about N^-1/2 without order) when the relaxation ends and when the run ends; - where the run did "
      "not record it.")
    w("")
    w("| h/dx | dx [um] | mu [mPa s] | pairwise | start | tau [Pa] | tau / P_pf [%] | f [m/s^2] | L [mm] | particles | steps | U [m/s] "
      "| U_N [m/s] | U / U_N | largest | drift | order | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    status = {}
    runs = sorted(((d, r) for d in files for r in d["runs"]), key=lambda dr: (_bulk_key(dr[0]), dr[1]["stress"]))
    for d, r in runs:
        peak = max(abs(u) for u in r["u_mean"]) / r["u_newtonian"]
        order = f"{r['order_start']:.2f} -> {r['order_end']:.2f}" if "order_start" in r else "-"
        share = f"{100.0 * r['stress'] / _bulk_cohesion(d, r):.2f}" if d["pairwise"] else "-"
        w(f"| {d['h_over_dx']:g} | {d['dx'] * 1e6:.0f} | {d['viscosity'] * 1e3:g} | {'yes' if d['pairwise'] else 'no (control)'} | "
          f"{_bulk_start(d)} | "
          f"{r['stress']:g} | {share} | {r['force']:.4g} | {r['length'] * 1e3:.2f} | {r['particles']} | {r['steps']} | "
          f"{r['u_final']:.4g} | {r['u_newtonian']:.4g} | {r['ratio']:.3f} | {peak:.2f} | {r['drift']:+.3f} | {order} | "
          f"{r['wall_s']:.0f} |")
        status.setdefault(_bulk_label(d), []).append(r)
    w("")
    w("Profiles over the lower half (mean x velocity per lattice bin over the second half of the samples, bins of dx "
      "from the plane z = 0 up to L/2, as a fraction of the Newtonian profile's largest speed; the upper half is the "
      "mirror image):")
    w("")
    for d, r in runs:
        half = len(r["profile"]) // 2
        top = max(r["profile_newtonian"])
        w(f"- {_bulk_label(d)}, tau = {r['stress']:g} Pa: "
          + ", ".join(f"{u / top:.2f}" for u in r["profile"][:half]) + "; Newtonian "
          + ", ".join(f"{u / top:.2f}" for u in r["profile_newtonian"][:half]) + ".")
    w("")
    w(BULK_SHEAR_FINDINGS)
    w("")
    return "U / U_N " + "; ".join(
        f"{label}: " + ", ".join(f"{r['ratio']:.2f} at {r['stress']:g} Pa" for r in sorted(runs, key=lambda r: r["stress"]))
        for label, runs in status.items())


BULK_SHEAR_FINDINGS = """Findings (written from the tables above, as measured; this machine's CPU, sessions 19-22, one run per point
unless said otherwise).

- The control flows: without the pairwise forces the halves reach 1.009 of f L^2 / (48 nu) at 4 Pa, and every bin
  of the profile lies within 0.02 of the Newtonian one (the test suite runs the same control at 1 Pa s). So the
  forcing, the periodic images and the viscous term give the Kolmogorov flow, and what follows comes from the
  pairwise forces.
- With them the bulk liquid holds a shear stress, with no wall and no free surface to hold it. At h/dx = 3 (dx =
  100 um, L = 8 h) it swung to 1.28, 0.52 and 0.28 of U_N at 4, 17 and 67 Pa and came to rest (U / U_N = -0.007,
  0.001, 0.015; every bin's speed within 0.07 of the Newtonian profile's largest from zero). At 133 Pa it flowed at
  0.745 of U_N, still rising (+0.055), sheared within 2-3 dx of the two planes where the stress is largest and a plug
  at 0.58-0.59 over the middle 7 bins; at 267 Pa at 0.96 (+0.047), Newtonian near the planes and a plug at 0.88 over the middle 4
  bins. In a Bingham liquid the plug is where |tau| = rho f |L/4 - z| is below the yield stress: its edges give
  about 67 Pa (133 Pa run) and 89 Pa (267 Pa run), and 67 Pa itself arrested. So tau_y is about 70-90 Pa at h/dx = 3, 1.3-1.7 % of
  the pair-force pressure |P_pf| = 0.299 s_ff n0^2 h^4 = 5130 Pa.
- At h/dx = 3 the yield stress is a fixed share of |P_pf|, so at a fixed h/dx it grows as 1 / dx (session 20;
  |P_pf| is 10,260, 5130 and 2570 Pa at dx = 50, 100 and 200 um, h/dx = 3, as the first-guess s_ff keeps sigma). At
  2.6 and 5.2 % of |P_pf| the three spacings flow alike (U / U_N = 0.696, 0.745 and 0.793 at 2.6 %, 0.946, 0.964
  and 0.981 at 5.2 %, for 50, 100 and 200 um). At 1.3 % the 50 and 100 um boxes stood (-0.002, 0.015) while the
  200 um box slid as one plug on a shear band at each plane (0.161). The plug edges give 1.3-1.7 % of |P_pf| at
  each spacing (the 2.6 % runs 1.3-1.5 %, the 5.2 % runs, plugs over the middle 4 bins, 1.7 %). The small trend (a
  finer spacing flows a little less at the same share) is one run per point. A droplet's driving stress does not
  change with dx, so refining dx at a fixed h/dx raises the yield stress against it.
- It is no relic of the start lattice (session 20). A box melted by a Langevin anneal (2 ms at 0.13 c, then 500
  damped steps; lattice order 0.02, that of no order, against 1.00 on the lattice) and then driven, each particle by
  the half it sits in after the anneal (at most 4.3 % of the lower half's particles were in the upper half at the
  end), stood at 17 and 33 Pa (0.006, 0.014), crept at 67 Pa as a plug at 0.10 of the top speed, sheared over about
  two spacings at each plane (0.129, where
  the lattice stood at 0.015), and flowed at 133 and 267 Pa at 0.698 and 0.890, still rising (+0.109, +0.082). The
  disordered liquid yields between 33 and 67 Pa (0.6-1.3 % of |P_pf|), a little below the lattice. Repeated with
  two other seeds of the anneal's noise (session 21), the outcome held at both stresses: at 33 Pa 0.019 and 0.015
  (0.014 with the first seed), at 67 Pa a creeping plug at 0.148 and 0.132 (0.129), every bin of the three profiles within
  0.03 of the top speed of one another. A first set of
  annealed runs drove each particle by its type before the anneal, while the anneal had mixed the halves; those
  runs measured a smeared forcing and were discarded.
- Whether a shear band opens at the planes near the threshold depends on the viscosity (session 20; h/dx = 3, dx =
  100 um, lattice). At 20 mPa s, the GPU runs' viscosity, the halves slid at 67 Pa as two plugs on a band at each
  plane (every bin at 0.17 of the top speed, U / U_N = 0.251, steady over the last three quarters of the run), where at 50 mPa s
  they stood (0.015). At 133 Pa they flowed at 0.865 (0.745 at 50 mPa s), the plug from the third bin (edge 2-2.5 dx
  from the plane: 78-89 Pa; at 50 mPa s 2.5-3 dx, 67-78 Pa). So the plug edges lie within about half a spacing of
  each other (67-89 Pa), while near 1.3 % of |P_pf| the bulk may stand or slide on a band (as at 200 um); a Bingham
  liquid's threshold would not depend on the viscosity. One run per viscosity and stress.
- At h/dx = 4 (L = 6 h, |P_pf| = 3850 Pa) the bulk rang about zero at 4 Pa (largest swing 0.20 of U_N, end 0.029,
  rising again to 0.18 in the last samples: the ringing is not shown to die out),
  and at 8 Pa it slipped once (out to 0.47 of U_N in the third quarter of the run, the lattice order falling from
  1.00 to 0.60) and stopped (end -0.004). At 17 Pa it slid as two plugs at 0.36 of U_N (every bin at 0.25-0.26 of the Newtonian largest speed) with all the shear inside the one spacing at each plane: a shear
  band where the stress is largest (that plane is also where the two driven types meet; at 133-267 Pa at h/dx = 3
  the profile runs through it as Newtonian's does). So at h/dx = 4 and dx = 100 um the bulk sticks and slips at 8 Pa
  (0.21 % of |P_pf|) and slides at 17 Pa (0.44 %). At dx = 80 um, the spacing of the GPU sliding runs (|P_pf| = 4810
  Pa), it does the same. At 8.4 Pa (0.17 % of |P_pf|; the mean driving stress of the 10 uL droplet at 50 degrees in
  the prewetted section), after the start-up swing (0.22 of U_N) it rang about zero (-0.15 to +0.10), slipped once
  out to 0.58 of U_N at 7.4 ms and was coming back through zero when the run ended at 9.3 ms (last sample -0.06; the
  0.320 in the table is the mean over that slip), sheared at the planes and about 4 spacings inside each half. At 21
  Pa (0.44 %) it slipped and then moved on at 0.38-0.70 of U_N (0.603, +0.100), the profile in steps (0.23,
  0.38-0.39, 0.50 of the top speed) rather than Newtonian.
- At h/dx = 4 the spacings behave alike at 0.44 % of |P_pf| and part at 0.21 % (session 21; dx = 50, 80, 100 and
  200 um, |P_pf| = 7700, 4810, 3850 and 1920 Pa). At 0.44 % (34, 21, 17 and 8.5 Pa) every spacing moved: at 200 and
  100 um as two rigid plugs on the planes (0.371 and 0.363 of U_N, every bin at 0.25-0.26 of the top speed, steady),
  at 80 and 50 um with a stepped profile (0.603 and 0.497; 0.18-0.39 of the top speed at 50 um), the last quarter
  above the third (+0.100, +0.173) but falling over the last samples (0.69 to 0.47, 0.60 to 0.52). At 0.21 % (0.17 %
  at 80 um; 4, 8, 8.4 and 16 Pa at 200, 100, 80 and 50 um) they differ: the 200 um box slid as two plugs (every bin
  at 0.19-0.21 of the top speed; 0.331, cycling between about 0.21 and 0.44 of U_N with a period of about 10 ms from
  30 ms on), the 100 um box slipped once and stopped (-0.004), the 80 um box slipped once (0.320 over the slip, last
  sample -0.06), and the 50 um box, after its start-up swing (to 0.27), rang about zero and was slipping when its
  run ended (0.139; last sample 0.40). So at h/dx = 4 the yield stress lies below 0.44 % of |P_pf| at every
  spacing: at most 4 Pa at 200 um, 17 Pa at 100 um, 21 Pa at 80 um and 34 Pa at 50 um. At 200 um it is also
  bounded from below (session 22): at 2 Pa (0.10 %) the box rang about zero (between -0.12 and +0.22 of U_N, 0.018
  over the last quarter, every bin within 0.02 of the Newtonian top speed) and did not slide, so tau_y is 2-4 Pa
  there (0.10-0.21 %), while the 100 um box stood at 0.21 % (tau_y 8-17 Pa, 0.21-0.44 %): the two brackets do not
  overlap, so a fixed share, as at h/dx = 3, is not shown at h/dx = 4. Five time constants are 58 ms at 200 um and 3.6 ms at 50
  um; one run per point.
  At h/dx = 5 (L = 4 h, |P_pf| = 3080 Pa) the bulk rang about zero at 4 Pa (largest swing 0.32, end -0.028, a damped
  oscillation of about 5 ms period), slid as two plugs on shear bands at the planes at 8 Pa (0.322 of U_N, every bin
  at 0.25-0.28 of the top speed, the speed between 0.24 and 0.59 of U_N with one slip to the top of that range) and
  flowed at 17 Pa at 0.844 with
  a plug at 0.71-0.72 over the middle 6 bins, whose edges give 8.5-10 Pa (0.28-0.33 % of |P_pf|). At dx = 200 um
  (session 22; |P_pf| = 1540 Pa) the same shares gave the same outcomes: at 2 Pa (0.13 %, the share of the 100 um
  box's 4 Pa) a damped ring (largest swing 0.24, end 0.012, every bin within 0.01 of the top speed), at 4 Pa (0.26
  %, that of its 8 Pa) two plugs on shear bands at the planes (0.381 of U_N, every bin at 0.26 of the top speed,
  between 0.23 and 0.50 of U_N after the start-up). So at h/dx = 5 tau_y lies at 0.13-0.26 % of |P_pf| at both
  spacings (4-8 Pa at 100 um, 2-4 Pa at 200 um): consistent with a fixed share, as at h/dx = 3, over these two
  spacings.
- The films on the wall give way at smaller stresses than the bulk: at h/dx = 3 a film flowed at 67 Pa (0.56-0.63
  of Nusselt) where the bulk stood, and at h/dx = 5 a film at 1 g (4.2 Pa at the wall) slid at 0.21 of Nusselt as a
  plug on its first layer where the bulk at 4 Pa stood. The model liquid is an elastic solid below its yield stress,
  1.3-1.7 % of |P_pf| at h/dx = 3 and below about 0.4 % at h/dx = 4 and 5: the model behaves as a Newtonian liquid only
  where the driving stresses are well above tau_y, and these runs do not show that any h/dx removes it."""


def _film_variant(d: dict, d0: dict) -> str:
    """How a film run differs from the section's first (its viscosity), from the 3 h x 3 h cell, from the lattice
    start (an anneal), from the cosine profile and from c = c_min; "" if in none."""
    an = d.get("anneal")
    cell = d.get("cell_h", 3.0)
    profile = d["options"].get("profile", "cosine")
    c_factor = d.get("sound_speed_factor", 1.0)
    parts = ([] if d["viscosity"] == d0["viscosity"] else [f"mu = {d['viscosity']:g} Pa s"]) + (
        [] if math.isclose(cell, 3.0, rel_tol=1e-6) else [f"{cell:g} h x {cell:g} h cell"]) + (
        [f"annealed {an['steps']} steps from {an['mach']:g} c"] if an else []) + (
        [] if profile == "cosine" else [f"{profile.replace('_', '-')} profile"]) + (
        [] if c_factor == 1.0 else [f"c = {c_factor:g} c_min"])
    return ", ".join(parts)


def _shear_mode(layers: int) -> np.ndarray:
    """sin(k z_k) / sin(k z_N) of the fundamental shear mode of an elastic layer clamped at the no-slip plane,
    k = pi / (2 delta), z_k = k dx, delta = (N + 1/2) dx (run_film_nusselt's geometry)."""
    z = np.arange(1, layers + 1) / (layers + 0.5)
    return np.sin(0.5 * math.pi * z) / math.sin(0.5 * math.pi * z[-1])


def film_mode_shape(layer_u, t_settle: int) -> list[float]:
    """RMS swing of each lattice layer's mean speed about its late mean (samples from ``t_settle`` on), over the
    samples before ``t_settle``, relative to the top layer's: sin(k z) for a shear mode of the layer
    (0 at the wall, 1 on top), the same in every layer for a plug that slides on a spring at the wall."""
    a = np.asarray(layer_u, dtype=float)  # samples x layers
    swing = np.sqrt(np.nanmean((a[:t_settle] - np.nanmean(a[t_settle:], axis=0)) ** 2, axis=0))
    top = swing[~np.isnan(swing)][-1]
    return [float(x / top) for x in swing]


# written from the table above when it was measured (the table itself regenerates from the data)
FILM_FINDINGS = """Findings (written from the tables above, as measured; CPU, reduced cell, one run per point).

- The control flows. With s_ff = s_fs = 0 and everything else the same (free surface, own-summation wall
  pressure, wall repulsion), 8 layers at h/dx = 3 and 1 g reach 1.03 of Nusselt on the lattice layers and 1.00
  on the particles' own heights, steady within 1 %, and each layer within 1 mm/s (10 % at the wall, 2-4 %
  above it) of u(z_k). So the no-slip plane and Nusselt's profile hold in the code, and what follows comes from
  the pairwise forces.
- With the pairwise forces, films at 1 g do not flow where the test can tell. For N = 6-12 layers (Nusselt 15-53
  mm/s, tau_w = 3-6 Pa) U ends within 4 % of Nusselt's speed from zero at h/dx = 3 and 4 except 8 layers at
  h/dx = 4 (0.13, drifting). The layer profile of 8 layers at h/dx = 3 is -0.1 to -0.5 mm/s in every layer
  against Nusselt's 8-35 mm/s: the film neither shears nor slides. Without the wall repulsion (k = 0) it is at
  rest as well (every layer within 0.2 mm/s of zero). Thinner films swing by several mm/s after
  gravity is switched on (the relaxation runs without it), as much as their Nusselt speeds of 1-7 mm/s, so
  their means (-3.5 to +2.7 times Nusselt) do not resolve flow.
- A larger driving stress (8 layers): at 4 g (tau_w = 17 Pa, h/dx = 3) the film moved at 0.24 of Nusselt after
  five time constants of the start-up and had stopped after twenty (U = 2e-5 m/s). At 16 g (67 Pa) it moved at
  0.56 (h/dx = 3) and 0.93 (h/dx = 4) of Nusselt after five, at 64 g (267 Pa) at 0.97 and 1.01, all four still
  drifting up by 3-6 % of Nusselt between the last two quarters. Run for twenty time constants, the h/dx = 3
  film at 16 g reached 0.63 (0.68 on its own heights), still drifting up by 2 %. Its layer profile is sheared
  near the wall (the first layer at 94 % of Nusselt's u(z_1)) and nearly flat above the fourth layer (283-299
  mm/s against Nusselt's 408-565): a plug, as in a Bingham liquid, where the local shear stress rho g sin(alpha)
  (delta - z) is below about 30 Pa. At 64 g for twenty time constants it reached 0.99 (1.07 on its own
  heights), steady, every layer within 5 % of u(z_k).
- An annealed start does not change this (8 layers, 1 g, session 8): relaxations that ended with Langevin noise
  cooling from 0.05 c or 0.13 c over 4000 steps (4.4 ms) at h/dx = 3, from 0.13 c over 50,000 steps (55 ms, as
  long as the sessile calibrations' anneal) at h/dx = 3, and from 0.05 c over 4000 steps (6.8 ms) at h/dx = 4,
  each followed by 500 damped steps. The four films moved at 0.15-0.33 of Nusselt at their fastest in the first
  quarter (3.8-8.2 mm/s) and then stopped: U = -0.01 to +0.02 of Nusselt over the last quarter, every layer
  within 1.6 mm/s of zero (layers binned at the lattice heights; the annealed film at h/dx = 4 settled below
  the eighth, whose bin is empty). The rigid film is not an artefact of the lattice it starts from.
- Nor does the viscosity (8 layers, 1 g, h/dx = 3, session 8). At mu = 0.01 Pa s (Nusselt 125 mm/s, 134,000
  steps, five of its 29 ms start-up time constants) the film swung to 7.7 mm/s in the first sample, rang with
  decaying swings of either sign and came to rest (last quarter -1e-7 m/s, every layer bin 0.00 mm/s, one
  empty); at 0.2 Pa s (Nusselt 6.3 mm/s, 50 ms) it rose to 3.8 mm/s (0.61 of Nusselt) and stopped (-0.02 of
  Nusselt, every layer within 0.3 mm/s of zero). A Newtonian film would go on to Nusselt's speed at either
  viscosity.
- The arrest at 1 g does not depend on the periodic cell; the flow at 16 g does (h/dx = 3, session 8). On a
  6 h x 6 h wall (2592 fluid particles, four times the 3 h cell's) the film at 1 g swung to 11.4 mm/s (0.45 of
  Nusselt; 6.7 mm/s in the 3 h cell) in the first quarter and stopped (last quarter 1e-5 m/s, every layer
  within 0.11 mm/s of zero). At 16 g it reached 0.63 of Nusselt after five time constants, against 0.56 in
  the 3 h cell (which reached 0.63 only after twenty), rising by 0.048 of Nusselt between the last two
  quarters against 0.030, with the same plug above the fourth layer (276-281 mm/s).
- Nor does the shape of the pair force or the stiffness of the EOS (8 layers, 1 g, h/dx = 3, session 19). With
  the kernel-difference profile (model.md sec. 5's second option, s_ff kept at the cosine's first guess) the film
  swung to 9.5 mm/s (0.38 of Nusselt) at 10 ms and ended at 0.027 of Nusselt, every layer below 1.3 mm/s; with the
  sound speed doubled (c = 2 c_min, 45 m/s) it swung to 17.9 mm/s (0.72) at 3 ms and ended at 0.002, every layer
  below 0.4 mm/s.
- The start-up is no shear of the whole film (h/dx = 3, 1 g, 200 samples, session 19). Where a Newtonian film
  shears from the wall up (sin(k z) in its slowest mode: 0.18 of the top layer's speed in the first layer of 8),
  these films swing as a block above a few compliant layers: the RMS departure of each layer's speed from its late
  mean over the first half of the run is 0.69 of the top layer's in the first layer and 0.88-1.07 above it for 8
  layers, and 0.33, 0.52, 0.74 in the first three and 0.84-1.00 above for 12 (shear mode 0.13-0.37 and 0.48-1).
- A larger h/dx lowers the arrest but does not remove it (8 layers, session 19). At 1 g, h/dx = 5 (dx = 100 um, h =
  500 um) the film peaked at 10.7 mm/s (0.43 of Nusselt) at 6 ms and ended at 0.21 of Nusselt, still falling (5.4 to
  4.8 mm/s over the last quarter), as a plug (4.9-6.3 mm/s in layers 2-7) over a first layer at 1.7 mm/s, against
  0.01 at h/dx = 3 and 0.12 at h/dx = 4. At 4 g (17 Pa), h/dx = 4 reached 0.34 of Nusselt, still rising (+0.045),
  again a plug (30-34 mm/s in layers 2-7 against Nusselt's 59-137) over a first layer at 14.7 mm/s, where h/dx = 3
  had stopped.
- So the noise-free model liquid with the first-guess s_ff and s_fs behaves like a liquid with a yield
  stress: at h/dx = 3 a film ends at rest at wall shear stresses up to at least 17 Pa, and at 67 Pa it flows
  with a plug where the stress is below about 30 Pa. These runs do not give one yield stress (the flowing
  runs were still creeping), and at h/dx = 4 and 5 the same stress gets closer to Nusselt. The bulk liquid alone,
  with no wall and no free surface, holds a larger stress still (next section). For users: slow film
  flows at 1 g are outside what this model reproduces. The GPU prewetted films moved with the droplets rather
  than as Nusselt films (above)."""


def films_section(w) -> str:
    """Test 4 (trailing films) from films_cuda.json / films_cpu.json; returns a status line."""
    d = lane_data("films")
    if d is None:
        return "not run"
    plt = _plt()
    t = np.array([e["time"] for e in d["samples"]])
    dx = d["dx"]
    w(f"### Trailing films (test 4; {d['device']}, reduced size)")
    w("")
    if not d.get("wall_repulsion"):
        w("This run predates the wall repulsion (k = 0): the wetting lanes' fluid seeped into the wall (see \"Fluid")
        w("inside the wall\" above), and detect_film counts such fluid as film (negative thickness): these are not")
        w("trailing films, and no droplet moved more than a fraction of a millimetre.")
        w("")
    w(f"`validation/run_films.py`: one lane per wall wetting (s_fs from the Young-Dupre first guess for the lane's target "
      f"angle), {d['volume_ul']:g} uL droplets ({d['counts'][0]} particles, h = {d['h_over_dx']:g} dx, dx = {dx * 1e6:.0f} um, "
      f"mu = {d['viscosity']:g} Pa s) on a {d['inclination_deg']:g} deg incline, {t[-1] * 1e3:.1f} ms after the relaxation "
      f"({d.get('wall_s', math.nan):.0f} s{'' if 'final' in d or len(d['samples']) > 1 else ', incomplete'}). Film: "
      "`analysis.detect_film` (fluid in at most two layers, more than 2 h from the droplet body).")
    w("")
    w("| target angle [deg] | s_fs/s_ff | distance travelled [mm] | U(end) [m/s] | film particles at start / end | film mass [ug] | thickness [dx] | film gained per distance [mg/m] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    parts = []
    for k, a in enumerate(d["angles_deg"]):
        first, last = d["samples"][0]["lanes"][k], d["samples"][-1]["lanes"][k]
        dist = last.get("travelled", 0.0)
        gained = last["film_mass"] - first["film_mass"]
        per = gained / dist if dist > 2.0 * dx else math.nan
        w(f"| {a:g} | {d['s_fs_over_s_ff'][k]:.3f} | {dist * 1e3:.3f} | {last['u_body']:.3g} | {first['film_count']} / "
          f"{last['film_count']} | {last['film_mass'] * 1e9:.3g} | {last['film_thickness'] / dx:.2f} | "
          + (f"{per * 1e6:.3g}" if math.isfinite(per) else "- (moved < 2 dx)") + " |")
        parts.append(f"{a:g} deg: {dist * 1e3:.2f} mm, {last['film_count']} film particles")
        ax.plot(t * 1e3, [e["lanes"][k].get("travelled", 0.0) * 1e3 for e in d["samples"]], marker=".", label=f"{a:g} deg")
    w("")
    ax.set_xlabel("t [ms]")
    ax.set_ylabel("distance travelled by the droplet body [mm]")
    ax.set_title("Trailing-film lanes")
    ax.legend(fontsize=7)
    save_figure(fig, "films.png")
    w("![films](films.png)")
    w("")
    moved = max(abs(d["samples"][-1]["lanes"][k].get("travelled", 0.0)) for k in range(len(d["angles_deg"])))
    if moved < 5.0 * dx:
        w(f"No droplet slid (the farthest moved {moved * 1e3:.3f} mm, {moved / dx:.1f} dx), so no trail could form: at this")
        w("reduced size the droplets stay pinned on the incline; the test needs the full-size run (GPU).")
        w("")
    return f"{d['device']}, reduced size ({d['volume_ul']:g} uL, {t[-1] * 1e3:.0f} ms): " + "; ".join(parts)


def seepage_section(w) -> None:
    """Fluid below the wall surface in the sessile runs: the lowest particle of each droplet at the
    end of its settling (traces' lowest height above the wall plane, in dx)."""
    rows = []
    for tag in SESSILE_TAGS:
        for hdx, t in sorted(load(tag).items()):
            tr = t.meta.get("sessile_traces")
            if not tr:
                continue
            dx = t.meta.get("sessile_dx_m", 1e-4)
            mu = t.meta.get("sessile_fluid", {}).get("viscosity", math.nan)
            k = t.options.get("wall_repulsion", 0.0)
            for j, a in enumerate(t.angles):
                low = tr[-1]["lowest_height_m"][j] / dx
                rows.append(f"| {mu:g} | {k:g} | {hdx:g} | {a.ratio:g} | {a.initial_angle:.0f} | {low:.2f} | {a.theta:.1f} |")
    if not rows:
        return
    w("### Fluid inside the wall (sessile runs)")
    w("")
    w("The lowest particle of each sessile droplet at the end of its settling, above the wall surface (the wall is 7-9")
    w("layers thick: -7.5 dx is its bottom layer at h/dx = 4). Without the wall repulsion, every droplet at water's")
    w("viscosity with s_fs/s_ff >= 0.5 that started spread has fluid down at the bottom of the wall (it seeped through")
    w("the gaps of the wall lattice: at h >= 4 dx the summation density barely notices a particle between lattice")
    w("sites). With `Parameters.wall_repulsion` k = 0.01 (now on in the scene builders) none does, and the angles")
    w("barely move: the contact-angle hysteresis is not caused by the seepage.")
    w("")
    w("| mu [Pa s] | wall repulsion k | h/dx | s_fs/s_ff | start [deg] | lowest particle [dx] | theta [deg] |")
    w("| --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        w(r)
    w("")


def chi2_exceedance(chi2: float, dof: int) -> float:
    """P(X >= chi2) for X chi-squared with ``dof`` (a positive integer) degrees of freedom, in closed form: for even
    dof exp(-x/2) sum_{i < dof/2} (x/2)^i / i!; for odd dof erfc(sqrt(x/2)) + sqrt(2 x / pi) exp(-x/2)
    sum_{i=1}^{(dof-1)/2} x^(i-1) / (1 3 5 ... (2 i - 1))."""
    if dof < 1 or int(dof) != dof:
        raise ValueError(f"chi^2 needs a positive whole number of degrees of freedom, got {dof}")
    x = max(float(chi2), 0.0)
    if dof % 2 == 0:
        term, total = 1.0, 1.0
        for i in range(1, dof // 2):
            term *= 0.5 * x / i
            total += term
        return math.exp(-0.5 * x) * total
    term, total = 1.0, 0.0
    for i in range(1, (dof - 1) // 2 + 1):
        term = 1.0 if i == 1 else term * x / (2 * i - 1)
        total += term
    return math.erfc(math.sqrt(0.5 * x)) + math.sqrt(2.0 * x / math.pi) * math.exp(-0.5 * x) * total


class LaplaceFit(NamedTuple):
    """P = P0 + k sigma / R through a table's radii, weighted by the probe pressures' standard errors."""

    sigma: float  # [N/m]
    sigma_error: float  # [N/m], from the points' errors alone
    p0: float  # [Pa]
    p0_error: float  # [Pa]
    coefficient: float  # C of sigma = C s_ff n0^2 h^5
    chi2: float  # sum of the squared residuals in units of the points' errors
    dof: int  # radii - 2

    @property
    def birge(self) -> float:
        """sqrt(chi^2 / dof): about 1 where the points' errors cover their scatter about the line, above where
        they are too small by about that factor."""
        return math.sqrt(self.chi2 / self.dof)

    @property
    def p_value(self) -> float:
        """Chance of a chi^2 this large or larger were the errors right and the law P = P0 + k sigma / R exact."""
        return chi2_exceedance(self.chi2, self.dof)

    SCATTER_P = 0.05
    """[-] below this p-value the report calls the points' errors too small for their scatter."""


@dataclass
class ThermalGroup:
    """One run_laplace_thermal table: one device, h/dx, noise speed and s_ff scale, several radii."""

    table: CalibrationTable

    def __post_init__(self):
        # run_laplace_thermal merges only runs of the same settings, geometry included; the factor below relies on it
        odd = sorted({p.geometry for p in self.table.laplace} - {self.geometry})
        if odd:
            raise ValueError(f"a thermal Laplace table of {self.geometry} points also holds {odd} points; "
                             "sigma = P R / k needs one geometry per table")

    @property
    def devices(self) -> list[str]:
        """The device of each run merged into the table (one entry where all runs had the same)."""
        d = self.table.meta["device"]
        return list(d) if isinstance(d, list) else [d]

    @property
    def device(self) -> str:
        return self.devices[0].split(" (")[0]

    def cards(self) -> str:
        """Which card measured which radii, e.g. "..., u0 = 0.02 c: R = 6-16 h on NVIDIA H100 80GB HBM3, 18-20 h on
        NVIDIA H200" (the runs' radii from meta "run_radii"; all radii on one card where a table has one device)."""
        runs = self.table.meta.get("run_radii") or [[p.radius_over_h for p in self.points]]
        devices = self.devices if len(self.devices) == len(runs) else self.devices[:1] * len(runs)
        by: dict[str, list[float]] = {}
        for dev, radii in zip(devices, runs):
            by.setdefault(dev.split(" (")[-1].rstrip(")"), []).extend(radii)

        def span(r):
            return f"{min(r):g}-{max(r):g} h" if len(r) > 1 else f"{min(r):g} h"

        return f"{self.label}: " + ", ".join(f"R = {span(r)} on {card}" if k == 0 else f"{span(r)} on {card}"
                                               for k, (card, r) in enumerate(by.items()))

    @property
    def mach(self) -> float:
        return self.table.meta["thermal"]["mach"]

    @property
    def scale(self) -> float:
        return self.table.meta["thermal"].get("s_ff_scale", 1.0)

    @property
    def geometry(self) -> str:
        """"sphere" (free droplets, P = 2 sigma / R) or "cylinder" (liquid columns, P = sigma / R)."""
        return self.table.meta["thermal"].get("geometry", "sphere")

    @property
    def factor(self) -> float:
        """k of P = k sigma / R: 2 for droplets, 1 for columns."""
        return 1.0 if self.geometry == "cylinder" else 2.0

    @property
    def body(self) -> str:
        return (f"columns (L = {self.table.meta['thermal']['column_length_over_h']:g} h)" if self.geometry == "cylinder"
                else "droplets")

    @property
    def label(self) -> str:
        return (f"{self.device}, h/dx = {self.table.h_over_dx:g}, u0 = {self.mach:g} c"
                + (f", s_ff x {self.scale:g}" if self.scale != 1.0 else "")
                + (f", {self.body}" if self.geometry != "sphere" else ""))

    def protocol(self) -> dict:
        """The run's steps, sampling and noise, without the body's shape (what a column and a droplet must share to be
        compared)."""
        return {k: v for k, v in self.table.meta["thermal"].items() if k not in ("geometry", "column_length_over_h")}

    @property
    def law(self) -> str:
        return "P R" if self.geometry == "cylinder" else "P R / 2"

    @property
    def points(self):
        return sorted(self.table.laplace, key=lambda p: p.radius_over_h)

    def sigma_points(self) -> list[tuple[float, float, float]]:
        """(R/h, sigma = P R / k, its standard error) per radius (k = 2 for droplets, 1 for columns)."""
        return [(p.radius_over_h, p.sigma, p.pressure_error * p.radius / self.factor) for p in self.points]

    def consistent(self) -> bool:
        """Whether every pair of radii agrees in sigma = P R / k within 2 combined standard errors."""
        pts = self.sigma_points()
        return len(pts) > 1 and all(abs(a[1] - b[1]) <= 2.0 * math.hypot(a[2], b[2]) for i, a in enumerate(pts) for b in pts[i + 1:])

    def fit(self) -> LaplaceFit | None:
        """P = P0 + k sigma / R by weighted least squares over the radii, or None for fewer than 3 radii (two fix the
        line and test nothing)."""
        pts = self.points
        if len(pts) < 3:
            return None
        x = np.array([self.factor / p.radius for p in pts])
        y = np.array([p.pressure for p in pts])
        sw = 1.0 / np.array([p.pressure_error for p in pts])
        A = np.stack([np.ones_like(x), x], axis=1) * sw[:, None]
        cov = np.linalg.inv(A.T @ A)
        p0, sg = cov @ (A.T @ (y * sw))
        t = self.table
        c = reduced_surface_tension(sg, dx=pts[0].dx, h_over_dx=t.h_over_dx,
                                    normalisation=t.options.get("kernel_normalisation", "exact")) / pts[0].s_ff
        chi2 = float(np.sum(((y - p0 - sg * x) * sw) ** 2))
        return LaplaceFit(float(sg), math.sqrt(cov[1, 1]), float(p0), math.sqrt(cov[0, 0]), float(c), chi2, len(pts) - 2)

    def summary(self) -> str:
        pts = self.sigma_points()
        line = (f"{self.label}: sigma = {self.law} = " + ", ".join(f"{s:.3g} +- {e:.2g}" for _, s, e in pts)
                + f" N/m at R = {', '.join(f'{r:g}' for r, _, _ in pts)} h ("
                + ("one radius" if len(pts) < 2 else "radii agree within 2 standard errors" if self.consistent()
                   else "radii disagree by more than 2 standard errors") + ")")
        f = self.fit()
        if f is not None:
            line += (f"; P = P0 + {'2 ' if self.factor == 2.0 else ''}sigma / R: sigma = {f.sigma:.3g} +- {f.sigma_error:.2g} N/m, "
                     f"P0 = {f.p0:.3g} +- {f.p0_error:.2g} Pa, C = {f.coefficient:.4g}, chi^2 = {f.chi2:.3g} for {f.dof} degrees of "
                     f"freedom (p = {f.p_value:.2g}" + (f": the errors do not cover the scatter about the line; scaled by "
                                                       f"sqrt(chi^2 / dof) = {f.birge:.2g}, sigma +- {f.birge * f.sigma_error:.2g} N/m)"
                                                       if f.p_value < f.SCATTER_P else ")"))
        return line


@dataclass
class ThermalSummary:
    groups: list[ThermalGroup] = field(default_factory=list)

    def _first_guess(self, mach: float, h_over_dx: float, geometry: str) -> list[ThermalGroup]:
        return [g for g in self.groups if math.isclose(g.mach, mach) and g.scale == 1.0
                and g.table.h_over_dx == h_over_dx and g.geometry == geometry]

    def sigma_fit(self, mach: float, h_over_dx: float) -> float:
        """sigma [N/m] of the fit P = P0 + 2 sigma / R through the first-guess droplets at noise speed ``mach`` and
        h/dx (the first such table with a fit), NaN without one."""
        for g in self._first_guess(mach, h_over_dx, "sphere"):
            f = g.fit()
            if f is not None:
                return f.sigma
        return math.nan

    def column_check(self, mach: float, h_over_dx: float) -> list[tuple[float, float, float, float, float]]:
        """(R/h, sigma of the droplet, its error, sigma of the column, its error) at every radius both were measured
        at (noise speed ``mach``, h/dx, first-guess s_ff, the same steps and sampling)."""
        out = []
        for c in self._first_guess(mach, h_over_dx, "cylinder"):
            for d in self._first_guess(mach, h_over_dx, "sphere"):
                if d.protocol() != c.protocol():
                    continue
                drops = {r: (s, e) for r, s, e in d.sigma_points()}
                out += [(r, *drops[r], s, e) for r, s, e in c.sigma_points() if r in drops]
        return sorted(out)

    #: a column's sigma counts towards a table's radii only this precise (its error / sigma): a loose point
    #: agrees with anything
    COLUMN_PRECISION = 0.1

    def columns_agree(self, mach: float, h_over_dx: float) -> bool:
        """Columns and droplets measured at a shared radius, agreeing within 2 combined errors at every one.
        (Curvature corrections to sigma differ between the shapes, delta / R against 2 delta / R for a Tolman
        length delta, so agreement is expected to that order only.)"""
        both = self.column_check(mach, h_over_dx)
        return bool(both) and all(abs(sd - sc) <= 2.0 * math.hypot(ed, ec) for _, sd, ed, sc, ec in both)

    def radii(self, mach: float, h_over_dx: float) -> set[float]:
        """R / h measured at noise speed ``mach`` and h/dx with the first-guess s_ff (all devices together): the
        droplets' radii, and the columns' where columns and droplets agree at the radii both have (those of them
        with sigma to ``COLUMN_PRECISION``)."""
        out = {r for g in self._first_guess(mach, h_over_dx, "sphere") for r, _, _ in g.sigma_points()}
        if self.columns_agree(mach, h_over_dx):
            out |= {r for g in self._first_guess(mach, h_over_dx, "cylinder") for r, s, e in g.sigma_points()
                    if e <= self.COLUMN_PRECISION * s}
        return out

    def coverage(self, mach: float) -> str:
        """Per h/dx: the radii measured at noise speed ``mach`` (all devices together), per s_ff scale, flagged where
        a table's radii disagree by more than 2 combined standard errors (with the p-value of its fit's chi^2, which
        weighs all radii at once: with many radii one pair more than two errors apart can come by chance)."""
        by: dict[float, dict[tuple[float, str], set]] = {}
        disagree: dict[tuple[float, float, str], list[str]] = {}  # the disagreeing tables' fit p-values, where fitted
        for g in self.groups:
            if math.isclose(g.mach, mach):
                by.setdefault(g.table.h_over_dx, {}).setdefault((g.scale, g.body), set()).update(p.radius_over_h for p in g.points)
                if len(g.points) > 1 and not g.consistent():
                    f = g.fit()
                    disagree.setdefault((g.table.h_over_dx, g.scale, g.body), []).extend(
                        [] if f is None else [f"{f.p_value:.2g}"])

        def span(r):
            return f"{min(r):g}-{max(r):g} h" if len(r) > 1 else f"{min(r):g} h"

        def one(h, key, r):
            x, body = key
            ps = disagree.get((h, x, body))
            flag = ("" if ps is None else " (radii disagree" + (f"; fit chi^2 p = {', '.join(ps)}" if ps else "") + ")")
            what = (f"R = {span(r)}" if x == 1.0 else f"s_ff x {x:g} at {span(r)}") + flag
            if body == "droplets":
                return what
            both = self.column_check(mach, h)
            match = ("" if x != 1.0 else ", no radius shared with droplets of its protocol" if not both
                     else ", agreeing with the droplets" if self.columns_agree(mach, h) else ", not agreeing with the droplets")
            precise = {rr for g in self._first_guess(mach, h, "cylinder") for rr, sg, e in g.sigma_points()
                       if e <= self.COLUMN_PRECISION * sg}
            if x == 1.0 and precise != r:
                match += f" (sigma to 10 % at {span(precise) if precise else 'none'})"
            return f"{body} {what}{match}"

        return "; ".join(f"h/dx {h:g}: " + ", ".join(one(h, k, r) for k, r in sorted(sc.items(), key=lambda kv: (kv[0][0] != 1.0, kv[0][1] != "droplets")))
                         for h, sc in sorted(by.items()))


def thermal_laplace_section(w) -> ThermalSummary:
    """The Laplace test at constant temperature (validation/run_laplace_thermal.py): table, fits, figure."""
    out = ThermalSummary()
    paths = sorted(DATA.glob("laplace_thermal_*.json"))
    if not paths:
        return out
    out.groups = sorted((ThermalGroup(CalibrationTable.load(p)) for p in paths),
                        key=lambda g: (g.table.h_over_dx, g.device, g.mach, g.scale, g.geometry))
    w("### Surface tension at constant temperature (`validation/run_laplace_thermal.py`)")
    w("")
    w("A relaxed droplet at rest is solid-like: its probe pressure holds the stress of the arrangement it froze in")
    w("(the tables above: with a quench it even rises with R). `calibration.measure_laplace_thermal` keeps the free")
    w("droplets under the anneal's Langevin noise at a constant RMS speed u0 per component (`Parameters.anneal_cool_steps`")
    w("= 1) and averages P_mech, kinetic part included, after damped relaxation steps and steps under the noise")
    w("(steps per table below; errors: standard error of the means of blocks of 10 samples; drift: mean of the window's")
    w("second half minus its first). A liquid in mechanical equilibrium with vacuum then has <P_mech> = 2 sigma(T) / R")
    w("at that temperature, whatever its particle arrangement.")
    w("")
    w("Liquid columns (`--geometry cylinder`, `SceneBuilder.add_column`) are cylinders of radius R across a box periodic")
    w("along y of length L, probed by a cylinder of the droplets' probe radius spanning L: <P_mech> = sigma / R, with")
    w("3 L / (4 R) of a droplet's particles (15 % at R = 20 h, L = 4 h). Their sigma is P R, the droplets' P R / 2, so")
    w("with half the signal, read in a probe of pi r_p^2 L instead of 4/3 pi r_p^3: in the same window its error is")
    w("2 sqrt(4 r_p / (3 L)) times a droplet's (3.7 at R = 20 h with r_p = R / 2), and at equal precision a column costs")
    w("about 4 r_p / R = 2 times the droplet's particle-steps. A column counts towards a table's radii only where columns")
    w("and droplets agree at the radii both have and its own error is within 10 % of its sigma.")
    w("")
    w("| device | h/dx | body | s_ff [N] | u0 / c | u0 [m/s] | steps (relax + noise + window) | R/h | R [m] | particles | P_mech [Pa] | drift [Pa] | kinetic part [Pa] | sigma [N/m] | C | wall [s] (per run) |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for g in out.groups:
        t, th = g.table, g.table.meta["thermal"]
        wall = t.meta.get("wall_s", math.nan)
        wall = " + ".join(f"{v:.0f}" for v in wall) if isinstance(wall, list) else f"{wall:.0f}"
        for p in g.points:
            err = p.pressure_error * p.radius / g.factor
            w(f"| {g.device} | {t.h_over_dx:g} | {g.body} | {p.s_ff:.3g} | {g.mach:g} | {th['anneal_speed']:.3g} | "
              f"{th['relax_steps']} + {th['equilibrate_steps']} + {th['window_steps']} | {p.radius_over_h:g} | {p.radius:.4g} | "
              f"{p.count} | {p.pressure:.4g} +- {p.pressure_error:.2g} | {p.pressure_drift:+.2g} | "
              f"{p.pressure - p.pressure_virial - p.pair_virial:.4g} | {p.sigma:.3g} +- {err:.2g} | {p.coefficient:.4g} | {wall} |")
    w("")
    cards = [g.cards() for g in out.groups if g.device != "cpu"]
    if cards:
        w("Cards: " + "; ".join(cards) + ".")
        w("")
    for g in out.groups:
        w("- " + g.summary())
    for h in sorted({g.table.h_over_dx for g in out.groups}):
        both = out.column_check(0.02, h)
        if both:
            w(f"- Columns against droplets, h/dx = {h:g}, u0 = 0.02 c: " + "; ".join(
                f"R = {r:g} h: {sd:.3g} +- {ed:.2g} / {sc:.3g} +- {ec:.2g} N/m ({abs(sc - sd) / math.hypot(ed, ec):.1f} combined errors apart)"
                for r, sd, ed, sc, ec in both) + (" - they agree" if out.columns_agree(0.02, h) else " - they do not agree") + ".")
    w("")
    plt = _plt()
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12.0, 4.6))
    for k, g in enumerate(out.groups):
        pts = g.points
        mk = "s" if g.geometry == "cylinder" else "o"
        ax2.errorbar([p.radius_over_h for p in pts], [p.sigma for p in pts],
                     yerr=[p.pressure_error * p.radius / g.factor for p in pts], fmt=mk + "-", color=f"C{k % 10}", ms=4, lw=0.6,
                     capsize=2, label=g.label)
        x = np.array([g.factor / p.radius for p in pts]) * 1e-3
        col = f"C{k % 10}"
        ax.errorbar(x, [p.pressure for p in pts], yerr=[p.pressure_error for p in pts], fmt=mk, color=col, ms=4,
                    capsize=2, label=g.label)
        f = g.fit()
        if f is not None:
            xx = np.linspace(0.0, x.max() * 1.1, 20)
            ax.plot(xx, f.p0 + f.sigma * xx * 1e3, "-", color=col, lw=0.8)
            ax.plot(xx, f.sigma * xx * 1e3, ":", color=col, lw=0.8)
    ax.set_xlabel("k / R [1/mm] (k = 2 for droplets, 1 for columns (squares))")
    ax.set_ylabel("<P_mech> in the probe [Pa]")
    ax.set_title("Laplace at constant temperature: fit P0 + k sigma / R (solid), Laplace law k sigma / R (dotted)", fontsize=8)
    ax.set_xlim(left=0.0)
    ax.legend(fontsize=6)
    ax2.set_xlabel("droplet or column radius R / h")
    ax2.set_ylabel("sigma = <P_mech> R / k [N/m]")
    ax2.set_title("Laplace at constant temperature: sigma per radius (flat where P = k sigma / R)", fontsize=8)
    ax2.set_ylim(bottom=0.0)
    save_figure(fig, "laplace_thermal.png")
    w("![Laplace at constant temperature](laplace_thermal.png)")
    w("")
    w(THERMAL_FINDINGS)
    w("")
    return out


# written from the tables above when they were measured (the tables and fits themselves regenerate from the data)
THERMAL_FINDINGS = """Findings (written from the tables above, as measured).

- At u0 = 0.02 c the probe pressure falls as 1 / R at h/dx = 3, 4 and 5, over R = 3-20 h (h/dx 3), 6-20 h (4)
  and 4-16 h (5). h/dx = 4: P R / 2 = 0.206-0.234 N/m at R = 6-20 h (2.14 M particles at 20 h), fit P = P0 + 2
  sigma / R: sigma = 0.220 +- 0.007 N/m, P0 = 1.5 +- 2.8 Pa (C = 0.0426); the radii agree within two errors:
  P R / 2 is 0.220-0.226 at 8-14 h, 0.232-0.234 at 16-18 h and 0.215 +- 0.008 at 20 h (session 33), so the rise
  at 16-18 h does not go on. Up to 18 h the fit was 0.212 +- 0.009 N/m, P0 = 5 +- 4 Pa. h/dx = 5: 0.214-0.237 N/m at R = 4-16 h
  (2.14 M particles at 16 h), sigma = 0.228 +- 0.006 N/m, P0 = 0.6 +- 2.1 Pa (C = 0.0442); 16 h (0.237 +- 0.004,
  session 35, H100) lies 2.5 combined errors above 14 h (0.222 +- 0.004, session 34), which lies 2.3 below 6 h
  (0.237 +- 0.005): the two pairs of radii more than two errors apart, so P R / 2 scatters over 0.222-0.237 at
  6-16 h with no trend in R (8 and 14 h low, 10 h on the fit, 6, 12 and 16 h high; 4 h, 0.214 +- 0.013, low).
  The fit's chi^2 says the same: 12.7 for 5 degrees of freedom (p = 0.026), so the window errors are about 1.6
  times too small for this scatter and the fit's sigma is 0.228 +- 0.010 N/m with its errors scaled by that; at
  h/dx 4 (6.5 for 6, p = 0.37) and 3 (5.1 for 6, p = 0.53) they cover it. With 21-28 pairs of radii one pair more
  than two errors apart can come by chance (h/dx 3's 10 / 20 h, where chi^2 finds nothing), so the pairwise "radii disagree" is the stricter
  test, chi^2 the one that weighs all radii at once. Up to 12 h the fit was 0.228 +- 0.009 N/m, P0 = 1 +- 4 Pa,
  up to 14 h 0.236 +- 0.007 N/m, P0 = -2.9 +- 2.7 Pa. h/dx = 3 is less clean: P R / 2
  is 0.183-0.221 N/m at R = 6-10 h and 0.203-0.217 at 12-20 h (GPU, 905,000 particles at 20 h; CPU 0.185-0.195
  at 3-5 h), so it rises a little with R; the fit through the eight GPU radii leaves sigma = 0.180 +- 0.015 N/m
  with P0 = 12 +- 6 Pa (1.8 errors from 0; C = 0.0349, below all radii's P R / 2 but one), and 10 h and 20 h
  differ by 2.2 combined errors. The drifts (second half of the window minus the first) at 0.02 c are within 1.4
  errors of the difference (about twice the error of the window mean), those of R >= 12 h within 0.8; the
  first CPU tables at s_ff x 1 were written before the drift was recorded.
- Resolution: at the radii both have, h/dx = 4 and 5 give 0.206 / 0.237 (R = 6 h), 0.226 / 0.222 (8 h),
  0.220 / 0.227 (10 h), 0.222 / 0.234 (12 h), 0.223 / 0.222 (14 h) and 0.234 / 0.237 N/m (16 h): 15 % apart at
  6 h, within 3.5 % at 8 and 10 h, 5.5 % (1.5 combined errors) at 12 h, 0.4 % at 14 h, 1.2 % at 16 h. The fits
  differ by 3.8 % (0.8 combined errors, 0.7 with h/dx 5's error scaled by its chi^2; 7.3 %, 1.5 errors, with h/dx
  5's fit to 14 h). h/dx = 3 is 2-17 % (on average 10 %)
  lower than 4 at the same R.
- sigma is proportional to s_ff (h/dx = 3, CPU, R = 3-5 h): s_ff x 0.5, 1 and 2 give C = 0.036-0.040,
  0.036-0.038 and 0.036-0.038, fits 0.095, 0.184 and 0.35 N/m. A fixed u0 / c is a fixed reduced temperature
  m u0^2 / (s_ff h) (c^2 scales with s_ff: u0 = 0.321, 0.454, 0.642 m/s), so the three are one state.
- C rises with h/dx: by the fits 0.035 (3; 0.036-0.043 per radius), 0.043 (4), 0.044 (5), against 0.0424 for
  Kirkwood-Buff and 0.01413 for the first guess (2.5-3.1 times it): with the first-guess s_ff the model's water
  has sigma = 0.18-0.24 N/m at this temperature, not 0.0728.
- The temperature matters. h/dx = 4 (GPU, R = 6-10 h): at u0 = 0.015 c P R / 2 = 0.192-0.196 N/m (fit sigma =
  0.199 +- 0.015 N/m, P0 = -3 +- 9 Pa), at 0.02 c 0.206-0.226, at 0.03 c 0.261-0.276 (fit 0.288 +- 0.023 N/m,
  above all three radii, with P0 = -12 +- 13 Pa): at each speed the radii agree and P0 is within one error of
  0, though the R = 10 h drifts reach 1.7 (0.015 c) and 2.4 (0.03 c) errors of the difference. sigma rises by
  about 40 % from 0.015 c to 0.03 c. h/dx = 5
  (R = 4, 6 h): 0.186 / 0.204 at 0.015 c, 0.214 / 0.237 at 0.02 c, 0.286 / 0.282 N/m at 0.03 c. h/dx = 3: at
  0.015 c (CPU, R = 3-5 h) 0.172-0.179 N/m, P0 = 25 +- 37 Pa; at 0.01 c (CPU) P R / 2 rises with R and the fit
  leaves P0 = 125 +- 29 Pa, as if the droplet kept some frozen stress, as the relaxed ones do (not tested); at
  0.03 c 0.217-0.238 N/m over R = 3-5 h (CPU, P0 = -45 +- 90 Pa) and 0.196-0.247 N/m over 6-10 h (GPU, P0 = 72
  +- 47 Pa), with drifts of one sign in all six. So sigma rises with the noise temperature at every h/dx (a
  real liquid's falls): the noise is part of what is measured, not only a way to unfreeze the droplet, and a
  table holds for its own u0 / c.
- Liquid columns (CPU, h/dx = 3, L = 4 h, the droplets' protocol of 1500 + 3000 + 20000 steps): sigma = P R =
  0.190 +- 0.020, 0.217 +- 0.018 and 0.189 +- 0.017 N/m at R = 3, 4 and 5 h, against the droplets' P R / 2 = 0.185
  +- 0.012, 0.195 +- 0.010 and 0.190 +- 0.009 N/m: 0.2, 1.1 and 0.0 combined errors apart, so a column of the
  model liquid has the droplet's sigma at these radii (P = sigma / R, half the droplet's pressure, as Laplace
  says). Their errors are 1.7-1.8 times the droplets' in the same window, although their probes held 1.2-2 times
  as many particles (the probe-volume estimate above gives 1.4-1.8); the R = 4 h column drifted by +80 Pa (2.6
  errors of the difference). 17,000 particles, 2233 s on the 2-core CPU box beside the test suite and another run.
  With the GPU droplets' protocol (10000-step window), columns of R = 6, 8 and 10 h gave 0.198 +- 0.024, 0.197 +-
  0.030 and 0.230 +- 0.039 N/m against the GPU droplets' 0.185 +- 0.015, 0.221 +- 0.016 and 0.183 +- 0.012 (0.5,
  0.7 and 1.1 combined errors apart): agreeing, but with 12-17 % errors (34,000 particles in each run; 2717 and
  2718 s, two runs at a time).
- Columns on the GPU (H200, session 9; L = 4 h, the droplets' 1500 + 3000 + 10000 steps): h/dx = 4, R = 12-20 h:
  sigma = P R = 0.232 +- 0.026, 0.166 +- 0.023, 0.212 +- 0.035, 0.220 +- 0.025 and 0.193 +- 0.037 N/m at R = 12, 14,
  16, 18 and 20 h, against the droplets' 0.222, 0.223, 0.234 and 0.232 (+- 0.007-0.009) at 12-18 h: 0.4, 2.3, 0.6
  and 0.5 combined errors apart, so by the report's test (every shared radius within two) they do not agree,
  on the one radius of 14 h. h/dx = 5: 0.225 +- 0.013 (R = 12 h; the droplet 0.234 +- 0.004, 0.7 apart) and
  0.239 +- 0.025 N/m (20 h). The columns' errors are 3.9 and 3.0 times the droplets' at 12 h (2.8 predicted),
  6-19 % of sigma; only the h/dx 5 column at 12 h (5.8 %), a radius the droplets have, is within the 10 % that
  would let a column extend a table. At R = 20 h they say sigma is 0.19 +- 0.04 (h/dx 4, 19 %) and 0.24 +- 0.02
  N/m (h/dx 5, 10.4 %), consistent with the droplets' 0.21-0.23, no more. A droplet table to 20 h at the droplets' precision stays the way to meet the bar. Cost: 437,504
  particles (h/dx 4, R = 12 and 20 h) 211 s beside two other runs; 624,096 (h/dx 4, 14-18 h) 187 s over two
  calls; 854,520 (h/dx 5, 12 and 20 h) 579 s over two calls, continuing from the checkpoint; a run of h/dx 5
  columns at 14-18 h (1.22 M) did not finish and its checkpoint went with the machine.
- What the numbers are: the surface tension of the model liquid under this noise. The runs of the scene
  builders have no noise, and a noise-free droplet is solid-like (l = 2 test, relaxed Laplace above), so
  whether its capillary forces follow this sigma is not shown by this test; `calibration.s_ff_for_sigma` on
  these tables (CalibrationTable files, `validation/data/laplace_thermal_*.json`) gives s_ff for a sigma at
  u0 = 0.02 c. `warpsph calibrate` measures this way by default (`--laplace-noise 0.02`).
- Cost (14,500 steps per run): on the H100, alone, R = 14 and 16 h at h/dx = 3 (774,000 particles) took 86 s,
  R = 10 h at h/dx = 4 (268,000) 50 s, R = 4 and 6 h at h/dx = 5 (147,000) 44 s. On the H200, three or four
  runs sharing the card: R = 20 h at h/dx = 3 (905,000) 277 s, R = 16 h at h/dx = 4 (1.10 M) 429 s, R = 10 h
  at h/dx = 5 (524,000) 370 s; R = 12 h at h/dx = 5 (905,000) did not finish in 520 s beside two others. On the
  H200 (session 8), each beside one or two other runs: R = 18 h at h/dx = 4 (1.56 M) 413 s; R = 12 h at h/dx
  = 5 356 s in two calls, the second continuing from the checkpoint of the first (`--checkpoint-dir`; the 31 s
  after its last save were run again). R = 20 h at h/dx = 4 (2.15 M) did not finish in the 455 s of the last
  call nor R = 14 h at h/dx = 5 (1.44 M) in the 195 s it had left, and their checkpoints went with the
  machine. In session 33 (H200) R = 20 h at h/dx = 4 ran 528 s, the first 400 beside the four stand-off runs, until the
  call's budget stopped it and finished in 258 s from its checkpoint in the next call, beside one other run (738 s by its own
  count). In session 34 (H200) R = 14 h at h/dx = 5 ran 530 s, the first 160-175 beside two stand-off runs, until the
  call's budget stopped it, and finished in 156 s from its checkpoint in the next call, alone (605 s by its own count). In session 35 (H100) R = 16 h at h/dx = 5 (2.14 M) ran alone, 567 s until the call's budget stopped it and 219 s
  from its checkpoint in the next call (703 s by its own count). A CPU
  table of three radii (24,000 particles) took 2650-3180 s on this project's 2-core CPU box, two runs at a
  time."""


def swing_period(t: np.ndarray, theta: np.ndarray, skip: float = 2e-3, smooth: int = 3) -> tuple[float, int]:
    """Period [s] of a ringing angle trace and the number of crossings it rests on: theta (a running mean over
    ``smooth`` points) crosses its mean over t >= t[0] + ``skip`` [s] n times, and the period is twice the mean time
    between crossings (nan with fewer than 3 crossings)."""
    keep = t >= t[0] + skip
    t, y = t[keep], theta[keep]
    if len(y) > smooth:
        y = np.convolve(y, np.ones(smooth) / smooth, mode="valid")
        t = t[smooth // 2:smooth // 2 + len(y)]
    y = y - y.mean()
    i = np.nonzero(np.sign(y[1:]) * np.sign(y[:-1]) < 0)[0]
    if len(i) < 3:
        return math.nan, int(len(i))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])  # linear interpolation of each crossing
    return float(2.0 * (tc[-1] - tc[0]) / (len(tc) - 1)), int(len(tc))


def lowest_particle_cell(pt: dict) -> str:
    """The ringing table's lowest-particle entry [dx] of one angle point (a dict of ``AnglePoint``).

    Files written before ``AnglePoint.in_wall`` took the lowest of all the droplet's particles, so a
    negative height there is liquid that seeped into the wall, not the droplet's base; later files
    count those particles apart and give the lowest on or above the plane.
    """
    low = pt["lowest_height"] / pt["dx"]
    cell = f"{low:.2f}" + (" (liquid in the wall)" if low < 0.0 else "")
    n = int(pt.get("in_wall", 0))
    return cell + (f"; {n} particle(s) in the wall" if n else "")


def window_fit_cell(pt: dict, swing: tuple[float, float, float, float] | None) -> str:
    """The ringing table's window cap-fit entry [deg]: mean +- error, and the span of the window's cap-fit samples
    (``swing``, from :func:`trace_window_swings`) where it exceeds ``WINDOW_SWING_DEG`` (still moving when measured)."""
    cell = f"{pt['theta']:.1f} +- {pt['theta_error']:.1f}"
    if swing is not None and swing[1] - swing[2] > WINDOW_SWING_DEG:
        cell += f" (samples span {swing[1] - swing[2]:.1f}: still moving)"
    return cell


RINGING_FINDINGS: dict[str, str] = {
    "_cpuM": "this machine's CPU, session 24, reduced size, no bar (R = 8 dx at dx = 200 um, h = 4 dx), ratio 1.2 at 20 mPa s, "
             "started at 20 and 60 deg (the full-size run of session 24 started this ratio at 20 and 30 deg, both below "
             "the angle they ended at). The anneal erased the start: 0.5 ms after it both droplets stood at 44.5-44.9 deg "
             "(2 atan(H/a)), and they fell together to 33-34 by 10 ms and stayed there. The window's cap fits give 31.9 +- 0.1 "
             "and 30.8 +- 0.04 deg, 1.1 deg apart, from below and above: at this size the protocol establishes about 31 deg "
             "at ratio 1.2, between water's full-size tables (23.8-27.4 deg) and the full-size 20 mPa s value "
             "(35.6-36.1 deg from below in session 24; 36.2 / 35.5 from 20 and 60 deg in session 26).",
    "_cpuN": "session 26: `_cpuM` at h/dx 5 (same dx and R = 8 dx, so h is 1.25 times as long). Again the anneal erased the "
             "start: both droplets left it at 43.0-43.5 deg (0.5 ms), fell to 37.4 at 3 ms, peaked at 42.0 / 43.0 at 5-5.5 ms "
             "and from 18 ms on held at 33.2-34.4 deg (2 atan(H/a)), within 0.8 deg of each other. The window's cap fits give 30.3 +- 0.03 and "
             "29.9 +- 0.03 deg, 0.4 deg apart: means of 31.3 (h/dx 4) and 30.1 deg (h/dx 5), 1.3 deg apart, within the "
             "bar's 5 deg at this size. Lowest particle 0.20 dx: on the wall.",
    "_cpuO": "session 26: ratio 1.0 at h/dx 5, started at 20 and 60 deg. Both left the anneal at 51.2-53.6 deg (0.5 ms), "
             "dipped to 46.4 / 45.2 at 3 ms, peaked at 56.0 / 53.8 at 6 ms and from 12 ms on held at 50.5-54.1 deg (2 atan(H/a)), the 20-degree start "
             "0.5-2.1 deg above the other. The window's cap fits give 51.8 +- 0.03 and 50.3 +- 0.04 deg, 1.5 deg apart; the "
             "full-size h/dx 4 pair (session 26) ended at 48.5 / 52.2. Lowest particle 0.20 dx.",
    "_cpuP": "session 26: `_cpuO` at h/dx 4 (ratio 1.0, starts 20 and 60 deg). Both left the anneal at 53.6-54.4 deg "
             "(0.5 ms), dipped to 44.6 / 45.0 at 3.5 ms, peaked at 50.3 / 50.8 at 6-6.5 ms and from 12 ms on held at "
             "47.5-48.7 deg (2 atan(H/a)), within 0.9 deg of each other. The window's cap fits give 50.5 +- 0.05 and "
             "50.4 +- 0.04 deg, 0.1 deg apart: means of 50.4 (h/dx 4) and 51.0 deg (h/dx 5, `_cpuO`), 0.6 deg apart, "
             "within the bar's 5 deg at this size; the full-size h/dx 4 mean is 50.4 (48.5 / 52.2). Lowest particle "
             "0.20 dx.",
    "_cpuA": "this machine's CPU, session 17, reduced size, no bar (R = 8 dx at dx = 200 um, the GPU droplets' "
             "1.6 mm), ratio 0.3. The anneal left both starts at the same angle (108.7 and 105.0 deg 0.5 ms after it): at this size it erased the start. From there both "
             "swung up together, past the angle they settle about: peaks of 129.6 / 134.7 deg at 10-11.5 ms, troughs of "
             "116.7 / 111.3 at 21-21.5 ms, peaks of 123.9 / 126.1 at 30-31 ms, so a period of about 20 ms and a swing that "
             "shrinks 2-4-fold in each. The window (41-51 ms) gives 123.0 +- 0.6 and 122.5 +- 2.0 deg, the starts 0.5 deg apart. "
             "A window at 6-12 ms, as in the GPU tables, would have caught the first peak, 7-12 deg above that.",
    "_cpuB": "the same at ratio 0.25. Both starts left the anneal at 113 deg, peaked at 145.6 / 146.8 deg at 11-11.5 ms, "
             "fell to 120.1 / 119.6 at 23-24 ms and rose to 138.8 / 139.6 at 32 ms (period 21.5-22 ms by the crossings). "
             "The mean over the last 20 ms of settling is 130.9 / 130.4 deg. The 10 ms window (half a period, from a peak "
             "to the next trough) gives 128.1 +- 2.1 and 127.8 +- 2.2 deg, 0.3 deg apart: the starts agree, but a window "
             "of half a period is biased by the phase it covers.",
    "_cpuC": "as _cpuA (ratio 0.3) at 20 mPa s. Both starts left the anneal at 109-110 deg, peaked at 124.7 / 127.9 deg "
             "at 9-10.5 ms and stayed within 1.5 deg of their window means from 11.5 and 15 ms on. The window (41-51 ms) gives "
             "122.6 +- 0.1 and 122.8 +- 0.2 deg: the starts 0.2 deg apart, and 1.6-1.8 deg above water's mean over the "
             "last 20 ms of settling (121.0 deg, _cpuA), within 0.4 deg of water's window.",
    "_cpuD": "as _cpuB (ratio 0.25) at 20 mPa s. Peaks of 143.5 / 143.4 deg at 10-11.5 ms, troughs of 129.0 / 128.8 "
             "at 18.5-20.5 ms, and within 1.5 deg of their window means from 32 ms on. The window gives 132.3 +- 0.4 and 132.1 "
             "+- 0.4 deg, 0.2 deg apart, 1.2-1.9 deg above water's mean over the last 20 ms of settling (130.9 / 130.4 "
             "deg, _cpuB). So the viscosity changes the swing but not, to 2 deg, the angle it swings about, and at 20 "
             "mPa s 40 ms of settling measure that angle to a few tenths of a degree.",
    "_cpuE": "ratio 0.2 at 20 mPa s, the ratio whose droplets left the wall in every GPU run (water's viscosity). Here "
             "neither start lost its contact layer (2 atan(H/a) had a value at every trace point), but the lowest "
             "particle rose from 0.4 dx after the anneal to 0.62-0.68 dx in the window (0.32-0.41 dx at ratios 0.25-0.3), "
             "above the 0.5 dx by which the calibration calls a droplet lifted off (`AnglePoint.LIFT_OFF`; the GPU's "
             "ratio-0.2 droplets: 0.55-0.97 dx). So these droplets hover on the wall rather than sit on it, and their "
             "angle is no contact angle by that rule. They left the anneal at 120-121 deg, swung up to 156.7 / 157.1 deg at "
             "12.5 ms, down to 136 deg at 24 ms and up to 146-149 at 33 ms: at this ratio the swing is not yet dead after 40 "
             "ms. The window gives 141.3 +- 1.1 and 140.3 +- 1.3 deg, 1.0 deg apart (means over the last 20 ms of settling "
             "141.5 / 142.5).",
    "_cpuQ": "session 28: `_cpuE` (ratio 0.2, h/dx 4, 20 mPa s) without the wall repulsion (k = 0, `Parameters`' "
             "default: the model as written), to see whether the repulsion is what lifts the non-wetting droplets. "
             "Liquid went into the wall: from the first trace point (0.5 ms after the anneal) to the end, each "
             "droplet's lowest particle lay 6.86-6.93 dx below the wall plane, in the wall's lattice (this file, "
             "written before `AnglePoint.in_wall`, does not count how many). So the run cannot tell whether the "
             "body hovers, and the window's cap fits (96.5 +- 6.0 and 103.1 +- 6.0 deg, 40-45 deg below 2 atan(H/a) "
             "of the same samples) are spoiled; the cause was not traced (no state was kept). 2 atan(H/a), which "
             "counts only liquid on or above the plane, swung higher than with k = 0.01 (peaks of 166.1 / 174.7 deg "
             "at 11.5-13 ms against 156.7 / 157.1, troughs of 132.0 / 129.2 at 24-26 ms) about the same angle: means "
             "over the last 20 ms of settling 142.1 / 140.9 deg (141.5 / 142.5 with k = 0.01), window means "
             "143.4 / 141.9 (141.3 / 140.6). So the repulsion moves this ratio's angle by 2 deg or less, and without "
             "it even a non-wetting droplet leaks into the wall under the anneal's noise.",
    "_cpuR": "session 28: `_cpuH` (ratio 0.25, h/dx 5, 20 mPa s) without the wall repulsion (k = 0), beside `_cpuQ` "
             "(9425 s). As at ratio 0.2, liquid went into the wall: each droplet's lowest particle lay 8.81-8.98 dx "
             "below the wall plane from 0.5 ms after the anneal to the end (this file counts no particles), and the "
             "window's cap fits (74.4 +- 5.0 and 69.8 +- 4.4 deg, 63 deg below 2 atan(H/a)) are spoiled. 2 atan(H/a) "
             "peaked at 155.7 / 158.6 deg at 9-9.6 ms (154.5 / 156.0 with k = 0.01), fell to 123.0 / 121.2 at 21-22 ms "
             "and averaged 137.2 / 135.3 over the last 20 ms of settling (135.1 / 133.3 with k = 0.01); window means "
             "137.6 / 133.0 (133.5 / 131.3). So at h/dx 5 too the repulsion moves the angle by 1.7-4.1 deg and keeps "
             "the liquid out of the wall.",
    "_cpuS": "session 28: a shorter diagnostic of `_cpuQ` (ratio 0.2, h/dx 4, k = 0, one start at 156.9 deg, anneal 14 ms "
             "instead of 56, 6 ms of settling, 2 ms window), with the code that counts the liquid in the wall "
             "(`AnglePoint.in_wall`) and keeps it out of the fits. By 0.5 ms after the anneal 91 of the droplet's 2145 "
             "particles (4.2 %) lay below the wall plane; 89 stayed there to the end. The body's lowest particle rose "
             "from 0.21 dx to 0.53-0.56 dx as 2 atan(H/a) swung up from 118.9 to 156.6 deg (no settled angle: 8 ms "
             "in all). The window's cap fit, now of the body alone, gives 153.4 +- 4.5 deg beside 2 atan(H/a)'s 150.3 "
             "(in `_cpuQ`, with the seeped liquid in the fit, 96-103 deg beside 142-143).",
    "_cpuT": "session 28: `_cpuS` with the wall repulsion (k = 0.01), beside it on the same CPU: no liquid in the wall "
             "(in_wall 0 throughout). 2 atan(H/a) followed `_cpuS`'s within 3.9 deg at every trace point (122.9 to 153.0 "
             "deg); the window gives a cap fit of 150.6 +- 3.4 deg (153.4 without the repulsion), 2 atan(H/a) 147.4 "
             "(150.3), and a lowest particle of 0.60 dx (0.55). So the repulsion keeps the liquid out of the wall and "
             "moves the angle by 3 deg or less; the body's rise above 0.5 dx comes with or without it.",
    "_cpuF": "ratio 0.15 at 20 mPa s. Both starts bounced on the wall: 2 atan(H/a) reached 175-176 deg by 6.5 ms, the "
             "droplets left the contact layer at about 12-18 ms (no angle; lowest particle up to 1.4 dx above the "
             "wall), came back and went on bouncing at 160-176 deg (lowest particle 0.95-0.98 dx in the window). The window's 170.7 +- 9.9 and 170.1 +- 10.3 deg are "
             "no established angle: at this ratio the wall's attraction barely holds the droplet.",
    "_cpuG": "as _cpuC (ratio 0.3, 20 mPa s) at h/dx 5 (same dx and R = 8 dx, so h is 1.25 times as long; session 18). "
             "The swing was larger and lasted longer than at h/dx 4: peaks of 133.9 / 131.0 deg at 8.5-10 ms, troughs of "
             "118.6 / 120.6 at 18.5-23.5 ms, within 1.5 deg of the window means from 26 and 38 ms on (11 and 14.5 at h/dx 4). "
             "The window (41-50 ms) gives 122.2 +- 0.8 and 122.3 +- 0.2 deg: the starts 0.1 deg apart and 0.3-0.6 deg "
             "below _cpuC's 122.6 / 122.8. So at this size, under the 20 mPa s protocol, h/dx 4 and 5 agree at ratio 0.3 "
             "to well within the bar's 5 deg (the water tables' GPU entries at this ratio differ by up to 4.4 deg, "
             "each measured mid-swing). Lowest particle in the window 0.36 / 0.24 dx: on the wall.",
    "_cpuH": "as _cpuD (ratio 0.25, 20 mPa s) at h/dx 5. Again a larger swing than at h/dx 4: peaks of 154.5 / 156.0 "
             "deg at 11.6 ms, troughs of 130.0 / 127.1 at 20.5-22.5 ms, up again to 139.8-140.1 at 34-35 ms, and still "
             "moving in the window (its cap fits span 134.0-136.9 and 132.3-134.9 deg). The window gives 134.9 +- 0.9 and "
             "133.2 +- 0.9 deg: the starts 1.7 deg apart, 1.0-2.8 deg above _cpuD's 132.3 / 132.1. From 30 ms on the lowest "
             "particle moved between 0.39 and 0.52 dx, with window means of 0.46 / 0.50 dx: on the edge of the lift-off "
             "rule (`AnglePoint.LIFT_OFF` = 0.5 dx; the second start's 0.497 dx is just inside it). So at this size the "
             "h/dx 4-5 difference at ratio 0.25 is within the bar's 5 deg, but the h/dx 5 droplet barely sits on the wall "
             "and 40 ms of settling did not bring it to rest.",
    "_cpuJ": "ratio 0.4 at 20 mPa s, h/dx 4 (the gap between 88 and 122 deg of the water tables). Hardly any swing: "
             "2 atan(H/a) left the anneal at 96.6 / 100.3 deg, peaked at 104.3 / 104.2 at 8-8.5 ms and stayed within 1.3 "
             "deg over the last half of the settling (means 102.4 / 102.6 over its last 20 ms). The window gives cap fits "
             "of 105.0 +- 0.1 and 105.3 +- 0.0 deg (2 atan(H/a) 102.8 / 102.6): the starts 0.3 deg apart. Lowest particle "
             "0.34 dx.",
    "_cpuL": "session 19: ratio 0.7 at 20 mPa s, h/dx 4, started at 36.4 and 96.4 deg (the wetting side, where the water "
             "tables' starts met only after 56 ms of anneal). Both left the anneal near 70 deg (2 atan(H/a) 76.4 / 72.0 at "
             "0.5 ms), dipped to 59.4 / 61.1 at 4.5-5 ms and from 16 ms on held at 65.5-66.3 deg (4 ms means), the two "
             "starts within 0.6 deg of each other. The window gives cap fits of 68.36 +- 0.04 and 68.47 +- 0.04 deg "
             "(2 atan(H/a) 66.2 / 65.8): the starts 0.1 deg apart, 1.5 deg below the GPU water table's 69.9 at this "
             "h/dx (R = 16 dx there). So the 20 mPa s schedule settles a wetting ratio too, at this size. Lowest "
             "particle 0.20 dx.",
    "_cpuI": "as _cpuJ (ratio 0.4) at h/dx 5. 2 atan(H/a) peaked at 103.9 deg at 8 ms (low start) and 103.3 at 19 ms "
             "(high start), then held at different heights: means of 98.7 and 102.0 deg over the last 20 ms of settling, "
             "3.3 deg apart. The window's cap fits are closer: 104.6 +- 0.2 and 103.5 +- 0.2 deg (2 atan(H/a) 99.2 / "
             "102.2), 1.1 deg apart and 0.4-1.8 deg below _cpuJ's 105.0 / 105.3. The low start's cap fit lies 5.4 deg "
             "above its 2 atan(H/a): its height is lower, for its contact radius, than that of the cap the surface "
             "particles fit (a shape off the spherical cap at R = 1.6 h). Lowest particle "
             "0.21 / 0.24 dx.",
    "_cpuU": "session 29: `_cpuE` (ratio 0.2, 20 mPa s, R = 8 dx) at h/dx 5, starts 96.9 and 156.9 deg (2857 s, beside "
             "`_cpuV`). It bounced, as ratio 0.15 did at h/dx 4 (`_cpuF`): both starts left the anneal at 119 deg "
             "(0.5 ms), rose to 176 deg by 12.6-14.6 ms, lost their contact layer over 18.1-20.1 ms (no angle; lowest "
             "particle 1.02 dx), came back down to 143.2-143.6 deg at 25.6-26.6 ms and were rising again through "
             "165-171 deg at the end of the settling (swing 32-33 deg over its last half). The window's cap fits fell "
             "from 162.3 / 169.6 to 142.4 / 140.5 deg over its 10 ms (149.9 +- 7.2 and 152.5 +- 10.2), lowest particle "
             "0.83 / 0.88 dx, no liquid in the wall. At h/dx 4 (`_cpuE`) the same droplets held at 140-142 deg with a "
             "10-14 deg swing and 0.62-0.68 dx: at this size, ratio 0.2 has no contact angle at h/dx 5.",
    "_cpuV": "session 29: `_cpuH` (ratio 0.25, h/dx 5, 20 mPa s) with a larger droplet, R = 10 dx, from the 150-degree "
             "start alone (the one whose R = 8 dx droplet sat at 0.50 dx; 2866 s, beside `_cpuU`). Still ringing at the "
             "end: 2 atan(H/a) rose from 111.8 deg (0.5 ms) to 147.4 at 16 ms, fell to 124.8 at 31.7 ms and was at 134.2 "
             "at 39.7 ms (swing 16.2 deg over the last half of the settling; 13.1 at R = 8 dx). The window's cap fits "
             "went 135.2 -> 137.1 -> 133.9 deg (136.0 +- 1.1), so the window lies on a swing, not on a rest. Lowest "
             "particle 0.29-0.50 dx through the settling and 0.42 dx in the window, in contact by `AnglePoint.LIFT_OFF` "
             "(0.50 at R = 8 dx, 0.60 at full size R = 24 dx, `_gpuA`): the stand-off moves with the swing and the size, "
             "and this run gives no settled angle.",
    "_gpuA": "session 29, H200: full size, R = 24 dx (dx = 100 um, R = 2.4 mm), ratio 0.25 at h/dx 5, 20 mPa s, the "
             "20 mPa s tables' schedule (56 ms anneal at 0.13 c, 40 ms settling, 10 ms window), one start at 150 deg: the "
             "start whose R = 16 dx droplet sat at 0.52 dx, on the lift-off edge (the session's last 340 s of device time "
             "held one droplet at each h/dx). 2 atan(H/a) left the anneal at 126.3 deg (1 ms) and drifted down to 123.8 at 39 ms (mean "
             "124.4 over the last 20 ms of settling, swing 1.3 deg). Window cap fit 132.7 +- 0.02 deg (samples "
             "132.67-132.72), 9.1 deg above the window's 2 atan(H/a) (123.6; 6.4 at R = 16 dx). Lowest particle "
             "0.50-0.60 dx through the settling and 0.60 dx in the window, no liquid in the wall: higher than at R = 16 dx (0.52), so by "
             "`AnglePoint.LIFT_OFF` this droplet left the wall too. The larger droplet does not bring ratio 0.25 back "
             "into contact at h/dx 5. 196 s.",
    "_gpuB": "session 29, H200: `_gpuA` at h/dx 4 (126 s). 2 atan(H/a) 129.7 deg at 1 ms, 127.1 at 11 ms, then up slowly "
             "to 128.9-129.3 (mean 128.4 over the last 20 ms of settling, swing 1.4 deg). Window cap fit 135.4 +- 0.06 deg "
             "(samples 135.39-135.56), lowest particle 0.42 dx (0.41-0.49 through the settling): in contact. Against the "
             "R = 16 dx high start of the 20 mPa s table (130.0, 2 atan(H/a) 126.8, 0.41 dx) the angle is 5.5 deg higher: "
             "at h/dx 4 this ratio's angle still moves with the droplet's size between R = 4 h and 6 h. Against `_gpuA` "
             "(h/dx 5, lifted off by the criterion): cap fits 2.8 deg apart (135.4 and 132.7), 2 atan(H/a) over "
             "the last 20 ms of settling 4.0 (128.4 and 124.4). One start each, so neither is an established angle for the bar.",
    "_cpuW": "session 30: `_cpuV` (ratio 0.25, h/dx 5, R = 10 dx, 20 mPa s, 150-degree start) settled 100 ms instead of "
             "40 (4328 s, beside `_cpuX`). Its trace through 40 ms is `_cpuV`'s bit for bit (79 trace points); then the "
             "ring decays: swing of 2 atan(H/a) 16.2 deg over 20-40 ms, 7.3 over 40-60, 3.5 over 60-80, 2.2 over 80-100 "
             "(mean 131.6). Window cap fit 132.2 +- 0.3 deg (2 atan(H/a) 131.0), lowest particle 0.40 dx (0.40-0.42 "
             "over the last 20 ms of settling), no liquid in the wall: in contact, and settled. So `_cpuV`'s 136.0 "
             "and its stand-off of up to 0.50 dx at 15-20 ms were a swing, not the rest state.",
    "_cpuX": "session 30: `_cpuW` at h/dx 4 (2960 s, beside `_cpuW`). The ring dies sooner than at h/dx 5: swing 3.3 deg "
             "over 20-40 ms, 0.6 over 40-60, 0.4 over 80-100 (highest 137.5 deg at 13 ms against 147.4 at h/dx 5). "
             "Window cap fit 132.0 +- 0.02 deg (2 atan(H/a) 130.8), lowest particle 0.41 dx, no liquid in the wall. "
             "Against `_cpuW`: cap fits 0.1 deg apart (132.2 and 132.0), 2 atan(H/a) in the window 0.2 (131.0 and "
             "130.8), lowest particle 0.40 and 0.41 dx: at this size, after 100 ms of settling, ratio 0.25 (about "
             "132 deg) is converged between h/dx 4 and 5 from this start; R = 8 dx at h/dx 4 (`_cpuD`, 40 ms) gave "
             "132.3 / 132.1 from both starts.",
    "_cpuY": "session 30: `_cpuW`'s droplet from the 90-degree start, settled 80 ms (4179 s, beside `_cpuZ`, which was "
             "stopped unfinished, then the CI run). 2 atan(H/a) overshot to 152.0 deg at 15.6 ms, then swung 18.4 deg over "
             "20-40 ms, 8.3 over 40-60 and 3.1 over 60-80. Window cap fit 131.9 +- 0.5 deg (2 atan(H/a) 130.8), lowest "
             "particle 0.37 dx, no liquid in the wall. With `_cpuW` (132.2 from 150 deg): the two starts 0.3 deg apart, "
             "mean 132.0, against 132.0 at h/dx 4 (`_cpuX`, one start; `_cpuD` at R = 8 dx 132.3 / 132.1 from both). At "
             "this reduced size and with 80-100 ms of settling, ratio 0.25 has an established angle at h/dx 5, in "
             "contact, converged with h/dx 4; the full-size runs (R = 16 dx, 40 ms) have not been settled that long "
             "(session 31's `_gpuC` / `_gpuD` settle them 100 ms).",
    "_cpuZ": "session 31: `_cpuX` (ratio 0.25, h/dx 4, R = 10 dx) from the 90-degree start, settled 80 ms (3098 s, beside "
             "`_cpuAA`). 2 atan(H/a) overshot to 141.2 deg at 13.5 ms, then swung 6.1 deg over 20-40 ms, 0.8 over 40-60 "
             "and 0.8 over 60-80. Window cap fit 132.60 +- 0.05 deg (2 atan(H/a) 132.7), lowest particle 0.40 dx, no "
             "liquid in the wall. With `_cpuX` (132.03 from 150 deg) the starts end 0.6 deg apart, mean 132.3, against "
             "132.0 at h/dx 5 (`_cpuW` / `_cpuY`): at this reduced size ratio 0.25 is established at both h/dx, from "
             "both starts, 0.3 deg apart.",
    "_cpuAA": "session 31: ratio 0.2 at h/dx 5, R = 10 dx, 20 mPa s, the 156.9-degree start alone, settled 100 ms "
              "(4610 s, beside `_cpuZ`, then `_cpuAB`). It does not come back down as `_cpuU` (R = 8 dx, 40 ms) did "
              "for a while: 2 atan(H/a) rose to 177.1 deg by 18.6 ms and from 20 ms on held at 176.3-177.1 deg (a "
              "contact radius near zero), undefined at 57 of the 210 trace points, all with the lowest particle at "
              "1.00-1.09 dx; the lowest particle rose to 0.8-1.09 dx and rocked there (0.80 at 37-40 ms, 1.04 at 55, "
              "0.95 at 67, 0.98-1.02 over 80-100). Window cap fit 143.9 +- 0.3 deg (2 atan(H/a) undefined), lowest "
              "particle 1.01 dx, no liquid in the wall: the droplet hovers about a spacing above the wall, and the cap "
              "fit measures its lower surface, not a contact angle.",
    "_cpuAB": "session 31: `_cpuAA` at h/dx 4 (2973 s, beside `_cpuAA`, then alone). 2 atan(H/a) peaked at 155.3 deg "
              "at 16.5 ms, swung 14.0 deg over 20-40 ms, 3.0 over 40-60, 1.4 over 60-80 and 0.9 over 80-100 (mean "
              "140.8). Window cap fit 142.73 +- 0.08 deg (2 atan(H/a) 141.1), lowest particle 0.71 dx (0.71-0.74 over "
              "40-100 ms), no liquid in the wall: at rest, standing off the wall past `AnglePoint.LIFT_OFF`'s 0.5 dx "
              "(`_cpuE`, R = 8 dx, 40 ms: 140-142 deg, 0.62-0.68 dx, still swinging 10-14 deg). Against `_cpuAA` the "
              "h/dx 5 droplet balls up and hovers at 1 dx: ratio 0.2 is not converged between h/dx 4 and 5.",
    "_cpuAC": "session 31: `_cpuAB` from the 96.9-degree start, settled 80 ms (2526 s, beside the CI run, then alone). "
              "2 atan(H/a) overshot to 163.4 deg at 17 ms, then swung 27.9 deg over 20-40 ms, 8.6 over 40-60 and 3.3 "
              "over 60-80. Window cap fit 142.01 +- 0.21 deg (2 atan(H/a) 138.9), lowest particle 0.77 dx (0.74-0.76 "
              "over 60-80 ms), no liquid in the wall. With `_cpuAB` (142.73 from 156.9 deg) the starts end 0.7 deg "
              "apart: at h/dx 4 and this size ratio 0.2 comes to one angle from both sides while standing 0.7-0.8 dx "
              "off the wall, past `AnglePoint.LIFT_OFF`'s cut.",
    "_gpuC": "session 31, H200: full size, R = 16 dx (dx = 100 um), ratio 0.25 at h/dx 5, 20 mPa s, the 0.13 c anneal, "
             "both starts (90 / 150 deg), settled 100 ms as `_cpuW` / `_cpuY` were at R = 10 dx (400 s, beside `_gpuD`). "
             "2 atan(H/a) peaked at 142.9 / 136.3 deg at 10 ms; its swing over 20-40 ms was 5.2 / 2.3 deg, over 40-60 "
             "1.5 / 0.8, over 80-100 0.8 / 0.5 (means 129.6 / 128.1). The lowest particle stayed at 0.52-0.53 dx over "
             "80-100 ms and in the window, no liquid in the wall: at rest, 0.02-0.03 dx past `AnglePoint.LIFT_OFF`'s "
             "cut, so by it lifted off. Window cap fits 133.06 +- 0.005 and 133.29 +- 0.003 deg (2 atan(H/a) 129.9 / "
             "128.5), the starts 0.2 deg apart and 0.6 / 0.2 deg below the 40 ms table's 133.7 / 133.4. Unlike R = 10 "
             "dx and dx = 200 um on the CPU (0.37-0.40 dx), the full-size droplet does not come down with long settling.",
    "_gpuD": "session 31, H200: `_gpuC` at h/dx 4 (317 s). The ring dies sooner (swing 0.8 / 0.6 deg over 20-40 ms, "
             "0.5 / 0.3 over 80-100; means 130.6 / 126.9). Window cap fits 132.75 +- 0.01 and 130.09 +- 0.01 deg (2 "
             "atan(H/a) 130.7 / 126.7), the starts 2.7 deg apart, within 0.2 deg of the 40 ms table's 132.9 / 130.0; "
             "lowest particle 0.38 / 0.45 dx, in contact. Against `_gpuC` the means are 1.8 deg apart (131.4 and 133.2): "
             "inside the bar's 5 deg, but the h/dx 5 droplet is off the wall by the criterion, so ratio 0.25 stays out "
             "of the bar.",
}
"""Findings per ``sessile_ringing{tag}.json``, keyed by tag (what each run showed; written after reading it)."""


def ringing_section(w) -> None:
    """Sessile droplets traced through a long settling after the anneal (validation/run_sessile_ringing.py)."""
    paths = sorted(DATA.glob("sessile_ringing*.json"))
    if not paths:
        return
    plt = _plt()
    w("### Ringing after the anneal (`validation/run_sessile_ringing.py`)")
    w("")
    w("The annealed calibration runs measure 6 ms after the anneal, over a 6 ms window. These runs use the same")
    w("schedule (300 damped steps, the Langevin anneal, then undamped settling at the stated viscosity, g = 0) but")
    w("trace 2 atan(H/a) densely through a long settling and cap-fit over a longer window, to see whether the angle is")
    w("still swinging when the calibration measures it. Swing: highest minus lowest 2 atan(H/a) over the last half of")
    w("the settling; period: from the crossings of that trace's mean after the first 2 ms (`swing_period`), where the")
    w(f"swing exceeds {WINDOW_SWING_DEG:g} deg. A window cap fit whose samples span more than {WINDOW_SWING_DEG:g} deg is marked")
    w("still moving: it was measured on a swing, not at rest.")
    w("")
    w("Lowest particle: the window's mean height of the droplet's lowest particle above the wall plane; above")
    w(f"{AnglePoint.LIFT_OFF:g} dx the calibration calls the droplet lifted off (`AnglePoint.LIFT_OFF`).")
    w("")
    w("| file | device | dx [um] | h/dx | R [dx] | mu [Pa s] | wall repulsion k | s_fs/s_ff | start [deg] | anneal [ms] at u0/c | "
      "settle + window [ms] | 2 atan(H/a) at 6 ms and 12 ms [deg] | last half of settling: mean, swing [deg] | "
      "period [ms] (crossings) | window cap fit [deg] | lowest particle [dx] | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    from warpsph.params import FluidType
    from warpsph.scene import water_parameters


    found = []
    ncol = min(2, len(paths))
    nrow = -(-len(paths) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.4 * ncol, 4.4 * nrow), squeeze=False)
    for ax in axes.flat[len(paths):]:
        ax.set_visible(False)
    for path, ax in zip(paths, axes.flat):
        d = json.loads(path.read_text())
        tag = path.stem[len("sessile_ringing"):]
        sch = d["schedule"]
        dt = water_parameters(d["dx_m"], h_over_dx=d["h_over_dx"], gravity=0.0,
                              fluid=FluidType("water", viscosity=d["viscosity"])).nominal_dt()
        tr = d["trace"]
        settle_end = sch["relax_steps"] + sch["settle_steps"]
        settle = [e for e in tr if e["step"] <= settle_end]
        swings = trace_window_swings(tr, settle_end, len(d["points"]))
        t = np.array([e["time_s"] for e in settle])
        th = np.array([e["theta_deg"] for e in settle], dtype=float)
        for k, pt in enumerate(d["points"]):
            y = th[:, k]
            half = t >= 0.5 * t[-1]
            at = [f"{np.interp(x, t, y):.1f}" if t[0] <= x <= t[-1] else "-" for x in (6e-3, 12e-3)]
            per, n = swing_period(t, y)
            swing = np.nanmax(y[half]) - np.nanmin(y[half])
            w(f"| {path.name} | {d['device'].split(' (')[0]} | {d['dx_m'] * 1e6:.0f} | {d['h_over_dx']:g} | {d['radius_dx']:g} | "
              f"{d['viscosity']:g} | {d.get('wall_repulsion', 0.0):g} | {d['ratio']:g} | {pt['initial_angle']:.1f} | {sch['anneal_steps'] * dt * 1e3:.0f} at "
              f"{d['anneal_mach']:g} | {sch['settle_steps'] * dt * 1e3:.0f} + {sch['measure_steps'] * dt * 1e3:.0f} | "
              f"{at[0]} / {at[1]} | {np.nanmean(y[half]):.1f}, {swing:.1f} | "
              + ("- (no swing above the noise)" if swing <= WINDOW_SWING_DEG
                 else f"{per * 1e3:.1f} ({n})" if math.isfinite(per) else f"- ({n})")
              + f" | {window_fit_cell(pt, swings[k])} | "
              f"{lowest_particle_cell(pt)} | {d['wall_s']:.0f} |")
            ax.plot(t * 1e3, y, lw=1, label=f"start {pt['initial_angle']:.0f} deg")
        win = [e for e in tr if e["step"] > settle_end]
        if win:
            tw = np.array([e["time_s"] for e in win]) * 1e3
            for k in range(len(d["points"])):
                ax.plot(tw, [e["theta_deg"][k] for e in win], "k.", ms=4, label="window cap fits" if k == 0 else None)
        ax.set_xlabel("t after the anneal [ms]")
        ax.set_ylabel("2 atan(H/a); window: cap fit [degrees]")
        ax.set_title(f"{path.name}: ratio {d['ratio']:g}, mu {d['viscosity']:g} Pa s, h/dx {d['h_over_dx']:g}, "
                     f"R {d['radius_dx']:g} dx, dx {d['dx_m'] * 1e6:.0f} um", fontsize=8)
        ax.legend(fontsize=7)
        if tag in RINGING_FINDINGS:
            found.append(f"- {path.name}: {RINGING_FINDINGS[tag]}")
    w("")
    for line in found:
        w(line)
    if found:
        w("")
    save_figure(fig, "sessile_ringing.png")
    w("![ringing](sessile_ringing.png)")
    w("")


STANDOFF_FINDINGS: dict[str, str] = {
    "_cpuA": "session 32: h/dx 5, dx = 200 um, g = 0, the box of `_cpuB` in units of h (4800 fluid particles over 400 "
             "columns; 990-1167 s a ratio, beside `_cpuB` and the runs after it). Lowest layer 0.505 +- 0.078 dx at "
             "ratio 0.5, 0.604 at 0.3, 0.852 at 0.25 and 1.103 at 0.2 (lowest particle 0.29, 0.44, 0.75, 1.02 dx). At "
             "0.3-0.5 the layer sits within 0.01 dx of h/dx 4's (alike in dx, not in h); at 0.25 and 0.2 it stands 0.11 "
             "and 0.18 dx higher than at h/dx 4 (0.170 / 0.221 h against 0.185 / 0.230 h: nearer alike in h). At 0.25 "
             "and 0.2 it was still rising between 5 and 10 ms of settling (0.831 -> 0.852, 1.080 -> 1.108 dx). No liquid "
             "entered the wall.",
    "_cpuB": "session 32: h/dx 4, dx = 200 um, g = 0, a 4 h x 4 h box, slab 2.5 h thick (2560 fluid particles over 256 "
             "columns; 369-415 s a ratio, beside `_cpuA`). Lowest layer 0.514 +- 0.096 dx at ratio 0.5, 0.596 at 0.3, "
             "0.739 at 0.25 and 0.922 at 0.2 (lowest particle 0.28, 0.46, 0.67, 0.88 dx): with no contact line and "
             "nothing lifting it, the liquid next to the wall stands off further as the ratio falls, and at 0.25 and 0.2 "
             "its lowest particle is above `AnglePoint.LIFT_OFF`'s 0.5 dx. Between 0.25 and 0.2 the lowest particle "
             "rises by a factor 1.3 (the droplets' by about 2). The layer is flatter the lower the ratio (spread 0.096 "
             "dx at 0.5, 0.013 at 0.2). It moved by 0.01 dx or less between 5 and 10 ms of settling; no liquid entered "
             "the wall.",
    "_cpuC": "session 32: one droplet, R = 10 dx, ratio 0.25, h/dx 4, started at 130 deg, through the slabs' schedule "
             "(14 ms anneal, 10 ms settling, 5 ms window; 577 s beside `_cpuA`). Contact radius 7 dx. Its base's lowest "
             "layer lies at 0.53-0.63 dx over r < 6 dx (0.597 inside a / 2) and 0.81 in the rim ring (6-7 dx); its lowest "
             "particle, 0.38 dx, sits at r = 4.4 dx (r / a = 0.63), under the base, not at the contact line; the "
             "long-settled ringing droplets of this ratio and h/dx have theirs at 0.38-0.45. So the whole base rests "
             "below the g = 0 slab (0.739) and a little below the slab pressed by 110 Pa (`_cpuE`, 0.610), about this "
             "droplet's Laplace pressure (2 dx / R_cap = 0.195: 108 Pa with the cold sigma, 214 Pa with the "
             "constant-temperature one).",
    "_cpuH": "session 32: `_cpuC` at h/dx 5 (R = 10 dx, ratio 0.25, 130-degree start, the slabs' schedule; 828 s beside "
             "`_cpuI`). Contact radius 7 dx. Its base's lowest layer lies at 0.56-0.70 dx over r < 5 dx and 0.81 in the "
             "5-6 dx ring; its lowest particle, 0.41 dx, sits at r = 0.8-2.8 dx, near the axis, not at the contact "
             "line (the ringing droplets of this ratio and h/dx at R = 10 dx: 0.37-0.42). As at h/dx 4 the base rests "
             "below the g = 0 slab (`_cpuA`: lowest layer 0.852, lowest particle 0.75 dx). The base was still rising "
             "through the settling (its lowest 196 particles from 0.54 dx at 0.5 ms to 0.76 at 9.6 ms).",
    "_cpuI": "session 32: `_cpuA`'s ratio 0.25 (h/dx 5) pressed by its weight, g = 36 m/s^2: 86 Pa on the base (0.199 "
             "sigma/dx with the cold sigma, 0.076 with the constant-temperature one, 0.228 N/m since session 35). Lowest layer 0.630 +- 0.040 dx, "
             "lowest particle 0.50 (0.852 / 0.75 at g = 0): at the same 0.2 sigma/dx (cold sigma) h/dx 5 and 4 "
             "(`_cpuE`, 0.610 / 0.49) stand within 0.02 dx of each other, where at g = 0 they were 0.11 dx apart. The "
             "R = 10 dx droplets of this ratio and h/dx (2 dx / R_cap = 0.196) rest with their base at 0.56-0.70 dx "
             "(`_cpuH`) and their lowest particle at 0.37-0.42: the base near the pressed slab, the lowest particle "
             "about 0.1 dx below its. Against the pressure the h/dx 5 droplets' lowest particles fall as the slab's "
             "does: 0.60 dx at 2 dx / R_cap = 0.081 (R = 24 dx), 0.52-0.53 at 0.122 (16 dx), 0.37-0.42 at 0.196 (10 dx), "
             "against the slab's 0.75 at 0 and 0.50 at 0.199 (cold sigma; the droplets at R = 16-24 dx are at dx = 100 "
             "um, the slab at 200). 1065 s (828 s beside `_cpuH`, then alone).",
    "_cpuK": "session 32: `_cpuB`'s ratio 0.2 (h/dx 4) pressed by its weight, g = 55 m/s^2: 110 Pa (0.199 sigma/dx "
             "with the cold sigma, 0.100 with the constant-temperature one). Lowest layer 0.759 +- 0.019 dx, lowest "
             "particle 0.70 (0.922 / 0.88 at g = 0). The R = 10 dx droplets of this ratio and h/dx (`sessile_ringing_cpuAB` "
             "/ `_cpuAC`, 2 dx / R_cap = 0.198) rest with their lowest particle at 0.71 / 0.77 dx: where the flat layer "
             "rests under their Laplace pressure. 415 s beside `_cpuJ`.",
    "_cpuL": "session 32: `_cpuB`'s ratio 0.3 (h/dx 4) pressed as `_cpuK`, 110 Pa: lowest layer 0.549 +- 0.062 dx, lowest "
             "particle 0.39 (0.596 / 0.46 at g = 0). The full-size 20 mPa s table's droplets of this ratio had their "
             "lowest particle at 0.32-0.34 dx. 378 s beside `_cpuJ`.",
    "_cpuD": "session 32: `_cpuB`'s ratio 0.25 pressed by its weight, g = 33 m/s^2: 66 Pa on the base (0.119 sigma/dx with "
             "the cold sigma, 0.060 with the constant-temperature one). Lowest layer 0.663 +- 0.030 dx, lowest particle "
             "0.56 (0.739 / 0.67 at g = 0). 514 s.",
    "_cpuE": "session 32: as `_cpuD` with g = 55 m/s^2, 110 Pa (0.199 / 0.100 sigma/dx): lowest layer 0.610 +- 0.040 dx, "
             "lowest particle 0.49. Over 0-110 Pa (`_cpuB`, `_cpuF`, `_cpuD`, this) the layer falls steadily, 0.739 -> "
             "0.684 -> 0.663 -> 0.610 dx, and the lowest particle 0.67 -> 0.60 -> 0.56 -> 0.49: pressing the liquid on "
             "the wall brings it closer. The ringing droplets of this ratio and h/dx (2 dx / R_cap = 0.08-0.20) keep "
             "their lowest particle at 0.38-0.45 dx whatever their pressure, 0.1-0.2 dx below the slab at theirs. "
             "387 s.",
    "_cpuF": "session 32: as `_cpuD` with g = 22 m/s^2, 44 Pa (0.079 / 0.040 sigma/dx): lowest layer 0.684 +- 0.027 dx, "
             "lowest particle 0.60. 450 s.",
    "_cpuG": "session 32: `_cpuB`'s ratio 0.25 at dx = 100 um, the GPU droplets' spacing (the same box in h, 2560 "
             "particles; 1166 s beside `_cpuA`): lowest layer 0.727 +- 0.020 dx, lowest particle 0.67, against 0.739 / "
             "0.67 at 200 um: at h/dx 4 the flat layer's stand-off in dx does not depend on dx (0.012 dx apart). Not "
             "checked at h/dx 5, where the droplets' stand-off differs between full size (0.52-0.60 dx, R = 16-24 dx at "
             "100 um) and the CPU's (0.37-0.42, R = 10 dx at 200 um), until `_gpuB` (session 33).",
    "_cpuM": "session 33: `_cpuB`'s ratios 0.25 and 0.5 (h/dx 4, 200 um, g = 0) with no wall repulsion (k = 0; 449 / "
             "433 s beside `_cpuN`). Lowest layer 0.713 +- 0.024 / 0.509 +- 0.083 dx, lowest particle 0.64 / 0.30, "
             "against 0.739 / 0.514 and 0.67 / 0.28 with k = 0.01: the repulsion, which acts only within dx of a wall "
             "particle (a fluid particle more than 0.5 dx above the plane feels none), moves the layer by 0.03 dx or less, so it does not set the "
             "stand-off. Without it 26 / 28 of the 2560 particles (1 %) went into the wall at both ratios, non-wetting "
             "0.25 too, all by the first sample of the settling (0.5 ms; the count stayed the same through settling and "
             "window, 26 / 28-29), and none without the anneal (`_cpuO`): under the anneal's noise the flat wall's lattice gaps let liquid through unless the repulsion closes them.",
    "_cpuO": "session 33: `_cpuM` (k = 0) with no anneal (300 damped steps, then the 10 ms of settling and the window; "
             "156 / 161 s). No liquid entered the wall at either ratio, where with the anneal 26 / 28 particles did "
             "(`_cpuM`): the seepage without wall repulsion comes with the anneal's noise. At 0.5 the layer sits at "
             "0.497 +- 0.067 dx, steady through the window (0.509 annealed). At 0.25 it was still rising through the "
             "window, 0.554 -> 0.650 dx (mean 0.596, lowest particle 0.51), toward the annealed 0.713: without the "
             "noise the liquid next to a non-wetting wall lifts off it only slowly, so an un-annealed height there is "
             "not a rest value.",
    "_cpuN": "session 33: `_cpuA`'s ratio 0.25 (h/dx 5, 200 um, g = 0) settled 30 ms instead of 10 (1531 s, 449 of them "
             "beside `_cpuM`). The lowest layer rose to 0.852 dx by 10 ms of settling (as in `_cpuA`), then fell slowly, "
             "0.850 at 20 ms and 0.844 at 28 ms, and sat at 0.842-0.844 through the window (lowest particle 0.75). That "
             "was not its rest: settled 120 ms (`_cpuQ`, session 34) it goes on falling, to 0.776 dx by 120 ms. At 100 um (`_gpuB`, 10 ms) it was "
             "lower and still falling (0.82 -> 0.79 through the window), and came to rest at 0.71 dx by 50 ms (`_gpuG`, "
             "session 34); "
             "it stands 0.28 dx (200 um, 120 ms, still falling) and 0.21 dx (100 um, at rest) past the cut.",
    "_cpuP": "session 34: `_cpuB`'s ratio 0.25 (h/dx 4, 200 um, g = 0) settled 30 ms instead of 10 (543 s, beside no "
             "other run), `_cpuN` at h/dx 4. The lowest layer rose to 0.734 dx by 8 ms of settling (as in `_cpuB`), "
             "peaked at 0.739 at 11-13 ms and sat at 0.735-0.737 from 20 ms through the window (0.735 +- 0.021, lowest "
             "particle 0.66; `_cpuB` 0.739 / 0.67): at h/dx 4 the layer stays within 0.003 dx of its 10 ms value (0.737) after it, "
             "where at h/dx 5 (`_cpuN`) it drifted down by 0.01 dx after 10 ms. No liquid entered the wall.",
    "_cpuQ": "session 34: `_cpuN` settled 120 ms (h/dx 5, ratio 0.25, 200 um, g = 0; 4448 s, beside `_cpuR` and "
             "CI for about 2700 s of it); its trace repeats `_cpuN`'s over the first 30 ms. The lowest layer went on "
             "falling after 30 ms, faster, then slower: 0.844 dx at 30 ms, 0.835 at 50, 0.808 at 70, 0.785 at 90, "
             "0.777 at 110 and 0.776 at 120 ms; window 0.776 +- 0.037 (lowest particle 0.66), 0.7760 -> 0.7753 "
             "through it: not yet at rest at 120 ms. The fall that took the 100 um layer from 0.82 to 0.71 dx over "
             "10-50 ms (`_gpuG`) comes here over 30-120 ms and more: at 200 um it is later and slower. No liquid "
             "entered the wall.",
    "_cpuR": "session 34: `_cpuP` settled 120 ms (h/dx 4, ratio 0.25, 200 um, g = 0; 1681 s beside `_cpuQ`). The "
             "lowest layer held at 0.737-0.739 dx over 10-20 ms, eased to 0.733 at 40 ms and 0.723-0.729 at 65-95 "
             "ms, and came back to 0.729-0.731 at 95-120 ms: over 20-120 ms it stays within 0.723-0.737 dx (window "
             "0.731 +- 0.022, lowest particle 0.65; 0.735 / 0.66 after 30 ms). At h/dx 4 and 200 um the layer is at "
             "rest by 10 ms to within 0.015 dx. No liquid entered the wall.",
    "_gpuA": "session 33, H200: `_cpuB` at dx = 100 um (h/dx 4, g = 0, the same box in h; 44-46 s a ratio beside one "
             "other run). Lowest layer 0.901 +- 0.014 dx at ratio 0.2, 0.733 +- 0.023 at 0.25, 0.587 +- 0.046 at 0.3 "
             "(lowest particle 0.86, 0.67, 0.46), against 0.922 / 0.739 / 0.596 (0.88 / 0.67 / 0.46) at 200 um: within "
             "0.022 dx. At 0.25 the CPU at 100 um (`_cpuG`) gave 0.727 / 0.67: the devices agree within 0.006 dx at equal "
             "spacing. Every layer moved by 0.004 dx or less between 5 and 10 ms of settling; no liquid entered the wall.",
    "_gpuB": "session 33, H200: `_cpuA` at dx = 100 um (h/dx 5, g = 0; 46-57 s a ratio beside one other run). Lowest "
             "layer 1.099 +- 0.033 dx at ratio 0.2, 0.806 +- 0.030 at 0.25, 0.584 +- 0.052 at 0.3 (lowest particle 1.01, "
             "0.73, 0.46), against 1.103 / 0.852 / 0.604 (1.02 / 0.75 / 0.44) at 200 um. At 0.25 the layer had not come "
             "to rest: it fell from 0.833 dx at 5 ms of settling to 0.821 at 10 ms and from 0.819 to 0.791 through the "
             "window, where at 200 um it rose (0.831 -> 0.852); so at 100 um the h/dx 5 layer of 0.25 had not come "
             "to rest by the window's end (it rests at 0.71 dx by 50 ms: `_gpuG`, session 34; at 200 um it drifts by 0.01 dx over 10-30 ms and "
             "falls to 0.776 by 120 ms, not yet at rest: `_cpuN` / `_cpuQ`); through the window it stood 0.29 dx or more past the 0.5 dx cut at both spacings. The 0.2 layer fell 1.125 -> "
             "1.103 dx over 3.5-10 ms, the 0.3 one 0.592 -> 0.586. No liquid entered the wall.",
    "_gpuC": "session 33, H200: one droplet of R = 16 dx at dx = 100 um (h/dx 4, ratio 0.25, 130-degree start; the "
             "slabs' schedule, 38 s), `_cpuC`'s at full size. Contact radius 12 dx. Its base's lowest layer lies at "
             "0.56-0.64 dx over r < 10 dx (0.594 inside a / 2, `_cpuC` 0.597), 0.68 at 10-11 dx and 0.85 in the rim "
             "ring; its lowest particle, 0.40 dx (`_cpuC` 0.38), sits at r = 7-8 dx (r / a 0.65), under the base as "
             "at R = 10 dx. Within 10 dx of the axis the base rests 0.09-0.17 dx below the g = 0 slab at this dx (0.727-0.733); the rim "
             "ring stands above it.",
    "_gpuD": "session 33, H200: `_gpuC` at h/dx 5 (R = 16 dx, dx = 100 um; 56 s). Contact radius 11 dx. Its base's lowest "
             "layer lies at 0.66-0.69 dx over r < 8 dx (0.682 inside a / 2, against 0.630 at R = 10 dx, `_cpuH`), "
             "0.75-0.95 in 8-11 dx; its lowest particle, 0.49 dx (0.41 at R = 10 dx), sits at r = 3-7 dx (r / a "
             "0.55). The base stands 0.12 dx below the g = 0 slab at this dx (`_gpuB`, 0.806) and higher than at "
             "R = 10 dx, as the lower Laplace pressure of the larger droplet lets it (the pressed slabs above). Its "
             "lowest particle, 0.487 dx (0.51 -> 0.46 through the window), is within 0.02 dx of the 0.5 dx cut; the full-size R = 16 dx calibration droplets of "
             "this ratio (100 ms) rest at 0.52-0.53 dx.",
    "_gpuE": "session 34, H200: `_gpuB`'s ratio 0.25 (h/dx 5, 100 um, g = 0) settled 30 ms instead of 10 (150 s beside two "
             "other runs); over the first 10 ms its trace repeats `_gpuB`'s to the third decimal. The layer went on "
             "falling: 0.821 dx at 10 ms of settling, 0.791 at 15, 0.757 at 20, 0.728 at 30; window 0.724 +- 0.036 (lowest "
             "particle 0.64), 0.727 -> 0.721 through it: not yet at rest. No liquid entered the wall.",
    "_gpuF": "session 34, H200: `_gpuD` (h/dx 5, R = 16 dx, 100 um, ratio 0.25, 130-degree start) settled 30 ms instead of "
             "10 (166 s beside two other runs). Contact radius 12 dx (11 at 10 ms). Its base's lowest layer lies at "
             "0.62-0.67 dx over r < 8 dx (0.653 inside a / 2; `_gpuD` 0.682), 0.72-0.89 over 8-11 dx and 1.21 in the rim "
             "ring; its lowest particle, 0.494 dx (0.505 at 20 ms, 0.498 at 30), sits at r / a 0.62, 0.006 dx below the "
             "0.5 dx cut. The base rests 0.07 dx below the slab of the same settling (`_gpuE`, 0.724).",
    "_gpuG": "session 34, H200: `_gpuE`'s slab (h/dx 5, ratio 0.25, 100 um) settled 60 ms (110 s beside one other run). It "
             "repeats `_gpuE` through 30 ms, then 0.719 dx at 40, 0.714 at 50 and 0.713 at 60 ms; window 0.713 +- 0.036, "
             "flat (lowest particle 0.62): at rest at 0.71 dx, 0.11 dx below its value at 10 ms (0.821) and 0.035 dx below h/dx "
             "4's at the same dx and settling (`_gpuI`, 0.748). At 200 um the same fall comes later and "
             "slower (`_cpuQ`: 0.844 dx at 30 ms, 0.808 at 70, 0.776 at 120 and still falling), there 0.044 dx above "
             "h/dx 4 (`_cpuR`, 0.731) at 120 ms. The layer stands 0.21 dx past the 0.5 dx cut, its lowest particle 0.12 dx past it. No "
             "liquid entered the wall.",
    "_gpuH": "session 34, H200: `_gpuC` (h/dx 4, R = 16 dx, 100 um) settled 30 ms instead of 10 (78 s beside one other "
             "run). Contact radius 12 dx. Its base's lowest layer lies at 0.57-0.70 dx over r < 10 dx (0.606 inside a / 2; "
             "`_gpuC` 0.594), 0.69 at 10-11 dx and 0.86 in the rim ring; its lowest particle, 0.42 dx (0.38 at 10 ms of "
             "settling, 0.43 at 20 and 30), sits at r / a 0.53. After 30 ms the base lies 0.13-0.14 dx below the h/dx 4 slab at rest "
             "(0.735 at 200 um, `_cpuP`; 0.748 at 100 um, `_gpuI`).",
    "_gpuI": "session 34, H200: `_gpuA`'s ratio 0.25 (h/dx 4, 100 um, g = 0) settled 60 ms (153 s beside two other runs). "
             "The layer rose slowly after 10 ms: 0.730 dx at 10 ms, 0.738 at 20, 0.745 at 30, 0.747-0.748 from 40 ms "
             "through the window (0.748 +- 0.027, lowest particle 0.65): at rest at 0.75 dx, 0.017 dx above its 10 ms "
             "value (at 200 um it had come to rest by 10 ms: `_cpuP`, 0.735). No liquid entered the wall.",
    "_gpuJ": "session 34, H200: `_gpuB`'s ratios 0.2 and 0.3 (h/dx 5, 100 um, g = 0) settled 60 ms (200 and 80 s, one after "
             "the other: 0.2 beside two other runs, 0.3 beside one for about 20 s, then alone). The 0.3 layer fell from 0.586 dx at 10 ms to 0.567 at 20 and 0.550 at 30, and sat at "
             "0.547-0.551 from then on (window 0.549 +- 0.074, lowest particle 0.39, below the cut), its spread growing "
             "from 0.050 at 10 ms to 0.074-0.086 dx. The 0.2 layer fell to 1.071 dx at 34 ms and rose again, 1.084 at 40, "
             "1.112 at 50, 1.144 at 60 (window 1.146, lowest particle 0.99), its spread growing from 0.031-0.040 dx over "
             "10-30 ms to 0.083: not at rest, and the layer no longer flat. No liquid entered the wall.",
    "_gpuK": "session 34, H200: `_gpuF`'s droplet (h/dx 5, R = 16 dx, 100 um) settled 60 ms (222 s beside two other runs). "
             "Contact radius 12 dx; its base's lowest layer 0.655 dx inside a / 2 (0.62-0.70 over r < 8 dx), within 0.002 "
             "dx of 30 ms: the base is at rest. The lowest particle went 0.498 dx (30 ms) -> 0.511 (40) -> 0.487 (50) -> "
             "0.480 (60), window 0.479 at r / a 0.59, 0.02 dx below the cut. The base rests 0.06 dx below its slab "
             "(`_gpuG`, 0.713), where at h/dx 4 it rests 0.13-0.14 dx below (`_gpuH`).",
}
"""Findings per ``planar_standoff{tag}.json``, keyed by tag (what each run showed; written after reading it)."""


class RingingLowest(NamedTuple):
    """One traced sessile droplet's window lowest particle, for the slabs' table (:func:`droplet_lowest_heights`)."""

    file: str
    radius_dx: float  # sphere-equivalent radius [dx]
    dx: float  # [m]
    lowest: float  # window lowest height [dx]
    laplace: float  # 2 dx / R_cap: its Laplace pressure in sigma / dx


def droplet_lowest_heights(ratio: float, h_over_dx: float, viscosity: float,
                           wall_repulsion: float) -> list[RingingLowest]:
    """A :class:`RingingLowest` (file, R [dx], dx [m], window lowest height [dx], 2 dx / R_cap) of every traced
    sessile droplet (``sessile_ringing*.json``) at this s_fs / s_ff, h/dx, viscosity and wall repulsion; R_cap is the curvature
    radius of a cap of the droplet's volume at its window angle, so 2 dx / R_cap is its Laplace pressure in units
    of sigma / dx. Files before ``in_wall`` are left out (their lowest height is of every particle, seeped ones too)."""
    from warpsph.scene import cap_radius

    out = []
    for path in sorted(DATA.glob("sessile_ringing*.json")):
        d = json.loads(path.read_text())
        if not (math.isclose(d["ratio"], ratio) and math.isclose(d["h_over_dx"], h_over_dx)
                and math.isclose(d["viscosity"], viscosity) and math.isclose(d.get("wall_repulsion", 0.0), wall_repulsion)):
            continue
        for pt in d["points"]:
            if "in_wall" in pt and math.isfinite(pt["lowest_height"]) and math.isfinite(pt["theta"]):
                rc = cap_radius(4.0 / 3.0 * math.pi * pt["equivalent_radius"] ** 3, pt["theta"])
                out.append(RingingLowest(path.name, d["radius_dx"], d["dx_m"], pt["lowest_height"] / pt["dx"],
                                         2.0 * pt["dx"] / rc))
    return out


class SlabKey(NamedTuple):
    """The settings that one series of pressures, or one droplet and its slab, of ``run_planar_standoff.py`` share."""

    h_over_dx: float
    ratio: float
    dx: float  # [m]
    wall_repulsion: float
    settle_ms: float
    anneal_ms: float


def slab_key(d: dict, ratio: float) -> SlabKey:
    """The :class:`SlabKey` of ratio ``ratio`` in the ``run_planar_standoff.py`` record ``d``."""
    return SlabKey(d["h_over_dx"], ratio, d["dx_m"], d["wall_repulsion"], d["settle_ms"], d["anneal_ms"])


def _settled(settle_ms: float) -> str:
    """A plot label's note of a stand-off run's settling [ms], empty for the slabs' default (``SETTLE_MS``)."""
    return "" if settle_ms == SETTLE_MS else f", settled {settle_ms:g} ms"


class SlabPoint(NamedTuple):
    """One slab of ``run_planar_standoff.py``: its base pressure and how high its base rests."""

    pressure_cold: float  # p_base dx / sigma, sigma of the cold Laplace fit
    layer: float  # window mean of the lowest layer [dx]
    lowest: float  # window lowest particle [dx]
    pressure_warm: float  # p_base dx / sigma, sigma of the fit at constant temperature (u0 = 0.02 c)


FINE_SLAB_DX = 1.5e-4
"""[m] slabs at a dx below this (the GPU's 100 um against the CPU's 200 um) are drawn with their own, fainter line."""

LARGE_DROPLET_DX = 12.0
"""[dx] droplets of the slabs' schedule with a larger radius (the GPU's R = 16 dx against the CPU's 10 dx) get their
own markers."""

DROPLET_MARK_SHIFT = 0.004
"""[-] how far the droplets' lowest-particle crosses sit off their ratio in the stand-off figure (h/dx 5 to the
right, the others to the left), so the two resolutions' crosses at one ratio do not hide each other."""


def droplet_base_table(w, files, slabs: dict, ax, colours: dict) -> None:
    """The droplet-mode records of ``run_planar_standoff.py``: each droplet's base ring by ring (table and ``ax``),
    beside the g = 0 slab of its :func:`slab_key` from ``slabs`` (key -> [:class:`SlabPoint`]; one at another dx, all
    else alike, where none has its own)."""
    w("Droplets through the slabs' schedule (`--droplet R START`): the base ring by ring about the droplet's axis, rings")
    w("of 1 dx; per ring the lowest particle and the mean of the lowest n particles (n the lattice columns of the ring,")
    w("the slabs' lowest layer), contact radius a: the outer edge of the outermost ring whose lowest n lie at least half")
    w("below 1.25 dx. Centre: rings inside a / 2; rim: the outermost ring inside a.")
    w("")
    w("| file | h/dx | R [dx] | start [deg] | s_fs/s_ff | settle + window [ms] | a [dx] | lowest particle [dx] at r / a | "
      "lowest layer, centre [dx] | lowest layer, rim ring [dx] | lowest particle, rim ring [dx] | slab at g = 0, same dx: lowest layer [dx] | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    drawn = set()
    for path, d in files:
        dx, hd = d["dx_m"], d["h_over_dx"]
        for pt in d["points"]:
            b = pt["droplet"]
            edges = np.asarray(b["r_edges_m"]) / dx
            low = np.asarray(b["lowest_m"]) / dx
            mean = np.asarray(b["layer_mean_m"]) / dx
            cover = np.asarray(b["cover"])
            inside = np.flatnonzero(cover >= 0.5)
            if not inside.size:
                continue
            rim = int(inside[-1])
            a = float(edges[rim + 1])
            mid = 0.5 * (edges[:-1] + edges[1:])
            centre = mean[mid < 0.5 * a]
            r_low = np.mean(b["lowest_r_m"]) / dx
            key = slab_key(d, pt["ratio"])
            same = [(key, e.layer) for e in slabs.get(key, []) if e.pressure_cold == 0.0]
            slab = same or [(k, e.layer) for k, v in slabs.items() if k._replace(dx=key.dx) == key
                            for e in v if e.pressure_cold == 0.0]
            w(f"| {path.name} | {hd:g} | {b['radius_dx']:g} | {b['start_deg']:g} | {pt['ratio']:g} | "
              f"{d['settle_ms']:g} + {d['window_ms']:g} | {a:.0f} | {pt['lowest_height_m'] / dx:.2f} at {r_low / a:.2f} | "
              f"{np.mean(centre):.3f} | {mean[rim]:.3f} | {low[rim]:.2f} | "
              + (f"{slab[0][1]:.3f}" + ("" if same else " (other dx)") if slab else "-") + f" | {pt['wall_s']:.0f} |")
            c = colours.get(hd, "k")
            big = b["radius_dx"] > LARGE_DROPLET_DX
            settled = _settled(d["settle_ms"])
            ax.plot(mid[: rim + 1] / a, mean[: rim + 1], "s-" if big else "o-", color=c, ms=3,
                    label=f"droplet R {b['radius_dx']:g} dx, lowest layer, h/dx {hd:g}, ratio {pt['ratio']:g}{settled}")
            ax.plot(mid[: rim + 1] / a, low[: rim + 1], "^:" if big else "v--", mfc="none", color=c, ms=3,
                    label=f"droplet R {b['radius_dx']:g} dx, lowest particle per ring")
            if slab and slab[0] not in drawn:
                drawn.add(slab[0])
                sk, layer = slab[0]
                ax.axhline(layer, color=c, lw=1.0, ls="-." if same else ":",
                           label=f"slab at g = 0, lowest layer, h/dx {hd:g}, ratio {pt['ratio']:g}, dx {sk.dx * 1e6:.0f} um"
                           + _settled(sk.settle_ms))
    w("")
    ax.set_xlabel("r / a (droplets of the slabs' schedule)")


def standoff_section(w, sigma: dict[float, float]) -> None:
    """Flat liquid slabs on a wall: the stand-off with no contact line (validation/run_planar_standoff.py).

    ``sigma``: per h/dx, the surface tension [N/m] of the cold Laplace fit (the one the sliding sections use) and of
    the fit at constant temperature (u0 = 0.02 c), to put a slab's base pressure in units of sigma / dx beside the
    droplets' Laplace pressures 2 sigma / R_cap (the two sigmas differ by about 2: both are shown)."""
    paths = sorted(DATA.glob("planar_standoff*.json"))
    if not paths:
        return
    from warpsph.params import FluidType

    plt = _plt()
    w("### Planar stand-off: a flat layer on the wall (`validation/run_planar_standoff.py`)")
    w("")
    w(f"`AnglePoint.LIFT_OFF` calls a sessile droplet lifted off when its lowest particle stands more than {AnglePoint.LIFT_OFF:g} dx")
    w("above the wall plane (the top solid centres plus dx/2, where the first lattice layer of liquid starts). These")
    w("runs measure that height with no droplet: a liquid slab filling a box periodic along x and y on a flat wall (no")
    w("contact line, no curvature, so no Laplace pressure), through the sessile runs' phases (300 damped steps, an")
    w("anneal cooling from u0 to 0, undamped settling, a window of samples). With g = 0 (as in the sessile runs) nothing")
    w("presses the slab on the wall; with g > 0 along -z its weight per area p_base does, as a droplet's Laplace")
    w("pressure 2 sigma / R_cap presses its base. Both are given in units of sigma / dx: a droplet's is 2 dx / R_cap")
    w("(R_cap the curvature radius of a cap of its volume at its window angle), a slab's p_base dx / sigma, with sigma")
    w("of the slab's h/dx from the cold Laplace fit (the sliding sections' sigma) / from the fit at constant")
    w("temperature (u0 = 0.02 c), which differ by about a factor 2.")
    w("Lowest particle: the window mean of the lowest fluid particle above the plane (the droplets' `lowest_height`);")
    w("lowest layer: the mean and spread of the lowest n_col particles (n_col lattice columns, one layer's worth).")
    w("Beside each slab, the window lowest particles of the traced sessile droplets (ringing runs above) at the same")
    w("ratio, h/dx, viscosity and wall repulsion, with their R, dx and Laplace pressure.")
    w("")
    w("| file | device | dx [um] | h/dx | box side, thickness [h] | fluid particles (columns) | mu [Pa s] | wall repulsion k | "
      "s_fs/s_ff | g [m/s^2]: p_base [Pa] (sigma/dx: cold / u0 = 0.02 c) | anneal [ms] at u0/c | settle + window [ms] | lowest particle [dx] | "
      "lowest layer [dx] | lowest layer [h] | in the wall | droplets: lowest particle [dx] (R [dx], dx [um], 2 dx / R_cap) | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    found = []
    fig, (ax, axp, axr) = plt.subplots(1, 3, figsize=(19.0, 6.5))
    colours: dict[float, str] = {}
    markers = ["o", "s", "^", "D", "v"]
    by_ratio: dict[SlabKey, list[SlabPoint]] = {}
    drops_at: dict[tuple[float, float], list] = {}
    droplet_files = []
    for path in paths:
        d = json.loads(path.read_text())
        tag = path.stem[len("planar_standoff"):]
        dx, hd = d["dx_m"], d["h_over_dx"]
        c = colours.setdefault(hd, f"C{len(colours)}")
        if tag in STANDOFF_FINDINGS:
            found.append(f"- {path.name}: {STANDOFF_FINDINGS[tag]}")
        if d.get("kind", "slab") == "droplet":
            droplet_files.append((path, d))
            continue
        step_ms = 1e3 * water_parameters(dx, h_over_dx=hd, gravity=0.0,
                                         fluid=FluidType("water", viscosity=d["viscosity"])).nominal_dt()
        sig, sig_t = sigma.get(hd, (math.nan, math.nan))
        q, low, mean, std = [], [], [], []
        for pt in d["points"]:
            st = pt["steps"]
            g = pt.get("gravity", 0.0)
            p_red = pt.get("base_pressure_pa", 0.0) * dx / sig
            p_red_t = pt.get("base_pressure_pa", 0.0) * dx / sig_t
            drops = droplet_lowest_heights(pt["ratio"], hd, d["viscosity"], d["wall_repulsion"])
            cell = "; ".join(f"{e.lowest:.2f} ({e.radius_dx:g}, {e.dx * 1e6:.0f}, {e.laplace:.3f})" for e in drops) or "-"
            w(f"| {path.name} | {d['device'].split(' (')[0]} | {dx * 1e6:.0f} | {hd:g} | {d['side_h']:g}, {d['thickness_h']:g} | "
              f"{pt['fluid_count']} ({pt['columns']}) | {d['viscosity']:g} | {d['wall_repulsion']:g} | {pt['ratio']:g} | "
              f"{g:g}: {pt.get('base_pressure_pa', 0.0):.3g} ({p_red:.3f} / {p_red_t:.3f}) | "
              f"{st['anneal'] * step_ms:.3g} at {d['anneal_mach']:g} | {st['settle'] * step_ms:.3g} + {st['window'] * step_ms:.3g} | "
              f"{pt['lowest_height_m'] / dx:.2f} | {pt['layer_mean_m'] / dx:.3f} +- {pt['layer_std_m'] / dx:.3f} | "
              f"{pt['layer_mean_m'] / (hd * dx):.3f} | {pt['in_wall']} | {cell} | {pt['wall_s']:.0f} |")
            by_ratio.setdefault(slab_key(d, pt["ratio"]), []).append(
                SlabPoint(p_red, pt["layer_mean_m"] / dx, pt["lowest_height_m"] / dx, p_red_t))
            drops_at[(hd, pt["ratio"])] = drops
            if g == 0.0:
                q.append(pt["ratio"])
                low.append(pt["lowest_height_m"] / dx)
                mean.append(pt["layer_mean_m"] / dx)
                std.append(pt["layer_std_m"] / dx)
        if q:
            o = np.argsort(q)
            q, low, mean, std = (np.asarray(v)[o] for v in (q, low, mean, std))
            # not the sessile tables' wall repulsion or anneal: points, no line
            odd = (f", wall repulsion k = {d['wall_repulsion']:g}" if d["wall_repulsion"] != SCENE_WALL_REPULSION else "") + (
                ", no anneal" if d["anneal_ms"] == 0.0 else "")
            settled = _settled(d["settle_ms"])
            fine = dx < FINE_SLAB_DX
            ax.errorbar(q, mean, yerr=std, fmt="P" if odd else "D-" if fine else "o-", color=c, capsize=3,
                        alpha=0.6 if fine else 1.0, ms=8 if odd else None,
                        label=f"slab, lowest layer, h/dx {hd:g}, dx {dx * 1e6:.0f} um{odd}{settled} ({path.stem[len('planar_standoff_'):]})")
            ax.plot(q, low, "X" if odd else "d:" if fine else "s--", mfc="none", color=c,
                    label=f"slab, lowest particle, h/dx {hd:g}, dx {dx * 1e6:.0f} um{odd}{settled}")
    for (hd, q), drops in drops_at.items():
        for e in drops:
            ax.plot(q + (DROPLET_MARK_SHIFT if hd == 5.0 else -DROPLET_MARK_SHIFT), e.lowest, "x", color=colours[hd], ms=6)
    ax.plot([], [], "kx", label="sessile droplets (ringing runs), lowest particle")
    pressed = sorted(k for k, v in by_ratio.items() if any(p.pressure_cold > 0.0 for p in v))
    for n, key in enumerate(pressed):
        hd, q = key.h_over_dx, key.ratio
        v = sorted(by_ratio[key])
        m = markers[n % len(markers)]
        x = np.array([e.pressure_cold for e in v])
        span = [x - np.array([e.pressure_warm for e in v]), np.zeros_like(x)]  # down to the constant-temperature sigma's value
        axp.errorbar(x, [e.layer for e in v], xerr=span, fmt=m + "-", color=colours[hd], capsize=2,
                     label=f"slab, lowest layer, h/dx {hd:g}, ratio {q:g} (bar: sigma cold / at u0 = 0.02 c)")
        axp.plot(x, [e.lowest for e in v], m + "--", mfc="none", color=colours[hd],
                 label=f"slab, lowest particle, h/dx {hd:g}, ratio {q:g}")
        dr = drops_at.get((hd, q), [])
        axp.plot([e.laplace for e in dr], [e.lowest for e in dr], "x", color=colours[hd], ms=7,
                 label=f"droplets (ringing runs), lowest particle, h/dx {hd:g}, ratio {q:g}")
    w("")
    if droplet_files:
        droplet_base_table(w, droplet_files, by_ratio, axr, colours)
    for a, shown in ((ax, True), (axp, bool(pressed)), (axr, bool(droplet_files))):
        a.set_visible(shown)
        a.axhline(AnglePoint.LIFT_OFF, color="k", lw=0.8, ls=":", label=f"AnglePoint.LIFT_OFF ({AnglePoint.LIFT_OFF:g} dx)")
        a.set_ylabel("height above the wall plane [dx]")
        a.legend(fontsize=6)
    ax.set_xlabel("s_fs / s_ff (slabs at g = 0)")
    axp.set_xlabel("pressure on the base [sigma / dx]: slab p_base dx / sigma, droplet 2 dx / R_cap")
    for line in found:
        w(line)
    if found:
        w("")
    save_figure(fig, "planar_standoff.png")
    w("![planar stand-off](planar_standoff.png)")
    w("")


def anneal_section(w) -> None:
    """The anneal's effect on sessile droplets started from both sides (validation/run_anneal.py)."""
    runs = []
    for p in sorted(DATA.glob("anneal*.json")):
        runs += json.loads(p.read_text())["runs"]
    if not runs:
        return
    w("### Annealed sessile droplets (`validation/run_anneal.py`)")
    w("")
    w("Without thermal motion a relaxed droplet keeps the arrangement its particles froze in, and its angle stays")
    w("near its start (tables above). `Parameters.anneal_steps` ends the relaxation with a Langevin anneal instead:")
    w("each fluid particle gets v <- (1 - a) v + sqrt(a (2 - a)) u_k xi per step (a = 0.02, xi standard normal),")
    w("u_k falling from u0 so that the temperature falls linearly to 0 over the anneal, then v = 0 and an undamped")
    w("settling and window follow (water's viscosity, g = 0). The noise plays the part of the vibration used on real")
    w("droplets to find the most stable angle; it is a preparation protocol, not part of the model.")
    w("")
    w("| device | h/dx | R [dx] | s_fs/s_ff | Young-Dupre [deg] | u0 [m/s] | u0 / c | anneal [ms] | settle + window [ms] | from low start [deg] | from high start [deg] | high - low [deg] | detached | wall [s] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    from warpsph.scene import water_parameters

    for r in sorted(runs, key=lambda r: (r["h_over_dx"], r["radius_over_dx"], r["angles"][0]["ratio"], r["anneal_speed"],
                                          r["schedule"]["anneal_steps"])):
        sch, dt = r["schedule"], r["dt"]
        c = water_parameters(r["dx"], h_over_dx=r["h_over_dx"], gravity=0.0).sound_speed
        by: dict[float, list] = {}
        for a in r["angles"]:
            by.setdefault(round(a["ratio"], 9), []).append(a)
        for q, pts in sorted(by.items()):
            lo, hi = sorted(pts, key=lambda a: a["initial_angle"])[0], sorted(pts, key=lambda a: a["initial_angle"])[-1]
            det = "-" if "detached" not in lo else f"{lo['detached']} / {hi['detached']}"
            w(f"| {r['device'].split(' (')[0]} | {r['h_over_dx']:g} | {r['radius_over_dx']:g} | {q:g} | "
              f"{first_guess_contact_angle(q):.1f} | {r['anneal_speed']:g} | {r['anneal_speed'] / c:.3f} | "
              f"{sch['anneal_steps'] * dt * 1e3:.1f} | {(sch['settle_steps'] + sch['measure_steps']) * dt * 1e3:.1f} | "
              f"{lo['theta']:.1f} +- {lo['theta_error']:.1f} (start {lo['initial_angle']:.0f}) | "
              f"{hi['theta']:.1f} +- {hi['theta_error']:.1f} (start {hi['initial_angle']:.0f}) | {hi['theta'] - lo['theta']:.1f} | "
              f"{det} | {r['wall_s']:.0f} |")
    w("")
    def lap_order(path):
        sch = CalibrationTable.load(path).meta.get("laplace_schedule", {})
        return (-sch.get("anneal_steps", 0), sch.get("quench_steps", 0), sch.get("measure_steps", 0))

    laps = sorted(DATA.glob("laplace_cpu_*anneal*_hdx3.json"), key=lap_order)
    if laps:
        w("The Laplace test with and without an anneal (cpu, h/dx = 3, free droplets of R = 3 and 4 h in one batch, 1500")
        w("damped steps, then the anneal if any and its quench (damped steps after it, `Parameters.quench_steps`), then")
        w("the window; 2 sigma / R ~ 160 and 120 Pa at sigma ~ 0.07 N/m):")
        w("")
        w("| anneal [ms] at u0 [m/s] | quench [steps] | window [steps] | R/h | P_mech [Pa] | C |")
        w("| --- | --- | --- | --- | --- | --- |")
        for path in laps:
            t = CalibrationTable.load(path)
            sch = t.meta.get("laplace_schedule", {})
            p0 = water_parameters(1e-4, h_over_dx=3.0, gravity=0.0)
            ms = sch.get("anneal_steps", 0) * p0.nominal_dt() * 1e3
            an = f"{ms:.0f} at {sch.get('anneal_speed', 0.0):.2f}" if sch.get("anneal_steps") else "-"
            for p in t.laplace:
                w(f"| {an} | {sch.get('quench_steps', 0) if sch.get('anneal_steps') else '-'} | {sch.get('measure_steps', '?')} | {p.radius_over_h:g} | {p.pressure:.4g} +- {p.pressure_error:.2g} | "
                  f"{p.coefficient:.4g} |")
        w("")
        w("Without the anneal the window means are precise (+-2 Pa) but fall by 10 % from R = 3 h to 4 h instead of 25 %;")
        w("right after it their standard errors are 35-250 Pa: the anneal's end zeroes the velocities but not the density")
        w("fluctuations, which ring on as sound. A quench of 500 or 1500 damped steps after the anneal removes that noise")
        w("(+-6-8 Pa), but the pressure then *rises* with R (48-60 Pa at R = 3 h, 86-89 Pa at 4 h) where Laplace wants it")
        w("to fall as 1 / R: the quenched droplet again holds a frozen stress of tens of Pa, which the probe reads. None")
        w("of these runs gives a sigma (not met, as on the GPU).")
        w("")
    w("Findings. The anneal removes most of the start dependence that the plain settling leaves (on the GPU a spread")
    w("wetting droplet now retracts and a steep one spreads; on the CPU at R = 8 dx a ratio-0.9 droplet started at 7 deg")
    w("still ended 26 deg below its steep twin after 12 ms), and the longer it runs the closer the two starts end: at")
    w("R = 8 dx (cpu) ratio 0.7 ended 2 deg apart after 3 and 6 ms and 1 deg apart after 12 ms, while the common angle")
    w("rose towards Young-Dupre (61, 64, 67 deg against 66.4). On the GPU (R = 16 dx) after 56 ms at u0 = 0.13 c (not yet")
    w("after 28 ms) the starts met within 5 deg at every ratio 0.5-1.2 at h/dx = 4 and 5 (largest 3.7 deg), and the means of")
    w("the two starts agreed between h/dx = 4 and 5 within 2.1 deg over those ratios (24-88 deg) and within 4.4 deg at")
    w("ratio 0.3 (129-133 deg), whose starts stay 8-12 deg apart. Ratios >= 1 reach the low end: 1.0, 1.1 and 1.2 end")
    w("at 45-47, 35-37 and 24-26 deg, where Young-Dupre gives 0 for every ratio >= 1 (the first guess is 20-50 deg off on")
    w("the wetting side). At h/dx = 3 (same protocol and R, starts -30 / +60 deg from the first guess) the means are 124,")
    w("94 (starts 12 deg apart), 66, 50 and 37 deg at ratios 0.3, 0.5, 0.7, 0.9 and 1.1. The non-wetting end does not")
    w("converge: at 0.13 c droplets with ratio <= 0.2 left the wall; with gentler noise (0.066 c) ratio 0.3 ends at 127 /")
    w("129 deg (h/dx = 4 / 5, within 2-4 deg of the 0.13 c protocol: there the angle does not hinge on the noise), but")
    w("ratio 0.25's starts end 15-19 deg apart after 56 ms and 7 / 4 deg apart after 112 ms, at 137 and 145 deg (8 deg")
    w("between h/dx = 4 and 5), and ratio 0.2 left the wall in every GPU run (lowest particle 0.55-0.97 dx above it).")
    w("So the resolution bar holds over 24-88 deg where the angle is established and over 24-133 deg on the means of the")
    w("starts, not up to 150 deg. On the non-wetting side the spread start ends *above* the steep one (ratio 0.3 at")
    w("h/dx = 4: 135 against 123 deg), the opposite of pinning: at water's viscosity the droplets still swing when")
    w("measured, and the 6 ms window at 6-12 ms after the anneal sits on the first upswing (\"Ringing after the anneal\"")
    w("below: at reduced size the swing's period is about 20 ms, its first peak 7-12 deg above the angle it settles")
    w("about), so the ratio-0.3 and 0.25 entries of these tables are points on a swing, and the spread start, which")
    w("swings from further below, is caught higher. What is measured is")
    w("therefore the angle of a droplet shaken and slowly frozen with the stated protocol (noise speed u0, temperature")
    w("falling linearly over the stated time), recorded with each table's schedule; it is not a zero-temperature equilibrium.")
    w("")
