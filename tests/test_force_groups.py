"""Forces split by the neighbours' group and by term (Simulation.pair_forces_by_group): summed, they are the step's
force m (a - g); inside one group they cancel (every pair term is antisymmetric); solids and ungrouped particles take
no part."""

import numpy as np
import pytest

import warpsph as ws

from test_cpu_cuda import droplet_on_wall


def sliding_droplet(device, wall_pressure):
    """tests/test_cpu_cuda.py's droplet on a wall, lowered so that its lowest layer lies within dx of wall particles,
    after 100 steps (50 of them relaxation); with own-summation wall pressure also the wall repulsion, so that all
    four terms act."""
    p, ps = droplet_on_wall(centre=(12.5, 12.5, 4.6), wall_pressure=wall_pressure,
                            wall_repulsion=0.01 if wall_pressure is ws.WallPressure.SUMMATION else 0.0)
    sim = ws.Simulation(p, ps, device=device)
    sim.run(steps=100)
    return p, sim


@pytest.mark.parametrize("wall_pressure", [ws.WallPressure.MIRRORED, ws.WallPressure.SUMMATION])
def test_groups_sum_to_the_steps_force_and_cancel_inside_a_group(device, wall_pressure):
    p, sim = sliding_droplet(device, wall_pressure)
    sn = sim.snapshot()
    fluid = sn.types == 0
    z = sn.positions[:, 2]
    group = np.where(~fluid, 0, np.where(z > np.median(z[fluid]), 1, 2))  # wall, upper body, lower body
    f = sim.pair_forces_by_group(group)
    assert f.shape == (sn.types.size, 3, 4, 3)
    # every particle in a group: the rows are the step's force, m (a - g)
    m = p.type_mass(0)
    want = m * (sn.accelerations[fluid] - np.asarray(p.gravity))
    got = f[fluid].sum(axis=(1, 2))
    assert np.abs(got - want).max() < 1e-4 * np.abs(want).max()
    assert not f[~fluid].any()  # solids get none
    # Newton's third law: the upper body's forces on itself cancel, term by term, to round-off
    up = group == 1
    for k in range(3):
        inner = f[up, 1, k].sum(axis=0)
        assert np.abs(inner).max() < 1e-4 * np.abs(f[up, 1, k]).sum(axis=0).max(), (k, inner)
    # and what the upper body exerts on the lower is what the lower exerts on the upper, reversed
    low = group == 2
    assert np.allclose(f[up, 2].sum(axis=0), -f[low, 1].sum(axis=0), rtol=1e-4, atol=1e-6 * np.abs(want).max())
    # the wall acts through the pressure, viscous and pairwise terms, and pushes only with the repulsion option
    wall = f[fluid, 0]
    assert np.abs(wall[:, :3]).max() > 0.0
    assert (np.abs(wall[:, 3]).max() > 0.0) == (p.wall_repulsion > 0.0)
    assert not f[fluid, 1:, 3].any()  # no repulsion between fluid particles


def test_an_ungrouped_particle_neither_gets_nor_exerts_force(device):
    p, sim = sliding_droplet(device, ws.WallPressure.MIRRORED)
    sn = sim.snapshot()
    fluid = sn.types == 0
    whole = sim.pair_forces_by_group(np.where(fluid, 1, 0))
    out = np.where(fluid, 1, 0)
    lone = np.flatnonzero(fluid)[0]
    out[lone] = -1
    part = sim.pair_forces_by_group(out)
    assert not part[lone].any()
    # the others lose exactly that particle's pair forces on them: minus what they exerted on it
    others = fluid.copy()
    others[lone] = False
    lost = (whole[others, 1] - part[others, 1]).sum(axis=(0, 1))
    on_lone = whole[lone, 1].sum(axis=0)
    assert np.abs(on_lone).max() > 0.0
    assert np.allclose(lost, -on_lone, rtol=1e-4, atol=1e-4 * np.abs(on_lone).max())


def test_bad_groups_are_refused_by_name(device):
    _, sim = sliding_droplet(device, ws.WallPressure.MIRRORED)
    n = sim.snapshot().types.size
    with pytest.raises(ValueError, match="one per snapshot particle"):
        sim.pair_forces_by_group(np.zeros(n - 1, dtype=int))
    with pytest.raises(ValueError, match="one per snapshot particle"):
        sim.pair_forces_by_group(np.zeros(n))
    with pytest.raises(ValueError, match="no particle in a group"):
        sim.pair_forces_by_group(np.full(n, -1))
