"""Readable views of a settled state: contact patches per wheel, angles of attack, force balance.

Used by ``tramwear contact`` and by the tests; everything here is derived from the settled
state, nothing is recomputed differently.
"""

from __future__ import annotations

import math

import numpy as np

from tramwear_cli.profiles.regions import region_below
from tramwear_cli.simulation.records import wheel_patches
from tramwear_cli.simulation.setup import KernelInputs
from tramwear_cli.wheels import WHEELS
from tramwear_cli.units.state import SettledState


def patch_table(inputs: KernelInputs, settled: SettledState) -> list[dict]:
    """One entry per wheel with its patches (SI internally, mm/deg/N in the keys' units)."""
    wheels = []
    for w, name in enumerate(WHEELS):
        patches = []
        for rec in wheel_patches(settled.patches, settled.n_patches, w):
            patches.append({
                "y_wheel_mm": 1e3 * rec["s_wheel_m"],
                "y_rail_mm": 1e3 * rec["s_rail_m"],
                "contact_angle_deg": math.degrees(rec["contact_angle_rad"]),
                "region": region_below(rec["contact_angle_rad"], inputs.params.running_max_angle),
                "normal_force_n": rec["normal_force_n"],
                "longitudinal_creepage": rec["creepage_x"],
                "lateral_creepage": rec["creepage_y"],
                "spin_creepage_1pm": rec["spin_1pm"],
                "semi_axis_a_mm": 1e3 * rec["semi_axis_a_m"],
                "semi_axis_b_mm": 1e3 * rec["semi_axis_b_m"],
                "rolling_radius_mm": 1e3 * rec["rolling_radius_m"],
                "max_pressure_mpa": 1e-6 * rec["max_pressure_pa"],
                "lead_mm": 1e3 * rec["lead_m"],
            })
        wheels.append({"wheel": name, "patches": patches})
    return wheels


def wheel_forces(inputs: KernelInputs, settled: SettledState) -> np.ndarray:
    """(4, 3) force of the rail on each wheel in the track frame (N)."""
    out = np.zeros((4, 3))
    side = inputs.structure.side
    for w in range(4):
        for rec in wheel_patches(settled.patches, settled.n_patches, w):
            d = rec["contact_angle_rad"]
            out[w, 0] += rec["creep_force_x_n"]
            out[w, 1] += rec["creep_force_y_n"] * math.cos(d) - side[w] * rec["normal_force_n"] * math.sin(d)
            out[w, 2] += side[w] * rec["creep_force_y_n"] * math.sin(d) + rec["normal_force_n"] * math.cos(d)
    return out


def angles_of_attack_mrad(inputs: KernelInputs, settled: SettledState) -> dict:
    """Yaw of each axle bridge relative to the track tangent at its position (mrad); positive
    when the bridge's nose points to the left (towards the centre of a left-hand curve)."""
    model = inputs.model
    out = {}
    for bridge, wheel in (("front_bridge", 0), ("rear_bridge", 2)):
        yaw = settled.q[model.dof_index(f"{bridge}.yaw")]
        out[bridge] = 1e3 * (yaw - inputs.structure.rail_dpsi[wheel])
    return out


def force_balance(inputs: KernelInputs, settled: SettledState) -> dict:
    """Sum of the wheel–rail forces against the weight and the centrifugal force."""
    model = inputs.model
    forces = wheel_forces(inputs, settled)
    radius = model.curve_radius_m
    centrifugal = model.total_mass * model.speed_mps ** 2 / radius if math.isfinite(radius) else 0.0
    return {
        "lateral_contact_force_n": float(forces[:, 1].sum()),
        "centrifugal_force_n": float(centrifugal),
        "vertical_contact_force_n": float(forces[:, 2].sum()),
        "weight_n": float(model.total_mass * model.gravity),
    }
