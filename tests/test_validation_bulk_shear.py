"""The bulk shear run (validation/run_bulk_shear.py): its control, the liquid without pairwise forces, must follow
the square-wave Kolmogorov flow, so that an arrest of the liquid with them is the pairwise forces' doing."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import load_validation_script


@pytest.fixture(scope="module")
def bulk_module():
    return load_validation_script("run_bulk_shear")


def test_kolmogorov_flow_without_pairwise_forces(bulk_module, tmp_path):
    """h = 3 dx, L = 8 h, mu = 1 Pa s (a short start-up: 5 time constants are about 700 steps): the halves' mean
    speed ends within 5 % of f L^2 / (48 nu) and the profile within 10 % of the Newtonian one's largest speed
    (measured: 1.2 % and 1.2 %)."""
    assert bulk_module.main(["--no-pairwise", "--viscosity", "1", "--stress", "4", "--samples", "16",
                             "--out", str(tmp_path)]) == 0
    r = json.loads((tmp_path / "bulk_shear_cpu_hdx3.json").read_text())["runs"][0]
    assert r["ratio"] == pytest.approx(1.0, abs=0.05)
    assert abs(r["drift"]) < 0.05  # the start-up still closes in at 1 % per time constant
    u, un = np.asarray(r["profile"]), np.asarray(r["profile_newtonian"])
    assert np.max(np.abs(u - un)) < 0.1 * np.max(np.abs(un))


@pytest.mark.parametrize("bad", [["--stress", "0"], ["--stress", "nan"], ["--length", "2"], ["--viscosity", "-1"],
                                 ["--samples", "4"], ["--anneal-ms", "-1"], ["--anneal-mach", "0"],
                                 ["--quench-steps", "100"], ["--anneal-seed", "3"],
                                 ["--anneal-ms", "1", "--anneal-seed", "-1"]])
def test_bad_options_are_refused_before_any_run(bulk_module, bad, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        bulk_module.main([*bad, "--out", str(tmp_path)])
    assert e.value.code == 2
    assert bad[0] in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_lattice_order_tells_the_lattice_from_a_liquid(bulk_module):
    """1 on the lattice, wherever the lattice sits; about N^-1/2 for the same points scattered."""
    dx = 1e-4
    g = np.stack(np.meshgrid(*(np.arange(10) * dx,) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    assert bulk_module.lattice_order(g, dx) == pytest.approx(1.0, abs=1e-9)
    assert bulk_module.lattice_order(g + np.array([0.37, 0.11, 0.8]) * dx, dx) == pytest.approx(1.0, abs=1e-9)
    rng = np.random.default_rng(0)
    scattered = g + rng.uniform(0.0, dx, g.shape)
    assert bulk_module.lattice_order(scattered, dx) < 3.0 / np.sqrt(len(g))


def test_anneal_melts_the_lattice_and_each_half_is_driven_where_it_sits(bulk_module, tmp_path):
    """An anneal of 0.5 ms at 0.13 c (mu = 50 mPa s) leaves no lattice order (measured 0.013; 1 on the lattice) and
    mixes the halves (measured: 16 % of the lower half's particles then sit in the upper half). Driven by their
    types from the build, the halves would be smeared; the run sets each particle's type again from where it sits,
    so at the end (60 steps later) almost none of the lower half's particles is in the upper half."""
    assert bulk_module.main(["--stress", "133", "--samples", "8", "--time-constants", "0.02", "--anneal-ms", "0.5",
                             "--quench-steps", "100", "--out", str(tmp_path)]) == 0
    r = json.loads((tmp_path / "bulk_shear_cpu_hdx3.json").read_text())["runs"][0]
    assert r["anneal_steps"] > 0 and r["quench_steps"] == 100
    assert r["order_start"] < 0.1
    assert r["mixed_end"] < 0.03
