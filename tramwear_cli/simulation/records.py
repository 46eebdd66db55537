"""The kernel's patch and statistics records by name: the one decoder of ``layout.K_*`` and
``layout.S_*`` that every reader uses (``tramwear contact``, the report, the unit rows).

Names carry their SI unit; readers convert for display. A new field of a record is one slot
in ``layout`` and one entry here.
"""

from __future__ import annotations

import numpy as np

from tramwear_cli.simulation import layout as L

PATCH_FIELDS: dict[str, int] = {
    "normal_force_n": L.K_NORMAL,
    "semi_axis_a_m": L.K_A,
    "semi_axis_b_m": L.K_B,
    "creepage_x": L.K_XI_X,
    "creepage_y": L.K_XI_Y,
    "spin_1pm": L.K_PHI,
    "creep_force_x_n": L.K_FX,
    "creep_force_y_n": L.K_FY,
    "spin_moment_nm": L.K_MZ,
    "contact_angle_rad": L.K_DELTA,
    "s_wheel_m": L.K_S_WHEEL,
    "s_rail_m": L.K_S_RAIL,
    "rolling_radius_m": L.K_RADIUS,
    "lead_m": L.K_X_LEAD,
    "wear_depth_m": L.K_WEAR_DEPTH,
    "wear_position_m": L.K_X_WEAR,
    "penetration_m": L.K_PENETRATION,
    "max_pressure_pa": L.K_PRESSURE,
}
"""Patch record field (``patches[w, k, slot]``) of each name."""


def patch_record(rec: np.ndarray) -> dict[str, float]:
    """One patch record as a dict of :data:`PATCH_FIELDS` (floats, SI)."""
    return {name: float(rec[slot]) for name, slot in PATCH_FIELDS.items()}


def wheel_patches(patches: np.ndarray, n_patches: np.ndarray, wheel: int) -> list[dict[str, float]]:
    """The decoded patches of one wheel (``patches`` (4, MAX_PATCHES, K_SIZE), ``n_patches`` (4,))."""
    return [patch_record(patches[wheel, k]) for k in range(int(n_patches[wheel]))]


STAT_COLUMNS = ("normal_force_mean_n", "normal_force_min_n", "normal_force_max_n",
                "creepage_x_mean", "creepage_y_mean", "spin_mean_1pm", "patches_mean",
                "patches_max")
"""The recording statistics that the unit rows carry (``stat_values`` adds the rolling radius)."""


def stat_values(st: np.ndarray) -> dict:
    """One wheel's recording statistics (``rec.stats[w]``) as means over the recorded steps,
    the extremes as recorded; NaN for a wheel that recorded nothing."""
    c = st[L.S_COUNT]
    if c <= 0:
        return {name: float("nan") for name in STAT_COLUMNS} | {"rolling_radius_m": float("nan")}
    return {
        "normal_force_mean_n": st[L.S_N_SUM] / c,
        "normal_force_min_n": st[L.S_N_MIN],
        "normal_force_max_n": st[L.S_N_MAX],
        "creepage_x_mean": st[L.S_XI_X_SUM] / c,
        "creepage_y_mean": st[L.S_XI_Y_SUM] / c,
        "spin_mean_1pm": st[L.S_PHI_SUM] / c,
        "patches_mean": st[L.S_PATCH_SUM] / c,
        "patches_max": st[L.S_PATCH_MAX],
        "rolling_radius_m": st[L.S_RADIUS_SUM] / c,
    }
