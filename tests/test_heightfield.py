"""Heightfield statistics, generators, file loading, fracture pairs and errors (warpsph.heightfield)."""

import math

import numpy as np
import pytest

from warpsph import heightfield as hf

DX = 1.0e-4  # grid spacing [m]
N = 256


def spectral_slope(surface, kmin, kmax):
    k, C = hf.radial_power_spectrum(surface)
    band = (k >= kmin) & (k <= kmax)
    return np.polyfit(np.log(k[band]), np.log(C[band]), 1)[0]


# -- Heightfield ---------------------------------------------------------------------------------


def test_bilinear_is_exact_on_a_plane_and_wraps_when_periodic():
    x = DX * np.arange(8)
    y = DX * np.arange(6)
    X, Y = np.meshgrid(x, y)
    s = hf.Heightfield(0.3 * X - 0.2 * Y + 1e-3, DX, DX, x0=0.0, y0=0.0)
    rng = np.random.default_rng(1)
    px = rng.uniform(0, 7 * DX, 100)
    py = rng.uniform(0, 5 * DX, 100)
    np.testing.assert_allclose(s.height_at(px, py), 0.3 * px - 0.2 * py + 1e-3, rtol=0, atol=1e-15)
    # Outside the grid a non-periodic surface keeps its edge value.
    assert s.height_at(-1.0, 0.0) == pytest.approx(s.values[0, 0])
    # A periodic surface repeats with period (nx dx, ny dy).
    p = hf.Heightfield(rng.normal(size=(6, 8)), DX, DX, periodic=True)
    np.testing.assert_allclose(p.height_at(px + 8 * DX, py - 6 * DX), p.height_at(px, py), atol=1e-12)
    assert p.height_at(3 * DX, 2 * DX) == pytest.approx(p.values[2, 3])


def test_values_are_a_read_only_copy():
    v = np.zeros((4, 5))
    s = hf.Heightfield(v, DX, DX)
    v[0, 0] = 1.0
    assert s.values[0, 0] == 0.0
    with pytest.raises(ValueError):
        s.values[0, 0] = 2.0


def test_rms_and_slope_of_a_sinusoid():
    lam, A = 32 * DX, 2e-4
    s = hf.sinusoid(N, 8, DX, amplitude=A, wavelength=lam)
    assert s.rms == pytest.approx(A / math.sqrt(2), rel=1e-6)
    gx, gy = s.slope()
    kx = 2 * math.pi / lam
    # Central differences of a sine: the exact derivative times sin(k dx) / (k dx).
    expected = A * kx * np.cos(kx * s.x) * math.sin(kx * DX) / (kx * DX)
    np.testing.assert_allclose(gx[3], expected, atol=1e-9)
    assert np.abs(gy).max() == 0.0
    assert s.max_slope == pytest.approx(A * kx * math.sin(kx * DX) / (kx * DX), rel=1e-6)


def test_area_ratio_of_a_plane_and_a_sinusoid():
    # An inclined plane: r = 1 / cos(angle) exactly (its differences are exact).
    assert hf.inclined_plane(11, 5, DX, angle=30.0).area_ratio == pytest.approx(1.0 / math.cos(math.radians(30.0)), rel=1e-12)
    assert hf.flat(6, 4, DX).area_ratio == 1.0
    # z = A sin(k x) with A k = 1: r = <sqrt(1 + (a cos(k x))^2)> with the grid's slope amplitude
    # a = A k sin(k dx) / (k dx), against a quadrature of the same integral on 2^16 points per wavelength
    # (about 1.21 for a = 1: the elliptic integral (2 / pi) sqrt(2) E(1/2)).
    lam = 32 * DX
    kx = 2 * math.pi / lam
    s = hf.sinusoid(N, 8, DX, amplitude=1.0 / kx, wavelength=lam)
    a = math.sin(kx * DX) / (kx * DX)
    phase = np.linspace(0.0, 2 * math.pi, 2**16, endpoint=False)
    expected = float(np.mean(np.sqrt(1.0 + (a * np.cos(phase)) ** 2)))
    assert s.area_ratio == pytest.approx(expected, rel=1e-9)
    assert 1.19 < expected < 1.22


# -- generators ----------------------------------------------------------------------------------


