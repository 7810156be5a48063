"""Heightfields z(x, y) for fracture walls (model.md sec. 6).

A :class:`Heightfield` is a surface height on a regular grid, in metres. Generators give the
surfaces the model needs: flat and inclined planes, deterministic roughness (sinusoids,
pillars, steps), self-affine rough surfaces by Fourier filtering, surfaces loaded from files,
and the upper wall of a two-wall fracture correlated with the lower one above a mismatch
length (Brown 1995). Everything here is numpy on the host; :mod:`warpsph.scene` turns
heightfields into wall particles.

Grid convention: ``values[j, i]`` is the height at ``x = x0 + i dx``, ``y = y0 + j dy``
(shape [ny, nx], y first as in numpy images). A periodic heightfield repeats with period
``(nx dx, ny dy)``; a non-periodic one is extended beyond its last row and column by the
edge values.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Heightfield",
    "flat",
    "inclined_plane",
    "sinusoid",
    "pillars",
    "steps",
    "self_affine",
    "load",
    "fracture_pair",
    "aperture_field",
    "radial_power_spectrum",
]


def _positive(name: str, value, unit: str = "m") -> float:
    try:
        v = float(value)
        ok = math.isfinite(v) and v > 0.0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number > 0")
    return v


def _finite(name: str, value, unit: str = "m") -> float:
    try:
        v = float(value)
        ok = math.isfinite(v)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"{name} = {value!r} {unit}; it must be a finite number")
    return v


def _count(name: str, value, minimum: int = 2) -> int:
    if isinstance(value, bool) or int(value) != value or value < minimum:
        raise ValueError(f"{name} = {value!r}; it must be an integer >= {minimum}")
    return int(value)


def _spacing(spacing) -> tuple[float, float]:
    if np.ndim(spacing) == 0:
        d = _positive("spacing", spacing)
        return d, d
    s = tuple(spacing)
    if len(s) != 2:
        raise ValueError(f"spacing = {spacing!r}; give one number or two (dx, dy) in metres, each > 0")
    return _positive("spacing dx", s[0]), _positive("spacing dy", s[1])


@dataclass(frozen=True, eq=False)
class Heightfield:
    """Surface height z(x, y) [m] on a regular grid.

    Attributes:
        values: Heights [m], shape [ny, nx] with nx, ny >= 2; stored as a read-only float64 copy.
        dx: Grid spacing along x [m], > 0.
        dy: Grid spacing along y [m], > 0.
        x0: x of column 0 [m].
        y0: y of row 0 [m].
        periodic: Whether the surface repeats with period (nx dx, ny dy); otherwise it is
            extended beyond the grid by its edge values.
    """

    values: np.ndarray
    dx: float
    dy: float
    x0: float = 0.0
    y0: float = 0.0
    periodic: bool = False

    def __post_init__(self):
        try:
            v = np.array(self.values, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"Heightfield values of type {type(self.values).__name__} are not numbers") from None
        if v.ndim != 2 or v.shape[0] < 2 or v.shape[1] < 2:
            raise ValueError(
                f"Heightfield values have shape {v.shape}; they must be a 2-D grid [ny, nx] with nx, ny >= 2"
            )
        bad = ~np.isfinite(v)
        if bad.any():
            j, i = (int(a) for a in np.argwhere(bad)[0])
            raise ValueError(
                f"Heightfield values[{j}, {i}] = {v[j, i]!r} ({int(bad.sum())} non-finite of {v.size}); "
                "heights must be finite numbers in metres (fill or crop missing data first)"
            )
        v.setflags(write=False)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "dx", _positive("Heightfield dx (grid spacing)", self.dx))
        object.__setattr__(self, "dy", _positive("Heightfield dy (grid spacing)", self.dy))
        object.__setattr__(self, "x0", _finite("Heightfield x0", self.x0))
        object.__setattr__(self, "y0", _finite("Heightfield y0", self.y0))
        object.__setattr__(self, "periodic", bool(self.periodic))

    # -- grid -----------------------------------------------------------------------------------

    @property
    def nx(self) -> int:
        return self.values.shape[1]

    @property
    def ny(self) -> int:
        return self.values.shape[0]

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx)."""
        return self.values.shape

    @property
    def x(self) -> np.ndarray:
        """[nx] x of the grid columns [m]."""
        return self.x0 + self.dx * np.arange(self.nx)

    @property
    def y(self) -> np.ndarray:
        """[ny] y of the grid rows [m]."""
        return self.y0 + self.dy * np.arange(self.ny)

    @property
    def size(self) -> tuple[float, float]:
        """Extent (Lx, Ly) [m]: the period (nx dx, ny dy) if periodic, else ((nx-1) dx, (ny-1) dy)."""
        if self.periodic:
            return self.nx * self.dx, self.ny * self.dy
        return (self.nx - 1) * self.dx, (self.ny - 1) * self.dy

    # -- sampling -------------------------------------------------------------------------------

    def height_at(self, x, y) -> np.ndarray:
        """Bilinear height z(x, y) [m]; x, y [m] broadcast against each other (any shape).

        Periodic surfaces wrap; others are extended by their edge values beyond the grid.
        """
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        x, y = np.broadcast_arrays(x, y)
        fx = (x - self.x0) / self.dx
        fy = (y - self.y0) / self.dy
        nx, ny = self.nx, self.ny
        if self.periodic:
            fx = np.mod(fx, nx)
            fy = np.mod(fy, ny)
            i0 = np.minimum(np.floor(fx).astype(np.int64), nx - 1)
            j0 = np.minimum(np.floor(fy).astype(np.int64), ny - 1)
            i1 = (i0 + 1) % nx
            j1 = (j0 + 1) % ny
        else:
            fx = np.clip(fx, 0.0, nx - 1.0)
            fy = np.clip(fy, 0.0, ny - 1.0)
            i0 = np.minimum(np.floor(fx).astype(np.int64), nx - 2)
            j0 = np.minimum(np.floor(fy).astype(np.int64), ny - 2)
            i1 = i0 + 1
            j1 = j0 + 1
        tx = fx - i0
        ty = fy - j0
        v = self.values
        return (
            (1.0 - ty) * ((1.0 - tx) * v[j0, i0] + tx * v[j0, i1])
            + ty * ((1.0 - tx) * v[j1, i0] + tx * v[j1, i1])
        )

    # -- statistics -----------------------------------------------------------------------------

    @property
    def mean(self) -> float:
        """Mean height [m]."""
        return float(self.values.mean())

    @property
    def min(self) -> float:
        return float(self.values.min())

    @property
    def max(self) -> float:
        return float(self.values.max())

    @property
    def rms(self) -> float:
        """RMS roughness amplitude sqrt(<(z - <z>)^2>) [m]."""
        return float(np.sqrt(np.mean((self.values - self.values.mean()) ** 2)))

    def slope(self) -> tuple[np.ndarray, np.ndarray]:
        """Gradient (dz/dx, dz/dy), each [ny, nx] (dimensionless), by central differences.

        Periodic surfaces wrap; others use one-sided differences on the edges.
        """
        v = self.values
        if self.periodic:
            gx = (np.roll(v, -1, axis=1) - np.roll(v, 1, axis=1)) / (2.0 * self.dx)
            gy = (np.roll(v, -1, axis=0) - np.roll(v, 1, axis=0)) / (2.0 * self.dy)
            return gx, gy
        gy, gx = np.gradient(v, self.dy, self.dx)
        return gx, gy

    @property
    def rms_slope(self) -> float:
        """RMS of |grad z| (dimensionless)."""
        gx, gy = self.slope()
        return float(np.sqrt(np.mean(gx * gx + gy * gy)))

    @property
    def area_ratio(self) -> float:
        """Wenzel's roughness ratio r = <sqrt(1 + |grad z|^2)>: true over projected area (dimensionless, >= 1).

        Wenzel's law cos(theta_w) = r cos(theta_Y) gives the apparent contact angle of a liquid that fills
        the roughness; r is taken on this grid (central differences, :meth:`slope`), so features finer
        than the grid are not in it.
        """
        gx, gy = self.slope()
        return float(np.mean(np.sqrt(1.0 + gx * gx + gy * gy)))

    @property
    def max_slope(self) -> float:
        """Largest |grad z| on the grid (dimensionless)."""
        gx, gy = self.slope()
        return float(np.sqrt(np.max(gx * gx + gy * gy)))

    # -- derived surfaces -----------------------------------------------------------------------

    def with_values(self, values) -> "Heightfield":
        """The same grid with other heights [m], shape [ny, nx]."""
        values = np.asarray(values, dtype=np.float64)
        if values.shape != self.shape:
            raise ValueError(f"values have shape {values.shape}; this grid has shape {self.shape} (ny, nx)")
        return Heightfield(values, self.dx, self.dy, self.x0, self.y0, self.periodic)

    def shifted(self, dz: float) -> "Heightfield":
        """The surface moved up by dz [m]."""
        return self.with_values(self.values + _finite("dz", dz))

    def scaled(self, factor: float) -> "Heightfield":
        """Heights about the mean multiplied by ``factor`` (RMS amplitude times factor)."""
        m = self.values.mean()
        return self.with_values(m + (self.values - m) * _finite("factor", factor, ""))

    def save(self, path: str | os.PathLike) -> None:
        """Write the heights [m]: ``.npy`` binary, anything else as a plain-text grid (rows = y).

        The grid spacing and origin are not stored; pass them again to :func:`load`.
        """
        path = os.fspath(path)
        if path.endswith(".npy"):
            np.save(path, self.values)
        else:
            np.savetxt(path, self.values, header=f"heights [m], shape (ny, nx) = {self.shape}, "
                       f"dx = {self.dx!r} m, dy = {self.dy!r} m")

    def __repr__(self) -> str:
        return (
            f"Heightfield(shape={self.shape}, dx={self.dx:.4g} m, dy={self.dy:.4g} m, "
            f"origin=({self.x0:.4g}, {self.y0:.4g}) m, periodic={self.periodic}, "
            f"z in [{self.min:.4g}, {self.max:.4g}] m, rms={self.rms:.4g} m)"
        )


