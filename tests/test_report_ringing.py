"""The sessile window checks of the report (validation/report_gpu.py) and the sessile schedule of the calibration
runs (validation/run_calibration_gpu.py): the period of a ringing angle trace, the swing of the window's samples,
and the step counts a schedule's times give."""

from __future__ import annotations

import importlib
import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from warpsph.calibration import AnglePoint, CalibrationTable

VALIDATION = Path(__file__).resolve().parents[1] / "validation"


@pytest.fixture(scope="module")
def mods():
    sys.path.insert(0, str(VALIDATION))
    try:
        yield importlib.import_module("report_gpu"), importlib.import_module("run_calibration_gpu")
    finally:
        sys.path.remove(str(VALIDATION))


@pytest.mark.parametrize("period", [4e-3, 9.8e-3])
def test_swing_period_of_a_damped_ringing_trace(mods, period):
    report, _ = mods
    rng = np.random.default_rng(1)
    t = np.arange(0.0, 0.05, 5e-4)
    theta = 130.0 + 12.0 * np.exp(-t / 0.5) * np.cos(2 * math.pi * t / period + 0.3) + rng.normal(0.0, 0.3, len(t))
    got, n = report.swing_period(t, theta)
    assert n >= 6
    assert got == pytest.approx(period, rel=0.05)


def test_swing_period_of_a_settled_trace_is_undetermined(mods):
    report, _ = mods
    t = np.arange(0.0, 0.02, 5e-4)
    got, n = report.swing_period(t, 120.0 + 10.0 * (1.0 - np.exp(-t / 2e-3)))  # a monotone approach crosses its mean once
    assert math.isnan(got) and n < 3


def point(ratio, start):
    return AnglePoint(ratio=ratio, theta=0.0, theta_error=0.0, theta_height_radius=0.0, initial_angle=start,
                      equivalent_radius=1.6e-3, count=100, dx=1e-4, lowest_height=0.0, detached=0)


def test_window_swings_read_the_window_samples_only(mods):
    report, _ = mods
    t = CalibrationTable(h_over_dx=4.0, options={}, angles=[point(0.3, 84.0), point(0.3, 144.0), point(0.2, 97.0)])
    t.meta = {"sessile_schedule": {"relax_steps": 100, "settle_steps": 50},
              "sessile_traces": [{"step": 150, "theta_deg": [100.0, 120.0, 150.0]},  # the settling's end: not the window
                                 {"step": 160, "theta_deg": [130.0, 121.0, None]},
                                 {"step": 170, "theta_deg": [136.0, 122.5, None]},
                                 {"step": 180, "theta_deg": [133.0, 122.0, 180.0]}]}
    sw = report.window_swings(t)
    assert sw[0] == (130.0, 136.0, 130.0, 133.0)
    assert sw[1] == (121.0, 122.5, 121.0, 122.0)
    assert sw[2] is None  # one sample with a number (the others lifted off)
    assert sw[0][1] - sw[0][2] > report.WINDOW_SWING_DEG > sw[1][1] - sw[1][2]


def test_sessile_schedule_steps(mods):
    _, cal = mods
    dt = cal._water(4.0, 1e-3).nominal_dt()
    s = cal.sessile_schedule(4.0, 1e-3, 0.040, window_time=0.012, samples=12, trace_time=5e-4)
    trace = round(5e-4 / dt)
    assert s.trace_every == trace and s.settle_steps == 80 * trace
    assert s.measure_steps == round(0.012 / dt) and s.samples == 12
    # the defaults are the schedule of the committed anneal56 tables (settle and window of 6 ms, traced every 3 ms)
    d = cal.sessile_schedule(4.0, 1e-3, 0.006)
    assert (d.settle_steps, d.measure_steps, d.samples, d.trace_every) == (3538, 3538, 4, 1769)
    # a coarser lattice: a larger dt, so fewer steps for the same times
    assert cal.sessile_schedule(4.0, 1e-3, 0.006, dx=2e-4).settle_steps < d.settle_steps


@pytest.mark.parametrize("bad", [["--trace-ms", "0"], ["--window-ms", "-1"], ["--settle-ms", "nan"], ["--window-samples", "0"]])
def test_sessile_schedule_options_refuse_bad_input(mods, bad, capsys):
    _, cal = mods
    with pytest.raises(SystemExit) as e:
        cal.main(["--part", "sessile", "--device", "cpu", *bad])
    assert e.value.code == 2
    assert bad[0] in capsys.readouterr().err


