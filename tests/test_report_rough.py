"""The report's rough-wall summary across patches (validation/report_gpu.py): each rough lane's speed over the run's
second half, as a ratio to the smooth lane of its own run, gathered by set-up over the seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest


def ensemble(seed, speeds, length=0.01, t_end=0.03, samples=31):
    """A rough-lane record whose lanes' centres of mass move at constant ``speeds`` [m/s] (smooth lane first, then
    RMS 40 and 80 um of ``seed``), wrapping at the lane's length."""
    t = np.linspace(0.0, t_end, samples)
    lanes = [{"rms_um": rms, "inclination_deg": 70.0, "seed": None if rms == 0.0 else seed, "start_angle": 60.0}
             for rms in (0.0, 40.0, 80.0)]
    recs = [{"time": float(ti), "lanes": [{"com_x": float((0.002 + u * ti) % length)} for u in speeds]} for ti in t]
    return {"device": "cpu", "dx": 1.6e-4, "h_over_dx": 4.0, "volume_ul": 10.0, "viscosity": 0.02,
            "target_contact_angle": 60.0, "t_end": t_end, "length": length, "lanes": lanes, "samples": recs}


def test_travel_unwraps_the_periodic_lane(report):
    d = ensemble(0, [0.5, 0.1, 0.0])  # the smooth droplet crosses the 10 mm lane once in 30 ms (15 mm)
    dist, u_half = report.rough_lane_travel(d, 0)
    assert dist == pytest.approx(0.015, rel=1e-9)
    assert u_half == pytest.approx(0.5, rel=1e-9)


def test_seed_summary_gives_each_seed_against_its_own_smooth_lane(report):
    runs = [("_a", ensemble(0, [0.02, 0.01, 0.002])), ("_b", ensemble(1, [0.04, 0.01, 0.004]))]
    lines = []
    status = report.rough_seed_summary(lines.append, runs)
    rows = [x for x in lines if x.startswith("| CPU")]
    assert len(rows) == 2
    # RMS 40 um: 0.5 (seed 0) and 0.25 (seed 1): mean 0.375, SD 0.25 / sqrt(2)
    assert "0.50 (0, `_a`), 0.25 (1, `_b`)" in rows[0]
    assert f"| {0.375:.2f} | {0.25 / math.sqrt(2):.2f} | 2 |" in rows[0]
    assert "RMS 80 um 0.10 +- 0.00 (2 seeds)" in status  # 0.1 for both seeds


def test_seed_summary_leaves_out_set_ups_with_one_seed(report):
    lines = []
    assert report.rough_seed_summary(lines.append, [("_a", ensemble(0, [0.02, 0.01, 0.002]))]) == ""
    assert lines == []
