"""KTH wear model: Jendel's wear-coefficient map and local Archard wear on the FASTSIM grid.

One source of truth for the map is :data:`DEFAULT_WEAR_MAP`; the kernels read it through
the parameter array :data:`DEFAULT_WEAR_PARAMS` (layout: :meth:`WearMap.as_array`).

References
----------
[1] T. Jendel (2002), "Prediction of wheel profile wear - comparisons with field
    measurements", Wear 253, 89-99 (map after Olofsson & Telliskivi pin-on-disc data).
    Not read here; the map is taken from reference/physics.md §5.2, where the regions and
    ranges of coefficients are marked UNVERIFIED.
[2] J.F. Archard (1953), "Contact and rubbing of flat surfaces", J. Appl. Phys. 24, 981;
    local form per element, reference/physics.md §5.1 and §5.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np

# Hardness of the wheel steel.
BRINELL_TO_PA = 9.81e6
"""Brinell number (kgf/mm²) to Pa: H[Pa] ≈ HB × 9.81e6 (physics.md §5.1)."""

DEFAULT_WHEEL_HARDNESS_HB = 260.0
"""Brinell hardness of the tram wheel (tyre) steel: 260 HB.

No tram-wheel hardness is sourced in the project references (physics.md §5.2 says it
must come from the project). 260 HB is adopted as a typical value for unalloyed wheel
steel of the ER7 class (EN 13262 asks for ≥ 235 HB in the rim; recollection,
UNVERIFIED) and equals the nominal hardness of the R260 grooved-rail grade of the
baseline track (tram-data.md T6, §12.1), i.e. wheel and rail of equal hardness. Replace by
the operator's tyre specification when available."""

DEFAULT_HARDNESS_PA = DEFAULT_WHEEL_HARDNESS_HB * BRINELL_TO_PA
"""Default hardness H of the worn body, Pa: 260 HB × 9.81e6 = 2.5506 GPa (physics.md §5.1)."""


