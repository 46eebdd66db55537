"""One wheel's contact as a function of its own inputs: the blocks of the linearisation.

The model's accelerations are linear in the state except for the contact wrenches
(``simulation.kernel._accelerations``): acc = a0 − AK q − AC v + Σ_w Bw[w] wrench_w, and on an
elastic track the rail mass under wheel w takes −wrench_w[1:3] / m_rail. Wheel w's wrench and
patch records depend on the state only through its ``WHEEL_INPUTS``:

    x_w = [rim_map[w] q (6), rim_map[w] v (6), rail mass y, z, dy/dt, dz/dt (4)]

(the rail entries zero on a rigid track) and, with an OOR, the rolling angle β. So the
Jacobians are the structure's matrices plus, per wheel, the derivatives of its contact along
the columns of ``input_map`` (state → x_w), mapped back by ``output_map`` (wrench → acc)
(``linear.jacobian.WheelBlocks``). ``wheel_contact`` evaluates one wheel's contact at x_w
with the kernel the integrator uses.
"""

from __future__ import annotations

import weakref

import numba
import numpy as np
from numba import njit

from tramwear_cli.simulation.bundles import Excitation
from tramwear_cli.simulation.kernel import reset_workspace, wheel_contact_kernel
from tramwear_cli.simulation.setup import KernelInputs

N_INPUTS = 16
DISP = slice(0, 6)
VEL = slice(6, 12)
RAIL_POSITION = slice(12, 14)
RAIL_VELOCITY = slice(14, 16)
WHEEL_INPUTS = ("ux", "uy", "uz", "rx", "ry", "rz", "vx", "vy", "vz", "wx", "wy", "wz",
                "rail_y", "rail_z", "rail_vy", "rail_vz")
"""The inputs x_w of one wheel's contact (module docstring), in order."""
ROLLING_INPUT = 4
"""The rim's turn about its axle (``ry``): the contact kernel does not read it; it acts only
through the rolling angle β, passed on its own."""


@njit(cache=True)
def wheel_contact_at_kernel(w, x, beta, st, ex, pm, tables, with_wear, ws):
    """Contact of wheel ``w`` alone at its inputs ``x`` (``WHEEL_INPUTS``) and rolling angle
    ``beta``: fills ``ws.wrench`` and ``ws.patches[w]`` and returns the patch count. ``ws`` is
    reset first (as ``linear.evaluate`` does for the whole model), so the gap cache of the
    contact search starts empty as it does there for every wheel."""
    reset_workspace(ws)
    for r in range(6):
        ws.disp[r] = x[r]
        ws.vel[r] = x[6 + r]
    for c in range(4):
        ws.rail_state[w, c] = x[12 + c]
    count = wheel_contact_kernel(w, ws.disp, ws.vel, beta, 1.0, st, ex, pm, tables, with_wear, ws)
    ws.n_patches[w] = count
    return count


_ENTRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""The compiled overload per ``KernelInputs`` (``linear.evaluate._ENTRY``: the dispatcher
would re-derive the numba types of every bundle field on each of the ≈ 100 calls)."""


def wheel_contact(inputs: KernelInputs, w: int, x: np.ndarray, beta: float, ex: Excitation,
                  with_wear: bool = True) -> tuple[np.ndarray, int]:
    """``(wrench (6,), patch count)`` of wheel ``w`` at its inputs ``x`` (a copy of the wrench;
    the patch records stay in ``inputs.workspace.patches[w]`` until the next call), with the
    wear of every running-surface patch if ``with_wear`` (it does not act on the wrench)."""
    args = (int(w), np.ascontiguousarray(x, dtype=np.float64), float(beta), inputs.structure, ex,
            inputs.params, inputs.tables, bool(with_wear), inputs.workspace)
    entry = _ENTRY.get(inputs)
    if entry is None:
        wheel_contact_at_kernel(*args)  # compiles it or loads it from the cache
        entry = _ENTRY[inputs] = (
            wheel_contact_at_kernel.overloads[tuple(numba.typeof(a) for a in args)].entry_point
            if hasattr(wheel_contact_at_kernel, "overloads") else wheel_contact_at_kernel)
    count = entry(*args)
    return inputs.workspace.wrench.copy(), int(count)


def rail_selection(inputs: KernelInputs, w: int) -> np.ndarray:
    """(2, n): the rail mass coordinates (lateral, vertical) under wheel w as rows of unit
    vectors; zero rows on a rigid track (``Structure.rail_dof`` −1)."""
    n = inputs.model.n_dof
    E = np.zeros((2, n))
    for c, j in enumerate(inputs.structure.rail_dof[w]):
        if j >= 0:
            E[c, j] = 1.0
    return E


def input_map(inputs: KernelInputs, w: int) -> tuple[np.ndarray, np.ndarray]:
    """``(Mq, Mv)``, each (16, n): x_w = Mq q + Mv v (module docstring)."""
    n = inputs.model.n_dof
    rim = inputs.structure.rim_map[w]
    rail = rail_selection(inputs, w)
    Mq, Mv = np.zeros((N_INPUTS, n)), np.zeros((N_INPUTS, n))
    Mq[DISP], Mq[RAIL_POSITION] = rim, rail
    Mv[VEL], Mv[RAIL_VELOCITY] = rim, rail
    return Mq, Mv


def output_map(inputs: KernelInputs, w: int) -> np.ndarray:
    """(n, 6): the accelerations per unit of wheel w's wrench: ``Bw[w]`` on the structure and
    the reaction −F_y, −F_z on the rail mass under the wheel (``kernel._apply_rail_reaction``)."""
    st = inputs.structure
    out = np.array(st.Bw[w], dtype=float)
    for c, j in enumerate(st.rail_dof[w]):
        if j >= 0:
            out[j, 1 + c] -= st.rail_inv_mass[w, c]
    return out


__all__ = ["DISP", "N_INPUTS", "RAIL_POSITION", "RAIL_VELOCITY", "ROLLING_INPUT", "VEL", "WHEEL_INPUTS",
           "input_map", "output_map", "rail_selection", "wheel_contact"]
