"""The report's critical-droplet bar and film uptake (validation/report_gpu.py): per volume the verge of sliding is the
steepest pinned lane below the gentlest sliding one, and k there is rho g V sin(alpha) / (sigma w dcos)."""

from __future__ import annotations

import importlib
import math
import sys
from pathlib import Path

import numpy as np
import pytest

RHO, SIGMA = 1000.0, 0.07  # kg/m^3, N/m


def lane(volume, inclination, u_end, adv=62.0, rec=55.0, err=0.5, width=3.0e-3):
    bo = RHO * 9.81 * (volume * 1e-9) ** (2 / 3) * math.sin(math.radians(inclination)) / SIGMA
    return {"lane": {"volume_ul": volume, "inclination_deg": inclination}, "u_end": u_end, "bo": bo,
            "fa": {"advancing": adv, "receding": rec, "advancing_error": err, "receding_error": err,
                   "contact_width": width}}


def expected_k(r):
    load = RHO * 9.81 * r["lane"]["volume_ul"] * 1e-9 * math.sin(math.radians(r["lane"]["inclination_deg"]))
    dcos = math.cos(math.radians(r["fa"]["receding"])) - math.cos(math.radians(r["fa"]["advancing"]))
    return load / (SIGMA * r["fa"]["contact_width"] * dcos)


def summarise(report, rows):
    s = report.SlidingSummary()
    lines = []
    report._critical_droplets(lines.append, s, rows, RHO, SIGMA)
    return s, lines


def test_k_at_each_volumes_verge(report):
    rows = [lane(5, 50, 0.1e-3), lane(5, 60, 0.3e-3, adv=63.0, rec=54.0), lane(5, 70, 4.8e-3),
            lane(10, 30, 0.4e-3, adv=61.0, rec=57.0, width=4.0e-3), lane(10, 33, 2.9e-3), lane(10, 60, 7.6e-3)]
    s, lines = summarise(report, rows)
    assert s.bracketed
    assert s.k_verge == pytest.approx([expected_k(rows[1]), expected_k(rows[3])], rel=1e-12)
    assert s.k == pytest.approx(0.5 * (expected_k(rows[1]) + expected_k(rows[3])), rel=1e-12)
    assert s.critical[0] == f"5 uL: critical Bo sin(alpha) in ({rows[1]['bo']:.3f}, {rows[2]['bo']:.3f}]"
    assert "5 uL at 60 deg (slides at 70)" in s.k_note and "10 uL at 30 deg (slides at 33)" in s.k_note
    assert any(line.startswith("- Retention factor:") for line in lines)


def test_unbracketed_and_non_monotonic_volumes(report):
    rows = [lane(5, 40, 0.5e-3), lane(5, 50, 1.5e-3), lane(5, 60, 0.2e-3),  # pinned again above a sliding lane
            lane(10, 30, 0.4e-3), lane(10, 40, 0.6e-3)]  # no lane slid
    s, _ = summarise(report, rows)
    assert not s.bracketed and math.isnan(s.k)
    alone, _ = summarise(report, rows[:3])
    assert not alone.bracketed and math.isnan(alone.k)  # not monotonic: no verge, though a sliding lane has a pinned one below
    assert s.critical[0].endswith("(pinned again at 60 deg, above the gentlest sliding lane)")
    assert s.critical[0].startswith(f"5 uL: critical Bo sin(alpha) in ({rows[0]['bo']:.3f}, {rows[1]['bo']:.3f}]")
    assert s.critical[1] == f"10 uL: critical Bo sin(alpha) > {rows[4]['bo']:.3f} (no lane slid)"
    assert s.k_verge == [pytest.approx(expected_k(rows[0]), rel=1e-12)]  # the 5 uL verge still has its k


def test_unresolved_hysteresis_leaves_k_undetermined(report):
    rows = [lane(5, 20, 0.2e-3, adv=60.0, rec=59.8, err=1.0), lane(5, 30, 3.0e-3)]
    s, _ = summarise(report, rows)
    assert s.bracketed and math.isnan(s.k_verge[0]) and math.isnan(s.k)
    assert "k = undetermined (dcos within 2 sigma of 0)" in s.k_note


