"""KTH wear model: Jendel's wear-coefficient map and local Archard wear on the FASTSIM grid.

One source of truth for the map is :data:`DEFAULT_WEAR_MAP`; the kernels read it through
the parameter array :data:`DEFAULT_WEAR_PARAMS` (layout: :meth:`WearMap.as_array`).

References
----------
[1] T. Jendel (2002), "Prediction of wheel profile wear - comparisons with field
    measurements", Wear 253, 89-99 (map after Olofsson & Telliskivi pin-on-disc data).
    Not read here; the map is taken from docs/references.md §5.2, where the regions and
    ranges of coefficients are marked UNVERIFIED.
[2] J.F. Archard (1953), "Contact and rubbing of flat surfaces", J. Appl. Phys. 24, 981;
    local form per element, docs/references.md §5.1 and §5.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np

# Hardness of the wheel steel.
BRINELL_TO_PA = 9.81e6
"""Brinell number (kgf/mm²) to Pa: H[Pa] ≈ HB × 9.81e6 (docs/references.md §5.1)."""

DEFAULT_WHEEL_HARDNESS_HB = 260.0
"""Brinell hardness of the tram wheel (tyre) steel: 260 HB.

No tram-wheel hardness is sourced in the project references (docs/references.md §5.2 says it
must come from the project). 260 HB is adopted as a typical value for unalloyed wheel
steel of the ER7 class (EN 13262 asks for ≥ 235 HB in the rim; recollection,
UNVERIFIED) and equals the nominal hardness of the R260 grooved-rail grade of the
baseline track (docs/tram_data.md T6, §12.1), i.e. wheel and rail of equal hardness. Replace by
the operator's tyre specification when available."""

DEFAULT_HARDNESS_PA = DEFAULT_WHEEL_HARDNESS_HB * BRINELL_TO_PA
"""Default hardness H of the worn body, Pa: 260 HB × 9.81e6 = 2.5506 GPa (docs/references.md §5.1)."""


@dataclass(frozen=True)
class WearMap:
    """Jendel's wear-coefficient map (docs/references.md §5.2 after Jendel 2002, Wear 253:89-99).

    Regions (boundaries as commonly quoted, UNVERIFIED in docs/references.md):

    ====  ==========================================  =====================  ==========
    name  condition                                   quoted range (§5.2)    adopted
    ====  ==========================================  =====================  ==========
    K1    p > 0.8 H (any v_s)  - seizure               300-400 × 1e-4         350 × 1e-4
    K2    p ≤ 0.8 H, v_s ≤ 0.2 m/s - mild              1-10 × 1e-4            3 × 1e-4
    K3    p ≤ 0.8 H, 0.2 < v_s ≤ 0.7 m/s - severe      30-40 × 1e-4           35 × 1e-4
    K4    p ≤ 0.8 H, v_s > 0.7 m/s - mild              1-10 × 1e-4            3 × 1e-4
    ====  ==========================================  =====================  ==========

    Adopted values: the geometric centre of each quoted range, rounded (sqrt(300·400) = 346,
    sqrt(1·10) = 3.16, sqrt(30·40) = 34.6). The ranges span up to a factor of ten, so the
    uncertainty is multiplicative and the geometric centre keeps the worst-case error
    factor smallest (√10 ≈ 3.2 for K2/K4). The coefficient is dimensionless (Archard's
    volume form V = k N s / H, docs/references.md §5.1). Boundary points belong to the lower
    region (v_s = 0.2 m/s is K2, v_s = 0.7 m/s is K3, p = 0.8 H is not K1), following the
    ≤ signs of the table.

    Smoothing (optional, default off: the map as cited). A discontinuous map makes a
    linearised small-perturbation method noisy: an element whose pressure or slip
    velocity sits near a boundary jumps by a factor of ten under the 1 µm OOR. With
    ``velocity_smoothing_mps`` > 0 (``pressure_smoothing_ratio`` > 0) each step is
    replaced by a C¹ smoothstep ramp of that full width centred on the boundary
    (velocity in m/s, pressure as a fraction of H), which keeps the mean of k across the
    ramp equal to that of the step. This is a numerical choice, not part of Jendel's map.
    """

    k1: float = 350e-4
    k2: float = 3e-4
    k3: float = 35e-4
    k4: float = 3e-4
    v1_mps: float = 0.2
    v2_mps: float = 0.7
    pressure_ratio: float = 0.8
    velocity_smoothing_mps: float = 0.0
    pressure_smoothing_ratio: float = 0.0

    def __post_init__(self) -> None:
        for name in ("k1", "k2", "k3", "k4"):
            value = getattr(self, name)
            if not (value >= 0.0 and math.isfinite(value)):
                raise ValueError(f"WearMap.{name} must be a finite coefficient >= 0, got {value!r}")
        if not (0.0 <= self.v1_mps <= self.v2_mps and math.isfinite(self.v2_mps)):
            raise ValueError(
                f"WearMap velocity bounds must satisfy 0 <= v1_mps <= v2_mps, got "
                f"v1_mps={self.v1_mps!r}, v2_mps={self.v2_mps!r}"
            )
        if not (self.pressure_ratio > 0.0 and math.isfinite(self.pressure_ratio)):
            raise ValueError(f"WearMap.pressure_ratio must be > 0, got {self.pressure_ratio!r}")
        if not (self.velocity_smoothing_mps >= 0.0 and self.pressure_smoothing_ratio >= 0.0):
            raise ValueError("WearMap smoothing widths must be >= 0 (0 = the map as cited)")

    @classmethod
    def constant(cls, k: float) -> "WearMap":
        """A map with the same coefficient ``k`` everywhere: plain Archard wear."""
        return cls(k1=k, k2=k, k3=k, k4=k)

    def as_array(self) -> np.ndarray:
        """Kernel parameter array: [k1, k2, k3, k4, v1 (m/s), v2 (m/s), pressure ratio,
        velocity smoothing width (m/s), pressure smoothing width (fraction of H)]."""
        return np.array(
            [
                self.k1, self.k2, self.k3, self.k4, self.v1_mps, self.v2_mps,
                self.pressure_ratio, self.velocity_smoothing_mps, self.pressure_smoothing_ratio,
            ],
            dtype=np.float64,
        )


