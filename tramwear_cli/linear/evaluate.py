"""One evaluation of the full nonlinear model at a state: accelerations and patch records.

The only place where the linear layer calls the time-domain kernel. Everything the
linearisation differentiates (accelerations, normal forces, creepages, wear depth and
position, ...) comes from this call, so the linear model is the time-domain model's own
tangent, not a second model.

The rolling angle is set directly: ``beta`` (4,) is each rim's rolling angle at the state
(the kernel's ``beta = Omega_s t + ry - ry0`` with t = 0 and ry0 chosen accordingly), and
the OOR of wheel w is the radius deviation ``oor_amp[w] cos(oor_order[w] (beta[w] + x/r))``
at the material angle of each contact point (docs/conventions.md §3).
"""

from __future__ import annotations

import math
import weakref

import numba
import numpy as np
from numba import njit

from tramwear_cli.simulation.bundles import excitation
from tramwear_cli.simulation.kernel import (MAX_PATCHES, accelerations_at, load_rail_state, reset_workspace,
                                           wheel_contact_kernel)
from tramwear_cli.simulation.setup import KernelInputs


@njit(cache=True)
def evaluate_kernel(q, v, st, ex, pm, tables, ws):
    """Accelerations (``ws.acc``) and patches (``ws.patches``, with the wear of every
    running-surface patch) of the state (q, v) at t = 0 under the excitation ``ex``."""
    reset_workspace(ws)
    accelerations_at(q, v, 0.0, ws.acc, st, ex, pm, tables, True, ws)


_ENTRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""The compiled overload per ``KernelInputs``: the linearisation calls it ≈ 500 times per case,
and the dispatcher would re-derive the numba types of every bundle field each time."""


def evaluate(inputs: KernelInputs, q: np.ndarray, v: np.ndarray, beta: np.ndarray | None = None,
             oor_amp: np.ndarray | None = None, oor_order: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(acc (n,), patches (4, MAX_PATCHES, K_SIZE), n_patches (4,))`` of the state (q, v)
    with the wear of every running-surface patch evaluated (copies)."""
    q = np.ascontiguousarray(q, dtype=np.float64)
    v = np.ascontiguousarray(v, dtype=np.float64)
    beta = np.zeros(4) if beta is None else np.asarray(beta, dtype=np.float64)
    ex = excitation(inputs.model.n_dof, oor_amp, oor_order, 0.0, inputs.spin_row @ q - beta)
    ws = inputs.workspace
    args = (q, v, inputs.structure, ex, inputs.params, inputs.tables, ws)
    entry = _ENTRY.get(inputs)
    if entry is None:
        evaluate_kernel(*args)  # compiles it or loads it from the cache
        entry = _ENTRY[inputs] = (evaluate_kernel.overloads[tuple(numba.typeof(a) for a in args)].entry_point
                                  if hasattr(evaluate_kernel, "overloads") else evaluate_kernel)
    entry(*args)
    return ws.acc.copy(), ws.patches.copy(), ws.n_patches.copy()


@njit(cache=True)
def wheel_harmonic_kernel(w, q0, v0, q_re, q_im, v_re, v_im, amplitude, order, phases, st, ex, pm, tables,
                          ws, out_re, out_im):
    """First harmonic of wheel w's patch records along q0 + Re(A (q_re + i q_im) e^{iφ}),
    v0 + Re(A (v_re + i v_im) e^{iφ}) with the OOR ``ex.oor_amp[w] cos(order (β + x/r))`` at the
    rolling angle β = φ / order, over ``phases`` phases φ (``linear.trajectory``): the sums
    Σ rec e^{-iφ} into ``out_re``, ``out_im`` (MAX_PATCHES, K_SIZE). Returns the patch count,
    -1 if it changed along the cycle."""
    n = q0.shape[0]
    reset_workspace(ws)
    rim = st.rim_map[w]
    disp = ws.disp
    vel = ws.vel
    out_re[:, :] = 0.0
    out_im[:, :] = 0.0
    qp = np.empty(n)
    vp = np.empty(n)
    count = -2
    for j in range(phases):
        phi = 2.0 * math.pi * j / phases
        c = math.cos(phi)
        s = math.sin(phi)
        for i in range(n):
            qp[i] = q0[i] + amplitude * (q_re[i] * c - q_im[i] * s)
            vp[i] = v0[i] + amplitude * (v_re[i] * c - v_im[i] * s)
        for r in range(6):
            sd = 0.0
            sv = 0.0
            for i in range(n):
                sd += rim[r, i] * qp[i]
                sv += rim[r, i] * vp[i]
            disp[r] = sd
            vel[r] = sv
        load_rail_state(qp, vp, st, ws, w)  # the rail under the wheel, on an elastic track
        beta = phi / order if order != 0.0 else 0.0
        k_used = wheel_contact_kernel(w, disp, vel, beta, 1.0, st, ex, pm, tables, True, ws)
        if count == -2:
            count = k_used
        elif k_used != count:
            return -1
        for k in range(k_used):
            for f in range(out_re.shape[1]):
                x = ws.patches[w, k, f]
                out_re[k, f] += x * c
                out_im[k, f] -= x * s
    return count


_HARMONIC_ENTRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def wheel_harmonics(inputs: KernelInputs, wheels, excited: int, order: float, q0: np.ndarray, v0: np.ndarray,
                    Q: np.ndarray, V: np.ndarray, amplitude: float, phases: int) -> dict[int, np.ndarray]:
    """For each wheel in ``wheels``: ``(2/(A·phases)) Σ_φ rec e^{-iφ}`` (complex, (n_patches,
    K_SIZE)), the first harmonic per unit amplitude of its patch records along the motion
    q0 + Re(A Q e^{iφ}), v0 + Re(A V e^{iφ}) with the OOR A cos(order (β + x/r)) on the wheel
    ``excited`` (:func:`wheel_harmonic_kernel`); None for a wheel whose patches changed."""
    q0 = np.ascontiguousarray(q0, dtype=np.float64)
    v0 = np.ascontiguousarray(v0, dtype=np.float64)
    amp = np.zeros(4)
    amp[excited] = amplitude
    orders = np.zeros(4)
    orders[excited] = order
    ex = excitation(inputs.model.n_dof, amp, orders)
    out_re = np.zeros((MAX_PATCHES, inputs.workspace.patches.shape[2]))
    out_im = np.zeros_like(out_re)
    parts = [np.ascontiguousarray(x, dtype=np.float64) for x in (Q.real, Q.imag, V.real, V.imag)]
    result = {}
    for w in wheels:
        args = (int(w), q0, v0, *parts, float(amplitude), float(order), int(phases), inputs.structure, ex,
                inputs.params, inputs.tables, inputs.workspace, out_re, out_im)
        entry = _HARMONIC_ENTRY.get(inputs)
        if entry is None:
            wheel_harmonic_kernel(*args)
            entry = _HARMONIC_ENTRY[inputs] = (
                wheel_harmonic_kernel.overloads[tuple(numba.typeof(a) for a in args)].entry_point
                if hasattr(wheel_harmonic_kernel, "overloads") else wheel_harmonic_kernel)
        count = entry(*args)
        result[int(w)] = None if count < 0 else (out_re[:count] + 1j * out_im[:count]) * (2.0 / (amplitude * phases))
    return result