def test_film_uptake_is_the_momentum_flux_over_the_drive(report):
    t = np.linspace(0.0, 0.03, 61)  # s
    rate, n0, u, alpha = 2.0e5, 16000.0, 0.02, 50.0  # particles/s, particles, m/s, deg
    bulk = n0 + rate * t
    mean, peak = report.film_uptake(t, bulk, np.full_like(t, u), alpha)
    want = rate * u / (bulk * 9.81 * math.sin(math.radians(alpha)))
    assert mean == pytest.approx(want[t > 1e-3].mean(), rel=1e-9) and peak == pytest.approx(want[t > 1e-3].max(), rel=1e-9)
    assert report._uptake_too_small([{"end": 0.7, "uptake_mean": mean}])  # about 3 % against a 30 % shortfall
    assert not report._uptake_too_small([{"end": 0.98, "uptake_mean": mean}])


def wet_row(volume, inclination, u_end, layers, t):
    """A lane row as _sliding_table makes it: constant speed u_end along the run."""
    n = t.size
    u = np.full(n, u_end)
    return {"lane": {"volume_ul": volume, "inclination_deg": inclination, "prewetted": bool(layers), "film_layers": layers},
            "u_end": u_end, "u_inf": u_end, "u": u, "bulk": np.full(n, 1000), "u_rest": u, "u_film": np.full(n, math.nan),
            "film_seen": None, "film_band": False, "bulk_height": np.full(n, math.nan), "body_cap_angle": np.full(n, math.nan)}


