"""Geometry of a constant-radius curve seen from the track-following frame.

The frame's origin is on the track centre line under the bogie centre, x tangent to the
centre line; the curve bends left for R > 0 (docs/conventions.md §1). A point of the centre
line at arc position ≈ x lies at the lateral offset dy and is turned by dpsi: exact circle
y = R − sign(R)·√(R² − x²), ψ = arcsin(x/R), written with the curvature κ = 1/R in a form that
is exact and stable down to straight track (κ = 0): dy = κx²/(1 + √(1 − κ²x²)).
A wheel at (x, y, ψ) in the track frame is at y − dy and yaw ψ − dpsi relative to its rail
(both rails are concentric with the centre line; the gauge widening in tight curves is not
modelled).

A module on the ground floor (no imports from the package): the vehicle model takes the
curvature from it, the simulation's set-up the rail offsets.
"""

from __future__ import annotations

import math

import numba


@numba.njit(cache=True)
def rail_offsets_kernel(x_m: float, curvature_1pm: float) -> tuple[float, float]:
    """(dy_m, dpsi_rad) of the track centre line at ``x_m`` for curvature κ = 1/R (1/m; 0 for
    straight track). Exact circle (see module docstring). |κ x| ≥ 1 returns (nan, nan)."""
    kx = curvature_1pm * x_m
    if abs(kx) >= 1.0:
        return math.nan, math.nan
    dy = curvature_1pm * x_m * x_m / (1.0 + math.sqrt(1.0 - kx * kx))
    return dy, math.asin(kx)


def curvature(curve_radius_m: float | None) -> float:
    """κ = 1/R (1/m), 0 for straight track (``None`` or ±inf)."""
    if curve_radius_m is None or math.isinf(curve_radius_m):
        return 0.0
    if curve_radius_m == 0.0 or math.isnan(curve_radius_m):
        raise ValueError(f"curve radius must be non-zero (inf for straight track), got {curve_radius_m!r}")
    return 1.0 / curve_radius_m


def rail_offsets(x_m: float, curve_radius_m: float | None) -> tuple[float, float]:
    """Lateral position dy (m) and yaw dpsi (rad) of the track centre line at longitudinal
    position ``x_m`` relative to the track frame, for a curve of radius ``curve_radius_m``
    (m, > 0 bends left; ``None`` or inf = straight). Left curve: dy ≈ x²/(2R), dpsi ≈ x/R."""
    kappa = curvature(curve_radius_m)
    if abs(kappa * x_m) >= 1.0:
        raise ValueError(f"|x| = {abs(x_m)} m is beyond the curve radius {curve_radius_m} m")
    return rail_offsets_kernel(float(x_m), kappa)
