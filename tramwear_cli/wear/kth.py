"""KTH wear of one contact patch: local Archard wear on the FASTSIM grid, summed along each
strip (``wear.quadrature``) with the coefficient of a wear map (``wear.coefficient``,
``wear.wear_map``) and aggregated over the strips, with where each strip wears most
(``wear.peak``).

References
----------
[1] T. Jendel (2002), "Prediction of wheel profile wear - comparisons with field
    measurements", Wear 253, 89-99 (the map: ``wear.wear_map``).
[2] J.F. Archard (1953), "Contact and rubbing of flat surfaces", J. Appl. Phys. 24, 981;
    local form per element, docs/references.md §5.1 and §5.3.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from tramwear_cli.wear.peak import _peak
from tramwear_cli.wear.quadrature import (
    KIND_NONE,
    KIND_ONSET,
    KIND_SLIP,
    _mean_kp,
    _pressure_at,
    _pressure_band,
)
from tramwear_cli.wear.wear_map import DEFAULT_HARDNESS_PA, DEFAULT_WEAR_PARAMS, WearMap, _params

STATUS_OK = 0
STATUS_INVALID_INPUT = 1


@numba.njit(cache=True)
def patch_wear_params_kernel(p, vs, slip, dx, xc, nx, ny, speed, hardness, p_peak, params,
                             strip_depth):
    """Local Archard wear on the FASTSIM grid of one patch, aggregated per the KTH method.

    Where the wheel slides, the depth removed from a material point is Δz = k(p, v_s)·p·v_s·Δt/H
    (docs/references.md §5.1, §5.3; Archard 1953; map Jendel 2002); adhesion does not wear. The
    integral along each strip is taken over FASTSIM's march steps with the pressure at each
    step's midpoint (second order in nx; the comment block of ``wear.quadrature``).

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
