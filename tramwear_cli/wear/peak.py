"""Where a strip's wear density peaks (``x_wear`` of the patch wear, point 4 of the comment
block in ``wear.quadrature``): the parabola through the largest sliding interval and its
neighbours, refined by the two cubics blended so that the peak moves continuously."""

from __future__ import annotations

import math

import numba
import numpy as np

from tramwear_cli.wear.quadrature import KIND_SLIP


@numba.njit(cache=True)
def _parabola_vertex(x0, x1, x2, f0, f1, f2):
    """Vertex of the parabola through three points; NaN if it is not a maximum."""
    d01 = (f1 - f0) / (x1 - x0)
    d12 = (f2 - f1) / (x2 - x1)
    c2 = (d12 - d01) / (x2 - x0)
    if not (c2 < 0.0):
        return np.nan
    return 0.5 * (x0 + x1) - d01 / (2.0 * c2)


@numba.njit(cache=True)
def _cubic_maximum(cen, rho, i0, x_start, lo, hi):
    """Local maximum of the cubic through points i0..i0+3 (Newton's divided differences;
    f' = 0 is a quadratic, solved in closed form about x_start for accuracy); NaN if the
    cubic has none in [lo, hi]."""
    x0 = cen[i0]
    x1 = cen[i0 + 1]
    x2 = cen[i0 + 2]
    x3 = cen[i0 + 3]
    c1 = (rho[i0 + 1] - rho[i0]) / (x1 - x0)
    d12 = (rho[i0 + 2] - rho[i0 + 1]) / (x2 - x1)
    d23 = (rho[i0 + 3] - rho[i0 + 2]) / (x3 - x2)
    c2 = (d12 - c1) / (x2 - x0)
    c3 = ((d23 - d12) / (x3 - x1) - c2) / (x3 - x0)
    # f(x) = f0 + c1 w0 + c2 w0 w1 + c3 w0 w1 w2, w_k = x - x_k; with z_k = x_k - x_start and
    # u = x - x_start: f'(u) = qa u^2 + qb u + qc.
    z0 = x0 - x_start
    z1 = x1 - x_start
    z2 = x2 - x_start
    qa = 3.0 * c3
    qb = 2.0 * c2 - 2.0 * c3 * (z0 + z1 + z2)
    qc = c1 - c2 * (z0 + z1) + c3 * (z0 * z1 + z0 * z2 + z1 * z2)
    disc = qb * qb - 4.0 * qa * qc
    if not (disc >= 0.0):
        return np.nan
    den = math.sqrt(disc) - qb   # the root with f'' = -sqrt(disc) < 0, cancellation-free
    if not (den > 0.0):
        return np.nan
    x = x_start + 2.0 * qc / den
    if x < lo or x > hi:
        return np.nan
    return x


@numba.njit(cache=True)
def _peak(cen, rho, kind, im, nx):
    """Position of the maximum of the wear density around interval ``im`` (its neighbours
    im-1, im+1 are sliding intervals; index nx is the trailing half interval).

    The parabola through im-1, im, im+1 gives the vertex xv (O(h^2)); the cubics that add
    im-2 or im+2 refine it to O(h^3). They are blended with weight w = t + 1/2, t in
    [-1/2, 1/2] the vertex's offset towards im+1 in units of the spacing: when the largest
    interval changes from im to im+1 the vertex is half-way (t = +1/2 for im, -1/2 for
    im+1) and both use the same cubic im-1..im+2, so x_max moves continuously with the
    contact state and its derivative is O(h^2) (parabola alone: O(h) saw-tooth)."""
    x0 = cen[im - 1]
    x1 = cen[im]
    x2 = cen[im + 1]
    xv = _parabola_vertex(x0, x1, x2, rho[im - 1], rho[im], rho[im + 1])
    if xv != xv:
        return x1
    lo = x2  # centres decrease with the index (towards the trailing edge)
    hi = x0
    if xv < lo:
        xv = lo
    if xv > hi:
        xv = hi
    if xv <= x1:
        t = (x1 - xv) / (x1 - x2)
    else:
        t = -(xv - x1) / (x0 - x1)
    w = min(1.0, max(0.0, t + 0.5))
    x_down = np.nan  # cubic through im-1 .. im+2
    if im + 2 <= nx and kind[im + 2] == KIND_SLIP:
        x_down = _cubic_maximum(cen, rho, im - 1, xv, lo, hi)
    x_up = np.nan    # cubic through im-2 .. im+1
    if im >= 2 and kind[im - 2] == KIND_SLIP:
        x_up = _cubic_maximum(cen, rho, im - 2, xv, lo, hi)
    if x_down == x_down and x_up == x_up:
        return (1.0 - w) * x_up + w * x_down
    if x_down == x_down:
        return x_down
    if x_up == x_up:
        return x_up
    return xv