def test_wet_droplet_beside_a_pinned_dry_twin(report):
    """U_wet / U_dry: a finite ratio where the twin slides; > 1 without bound where the twin is pinned (U(end) <= 1 mm/s)
    and the wet droplet slides; no ratio (listed, not counted in the bar) where both are pinned, or where the wet one
    still moves at the end but its fitted asymptote says it is stopping."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
    try:
        make_report = importlib.import_module("make_report")
    finally:
        sys.path.pop(0)
    t = np.linspace(0.0, 0.03, 61)
    dry = [wet_row(10, 60, 8.0e-3, 0, t), wet_row(10, 40, 0.4e-3, 0, t), wet_row(5, 40, 0.2e-3, 0, t)]
    wet = [wet_row(10, 60, 6.0e-3, 1, t), wet_row(10, 40, 3.0e-3, 1, t), wet_row(5, 40, 0.5e-3, 1, t)]
    s, lines = report.SlidingSummary(), []
    report._wet_dry(lines.append, s, dry + wet, dry, t)
    sliding, freed, both = s.wet_dry
    assert sliding["end"] == pytest.approx(0.75) and not sliding["dry_pinned"]
    assert freed["dry_pinned"] and math.isinf(freed["end"]) and math.isinf(freed["asymptote"])
    assert both["dry_pinned"] and math.isnan(both["end"])
    assert "U_wet / U_dry > 1 without bound" in lines[1] and "no ratio" in lines[2]
    s.label = "test"
    row = make_report.wet_dry_row(s)
    assert "| met for some pairs, not all |" in row  # 0.75 is not > 1; the freed droplet is
    assert "dry twin pinned (0.40 mm/s), wet slides (3.00 mm/s)" in row
    assert "both pinned (0.50 / 0.20 mm/s), no ratio" in row
    s.wet_dry = [freed, both]
    assert "| met |" in make_report.wet_dry_row(s)  # the pair pinned on both lanes is not counted
    slowing = wet_row(10, 40, 1.8e-3, 1, t)
    slowing["u_inf"] = -0.066  # a decelerating fit: the droplet moves at the end but is stopping
    s2, lines2 = report.SlidingSummary(), []
    report._wet_dry(lines2.append, s2, [dry[1], slowing], [dry[1]], t)
    assert math.isnan(s2.wet_dry[0]["end"]) and "not shown to slide" in lines2[0] and "without bound" not in lines2[0]
    s2.label = "test"
    assert "wet not shown to slide (U(end) 1.80 mm/s, U_inf -66.00 mm/s), no ratio" in make_report.wet_dry_row(s2)
    s.wet_dry = [both]
    assert "not determined" in make_report.wet_dry_row(s)
    assert "bit for bit the pairs of earlier.json" in make_report.wet_dry_row(s, "earlier.json")
    assert "bit for bit" not in make_report.wet_dry_row(s)
    s.run = {"dx": 8e-5, "h_over_dx": 4.0}
    assert report.wet_dry_pair_key(s, sliding) == (8e-5, 4.0, 10, 60, 1, sliding["u_wet"], sliding["u_dry"])
    assert report.wet_dry_pair_key(s, freed) is None  # no sliding dry twin: no pair to repeat


def test_pair_at_rest_is_compared_by_shape_only(report):
    """At 0 degrees nothing drives the droplets along the wall: the pair gets a shape line and no speed ratio."""
    t = np.linspace(0.0, 0.03, 61)
    dry, wet = wet_row(10, 0, 0.2e-3, 0, t), wet_row(10, 0, 0.1e-3, 1, t)
    dry["bulk_height"], wet["bulk_height"] = np.full(t.size, 1.55e-3), np.linspace(1.53e-3, 1.31e-3, t.size)
    dry["body_cap_angle"], wet["body_cap_angle"] = np.full(t.size, 70.0), np.linspace(63.0, 38.0, t.size)
    s, lines = report.SlidingSummary(), []
    report._wet_dry(lines.append, s, [dry, wet], [dry], t)
    assert s.wet_dry == []
    assert lines == ["- At rest (10 uL, 0 deg, film of 1 layer(s); no speed ratio): body height 1.53 -> 1.31 mm (dry twin "
                     "1.55 -> 1.55 mm), angle of the body's cap on the cut plane 63 -> 38 deg (dry twin 70 -> 70 deg); "
                     "bulk 1000 -> 1000 particles."]


class _Thermal:
    """Stands in for report_gpu.ThermalSummary: the sigma(s_ff) radii (R / h) per h/dx."""

    def __init__(self, radii):
        self._radii = radii

    def radii(self, mach, h_over_dx):
        return self._radii.get(h_over_dx, set())


@pytest.fixture(scope="module")
def make_report(report):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
    try:
        yield importlib.import_module("make_report")
    finally:
        sys.path.pop(0)


def glance(make_report, report, slis, radii=None, spans=()):
    rows = make_report.glance_rows(_Thermal(radii or {}), list(spans), [], slis, [0.2])
    return {r.split(" | ")[0].lstrip("| "): r.split(" | ")[1:] for r in rows if r.startswith("| ") and "---" not in r}


def pair(end, asymptote, inclination=20.0, layers=1):
    return {"volume": 10.0, "inclination": inclination, "layers": layers, "end": end, "asymptote": asymptote,
            "peak_ratio": 1.5, "peak_ms": 5.0}


def test_glance_counts_a_bit_for_bit_rerun_once_and_needs_every_pair_above_one(make_report, report):
    a, b = report.SlidingSummary(label="a"), report.SlidingSummary(label="a rerun")
    a.wet_dry = [pair(0.70, 0.88), pair(1.20, 1.10, inclination=50.0)]
    b.wet_dry = [pair(0.70, 0.88)]
    row = glance(make_report, report, [a, b])["Prewetted / dry velocity ratio > 1"]
    assert row[0] == "not met"
    assert "90-degree wall: U_wet / U_dry at the end of the run 0.70-1.20 over 2 GPU pair(s) (1 above 1 at the end and " \
           "by the asymptotes)" in row[1]
    a.wet_dry, b.wet_dry = [pair(1.20, 1.10)], [pair(1.05, 1.02, layers=2)]
    assert glance(make_report, report, [a, b])["Prewetted / dry velocity ratio > 1"][0] == "met"


def test_glance_judges_the_prewetted_bar_wall_by_wall(make_report, report):
    """Pairs on walls of different target angle are judged apart: the bar can hold on one wall and not another."""
    a, c = report.SlidingSummary(label="90"), report.SlidingSummary(label="60")
    a.wet_dry = [pair(0.70, 0.88), pair(0.94, 1.00, inclination=50.0)]
    c.run = {"target": 60.0}
    c.wet_dry = [pair(3.54, 12.7, inclination=40.0), pair(1.64, 1.15, inclination=60.0),
                 dict(pair(math.inf, math.inf, inclination=60.0), volume=5.0)]
    status, measured = glance(make_report, report, [a, c])["Prewetted / dry velocity ratio > 1"][:2]
    assert status == "met on the 60-degree wall only"
    assert measured.startswith("90-degree wall: U_wet / U_dry at the end of the run 0.70-0.94 over 2 GPU pair(s) (none "
                               "above 1)")
    assert ("60-degree wall: U_wet / U_dry at the end of the run 1.64-3.54 over 2 GPU pair(s) (2 above 1 at the end and "
            "by the asymptotes); 1 wet droplet(s) sliding beside a pinned dry twin (> 1 without bound)") in measured
    a.wet_dry = [pair(1.2, 1.1)]
    assert glance(make_report, report, [a, c])["Prewetted / dry velocity ratio > 1"][0] == "met"


def test_glance_counts_a_pair_run_again_for_longer_by_its_longest_run(make_report, report):
    """The same lanes run to 30 and to 60 ms: only the 60 ms ratio enters the bar. A pair on a longer lane is
    another experiment and counts beside it."""
    run = {"target": 60.0, "dx": 8e-5, "h_over_dx": 4.0, "wall_repulsion": 0.01, "lane_length": 0.0105, "viscosity": 0.02}
    short, long_ = report.SlidingSummary(label="30 ms"), report.SlidingSummary(label="60 ms")
    short.run, long_.run = dict(run, t_end=0.03), dict(run, t_end=0.06)
    short.wet_dry = [pair(3.54, 12.7, inclination=40.0), pair(1.64, 1.15, inclination=60.0),
                     dict(pair(math.inf, math.inf, inclination=60.0), volume=5.0)]
    long_.wet_dry = [pair(2.51, 2.00, inclination=40.0), pair(0.70, math.nan, inclination=60.0)]
    status, measured = glance(make_report, report, [short, long_])["Prewetted / dry velocity ratio > 1"][:2]
    assert status == "not met"
    assert ("60-degree wall: U_wet / U_dry at the end of the run 0.70-2.51 over 2 GPU pair(s) (1 above 1 at the end and "
            "by the asymptotes); 1 wet droplet(s) sliding beside a pinned dry twin (> 1 without bound); "
            "2 pair(s) of shorter runs left out, run again for longer") in measured
    other = report.SlidingSummary(label="long lane")
    other.run = dict(run, t_end=0.03, lane_length=0.0154)
    other.wet_dry = [pair(1.30, 1.20, inclination=40.0)]
    measured = glance(make_report, report, [short, long_, other])["Prewetted / dry velocity ratio > 1"][1]
    assert "0.70-2.51 over 3 GPU pair(s) (2 above 1" in measured


def test_glance_k_is_decided_by_the_bracketed_ensembles_only(make_report, report):
    key = "Critical droplets: retention factor k in 1.2-1.8 at the verge of sliding"
    inside = report.SlidingSummary(label="in", critical=["5 uL: ..."], bracketed=True, k_verge=[1.3, 1.6])
    open_ = report.SlidingSummary(label="open", critical=["5 uL: ..."], bracketed=False, k_fit=(2.1, 1.6, 3.0))
    row = glance(make_report, report, [inside, open_])[key]
    assert row[0] == "met" and "in 1 of 2 ensembles; there 5 uL: ..., k at the verge 1.30, 1.60 (in)" in row[1] and "2.10 (1.60-3.00, open)" in row[1]
    outside = report.SlidingSummary(label="out", critical=["5 uL: ..."], bracketed=True, k_verge=[1.1, 1.5])
    assert glance(make_report, report, [inside, outside])[key][0] == "met in 1 of 2 bracketed ensembles"
    assert glance(make_report, report, [open_])[key][0] == "not met"


def test_glance_calibration_needs_all_three_resolutions_over_the_whole_span(make_report, report):
    key = "Calibration tables for h/dx = 3, 4, 5: sigma(s_ff) over R = 6-20 h, theta(s_fs/s_ff) over 0.1-1.2"
    full = {h: {6.0, 12.0, 20.0} for h in (3.0, 4.0, 5.0)}
    spans = [(h, 0.1, 1.2, 20.0, 150.0) for h in (3.0, 4.0, 5.0)]
    assert glance(make_report, report, [], full, spans)[key][0] == "met"
    short = {**full, 5.0: {4.0, 12.0}}
    row = glance(make_report, report, [], short, spans)[key]
    assert row[0] == "not met" and "h/dx 5: R = 4-12 h" in row[1]
    assert glance(make_report, report, [], full, spans[:2])[key][0] == "not met"


def test_a_droplet_stopping_inside_the_end_window_is_pinned(report):
    stopping = dict(lane(5, 60, 1.3e-3, adv=63.0, rec=54.0), u_last=0.4e-3)  # U(end) above 1 mm/s, last 10 % below
    rows = [lane(5, 50, 0.1e-3), stopping, dict(lane(5, 70, 4.8e-3), u_last=4.5e-3)]
    s, _ = summarise(report, rows)
    assert report.is_pinned(stopping) and not report.is_pinned(rows[2])
    assert s.bracketed and s.k_verge == pytest.approx([expected_k(stopping)], rel=1e-12)
    assert s.critical[0] == f"5 uL: critical Bo sin(alpha) in ({stopping['bo']:.3f}, {rows[2]['bo']:.3f}]"


def test_lane_forces_are_given_in_units_of_the_lanes_drive(report):
    """Forces along the lane over the last 20 % of the run, divided by N m g sin(alpha); no drive (0 deg), no row."""
    t = np.linspace(0.0, 0.03, 61)
    m, count = 8.0e-9, 1000
    drive = count * m * report.G_EARTH * math.sin(math.radians(30.0))
    late = t >= 0.024

    def sample(i):
        f = -drive if late[i] else -5.0 * drive  # the early samples must not count
        return {"fx_wall_bulk": [0.0, 0.25 * f, 0.0, 0.0], "fx_rest_bulk": [0.0, 0.5 * f, 0.0, 0.0],
                "fx_wall_rest": [0.1 * f, 0.5 * f, 0.15 * f, 0.0]}

    d = {"density": 1000.0, "dx": 2.0e-4,
         "lanes": [{"inclination_deg": 30.0, "count": count, "particle_mass": m},
                   {"inclination_deg": 0.0, "count": count, "particle_mass": m}],
         "samples": [{"lanes": [sample(i), sample(i)]} for i in range(t.size)]}
    f = report.lane_force_fractions(d, 0, t)
    assert f["fx_wall_bulk"] == pytest.approx([0.0, -0.25, 0.0, 0.0])
    assert f["fx_wall_bulk"].sum() + f["fx_wall_rest"].sum() == pytest.approx(-1.0)
    assert report.lane_force_fractions(d, 1, t) is None
    del d["samples"][0]["lanes"][0]["fx_rest_bulk"]
    assert report.lane_force_fractions(d, 0, t) is None  # a file from before the forces were recorded


def test_glance_with_only_pinned_dry_twins(make_report, report):
    a = report.SlidingSummary(label="a")
    a.wet_dry = [dict(pair(math.inf, math.inf), dry_pinned=True)]
    row = glance(make_report, report, [a])["Prewetted / dry velocity ratio > 1"]
    assert row[0] == "met" and row[1].startswith("90-degree wall: no pair with a finite ratio; 1 wet droplet(s) sliding")


def test_wet_dry_overview_lists_each_pair_once(report):
    """The side-by-side table: one row per pair with a sliding dry twin (GPU first, then CPU by dx), a bit-for-bit rerun
    (same run settings and speeds) once; R / dx is the radius of the volume as a sphere and the film is layers x dx."""
    t = np.linspace(0.0, 0.03, 61)

    def ensemble(device, dx, u_wet, u_dry=8.0e-3):
        dry, wet = wet_row(10, 50, u_dry, 0, t), wet_row(10, 50, u_wet, 1, t)
        s = report.SlidingSummary()
        report._wet_dry(lambda line: None, s, [dry, wet], [dry], t)
        s.tag = f"_{device}{dx:g}"
        s.run = {"device": device, "dx": dx, "h_over_dx": 4.0, "lane_length": 8.6e-3, "t_end": float(t[-1]),
                 "wall_repulsion": 0.01}
        return s

    gpu, rerun = ensemble("cuda:0 (NVIDIA H200)", 80e-6, 6.0e-3), ensemble("cuda:0 (NVIDIA H200)", 80e-6, 6.0e-3)
    cpu = ensemble("cpu", 200e-6, 9.0e-3)
    pinned = ensemble("cpu", 200e-6, 3.0e-3, u_dry=0.4e-3)  # no ratio: not in the table
    lines = []
    report.wet_dry_overview(lines.append, [cpu, gpu, rerun, pinned])
    rows = [line for line in lines if line.startswith("| sliding_gpu")]
    assert len(rows) == 2
    assert rows[0].startswith("| sliding_gpu_cuda:0 (NVIDIA H200)8e-05.json | NVIDIA H200 | 90 | 80 | 4 | 16.7 | 0.01 | 8.6 | 1 (80) |")
    assert "| 8.00 | 6.00 | 0.750 |" in rows[0]
    assert rows[1].startswith("| sliding_gpu_cpu0.0002.json | CPU | 90 | 200 | 4 | 6.7 | 0.01 | 8.6 | 1 (200) |")
    assert "| 8.00 | 9.00 | 1.125 |" in rows[1]
    empty = []
    report.wet_dry_overview(empty.append, [pinned])
    assert empty == []


def test_glance_podgorski_leaves_out_ensembles_too_small_for_the_bar(make_report, report):
    """An ensemble of fewer than 8 sliding runs (or 2 volumes, 4 angles) is listed, but neither meets nor fails the bar."""
    key = "Podgorski: R^2 >= 0.95 over >= 8 runs (>= 2 volumes, >= 4 angles), positive threshold"
    big = report.SlidingSummary(label="big", r2={"end": 0.96, "inf": 0.97}, threshold={"end": 0.03, "inf": 0.04},
                                runs=9, volumes=2, angles=5, reached=5)
    small = report.SlidingSummary(label="small", r2={"end": 0.87, "inf": 0.92}, threshold={"end": 0.17, "inf": 0.19},
                                  runs=4, volumes=2, angles=3)
    status, measured = glance(make_report, report, [big, small])[key][:2]
    assert status == "met"
    assert measured.startswith("big: end-of-run speeds R^2 = 0.960, asymptotes R^2 = 0.970, 5 of 9 runs at their plateau")
    assert "too few sliding runs to decide the bar: small: 4 runs, 2 volume(s), 3 inclination(s)" in measured
    big.r2 = {"end": 0.90, "inf": 0.91}
    assert glance(make_report, report, [big, small])[key][0] == "not met"


def test_glance_theta_row_lists_every_protocols_converged_span(make_report, report):
    """The resolution bar: met only where one protocol spans 30-150 deg; otherwise each protocol's span of established
    angles that agree between h/dx 4 and 5 is quoted, a single angle as such."""
    key = "theta within 5 deg between h/dx = 4 and 5 over 30-150 deg"
    conv = [("water", 4.4, 24.0, 133.0, [0.5, 0.7], "not met over 30-150 deg; met over 24-88 deg", (23.5, 88.2)),
            ("thick", 1.6, 104.0, 132.0, [0.3, 0.4], "not met over 30-150 deg; met over 105-122 deg", (104.7, 122.1)),
            ("short", 0.7, 88.0, 121.0, [0.5], "not met over 30-150 deg; met at 89 deg", (88.7, 89.3)),
            ("none", 8.0, 137.0, 145.0, [], "not met: at no ratio are both starts within 5 deg at both h/dx", None)]
    rows = make_report.glance_rows(_Thermal({}), [], conv, [], [])
    row = next(r for r in rows if r.startswith(f"| {key} |")).split(" | ")
    assert row[1] == "not met"
    assert row[2] == ("over 30-150 deg under no one protocol; established, and within 5 deg between h/dx 4 and 5, over "
                      "24-88 deg (water: ratio(s) 0.5, 0.7) and 89 deg (short: ratio(s) 0.5) and 105-122 deg (thick: "
                      "ratio(s) 0.3, 0.4) |")
    conv.append(("all", 2.0, 25.0, 150.0, [0.3, 1.2], "met", (25.0, 150.0)))
    rows = make_report.glance_rows(_Thermal({}), [], conv, [], [])
    status, measured = next(r for r in rows if r.startswith(f"| {key} |")).split(" | ")[1:3]
    assert status == "met" and measured.startswith("met under all; established")
