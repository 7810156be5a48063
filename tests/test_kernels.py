"""The quintic kernel (model.md sec. 1) and the pair profile, checked against numbers."""

import math

import numpy as np
import pytest
import warp as wp

import warpsph as ws
from warpsph.kernels.forces import interaction_profile
from warpsph.kernels.quintic import quintic_dwdr, quintic_w
from warpsph.params import kernel_constant

from conftest import lattice_box


@wp.kernel
def _eval_kernel(r: wp.array[float], h: float, a: float, w: wp.array[float], dw: wp.array[float]):
    i = wp.tid()
    w[i] = quintic_w(r[i], h, a)
    dw[i] = quintic_dwdr(r[i], h, a)


def _eval(r, h, a, device):
    r_w = wp.array(np.asarray(r, dtype=np.float32), dtype=float, device=device)
    w = wp.zeros(len(r), dtype=float, device=device)
    dw = wp.zeros(len(r), dtype=float, device=device)
    wp.launch(_eval_kernel, dim=len(r), inputs=[r_w, h, a, w, dw], device=device)
    return w.numpy().astype(np.float64), dw.numpy().astype(np.float64)


def test_kernel_integrates_to_one(device):
    """4 pi int_0^h r^2 W dr = 1 with the exact constant, 1.0028 with the paper's."""
    h = 1.0
    r = (np.arange(20000) + 0.5) / 20000 * h
    for norm, expected in ((ws.KernelNormalisation.EXACT, 1.0), (ws.KernelNormalisation.PAPER, 1.0028)):
        w, _ = _eval(r, h, kernel_constant(h, norm), device)
        integral = float(np.sum(4.0 * np.pi * r * r * w) * (h / len(r)))
        assert integral == pytest.approx(expected, abs=2e-4)


def test_kernel_support_and_shape(device):
    h = 2.0
    w, dw = _eval([0.0, h * 0.999, h, 1.5 * h], h, kernel_constant(h), device)
    assert w[0] == pytest.approx(kernel_constant(h) * (3**5 - 6 * 2**5 + 15), rel=1e-6)
    assert w[2] == 0.0 and w[3] == 0.0 and dw[2] == 0.0 and dw[3] == 0.0
    assert 0.0 < w[1] < 1e-12 * 1e6


def test_gradient_matches_finite_differences(device):
    h = 1.0
    a = kernel_constant(h)
    r = np.linspace(0.02, 0.98, 97) * h
    eps = 1e-3 * h
    _, dw = _eval(r, h, a, device)
    wp_, _ = _eval(r + eps, h, a, device)
    wm, _ = _eval(r - eps, h, a, device)
    fd = (wp_ - wm) / (2 * eps)
    scale = np.abs(dw).max()
    assert np.abs(dw - fd).max() < 2e-3 * scale
    assert np.all(dw[:-1] < 0.0)


@pytest.mark.parametrize("h_ratio", [3.0, 4.0, 5.0])
@pytest.mark.parametrize("norm,expected", [("exact", 1.0), ("paper", 1.0028)])
def test_lattice_sum_of_w(device, h_ratio, norm, expected):
    """The engine's summation density on a cubic lattice: n dx^3 = 1 (exact) or 1.0028 (paper)."""
    dx = 1e-4
    k = int(math.ceil(h_ratio)) + 1
    side = 2 * k + 1
    x = lattice_box(side, side, side, dx)
    p = ws.Parameters(
        dx=dx, h=h_ratio * dx, sound_speed=1.0, types=(ws.FluidType(),), interaction=((0.0,),),
        gravity=(0, 0, 0), kernel_normalisation=norm,
    )
    ps = ws.ParticleSet()
    ps.add(x, type=0)
    sim = ws.Simulation(p, ps, device=device)
    snap = sim.snapshot()
    centre = np.argmin(np.linalg.norm(snap.positions - x.mean(axis=0), axis=1))
    assert snap.number_density[centre] * dx**3 == pytest.approx(expected, abs=1.5e-3)
    # n0 used for the mass is the same lattice sum, so the lattice starts at rho0 exactly
    assert snap.density[centre] == pytest.approx(1000.0, rel=1e-5)


@wp.kernel
def _eval_profile(r: wp.array[float], c: ws.kernels.SPHConstants, out: wp.array[float]):
    i = wp.tid()
    out[i] = interaction_profile(r[i], c)


@pytest.mark.parametrize("profile", ["cosine", "kernel_difference"])
def test_interaction_profile_sign(device, profile):
    """Repulsive below h/3, attractive between h/3 and h (both profiles), zero crossing at h/3."""
    dx = 1e-4
    p = ws.Parameters(dx=dx, h=4 * dx, sound_speed=1.0, types=(ws.FluidType(),), interaction=((0.0,),), profile=profile)
    solver = ws.solver.PairwiseForceSolver(p, ws.Domain((0, 0, 0), (1e-2, 1e-2, 1e-2)), 1, device)
    h = p.h
    r = np.array([0.1, 0.3, 1.0 / 3.0, 0.4, 0.66, 0.9]) * h
    rw = wp.array(r.astype(np.float32), dtype=float, device=device)
    out = wp.zeros(len(r), dtype=float, device=device)
    wp.launch(_eval_profile, dim=len(r), inputs=[rw, solver.constants, out], device=device)
    phi = out.numpy()
    assert phi[0] > 0 and phi[1] > 0
    assert abs(phi[2]) < 1e-4 * abs(phi[0])
    assert phi[3] < 0 and phi[4] < 0 and phi[5] < 0
    if profile == "cosine":
        np.testing.assert_allclose(phi, np.cos(1.5 * np.pi * r / h), atol=1e-6)