@dataclass(frozen=True)
class WearMap:
    """Jendel's wear-coefficient map (physics.md §5.2 after Jendel 2002, Wear 253:89-99).

    Regions (boundaries as commonly quoted, UNVERIFIED in physics.md):

    ====  ==========================================  =====================  ==========
    name  condition                                   range in physics.md    adopted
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
    volume form V = k N s / H, physics.md §5.1). Boundary points belong to the lower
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


DEFAULT_WEAR_MAP = WearMap()
"""The wear map used by default everywhere (values: :class:`WearMap`)."""

DEFAULT_WEAR_PARAMS = DEFAULT_WEAR_MAP.as_array()
""":data:`DEFAULT_WEAR_MAP` as a kernel parameter array (compile-time constant in the kernels)."""

N_WEAR_PARAMS = 9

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
    t = u / width + 0.5
    if t <= 0.0:
        return 0.0
    if t >= 1.0:
        return 1.0
    return t * t * (3.0 - 2.0 * t)


@numba.njit(cache=True)
def wear_coefficient_params_kernel(pressure, slip_velocity, hardness, params):
    """Jendel's wear coefficient k (dimensionless) for the map in ``params``.

    pressure (Pa), slip_velocity (m/s, magnitude), hardness (Pa); ``params`` as
    :meth:`WearMap.as_array`. Map: physics.md §5.2 after Jendel 2002. Returns NaN for a
    non-positive hardness or a negative or non-finite input (the kernel's status signal).
    """
    if not (hardness > 0.0) or not (slip_velocity >= 0.0) or not (pressure == pressure):
        return np.nan
    if math.isinf(slip_velocity) or math.isinf(pressure) or math.isinf(hardness):
        return np.nan
    # Weights of the regions: each _step is exactly 0 or 1 without smoothing, so the
    # cited map is returned exactly (no rounding from differences of coefficients).
    dv = params[7]
    s1 = _step(slip_velocity - params[4], dv)   # K2 -> K3 at v1
    s2 = _step(slip_velocity - params[5], dv)   # K3 -> K4 at v2
    k_low = params[1] * (1.0 - s1) + params[2] * (s1 - s2) + params[3] * s2
    s_p = _step(pressure - params[6] * hardness, params[8] * hardness)  # K1 above 0.8 H
    return k_low * (1.0 - s_p) + params[0] * s_p


@numba.njit(cache=True)
def wear_coefficient_kernel(pressure, slip_velocity, hardness):
    """Jendel's wear coefficient k (dimensionless) with the default map (contract kernel).

    pressure (Pa), slip_velocity (m/s), hardness (Pa). Map and adopted values:
    :class:`WearMap` (physics.md §5.2 after Jendel 2002, Wear 253:89-99).
    """
    return wear_coefficient_params_kernel(pressure, slip_velocity, hardness, DEFAULT_WEAR_PARAMS)


@numba.njit(cache=True)
def _wear_coefficient_array_kernel(pressure, slip_velocity, hardness, params, out):
    for n in range(out.size):
        out[n] = wear_coefficient_params_kernel(pressure[n], slip_velocity[n], hardness[n], params)


@numba.njit(cache=True)
def patch_wear_params_kernel(p, vs, slip, dx, xc, nx, ny, speed, hardness, params, strip_depth):
    """Local Archard wear on the FASTSIM grid of one patch, aggregated per the KTH method.

    In every slipping element (slip > 0.5, p > 0) the depth removed from a wheel material
    point crossing it is Δz = k(p, v_s)·p·v_s·Δt/H with Δt = dx/speed, the time the point
    spends in the element (physics.md §5.3 step 1: Δz = k p |s| Δx / H with v_s = V|s|;
    Archard 1953; map Jendel 2002). Adhesion elements do not wear.

    Element arrays (length nx*ny, index j*nx + i; strip j across, element i along from the
    leading edge): p (Pa), vs (m/s), slip (1.0/0.0), dx (m), xc (m, forward positive).
    speed (m/s) rolling speed, hardness (Pa), params as :meth:`WearMap.as_array`.
    strip_depth: output array of length ny (depth per strip, m) or length 0 (not written).

    Returns (depth, x_wear, status): depth (m) = mean over the ny strips of the per-strip
    sum along the rolling direction (DESIGN.md §2 step 3; physics.md §5.3 step 2);
    x_wear (m) = average over the strips of the position of each strip's maximum wear,
    weighted by the strip's wear (0 when nothing wears); the maximum is located between
    element centres by the parabola through the largest element and its neighbours. Both
    make x_wear move continuously with the contact state: a plain average of element
    centres jumps whenever the maximum changes element or a strip starts wearing, and the
    ETC (a linearisation) picks those jumps up as grid-dependent phase noise.
    status 0 = ok, 1 = invalid input (then NaN, NaN).
    """
    n = nx * ny
    if (nx < 1 or ny < 1 or p.size != n or vs.size != n or slip.size != n or dx.size != n
            or xc.size != n or not (speed > 0.0) or not (hardness > 0.0)
            or (strip_depth.size != 0 and strip_depth.size != ny)):
        return np.nan, np.nan, STATUS_INVALID_INPUT
    write = strip_depth.size == ny
    total = 0.0
    x_sum = 0.0
    for j in range(ny):
        strip_sum = 0.0
        dz_max = 0.0
        i_max = -1
        dz_prev = 0.0   # wear of the element before the maximum
        dz_next = 0.0   # wear of the element after the maximum
        dz_last = 0.0   # wear of the previous element
        for i in range(nx):
            e = j * nx + i
            pe = p[e]
            ve = vs[e]
            if pe != pe or ve != ve:
                return np.nan, np.nan, STATUS_INVALID_INPUT
            dz = 0.0
            if slip[e] > 0.5 and pe > 0.0 and ve > 0.0:
                k = wear_coefficient_params_kernel(pe, ve, hardness, params)
                dz = k * pe * ve * (dx[e] / speed) / hardness
                strip_sum += dz
            if dz > dz_max:
                dz_max = dz
                i_max = i
                dz_prev = dz_last
                dz_next = 0.0
            elif i == i_max + 1:
                dz_next = dz
            dz_last = dz
        if write:
            strip_depth[j] = strip_sum
        total += strip_sum
        if i_max >= 0:
            # Position of the strip's maximum wear, refined between element centres by the
            # parabola through the maximum and its neighbours (so it moves continuously with
            # the contact state instead of jumping by whole elements), weighted by the strip's
            # wear in the average over the strips (a strip that barely wears moves it little).
            e = j * nx + i_max
            x_max = xc[e]
            if 0 < i_max < nx - 1:
                den = dz_prev - 2.0 * dz_max + dz_next
                if den < 0.0:
                    t = 0.5 * (dz_prev - dz_next) / den
                    if t > 0.5:
                        t = 0.5
                    elif t < -0.5:
                        t = -0.5
                    x_max -= t * dx[e]  # element index grows backwards (towards -x)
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
        p, vs, slip, dx, xc, nx, ny, speed, hardness, DEFAULT_WEAR_PARAMS, np.empty(0)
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
        regions, adopted values and sources: physics.md §5.2 after Jendel 2002).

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
               wear_map: WearMap | None = None) -> PatchWear:
    """KTH wear of one patch from FASTSIM element arrays (see
    :func:`patch_wear_params_kernel` for the layout, method and sources).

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
        *arrays, int(nx), int(ny), float(speed_mps), float(hardness_pa), _params(wear_map), strips
    )
    if status != STATUS_OK:
        raise ValueError("patch_wear: element pressure or slip velocity is NaN")
    return PatchWear(float(depth), float(x_wear), strips)