# -- generators ---------------------------------------------------------------------------------


def _grid(nx, ny, spacing, origin):
    nx = _count("nx", nx)
    ny = _count("ny", ny)
    dx, dy = _spacing(spacing)
    try:
        ox, oy = (float(o) for o in origin)
    except (TypeError, ValueError):
        raise ValueError(f"origin = {origin!r}; give two numbers (x0, y0) in metres") from None
    x = ox + dx * np.arange(nx)
    y = oy + dy * np.arange(ny)
    X, Y = np.meshgrid(x, y)  # [ny, nx]
    return nx, ny, dx, dy, ox, oy, X, Y


def flat(nx: int, ny: int, spacing, *, height: float = 0.0, origin=(0.0, 0.0), periodic: bool = False) -> Heightfield:
    """A flat surface z = ``height`` [m] on an nx x ny grid of ``spacing`` [m] (one or (dx, dy))."""
    nx, ny, dx, dy, ox, oy, X, _ = _grid(nx, ny, spacing, origin)
    return Heightfield(np.full(X.shape, _finite("height", height)), dx, dy, ox, oy, periodic)


def inclined_plane(
    nx: int,
    ny: int,
    spacing,
    *,
    angle: float,
    angle_y: float = 0.0,
    height: float = 0.0,
    origin=(0.0, 0.0),
) -> Heightfield:
    """A plane rising at ``angle`` degrees along +x (and ``angle_y`` along +y), z = ``height`` at
    the grid centre.

    Scenes usually incline by rotating gravity instead (walls stay axis-aligned, the lattice fits
    the wall exactly); this is for a tilted wall in an untilted frame. Angles in (-90, 90) degrees.
    """
    nx, ny, dx, dy, ox, oy, X, Y = _grid(nx, ny, spacing, origin)
    for name, a in (("angle", angle), ("angle_y", angle_y)):
        if not (math.isfinite(a) and -90.0 < a < 90.0):
            raise ValueError(f"{name} = {a!r} degrees; it must be in (-90, 90)")
    xc = ox + 0.5 * (nx - 1) * dx
    yc = oy + 0.5 * (ny - 1) * dy
    z = _finite("height", height) + math.tan(math.radians(angle)) * (X - xc) + math.tan(math.radians(angle_y)) * (Y - yc)
    return Heightfield(z, dx, dy, ox, oy, False)


