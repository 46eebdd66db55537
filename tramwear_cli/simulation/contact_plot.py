"""Figure of the settled contact patches on the wheel and rail profiles (``tramwear contact --plot``)."""

from __future__ import annotations

from typing import Any


def plot_contact_patches(case: dict[str, Any], result: dict[str, Any]):
    """One panel per wheel: the rail head and the wheel profile (profile coordinates, mm,
    + towards the field side), each patch marked on the rail and on the wheel with its
    normal force and contact angle. Returns the Figure."""
    import matplotlib.pyplot as plt
    import numpy as np

    from tramwear_cli.profiles import load_rail_profile, load_wheel_profile

    wheel = load_wheel_profile(case["contact"]["wheel_profile"])
    rail = load_rail_profile(case["contact"]["rail_profile"])
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True, sharey=True, constrained_layout=True)
    for ax, entry in zip(axes.ravel(), result["wheels"]):
        ax.plot(1e3 * rail.s, 1e3 * rail.value, color="0.35", lw=1.5, label="rail")
        ax.plot(1e3 * wheel.s, -1e3 * wheel.value, color="tab:blue", lw=1.2, label="wheel (nominal position)")
        for p in entry["patches"]:
            s_w, s_r = p["y_wheel_mm"], p["y_rail_mm"]
            z_w = -1e3 * float(np.interp(1e-3 * s_w, wheel.s, wheel.value))
            z_r = 1e3 * float(np.interp(1e-3 * s_r, rail.s, rail.value))
            ax.plot([s_r], [z_r], "o", color="tab:red", ms=6)
            ax.plot([s_w], [z_w], "x", color="tab:red", ms=7)
            ax.annotate(f"{p['normal_force_n'] / 1e3:.1f} kN, {p['contact_angle_deg']:.0f}°",
                        (s_r, z_r), xytext=(6, -14), textcoords="offset points", fontsize=8, color="tab:red")
        ax.set_title(entry["wheel"].replace("_", " "))
        ax.grid(True, lw=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("lateral profile coordinate (mm, + field side)")
    for ax in axes[:, 0]:
        ax.set_ylabel("height (mm)")
    axes[0, 0].legend(loc="lower left", fontsize=8)
    axes[0, 0].set_xlim(-60, 60)
    axes[0, 0].set_ylim(-30, 10)
    aoa = result["angle_of_attack_mrad"]
    fig.suptitle(f"Settled contact, case {result['case_id']}: angle of attack front {aoa['front_bridge']:+.1f} mrad, "
                 f"rear {aoa['rear_bridge']:+.1f} mrad  (o rail point, x wheel point)", fontsize=10)
    return fig
