"""Readable views of a settled state: contact patches per wheel, angles of attack, force balance.

Used by ``tramwear contact`` and by the tests; everything here is derived from the settled
state, nothing is recomputed differently.
"""

from __future__ import annotations

import math

import numpy as np

from tramwear_cli.profiles.regions import region_below
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.setup import KernelInputs
from tramwear_cli.wheels import WHEELS
from tramwear_cli.units.state import SettledState


def patch_table(inputs: KernelInputs, settled: SettledState) -> list[dict]:
    """One entry per wheel with its patches (SI internally, mm/deg/N in the keys' units)."""
    wheels = []
    for w, name in enumerate(WHEELS):
        patches = []
        for k in range(int(settled.n_patches[w])):
            rec = settled.patches[w, k]
            patches.append({
                "y_wheel_mm": 1e3 * rec[L.K_S_WHEEL],
                "y_rail_mm": 1e3 * rec[L.K_S_RAIL],
                "contact_angle_deg": math.degrees(rec[L.K_DELTA]),
                "region": region_below(rec[L.K_DELTA], inputs.params.running_max_angle),
                "normal_force_n": rec[L.K_NORMAL],
                "longitudinal_creepage": rec[L.K_XI_X],
                "lateral_creepage": rec[L.K_XI_Y],
                "spin_creepage_1pm": rec[L.K_PHI],
                "semi_axis_a_mm": 1e3 * rec[L.K_A],
                "semi_axis_b_mm": 1e3 * rec[L.K_B],
                "rolling_radius_mm": 1e3 * rec[L.K_RADIUS],
                "max_pressure_mpa": 1e-6 * rec[L.K_PRESSURE],
                "lead_mm": 1e3 * rec[L.K_X_LEAD],
            })
        wheels.append({"wheel": name, "patches": patches})
    return wheels


def wheel_forces(inputs: KernelInputs, settled: SettledState) -> np.ndarray:
    """(4, 3) force of the rail on each wheel in the track frame (N)."""
    out = np.zeros((4, 3))
    side = inputs.structure.side
    for w in range(4):
        for k in range(int(settled.n_patches[w])):
            rec = settled.patches[w, k]
            d = rec[L.K_DELTA]
            out[w, 0] += rec[L.K_FX]
            out[w, 1] += rec[L.K_FY] * math.cos(d) - side[w] * rec[L.K_NORMAL] * math.sin(d)
            out[w, 2] += side[w] * rec[L.K_FY] * math.sin(d) + rec[L.K_NORMAL] * math.cos(d)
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
