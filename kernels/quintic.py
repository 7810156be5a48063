"""The quintic (fourth-order) spline kernel of support h, model.md sec. 1 (paper eq. 5).

With q = r / h and t_k = max(k - 3q, 0):

    W(r, h)  = a [t_3^5 - 6 t_2^5 + 15 t_1^5]                       [m^-3]
    dW/dr    = -(15 a / h) [t_3^4 - 6 t_2^4 + 15 t_1^4]              [m^-4]

The truncations of the piecewise definition are exactly the max(., 0) clamps, so both are
branch-free. ``a`` is 9 / (40 pi h^3) (exact) or 81 / (359 pi h^3) (paper).
"""

import warp as wp

__all__ = ["quintic_w", "quintic_dwdr"]


@wp.func
def _pow4(x: float):
    x2 = x * x
    return x2 * x2


@wp.func
def quintic_w(r: float, h: float, a: float):
    """W(r, h) [m^-3]; zero for r >= h."""
    s = 3.0 * r / h
    t3 = wp.max(3.0 - s, 0.0)
    t2 = wp.max(2.0 - s, 0.0)
    t1 = wp.max(1.0 - s, 0.0)
    return a * (_pow4(t3) * t3 - 6.0 * _pow4(t2) * t2 + 15.0 * _pow4(t1) * t1)


@wp.func
def quintic_dwdr(r: float, h: float, a: float):
    """dW/dr [m^-4]; negative inside the support, zero for r >= h."""
    s = 3.0 * r / h
    t3 = wp.max(3.0 - s, 0.0)
    t2 = wp.max(2.0 - s, 0.0)
    t1 = wp.max(1.0 - s, 0.0)
    return -15.0 * a / h * (_pow4(t3) - 6.0 * _pow4(t2) + 15.0 * _pow4(t1))
