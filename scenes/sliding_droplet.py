"""A water droplet sliding down a smooth inclined wall (model.md sec. 9.3, Podgorski et al. 2001).

The wall stays horizontal and gravity is rotated by the inclination about the y axis, so the
droplet slides along +x through a periodic domain. Analysis reads the terminal centre-of-mass
velocity U and reports Ca = mu U / sigma against Bo sin(alpha) from ``Scene.info``.

    python scenes/sliding_droplet.py [--device D] [--out DIR] [--resolution R] [--steps N]
"""

from __future__ import annotations

from warpsph import heightfield
from warpsph.scene import (
    Scene,
    SceneBuilder,
    cap_half_width,
    droplet_domain,
    lattice_spacing,
    scene_options,
    water_parameters,
)

DEFAULTS = {
    "volume_ul": 1.0,  # droplet volume [uL]
    "contact_angle": 90.0,  # target and initial contact angle [degrees]
    "inclination": 60.0,  # wall inclination alpha [degrees]
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "length": 2.0,  # periodic length along the slope, in droplet footprints
    "t_end": 1.0e-2,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("sliding_droplet", DEFAULTS, options)
    dx = lattice_spacing(o["dx"], resolution)
    theta = o["contact_angle"]
    h = o["h_over_dx"] * dx
    volume = o["volume_ul"] * 1e-9
    footprint = cap_half_width(volume, theta)
    length = max(o["length"] * 2.0 * footprint, 2.0 * footprint) + 6.0 * h
    domain = droplet_domain(dx, h, volume, theta, length=length)
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=theta, inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    b.add_droplet(x=footprint + 3.0 * h, y=0.5 * domain.size[1], volume_ul=o["volume_ul"], contact_angle=theta)
    return b.build(
        "sliding_droplet",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"{o['volume_ul']} uL water droplet sliding on a smooth wall inclined at {o['inclination']} deg, "
            f"target contact angle {theta} deg (periodic along the slope)"
        ),
        info={"options": {**o, "resolution": resolution}},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
