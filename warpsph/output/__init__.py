"""Writers for simulation output: USD particle caches and transient VTKHDF files.

``read_vtkhdf`` reads a VTKHDF file back as Snapshots for analysis. ``UsdWriter`` needs usd-core
(``pxr``); it is imported on first use, so the VTKHDF writer and reader work where usd-core is not
installed.
"""

from __future__ import annotations

from .vtkhdf import VTKHDFRun, VTKHDFWriter, read_vtkhdf

__all__ = ["UsdWriter", "VTKHDFRun", "VTKHDFWriter", "read_vtkhdf", "stitch_usd"]


def __getattr__(name):
    if name in ("UsdWriter", "stitch_usd"):
        from . import usd

        return getattr(usd, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
