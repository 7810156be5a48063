"""Inflow sources (issue 3 item 3): emitted volume follows the requested rate; no reallocation."""

import numpy as np
import pytest

import warpsph as ws
from warpsph import heightfield
from warpsph.scene import SceneBuilder, lattice_domain, wall_depth, water_parameters

DX = 1e-4


def _scene(rate_ul_s=2.0, duration=2e-3):
    dom = lattice_domain(DX, (0.0, 0.0, -1.0e-3), (1.6e-3, 1.2e-3, 2.0e-3), periodic=(True, True, False))
    p = water_parameters(DX, h_over_dx=3.0, contact_angles=30.0, domain=dom, relax_steps=0, ramp_steps=50)
    b = SceneBuilder(p)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, DX, periodic=True), depth=wall_depth(p))
    src = b.add_source((0.6e-3, 0.4e-3, 1.2e-3), (1.0e-3, 0.8e-3, 1.29e-3), rate_ul_s=rate_ul_s, duration=duration)
    return b.build("source", t_end=duration), src


def test_source_emits_at_the_requested_rate(device):
    scene, src = _scene()
    sim = ws.Simulation(scene.params, scene.particles, device=device)
    n0 = sim.diagnostics().fluid_count
    assert n0 == 0  # only the source brings fluid
    counts = []
    for t in (5e-4, 1e-3):
        sim.run(t_end=t)
        counts.append((sim.time, sim.diagnostics().fluid_count))
    sites = len(src.sites)
    for t, n in counts:
        expected_layers = int(np.floor(t / src.period)) + 1
        assert n == min(sites * expected_layers, src.capacity), (t, n)
    # volume rate: particles per time times dx^3 equals the request within one layer
    (t1, n1), (t2, n2) = counts
    q = (n2 - n1) * DX**3 / (t2 - t1)
    assert q == pytest.approx(2.0e-9, rel=sites / max(n2 - n1, 1) + 1e-9)
    snap = sim.snapshot()
    fl = snap.types == 0
    assert len(snap.types) == fl.sum() + (scene.particles.types == 1).sum()  # reserves not output
    assert np.all(snap.positions[fl, 2] > 0.0)
    assert np.all(np.isfinite(snap.velocities))


def test_source_refuses_supersonic_inflow():
    dom = lattice_domain(DX, (0.0, 0.0, -1.0e-3), (1.6e-3, 1.2e-3, 2.0e-3), periodic=(True, True, False))
    b = SceneBuilder(water_parameters(DX, h_over_dx=3.0, domain=dom))
    with pytest.raises(ValueError, match="c/10"):
        b.add_source((0.6e-3, 0.4e-3, 1.2e-3), (0.69e-3, 0.49e-3, 1.29e-3), rate_ul_s=1e4, duration=1e-3)


def test_emitted_particles_see_their_neighbours_in_the_step_they_appear(device):
    """An emission forces a Verlet-list rebuild: with a skin, the number density of the particles
    of a new layer in the step it appears matches skin 0 (a fresh list every step), and so does
    the state after many emissions."""
    scene, _ = _scene(duration=1e-3)
    sims = [ws.Simulation(scene.params.replace(neighbour_skin=skin), scene.particles, device=device) for skin in (0.0, 0.1)]
    layers = 0
    counts = [0, 0]
    for _ in range(400):
        for k, sim in enumerate(sims):
            sim.step(1)
            counts[k] = sim.diagnostics().fluid_count
        assert counts[0] == counts[1]
        if counts[0] > 0 and counts[0] != layers:  # a layer appeared in this step
            layers = counts[0]
            na, nb = (s.snapshot() for s in sims)
            fa, fb = na.types == 0, nb.types == 0
            np.testing.assert_allclose(nb.number_density[fb], na.number_density[fa], rtol=1e-4)
    assert layers > 0
