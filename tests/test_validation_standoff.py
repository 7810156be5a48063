"""The planar stand-off run (validation/run_planar_standoff.py): what it measures of a slab's lowest layer, and its
refusal of bad options before any run."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import load_validation_script

from warpsph.scene import water_parameters


@pytest.fixture(scope="module")
def standoff():
    return load_validation_script("run_planar_standoff")


def test_layer_row_measures_heights_above_the_wall_plane(standoff):
    """Wall top at z = -dx/2 puts the plane at z = 0; fluid at 0.3, 0.5, 0.7, 1.5 dx and one seeped particle at -0.2 dx:
    lowest 0.3 dx, lowest layer of two columns (0.3, 0.5) mean 0.4 dx, spread 0.1 dx, one particle in the wall."""
    dx = 1e-4
    params = water_parameters(dx, h_over_dx=3.0, gravity=0.0)
    z = np.array([-1.5, -0.5, 0.3, 0.5, 0.7, 1.5, -0.2]) * dx
    snap = SimpleNamespace(positions=np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1),
                           types=np.array([1, 1, 0, 0, 0, 0, 0]))
    low, mean, std, inside = standoff.layer_row(snap, params, columns=2)
    assert low == pytest.approx(0.3 * dx)
    assert mean == pytest.approx(0.4 * dx)
    assert std == pytest.approx(0.1 * dx)
    assert inside == 1


@pytest.mark.parametrize("bad", [["--ratios", "-0.1"], ["--ratios", "nan"], ["--side-h", "2"], ["--thickness-h", "1"],
                                 ["--samples", "0"], ["--anneal-ms", "-1"], ["--anneal-mach", "0"], ["--dx", "0"], ["--gravity", "-1"]])
def test_bad_options_are_refused_before_any_run(standoff, bad, tmp_path, capsys):
    args = ["--ratios", "0.3", *bad] if bad[0] != "--ratios" else bad
    with pytest.raises(SystemExit) as e:
        standoff.main([*args, "--out", str(tmp_path / "out")])
    assert e.value.code == 2
    assert bad[0] in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_a_wetting_wall_holds_the_slab_closer_than_a_non_wetting_one(standoff):
    """h = 3 dx, a 4 h x 4 h x 2.5 h slab, 2 ms of anneal and 3 ms of settling at 20 mPa s: the lowest layer of liquid
    on a wall of s_fs / s_ff = 1 rests lower than on one of 0.2 (the fluid-solid attraction pulls the liquid in
    against the wall repulsion), and neither lets liquid into the wall (measured: 0.48 and 0.70 dx, spreads 0.12 and
    0.05 dx)."""
    dx = 2e-4
    kw = dict(device="cpu", dx=dx, h_over_dx=3.0, side_h=4.0, thickness_h=2.5, viscosity=0.02, wall_repulsion=0.01,
              anneal_ms=2.0, anneal_mach=0.13, settle_ms=3.0, window_ms=1.0, samples=2, trace_ms=1.0)
    wet, dry = (standoff.measure_slab(q, **kw) for q in (1.0, 0.2))
    assert wet["in_wall"] == 0 and dry["in_wall"] == 0
    assert wet["layer_mean_m"] < dry["layer_mean_m"] - 0.05 * dx