TABLE_INTERPOLATIONS = ("steps", "linear")
"""How a :class:`TableWearMap` reads its axes: region edges, or interpolation nodes."""


@dataclass(frozen=True, eq=False)
class TableWearMap:
    """A wear-coefficient table k(p/H, v_s), e.g. a user's calibration (file format:
    ``tramwear_cli.wear.map_file``, docs/wear_and_etc.md §1).

    ``pressure_ratios`` (p/H) and ``velocities_mps`` are increasing axes starting at 0, ``k``
    has shape (len(pressure_ratios), len(velocities_mps)). ``interpolation``:

    - ``"steps"``: the axis values are the lower edges of bands; cell (i, j) holds k for
      p/H in (r_i, r_{i+1}] and v_s in (v_j, v_{j+1}] (the first band includes 0, the last
      is open; a boundary point belongs to the lower band, as in :class:`WearMap`). The
      band edges are smoothed by C¹ ramps of full width ``velocity_smoothing_mps`` and
      ``pressure_smoothing_ratio`` (0 = steps), as :class:`WearMap` does;
    - ``"linear"``: the axis values are nodes, k is bilinear between them and constant
      beyond the last node (a continuous map; the smoothing widths are not used).
    """

    pressure_ratios: tuple
    velocities_mps: tuple
    k: tuple
    interpolation: str = "steps"
    velocity_smoothing_mps: float = 0.0
    pressure_smoothing_ratio: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        p = np.asarray(self.pressure_ratios, dtype=np.float64)
        v = np.asarray(self.velocities_mps, dtype=np.float64)
        k = np.asarray(self.k, dtype=np.float64)
        if self.interpolation not in TABLE_INTERPOLATIONS:
            raise ValueError(f"TableWearMap.interpolation must be one of {', '.join(TABLE_INTERPOLATIONS)}, "
                             f"got {self.interpolation!r}")
        for name, axis in (("pressure_ratios", p), ("velocities_mps", v)):
            if axis.ndim != 1 or axis.size < 1 or axis[0] != 0.0 or np.any(np.diff(axis) <= 0.0) \
                    or not np.all(np.isfinite(axis)):
                raise ValueError(f"TableWearMap.{name} must increase strictly from 0, got {axis.tolist()}")
        if k.shape != (p.size, v.size) or not np.all(np.isfinite(k)) or np.any(k < 0.0):
            raise ValueError(f"TableWearMap.k must be {p.size}x{v.size} finite coefficients >= 0")
        if not (self.velocity_smoothing_mps >= 0.0 and self.pressure_smoothing_ratio >= 0.0):
            raise ValueError("TableWearMap smoothing widths must be >= 0 (0 = steps)")

    def as_array(self) -> np.ndarray:
        """Kernel parameter array: [-1 (table tag), 0 steps | 1 linear, n_p, n_v, velocity
        smoothing (m/s), pressure smoothing (fraction of H), p/H axis, v axis, k row by row]."""
        p = np.asarray(self.pressure_ratios, dtype=np.float64)
        v = np.asarray(self.velocities_mps, dtype=np.float64)
        head = [-1.0, float(TABLE_INTERPOLATIONS.index(self.interpolation)), float(p.size), float(v.size),
                self.velocity_smoothing_mps, self.pressure_smoothing_ratio]
        return np.concatenate([head, p, v, np.asarray(self.k, dtype=np.float64).ravel()])


