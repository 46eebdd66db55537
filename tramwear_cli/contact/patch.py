"""One contact patch as the search reports it: the fields of a row of the kernels' ``out``
array (``P_*``, described in ``contact.search``) and the refinement of a patch's deepest
sample that fills the row (contact point, penetration, contact angle, Hertz A and B)."""

from __future__ import annotations

import math

import numba

from tramwear_cli.contact.gap import _gap_frac, _lin

MAX_PATCHES = 4
P_S_WHEEL = 0     # s on the wheel (m, unrolled profile coordinate)
P_S_RAIL = 1      # s on the rail (m)
P_PENETRATION = 2  # normal penetration (m, > 0)
P_DELTA = 3       # contact angle (rad)
P_RADIUS = 4      # rolling radius r0 + dr + dr_extra (m)
P_A = 5           # Hertz A (1/m), longitudinal
P_B = 6           # Hertz B (1/m), lateral
P_X = 7           # longitudinal lead of the contact point (m, forward)
P_Y = 8           # lateral position rel. wheel centre (m, profile axes, + field side)
P_Z = 9           # vertical position rel. wheel centre (m, ≈ -r)
P_OVERLAP = 10    # vertical interpenetration (m)
NFIELDS = 11

B_MIN_OVER_A = 0.01
"""Lower clamp of B relative to A (ellipse ratio about 1:30 at most, lateral)."""


@numba.njit(cache=True)
def _emit(row, ib, gb, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0, dr_extra, u, zc,
          cg, sg, tpsi, cpsi, spsi):
    """Refine the deepest sample ``ib`` (gap ``gb``) of a patch and fill ``row``: golden-section
    search for the minimum gap between the neighbouring samples (22 steps, ~1e-4 sample)."""
    lo = ib - 1.0 if ib > 0 else 0.0
    hi = ib + 1.0 if ib < len(w_dr) - 1 else float(len(w_dr) - 1)
    gr = 0.6180339887498949
    x1 = hi - gr * (hi - lo)
    x2 = lo + gr * (hi - lo)
    g1 = _gap_frac(x1, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi,
                   cpsi, spsi)[0]
    g2 = _gap_frac(x2, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi,
                   cpsi, spsi)[0]
    for _ in range(22):
        if g1 <= g2:
            hi = x2
            x2 = x1
            g2 = g1
            x1 = hi - gr * (hi - lo)
            g1 = _gap_frac(x1, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg,
                           tpsi, cpsi, spsi)[0]
        else:
            lo = x1
            x1 = x2
            g1 = g2
            x2 = lo + gr * (hi - lo)
            g2 = _gap_frac(x2, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg,
                           tpsi, cpsi, spsi)[0]
    x = x1 if g1 <= g2 else x2
    g, dr, d1, d2, s, z, xe = _gap_frac(x, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc,
                                        cg, sg, tpsi, cpsi, spsi)
    if not (g <= gb):  # the sample itself is deeper (kink in the gap): keep it
        x = float(ib)
        g, dr, d1, d2, s, z, xe = _gap_frac(x, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra,
                                            u, zc, cg, sg, tpsi, cpsi, spsi)
    a = w_s0 + x * w_ds
    overlap = -g
    rd1 = _lin(r_d1, r_s0, r_ds, s)
    rd2 = _lin(r_d2, r_s0, r_ds, s)
    delta = math.atan(rd1)
    R = r0 + dr + dr_extra
    A = 1.0 / math.sqrt(1.0 + d1 * d1) / (2.0 * R)
    kw = -d2 / (1.0 + d1 * d1) ** 1.5
    kr = -rd2 / (1.0 + rd1 * rd1) ** 1.5
    B = 0.5 * (kw + kr)
    if B < B_MIN_OVER_A * A:
        B = B_MIN_OVER_A * A
    row[P_S_WHEEL] = a
    row[P_S_RAIL] = s
    row[P_PENETRATION] = overlap * math.cos(delta)
    row[P_DELTA] = delta
    row[P_RADIUS] = R
    row[P_A] = A
    row[P_B] = B
    row[P_X] = xe
    row[P_Y] = s - u
    row[P_Z] = z - zc
    row[P_OVERLAP] = overlap