def _check_period(name: str, length: float, wavelength: float):
    ratio = length / wavelength
    if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
        raise ValueError(
            f"{name} = {wavelength!r} m does not divide the periodic grid length {length!r} m "
            f"(ratio {ratio:.6g}); choose a wavelength L/n or pass periodic=False"
        )


def sinusoid(
    nx: int,
    ny: int,
    spacing,
    *,
    amplitude: float,
    wavelength: float | tuple[float | None, float | None],
    phase: float | tuple[float, float] = 0.0,
    mean: float = 0.0,
    origin=(0.0, 0.0),
    periodic: bool = True,
) -> Heightfield:
    """Sinusoidal roughness z = mean + A sin(2 pi x / lx + px) [sin(2 pi y / ly + py)].

    Args:
        amplitude: A [m] (>= 0): the peak height above the mean.
        wavelength: lx [m], or (lx, ly) with ``None`` for an axis without variation (a
            corrugation); (lx, ly) both given is an egg-crate surface.
        phase: Phase(s) [rad].
        periodic: Treat the grid as one period of the surface; then nx dx must be a multiple of
            lx (and ny dy of ly).
    """
    nx, ny, dx, dy, ox, oy, X, Y = _grid(nx, ny, spacing, origin)
    a = _finite("amplitude", amplitude)
    if a < 0:
        raise ValueError(f"amplitude = {amplitude!r} m; it must be >= 0")
    lx, ly = (wavelength, None) if np.ndim(wavelength) == 0 else tuple(wavelength)
    px, py = (phase, 0.0) if np.ndim(phase) == 0 else tuple(phase)
    if lx is None and ly is None:
        raise ValueError("wavelength = (None, None); give a wavelength along x, y or both")
    z = np.full(X.shape, a)
    if lx is not None:
        lx = _positive("wavelength lx", lx)
        if periodic:
            _check_period("wavelength lx", nx * dx, lx)
        z = z * np.sin(2.0 * math.pi * (X - ox) / lx + px)
    if ly is not None:
        ly = _positive("wavelength ly", ly)
        if periodic:
            _check_period("wavelength ly", ny * dy, ly)
        z = z * np.sin(2.0 * math.pi * (Y - oy) / ly + py)
    return Heightfield(_finite("mean", mean) + z, dx, dy, ox, oy, periodic)