DEFAULT_WEAR_MAP = WearMap()
"""The wear map used by default everywhere (values: :class:`WearMap`)."""

DEFAULT_WEAR_PARAMS = DEFAULT_WEAR_MAP.as_array()
""":data:`DEFAULT_WEAR_MAP` as a kernel parameter array (compile-time constant in the kernels)."""

STATUS_OK = 0
STATUS_INVALID_INPUT = 1


# --------------------------------------------------------------------------------------
# Kernels
# --------------------------------------------------------------------------------------

@numba.njit(cache=True)
def _step(u, width):
    """0 for u ≤ 0, 1 for u > 0 (width 0); else a smoothstep 3t² − 2t³ over |u| < width/2."""
    if width <= 0.0:
        return 1.0 if u > 0.0 else 0.0
    if u <= -0.5 * width:
        return 0.0
    if u >= 0.5 * width:
        return 1.0
    t = u / width + 0.5
    return t * t * (3.0 - 2.0 * t)


@numba.njit(cache=True)
def _table_coefficient(ratio, v, params):
    """k of a tabulated map at p/H = ``ratio`` and sliding velocity ``v`` (layout:
    :meth:`TableWearMap.as_array`). Steps: each cell's k over its band of p/H and v, the
    band edges smoothed by smoothstep ramps of the given widths (weights sum to 1 and stay
    ≥ 0). Linear: bilinear between the nodes, constant beyond the first and last."""
    n_p = int(params[2])
    n_v = int(params[3])
    p_at = 6
    v_at = 6 + n_p
    k_at = 6 + n_p + n_v
    if params[1] == 0.0:
        wv_width = params[4]
        wp_width = params[5]
        total = 0.0
        s_p_lo = 1.0
        for i in range(n_p):
            s_p_hi = _step(ratio - params[p_at + i + 1], wp_width) if i + 1 < n_p else 0.0
            wp = s_p_lo - s_p_hi
            s_p_lo = s_p_hi
            if wp == 0.0:
                continue
            row = 0.0
            s_v_lo = 1.0
            for j in range(n_v):
                s_v_hi = _step(v - params[v_at + j + 1], wv_width) if j + 1 < n_v else 0.0
                row += (s_v_lo - s_v_hi) * params[k_at + i * n_v + j]
                s_v_lo = s_v_hi
            total += wp * row
        return total
    ip, tp = _bracket(params, p_at, n_p, ratio)
    iv, tv = _bracket(params, v_at, n_v, v)
    ip1 = ip + 1 if ip + 1 < n_p else ip
    iv1 = iv + 1 if iv + 1 < n_v else iv
    k00 = params[k_at + ip * n_v + iv]
    k01 = params[k_at + ip * n_v + iv1]
    k10 = params[k_at + ip1 * n_v + iv]
    k11 = params[k_at + ip1 * n_v + iv1]
    return (1.0 - tp) * ((1.0 - tv) * k00 + tv * k01) + tp * ((1.0 - tv) * k10 + tv * k11)


@numba.njit(cache=True)
def _bracket(params, at, n, x):
    """Node interval (index, fraction in [0, 1]) of x on the increasing axis params[at:at+n],
    clamped at both ends."""
    if n == 1 or x <= params[at]:
        return 0, 0.0
    if x >= params[at + n - 1]:
        return n - 1, 0.0
    i = 0
    while params[at + i + 1] < x:
        i += 1
    return i, (x - params[at + i]) / (params[at + i + 1] - params[at + i])


@numba.njit(cache=True)
def wear_coefficient_params_kernel(pressure, slip_velocity, hardness, params):
    """Jendel's wear coefficient k (dimensionless) for the map in ``params``.

    pressure (Pa), slip_velocity (m/s, magnitude), hardness (Pa); ``params`` as
    :meth:`WearMap.as_array` or, tagged by a negative first entry, :meth:`TableWearMap.as_array`
    (a user's table). Map: docs/references.md §5.2 after Jendel 2002. Returns NaN for a
    non-positive hardness or a negative or non-finite input (the kernel's status signal).
    """
    if not (hardness > 0.0) or not (slip_velocity >= 0.0) or not (pressure == pressure):
        return np.nan
    if math.isinf(slip_velocity) or math.isinf(pressure) or math.isinf(hardness):
        return np.nan
    if params[0] < 0.0:  # a tabulated map (TableWearMap.as_array)
        return _table_coefficient(pressure / hardness, slip_velocity, params)
    return _jendel_with_pressure(_jendel_k_low(slip_velocity, params), pressure, hardness, params)


