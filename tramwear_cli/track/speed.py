"""Operating speed of the tram in a curve."""

from __future__ import annotations

import math

from tramwear_cli.profiles.geometry import HALF_CONTACT_SPACING_M
from tramwear_cli.vehicle.parameters import GRAVITY_MPS2

DEFAULT_LATERAL_ACCELERATION_MPS2 = 0.65
"""Uncompensated lateral acceleration that sets the curving speed (docs/design.md §3)."""

HIGH_LATERAL_ACCELERATION_MPS2 = 1.5
"""Above this uncompensated lateral acceleration (m/s²) ``validate`` and ``run`` warn before
anything runs. Trams run curves at well below it (the study's 0.65 m/s²; about 1 m/s² is an
assumed upper design value, not a cited one); far above it the flange climbs or a wheel unloads
(90 km/h at R = 60 m, 10 m/s², ends in loss of contact). The shipped speed study's 40 km/h
(2.1 m/s²) is above it on purpose, to see the trend."""

def lateral_acceleration_mps2(speed_mps: float, curve_radius_m: float | None, cant_mm: float = 0.0) -> float:
    """Uncompensated lateral acceleration (m/s²) in the track plane, for a small cant angle φ
    (cos φ ≈ 1): v²/R − g sin φ with sin φ = h / (2 L_c), h the cant (mm) over the contact-point
    spacing 2 L_c (the vehicle model's cant angle, ``simulation.vehicle_case.cant_mm_to_rad``);
    0 on straight track."""
    if curve_radius_m is None:
        return 0.0
    return speed_mps ** 2 / curve_radius_m - GRAVITY_MPS2 * cant_mm / 1000.0 / (2.0 * HALF_CONTACT_SPACING_M)


def curving_speed_mps(curve_radius_m: float, lateral_acceleration_mps2: float = DEFAULT_LATERAL_ACCELERATION_MPS2) -> float:
    """Speed (m/s) at which a curve of radius ``curve_radius_m`` (m) gives the lateral
    acceleration ``lateral_acceleration_mps2`` (m/s²) with no cant: ``v = sqrt(a R)``.

    22.5 km/h at R = 60 m and 0.65 m/s² (docs/tram_data.md C8).
    """
    if not (curve_radius_m > 0.0 and math.isfinite(curve_radius_m)):
        raise ValueError(f"curve radius must be a positive finite number of metres, got {curve_radius_m!r}")
    if lateral_acceleration_mps2 <= 0.0:
        raise ValueError(f"lateral acceleration must be positive, got {lateral_acceleration_mps2!r}")
    return math.sqrt(lateral_acceleration_mps2 * curve_radius_m)


def kmh_to_mps(speed_kmh: float) -> float:
    return speed_kmh / 3.6


def mps_to_kmh(speed_mps: float) -> float:
    return speed_mps * 3.6
