"""The report's body-flow table (validation/report_gpu.py): each sliding lane's height-slice speeds and contact-layer
speed over the run's second half, as shares of the body's mean speed there."""

from __future__ import annotations

import math

import numpy as np
import pytest


def ensemble(profiles, u_bulk, u_foot, t_end=0.02, samples=21):
    """A sliding record of one lane whose samples carry ``profiles(t)`` (a list of slice speeds), ``u_bulk(t)`` and
    ``u_foot(t)`` [m/s]."""
    t = np.linspace(0.0, t_end, samples)
    recs = [{"time": float(ti), "lanes": [{"u_bulk": u_bulk(ti), "u_profile": profiles(ti), "u_foot": u_foot(ti),
                                           "bulk_height": 1.3e-3}]} for ti in t]
    return {"t_end": t_end, "samples": recs, "dx": 2.0e-4, "viscosity": 0.02,
            "lanes": [{"volume_ul": 10.0, "inclination_deg": 50.0, "prewetted": False, "film_layers": 0}]}


def test_second_half_shares_of_the_body_speed(report):
    """The first half (a start-up at 10x the speed) is left out; over the second half U = 0.01 m/s, the slices
    0.5-1.5 U (one slice empty in one sample: its mean is over the others), the contact layer 0.2 U."""
    late = lambda t: t >= 0.01 - 1e-12  # noqa: E731
    prof = lambda t: ([0.1, 0.2, 0.3] if not late(t) else [0.005, math.nan if t == 0.02 else 0.01, 0.015])  # noqa: E731
    d = ensemble(prof, lambda t: 0.1 if not late(t) else 0.01, lambda t: 0.5 if not late(t) else 0.002)
    f = report.body_flow(d, 0)
    assert f["samples"] == 11
    assert f["u"] == pytest.approx(0.01)
    assert f["slices"] == pytest.approx([0.5, 1.0, 1.5])
    assert f["foot"] == pytest.approx(0.2)
    assert f["shear"] == pytest.approx(1.0)
    # the body spans 1.3 mm - 1.5 dx = 1.0 mm; the outer slices' centres lie 2/3 of it apart with 3 slices
    assert f["rate"] == pytest.approx(1.0 * 0.01 / (2.0 / 3.0 * 1.0e-3))
    assert f["viscous_stress"] == pytest.approx(0.02 * f["rate"])


def test_pinned_and_unrecorded_lanes_have_no_flow(report):
    plug = lambda t: [1e-4] * 5  # noqa: E731
    assert report.body_flow(ensemble(plug, lambda t: 1e-4, lambda t: 1e-4), 0) is None  # pinned: no speed to divide by
    d = ensemble(plug, lambda t: 0.01, lambda t: 0.01)
    for s in d["samples"]:
        del s["lanes"][0]["u_profile"]  # a run from before the profile was recorded
    assert report.body_flow(d, 0) is None


def body_row(u, bulk, u_body, count, half, foot, far, u_far):
    """A lane row of the report's sliding table with the body fields (report_gpu.BODY_KEYS) over three samples."""
    keys = dict(body_count=count, u_body=u_body, body_half_length=half, footprint_half_length=foot,
                far_film_count=far, u_far_film=u_far)
    return {"u": np.array(u, float), "bulk": np.array(bulk), "t": np.array([0.0, 0.01, 0.02]), "half_lane": 8.5e-3,
            "body": {k: np.array(v, float) for k, v in keys.items()}}


def test_body_text_states_the_body_against_the_bulk_and_the_far_film(report):
    """The wet body holds 900 of 1000 bulk particles and moves at 0.0095 m/s against the bulk's 0.01 (0.950 U); the
    dry twin's body at 0.02 (1.000 U), so body speeds wet / dry 0.475; its half length 3 mm against the percentile
    footprint's 7 mm; the far film 50 particles at 0.001 m/s (0.10 U) at the end. Without far film at the end, the
    last sample that had some is named; files without the body fields give ''."""
    nan = math.nan
    r = body_row([0.01] * 3, [1000] * 3, [0.0095] * 3, [900] * 3, [3e-3] * 3, [7e-3] * 3, [60, 40, 50], [0.0, 0.0, 0.001])
    q = body_row([0.02] * 3, [800] * 3, [0.02] * 3, [800] * 3, [2e-3] * 3, [2e-3] * 3, [nan] * 3, [nan] * 3)
    text = report._body_text(r, q)
    assert "holds 900 of the 1000 bulk particles" in text and "moves at 0.950 U" in text
    assert "dry twin 1.000" in text and "wet / dry 0.475 over the last 20 % of the run" in text
    assert "half length is 3.00 mm" in text and "footprint 7.00 mm, the lane's half length 8.50 mm" in text
    assert "50 particles at 0.10 U at the end" in text
    r["body"]["far_film_count"] = np.array([60.0, 0.0, 0.0])
    assert "no film beyond it plus 2 h at the end (last seen at 0.0 ms)" in report._body_text(r, q)
    r["body"]["u_body"] = np.full(3, nan)
    assert report._body_text(r, q) == ""


def test_far_columns_take_the_half_lane_opposite_the_droplet(report):
    """Eight columns, the droplet's highest (8 dx) in column 1: the far half is the columns more than 2 away
    (4, 5, 6), of which 5 is empty; their tops 1.0 and 3.0 dx and particle-weighted speed (10 x 1 + 30 x 2) / 40."""
    count = [5, 50, 5, 5, 10, 0, 30, 5]
    top = [2.0, 8.0, 2.0, 2.0, 1.0, None, 3.0, 2.0]
    u = [0.0, 5.0, 0.0, 0.0, 1.0, None, 2.0, 0.0]
    f = report.far_columns(count, top, u)
    assert f["peak_top"] == 8.0 and f["far_columns"] == 3
    assert f["far_top"] == (1.0, 3.0)
    assert f["far_u"] == pytest.approx(70.0 / 40.0)
    assert f["thin"] == 2  # column 4 (1.0 dx) and the empty column 5
    r = {"columns": [(count, top, u), (count, top, u)], "u": np.array([1.75, 3.5])}
    text = report._column_text(r)
    assert "first sample 1.0-3.0 dx thick at 1.00 U" in text and "end 1.0-3.0 dx thick at 0.50 U" in text
    assert "(2 of 8 columns empty or one layer thick)" in text
    assert report._column_text({"columns": [], "u": np.array([1.0])}) == ""
    empty = report.far_columns([0, 0, 0, 0], [None] * 4, [None] * 4)
    assert empty["far_top"] is None and empty["thin"] == 4


def test_body_speed_ratio_uses_the_window_of_u_wet_over_u_dry(report):
    """Body speeds wet / dry are compared over the window that gives U_wet / U_dry at the end of the run: the mean over
    the last 20 % of the time span, terminal_velocity's value (0.9 for u = t on 0..1 in 21 samples, not the last
    sample's 1.0)."""
    from warpsph import analysis

    t = np.linspace(0.0, 1.0, 21)
    assert report._last_fifth_mean(t, t) == pytest.approx(0.9)
    assert report._last_fifth_mean(t, t) == pytest.approx(analysis.terminal_velocity(t, t).value)
