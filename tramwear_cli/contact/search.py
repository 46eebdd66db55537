"""Multi-point wheel–rail contact search in profile coordinates (docs/conventions.md §1).

Kernel
------
``search_contact_kernel(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2,
r0, u, dz, roll, yaw, dr_extra, out) -> n_patches``

Inputs (SI):

- wheel table: radius deviation ``w_dr[k] = dr(s_k)`` (m) with first/second derivatives
  ``w_d1`` (-), ``w_d2`` (1/m) on ``s_k = w_s0 + k*w_ds``; radius ``r0 + dr(s)``;
- rail table: head height ``r_z[k] = z_r(s_k)`` (m, up) with ``r_d1``, ``r_d2`` on
  ``s_k = r_s0 + k*r_ds``. Outside its table the rail is absent (no contact there).
  Use :func:`contact_tables` to get both, the rail shifted so that ``dz = 0`` is the
  touching position (below);
- ``r0`` nominal rolling radius (m) at the tape circle ``s = 0``;
- ``u`` lateral shift of the wheel relative to the rail (m, + towards the field side: a
  positive ``u`` closes the flangeway, flange contact from ``u ≈ +5 mm``); the wheel point
  at profile coordinate ``s_w`` lies above the rail point ``s = s_w + u``;
- ``dz`` vertical position of the wheel centre (m, + up) above the nominal position at
  which the centred wheel (u = 0, roll = 0, yaw = 0) just touches the rail;
- ``roll`` (rad) rotation of the wheel about the longitudinal axis through its centre,
  positive counter-clockwise in the (s, z) plane: **the field side rises, the flange side
  drops**. Left wheel: ``roll = +phi_track``, right wheel: ``-phi_track`` (mirrored);
- ``yaw`` (rad) relative to the rail, positive when the wheel's rolling direction turns
  towards the field side (+s), i.e. a flange-leading angle of attack; mirrored like roll
  (left ``+psi_track``, right ``-psi_track``);
- ``dr_extra`` (m) uniform radius increase (the OOR deviation at the contact);
- ``out`` float64 array (MAX_PATCHES, NFIELDS), filled row by row.

Returns the number of patches (0 … MAX_PATCHES), or -1 for invalid tables/out.

Method
------
The wheel is a body of revolution. Yaw: for the wheel section at ``s_w`` (radius R,
slope ``R' = dr'(s_w)``) the lowest point of the yawed circle seen along the rail lies at
the angle ``sin(theta) = -R' tan(yaw)`` (envelope condition of the projected surface,
exact for a straight rail), at lateral ``s_w cos(yaw) + R sin(theta) sin(yaw)``,
height ``-R cos(theta)`` and longitudinal lead ``x = -s_w sin(yaw) + R sin(theta) cos(yaw)``
(m, forward, relative to the wheel centre). Roll then rotates these points about the
centre in the (s, z) plane (exact: the roll axis is along x). For each wheel grid point
in the rail's span the vertical gap ``g = z_wheel - z_rail(s)`` is computed (rail height by
cubic Hermite interpolation of ``r_z``, ``r_d1``); each maximal run of grid points with
``g < 0`` is one patch. The contact point of a patch is its deepest point, refined between
the neighbouring samples by a golden-section search on the gap (wheel interpolated by cubic
Hermite).

Per patch (field indices below): ``s`` on wheel and rail; normal penetration
``overlap*cos(delta)`` (m) with ``overlap`` the vertical interpenetration; contact angle
``delta = atan(z_r'(s))`` (rad, conventions §1; includes roll through the contact
location); rolling radius ``r0 + dr(s_w) + dr_extra``; Hertz coefficients
``A = cos(delta_w)/(2 r)`` with ``delta_w = atan(-dr')`` the contact angle in the wheel
frame (Meusnier; docs/references.md §1.1), ``B = (kappa_w + kappa_r)/2`` with the transverse
curvatures ``kappa_w = -dr''/(1+dr'^2)^1.5`` (concave root < 0), ``kappa_r =
-z_r''/(1+z_r'^2)^1.5`` (convex crown > 0), **clamped to B >= B_MIN_OVER_A * A** (conformal
or discretely non-convex points; Hertz needs B > 0); the lead ``x`` (m); the contact point
relative to the wheel centre ``y`` (lateral, m, profile axes) and ``z`` (vertical, ≈ -r).
Yaw's effect on the curvatures (second order) is neglected.

Patches are stored in the order of increasing wheel ``s`` (flange side first). If more
than MAX_PATCHES regions exist the deepest ones are kept (order may then differ).
Cost: one pass over the wheel samples above the rail (~700 at 0.1 mm).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from tramwear_cli.contact.gap import _gap_and_s_at, _gap_at, _index_range, _pose
from tramwear_cli.contact.gap_cache import (
    C_DZ,
    C_ROLL,
    C_U,
    C_VALID,
    C_YAW,
    GAP_CACHE_EDGE_M,
    GAP_CACHE_MAX_DRIFT_M,
    N_CACHE_FIELDS,
    _fill_cache_constants,
    gap_change_bound_kernel,
)
from tramwear_cli.contact.patch import MAX_PATCHES, NFIELDS, P_OVERLAP, _emit
from tramwear_cli.contact.tables import ContactTables


@numba.njit(cache=True)
def search_contact_kernel(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2,
                          r0, u, dz, roll, yaw, dr_extra, out):
    """Multi-point contact search; see the module docstring. Returns the patch count."""
    return _search(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0, u, dz, roll, yaw,
                   dr_extra, out, np.empty(0), np.empty(0))


@numba.njit(cache=True)
def search_contact_cached_kernel(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2,
                                 r0, u, dz, roll, yaw, out, cache_gap, cache_state):
    """:func:`search_contact_kernel` (``dr_extra = 0``) with a gap cache: same result, fewer
    gap evaluations while the wheel stays near the cache's reference state (comment block
    of ``contact.gap_cache``). ``cache_gap`` (length of the wheel table) and ``cache_state``
    (``N_CACHE_FIELDS``) are updated in place; start with ``cache_state[C_VALID] = 0``."""
    if cache_gap.size != len(w_dr) or cache_state.size < N_CACHE_FIELDS:
        return -1
    return _search(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0, u, dz, roll, yaw,
                   0.0, out, cache_gap, cache_state)


@numba.njit(cache=True)
def search_tables_cached_kernel(t, u, dz, roll, yaw, out, cache_gap, cache_state):
    """:func:`search_contact_cached_kernel` with the :class:`ContactTables` ``t`` passed whole
    (nominal radius ``t.r0``): the entry point of the simulation kernel."""
    return search_contact_cached_kernel(t.w_s0, t.w_ds, t.w_dr, t.w_d1, t.w_d2, t.r_s0, t.r_ds, t.r_z,
                                        t.r_d1, t.r_d2, t.r0, u, dz, roll, yaw, out, cache_gap,
                                        cache_state)


@numba.njit(cache=True)
def _search(w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2,
            r0, u, dz, roll, yaw, dr_extra, out, cache_gap, cache_state):
    """The scan of the search (module docstring); with a cache (non-empty ``cache_gap``)
    either a full scan that refills it or a scan that skips the samples the cache proves
    to be out of contact."""
    nw = len(w_dr)
    nr = len(r_z)
    if nw < 3 or nr < 3 or len(w_d1) != nw or len(r_d1) != nr or out.shape[0] < MAX_PATCHES \
            or out.shape[1] < NFIELDS or not (w_ds > 0.0 and r_ds > 0.0):
        return -1
    cg, sg, tpsi, cpsi, spsi, zc = _pose(roll, yaw, r0, dz)
    r_end = r_s0 + r_ds * (nr - 1)
    i_lo, i_hi = _index_range(nw, w_s0, w_ds, r_s0, r_end, r0, u, sg, spsi)
    use_cache = False
    refill = False
    bound = 0.0
    if cache_gap.size == nw:
        if cache_state[C_VALID] != 0.0:
            bound, ds = gap_change_bound_kernel(cache_state, u, dz, roll, yaw)
            use_cache = bound <= GAP_CACHE_MAX_DRIFT_M and ds < GAP_CACHE_EDGE_M
        if not use_cache:
            refill = True
            if cache_state[C_VALID] == 0.0:
                _fill_cache_constants(w_s0, w_ds, w_dr, w_d1, r_ds, r_z, r_d1, r0, cache_state)
            for i in range(nw):
                cache_gap[i] = -math.inf  # not evaluated: always evaluate later
            cache_state[C_VALID] = 1.0
            cache_state[C_U] = u
            cache_state[C_DZ] = dz
            cache_state[C_ROLL] = roll
            cache_state[C_YAW] = yaw
    n = 0
    inside = False
    ib = 0
    gb = 0.0
    for i in range(i_lo, i_hi + 2):
        if i <= i_hi:
            if use_cache and cache_gap[i] > bound:
                g = math.inf  # certainly no interpenetration (positive gap)
            elif refill:
                g, s_i = _gap_and_s_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc,
                                       cg, sg, tpsi, cpsi, spsi)
                if g == math.inf and r_s0 - GAP_CACHE_EDGE_M <= s_i <= r_end + GAP_CACHE_EDGE_M:
                    cache_gap[i] = -math.inf  # next to the rail's ends: always evaluate
                else:
                    cache_gap[i] = g
            else:
                g = _gap_at(i, w_s0, w_ds, w_dr, w_d1, r_s0, r_ds, r_z, r_d1, r0, dr_extra, u, zc, cg, sg,
                            tpsi, cpsi, spsi)
        else:
            g = math.inf  # close a region that reaches the end of the range
        if g < 0.0:
            if not inside:
                inside = True
                ib = i
                gb = g
            elif g < gb:
                ib = i
                gb = g
        elif inside:
            inside = False
            if n < MAX_PATCHES:
                row = n
                n += 1
            else:  # keep the deepest: replace the shallowest stored patch if this one is deeper
                row = 0
                for k in range(1, MAX_PATCHES):
                    if out[k, P_OVERLAP] < out[row, P_OVERLAP]:
                        row = k
                if -gb <= out[row, P_OVERLAP]:
                    continue
            _emit(out[row], ib, gb, w_s0, w_ds, w_dr, w_d1, w_d2, r_s0, r_ds, r_z, r_d1, r_d2, r0, dr_extra,
                  u, zc, cg, sg, tpsi, cpsi, spsi)
    return n


class ContactPatch(NamedTuple):
    """One contact patch (SI): see the module docstring for each field."""

    s_wheel: float
    s_rail: float
    penetration: float
    contact_angle: float
    rolling_radius: float
    A: float
    B: float
    x: float
    y: float
    z: float
    overlap: float


def search_contact(tables: ContactTables, u=0.0, dz=0.0, roll=0.0, yaw=0.0, dr_extra=0.0) -> list[ContactPatch]:
    """Contact patches of one wheel on its rail (profile coordinates, SI units)."""
    out = np.zeros((MAX_PATCHES, NFIELDS))
    n = search_contact_kernel(*tables.kernel_args(), tables.r0, float(u), float(dz), float(roll), float(yaw),
                              float(dr_extra), out)
    if n < 0:
        raise ValueError("invalid contact tables")
    return [ContactPatch(*map(float, out[k, :NFIELDS])) for k in range(n)]