@numba.njit(cache=True, inline="always")
def _jendel_k_low(slip_velocity, params):
    """k of Jendel's map below the K1 pressure (K2, K3, K4 by the sliding velocity). Weights of
    the regions: each _step is exactly 0 or 1 without smoothing, so the cited map is returned
    exactly (no rounding from differences of coefficients)."""
    dv = params[7]
    s1 = _step(slip_velocity - params[4], dv)   # K2 -> K3 at v1
    s2 = _step(slip_velocity - params[5], dv)   # K3 -> K4 at v2
    return params[1] * (1.0 - s1) + params[2] * (s1 - s2) + params[3] * s2


@numba.njit(cache=True, inline="always")
def _jendel_with_pressure(k_low, pressure, hardness, params):
    """k of Jendel's map at ``pressure`` given its value ``k_low`` below the K1 boundary."""
    s_p = _step(pressure - params[6] * hardness, params[8] * hardness)  # K1 above 0.8 H
    return k_low * (1.0 - s_p) + params[0] * s_p


@numba.njit(cache=True)
def wear_coefficient_kernel(pressure, slip_velocity, hardness):
    """Jendel's wear coefficient k (dimensionless) with the default map (contract kernel).

    pressure (Pa), slip_velocity (m/s), hardness (Pa). Map and adopted values:
    :class:`WearMap` (docs/references.md §5.2 after Jendel 2002, Wear 253:89-99).
    """
    return wear_coefficient_params_kernel(pressure, slip_velocity, hardness, DEFAULT_WEAR_PARAMS)


@numba.njit(cache=True)
def _wear_coefficient_array_kernel(pressure, slip_velocity, hardness, params, out):
    for n in range(out.size):
        out[n] = wear_coefficient_params_kernel(pressure[n], slip_velocity[n], hardness[n], params)


# Quadrature of the patch wear (patch_wear_params_kernel). FASTSIM (contact/fastsim.py)
# marches from the leading edge; the slip velocity of element i,
#
#     vs_i = V L_eff (|q*_i| - mu p_i) / step_i,   step_0 = dx/2, step_i = dx (i >= 1),
#
# is the backward difference of the traction over the march step I_i = [x_i, x_{i-1}]
# (x_{-1} = a_j, the leading edge): vs_i step_i / V is the sliding distance over I_i, and vs_i
# is second-order accurate at the step's midpoint, half a step upstream of the element
# centre x_i. Pairing it with the pressure at x_i over a dwell dx/V (the per-element rule
# of docs/references.md §5.3) is a first-order quadrature: error -(h/2) ∫ (dp/dx) k v_s dx, -6 % of
# the depth and -8 % of its sensitivity to N at nx = 20 on the R = 60 m tread patches, as
# the map's k(v_s) rises towards the trailing edge. Strip by strip, therefore:
#
# 1. step I_i wears k(p(c), vs_i) p(c) d_i / H with d_i = vs_i step_i / V and p(c) the
#    pressure at the step's midpoint c (quadratic through the three nearest element centres:
#    exact for FASTSIM's parabolic pressure, second order for a smooth one);
# 2. stick -> slip onset inside I_i (element i-1 adheres): FASTSIM's slip starts with a jump,
#    so only [x_i, x_b] slides, at about the next element's slip velocity v_n; the sliding
#    length is step_i vs_i / v_n and the wear k(p(c), v_n) p(c) d_i / H, c the middle of
#    [x_i, x_b] (k at the diluted velocity vs_i < v_n would be wrong by O(1) there);
# 3. the trailing half element [-a_j, x_{n-1}], which no backward difference covers, gets the
#    midpoint rule with the slip velocity extrapolated linearly (p -> 0 there: an O(h^2) term);
# 4. x_wear: each strip's maximum of the wear density (wear / sliding length) is located from
#    the steps' midpoints: parabola vertex, refined by the two neighbouring cubics blended
#    continuously (``_peak``); an onset step that is the maximum puts it at x_b.
#
# 5. pressure steps of the map inside a patch (Jendel's K1 boundary at 0.8 H, a stepped table's
#    bands): k jumps there by 10-100x over a smoothing ramp of 0.1 H, narrower than an element's
#    range of pressure on a coarse grid. An interval whose pressure range (along the strip
#    and across its width) meets a ramp therefore takes the mean of k(p) p over its rectangle
#    by 4 x 4 Gauss points, with FASTSIM's parabolic pressure (``p_peak`` gives its fall
#    across the strip); every other interval keeps k(p(c)) p(c), so patches below the ramp
#    are unchanged. Without it the flange-root patch of the R = 60 m case (FASTSIM peak
#    1.03 H, its centre in K1) changed E by 40 % of max |E| between the 12 x 6 and 48 x 24
#    grids; with it, see docs/wear_and_etc.md §2.
#
# Depth, x_wear and their sensitivities to N, xi_x, xi_y then converge at second order in nx
# (tests/wear/test_wear_patch.py; docs/wear_and_etc.md §2).

