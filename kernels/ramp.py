"""The strength ramp of the pairwise force (and, with ``eos_ramp``, of the pressure force), model.md sec. 5.

    r_k = 0.5 (1 - cos(pi k / K))   for step k < K,   1 from then on   (dimensionless)

Its own module, shared by the density and force passes, so that neither imports the other (a wp.func is compiled into
the module of each kernel that calls it: the kernels' module hashes are the same wherever it is defined).
"""

import warp as wp

__all__ = ["strength_ramp"]


@wp.func
def strength_ramp(step: int, ramp_steps: int):
    """0.5 (1 - cos(pi k / K)) for k < K, else 1 (sec. 5)."""
    if step >= ramp_steps:
        return 1.0
    return 0.5 * (1.0 - wp.cos(wp.pi * float(step) / float(ramp_steps)))