def test_flat_and_inclined_plane():
    assert hf.flat(4, 3, DX, height=2e-3).values.tolist() == [[2e-3] * 4] * 3
    s = hf.inclined_plane(11, 5, DX, angle=30.0)
    gx, gy = s.slope()
    np.testing.assert_allclose(gx, math.tan(math.radians(30.0)), rtol=1e-12)
    assert s.height_at(5 * DX, 2 * DX) == pytest.approx(0.0, abs=1e-15)  # centre height


def test_pillars_and_steps():
    s = hf.pillars(64, 64, DX, height=3e-4, width=8 * DX, pitch=16 * DX)
    # Area fraction (w / p)^2 on a grid: 9 of 16 grid points per pitch side lie within |u| <= w/2.
    assert np.mean(s.values > 0) == pytest.approx((9 / 16) ** 2)
    assert set(np.unique(s.values).tolist()) == {0.0, 3e-4}
    st = hf.steps(40, 4, DX, step_height=-1e-4, step_length=10 * DX)
    assert st.values[0].tolist() == [-1e-4 * (i // 10) for i in range(40)]


@pytest.mark.parametrize("rms", [1e-5, 3e-4])
def test_self_affine_rms_equals_target(rms):
    s = hf.self_affine(N, N, DX, rms=rms, hurst=0.75, seed=4, mean=1e-3)
    assert s.rms == pytest.approx(rms, rel=1e-12)
    assert s.mean == pytest.approx(1e-3, rel=1e-12)
    assert s.periodic


@pytest.mark.parametrize("hurst", [0.5, 0.75, 0.9])
def test_self_affine_power_spectrum_slope(hurst):
    L = N * DX
    kf = 2 * math.pi / L
    knyq = math.pi / DX
    s = hf.self_affine(N, N, DX, rms=1e-4, hurst=hurst, seed=11)
    slope = spectral_slope(s, 4 * kf, 0.5 * knyq)
    assert abs(slope - (-2.0 * (1.0 + hurst))) < 0.2, slope
    # With a roll-off the band below k_r is flat and the self-affine band keeps its slope.
    lr = L / 8
    r = hf.self_affine(N, N, DX, rms=1e-4, hurst=hurst, rolloff_length=lr, seed=11)
    kr = 2 * math.pi / lr
    assert abs(spectral_slope(r, 2 * kr, 0.5 * knyq) - (-2.0 * (1.0 + hurst))) < 0.2
    assert abs(spectral_slope(r, kf, 0.8 * kr)) < 0.5


def test_self_affine_cutoff_removes_short_wavelengths():
    s = hf.self_affine(N, N, DX, rms=1e-4, cutoff_length=16 * DX, seed=2)
    k, C = hf.radial_power_spectrum(s)
    kc = 2 * math.pi / (16 * DX)
    assert C[k > 1.05 * kc].max() < 1e-20 * C.max()


def test_same_seed_same_surface_other_seed_other_surface():
    a = hf.self_affine(64, 48, DX, rms=1e-4, seed=7)
    b = hf.self_affine(64, 48, DX, rms=1e-4, seed=7)
    c = hf.self_affine(64, 48, DX, rms=1e-4, seed=8)
    np.testing.assert_array_equal(a.values, b.values)
    assert np.corrcoef(a.values.ravel(), c.values.ravel())[0, 1] < 0.5


def test_load_npy_and_text(tmp_path):
    s = hf.self_affine(16, 12, DX, rms=1e-4, seed=3)
    s.save(tmp_path / "z.npy")
    s.save(tmp_path / "z.txt")
    np.savetxt(tmp_path / "z_um.csv", s.values * 1e6, delimiter=",")
    a = hf.load(tmp_path / "z.npy", spacing=DX)
    b = hf.load(tmp_path / "z.txt", spacing=(DX, 2 * DX), origin=(1e-3, 0.0))
    c = hf.load(tmp_path / "z_um.csv", spacing=DX, scale=1e-6)
    np.testing.assert_array_equal(a.values, s.values)
    np.testing.assert_allclose(b.values, s.values, rtol=1e-15)
    np.testing.assert_allclose(c.values, s.values, rtol=1e-12)
    assert (b.dy, b.x0) == (2 * DX, 1e-3)


# -- fractures -----------------------------------------------------------------------------------


def _band(values, dx, kmin, kmax):
    ny, nx = values.shape
    k = np.sqrt((2 * np.pi * np.fft.fftfreq(nx, dx))[None, :] ** 2 + (2 * np.pi * np.fft.fftfreq(ny, dx))[:, None] ** 2)
    F = np.fft.fft2(values - values.mean())
    F[(k < kmin) | (k > kmax)] = 0
    return np.real(np.fft.ifft2(F))


def test_fracture_pair_aperture_and_brown_correlation():
    lower = hf.self_affine(N, N, DX, rms=2e-4, hurst=0.8, seed=5)
    lam = N * DX / 8
    upper = hf.fracture_pair(lower, 5e-4, mismatch_length=lam, seed=6)
    ap = hf.aperture_field(lower, upper)
    assert ap.mean == pytest.approx(5e-4, rel=1e-12)
    km = 2 * math.pi / lam
    lo_l, lo_u = _band(lower.values, DX, 0, 0.9 * km), _band(upper.values, DX, 0, 0.9 * km)
    hi_l, hi_u = _band(lower.values, DX, 1.1 * km, 1e9), _band(upper.values, DX, 1.1 * km, 1e9)
    # Above the mismatch length the walls are one surface; below it they are independent.
    np.testing.assert_allclose(lo_u, lo_l, atol=1e-12 * lower.rms)
    assert abs(np.corrcoef(hi_l.ravel(), hi_u.ravel())[0, 1]) < 0.1
    # Same amplitude spectrum: the short-wavelength RMS of both walls agrees.
    assert hi_u.std() == pytest.approx(hi_l.std(), rel=1e-6)
    # Matched walls (no mismatch length): uniform aperture.
    same = hf.fracture_pair(lower, 5e-4)
    np.testing.assert_allclose(hf.aperture_field(lower, same).values, 5e-4, rtol=1e-12)
    # Reproducible for a seed.
    np.testing.assert_array_equal(hf.fracture_pair(lower, 5e-4, mismatch_length=lam, seed=6).values, upper.values)


# -- errors --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, text",
    [
        (lambda: hf.Heightfield(np.array([[0.0, np.nan], [0.0, 0.0]]), DX, DX), "nan"),
        (lambda: hf.Heightfield(np.array([[0.0, 0.0], [np.inf, 0.0]]), DX, DX), "inf"),
        (lambda: hf.Heightfield(np.zeros(5), DX, DX), "(5,)"),
        (lambda: hf.Heightfield(np.zeros((1, 5)), DX, DX), "(1, 5)"),
        (lambda: hf.Heightfield(np.zeros((3, 3)), 0.0, DX), "0.0"),
        (lambda: hf.Heightfield(np.zeros((3, 3)), DX, -1e-4), "-0.0001"),
        (lambda: hf.flat(4, 4, -1e-3), "-0.001"),
        (lambda: hf.flat(1, 4, DX), "nx = 1"),
        (lambda: hf.self_affine(8, 8, DX, rms=-1.0), "-1.0"),
        (lambda: hf.self_affine(8, 8, DX, rms=1e-4, hurst=1.5), "1.5"),
        (lambda: hf.sinusoid(10, 10, DX, amplitude=1e-4, wavelength=3 * DX), "0.0003"),
        (lambda: hf.fracture_pair(hf.flat(4, 4, DX), -1e-4), "-0.0001"),
        (lambda: hf.fracture_pair(hf.flat(4, 4, DX), 1e-4, mismatch_length=0.0), "mismatch_length = 0.0"),
        (lambda: hf.inclined_plane(4, 4, DX, angle=90.0), "90.0"),
    ],
)
def test_errors_name_the_value(make, text):
    with pytest.raises(ValueError) as e:
        make()
    assert text.lower() in str(e.value).lower()


def test_load_errors(tmp_path):
    np.save(tmp_path / "bad.npy", np.array([[0.0, np.nan], [1.0, 2.0]]))
    with pytest.raises(ValueError, match="nan"):
        hf.load(tmp_path / "bad.npy", spacing=DX)
    with pytest.raises(ValueError, match="does not exist"):
        hf.load(tmp_path / "missing.npy", spacing=DX)
    np.save(tmp_path / "z.npy", np.zeros((3, 3)))
    with pytest.raises(ValueError, match="0.0"):
        hf.load(tmp_path / "z.npy", spacing=0.0)
