"""The same 100 steps on CPU and CUDA give the same answers (issue 2: 1e-4 relative).

The GPU host has no CPU compiler for Warp kernels, so the CPU result is stored in
``tests/data/cpu_reference_droplet.npz`` (regenerate with ``python tests/test_cpu_cuda.py``).
On CPU the run must reproduce that file (a regression check); on CUDA it must agree within 1e-4.
"""

from pathlib import Path

import numpy as np
import pytest
import warp as wp

import warpsph as ws

from conftest import CPU_KERNELS, lattice_ball, lattice_box

DX = 1.0e-4
REFERENCE = Path(__file__).parent / "data" / "cpu_reference_droplet.npz"


def droplet_on_wall(centre=(12.0, 12.0, 6.0), **options):
    """A sessile droplet (R = 5 dx, h = 3 dx, centre in dx) on a periodic wall with tilted gravity, 50 relaxation
    steps; ``options`` go to Parameters (the reference run takes none)."""
    nx = ny = 24
    wall = lattice_box(nx, ny, 4, DX, origin=(0.0, 0.0, -4 * DX))
    drop = lattice_ball(5 * DX, DX, centre=tuple(c * DX for c in centre))
    s_ff = 5e-7
    p = ws.Parameters(
        dx=DX, h=3 * DX, sound_speed=100.0, types=(ws.FluidType(), ws.SolidType()),
        interaction=((s_ff, 0.6 * s_ff), (0.6 * s_ff, 0.0)), gravity=(2.0, 0.0, -9.81),
        domain=ws.Domain((0.0, 0.0, -4 * DX), (nx * DX, ny * DX, 20 * DX), (True, True, False)),
        ramp_steps=50,
        relax_steps=50,
        **options,
    )
    p = p.replace(sound_speed=p.min_sound_speed())
    ps = ws.ParticleSet()
    ps.add(drop, type=0)
    ps.add(wall, type=1)
    return p, ps


def run_100_steps(device):
    p, ps = droplet_on_wall()
    sim = ws.Simulation(p, ps, device=device)
    sim.run(steps=100)
    sn = sim.snapshot()
    fl = sn.types == 0
    return {
        "positions": sn.positions[fl],
        "velocities": sn.velocities[fl],
        "density": sn.density[fl],
        "time": np.array(sn.time),
    }


def _compare(run, ref):
    scale_x = 5 * DX
    vmax = np.abs(ref["velocities"]).max()
    return (
        np.abs(run["positions"] - ref["positions"]).max() / scale_x,
        np.abs(run["velocities"] - ref["velocities"]).max() / vmax,
        np.abs(run["density"] - ref["density"]).max() / 1000.0,
        abs(float(run["time"]) - float(ref["time"])) / float(ref["time"]),
    )


@pytest.mark.skipif(not CPU_KERNELS, reason="no CPU kernel compiler on this host")
def test_cpu_reproduces_reference():
    ref = np.load(REFERENCE)
    errs = _compare(run_100_steps("cpu"), ref)
    assert max(errs) < 1e-5, errs


@pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a CUDA device")
def test_cuda_agrees_with_cpu_reference():
    ref = np.load(REFERENCE)
    errs = _compare(run_100_steps("cuda"), ref)
    print("CUDA vs CPU after 100 steps (positions/R, velocities/max, density/rho0, time): "
          + ", ".join(f"{e:.2e}" for e in errs))
    # the run must have moved: a frozen state would agree trivially
    assert np.abs(ref["velocities"]).max() > 1e-3
    assert max(errs) < 1e-4, errs


if __name__ == "__main__":
    REFERENCE.parent.mkdir(exist_ok=True)
    np.savez(REFERENCE, **run_100_steps("cpu"))
    print("wrote", REFERENCE)
