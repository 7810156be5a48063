"""The structure measure of validation/run_structure.py: on the lattice every nearest neighbour is at dx, no particle
has a neighbour closer than 0.75 dx and the liquid is one cluster; a liquid of pairs 0.4 dx apart on a lattice of
2 dx reads 0.4 dx, one close neighbour each, and falls apart at a 1.5 dx link but not at cluster_link (0.6 h)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import load_validation_script

from warpsph.params import Domain, FluidType, Parameters, SolidType
from warpsph.particles import Snapshot

DX = 1.0e-4


@pytest.fixture(scope="module")
def structure_module():
    return load_validation_script("run_structure")


def _snapshot(x, params):
    n = len(x)
    return Snapshot(time=0.0, step=0, dt=0.0, positions=x, velocities=np.zeros((n, 3)), types=np.zeros(n, np.int32),
                    ids=np.arange(n), density=np.zeros(n), pressure=np.zeros(n),
                    number_density=np.full(n, params.number_density0), relaxing=False)


def _params(periods: int, spacing: float) -> Parameters:
    L = periods * spacing
    return Parameters(dx=DX, h=4.0 * DX, sound_speed=200.0, types=(FluidType(), SolidType()),
                      interaction=((1e-6, 0.0), (0.0, 0.0)), domain=Domain((0.0,) * 3, (L,) * 3, (True,) * 3))


def test_structure_of_the_lattice_and_of_pairs(structure_module):
    p = _params(8, 2 * DX)
    g = np.stack(np.meshgrid(*(np.arange(16) * DX,) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    s = structure_module.structure(_snapshot(g, p), p)
    assert s["nn_percentiles_dx"] == pytest.approx([1.0, 1.0, 1.0])
    assert s["partners_histogram"] == [len(g)]
    assert s["clusters"]["1.5"] == [len(g)] and s["clusters_at_cluster_link"] == [len(g)]
    assert s["lattice_order"] == pytest.approx(1.0)
    # pairs 0.4 dx apart on a 2 dx lattice: gaps of 1.6 dx between pairs along x, 2 dx across
    sites = np.stack(np.meshgrid(*(np.arange(8) * 2 * DX,) * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    pairs = np.vstack([sites, sites + [0.4 * DX, 0.0, 0.0]])
    s = structure_module.structure(_snapshot(pairs, p), p)
    assert s["nn_percentiles_dx"] == pytest.approx([0.4, 0.4, 0.4])
    assert s["partners_histogram"] == [0, len(pairs)]
    assert s["clusters"]["1.5"] == [2] * 3  # every pair on its own
    assert s["clusters"]["2.5"] == [len(pairs)]  # 2 dx across, 1.6 dx along x: joined at 2.5 dx
    assert s["clusters_at_cluster_link"] == [len(pairs)]


@pytest.mark.parametrize("bad", [["--h-over-dx", "0"], ["--t-end", "-1"], ["--jitter", "1"], ["--hot-steps", "-1"],
                                 ["--samples", "0"], ["--cell", "2"], ["--h-over-dx", "3", "--cell", "3"]])
def test_bad_options_are_refused_before_any_run(structure_module, bad, tmp_path, capsys):
    args = ["--case", "bulk", "--h-over-dx", "4", *bad, "--out", str(tmp_path)]
    with pytest.raises(SystemExit) as e:
        structure_module.main(args)
    assert e.value.code == 2
    assert bad[0] in capsys.readouterr().err
    assert not any(tmp_path.iterdir())
