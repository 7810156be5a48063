"""Every scene script in scenes/ builds with its defaults and runs a few steps on the device."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import warpsph

SCENES = sorted((Path(__file__).resolve().parent.parent / "scenes").glob("*.py"))

pytestmark = pytest.mark.skipif(not hasattr(warpsph, "Simulation"), reason="warpsph.Simulation does not exist yet")


def load(path: Path):
    spec = importlib.util.spec_from_file_location(f"scene_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_scene_is_found():
    assert {p.stem for p in SCENES} >= {
        "sessile_droplet",
        "sliding_droplet",
        "critical_droplet",
        "prewetted_wall",
        "film_flow",
        "rough_fracture",
        "fracture_aperture",
    }


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_scene_builds_and_steps(path, device):
    scene = load(path).build()
    assert scene.name == path.stem
    p = scene.params
    fluid = np.isin(scene.particles.types, p.fluid_type_ids)
    assert scene.info["fluid_volume_ul"] == pytest.approx(fluid.sum() * p.dx**3 * 1e9)
    for body in scene.info["bodies"]:
        if body["kind"] == "droplet":
            assert abs(body["volume_ul"] / body["volume_requested_ul"] - 1.0) < 0.02
    sim = warpsph.Simulation(p, scene.particles, device=device)
    assert sim.fluid_count == fluid.sum()
    sim.step(3)
    d = sim.diagnostics()
    reserve = scene.particles.types == warpsph.particles.RESERVE  # source particles not yet emitted
    assert d.step == 3 and fluid.sum() <= d.fluid_count <= fluid.sum() + reserve.sum()
    # Fluid and walls on one lattice without overlaps: no fluid particle is compressed above
    # the lattice density (an overlap would double a neighbour's weight).
    rho0 = p.types[p.fluid_type_ids[0]].density
    assert d.density_max < 1.02 * rho0
    assert np.isfinite(d.kinetic_energy) and np.isfinite(d.max_speed)
    snap = sim.snapshot()
    assert np.all(np.isfinite(snap.positions))
    # Walls are fixed.
    walls = np.isin(snap.types, p.solid_type_ids)
    assert walls.sum() == np.isin(scene.particles.types, p.solid_type_ids).sum()
    np.testing.assert_allclose(snap.positions[walls], scene.particles.positions[snap.ids[walls]], atol=1e-3 * p.dx)


def test_unknown_option_is_an_error():
    module = load(SCENES[0])
    with pytest.raises(ValueError, match="unknown option"):
        module.build(no_such_option=1)
    with pytest.raises(ValueError, match="resolution = -1"):
        module.build(-1)
