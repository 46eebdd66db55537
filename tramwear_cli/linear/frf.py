"""Wear frequency response: what the OOR of one wheel does at each frequency.

For OOR on the excited wheel, per µm of OOR amplitude and at every frequency of a fine
grid: amplitude and phase of each patch's normal force, creepages, spin, wear depth and
wear angle, of the axle bridges' modal coordinates, and E(f). Phases are relative to the
radius deviation at the wheel's rolling angle (Δr = A0 cos θβ): the wear grows the OOR
(E > 0) when its part in phase with the deviation is negative (wear in the troughs), so
the table shows which response carries the wear phase.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tramwear_cli.linear.jacobian import PATCH_OUTPUTS, Linearisation
from tramwear_cli.linear.response import harmonic_response
from tramwear_cli.simulation.setup import KernelInputs
from tramwear_cli.wheels import WHEELS

PER_UM = 1.0e-6
FRF_OUTPUTS = ("normal_force_n", "creepage_x", "creepage_y", "spin_1pm", "wear_depth_m", "wear_angle_rad")


def patch_names(lin: Linearisation) -> list[str]:
    names = []
    for p in range(lin.n_patches):
        w = int(lin.patch_wheel[p])
        k = int(np.sum(lin.patch_wheel[:p] == w))
        names.append(f"{WHEELS[w]}.patch{k}")
    return names


def frf_table(lin: Linearisation, wheel: int, frequencies_hz, inputs: KernelInputs | None = None) -> pd.DataFrame:
    """One row per frequency (module docstring); complex responses as ``<name>_amp`` (per µm)
    and ``<name>_phase_deg``. With the kernel ``inputs`` the patch outputs are those along the
    motion (``linear.trajectory``), as in the ETC."""
    modal = [i for i, lab in enumerate(lin.dof_labels) if ".mode" in lab]
    names = patch_names(lin)
    rows = []
    for f in np.asarray(frequencies_hz, dtype=float):
        resp = harmonic_response(lin, wheel, 2 * np.pi * f / lin.rolling_rate[wheel], inputs)
        row = {"frequency_hz": f, "order": resp.order, "evolution_tendency": resp.tendency(wheel),
               "wear_amplitude_ratio": abs(resp.wear[wheel]),
               "wear_phase_deg": float(np.degrees(np.angle(resp.wear[wheel])) % 360.0)}
        for p, pname in enumerate(names):
            for out in FRF_OUTPUTS:
                value = PER_UM * resp.Y[p * len(PATCH_OUTPUTS) + PATCH_OUTPUTS.index(out)]
                row[f"{pname}.{out}_amp"] = abs(value)
                row[f"{pname}.{out}_phase_deg"] = float(np.degrees(np.angle(value)))
        for i in modal:
            row[f"{lin.dof_labels[i]}_amp"] = abs(PER_UM * resp.Q[i])
            row[f"{lin.dof_labels[i]}_phase_deg"] = float(np.degrees(np.angle(resp.Q[i])))
        rows.append(row)
    return pd.DataFrame(rows)


def plot_frf(table: pd.DataFrame, wheel: str, title: str = ""):
    """E(f), the excited wheel's patch responses (normal force, wear depth: amplitude and
    phase) and the bridges' modal amplitudes, stacked over frequency."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 8.0), layout="constrained")
    ax = fig.subplots(4, 1, sharex=True)
    f = table["frequency_hz"]
    ax[0].plot(f, table["evolution_tendency"], color="black", linewidth=1.0)
    ax[0].axhline(0.0, color="0.5", linewidth=0.6)
    ax[0].set_ylabel("E per revolution (–)")
    patches = sorted({c.rsplit(".", 1)[0] for c in table.columns if c.startswith(f"{wheel}.patch")})
    for pname in patches:
        ax[1].semilogy(f, table[f"{pname}.normal_force_n_amp"], label=f"{pname} N")
        ax[2].plot(f, table[f"{pname}.normal_force_n_phase_deg"], label=f"{pname} N")
        if table[f"{pname}.wear_depth_m_amp"].max() > 0:
            ax[2].plot(f, table[f"{pname}.wear_depth_m_phase_deg"], linestyle="--", label=f"{pname} wear depth")
    ax[1].set_ylabel("|δN| (N/µm)")
    ax[2].set_ylabel("phase (deg)")
    ax[2].set_yticks([-180, -90, 0, 90, 180])
    for c in table.columns:
        if ".mode" in c and c.endswith("_amp"):
            ax[3].semilogy(f, table[c], label=c[:-4])
    ax[3].set_ylabel("bridge modal amplitude (per µm)")
    ax[3].set_xlabel("excitation frequency f (Hz)")
    for a in ax[1:]:
        a.legend(fontsize=7, ncols=2)
    for a in ax:
        a.grid(True, linewidth=0.4, alpha=0.5, linestyle=":")
    ax[0].set_title(title or f"OOR on the {wheel.replace('_', ' ')} wheel", fontsize=9)
    return fig
