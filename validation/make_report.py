"""Regenerate validation/REPORT.md and its PNG plots from the data files in validation/data/.

Nothing is simulated here: every number comes from the JSON tables that
``validation/run_calibration.py`` (or ``warpsph calibrate``) wrote. Needs matplotlib.

    PYTHONPATH=. python validation/make_report.py
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from warpsph.calibration import START_SPREAD_TOL, CalibrationTable, plot_tables
from warpsph.scene import KIRKWOOD_BUFF_COEFFICIENT, first_guess_contact_angle, first_guess_surface_tension

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from report_gpu import AFTER_ANGLE_FIX, ANGLE_FIX_NOTE, angle_caveat, save_figure  # noqa: E402 (a sibling module)

DATA = HERE / "data"

BAR_DTHETA = 5.0  # degrees, theta change between h/dx = 4 and 5 over 30..150 degrees ("within": <= 5)
# Two starts of one droplet that end more than START_SPREAD_TOL apart give no established angle (the same test
# as ratio_for_angle's warning).


def load_tables() -> dict[float, CalibrationTable]:
    out = {}
    for p in sorted(DATA.glob("calibration_hdx*.json")):
        t = CalibrationTable.load(p)
        out[t.h_over_dx] = t
    return out


def _plots(tables: dict[float, CalibrationTable]) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = []
    plot_tables(list(tables.values()), HERE / "calibration.png")
    files.append("calibration.png")

    # Laplace: P_mech against 1 / R, with 2 sigma / R of the mean C per h/dx
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    for hdx, t in tables.items():
        if not t.laplace:
            continue
        for scale, geo in sorted({(round(p.s_ff, 15), p.geometry) for p in t.laplace}):
            pts = [p for p in t.laplace if round(p.s_ff, 15) == scale and p.geometry == geo]
            k = 1.0 if geo == "cylinder" else 2.0  # P = k sigma / R
            inv = np.array([1.0 / p.radius for p in pts])
            P = np.array([p.pressure for p in pts])
            err = np.array([p.pressure_error for p in pts])
            eb = ax.errorbar(inv * 1e-3, P, yerr=err, marker="o" if k == 2.0 else "s", ls="none", capsize=3,
                             label=f"h/dx = {hdx:g}, s_ff = {scale:.3g} N" + (", columns" if k == 1.0 else ""))
            col = eb[0].get_color()
            sig = np.mean([p.sigma for p in pts])
            x = np.linspace(0.0, inv.max() * 1.15, 20)
            ax.plot(x * 1e-3, k * sig * x, "--", lw=1, color=col, label=f"Laplace {k:g} sigma / R, mean sigma = {sig:.4g} N/m")
            tgt = first_guess_surface_tension(pts[0].s_ff, dx=pts[0].dx, h=hdx * pts[0].dx)
            ax.plot(x * 1e-3, k * tgt * x, ":", lw=1, color=col, label=f"Laplace with the first-guess sigma = {tgt:.4g} N/m")
    ax.set_xlabel("1 / R [1/mm]")
    ax.set_ylabel("probe pressure P_mech [Pa]")
    ax.set_title("Laplace test (free droplets, g = 0)")
    ax.legend(fontsize=7)
    save_figure(fig, "laplace.png")
    files.append("laplace.png")

    # angles: resolution comparison, and cap fit vs 2 atan(H/a)
    fig, ax = plt.subplots(figsize=(5.6, 4.2))
    q = np.linspace(0.0, 1.0, 200)
    ax.plot(q, [first_guess_contact_angle(v) for v in q], "k--", lw=1, label="Young-Dupre, pairwise additivity")
    for hdx, t in tables.items():
        if t.angles:
            ax.plot([a.ratio for a in t.angles], [a.theta_height_radius for a in t.angles], "x", ms=7,
                    label=f"h/dx = {hdx:g}, 2 atan(H/a)")
            ax.errorbar([a.ratio for a in t.angles], [a.theta for a in t.angles], yerr=[a.theta_error for a in t.angles],
                        marker="o", capsize=3, label=f"h/dx = {hdx:g}, cap fit")
    ax.set_xlabel("s_fs / s_ff [-]")
    ax.set_ylabel("static contact angle theta [degrees]")
    ax.set_ylim(0, 180)
    ax.set_title("Sessile droplets (g = 0), equivalent radius 10 dx")
    ax.legend(fontsize=7)
    save_figure(fig, "contact_angle.png")
    files.append("contact_angle.png")
    return files


def _common_ratios(a: CalibrationTable, b: CalibrationTable) -> list[tuple[float, float, float]]:
    ta = {round(p.ratio, 9): p.theta for p in a.angles}
    tb = {round(p.ratio, 9): p.theta for p in b.angles}
    return [(r, ta[r], tb[r]) for r in sorted(set(ta) & set(tb))]


def _start_check(tables) -> str:
    hp = DATA / "start90_hdx3.json"
    if not (hp.exists() and 3.0 in tables):
        return ""
    base = {round(a.ratio, 9): a for a in tables[3.0].angles}
    parts = []
    for a in CalibrationTable.load(hp).angles:
        b = base.get(round(a.ratio, 9))
        if b is not None:
            parts.append(f"ratio {a.ratio:g}: {b.theta:.1f} deg from a {b.initial_angle:.0f}-deg start, {a.theta:.1f} deg from 90")
    return " (" + "; ".join(parts) + ")" if parts else ""


def _undamped(w):
    short = DATA / "undamped_from90_short_hdx3.json"
    long_ = DATA / "undamped_hdx3.json"
    if not (short.exists() or long_.exists()):
        return []
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    traces = []
    if short.exists():
        traces += [dict(r, kind="4000 steps") for r in json.loads(short.read_text())["runs"]]
    lt = CalibrationTable.load(long_) if long_.exists() else None
    if lt is not None:
        traces += [dict(r, kind="8000 steps") for r in lt.meta.get("traces", [])]
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    for r in traces:
        ax.plot(np.array(r["time_s"]) * 1e3, r["theta_deg"], marker="o", ms=3,
                label=f"s_fs/s_ff = {r['ratio']:g}, start {r['initial_angle']:g} deg ({r['kind']})")
    for q in sorted({r["ratio"] for r in traces}):
        ax.axhline(first_guess_contact_angle(q), ls=":", lw=1, color="gray")
    ax.set_xlabel("physical time after the 300 damped steps t [ms]")
    ax.set_ylabel("cap-fit contact angle theta [degrees]")
    ax.set_title("Undamped settling, h/dx = 3 (dotted: Young-Dupre)")
    ax.legend(fontsize=7)
    save_figure(fig, "undamped_traces.png")
    w("#### Undamped settling (h/dx = 3)")
    w("")
    w("300 damped steps, then physical time with water's viscosity (no damping); theta traced every 500 steps.")
    w("The 4000-step ratio-0.7 trace equals the first 8 points of the 8000-step one (same start, deterministic")
    w("runs), so it is hidden under it in the plot.")
    w("")
    w("| s_fs/s_ff | start [deg] | run | Young-Dupre [deg] | theta trace [deg] |")
    w("| --- | --- | --- | --- | --- |")
    for r in traces:
        w(f"| {r['ratio']:g} | {r['initial_angle']:g} | {r['kind']} | {first_guess_contact_angle(r['ratio']):.1f} | "
          + ", ".join(f"{v:.1f}" for v in r["theta_deg"]) + " |")
    w("")
    if lt is not None and lt.angles:
        w("Window means of the 8000-step runs (last 2000 steps, 4 samples; error = sample spread and fit error):")
        w("")
        for a in lt.angles:
            w(f"- s_fs/s_ff = {a.ratio:g} (start {a.initial_angle:g} deg): theta = {a.theta:.2f} +- {a.theta_error:.2f} deg, "
              f"2 atan(H/a) = {a.theta_height_radius:.2f} deg, lowest fluid height {a.lowest_height / a.dx:.2f} dx.")
        w("")
    w("![undamped traces](undamped_traces.png)")
    w("")
    return ["undamped_traces.png"]


def _f(x, fmt=".4g"):
    return "nan" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def report(tables: dict[float, CalibrationTable], plots: list[str]) -> str:
    import report_gpu as G

    L = []
    w = L.append
    w("# Validation report (generated)")
    w("")
    w("Generated by `validation/make_report.py` from `validation/data/*.json`; do not edit by hand. Two sets of runs:")
    w("full-size runs on the GPU (one NVIDIA H100 80GB HBM3 or one NVIDIA H200, named in each run's section; `validation/run_calibration_gpu.py`,")
    w("`validation/run_sliding_gpu.py`; device named in each data file) and the first session's reduced-size CPU runs")
    w("(2 cores, Warp CPU backend), kept below as measured. Nothing was tuned to meet a bar.")
    w("")
    gl = G.load("")
    sessile = [G.load(tag) for tag in G.SESSILE_TAGS]
    body: list[str] = []
    lap = G.laplace_section(body.append, gl)
    runs = [(f"mu = {key[0]:g} Pa s" + (f", {key[2]}" if len(key) > 2 else ""), tabs)
            for tabs in sessile for h, t in list(tabs.items())[:1] if any(x.angles for x in tabs.values())
            for key in [G.run_key(t, h)]]
    ses = G.sessile_section(body.append, runs) if runs else G.SessileSummary()
    G.seepage_section(body.append)
    G.anneal_section(body.append)
    G.ringing_section(body.append)
    thermal_lines: list[str] = []  # written after the stand-off section, which needs its sigma fits
    thermal = G.thermal_laplace_section(thermal_lines.append)
    G.standoff_section(body.append, {h: (G.WATER_SIGMA * lap.mean(h) / G.FIRST_GUESS_C, thermal.sigma_fit(0.02, h))
                                     for h in (3.0, 4.0, 5.0)})
    body.extend(thermal_lines)
    c4 = lap.mean(4.0)
    sigma = G.WATER_SIGMA * c4 / G.FIRST_GUESS_C if math.isfinite(c4) else G.WATER_SIGMA
    slis = [x for x in (G.sliding_section(body.append, sigma, tag) for tag in G.sliding_runs()) if x is not None]
    same = [sum(y.label == x.label for y in slis) > 1 for x in slis]
    for x, twin in zip(slis, same):  # ensembles of the same settings (e.g. two critical-droplet runs): named by file
        if twin:
            x.label += f" (sliding_gpu{x.tag}.json)"
    G.wet_dry_overview(body.append, slis)
    G.body_flow_section(body.append)
    gpu_slis = [x for x in slis if not x.reduced]  # reduced-size CPU runs are shown in their sections only, in no bar
    osc = G.oscillation_section(body.append, c4)
    rough_runs = G.rough_lanes_runs()
    rough_lanes = [G.rough_lanes_section(body.append, tag, d) for tag, d in rough_runs]
    rough_seeds = G.rough_seed_summary(body.append, rough_runs)
    rough = G.rough_section(body.append)
    films = G.films_section(body.append)
    nusselt = G.film_nusselt_section(body.append)
    bulk = G.bulk_shear_section(body.append)
    structure = G.structure_section(body.append)

    glance_at = len(L)
    w("## Bars of issue 5 in detail")
    w("")
    w("| bar | status | measured |")
    w("| --- | --- | --- |")
    have_gpu = sorted(h for h, t in gl.items() if t.laplace) + sorted(h for h in lap.coefficient if h not in gl or not gl[h].laplace)
    ang_gpu = sorted({key[1] for key in ses.pairs})
    met_starts = []
    for key, pairs in sorted(ses.pairs.items(), key=lambda kv: tuple(str(x) for x in kv[0])):
        mu, hdx = key[:2]
        side = ses.one_sided.get(key, [])
        ok_r = [q for q, (lo, hi) in sorted(pairs.items()) if abs(hi - lo) <= START_SPREAD_TOL and q not in side]
        met_starts.append(f"mu = {mu:g} Pa s{', ' + key[2] if len(key) > 2 else ''}, h/dx = {hdx:g}: starts within 5 deg at ratio(s) "
                          f"{', '.join(f'{q:g}' for q in ok_r) or 'none'} of {', '.join(f'{q:g}' for q in sorted(pairs))}"
                          + (f" (both starts on one side of the end angle at {', '.join(f'{q:g}' for q in side)})" if side else ""))
    # theta(ratio) tables: the anneal protocol run at the most h/dx (the sessile tables are CalibrationTable files)
    protos: dict[tuple, list[float]] = {}
    for key in ses.pairs:
        if len(key) > 2 and "annealed" in key[2]:
            protos.setdefault((key[0], key[2]), []).append(key[1])
    theta_txt = "no annealed theta(ratio) table"
    theta_spans = []  # (h/dx, lowest ratio, highest ratio) of the annealed tables
    if protos:
        best = max(protos, key=lambda k: (len(protos[k]), sum(len(ses.pairs[(k[0], h, k[1])]) for h in protos[k])))
        rows = []
        for hdx in sorted(protos[best]):
            pr = ses.pairs[(best[0], hdx, best[1])]
            m = [np.mean(v) for v in pr.values()]
            apart = [q for q, (a, b) in sorted(pr.items()) if abs(b - a) > START_SPREAD_TOL]
            theta_spans.append((hdx, min(pr), max(pr), min(m), max(m)))
            rows.append(f"h/dx {hdx:g}: ratios {min(pr):g}-{max(pr):g}, {min(m):.0f}-{max(m):.0f} deg"
                        + (f" (starts more than {START_SPREAD_TOL:g} deg apart at {', '.join(f'{q:g}' for q in apart)}: `ratio_for_angle` warns next to it)" if apart else ""))
        theta_txt = (f"theta(ratio) tables (mu = {best[0]:g} Pa s, {best[1]}, mean of the two starts; `warpsph.calibration.ratio_for_angle`): "
                     + "; ".join(rows) + "; below ratio 0.3 no GPU ratio both stays on the wall and converges between h/dx (see the rows below)")
    therm = ("; Laplace at constant temperature: " + "; ".join(g.summary() for g in thermal.groups)) if thermal.groups else ""
    cover = thermal.coverage(0.02)
    short = [h for h in (3.0, 4.0, 5.0) if not (r := thermal.radii(0.02, h)) or min(r) > 6.0 or max(r) < 20.0]
    others = sorted({g.mach for g in thermal.groups} - {0.02})
    sig_status = (f"sigma(s_ff) tables at u0 = 0.02 c ({cover}; "
                  + (f"h/dx {', '.join(f'{h:g}' for h in short)} short of 6-20 h" if short else "all three over 6-20 h") + ")"
                  + "".join(f"; at {m:g} c: {thermal.coverage(m)}" for m in others) if cover else "no sigma(s_ff)")
    w(f"| Calibration tables for h/dx = 3, 4, 5 with the default options | not met ({sig_status}; theta(ratio) short of "
      f"0.1-1.2 and 30-150 deg) | {theta_txt}{therm}; "
      f"relaxed (noise-free) Laplace on the GPU at h/dx = "
      f"{', '.join(f'{h:g}' for h in sorted(set(have_gpu))) or 'none'} (R = 6-14 h; C per point in the Laplace table, "
      f"scattered by up to 3x at R = 6 h; the l = 2 test shows a solid-like droplet, see there); sessile droplets from both "
      f"sides: {'; '.join(met_starts)} |")
    mu_w = 0.001
    conv_numbers = []

    def convergence_line(label, key4, key5, note):
        a4, a5 = ses.pairs.get(key4, {}), ses.pairs.get(key5, {})
        parts = []
        for q in sorted(set(a4) | set(a5)):
            f = lambda pr, key: (f"{np.mean(pr):.1f} ({pr[0]:.1f} / {pr[1]:.1f})" if pr else
                                 "lifted off" if q in ses.lifted.get(key, []) else "not run")
            d = f", difference {abs(np.mean(a5[q]) - np.mean(a4[q])):.1f}" if q in a4 and q in a5 else ""
            parts.append(f"ratio {q:g}: h/dx 4 {f(a4.get(q), key4)}, 5 {f(a5.get(q), key5)}{d}")
        common = [q for q in sorted(set(a4) & set(a5))]
        if not common:
            return None
        diffs = {q: abs(np.mean(a5[q]) - np.mean(a4[q])) for q in common}
        means = [np.mean(a4[q]) for q in common] + [np.mean(a5[q]) for q in common]
        lo, hi = min(means), max(means)
        # an angle is established where both starts end within 5 deg of each other at both h/dx
        side = set(ses.one_sided.get(key4, [])) | set(ses.one_sided.get(key5, []))
        met_starts_q = [q for q in common
                        if abs(a4[q][1] - a4[q][0]) <= START_SPREAD_TOL and abs(a5[q][1] - a5[q][0]) <= START_SPREAD_TOL
                        and q not in side]
        one_side = [q for q in common if q in side]
        others = [q for q in common if q not in met_starts_q and q not in side]
        est = [np.mean(a4[q]) for q in met_starts_q] + [np.mean(a5[q]) for q in met_starts_q]
        est_lo, est_hi = (min(est), max(est)) if est else (math.nan, math.nan)
        ok_est = bool(met_starts_q) and max(diffs[q] for q in met_starts_q) <= BAR_DTHETA
        qs = lambda v: ", ".join(f"{q:g}" for q in v)
        if not met_starts_q:
            status = "not met: at no ratio are both starts within 5 deg at both h/dx"
        elif ok_est and est_lo <= 30.0 and est_hi >= 150.0:
            status = "met"
        else:
            span = (f"over {est_lo:.0f}-{est_hi:.0f} deg" if round(est_lo) != round(est_hi) else f"at {est_lo:.0f} deg")
            status = ((f"not met over 30-150 deg; met {span}" if ok_est else f"not met {span}")
                      + f" (ratio(s) {qs(met_starts_q)}: both starts within 5 deg at both h/dx)")
        if others:
            spread = max(max(abs(a4[q][1] - a4[q][0]), abs(a5[q][1] - a5[q][0])) for q in others)
            status += (f"; ratio(s) {qs(others)}: starts up to {spread:.0f} deg apart (no established angle), means of the "
                       f"two starts up to {max(diffs[q] for q in others):.1f} deg apart between h/dx")
        if one_side:
            status += f"; ratio(s) {qs(one_side)}: both starts on one side of the end angle (no established angle)"
        lifted = sorted(set(ses.lifted.get(key4, [])) | set(ses.lifted.get(key5, [])))
        lift = (f"; ratio(s) {', '.join(f'{q:g}' for q in lifted)} lifted off the wall (no contact angle)" if lifted else "")
        conv_numbers.append((label, max(diffs.values()), lo, hi, met_starts_q, status,
                             (est_lo, est_hi) if ok_est else None))
        return (f"| theta within 5 deg between h/dx = 4 and 5 over 30-150 deg ({label}) | {status} | mean of the two starts "
                f"(low / high start) [deg]: {'; '.join(parts)}; largest difference {max(diffs.values()):.1f} deg{lift}; "
                f"{note} |")

    # every anneal protocol run at both h/dx = 4 and 5 (keys: (mu, h/dx, "..., annealed T ms at u0 = M c")),
    # by noise speed, then length
    def protocol(lab):
        t, m = lab.split("annealed ")[1].split(" ms at u0 = ")
        return -float(m.split(" c")[0]), float(t)

    annealed = sorted({(k[0], k[2]) for k in ses.pairs if len(k) > 2 and "annealed" in k[2]
                       and (k[0], 4.0, k[2]) in ses.pairs and (k[0], 5.0, k[2]) in ses.pairs},
                      key=lambda m_an: (m_an[0] != mu_w, m_an[0], protocol(m_an[1])))
    lines = [
        convergence_line("water's viscosity, 30 ms of settling", (mu_w, 4.0), (mu_w, 5.0),
                         "the wetting ratios have no single angle (a spread start stays spread) and h/dx = 5 ran for 0.3 "
                         "and 0.5 only"),
    ]
    for mu, an in annealed:
        slow = -protocol(an)[0] < 0.1
        fluid = "water's viscosity" if mu == mu_w else f"mu = {mu:g} Pa s"
        lines.append(convergence_line(f"{fluid}, {an}", (mu, 4.0, an), (mu, 5.0, an),
                                      ("" if ", R = " in an else "R = 16 dx at both h/dx; ") + (
                                          "non-wetting ratios only (the gentler noise for the ratios that leave the wall "
                                          "at 0.13 c)" if slow else
                                          "the lowest annealed angle is the most wetting ratio's, the highest the least "
                                          "wetting ratio still on the wall")))
    lines = [x for x in lines if x]
    for x in lines:
        w(x)
    if not lines:
        w("| theta within 5 deg between h/dx = 4 and 5 over 30-150 deg | not run | no h/dx = 4 and 5 sessile pair on the GPU |")
    seen_pairs: dict[tuple, str] = {}  # wet_dry_pair_key -> the label of the first ensemble with that pair

    def rerun_of(sli) -> str:
        """The label of an earlier ensemble holding every one of this ensemble's pairs bit for bit, else ''."""
        import report_gpu as G
        keys = [G.wet_dry_pair_key(sli, p) for p in sli.wet_dry]
        earlier = {seen_pairs.get(k) for k in keys}
        for k in keys:
            if k is not None:
                seen_pairs.setdefault(k, sli.label)
        return earlier.pop() if len(earlier) == 1 and None not in earlier and keys else ""

    for sli in gpu_slis:
        if not sli.r2:  # prewetted pairs, or a critical-droplet study where (almost) nothing slides
            if sli.critical:
                w(critical_row(sli))
            if sli.wet_dry:
                w(wet_dry_row(sli, rerun_of(sli)))
            continue
        kinds = list(sli.r2)
        ok = (sli.runs >= 8 and sli.volumes >= 2 and sli.angles >= 4)
        txt = "; ".join(f"{k}: R^2 = {sli.r2[k]:.3f}, threshold {sli.threshold[k]:.3g}" for k in kinds)
        met_inf = ok and sli.r2[kinds[1]] >= 0.95 and sli.threshold[kinds[1]] > 0
        met_end = ok and sli.r2[kinds[0]] >= 0.95 and sli.threshold[kinds[0]] > 0
        if met_end and sli.reached == sli.runs:
            status = "met"
        elif met_end:
            status = (f"met on the end-of-run speeds, {sli.reached} of {sli.runs} runs at their plateau (the others still "
                      "accelerating: their U is a lower bound)" + ("; also on the asymptotes" if met_inf else
                      "; not on the exponential-fit asymptotes"))
        elif met_inf:
            status = ("met on the fitted asymptotes only (no run reached its plateau)" if sli.reached == 0 else
                      f"met on the fitted asymptotes only; {sli.reached} of {sli.runs} runs reached their plateau")
        else:
            status = "not met"
        w(f"| Podgorski ({sli.label}): R^2 >= 0.95 of Ca vs Bo sin(alpha) over >= 8 runs (>= 2 volumes, >= 4 angles), positive threshold | "
          f"{status} | {sli.runs} runs, {sli.volumes} volumes, {sli.angles} inclinations; {txt}; plateau reached in "
          f"{sli.reached} of {sli.runs} runs; Re up to {sli.re_max:.0f}{' (not small)' if sli.re_max > 10 else ''} |")
        w(critical_row(sli))
        if sli.wet_dry:
            w(wet_dry_row(sli, rerun_of(sli)))
    if not gpu_slis:
        w("| Podgorski | not run | - |")
    w("| REPORT.md states every bar as met / not met with the measured number | met | this table |")
    w("")
    lifted = sorted({q for k, v in ses.lifted.items() if len(k) > 2 and "annealed" in k[2] for q in v})
    L[glance_at:glance_at] = glance_rows(thermal, theta_spans, conv_numbers, gpu_slis, lifted)
    w("## Model.md sec. 9 tests")
    w("")
    w("| test | status |")
    w("| --- | --- |")
    w("| 1. static angles vs ratio and resolution | GPU, h/dx = " + (", ".join(f"{h:g}" for h in ang_gpu) or "-") +
      ", R = 4 h (model.md: >= 8 h), starts from both sides: after plain settling they meet for non-wetting and neutral "
      "ratios at water's viscosity and stay apart for wetting ones (a spread droplet does not retract)"
      + "".join(f"; {lab}{'' if ', R = ' in lab else ' (R = 16 dx)'}: starts within 5 deg at both h/dx at ratio(s) {', '.join(f'{q:g}' for q in ok_q) or 'none'}, "
                f"means of h/dx = 4 and 5 within {d:.1f} deg over {lo:.0f}-{hi:.0f} deg" for lab, d, lo, hi, ok_q, *_ in conv_numbers
                if "anneal" in lab)
      + "; see below |")
    crit = [x for x in gpu_slis if x.critical]
    w("| 2. critical droplets on inclines (k) | " + ("; ".join(
        f"{x.label}: {', '.join(x.critical)}, k at the verge "
        + (f"{' and '.join(f'{k:.2f}' for k in x.k_verge)} (mean {x.k:.2f})" if x.bracketed and math.isfinite(x.k)
           else "not determined")
        for x in crit) or "not run") + " |")
    ens = [x for x in gpu_slis if x.r2]
    w("| 3. sliding droplets, Podgorski collapse | " + (f"GPU ensembles ({'; '.join(f'{x.label}: {x.volumes} volumes x {x.angles} inclinations' for x in ens)}), "
      "30 ms each |" if ens else "not run |"))
    trails = "; ".join(f"{x.label}: " + ", ".join(x.trails) for x in gpu_slis if x.trails)
    w(f"| 4. trailing films | " + (f"GPU dry lanes: {trails}; " if trails else "") + f"session 1's run: {films} |")
    w(f"| 4. (film flow) uniform films against Nusselt | {nusselt} |")
    w(f"| 4. (film flow) the bulk liquid alone in shear (no wall, no free surface) | {bulk} |")
    w(f"| the liquid's particle structure (clumps; `run_structure.py`) | {structure} |")

    def pair_list(reduced):
        return "; ".join(f"{x.label}: {len(x.wet_dry)} pair(s), film(s) of "
                         f"{', '.join(map(str, sorted({q['layers'] for q in x.wet_dry})))} layer(s)"
                         for x in slis if x.wet_dry and x.reduced == reduced)

    cpu_pairs = pair_list(True)
    w("| 5. prewetted vs dry walls | GPU: " + (pair_list(False) or "not run")
      + (f"; CPU at reduced size (no bar): {cpu_pairs}" if cpu_pairs else "") + " |")
    rough_gpu = "; ".join(x for reduced, x in rough_lanes if not reduced)
    rough_cpu = "; ".join(x for reduced, x in rough_lanes if reduced)
    w("| 6. rough vs smooth walls | GPU: " + (rough_gpu or "not run") + (f"; CPU at reduced size: {rough_cpu}" if rough_cpu else "")
      + (f"; across patches: {rough_seeds}" if rough_seeds else "") + f"; session 1's run: {rough} |")
    w(f"| sec. 8 (b) l = 2 oscillation of a free droplet | GPU, h/dx = 4: {osc} |")
    w("")
    w("## Full-size runs on the GPU")
    w("")
    import json as _json

    runlog = DATA / "gpu_run_log.json"
    if runlog.exists():
        w("Runs that ended without their data file (from their logs, `validation/data/gpu_logs/`):")
        w("")
        for f in _json.loads(runlog.read_text())["failed"]:
            w(f"- `{f['script']}` ({f['device']}): {f['outcome']}")
        w("")
    L.extend(body)
    w("## Reduced-size runs on the CPU (first session)")
    w("")
    w("Every number in this part was measured by `validation/run_calibration.py` on the CPU at reduced sizes.")
    w("")
    w("### Setup")
    w("")
    any_t = next(iter(tables.values()), None)
    if any_t is not None:
        sch = any_t.meta.get("schedule", {})
        w(f"- Model options (all tables): `{ {k: v for k, v in any_t.options.items() if k != 'h_over_dx'} }`")
        w(f"- Schedule: {sch.get('relax_steps')} damped relaxation steps (damping {sch.get('relax_damping')} per step, "
          f"s ramp over {sch.get('ramp_steps')}), then {sch.get('measure_steps')} undamped steps with "
          f"{sch.get('samples')} evenly spaced samples; values are window means.")
        w(f"- dx = {any_t.meta.get('dx_m')} m (a unit only: with c = c_min and g = 0 the statics are scale-free), "
          "water, c = c_min of model.md sec. 3 (`water_parameters`), own-summation wall pressure, walls 2 h deep.")
        w(f"- Device: {any_t.meta.get('device')}.")
    w("- Laplace test: free lattice ball of radius R (R/h as listed, below model.md's 6-20 h: CPU size),")
    w("  probe of radius min(R/2, R - 1.5 h) at the centre of mass; P_mech = exact Irving-Kirkwood virial of the")
    w("  SPH pressure term (`calibration.pressure_term_virial`) + pair-force virial + kinetic (both from")
    w("  `analysis.probe_pressure`), window of 600 steps, 12 samples; R = (3 N / 4 pi n_probe)^(1/3);")
    w("  sigma = P_mech R / 2; C = sigma / (s_ff n0^2 h^5).")
    w("- Sessile droplets: volume of a sphere of radius 10 dx (below model.md's >= 8 h: at h = 3 dx it is")
    w("  3.3 h, at 4 dx 2.5 h), started as a cap at the Young-Dupre angle of the ratio (clipped to 25-155 deg),")
    w("  periodic box; theta from a spherical-cap fit (`analysis.contact_angle_cap_fit`) of the free-surface")
    w("  particles by the neighbour-centroid criterion (see 'Findings'), with 2 atan(H/a) as a cross-check.")
    w("")
    w("### Surface tension: Laplace test (CPU)")
    w("")
    w("P_mech = exact pressure-term virial + pair virial + kinetic; 'EOS form' is `analysis.probe_pressure`'s total,")
    w("which replaces the pressure-term virial by (1/V) sum P_i / n_i.")
    w("")
    w("| h/dx | R/h | s_ff [N] | N | probe N | P_mech [Pa] | pressure-term virial [Pa] | (1/V) sum P/n [Pa] | pair virial [Pa] | EOS form total [Pa] | R [mm] | sigma [N/m] | C |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for hdx, t in tables.items():
        for p in t.laplace:
            w(f"| {hdx:g} | {p.radius_over_h:g} | {p.s_ff:.4g} | {p.count} | {p.probe_count} | {p.pressure:.4g} +- "
              f"{p.pressure_error:.2g} | {p.pressure_virial:.5g} | {p.eos:.5g} | {p.pair_virial:.5g} | {p.pressure_eos_form:.4g} | "
              f"{p.radius * 1e3:.4g} | {p.sigma:.4g} | {p.coefficient:.4g} |")
    w("")
    for hdx, t in tables.items():
        if t.laplace:
            w(f"- h/dx = {hdx:g}: C = {_f(t.sigma_coefficient)} +- {_f(t.sigma_coefficient_scatter, '.2g')} "
              f"(mean +- sample std over {len(t.laplace)} points); Kirkwood-Buff {KIRKWOOD_BUFF_COEFFICIENT}, "
              f"the scene builders' first guess {KIRKWOOD_BUFF_COEFFICIENT / 3:.4g}: measured/first guess = "
              f"{t.sigma_coefficient / (KIRKWOOD_BUFF_COEFFICIENT / 3):.3f}.")
        old = t.meta.get("laplace_eos_form_estimator", [])
        if old:
            w(f"- h/dx = {hdx:g}, first runs with the EOS-form estimator only (schedule {t.meta.get('schedule', {}).get('measure_steps')} "
              "measured steps): " + "; ".join(
                  f"R = {p['radius_over_h']:g} h, s_ff = {p['s_ff']:.3g} N: P = {p['pressure']:.4g} +- {p['pressure_error']:.2g} Pa, "
                  f"C = {p['coefficient']:.4g}" for p in old)
              + ". With that form P grew with R, and by 5x for 2x s_ff.")
    w("")
    for hdx, t in tables.items():
        pts = t.laplace
        for i in range(len(pts)):
            for j in range(i + 1, len(pts)):
                a, b = pts[i], pts[j]
                if math.isclose(a.s_ff, b.s_ff, rel_tol=1e-9) and a.radius != b.radius:
                    w(f"- Laplace-law check, h/dx = {hdx:g}, s_ff = {a.s_ff:.3g} N: P(R = {a.radius_over_h:g} h) / "
                      f"P(R = {b.radius_over_h:g} h) = {a.pressure / b.pressure:.3f}; 2 sigma / R with one sigma gives "
                      f"R_b / R_a = {b.radius / a.radius:.3f}.")
                if math.isclose(a.radius_over_h, b.radius_over_h) and not math.isclose(a.s_ff, b.s_ff, rel_tol=1e-9):
                    w(f"- Scale check, h/dx = {hdx:g}, R = {a.radius_over_h:g} h: P ratio {b.pressure / a.pressure:.3f} for "
                      f"s_ff ratio {b.s_ff / a.s_ff:.3f} (scale invariance at c = c_min predicts equal ratios); "
                      f"pair virial ratio {b.pair_virial / a.pair_virial:.3f}, pressure-term virial ratio "
                      f"{b.pressure_virial / a.pressure_virial:.3f}.")
    w("")
    w("The Laplace pressure is the small difference of two parts ~ 150 times larger (EOS +, pair virial -),")
    w("so its relative error is that of the virial sum; the droplets are smaller than model.md asks")
    w("(R = 2.5-4 h instead of 6-20 h), so the surface-layer thickness (~ h) is not small against R.")
    w("")
    w("![Laplace](laplace.png)")
    w("")
    w("### Static contact angle (CPU)")
    w("")
    w("| h/dx | s_fs/s_ff | Young-Dupre [deg] | theta cap fit [deg] | 2 atan(H/a) [deg] | initial [deg] | N | lowest fluid height [dx] |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for hdx, t in tables.items():
        for a in t.angles:
            w(f"| {hdx:g} | {a.ratio:g} | {first_guess_contact_angle(a.ratio):.1f} | {a.theta:.2f} +- {a.theta_error:.2f} | "
              f"{a.theta_height_radius:.2f} | {a.initial_angle:.1f} | {a.count} | {a.lowest_height / a.dx:.2f} |")
        for f in t.meta.get("failed", []):
            w(f"| {hdx:g} | {f['ratio']:g} | {first_guess_contact_angle(f['ratio']):.1f} | failed: {f['error']} | | | | |")
    w("")
    hs = [h for h in sorted(tables) if tables[h].angles]
    for i in range(len(hs) - 1):
        common = _common_ratios(tables[hs[i]], tables[hs[i + 1]])
        if common:
            diffs = ", ".join(f"{r:g}: {b - a:+.2f}" for r, a, b in common)
            w(f"- theta(h/dx = {hs[i + 1]:g}) - theta(h/dx = {hs[i]:g}) [deg] by ratio: {diffs} (damped schedule, "
              "same starts: this measures how far each droplet moved from its start, not resolution convergence).")
    w("")
    hp = DATA / "start90_hdx3.json"
    if hp.exists() and 3.0 in tables:
        h90 = CalibrationTable.load(hp)
        base = {round(a.ratio, 9): a for a in tables[3.0].angles}
        w("Start-state check (h/dx = 3; `validation/run_hysteresis.py`): the same droplets started as 90-degree caps.")
        w("")
        w("| s_fs/s_ff | theta, started at Young-Dupre [deg] | theta, started at 90 deg [deg] | difference [deg] |")
        w("| --- | --- | --- | --- |")
        for a in h90.angles:
            b = base.get(round(a.ratio, 9))
            if b is not None:
                w(f"| {a.ratio:g} | {b.theta:.2f} (start {b.initial_angle:.1f}) | {a.theta:.2f} | {a.theta - b.theta:+.2f} |")
        w("")
    _undamped(w)
    w("![contact angle](contact_angle.png)")
    w("")
    w("![calibration](calibration.png)")
    w("")
    w("### Findings of the CPU runs")
    w("")
    w("- After the damped relaxation the free-surface particles are pulled in until their summation number")
    w("  density is within a few per cent of n0 (measured n/n0 >= 0.97 for every fluid particle of a relaxed")
    w("  sessile droplet, h = 3 dx, against 0.56 in the initial lattice). The default number-density criterion")
    w("  of `analysis.free_surface_mask` (n < 0.9 n0), and so the default of `contact_angle_cap_fit`, then marks")
    w("  no particle and the cap fit raises; the calibration uses the neighbour-centroid criterion")
    w("  (`method='centroid'`, radius offset half its layer depth).")
    w("- Laplace test at R = 3-4 h: the window means are steady (standard errors ~1 % of P), yet P does not")
    w("  follow one sigma over R or over s_ff (checks above). The relaxed, damped droplet is a frozen particle")
    w("  arrangement whose central stress is not set by the Laplace law alone at these sizes; the C of the")
    w("  table is therefore stated with its scatter, and model.md's R = 6-20 h on the GPU is needed to")
    w("  separate sigma from this offset (fit P = 2 sigma / R + P0 over radii).")
    w("- `analysis.probe_pressure` replaces the pressure-term virial by (1/V) sum P_i / n_i (exact on a lattice,")
    w("  `tests/test_calibration.py`). In relaxed droplets the exact virial is larger than that form: by 14-42 Pa")
    w("  (0.3-0.8 %) at R = 3-4 h and by 330 Pa (7 %) at R = 2 h, against Laplace pressures of 50-200 Pa; the")
    w("  EOS form even gives P(4 h) > P(3 h) (table above). The calibration uses the exact virial; it does not")
    w("  remove the scale-check failure, so the EOS form is not the only problem at these sizes.")
    w("- **The damped relaxation does not measure the static angle.** With 0.02 of the velocity removed per step")
    w("  the contact line is overdamped: every droplet ends at its initial cap angle (start-state check: 90-degree")
    w("  starts stay at 90 for ratios 0.3 and 0.7, Young-Dupre starts stay at Young-Dupre). The close agreement")
    w("  of the damped tables with Young-Dupre is that artefact. Undamped (water's viscosity only) the contact line")
    w("  moves within ~1 ms and the angle rings with a large amplitude and a period of several ms: at ratio 0.3")
    w("  a 90-degree start rose to 142 deg within 4000 steps, a 150-degree start fell to 108 deg and came back to")
    w("  120 deg by 8000 steps (traces above). At ratio 0.7 the ringing decays (62.1, 71.5, 68.1, 69.2 deg at")
    w("  its extremes) to 68.8 +- 0.5 deg after 8000 steps (Young-Dupre 66.4); at 0.5 a 90-degree start drifts to")
    w("  88.4 deg. These are the nearest to static angles measured here, single-start and not converged in")
    w("  resolution; at ratio 0.3 the ringing outlasts the run, and the two starts only bracket 108-142 deg")
    w("  (Young-Dupre 113.6). No calibration table is built from them. Calibration needs a")
    w("  settling phase long enough, or a weak damping between the two regimes, that starts from both sides")
    w("  agree; `RelaxationSchedule(settle_steps=...)` provides it, at model.md's sizes on the GPU.")
    w("- At h/dx = 4, ratio 0.1, the droplet apparently lifted off the wall during the damped relaxation (no fluid")
    w("  particle within one dx of the wall plane at the end; recorded under 'failed'; that run predates the")
    w("  lowest-height column, so the gap was not recorded). At h/dx = 3 the same ratio stayed in contact.")
    w("")
    w("## Reproduce")
    w("")
    w("    PYTHONPATH=. python validation/run_calibration.py --plan default  # damped tables h/dx = 3, 4 (~12 min, 2 CPU cores)")
    w("    PYTHONPATH=. python validation/run_calibration.py --plan rest     # Laplace with the exact virial, h/dx = 4 angles")
    w("    PYTHONPATH=. python validation/run_hysteresis.py                  # 90-degree starts (~2 min)")
    w("    PYTHONPATH=. python validation/run_undamped.py                    # undamped traces (~15 min)")
    w("    PYTHONPATH=. python validation/make_report.py              # this file and the PNGs, no simulation")
    w("")
    w("The GPU part (one H100; each command one batched run, data written under validation/data/):")
    w("")
    w("    python validation/run_calibration_gpu.py --part laplace --device cuda")
    w("    python validation/run_calibration_gpu.py --part sessile --device cuda --h-over-dx 3        # mu = 0.05 Pa s")
    w("    python validation/run_calibration_gpu.py --part sessile --device cuda --viscosity 0.001 \\")
    w("        --ratios 0.3 0.5 0.7 0.9 --tag _water --h-over-dx 4                                    # and 5 (0.3 0.5)")
    w("    python validation/run_sliding_gpu.py --device cuda")
    w("    python validation/run_oscillation_gpu.py --device cuda --h-over-dx 4 --radii 6")
    w("    PYTHONPATH=. python validation/run_arrest.py                                               # CPU, ~2 min")
    w("    python validation/run_laplace_thermal.py --device cuda --h-over-dx 4 --radii 6 8 10 --mach 0.02 \\")
    w("        --window-steps 10000 --sample-every 100 --block 10   # constant-noise Laplace; --merge adds radii to a table")
    w("    python validation/run_sliding_gpu.py --device cuda --viscosity 0.02 --volumes 10 --inclinations 20 35 50 \\")
    w("        --prewetted 10:20:1 10:35:1 10:50:1 10:50:2 10:20:3 10:35:3 10:50:3 --tag _mu20_wet   # prewetted pairs")
    w("    PYTHONPATH=. python validation/run_film_nusselt.py --h-over-dx 3 --overwrite  # CPU, films against Nusselt (~11 min)")
    w("    PYTHONPATH=. python validation/run_film_nusselt.py --h-over-dx 3 --layers 8 --gravity 156.96 --tag _g16 --overwrite  # 16 g")
    w("    PYTHONPATH=. python validation/run_bulk_shear.py --stress 4 17 67 --overwrite   # CPU, the bulk in shear (~25 min)")
    w("    PYTHONPATH=. python validation/run_bulk_shear.py --stress 67 133 267 --anneal-ms 2 --quench-steps 500 --tag _anneal  # melted first")
    w("    PYTHONPATH=. python validation/run_bulk_shear.py --dx 0.0002 --stress 17 33 67 --tag _dx200   # the yield stress against dx")
    w("    PYTHONPATH=. python validation/run_wet_bulk_check.py --dx 2e-4 --h-over-dx 3 --inclination 50 --tag _cpuA  # CPU, is the wet bulk the droplet? (~10 min)")
    w("    PYTHONPATH=. python validation/run_structure.py --case sessile --h-over-dx 4   # CPU, the liquid's structure (~1 min; 3, 5 --eos-ramp)")
    w("    PYTHONPATH=. python validation/run_structure.py --case bulk --h-over-dx 4      # the melted bulk box (~3 min; --jitter 0.25 --hot-steps 2000 --tag _j25)")
    w("")
    w("Newer sliding data files keep their command line (`command`), shown with each ensemble above. The runs that the")
    w("bars still need are queued in `validation/gpu_queue.txt` for `validation/gpu_batch.py` (several runs side by side")
    w("on one GPU inside a time budget, data and logs packed into one archive).")
    w("")
    w("`warpsph calibrate --device cuda --out validation/data` runs both measurements per h/dx (defaults: h/dx = 3, 4, 5,")
    w("R = 6-20 h, ratios 0.1-1.1, sessile equivalent radius 32 dx, 20000 undamped settling steps); check that")
    w("starts from both sides of an angle agree before trusting a table. The `validation/data/undamped_from90_short_hdx3.json`")
    w("traces come from an exploratory run (same code path, 4000 undamped steps), kept because they were measured.")
    w("")
    return "\n".join(L)


def glance_rows(thermal, theta_spans, conv_numbers, slis, lifted) -> list[str]:
    """The bars of issue 5, one row each, with the single number that decides each; the table after it holds every
    run behind them. ``lifted``: the ratios whose annealed droplets left the wall. A prewetted pair rerun bit for bit
    (same lane, same ratios) counts once."""
    out = ["## Bars of issue 5 at a glance", "",
           "One row per bar of the issue, with the measurement that decides it; every run behind it is in the next "
           "table and the sections below.", "", "| bar | status | deciding measurement |", "| --- | --- | --- |"]
    sig = []
    for h in (3.0, 4.0, 5.0):
        r = thermal.radii(0.02, h)
        sig.append(f"h/dx {h:g}: R = {min(r):g}-{max(r):g} h" if r else f"h/dx {h:g}: none")
    sig_ok = all((r := thermal.radii(0.02, h)) and min(r) <= 6.0 and max(r) >= 20.0 for h in (3.0, 4.0, 5.0))
    th_ok = (len({x[0] for x in theta_spans}) == 3 and all(lo <= 0.1 and hi >= 1.2 for _, lo, hi, _, _ in theta_spans))
    theta = "; ".join(f"h/dx {h:g}: ratios {lo:g}-{hi:g} ({a:.0f}-{b:.0f} deg)" for h, lo, hi, a, b in theta_spans)
    out.append(f"| Calibration tables for h/dx = 3, 4, 5: sigma(s_ff) over R = 6-20 h, theta(s_fs/s_ff) over 0.1-1.2 | "
               f"{'met' if sig_ok and th_ok else 'not met'} | sigma at u0 = 0.02 c: {'; '.join(sig)}; theta (annealed): "
               f"{theta or 'none'}" + (f"; annealed droplets at ratio(s) {', '.join(f'{q:g}' for q in lifted)} leave the wall"
                                       if lifted else "") + " |")
    if conv_numbers:
        # each protocol's span of established angles (both starts within 5 deg at both h/dx) that agree between h/dx
        spans = sorted((c[6], c[0], c[4]) for c in conv_numbers if c[6])
        met = [c for c in conv_numbers if c[5] == "met"]
        span = lambda lo, hi: f"{lo:.0f}-{hi:.0f} deg" if round(lo) != round(hi) else f"{lo:.0f} deg"
        out.append(f"| theta within 5 deg between h/dx = 4 and 5 over 30-150 deg | {'met' if met else 'not met'} | "
                   + (f"met under {met[0][0]}" if met else "over 30-150 deg under no one protocol")
                   + ("; established, and within 5 deg between h/dx 4 and 5, over " + " and ".join(
                       f"{span(lo, hi)} ({lab}: ratio(s) {', '.join(f'{q:g}' for q in qs)})" for (lo, hi), lab, qs in spans)
                      if spans else "; no established angle agrees between h/dx 4 and 5")
                   + " |")
    else:
        out.append("| theta within 5 deg between h/dx = 4 and 5 over 30-150 deg | not run | - |")
    pod, small = [], []
    for x in (x for x in slis if x.r2):
        if not (x.runs >= 8 and x.volumes >= 2 and x.angles >= 4):  # an ensemble too small to decide the bar
            small.append(f"{x.label}: {x.runs} runs, {x.volumes} volume(s), {x.angles} inclination(s)")
            continue
        kinds = list(x.r2)
        hit = [f"{'end-of-run speeds' if i == 0 else 'asymptotes'} R^2 = {x.r2[k]:.3f}" for i, k in enumerate(kinds)
               if x.r2[k] >= 0.95 and x.threshold[k] > 0]
        pod.append((bool(hit), f"{x.label}: " + (", ".join(hit) if hit else "R^2 " + " / ".join(f"{x.r2[k]:.3f}" for k in kinds))
                    + f", {x.reached} of {x.runs} runs at their plateau"))
    if pod:
        n_ok = sum(ok for ok, _ in pod)
        out.append(f"| Podgorski: R^2 >= 0.95 over >= 8 runs (>= 2 volumes, >= 4 angles), positive threshold | "
                   + ("met" if n_ok == len(pod) else f"met in {n_ok} of {len(pod)} ensembles" if n_ok else "not met")
                   + " | " + "; ".join(t for _, t in pod)
                   + (f"; too few sliding runs to decide the bar: {'; '.join(small)}" if small else "") + " |")
    crit = [x for x in slis if x.critical]
    if crit:
        met = [x for x in crit if x.bracketed and x.k_verge and all(1.2 <= k <= 1.8 for k in x.k_verge)]
        brk = [x for x in crit if x.bracketed]
        fits = [f"{x.k_fit[0]:.2f} ({x.k_fit[1]:.2f}-{x.k_fit[2]:.2f}, {x.label})" for x in crit if x.k_fit]
        status = ("not met" if not met else "met" if len(met) == len(brk) else f"met in {len(met)} of {len(brk)} bracketed ensembles")
        out.append(f"| Critical droplets: retention factor k in 1.2-1.8 at the verge of sliding | "
                   f"{status} | verge bracketed for every volume in {len(brk)} of {len(crit)} "
                   "ensembles" + ("; there " + "; ".join(
                       ", ".join(x.critical) + ", k at the verge " + ", ".join(f"{k:.2f}" if math.isfinite(k) else "undetermined"
                                                                               for k in x.k_verge) + f" ({x.label})"
                       for x in brk) if brk else "")
                   + ("; below the verge, the force balance of the pinned droplets gives k = " + "; ".join(fits)
                      + " (1-sigma ranges), a check, not the bar" if fits else "")
                   + (f"; caveat (every ensemble but {', '.join(f'sliding_gpu{x.tag}.json' for x in crit if x.tag in AFTER_ANGLE_FIX)}, "
                      "run again after the fix): " if any(x.tag in AFTER_ANGLE_FIX for x in crit) else "; caveat: ")
                   + f"{ANGLE_FIX_NOTE} |")
    # by the wall's target angle: the film may act differently on a partially wetting wall
    # a pair run again for longer (same lanes and settings, a later t_end) counts by its longest run only
    runs = [(x, p, _pair_setup(x, p), (x.run or {}).get("t_end", 0.0)) for x in slis for p in x.wet_dry]
    longest: dict[tuple, float] = {}
    for _, _, key, t_end in runs:
        longest[key] = max(longest.get(key, 0.0), t_end)
    walls: dict[float, list[dict]] = {}
    for x, p, key, t_end in runs:
        if t_end == longest[key]:
            walls.setdefault((x.run or {}).get("target", 90.0), []).append(p)
    superseded = sum(t_end < longest[key] for _, _, key, t_end in runs)
    walls = {k: v for k, v in walls.items() if any(not math.isnan(p["end"]) for p in v)}
    if walls:
        parts, verdict = [], {}
        for target in sorted(walls, reverse=True):
            pairs = list({(p["volume"], p["inclination"], p["layers"], p["end"], p["asymptote"]): p
                          for p in walls[target] if math.isfinite(p["end"])}.values())
            free = sum(math.isinf(p["end"]) for p in walls[target])
            ends = [p["end"] for p in pairs]
            peaks = [p["peak_ratio"] for p in pairs if math.isfinite(p["peak_ratio"])]
            above = [p for p in pairs if p["end"] > 1.0 and p["asymptote"] > 1.0]
            verdict[target] = len(above) == len(pairs)
            parts.append(f"{target:g}-degree wall: " + (
                (f"U_wet / U_dry at the end of the run {min(ends):.2f}-{max(ends):.2f} over {len(pairs)} GPU pair(s)"
                 + (f" ({len(above)} above 1 at the end and by the asymptotes)" if above else " (none above 1)")
                 + (f"; wet droplets ahead early on (largest ratio {min(peaks):.2f}-{max(peaks):.2f}), then behind"
                    if peaks and min(peaks) > 1.0 and not above else "")) if pairs else "no pair with a finite ratio")
                + (f"; {free} wet droplet(s) sliding beside a pinned dry twin (> 1 without bound)" if free else ""))
        good = [f"{t:g}" for t, v in verdict.items() if v]
        status = ("met" if all(verdict.values()) else "not met" if not good else
                  f"met on the {good[0]}-degree wall only" if len(good) == 1 else
                  f"met on the {', '.join(good[:-1])}- and {good[-1]}-degree walls only")
        out.append(f"| Prewetted / dry velocity ratio > 1 | {status} | {'; '.join(parts)}"
                   + (f"; {superseded} pair(s) of shorter runs left out, run again for longer" if superseded else "") + " |")
    out += ["| REPORT.md states every bar as met / not met with the measured number | met | this table and the next |", ""]
    return out


def _pair_setup(x, p: dict) -> tuple:
    """What makes two prewetted pairs the same experiment, whatever the run's length: the run's resolution, wall,
    liquid and lane, and the pair's volume, inclination and film."""
    run = x.run or {}
    return (run.get("target", 90.0), run.get("dx"), run.get("h_over_dx"), run.get("wall_repulsion"), run.get("lane_length"),
            run.get("viscosity"), p["volume"], p["inclination"], p["layers"])


def critical_row(sli) -> str:
    """The bar row of one ensemble's critical droplets: k in 1.2-1.8 at the verge of sliding for every volume, so
    every volume needs a pinned lane below a sliding one."""
    status = ("met" if sli.bracketed and sli.k_verge and all(1.2 <= k <= 1.8 for k in sli.k_verge) else
              "not met" + ("" if sli.bracketed else " (the verge of sliding is not bracketed for every volume)"))
    return (f"| Critical droplets ({sli.label}): retention factor k in 1.2-1.8 | {status} | "
            f"{'; '.join(sli.critical)}; {sli.k_note or 'no pinned droplet with angles'}; {angle_caveat(sli.tag, short=True)} |")


def wet_dry_row(sli, rerun_of: str = "") -> str:
    """The prewetted bar's row of one ensemble: met where every pair has U_wet / U_dry > 1 at the end of the run and by
    the asymptotes (an undetermined asymptote does not count as > 1). A wet droplet that slides beside a pinned dry
    twin is > 1 without bound; a pair whose wet droplet is pinned too, or not shown to slide (its fitted asymptote
    not above 1 mm/s), has no ratio and is listed, not counted. ``rerun_of``: the label of an earlier ensemble whose
    pairs these repeat bit for bit (``report_gpu.wet_dry_pair_key``), said in the row."""

    import report_gpu as G

    def one(x):
        head = f"{x['volume']:g} uL at {x['inclination']:g} deg, film of {x['layers']} layer(s): "
        if x.get("dry_pinned"):
            return head + (f"dry twin pinned ({x['u_dry'] * 1e3:.2f} mm/s), wet slides ({x['u_wet'] * 1e3:.2f} mm/s)"
                           if math.isinf(x["end"]) else
                           f"both pinned ({x['u_wet'] * 1e3:.2f} / {x['u_dry'] * 1e3:.2f} mm/s), no ratio"
                           if x.get("wet_pinned", x["u_wet"] <= G.PINNED_SPEED) else
                           f"dry twin pinned ({x['u_dry'] * 1e3:.2f} mm/s), wet not shown to slide (U(end) "
                           f"{x['u_wet'] * 1e3:.2f} mm/s, U_inf {x['u_inf_wet'] * 1e3:.2f} mm/s), no ratio")
        return (head + f"{x['end']:.3f} (end of run), "
                + (f"{x['asymptote']:.3f}" if math.isfinite(x["asymptote"]) else "undetermined") + " (asymptotes)"
                + (f", largest {x['peak_ratio']:.2f} at {x['peak_ms']:.1f} ms" if math.isfinite(x["peak_ratio"]) else ""))

    counted = [x for x in sli.wet_dry if not (x.get("dry_pinned") and math.isnan(x["end"]))]
    above = [x["end"] > 1.0 and x["asymptote"] > 1.0 for x in counted]
    status = ("met" if above and all(above) else ("met for some pairs, not all" if any(above) else "not met")
              if counted else "not determined (no pair has a ratio: every dry twin pinned, no wet droplet sliding)")
    pairs = "; ".join(one(x) for x in sli.wet_dry)
    again = f"; bit for bit the pairs of {rerun_of}" if rerun_of else ""
    return (f"| Prewetted / dry velocity ratio > 1 ({sli.label}) | {status} | U_wet / U_dry: {pairs} "
            f"({len(sli.wet_dry)} pair(s){again}) |")


def main() -> int:
    tables = load_tables()
    if not tables:
        print(f"no tables in {DATA}; run validation/run_calibration.py first", file=sys.stderr)
        return 2
    plots = _plots(tables)
    (HERE / "REPORT.md").write_text(report(tables, plots))
    print(f"wrote {HERE / 'REPORT.md'} and {', '.join(plots)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
