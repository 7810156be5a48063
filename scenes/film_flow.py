"""A liquid film released on an inclined wall (film flow; model.md sec. 9.4).

A film patch placed at t = 0 over the upstream part of a periodic wall is fed by a line
source across the width, just above the film at the upstream end (``source_rate_ul_s``, 0 for
none); the film spreads and runs down the slope along +x. With ``patch=1`` the whole wall is covered: a uniform film whose
velocity profile can be checked against Nusselt's u(z) = g sin(alpha) (2 delta z - z^2) / (2 nu).
Measured (validation/run_film_nusselt.py, REPORT.md): under Earth's gravity uniform films of 6-12
layers on a wetting wall do not flow (every layer at rest; without the pairwise forces the same
film follows Nusselt); at wall shear stresses of 67-267 Pa (16-64 g) it moves at 0.56-1.01 of
Nusselt's speed, with a plug where the stress is low (a yield-stress-like liquid).

    python scenes/film_flow.py [--device D] [--out DIR] [--resolution R] [--steps N]
"""

from __future__ import annotations

from warpsph import heightfield
from warpsph.scene import Scene, SceneBuilder, lattice_domain, lattice_spacing, scene_options, water_parameters

DEFAULTS = {
    "thickness": 4.0e-4,  # film thickness [m]
    "patch": 0.25,  # fraction of the slope length covered at t = 0
    "source_rate_ul_s": 50.0,  # inflow [uL/s] of the line source (0: none)
    "length": 6.4e-3,  # periodic length along the slope [m]
    "width": 3.2e-3,  # periodic width [m]
    "contact_angle": 30.0,  # target contact angle [degrees] (a wetting wall)
    "inclination": 60.0,  # wall inclination alpha [degrees]
    "h_over_dx": 4.0,
    "dx": 1.0e-4,  # lattice spacing at resolution 1 [m]
    "t_end": 5.0e-3,  # [s]
    "frames": 50,
}


def build(resolution: float = 1.0, **options) -> Scene:
    o = scene_options("film_flow", DEFAULTS, options)
    if not 0.0 < o["patch"] <= 1.0:
        raise ValueError(f"patch = {o['patch']!r}; the covered fraction of the slope must be in (0, 1]")
    dx = lattice_spacing(o["dx"], resolution)
    h = o["h_over_dx"] * dx
    domain = lattice_domain(
        dx,
        (0.0, 0.0, -2.0 * h - 2.0 * dx),
        (o["length"], o["width"], o["thickness"] + 12.0 * h),
        periodic=(True, True, False),
    )
    params = water_parameters(
        dx, h_over_dx=o["h_over_dx"], contact_angles=o["contact_angle"], inclination=o["inclination"], domain=domain
    )
    b = SceneBuilder(params)
    nx, ny, _ = b.shape
    b.add_wall(heightfield.flat(nx, ny, dx, periodic=True))
    L = domain.size
    b.add_film(o["thickness"], region=(0.0, o["patch"] * L[0], 0.0, L[1]))
    if o["source_rate_ul_s"] > 0:
        z = o["thickness"] + 3.0 * dx  # one lattice layer above the film
        b.add_source(
            (0.0, 0.0, z - 0.5 * dx),
            (4.0 * dx, L[1], z + 0.49 * dx),
            rate_ul_s=o["source_rate_ul_s"],
            duration=o["t_end"],
            direction=(0.0, 0.0, -1.0),
        )
    return b.build(
        "film_flow",
        t_end=o["t_end"],
        frames=o["frames"],
        description=(
            f"water film {o['thickness'] * 1e3:.3g} mm thick released over {o['patch'] * 100:.0f} % of a smooth wall "
            f"inclined at {o['inclination']} deg, target contact angle {o['contact_angle']} deg, fed by a "
            f"{o['source_rate_ul_s']} uL/s line source"
        ),
        info={"options": {**o, "resolution": resolution}},
    )


if __name__ == "__main__":
    from warpsph.runner import main_for_scene

    main_for_scene(build)
