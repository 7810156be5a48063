"""The report's Laplace fit at constant temperature (validation/report_gpu.py): P = P0 + 2 sigma / R weighted by the
probe pressures' errors, with its chi^2 and the chance of a chi^2 that large."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from warpsph.calibration import CalibrationTable

TABLE = Path(__file__).resolve().parents[1] / "validation" / "data" / "laplace_thermal_cuda_hdx5_m0.02.json"


@pytest.mark.parametrize("dof, chi2_95", [(1, 3.841), (2, 5.991), (3, 7.815), (4, 9.488), (5, 11.070), (10, 18.307)])
def test_chi2_exceedance_gives_the_tabulated_95_percent_points(report, dof, chi2_95):
    assert report.chi2_exceedance(chi2_95, dof) == pytest.approx(0.05, abs=2e-4)


def test_chi2_exceedance_against_the_mean_and_the_exponential(report):
    assert report.chi2_exceedance(0.0, 3) == pytest.approx(1.0)
    # dof 2 is the exponential distribution of mean 2
    assert report.chi2_exceedance(4.0, 2) == pytest.approx(math.exp(-2.0), rel=1e-12)
    with pytest.raises(ValueError, match="degrees of freedom"):
        report.chi2_exceedance(1.0, 0)


def _group(report, pressure):
    """The committed h/dx 5 table with each probe pressure replaced by ``pressure(k, point)`` and its sigma = P R / 2
    with it (errors and radii kept, points in order of radius), and its points."""
    t = CalibrationTable.load(TABLE)
    pts = sorted(t.laplace, key=lambda p: p.radius_over_h)
    pts = [dataclasses.replace(p, pressure=float(q), sigma=float(q) * p.radius / 2.0)
           for k, p in enumerate(pts) for q in [pressure(k, p)]]
    return report.ThermalGroup(dataclasses.replace(t, laplace=pts)), pts


def test_the_fit_recovers_an_exact_laplace_law_with_zero_chi2(report):
    sigma, p0 = 0.23, 1.5
    g, pts = _group(report, lambda k, p: p0 + 2.0 * sigma / p.radius)
    f = g.fit()
    assert f.sigma == pytest.approx(sigma, rel=1e-9) and f.p0 == pytest.approx(p0, abs=1e-9)
    assert f.chi2 == pytest.approx(0.0, abs=1e-12) and f.dof == len(pts) - 2
    assert f.p_value == pytest.approx(1.0)


def test_the_fit_chi2_is_the_weighted_residual_sum_and_flags_too_small_errors(report):
    sigma, p0 = 0.23, 1.5
    # every point three errors off the law, alternating in sign: chi^2 near 9 per point, far above the dof
    g, pts = _group(report, lambda k, p: p0 + 2.0 * sigma / p.radius + 3.0 * (-1) ** k * p.pressure_error)
    shifted = [p.pressure for p in pts]
    f = g.fit()
    x = np.array([2.0 / p.radius for p in pts])
    e = np.array([p.pressure_error for p in pts])
    coef = np.polyfit(x, np.array(shifted), 1, w=1.0 / e)
    assert f.sigma == pytest.approx(coef[0], rel=1e-9) and f.p0 == pytest.approx(coef[1], rel=1e-6, abs=1e-9)
    assert f.chi2 == pytest.approx(float(np.sum(((np.array(shifted) - np.polyval(coef, x)) / e) ** 2)), rel=1e-9)
    assert f.p_value < f.SCATTER_P
    assert "the errors do not cover the scatter" in g.summary()


def test_the_coverage_flag_gives_the_fit_p_value_beside_the_pairwise_test(report):
    """Radii that disagree pairwise are flagged with their fit's chi^2 p-value (the test of all radii at once)."""
    sigma, p0 = 0.23, 1.5
    g, _ = _group(report, lambda k, p: p0 + 2.0 * sigma / p.radius + 3.0 * (-1) ** k * p.pressure_error)
    assert not g.consistent()
    text = report.ThermalSummary(groups=[g]).coverage(g.mach)
    assert f"R = 4-16 h (radii disagree; fit chi^2 p = {g.fit().p_value:.2g})" in text
    # an exact law with P0 = 0: P R / 2 is sigma at every radius
    exact, _ = _group(report, lambda k, p: 2.0 * sigma / p.radius)
    assert "disagree" not in report.ThermalSummary(groups=[exact]).coverage(exact.mach)
    # with P0 != 0 P R / 2 drifts with R, and the pairwise test flags what the fit (p = 1) takes up in P0
    offset, _ = _group(report, lambda k, p: 10.0 + 2.0 * sigma / p.radius)  # P R / 2 from 0.24 (4 h) to 0.27 (16 h)
    assert "(radii disagree; fit chi^2 p = 1)" in report.ThermalSummary(groups=[offset]).coverage(offset.mach)