def pillars(
    nx: int,
    ny: int,
    spacing,
    *,
    height: float,
    width: float,
    pitch: float | tuple[float, float],
    base: float = 0.0,
    round: bool = False,
    origin=(0.0, 0.0),
    periodic: bool = True,
) -> Heightfield:
    """Square (or round) pillars of ``height`` [m] and ``width`` [m] (side or diameter) on a
    regular ``pitch`` [m] (one or (px, py)), standing on a base at z = ``base`` [m].

    Pillar centres sit at (x0 + px (i + 1/2), y0 + py (j + 1/2)). With ``periodic`` the grid
    length must be a multiple of the pitch.
    """
    nx, ny, dx, dy, ox, oy, X, Y = _grid(nx, ny, spacing, origin)
    hgt = _finite("height", height)
    w = _positive("width", width)
    ptx, pty = (pitch, pitch) if np.ndim(pitch) == 0 else tuple(pitch)
    ptx = _positive("pitch px", ptx)
    pty = _positive("pitch py", pty)
    if w >= min(ptx, pty):
        raise ValueError(f"width = {width!r} m must be smaller than the pitch {min(ptx, pty)!r} m")
    if periodic:
        _check_period("pitch px", nx * dx, ptx)
        _check_period("pitch py", ny * dy, pty)
    u = np.mod(X - ox, ptx) - 0.5 * ptx
    v = np.mod(Y - oy, pty) - 0.5 * pty
    half = 0.5 * w + 1e-9 * min(dx, dy)  # grid points on a pillar's edge belong to it
    if round:
        inside = u * u + v * v <= half * half
    else:
        inside = (np.abs(u) <= half) & (np.abs(v) <= half)
    z = _finite("base", base) + hgt * inside
    return Heightfield(z, dx, dy, ox, oy, periodic)


def steps(
    nx: int,
    ny: int,
    spacing,
    *,
    step_height: float,
    step_length: float,
    axis: str = "x",
    base: float = 0.0,
    origin=(0.0, 0.0),
) -> Heightfield:
    """A staircase: z = base + step_height * floor(s / step_length), s the distance from the
    origin along ``axis`` ('x' or 'y'). A negative ``step_height`` descends."""
    nx, ny, dx, dy, ox, oy, X, Y = _grid(nx, ny, spacing, origin)
    if axis not in ("x", "y"):
        raise ValueError(f"axis = {axis!r}; it must be 'x' or 'y'")
    s = (X - ox) if axis == "x" else (Y - oy)
    L = _positive("step_length", step_length)
    # The small guard keeps grid points that lie on a step edge (s = k L) on the upper tread.
    z = _finite("base", base) + _finite("step_height", step_height) * np.floor(s / L + 1e-9)
    return Heightfield(z, dx, dy, ox, oy, False)


def _wavenumbers(ny: int, nx: int, dx: float, dy: float) -> np.ndarray:
    """|k| [rad/m] of the full FFT grid, shape [ny, nx]."""
    kx = 2.0 * math.pi * np.fft.fftfreq(nx, dx)
    ky = 2.0 * math.pi * np.fft.fftfreq(ny, dy)
    return np.sqrt(kx[None, :] ** 2 + ky[:, None] ** 2)


