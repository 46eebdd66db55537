"""Steady curving state by Newton's method on the equations of motion.

In steady curving every coordinate of the track-following frame is at rest except the
wheels' spin angles, which turn at constant rates. The unknowns are the coordinates ``q``
and the spin rates; the equations are ``q'' = 0`` (the accelerations of the full nonlinear
model, contact included) and, for spin angles coupled by a spring (solid axle), that the
spring's wind-up does not change (``K[:, spin] · rate = 0``; empty for independently
rotating wheels). The free spin angles themselves do not enter the forces; the least-squares
Newton step leaves them where they are.

Why: dynamic settling alone converges slowly through the car body's 0.6–1 Hz modes, and a
linearisation point that still drifts makes E depend on the recording window.
"""

from __future__ import annotations

import weakref
from functools import lru_cache

import numba
import numpy as np

from tramwear_cli.linear.jacobian import wheel_block_jacobians
from tramwear_cli.simulation.bundles import Excitation, excitation
from tramwear_cli.simulation.kernel import accelerations_kernel
from tramwear_cli.simulation.setup import KernelInputs

NEWTON_MAX_ITERATIONS = 30
RESIDUAL_TOL = 1.0e-6
"""Largest |acceleration| (m/s², rad/s²) accepted as steady."""


def accelerations(inputs: KernelInputs, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Accelerations of the state (q, v) without OOR (a new array; the contact patches of the
    state are left in ``inputs.workspace.patches``)."""
    args = (np.ascontiguousarray(q, dtype=np.float64), np.ascontiguousarray(v, dtype=np.float64),
            inputs.structure, _no_excitation(inputs.model.n_dof), inputs.params, inputs.tables,
            inputs.workspace)
    entry = _ENTRY.get(inputs)
    if entry is None:
        entry = _ENTRY[inputs] = _compiled(accelerations_kernel, args)
    return entry(*args).copy()


_ENTRY: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""Compiled ``accelerations_kernel`` per ``KernelInputs``. The Jacobians call it thousands of
times per case; through the dispatcher every call would re-derive the numba types of every
bundle field (0.1 ms, as much as the evaluation itself)."""


def _compiled(kernel, args):
    """The compiled overload of ``kernel`` for the types of ``args`` (the kernel itself when
    JIT is disabled)."""
    kernel(*args)  # compiles or loads it from the cache
    if not hasattr(kernel, "overloads"):
        return kernel
    return kernel.overloads[tuple(numba.typeof(a) for a in args)].entry_point


@lru_cache(maxsize=4)
def _no_excitation(n_dof: int) -> Excitation:
    return excitation(n_dof)


def steady_state(inputs: KernelInputs, q0: np.ndarray, v0: np.ndarray, *,
                 blocks: bool = True) -> tuple[np.ndarray, np.ndarray, float]:
    """Newton iteration from (q0, v0); returns (q, v, largest residual acceleration).
    ``blocks`` (default): the Jacobian from the structure's matrices and each wheel's contact
    differenced alone (``linear.jacobian.wheel_block_jacobians``: the same secants to
    rounding, at R = 60 m 0.18 s instead of 1.0 s for the 9 iterations); False: central
    differences of the whole residual (2 (n + free) evaluations of the whole model per
    iteration). Newton stops at the residual's noise, so the two end 6e-11 m apart at R = 60 m:
    the settled states' last bits differ (the time domain's E by 1.4e-6 of max |E|, the linear
    method's by up to 0.34 %, its own sensitivity to such a nudge; docs/linear.md, "Cost of a
    linearisation")."""
    model = inputs.model
    spin = np.flatnonzero(inputs.structure.bounded == 0.0)
    n = model.n_dof
    K_spin = model.K[:, spin]
    scale_k = 1.0 / max(1.0, np.abs(np.diag(model.M)).max())

    def unpack(x):
        q = x[:n].copy()
        v = np.zeros(n)
        v[spin] = x[n:]
        return q, v

    def residual(x):
        q, v = unpack(x)
        return np.concatenate([accelerations(inputs, q, v), scale_k * (K_spin @ x[n:])])

    # Start the spin rates from the rims' rolling rates: the rim-on-rubber torsion oscillates
    # during settling, and dropping its rate while keeping the hub's would change the rims'
    # rolling speed and so their longitudinal creep by far more than the equilibrium error.
    rates0 = np.zeros(len(spin))
    for w, s in enumerate(np.asarray(model.spin_dofs, dtype=int)):
        rates0[list(spin).index(s)] = (inputs.structure.rim_map[w, 4] @ v0) / inputs.structure.rim_map[w, 4, s]
    x = np.concatenate([q0, rates0])
    r = residual(x)
    merit = float(r @ r)
    steps = np.concatenate([np.full(n, 1.0e-7), np.full(len(spin), 1.0e-5)])
    for _ in range(NEWTON_MAX_ITERATIONS):
        if np.abs(r).max() < RESIDUAL_TOL:
            break
        # Central differences: with forward ones the Jacobian's error stalled Newton's method
        # at 1e-2–1e-1 m/s² where the rims' torsion balances saturated longitudinal creep
        # (friction III/IV, solid axle); central ones converge there too.
        if blocks:
            q, v = unpack(x)
            J = _block_jacobian(inputs, q, v, spin, steps, scale_k * K_spin)
        else:
            J = _difference_jacobian(residual, x, steps, len(r))
        dx = np.linalg.lstsq(J, -r, rcond=1e-12)[0]
        alpha = 1.0
        while alpha > 1.0 / 256.0:  # backtracking on the sum of squares
            x_try = x + alpha * dx
            r_try = residual(x_try)
            if float(r_try @ r_try) < merit:
                break
            alpha *= 0.5
        else:
            break
        x, r = x_try, r_try
        merit = float(r @ r)
    norm = np.abs(r).max()
    q, v = unpack(x)
    return q, v, float(norm)


def _difference_jacobian(residual, x: np.ndarray, steps: np.ndarray, rows: int) -> np.ndarray:
    """Central differences of the whole residual (``rows`` long) over every unknown."""
    J = np.empty((rows, len(x)))
    for j in range(len(x)):
        xp = x.copy()
        xm = x.copy()
        xp[j] += steps[j]
        xm[j] -= steps[j]
        J[:, j] = (residual(xp) - residual(xm)) / (2.0 * steps[j])
    return J


def _block_jacobian(inputs: KernelInputs, q: np.ndarray, v: np.ndarray, spin: np.ndarray, steps: np.ndarray,
                    K_spin_scaled: np.ndarray) -> np.ndarray:
    """Jacobian of the residual [accelerations; scaled wind-up rates] with respect to
    [q; free rates] at the same steps as :func:`_difference_jacobian`:
    [[A_q, A_v[:, spin]], [0, K_spin_scaled]] (the second row is linear)."""
    n = len(q)
    v_steps = np.zeros(n)
    v_steps[spin] = steps[n:]
    A_q, A_v = wheel_block_jacobians(inputs, q, v, steps[:n], v_steps, spin)
    return np.block([[A_q, A_v[:, spin]], [np.zeros((n, n)), K_spin_scaled]])
