"""Writers for simulation output: USD particle caches and transient VTKHDF files.

``UsdWriter`` needs usd-core (``pxr``); it is imported on first use, so the VTKHDF writer works
where usd-core is not installed.
"""

from __future__ import annotations

from .vtkhdf import VTKHDFWriter

__all__ = ["UsdWriter", "VTKHDFWriter", "stitch_usd"]


def __getattr__(name):
    if name in ("UsdWriter", "stitch_usd"):
        from . import usd

        return getattr(usd, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