def self_affine(
    nx: int,
    ny: int,
    spacing,
    *,
    rms: float,
    hurst: float = 0.75,
    rolloff_length: float | None = None,
    cutoff_length: float | None = None,
    seed: int | None = 0,
    mean: float = 0.0,
    origin=(0.0, 0.0),
) -> Heightfield:
    """A self-affine rough surface by Fourier filtering of white noise (model.md sec. 6).

    The power spectrum is C(k) ~ |k|^(-2(1+H)) for k_r <= |k| <= k_c, flat (= C(k_r)) below the
    roll-off wavenumber k_r = 2 pi / rolloff_length and zero above k_c = 2 pi / cutoff_length.
    The k = 0 mode is removed and the result rescaled so that its RMS amplitude is exactly
    ``rms`` about ``mean``. The surface is periodic over (nx dx, ny dy).

    Args:
        rms: RMS amplitude [m], >= 0.
        hurst: Hurst exponent H in (0, 1]; about 0.75 for rock fractures.
        rolloff_length: Wavelength [m] above which the spectrum is flat (None: a pure power law
            down to the system size).
        cutoff_length: Wavelength [m] below which the spectrum is zero (None: up to the grid's
            Nyquist wavelength 2 dx).
        seed: Seed for ``numpy.random.default_rng``; the same seed gives the same surface.
        mean: Mean height [m].
    """
    nx, ny, dx, dy, ox, oy, _, _ = _grid(nx, ny, spacing, origin)
    rms = _finite("rms", rms)
    if rms < 0.0:
        raise ValueError(f"rms = {rms!r} m; the RMS amplitude must be >= 0")
    if not (math.isfinite(hurst) and 0.0 < hurst <= 1.0):
        raise ValueError(f"hurst = {hurst!r}; the Hurst exponent must be in (0, 1]")
    k = _wavenumbers(ny, nx, dx, dy)
    kmin = float(k[k > 0].min())
    kr = kmin if rolloff_length is None else max(2.0 * math.pi / _positive("rolloff_length", rolloff_length), kmin)
    amp = np.maximum(k, kr) ** (-(1.0 + hurst))  # sqrt of C(k)
    amp[0, 0] = 0.0
    if cutoff_length is not None:
        kc = 2.0 * math.pi / _positive("cutoff_length", cutoff_length)
        if kc <= kmin:
            raise ValueError(
                f"cutoff_length = {cutoff_length!r} m is not shorter than the grid length; it must be "
                f"below {2 * math.pi / kmin!r} m"
            )
        amp[k > kc] = 0.0
    rng = np.random.default_rng(seed)
    noise = rng.standard_normal((ny, nx))
    z = np.fft.irfft2(np.fft.rfft2(noise) * amp[:, : nx // 2 + 1], s=(ny, nx))
    z -= z.mean()
    s = float(np.sqrt(np.mean(z * z)))
    z = z * (rms / s) if s > 0.0 else np.zeros_like(z)
    return Heightfield(_finite("mean", mean) + z, dx, dy, ox, oy, True)


def load(
    path: str | os.PathLike,
    *,
    spacing,
    origin=(0.0, 0.0),
    scale: float = 1.0,
    periodic: bool = False,
    delimiter: str | None = None,
) -> Heightfield:
    """Load a heightfield from a ``.npy`` array or a plain-text grid (rows are y, columns x).

    Text grids may be whitespace- or comma-separated, with ``#`` comments. Profilometer data in
    micrometres: pass ``scale=1e-6``.

    Args:
        spacing: Grid spacing [m], one number or (dx, dy).
        scale: Factor from the file's height unit to metres.
        delimiter: Column separator of a text grid (None: whitespace, falling back to commas).
    """
    path = os.fspath(path)
    dx, dy = _spacing(spacing)
    scale = _positive("scale", scale, "")
    if not os.path.exists(path):
        raise ValueError(f"heightfield file {path!r} does not exist")
    if path.endswith(".npy"):
        values = np.load(path, allow_pickle=False)
    else:
        try:
            values = np.loadtxt(path, delimiter=delimiter, comments="#", ndmin=2)
        except ValueError:
            if delimiter is not None:
                raise
            values = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    ox, oy = (float(o) for o in origin)
    return Heightfield(np.asarray(values, dtype=np.float64) * scale, dx, dy, ox, oy, periodic)


# -- two-wall fractures -------------------------------------------------------------------------


def fracture_pair(
    lower: Heightfield,
    aperture: float,
    *,
    mismatch_length: float | None = None,
    seed: int | None = 0,
) -> Heightfield:
    """The upper wall of a fracture whose lower wall is ``lower``, with mean aperture ``aperture``.

    Brown (1995): the two walls share their Fourier modes of wavelength longer than the mismatch
    length lambda_c (they were one surface before the fracture opened) and are independent at
    shorter wavelengths, with the same amplitude spectrum. The upper wall is

        z_u = z_l + aperture + F^-1[(U_k - L_k) for |k| > 2 pi / lambda_c]

    with L_k the spectrum of the lower wall and U_k the same amplitudes |L_k| with random phases.
    The mean of z_u - z_l is exactly ``aperture``; the local aperture may be <= 0 (contact spots:
    see :func:`aperture_field`). The spectrum is taken over the grid as one period.

    Args:
        lower: Lower wall (solid below it).
        aperture: Mean aperture [m], > 0.
        mismatch_length: lambda_c [m]; ``None`` gives a perfectly matched upper wall (a copy of
            the lower one moved up by ``aperture``: uniform aperture).
        seed: Seed of ``numpy.random.default_rng`` for the independent phases.
    """
    if not isinstance(lower, Heightfield):
        raise ValueError(f"lower = {lower!r} is not a Heightfield")
    aperture = _positive("aperture", aperture)
    if mismatch_length is None:
        return lower.shifted(aperture)
    lam = _positive("mismatch_length", mismatch_length)
    ny, nx = lower.shape
    z = lower.values
    zm = z.mean()
    Lk = np.fft.rfft2(z - zm)
    rng = np.random.default_rng(seed)
    # Phases of the FFT of real white noise have the Hermitian symmetry of a real surface.
    Wk = np.fft.rfft2(rng.standard_normal((ny, nx)))
    mag = np.abs(Wk)
    phase = np.where(mag > 0.0, Wk / np.where(mag > 0.0, mag, 1.0), 1.0)
    Uk = np.abs(Lk) * phase
    k = _wavenumbers(ny, nx, lower.dx, lower.dy)[:, : nx // 2 + 1]
    short = k > 2.0 * math.pi / lam
    Uk = np.where(short, Uk, Lk)
    upper = zm + aperture + np.fft.irfft2(Uk, s=(ny, nx))
    # The shared modes are copied exactly, so the mean aperture is exact up to round-off.
    upper += aperture - np.mean(upper - z)
    return lower.with_values(upper)


def aperture_field(lower: Heightfield, upper: Heightfield) -> Heightfield:
    """Local aperture z_u - z_l [m] of two walls on the same grid (<= 0 at contact spots)."""
    if lower.shape != upper.shape or not np.allclose(
        (lower.dx, lower.dy, lower.x0, lower.y0), (upper.dx, upper.dy, upper.x0, upper.y0)
    ):
        raise ValueError(
            f"the walls are on different grids: lower {lower!r}, upper {upper!r}; sample them on one grid"
        )
    return lower.with_values(upper.values - lower.values)


def radial_power_spectrum(surface: Heightfield, *, bins: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Radially averaged power spectrum of a surface (analysis and tests).

    Returns (k [rad/m], C(k) [m^4]), with C = |FFT(z - <z>)|^2 dx dy / (nx ny) averaged over
    annuli of |k| from the fundamental 2 pi / max(L) up to the Nyquist wavenumber pi / max(dx, dy).
    """
    ny, nx = surface.shape
    z = surface.values - surface.values.mean()
    P = np.abs(np.fft.fft2(z)) ** 2 * surface.dx * surface.dy / (nx * ny)
    k = _wavenumbers(ny, nx, surface.dx, surface.dy)
    kmin = 2.0 * math.pi / max(nx * surface.dx, ny * surface.dy)
    kmax = math.pi / max(surface.dx, surface.dy)
    nb = bins if bins is not None else max(8, min(nx, ny) // 2)
    edges = np.linspace(kmin * 0.5, kmax, nb + 1)
    idx = np.digitize(k.ravel(), edges) - 1
    ok = (idx >= 0) & (idx < nb)
    sums = np.bincount(idx[ok], weights=P.ravel()[ok], minlength=nb)
    cnt = np.bincount(idx[ok], minlength=nb)
    ks = np.bincount(idx[ok], weights=k.ravel()[ok], minlength=nb)
    have = cnt > 0
    return ks[have] / cnt[have], sums[have] / cnt[have]