KIND_NONE = 0
KIND_SLIP = 1
KIND_ONSET = 2


@numba.njit(cache=True, inline="always")
def _pressure_at(p, xc, base, nx, i, x, inv_h):
    """Pressure at x (within the interval of element i of the strip starting at ``base``)
    by the quadratic through three neighbouring element centres, which FASTSIM spaces
    evenly (1/inv_h apart along a strip); exact for its parabolic pressure. >= 0."""
    if nx == 1:
        return p[base]
    if nx == 2:
        val = p[base] + (p[base + 1] - p[base]) * (xc[base] - x) * inv_h
        return val if val > 0.0 else 0.0
    i0 = i - 1
    if i0 < 0:
        i0 = 0
    if i0 > nx - 3:
        i0 = nx - 3
    u = (xc[base + i0] - x) * inv_h  # position in spacings from centre i0 (towards i0 + 2)
    val = (0.5 * (u - 1.0) * (u - 2.0) * p[base + i0] - u * (u - 2.0) * p[base + i0 + 1]
           + 0.5 * u * (u - 1.0) * p[base + i0 + 2])
    return val if val > 0.0 else 0.0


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


# 4-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz & Stegun 1964, Table 25.4)
_GAUSS_X = np.array([-0.8611363115940526, -0.3399810435848563,
                     0.3399810435848563, 0.8611363115940526])
_GAUSS_W = np.array([0.3478548451374538, 0.6521451548625461,
                     0.6521451548625461, 0.3478548451374538])


@numba.njit(cache=True)
def _pressure_band(params, hardness):
    """(lo, hi) pressures (Pa) between which the map's k changes with the pressure: the
    smoothed steps of Jendel's K1 boundary or of a stepped table's bands; (inf, -inf) when
    k does not step in pressure (a one-row or bilinear table)."""
    if params[0] >= 0.0:  # WearMap.as_array
        half = 0.5 * params[8] * hardness
        return params[6] * hardness - half, params[6] * hardness + half
    n_p = int(params[2])
    if params[1] != 0.0 or n_p < 2:
        return np.inf, -np.inf
    half = 0.5 * params[5] * hardness
    return params[7] * hardness - half, params[6 + n_p - 1] * hardness + half


@numba.njit(cache=True)
def _range_on_interval(f_lo, f_mid, f_hi):
    """(min, max) over an interval of the quadratic through its two ends and middle."""
    lo = min(f_lo, f_mid, f_hi)
    hi = max(f_lo, f_mid, f_hi)
    a2 = 0.5 * (f_hi + f_lo) - f_mid
    if a2 < 0.0:
        t = -(f_hi - f_lo) / (4.0 * a2)
        if -1.0 < t < 1.0:
            hi = f_mid - (f_hi - f_lo) ** 2 / (16.0 * a2)
    return lo, hi


