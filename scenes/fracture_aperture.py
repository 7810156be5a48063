"""Flow of a liquid slug in a two-wall rough fracture with an aperture (model.md sec. 6).

The lower wall is self-affine; the upper wall shares its Fourier modes of wavelength longer
than the mismatch length and is independent below it (Brown 1995), with a mean aperture
``aperture``. A slug of water fills the gap over the upstream part of the fracture and runs
along +x; the default inclination 90 deg is a vertical fracture (gravity along +x).

    python scenes/fracture_aperture.py [--device D] [--out DIR] [--resolution R] [--steps N]
"""

from __future__ import annotations

import numpy as np

from warpsph import heightfield
from warpsph.scene import Scene, SceneBuilder, lattice_domain, lattice_spacing, scene_options, wall_depth, water_parameters

DEFAULTS = {
    "aperture": 6.0e-4,  # mean aperture [m]
    "rms": 1.0e-4,  # RMS roughness amplitude of each wall [m]
    "hurst": 0.75,  # Hurst exponent H
    "mismatch_length": None,  # Brown's mismatch length [m]; None: a quarter of the length
    "rolloff_length": None,  # [m]; None: a quarter of the length
    "seed": 0,  # seed of the lower wall (the upper wall uses seed + 1)
    "length": 4.8e-3,  # periodic length along x [m]
    "width": 2.4e-3,  # periodic width along y [m]
    "grid": None,  # heightfield points along x; None: two per lattice column
    "slug": 0.25,  # fraction of the length filled at t = 0
    "contact_angle": 60.0,  # target contact angle [degrees]
    "inclination": 90.0,  # [degrees]; 90: vertical fracture, gravity along +x
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 1.0e-2,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("fracture_aperture", DEFAULTS, options)
    if not 0.0 < o["slug"] <= 1.0:
        raise ValueError(f"slug = {o['slug']!r}; the filled fraction of the length must be in (0, 1]")
    dx = lattice_spacing(o["dx"], resolution)
    h = o["h_over_dx"] * dx
    nx = max(2, int(round(o["length"] / dx)))
    ny = max(2, int(round(o["width"] / dx)))
    length, width = nx * dx, ny * dx
    gx = int(o["grid"]) if o["grid"] is not None else 2 * nx
    gy = max(2, int(round(gx * width / length)))
    spacing = (length / gx, width / gy)
    lower = heightfield.self_affine(
        gx,
        gy,
        spacing,
        rms=o["rms"],
        hurst=o["hurst"],
        rolloff_length=o["rolloff_length"] if o["rolloff_length"] is not None else length / 4.0,
        seed=o["seed"],
    )
    upper = heightfield.fracture_pair(
        lower,
        o["aperture"],
        mismatch_length=o["mismatch_length"] if o["mismatch_length"] is not None else length / 4.0,
        seed=o["seed"] + 1,
    )
    local = heightfield.aperture_field(lower, upper)
    depth = 2.0 * h  # wall_depth() of own-summation walls
    domain = lattice_domain(
        dx,
        (0.0, 0.0, lower.min - depth - 2.0 * dx),
        (length, width, upper.max + depth + 2.0 * dx),
        periodic=(True, True, False),
    )
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=o["contact_angle"], inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    b.add_wall(lower, side="lower", depth=wall_depth(params))
    b.add_wall(upper, side="upper", depth=wall_depth(params))
    b.add_box((0.0, 0.0, lower.min), (o["slug"] * length, width, upper.max))
    return b.build(
        "fracture_aperture",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"water slug in a rough fracture, mean aperture {o['aperture'] * 1e3:.3g} mm, wall RMS "
            f"{o['rms'] * 1e6:.3g} um, H = {o['hurst']}, inclined at {o['inclination']} deg, target contact angle "
            f"{o['contact_angle']} deg"
        ),
        info={
            "options": {**o, "resolution": resolution},
            "aperture_mean_m": local.mean,
            "aperture_min_m": local.min,
            "contact_fraction": float(np.mean(local.values <= 0.0)),
        },
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
