"""Patch outputs along the harmonic trajectory: the first harmonic of the kernel's own outputs.

The wear position of a patch (``x_wear``: the wear-weighted mean over the strips of where
each strip's wear density peaks, ``wear.peak``) is continuous but not differentiable where
the peak moves from one element or kind of interval to another. On the front outer wheel in
flange-root contact at R = 60 m the settled state sits at such a point: the derivatives of
``x_wear`` along single coordinates exist, but they do not add up to its derivative along
the motion the OOR causes (order 10: per-coordinate Jacobian gives δs = 5.7 − 3.5i rad per
metre of OOR, the kernel along the actual motion −0.16 − 4.8i, as the time domain), so
C_q Q is meaningless there. What does exist, and is what the time domain computes, is the
first harmonic of the output along the periodic motion: for a piecewise-smooth output it is
homogeneous of degree one in the amplitude (a kink contributes in proportion to it), so its
limit for a small amplitude is the output's part of the linear ETC.

The motion is the linear response itself: q0 + Re(A Q e^{iφ}), v0 + Re(iω A Q e^{iφ}) with
the OOR A cos(φ + θ c_k) at each patch (rolling angle β = φ/θ), at ``PHASES`` phases φ over
a cycle; the harmonic is ``(2/(A·PHASES)) Σ y(φ) e^{−iφ}`` (trapezoidal rule, exact for a
smooth periodic output to aliasing of the harmonics ≥ PHASES − 1).
"""

from __future__ import annotations

import numpy as np

from tramwear_cli.linear.evaluate import wheel_harmonics
from tramwear_cli.linear.jacobian import FIELDS, OUT, Linearisation, PatchMismatch
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.setup import KernelInputs

AMPLITUDE_M = 2.5e-7
"""OOR amplitude of the probing motion (m): ten times the contact search's resolution of
the contact point (≈ 2.5e-8 m, ``contact.search``) and a quarter of the ≈ 1 µm on which the
root patch's outputs curve (the KTH map's pressure ramp from 0.75 H, entered at the settled
state). At R = 60 m, E of the front wheels changes by ≤ 0.25 % of max |E| with 0.1 µm and
≤ 0.41 % with 0.5 µm (docs/linear.md)."""

PHASES = 16
"""Phases per cycle; 8 or 32 change E of the front wheels at R = 60 m by ≤ 0.011 % of max |E|."""


def trajectory_outputs(lin: Linearisation, inputs: KernelInputs, wheel: int, order: float,
                       Q: np.ndarray, wheels=range(4), *, amplitude: float = AMPLITUDE_M,
                       phases: int = PHASES) -> np.ndarray:
    """Complex first harmonic, per metre of OOR, of the patch outputs (``lin.y0``'s layout) of
    ``wheels`` along the harmonic motion Q (per metre of OOR) under the OOR of ``order`` on
    ``wheel``; the rows of other wheels' patches are left 0. The wear angle s = x_wear / r
    follows from the harmonics of x_wear and r by the chain rule (exact to first order)."""
    omega = order * lin.rolling_rate[wheel]
    Y = np.zeros(len(lin.y0), dtype=complex)
    harmonics = wheel_harmonics(inputs, wheels, wheel, order, lin.q0, lin.v0, Q, 1j * omega * Q, amplitude, phases)
    for w, H in harmonics.items():
        k = lin.patches_of(w)
        if H is None or len(H) != len(k):
            raise PatchMismatch(f"the contact patches of wheel {w} changed along the OOR response")
        for j, p in enumerate(k):
            for i, f in enumerate(FIELDS):
                if f is not None:
                    Y[p * len(FIELDS) + i] = H[j, f]
            r0 = lin.y0[lin.out_index(p, "rolling_radius_m")]
            x0 = lin.y0[lin.out_index(p, "wear_position_m")]
            Y[lin.out_index(p, "wear_angle_rad")] = H[j, L.K_X_WEAR] / r0 - x0 * H[j, L.K_RADIUS] / r0**2
    return Y


__all__ = ["AMPLITUDE_M", "OUT", "PHASES", "trajectory_outputs"]