@numba.njit(cache=True)
def _mean_kp(p, xc, base, nx, i, c, length, inv_h, u_j, du, p_peak, pc, vel, hardness,
             params, band_lo, band_hi):
    """k(p, vel) p over the sliding interval [c - length/2, c + length/2] of strip ``base``
    (point 5 of the comment block above): k(pc) pc unless the interval's pressure range meets
    the map's pressure ramp, then its mean over the rectangle by 4 x 4 Gauss points (4 x 1
    without a lateral model, ``p_peak`` = 0). u_j, du: the strip's centre and half width in
    units of the semi-axis b; the parabolic pressure falls across it by p_peak (u^2 - u_j^2)."""
    if band_lo == np.inf:  # no pressure step of the map reaches this patch
        return wear_coefficient_params_kernel(pc, vel, hardness, params) * pc
    half = 0.5 * length
    x_lo, x_hi = _range_on_interval(_pressure_at(p, xc, base, nx, i, c - half, inv_h), pc,
                                    _pressure_at(p, xc, base, nx, i, c + half, inv_h))
    u_near = 0.0 if abs(u_j) < du else abs(u_j) - du
    u_far = abs(u_j) + du
    p_hi = x_hi + p_peak * (u_j * u_j - u_near * u_near)
    p_lo = x_lo - p_peak * (u_far * u_far - u_j * u_j)
    if p_hi < band_lo or p_lo > band_hi:
        return wear_coefficient_params_kernel(pc, vel, hardness, params) * pc
    n_u = 4 if p_peak > 0.0 else 1
    jendel = params[0] >= 0.0  # then k(p, vel) splits: the velocity part once per interval
    k_low = _jendel_k_low(vel, params) if jendel else 0.0
    acc = 0.0
    for gx in range(4):
        px = _pressure_at(p, xc, base, nx, i, c + half * _GAUSS_X[gx], inv_h)
        for gu in range(n_u):
            pe = px
            w = _GAUSS_W[gx]
            if n_u > 1:
                u = u_j + du * _GAUSS_X[gu]
                pe = px - p_peak * (u * u - u_j * u_j)
                w *= 0.5 * _GAUSS_W[gu]
            if pe > 0.0:
                if jendel:
                    k = _jendel_with_pressure(k_low, pe, hardness, params)
                else:
                    k = wear_coefficient_params_kernel(pe, vel, hardness, params)
                acc += w * k * pe
    return 0.5 * acc


