"""A droplet pinned on an incline near the onset of sliding (model.md sec. 9.2).

ElSherbini & Jacobi (2006): at the verge of sliding rho g V sin(alpha) = k sigma w
(cos theta_min - cos theta_max), w the contact width. Run a sweep over ``inclination`` (and
``volume_ul``) and find the largest angle at which the droplet stays pinned; ``Scene.info``
carries V, alpha, rho, sigma and Bo for the analysis. The default angle lies below the
expected critical one for the default volume, so the droplet should deform and stay.

    python scenes/critical_droplet.py [--device D] [--out DIR] [--resolution R] [--steps N]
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
    "volume_ul": 2.0,  # droplet volume [uL]
    "contact_angle": 90.0,  # target and initial contact angle [degrees]
    "inclination": 20.0,  # wall inclination alpha [degrees]
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 1.0e-2,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("critical_droplet", DEFAULTS, options)
    dx = lattice_spacing(o["dx"], resolution)
    theta = o["contact_angle"]
    h = o["h_over_dx"] * dx
    volume = o["volume_ul"] * 1e-9
    footprint = cap_half_width(volume, theta)
    # Room for the droplet to elongate downhill before it would meet its periodic image.
    domain = droplet_domain(dx, h, volume, theta, length=3.0 * footprint + 6.0 * h)
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=theta, inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    b.add_droplet(x=footprint + 3.0 * h, y=0.5 * domain.size[1], volume_ul=o["volume_ul"], contact_angle=theta)
    return b.build(
        "critical_droplet",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"{o['volume_ul']} uL water droplet on a wall inclined at {o['inclination']} deg near the onset of "
            f"sliding, target contact angle {theta} deg"
        ),
        info={"options": {**o, "resolution": resolution}, "purpose": "critical Bo sin(alpha) (model.md sec. 9.2)"},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
