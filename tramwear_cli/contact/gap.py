"""The wheel's pose over its rail and the vertical gap between them (the method of
``contact.search``): the tables' interpolation (cubic Hermite, linear), the lowest point of
the yawed, rolled wheel section, the gap at a wheel sample or at a fractional index, and the
wheel samples that can lie above the rail's span."""

from __future__ import annotations

import math

import numba

_SIN_THETA_MAX = 0.9


@numba.njit(cache=True, inline="always")
def _rail_height(r_s0, r_ds, r_z, r_d1, s):
    """Cubic Hermite rail height at s; -inf outside the table (rail absent: infinite gap)."""
    x = (s - r_s0) / r_ds
    if x < 0.0 or x > len(r_z) - 1:
        return -math.inf
    i = int(x)
    if i >= len(r_z) - 1:
        i = len(r_z) - 2
    t = x - i
    t2 = t * t
    t3 = t2 * t
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * r_z[i] + (t3 - 2.0 * t2 + t) * r_ds * r_d1[i]
            + (-2.0 * t3 + 3.0 * t2) * r_z[i + 1] + (t3 - t2) * r_ds * r_d1[i + 1])


@numba.njit(cache=True, inline="always")
def _hermite(v0, v1, m0, m1, h, t):
    """Cubic Hermite interpolation at fraction t of an interval of length h."""
    t2 = t * t
    t3 = t2 * t
    return ((2.0 * t3 - 3.0 * t2 + 1.0) * v0 + (t3 - 2.0 * t2 + t) * h * m0
            + (-2.0 * t3 + 3.0 * t2) * v1 + (t3 - t2) * h * m1)


@numba.njit(cache=True, inline="always")
def _lin(arr, s0, ds, s):
    x = (s - s0) / ds
    i = int(x)
    if i < 0:
        i = 0
    if i > len(arr) - 2:
        i = len(arr) - 2
    t = x - i
    return arr[i] + t * (arr[i + 1] - arr[i])


@numba.njit(cache=True, inline="always")
def _pose(roll, yaw, r0, dz):
    """The pose terms every gap evaluation takes: (cos, sin) of the roll, (tan, cos, sin) of the
    yaw, and the wheel centre's height zc = r0 + dz (m)."""
    return math.cos(roll), math.sin(roll), math.tan(yaw), math.cos(yaw), math.sin(yaw), r0 + dz


@numba.njit(cache=True, inline="always")
def _wheel_point(a, dr, d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi):
    """Lowest point of the yawed, rolled wheel section at profile coordinate a:
    (s in rail profile coordinates, z, lead x)."""
    R = r0 + dr + dr_extra
    if tpsi != 0.0:
        st = -d1 * tpsi
        if st > _SIN_THETA_MAX:
            st = _SIN_THETA_MAX
        elif st < -_SIN_THETA_MAX:
            st = -_SIN_THETA_MAX
        ct = math.sqrt(1.0 - st * st)
        se = a * cpsi + R * st * spsi
        ze = -R * ct
        xe = -a * spsi + R * st * cpsi
    else:
        se = a
        ze = -R
        xe = 0.0
    return u + se * cg - ze * sg, zc + se * sg + ze * cg, xe


@numba.njit(cache=True, inline="always")
def _gap_and_s_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi,
                  spsi):
    """Vertical gap (m) at wheel sample i and its rail coordinate s (m); inf outside the table."""
    if i < 0 or i >= len(w_dr):
        return math.inf, math.inf
    a = w_s0 + i * w_ds
    s, z, _ = _wheel_point(a, w_dr[i], w_d1[i], r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi)
    return z - _rail_height(r_s0, r_ds, r_z, r_d1, s), s


@numba.njit(cache=True, inline="always")
def _gap_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi):
    return _gap_and_s_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi,
                         cpsi, spsi)[0]


@numba.njit(cache=True)
def _index_range(nw, w_s0, w_ds, r_s0, r_end, r0, u, sg, spsi):
    margin = abs(sg) * (r0 + 0.2) + abs(spsi) * 0.2 + 0.002
    i_lo = int(math.floor((r_s0 - u - margin - w_s0) / w_ds))
    i_hi = int(math.ceil((r_end - u + margin - w_s0) / w_ds))
    if i_lo < 0:
        i_lo = 0
    if i_hi > nw - 1:
        i_hi = nw - 1
    return i_lo, i_hi


@numba.njit(cache=True, inline="always")
def _gap_frac(x, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi,
              spsi):
    """Gap at the fractional wheel index x, the wheel interpolated by cubic Hermite (value
    with d1, d1 with d2): linear interpolation would misplace a steep, curved flange root by
    ~ds^2 dr''/8 (20 µm at 0.25 mm). Returns (gap, dr, d1, d2, s, z, lead)."""
    j = int(x)
    if j > len(w_dr) - 2:
        j = len(w_dr) - 2
    f = x - j
    dr = _hermite(w_dr[j], w_dr[j + 1], w_d1[j], w_d1[j + 1], w_ds, f)
    d1 = _hermite(w_d1[j], w_d1[j + 1], w_d2[j], w_d2[j + 1], w_ds, f)
    d2 = w_d2[j] + f * (w_d2[j + 1] - w_d2[j])
    s, z, xe = _wheel_point(w_s0 + x * w_ds, dr, d1, r0, dr_extra, u, zc, cg, sg, tpsi, cpsi, spsi)
    return z - _rail_height(r_s0, r_ds, r_z, r_d1, s), dr, d1, d2, s, z, xe
