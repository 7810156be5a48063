"""Shared fixtures: the ``device`` fixture runs a test on ``cpu`` always and on ``cuda`` where present."""

import numpy as np
import pytest
import warp as wp

wp.config.quiet = True
wp.init()



def _cpu_kernels_available() -> bool:
    # the GPU test host ships Warp without its CPU compiler (see shared/gpu/README.md)
    return getattr(wp._src.context.runtime, "llvm", None) is not None


CPU_KERNELS = _cpu_kernels_available()
_DEVICES = (["cpu"] if CPU_KERNELS else []) + (["cuda"] if wp.is_cuda_available() else [])


@pytest.fixture(params=_DEVICES)
def device(request):
    return request.param


def lattice_ball(radius: float, dx: float, centre=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Cubic-lattice points (spacing dx) inside a sphere, [k, 3] m."""
    m = int(np.ceil(radius / dx)) + 1
    g = np.arange(-m, m + 1) * dx
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    x = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    return x[(x * x).sum(axis=1) < radius * radius] + np.asarray(centre)


def lattice_box(nx: int, ny: int, nz: int, dx: float, origin=(0.0, 0.0, 0.0)) -> np.ndarray:
    """nx*ny*nz cubic-lattice points at cell centres from ``origin``, [k, 3] m."""
    X, Y, Z = np.meshgrid(
        (np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx, (np.arange(nz) + 0.5) * dx, indexing="ij"
    )
    return np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1) + np.asarray(origin)


def load_validation_script(name: str):
    """The module of ``validation/{name}.py``, loaded from its file (validation/ is no package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "validation" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def report():
    """validation/report_gpu.py as a module, imported with validation/ on the path for its sibling scripts."""
    import importlib
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
    try:
        yield importlib.import_module("report_gpu")
    finally:
        sys.path.pop(0)