@numba.njit(cache=True)
def patch_wear_params_kernel(p, vs, slip, dx, xc, nx, ny, speed, hardness, p_peak, params,
                             strip_depth):
    """Local Archard wear on the FASTSIM grid of one patch, aggregated per the KTH method.

    Where the wheel slides, the depth removed from a material point is Δz = k(p, v_s)·p·v_s·Δt/H
    (docs/references.md §5.1, §5.3; Archard 1953; map Jendel 2002); adhesion does not wear. The
    integral along each strip is taken over FASTSIM's march steps with the pressure at each
    step's midpoint (second order in nx; the comment block above ``KIND_NONE``).

    Element arrays (length nx*ny, index j*nx + i; strip j across, element i along from the
    leading edge, evenly spaced along a strip as FASTSIM lays them out): p (Pa), vs (m/s, the
    slip velocity of the march step ending at the element centre), slip (1.0/0.0), dx (m),
    xc (m, forward positive). speed (m/s) rolling speed, hardness (Pa), p_peak (Pa) the peak
    of FASTSIM's parabolic pressure 2N/(pi a b), which sets its fall across a strip (0: the
    pressure is taken constant across each strip), params as :meth:`WearMap.as_array`.
    strip_depth: output array of length ny (depth per strip, m) or length 0 (not written).

    Returns (depth, x_wear, status): depth (m) = mean over the ny strips of the per-strip
    sum along the rolling direction (docs/design.md §2 step 3; docs/references.md §5.3 step 2);
    x_wear (m) = average over the strips of the position of each strip's maximum wear
    density, weighted by the strip's wear (0 when nothing wears), located between the
    steps by the parabola and cubics through the largest and its neighbours so that it
    moves continuously with the contact state (a jump by whole elements would reach the
    linearised ETC as grid-dependent phase noise). status 0 = ok, 1 = invalid input (then
    NaN, NaN).
    """
    n = nx * ny
    if (nx < 1 or ny < 1 or p.size != n or vs.size != n or slip.size != n or dx.size != n
            or xc.size != n or not (speed > 0.0) or not (hardness > 0.0)
            or (strip_depth.size != 0 and strip_depth.size != ny)):
        return np.nan, np.nan, STATUS_INVALID_INPUT
    write = strip_depth.size == ny
    rho = np.zeros(nx + 1)   # wear density of each sliding interval (depth per metre of x)
    cen = np.zeros(nx + 1)   # its position (m); index nx = trailing half interval
    kind = np.zeros(nx + 1, dtype=np.int64)
    x_onset = np.zeros(nx + 1)
    inv_vh = 1.0 / (speed * hardness)
    band_lo, band_hi = _pressure_band(params, hardness)
    if p_peak > 0.0 and p_peak < band_lo:
        band_lo = np.inf   # the whole patch lies below the map's pressure ramp
    du = 1.0 / ny
    total = 0.0
    x_sum = 0.0
    for j in range(ny):
        base = j * nx
        u_j = -1.0 + (2 * j + 1) * du   # FASTSIM's strip centre in units of b
        strip_sum = 0.0
        inv_h = 1.0 / dx[base] if dx[base] > 0.0 else 0.0
        for i in range(nx + 1):
            rho[i] = 0.0
            kind[i] = KIND_NONE
        for i in range(nx):
            e = base + i
            if p[e] != p[e] or vs[e] != vs[e]:
                return np.nan, np.nan, STATUS_INVALID_INPUT
            if not (slip[e] > 0.5 and p[e] > 0.0 and vs[e] > 0.0):
                continue
            # I_i is FASTSIM's march step: half an element from the leading edge, then
            # centre to centre
            step = 0.5 * dx[e] if i == 0 else xc[e - 1] - xc[e]
            length = step                 # sliding part of I_i (m)
            vel = vs[e]
            kd = KIND_SLIP
            if i >= 1 and slip[e - 1] < 0.5:
                # Onset inside I_i: FASTSIM's slip jumps at x_b, so [x_i, x_b] slides at about
                # the next element's velocity. Constant extrapolation: this interval carries
                # O(h) of the strip, so an O(h) velocity error costs O(h^2); a linear one
                # would pick up the falling-friction oscillation after the onset.
                kd = KIND_ONSET
                if i + 1 < nx and slip[e + 1] > 0.5 and vs[e + 1] > vel:
                    vel = vs[e + 1]
                    length = step * vs[e] / vel
            c = xc[e] + 0.5 * length
            pc = _pressure_at(p, xc, base, nx, i, c, inv_h)
            if pc <= 0.0:
                continue
            # wear density k p v / (V H) over the sliding length; its integral is
            # k p vs step / (V H) = k p (sliding distance) / H
            r = _mean_kp(p, xc, base, nx, i, c, length, inv_h, u_j, du, p_peak, pc, vel,
                         hardness, params, band_lo, band_hi) * vel * inv_vh
            strip_sum += r * length
            rho[i] = r
            cen[i] = c
            kind[i] = kd
            x_onset[i] = xc[e] + length
        if nx >= 2:
            # trailing half interval [-a_j, x_{n-1}]: midpoint rule, velocity extrapolated
            e = base + nx - 1
            if slip[e] > 0.5 and vs[e] > 0.0 and slip[e - 1] > 0.5:
                half = 0.5 * dx[e]
                step_last = xc[e - 1] - xc[e]
                step_prev = xc[e - 2] - xc[e - 1] if nx >= 3 else 0.5 * dx[e - 1]
                # linear in x through the midpoints of the last two intervals
                vt = vs[e] + (vs[e] - vs[e - 1]) * (step_last + half) / (step_last + step_prev)
                c = xc[e] - 0.5 * half
                pc = _pressure_at(p, xc, base, nx, nx - 1, c, inv_h)
                if vt > 0.0 and pc > 0.0:
                    r = _mean_kp(p, xc, base, nx, nx - 1, c, half, inv_h, u_j, du, p_peak, pc,
                                 vt, hardness, params, band_lo, band_hi) * vt * inv_vh
                    strip_sum += r * half
                    rho[nx] = r
                    cen[nx] = c
                    kind[nx] = KIND_SLIP
        if write:
            strip_depth[j] = strip_sum
        total += strip_sum
        im = -1
        rmax = 0.0
        for i in range(nx + 1):
            if kind[i] != KIND_NONE and rho[i] > rmax:
                rmax = rho[i]
                im = i
        if im >= 0:
            if kind[im] == KIND_ONSET:
                x_max = x_onset[im]   # the density is largest where sliding starts
            elif 1 <= im <= nx - 1 and kind[im - 1] == KIND_SLIP and kind[im + 1] == KIND_SLIP:
                x_max = _peak(cen, rho, kind, im, nx)
            else:
                x_max = cen[im]
            x_sum += strip_sum * x_max
    depth = total / ny
    x_wear = x_sum / total if total > 0.0 else 0.0
    return depth, x_wear, STATUS_OK


@numba.njit(cache=True)
def patch_wear_kernel(p, vs, slip, dx, xc, nx, ny, speed, hardness):
    """Contract kernel (docs/conventions.md §3): (depth, x_wear) of one patch with the
    default wear map; see :func:`patch_wear_params_kernel` for the method and sources.
    Invalid input gives (NaN, NaN)."""
    depth, x_wear, _ = patch_wear_params_kernel(
        p, vs, slip, dx, xc, nx, ny, speed, hardness, 0.0, DEFAULT_WEAR_PARAMS, np.empty(0)
    )
    return depth, x_wear


# --------------------------------------------------------------------------------------
# Python API
# --------------------------------------------------------------------------------------

