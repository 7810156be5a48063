"""A droplet sliding on an inclined wall covered by a thin film (model.md sec. 9.5).

The same droplet moves faster on a prewetted wall than on a dry one: run this scene with
``prewetted=True`` (default) and ``prewetted=False`` and compare the terminal velocities,
U_wet / U_dry > 1. The film is ``film_layers`` particle layers thick; the droplet replaces the
film under it.

    python scenes/prewetted_wall.py [--device D] [--out DIR] [--resolution R] [--steps N]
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
    "contact_angle": 60.0,  # target and initial contact angle [degrees]
    "inclination": 45.0,  # wall inclination alpha [degrees]
    "prewetted": True,  # cover the wall with a film
    "film_layers": 1,  # film thickness in particle layers
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 5.0e-3,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("prewetted_wall", DEFAULTS, options)
    dx = lattice_spacing(o["dx"], resolution)
    theta = o["contact_angle"]
    h = o["h_over_dx"] * dx
    volume = o["volume_ul"] * 1e-9
    footprint = cap_half_width(volume, theta)
    domain = droplet_domain(dx, h, volume, theta, length=3.0 * footprint + 6.0 * h)
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=theta, inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    if o["prewetted"]:
        b.add_film(o["film_layers"] * dx)
    b.add_droplet(x=footprint + 3.0 * h, y=0.5 * domain.size[1], volume_ul=o["volume_ul"], contact_angle=theta)
    state = f"covered by a {o['film_layers']}-layer film" if o["prewetted"] else "dry"
    return b.build(
        "prewetted_wall",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"{o['volume_ul']} uL water droplet on a smooth wall inclined at {o['inclination']} deg, {state}, "
            f"target contact angle {theta} deg"
        ),
        info={"options": {**o, "resolution": resolution}},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
