"""The tram module's mechanical model: parameters, axle-bridge FE model and component modes,
assembly of M, C, K and the constant loads, and the vehicle-on-track modes. The model of a
scenario case is built above the scenario layer (``simulation.vehicle_case``).

    from tramwear_cli.vehicle import TramParameters, build_vehicle_model, WHEELS
    model = build_vehicle_model(TramParameters(), flexibility="D", wheelset="irw",
                                axle_stiffness_factor=1.0, speed_mps=6.245, curve_radius_m=60.0)

See docs/vehicle_model.md for the model and its parameter table.
"""

from tramwear_cli.vehicle.axle_bridge import BridgeMode, axle_bridge_modes, bridge_fe_frequencies
from tramwear_cli.vehicle.model import WHEELS, VehicleModel, build_vehicle_model
from tramwear_cli.vehicle.modes import (
    ContactStiffness,
    Mode,
    contact_stiffness_matrix,
    default_contact_stiffness,
    hertz_contact,
    vehicle_modes,
)
from tramwear_cli.vehicle.parameters import DEFAULT_PARAMETERS, TramParameters
from tramwear_cli.vehicle.statics import LinearStaticState, linear_static_state

__all__ = [
    "BridgeMode", "ContactStiffness", "DEFAULT_PARAMETERS", "LinearStaticState", "Mode", "TramParameters", "VehicleModel", "WHEELS",
    "axle_bridge_modes", "bridge_fe_frequencies", "build_vehicle_model",
    "contact_stiffness_matrix", "default_contact_stiffness", "hertz_contact", "linear_static_state",
    "vehicle_modes",
]