def _params(wear_map: WearMap | None) -> np.ndarray:
    return DEFAULT_WEAR_PARAMS if wear_map is None else wear_map.as_array()


def wear_coefficient(pressure_pa, slip_velocity_mps, hardness_pa=DEFAULT_HARDNESS_PA,
                     wear_map: WearMap | None = None):
    """Jendel's wear coefficient k (dimensionless), vectorised over arrays.

    Parameters
    ----------
    pressure_pa : float or array, contact pressure in Pa.
    slip_velocity_mps : float or array, local sliding velocity magnitude in m/s (≥ 0).
    hardness_pa : float or array, hardness of the worn body in Pa (default
        :data:`DEFAULT_HARDNESS_PA`, 260 HB).
    wear_map : the map (default :data:`DEFAULT_WEAR_MAP`; see :class:`WearMap` for the
        regions, adopted values and sources: docs/references.md §5.2 after Jendel 2002).

    Returns a float for scalar inputs, else an array of the broadcast shape.
    """
    p, v, h = np.broadcast_arrays(
        np.asarray(pressure_pa, dtype=np.float64),
        np.asarray(slip_velocity_mps, dtype=np.float64),
        np.asarray(hardness_pa, dtype=np.float64),
    )
    if np.any(~np.isfinite(p)) or np.any(~np.isfinite(v)) or np.any(~np.isfinite(h)):
        raise ValueError("wear_coefficient: pressure, slip velocity and hardness must be finite")
    if np.any(v < 0.0):
        raise ValueError("wear_coefficient: slip_velocity_mps is a magnitude and must be >= 0")
    if np.any(h <= 0.0):
        raise ValueError("wear_coefficient: hardness_pa must be > 0 (Pa; 260 HB = 2.55e9 Pa)")
    out = np.empty(p.size, dtype=np.float64)
    _wear_coefficient_array_kernel(
        np.ascontiguousarray(p).ravel(), np.ascontiguousarray(v).ravel(),
        np.ascontiguousarray(h).ravel(), _params(wear_map), out,
    )
    if p.ndim == 0:
        return float(out[0])
    return out.reshape(p.shape)


class PatchWear(NamedTuple):
    """Wear of one contact patch for one passage of a wheel material point."""

    depth_m: float
    """Depth removed, averaged across the patch width (m)."""
    x_wear_m: float
    """Mean longitudinal position of the strips' maximum wear (m, forward positive)."""
    strip_depth_m: np.ndarray
    """Depth removed per strip (m), strip j across the patch: the lateral wear profile."""


def patch_wear(p, vs, slip, dx, xc, nx: int, ny: int, speed_mps: float,
               hardness_pa: float = DEFAULT_HARDNESS_PA,
               wear_map: WearMap | None = None, p_peak_pa: float = 0.0) -> PatchWear:
    """KTH wear of one patch from FASTSIM element arrays (see
    :func:`patch_wear_params_kernel` for the layout, method and sources). ``p_peak_pa``:
    the peak 2N/(pi a b) of FASTSIM's parabolic pressure (0: constant across each strip).

    ``dx`` may be a scalar (uniform element length, m) or an element array.
    Raises ValueError for inconsistent input.
    """
    n = int(nx) * int(ny)
    arrays = []
    for name, value in (("p", p), ("vs", vs), ("slip", slip), ("dx", dx), ("xc", xc)):
        a = np.asarray(value, dtype=np.float64)
        if name == "dx" and a.ndim == 0:
            a = np.full(n, float(a))
        a = np.ascontiguousarray(a).ravel()
        if a.size != n:
            raise ValueError(f"patch_wear: {name} has {a.size} elements, expected nx*ny = {n}")
        arrays.append(a)
    if not speed_mps > 0.0:
        raise ValueError(f"patch_wear: speed_mps must be > 0, got {speed_mps!r}")
    if not hardness_pa > 0.0:
        raise ValueError(f"patch_wear: hardness_pa must be > 0, got {hardness_pa!r}")
    if np.any(arrays[1] < 0.0):
        raise ValueError("patch_wear: vs is a slip-velocity magnitude and must be >= 0")
    strips = np.zeros(int(ny), dtype=np.float64)
    depth, x_wear, status = patch_wear_params_kernel(
        *arrays, int(nx), int(ny), float(speed_mps), float(hardness_pa), float(p_peak_pa),
        _params(wear_map), strips
    )
    if status != STATUS_OK:
        raise ValueError("patch_wear: element pressure or slip velocity is NaN")
    return PatchWear(float(depth), float(x_wear), strips)
