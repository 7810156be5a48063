"""The planar stand-off run (validation/run_planar_standoff.py): what it measures of a slab's lowest layer, and its
refusal of bad options before any run."""

from __future__ import annotations

import json
from pathlib import Path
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


@pytest.fixture()
def report(monkeypatch, tmp_path):
    import importlib
    import sys

    validation = Path(__file__).resolve().parents[1] / "validation"
    sys.path.insert(0, str(validation))
    try:
        mod = importlib.import_module("report_gpu")
    finally:
        sys.path.remove(str(validation))
    monkeypatch.setattr(mod, "DATA", tmp_path)
    return mod


def _ringing_file(path, ratio, lowest_dx, *, dx=2e-4, h_over_dx=4.0, radius_dx=10.0, theta=90.0):
    point = {"ratio": ratio, "theta": theta, "lowest_height": lowest_dx * dx, "dx": dx, "in_wall": 0,
             "equivalent_radius": radius_dx * dx}
    path.write_text(json.dumps({"ratio": ratio, "h_over_dx": h_over_dx, "viscosity": 0.02, "wall_repulsion": 0.01,
                                "radius_dx": radius_dx, "dx_m": dx, "points": [point]}))


def test_report_compares_slabs_with_droplets_of_the_same_settings_only(report, tmp_path):
    """Of three traced droplets only the one at the slab's ratio, h/dx, viscosity and wall repulsion is taken; its
    Laplace pressure in sigma / dx is 2 dx / R_cap, R_cap = 2^(1/3) R for a hemisphere of the volume of a sphere of
    radius R."""
    _ringing_file(tmp_path / "sessile_ringing_a.json", 0.25, 0.4)
    _ringing_file(tmp_path / "sessile_ringing_b.json", 0.3, 0.3)
    _ringing_file(tmp_path / "sessile_ringing_c.json", 0.25, 0.5, h_over_dx=5.0)
    got = report.droplet_lowest_heights(0.25, 4.0, 0.02, 0.01)
    assert len(got) == 1
    name, radius, dx, lowest, pressure = got[0]
    assert (name, radius, dx) == ("sessile_ringing_a.json", 10.0, 2e-4)
    assert lowest == pytest.approx(0.4)
    assert pressure == pytest.approx(2.0 / (10.0 * 2.0 ** (1.0 / 3.0)), rel=1e-9)


def test_droplet_base_table_finds_the_contact_radius_and_the_rim(report):
    """Rings of 1 dx with cover 1, 1, 1, 0.2: the contact radius is 3 dx, the rim ring the third, the centre the
    first (r < a / 2); the slab beside it is the one at the droplet's dx, one at another dx only where none is,
    never one of another wall repulsion, settling or anneal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dx = 2e-4
    d = {"dx_m": dx, "h_over_dx": 4.0, "settle_ms": 10.0, "window_ms": 5.0, "wall_repulsion": 0.01, "anneal_ms": 14.0,
         "points": [{"ratio": 0.25, "lowest_height_m": 0.38 * dx, "wall_s": 1.0,
                     "droplet": {"radius_dx": 10.0, "start_deg": 130.0, "r_edges_m": [0.0, dx, 2 * dx, 3 * dx, 4 * dx],
                                 "lowest_m": [0.45 * dx, 0.4 * dx, 0.6 * dx, 1.2 * dx],
                                 "layer_mean_m": [0.55 * dx, 0.6 * dx, 0.8 * dx, 1.4 * dx],
                                 "cover": [1.0, 1.0, 1.0, 0.2], "lowest_r_m": [1.5 * dx, 1.5 * dx]}}]}
    K, P = report.SlabKey, report.SlabPoint
    other = {K(4.0, 0.25, 1e-4, 0.01, 10.0, 14.0): [P(0.0, 0.70, 0.66, 0.0)],
             K(5.0, 0.25, dx, 0.01, 10.0, 14.0): [P(0.0, 0.85, 0.75, 0.0)],
             K(4.0, 0.25, dx, 0.0, 10.0, 14.0): [P(0.0, 0.71, 0.64, 0.0)],
             K(4.0, 0.25, dx, 0.01, 30.0, 14.0): [P(0.0, 0.72, 0.65, 0.0)],
             K(4.0, 0.25, dx, 0.01, 10.0, 0.0): [P(0.0, 0.60, 0.51, 0.0)]}

    def row_with(slabs):
        rows: list[str] = []
        fig, ax = plt.subplots()
        report.droplet_base_table(rows.append, [(Path("planar_standoff_x.json"), d)], slabs, ax, {4.0: "C0"})
        plt.close(fig)
        return [r for r in rows if r.startswith("| planar_standoff_x.json")][0].split(" | ")

    row = row_with({K(4.0, 0.25, dx, 0.01, 10.0, 14.0): [P(0.0, 0.74, 0.67, 0.0), P(0.2, 0.61, 0.49, 0.1)], **other})
    assert row[6:12] == ["3", "0.38 at 0.50", "0.550", "0.800", "0.60", "0.740"]
    assert row_with(other)[11] == "0.700 (other dx)"
    # at the droplet's dx, only slabs of another wall repulsion, settling or anneal: none to set beside it
    assert row_with({k: v for k, v in other.items() if k.dx == dx})[11] == "-"
