"""A droplet on a rough self-affine fracture wall, inclined (model.md sec. 6, 9.6).

The wall is a self-affine surface (Fourier filtering, power spectrum ~ |k|^(-2(1+H))) with a
given RMS amplitude, Hurst exponent and roll-off length, periodic over the domain. Sweep
``rms`` and compare droplet velocity and effective contact angle with the smooth wall
(``rms=0``). The droplet starts resting on the highest asperity under it.

    python scenes/rough_fracture.py [--device D] [--out DIR] [--resolution R] [--steps N]
"""

from __future__ import annotations

import math

from warpsph import heightfield
from warpsph.scene import (
    Scene,
    SceneBuilder,
    cap_half_width,
    cap_radius,
    lattice_domain,
    lattice_spacing,
    scene_options,
    wall_depth,
    water_parameters,
)

DEFAULTS = {
    "volume_ul": 1.0,  # droplet volume [uL]
    "contact_angle": 90.0,  # target and initial contact angle [degrees]
    "inclination": 45.0,  # wall inclination alpha [degrees]
    "rms": 1.0e-4,  # RMS roughness amplitude [m]
    "hurst": 0.75,  # Hurst exponent H
    "rolloff_length": None,  # [m]; None: a quarter of the domain length
    "seed": 0,  # seed of the surface
    "side": None,  # domain side [m]; None: fitted to the droplet
    "grid": None,  # heightfield points per side; None: two per lattice column
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 1.0e-2,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("rough_fracture", DEFAULTS, options)
    dx = lattice_spacing(o["dx"], resolution)
    theta = o["contact_angle"]
    h = o["h_over_dx"] * dx
    R = cap_radius(o["volume_ul"] * 1e-9, theta)
    footprint = cap_half_width(o["volume_ul"] * 1e-9, theta)
    side = o["side"] if o["side"] is not None else 3.0 * footprint + 6.0 * h
    n = max(2, int(round(side / dx)))
    side = n * dx  # periodic: whole lattice spacings
    grid = int(o["grid"]) if o["grid"] is not None else 2 * n
    surface = heightfield.self_affine(
        grid,
        grid,
        side / grid,
        rms=o["rms"],
        hurst=o["hurst"],
        rolloff_length=o["rolloff_length"] if o["rolloff_length"] is not None else side / 4.0,
        seed=o["seed"],
    )
    height = R * (1.0 - math.cos(math.radians(theta)))
    depth = 2.0 * h  # wall_depth() of own-summation walls
    domain = lattice_domain(
        dx,
        (0.0, 0.0, surface.min - depth - 2.0 * dx),
        (side, side, surface.max + height + max(R, 10.0 * h)),
        periodic=(True, True, False),
    )
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=theta, inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    b.add_wall(surface, depth=wall_depth(params))
    b.add_droplet(x=footprint + 3.0 * h, y=0.5 * side, volume_ul=o["volume_ul"], contact_angle=theta)
    return b.build(
        "rough_fracture",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"{o['volume_ul']} uL water droplet on a self-affine wall (RMS {o['rms'] * 1e6:.3g} um, H = {o['hurst']}) "
            f"inclined at {o['inclination']} deg, target contact angle {theta} deg"
        ),
        info={"options": {**o, "resolution": resolution}, "roughness_rms_m": surface.rms, "hurst": o["hurst"]},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
