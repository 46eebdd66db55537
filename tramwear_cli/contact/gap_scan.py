"""The smallest gap over the whole wheel table, without patches: the just-touching positions
(``contact.kinematic``) and the tables' touching offset (``contact.tables``)."""

from __future__ import annotations

import math

import numba

from tramwear_cli.contact.gap import _gap_at, _index_range, _pose


@numba.njit(cache=True)
def min_gap_kernel(w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, u, dz, roll, yaw, dr_extra):
    """Smallest vertical gap (m, negative = interpenetration) between wheel and rail:
    ``(parabola-refined gap, wheel sample index, smallest sampled gap)``; index -1 if the
    rail is nowhere below the wheel. Used for kinematic (just-touching) positions."""
    cg, sg, tpsi, cpsi, spsi, zc = _pose(roll, yaw, r0, dz)
    nw = len(w_dr)
    r_end = r_s0 + r_ds * (len(r_z) - 1)
    i_lo, i_hi = _index_range(nw, w_s0, w_ds, r_s0, r_end, r0, u, sg, spsi)
    gb = math.inf
    ib = -1
    for i in range(i_lo, i_hi + 1):
        g = _gap_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi)
        if g < gb:
            gb = g
            ib = i
    if ib < 0:
        return math.inf, -1, math.inf
    gs = gb
    gm = _gap_at(ib - 1, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi)
    gp = _gap_at(ib + 1, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi)
    den = gm - 2.0 * gb + gp
    if den > 0.0 and den < math.inf:
        gb = gb - 0.125 * (gm - gp) ** 2 / den
    return gb, ib, gs


