"""The gap cache of the contact search in time stepping: the cache's layout (``C_*``), the
bound of the gap change since its reference state that decides whether it may be used, and
the constants of the tables that the bound needs."""

from __future__ import annotations

import math

import numba
import numpy as np

from tramwear_cli.contact.gap import _SIN_THETA_MAX

# --- search with a gap cache (time stepping) ----------------------------------------------
#
# Between time steps a wheel moves by micrometres, so most wheel samples keep a gap far
# larger than any change the motion can cause. The cached search stores every sample's gap
# at a reference state (a full scan) and, at later states, evaluates only the samples whose
# stored gap is not larger than a rigorous bound of the gap change since the reference; the
# others are certainly out of contact. Patches and their refinement are therefore identical
# to the full search (tested); a new full scan is made when the bound grows beyond
# GAP_CACHE_MAX_DRIFT_M.

GAP_CACHE_MAX_DRIFT_M = 0.2e-3
"""Largest bound of the gap change (m) for which the cached gaps are used."""

GAP_CACHE_EDGE_M = 1.0e-3
"""Samples whose rail coordinate lies outside the rail table (no rail: infinite gap) but
within this distance of its ends are always evaluated; the cache is used only while the
bound of the change of s stays below it."""

C_VALID = 0       # 1 once a full scan has filled the cache
C_U = 1           # reference state: u, dz, roll, yaw (search inputs)
C_DZ = 2
C_ROLL = 3
C_YAW = 4
C_RAIL_SLOPE = 5  # bound of |dz_r/ds| of the interpolated rail (-)
C_WHEEL_SLOPE = 6  # max |dr'| of the wheel table (-)
C_RADIUS = 7      # max wheel radius (m)
C_HALF_WIDTH = 8  # max |s| of the wheel table (m)
N_CACHE_FIELDS = 9


def new_gap_cache(n_wheel_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Empty cache for :func:`search_contact_cached_kernel`: (gaps, state)."""
    return np.zeros(n_wheel_samples), np.zeros(N_CACHE_FIELDS)


@numba.njit(cache=True)
def gap_change_bound_kernel(state, u, dz, roll, yaw):
    """Upper bound (m) of the change of the vertical gap at any wheel sample between the
    cache's reference state and (u, dz, roll, yaw), and of the change of its rail
    coordinate s.

    With the lowest point of the section at lateral se, height ze (relative to the centre;
    they depend on yaw only), s = u + se cos(roll) - ze sin(roll) and z = zc + se sin(roll)
    + ze cos(roll) (``_wheel_point``). Roll moves s and z by at most (|se| + |ze|)|Δroll|.
    Yaw moves se and ze by at most Kψ|Δyaw| with, from se = a cos ψ + R sin θ sin ψ,
    ze = -R cos θ, sin θ = -R' tan ψ: |dse/dψ| <= ψm (|a| + 2 R |R'| sec²ψm), |dze/dψ| <=
    R R'² tan ψm sec²ψm / cos θ (ψm the larger |yaw| of the two states). The rail height
    moves with s by at most the rail slope bound. Each bound gets a 25 % margin."""
    d_u = abs(u - state[C_U])
    d_z = abs(dz - state[C_DZ])
    d_roll = abs(roll - state[C_ROLL])
    d_yaw = abs(yaw - state[C_YAW])
    rmax = state[C_RADIUS]
    wslope = state[C_WHEEL_SLOPE]
    psi_m = max(abs(yaw), abs(state[C_YAW]))
    t = math.tan(psi_m)
    sec2 = 1.0 + t * t
    st = min(wslope * t, _SIN_THETA_MAX)
    k_roll = state[C_HALF_WIDTH] + rmax
    k_yaw = (psi_m * (state[C_HALF_WIDTH] + 2.0 * rmax * wslope * sec2)
             + rmax * wslope * wslope * t * sec2 / math.sqrt(1.0 - st * st))
    ds = 1.25 * (d_u + k_roll * d_roll + k_yaw * d_yaw)
    dzw = 1.25 * (d_z + k_roll * d_roll + k_yaw * d_yaw)
    return dzw + state[C_RAIL_SLOPE] * ds, ds


@numba.njit(cache=True)
def _fill_cache_constants(w_s0, w_ds, w_dr, w_d1, r_ds, r_z, r_d1, r0, state):
    nw = len(w_dr)
    ws = 0.0
    rmax = 0.0
    for i in range(nw):
        ws = max(ws, abs(w_d1[i]))
        rmax = max(rmax, r0 + w_dr[i])
    # Cubic Hermite on [s_k, s_k+1]: |z'| <= 1.5 |secant| + |m_k| + |m_k+1|.
    rs = 0.0
    for k in range(len(r_z) - 1):
        sec = abs(r_z[k + 1] - r_z[k]) / r_ds
        rs = max(rs, 1.5 * sec + abs(r_d1[k]) + abs(r_d1[k + 1]))
    state[C_RAIL_SLOPE] = rs
    state[C_WHEEL_SLOPE] = ws
    state[C_RADIUS] = rmax
    state[C_HALF_WIDTH] = max(abs(w_s0), abs(w_s0 + w_ds * (nw - 1)))
