"""A sessile water droplet on a flat horizontal wall (model.md sec. 8, 9.1: static contact angle).

The droplet starts as a spherical cap at the target contact angle and relaxes to the model's
equilibrium angle; fit a cap to the free surface to measure theta. With ``gravity=0`` this is
the calibration run of model.md sec. 8.

    python scenes/sessile_droplet.py [--device D] [--out DIR] [--resolution R] [--steps N]
"""

from __future__ import annotations

from warpsph import heightfield
from warpsph.scene import (
    Scene,
    SceneBuilder,
    droplet_domain,
    lattice_spacing,
    scene_options,
    wall_depth,
    water_parameters,
)

DEFAULTS = {
    "volume_ul": 1.0,  # droplet volume [uL]
    "contact_angle": 90.0,  # target and initial contact angle [degrees]
    "gravity": 9.81,  # |g| [m/s^2]; 0 for the calibration setting
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 5.0e-3,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("sessile_droplet", DEFAULTS, options)
    dx = lattice_spacing(o["dx"], resolution)
    theta = o["contact_angle"]
    h = o["h_over_dx"] * dx
    domain = droplet_domain(dx, h, o["volume_ul"] * 1e-9, theta)  # periodic, the droplet clear of its images
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=theta, gravity=o["gravity"], domain=domain
    )
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True), depth=wall_depth(params))
    L = domain.size
    b.add_droplet(x=0.5 * L[0], y=0.5 * L[1], volume_ul=o["volume_ul"], contact_angle=theta)
    return b.build(
        "sessile_droplet",
        t_end=o["t_end"],
        frames=o["frames"],
        description=f"{o['volume_ul']} uL water droplet on a flat horizontal wall, target contact angle {theta} deg",
        info={"options": {**o, "resolution": resolution}},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