@pytest.mark.parametrize("bad", [["--dx", "0"], ["--radius-dx", "inf"], ["--trace-ms", "-0.5"], ["--samples", "0"]])
def test_ringing_options_refuse_bad_input(mods, bad, capsys, tmp_path):
    ringing = importlib.import_module("run_sessile_ringing")  # the mods fixture put validation/ on the path
    with pytest.raises(SystemExit) as e:
        ringing.main(["--ratio", "0.3", "--starts", "100", "--out", str(tmp_path), *bad])
    assert e.value.code == 2
    assert bad[0] in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # refused before anything was written


def test_film_mode_shape_tells_a_shear_mode_from_a_plug(mods):
    report, _ = mods
    z = np.arange(1, 9) / 8.5
    swing = np.sin(np.linspace(0.0, 6.0 * math.pi, 60))[:, None]
    shear = np.vstack([swing * np.sin(0.5 * math.pi * z), np.zeros((60, 8))])
    plug = np.vstack([swing * np.ones(8), np.zeros((60, 8))])
    assert report.film_mode_shape(shear, 60) == pytest.approx(list(np.sin(0.5 * math.pi * z) / np.sin(0.5 * math.pi * z[-1])), rel=1e-6)
    assert report.film_mode_shape(plug, 60) == pytest.approx([1.0] * 8)


def test_starts_on_one_side_of_the_end_angle_do_not_establish_it(mods):
    """Two starts that both rise to (or both fall to) the angles they end at approach it from one side: meeting there
    says nothing about a start from the other side, so the pair is flagged; a pair that brackets its ends is not."""
    report, _ = mods
    point = lambda start, theta: AnglePoint(ratio=1.2, theta=theta, theta_error=0.1, theta_height_radius=theta,
                                            initial_angle=start, equivalent_radius=1e-3, count=100, dx=1e-4)
    assert report._one_sided(point(20.0, 36.1), point(30.0, 35.6)) == "below"
    assert report._one_sided(point(130.0, 120.4), point(150.0, 120.6)) == "above"
    assert report._one_sided(point(20.0, 27.4), point(60.0, 23.8)) == ""
    assert report._one_sided(point(20.0, 36.1), point(36.0, 35.6)) == ""  # a start at an end angle brackets it


def test_every_queued_sessile_run_has_a_report_tag(mods):
    """A sessile run in validation/gpu_queue.txt writes calibration_gpu_hdx{H}{tag}.json; the report reads only the tags
    of SESSILE_TAGS, so a queued tag, or the tag of a committed file, missing there would be measured and never
    reported."""
    report, _ = mods
    import re
    import shlex

    tags = []
    for line in (VALIDATION / "gpu_queue.txt").read_text().splitlines():
        if line.startswith("#") or "run_calibration_gpu.py" not in line or "--part sessile" not in line:
            continue
        args = shlex.split(line.split(None, 2)[2])
        tags.append(args[args.index("--tag") + 1] if "--tag" in args else "")
    for path in (VALIDATION / "data").glob("calibration_gpu_hdx*.json"):
        if json.loads(path.read_text()).get("angles"):
            tags.append(re.fullmatch(r"calibration_gpu_hdx\d+(.*)", path.stem).group(1))
    assert tags, "no sessile run queued or committed to check"
    assert set(tags) <= set(report.SESSILE_TAGS), sorted(set(tags) - set(report.SESSILE_TAGS))


def test_lowest_particle_cell_names_liquid_in_the_wall(mods):
    rep = mods[0]
    dx = 2e-4
    assert rep.lowest_particle_cell({"lowest_height": 0.46 * dx, "dx": dx}) == "0.46"
    assert rep.lowest_particle_cell({"lowest_height": -6.86 * dx, "dx": dx}) == "-6.86 (liquid in the wall)"
    assert rep.lowest_particle_cell({"lowest_height": 0.62 * dx, "dx": dx, "in_wall": 3}) == "0.62; 3 particle(s) in the wall"


def test_window_fit_cell_flags_a_window_on_a_swing(mods):
    rep = mods[0]
    pt = {"theta": 136.0, "theta_error": 1.06}

    def cell(samples):
        trace = [{"step": 10, "theta_deg": [120.0]}] + [{"step": 11 + i, "theta_deg": [v]} for i, v in enumerate(samples)]
        return rep.window_fit_cell(pt, rep.trace_window_swings(trace, 10, 1)[0])  # step 10: the settling's end

    # _cpuV's window: 135.2 -> 137.1 -> 133.9 deg spans 3.2 deg, above WINDOW_SWING_DEG (3 deg)
    assert cell([135.2, 136.1, 137.1, 136.3, 133.9]) == "136.0 +- 1.1 (samples span 3.2: still moving)"
    assert cell([132.67, 132.72, 132.70]) == "136.0 +- 1.1"  # at rest
    assert cell([None, 150.0, 141.0]) == "136.0 +- 1.1 (samples span 9.0: still moving)"  # no angle
    assert cell([None, None]) == "136.0 +- 1.1"  # no sample had an angle
