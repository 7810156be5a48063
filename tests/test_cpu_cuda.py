"""The same 100 steps on CPU and CUDA give the same answers (issue 2: 1e-4 relative)."""

import numpy as np
import pytest
import warp as wp

import warpsph as ws

from conftest import lattice_ball, lattice_box

DX = 1.0e-4

pytestmark = pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a CUDA device")


def _droplet_on_wall():
    nx = ny = 24
    wall = lattice_box(nx, ny, 4, DX, origin=(0.0, 0.0, -4 * DX))
    drop = lattice_ball(5 * DX, DX, centre=(12 * DX, 12 * DX, 6 * DX))
    s_ff = 5e-7
    p = ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=100.0, types=(ws.FluidType(), ws.SolidType()),
        interaction=((s_ff, 0.6 * s_ff), (0.6 * s_ff, 0.0)), gravity=(2.0, 0.0, -9.81),
        domain=ws.Domain((0.0, 0.0, -4 * DX), (nx * DX, ny * DX, 20 * DX), (True, True, False)),
        ramp_steps=50,
    )
    p = p.replace(sound_speed=p.min_sound_speed())
    ps = ws.ParticleSet()
    ps.add(drop, type=0)
    ps.add(wall, type=1)
    return p, ps


def test_cpu_and_cuda_agree():
    p, ps = _droplet_on_wall()
    snaps = {}
    for dev in ("cpu", "cuda"):
        sim = ws.Simulation(p, ps, device=dev)
        sim.run(steps=100)
        snaps[dev] = sim.snapshot()
    a, b = snaps["cpu"], snaps["cuda"]
    np.testing.assert_array_equal(a.ids, b.ids)
    fl = a.types == 0
    scale_x = 5 * DX
    dx_err = np.abs(a.positions[fl] - b.positions[fl]).max() / scale_x
    vmax = np.abs(a.velocities[fl]).max()
    dv_err = np.abs(a.velocities[fl] - b.velocities[fl]).max() / vmax
    rho_err = np.abs(a.density[fl] - b.density[fl]).max() / 1000.0
    print(f"CPU vs CUDA after 100 steps: positions {dx_err:.2e} of R, velocities {dv_err:.2e} of max, density {rho_err:.2e}")
    assert dx_err < 1e-4
    assert dv_err < 1e-4
    assert rho_err < 1e-4
    assert a.time == pytest.approx(b.time, rel=1e-6)
