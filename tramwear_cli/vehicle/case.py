"""Build the vehicle model of a resolved scenario case (the nested dict of ``Case.to_dict()``)."""

from __future__ import annotations

import math
from typing import Any

from tramwear_cli.profiles.geometry import HALF_CONTACT_SPACING_M
from tramwear_cli.vehicle.model import VehicleModel, build_vehicle_model
from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS, TramParameters


def cant_mm_to_rad(cant_mm: float) -> float:
    """Cant angle (rad) of a cant ``cant_mm`` (height of the outer rail over the inner, mm),
    measured over the contact-point spacing 2 L_c: sin φ = h / (2 L_c)."""
    return math.asin(cant_mm / 1000.0 / (2.0 * HALF_CONTACT_SPACING_M))


def model_from_case(case: dict[str, Any], params: TramParameters = DEFAULT_PARAMETERS) -> VehicleModel:
    """The ``VehicleModel`` of a case dict with keys vehicle.flexibility, vehicle.wheelset,
    vehicle.axle_stiffness_factor, track.curve_radius_m (None = straight), track.cant_mm and
    operation.speed_mps (resolved, m/s)."""
    vehicle = case.get("vehicle", {})
    track = case.get("track", {})
    operation = case.get("operation", {})
    return build_vehicle_model(
        params,
        flexibility=vehicle.get("flexibility", "D"),
        wheelset=vehicle.get("wheelset", "irw"),
        axle_stiffness_factor=float(vehicle.get("axle_stiffness_factor", 1.0)),
        speed_mps=float(operation["speed_mps"]),
        curve_radius_m=track.get("curve_radius_m"),
        cant_rad=cant_mm_to_rad(float(track.get("cant_mm", 0.0) or 0.0)),
    )
