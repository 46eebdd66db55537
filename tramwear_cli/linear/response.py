"""Steady harmonic response of the linearised model to the OOR of one wheel, and its wear.

OOR ``A0 cos(θβ_c)`` on wheel e (β_c the material angle at a patch) is, at patch k, the
radius deviation ``Re(A0 e^{iθ c_k} e^{iωt})`` with ω = θ Ω_e (Ω_e = dβ/dt of wheel e; the
rolling angle's own response changes this input only at second order in A0), and its rate
iω times that (the normal contact damping sees it). With ``δq = Re(Q e^{iωt})`` per metre
of A0:

    (−ω² I − iω A_v − A_q) Q = b(θ),      Y = (C_q + iω C_v) Q + d(θ),
    b(θ) = Σ_k (J_k + iω J'_k) e^{iθ c_k},  d(θ) = Σ_k (G_k + iω G'_k) e^{iθ c_k}

(``linear.jacobian``). Wear per revolution on wheel m, order-θ_m Fourier coefficient
(θ_m = ω/Ω_m): each step the kernel lays patch k's depth D_k over the material angles
swept by the rolling angle β, at β + s_k (s_k = x_wear/r). Integrated over whole
revolutions in β, the coefficient is ``(1/πN) ∫ D_k e^{−iθ(β + s_k)} dβ``, whose first-order
part is

    Ŵ_m = Σ_k e^{−iθ_m s_k} (δD̂_k − iθ_m D_k δŝ_k)

over the running-surface patches of wheel m: the wear depth's response and the response of
the wear position (its angle s_k, through x_wear and the rolling radius, with the load
sharing between patches in δD̂_k). The rolling angle's response cancels: a faster rim lays
the same wear faster and moves where it is laid by the same angle. E = −Re(Ŵ_e/A0)
(``etc.tendency``). With the kernel inputs given, δD̂_k and δŝ_k are the first harmonics of
the kernel's outputs along the motion (``linear.trajectory``), not C Q + d.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tramwear_cli.linear.jacobian import OUT, Linearisation
from tramwear_cli.linear.trajectory import trajectory_outputs
from tramwear_cli.simulation.setup import KernelInputs


@dataclass(eq=False)
class HarmonicResponse:
    """Response per metre of OOR amplitude at one frequency (complex amplitudes)."""

    frequency_hz: float
    order: float            # θ on the excited wheel (ω / Ω_e)
    Q: np.ndarray           # (n,) coordinates
    Y: np.ndarray           # (m,) patch outputs
    wear: np.ndarray        # (4,) Ŵ_m per metre of OOR (dimensionless)
    orders: np.ndarray      # (4,) θ_m = ω / Ω_m

    def tendency(self, wheel: int) -> float:
        return float(-self.wear[wheel].real)


def dynamic_matrix(lin: Linearisation, omega: float) -> np.ndarray:
    n = lin.A_q.shape[0]
    return -omega * omega * np.eye(n) - 1j * omega * lin.A_v - lin.A_q


def harmonic_response(lin: Linearisation, wheel: int, order: float,
                      inputs: KernelInputs | None = None) -> HarmonicResponse:
    """Response to the OOR of (possibly fractional) ``order`` on ``wheel`` (module docstring).
    With the kernel ``inputs`` the outputs Y are the kernel's own along the motion Q
    (``linear.trajectory``: the wear position is not differentiable at a root-contact
    state), else the Jacobians' ``(C_q + iω C_v) Q + d``."""
    omega = order * lin.rolling_rate[wheel]
    b, d = lin.input_vectors(wheel, order)
    Q = np.linalg.solve(dynamic_matrix(lin, omega), b)
    if inputs is not None:
        Y = trajectory_outputs(lin, inputs, wheel, order, Q)
    else:
        Y = (lin.C_q + 1j * omega * lin.C_v) @ Q + d
    orders = omega / lin.rolling_rate
    wear = np.array([wheel_wear(lin, Y, m, orders[m]) for m in range(4)])
    return HarmonicResponse(frequency_hz=omega / (2 * np.pi), order=float(order), Q=Q, Y=Y,
                            wear=wear, orders=orders)


def wheel_wear(lin: Linearisation, Y: np.ndarray, wheel: int, order: float) -> complex:
    """Ŵ of ``wheel`` at ``order`` from the output response Y (module docstring)."""
    total = 0j
    for p in lin.patches_of(wheel):
        depth0 = lin.y0[lin.out_index(p, "wear_depth_m")]
        if depth0 <= 0.0:   # flange flank: its wear is not laid on the circumference
            continue
        s0 = lin.y0[lin.out_index(p, "wear_angle_rad")]
        d_depth = Y[lin.out_index(p, "wear_depth_m")]
        d_angle = Y[lin.out_index(p, "wear_angle_rad")]
        total += np.exp(-1j * order * s0) * (d_depth - 1j * order * depth0 * d_angle)
    return complex(total)


def periodic_start(lin: Linearisation, amplitudes: np.ndarray, orders: np.ndarray,
                   phases: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(δq, δv)``: the steady harmonic response (module docstring) to the OOR
    ``Δr_w(β) = Σ_k A_wk cos(θ_wk β + φ_wk)`` of each wheel w at the instant where every rolling
    angle β is 0, the start of a time-domain run (``simulation.runs.run``). ``amplitudes``,
    ``orders``, ``phases``: (4, m) (m, -, rad). A run started at (q0 + δq, v0 + δv) with the OOR
    at full amplitude has only the nonlinear remainder of the response left to decay. An
    order-0 term (a constant radius offset) has no harmonic response and is left out."""
    n = lin.A_q.shape[0]
    X = np.zeros(n, dtype=complex)
    X_rate = np.zeros(n, dtype=complex)
    for w in range(4):
        for amplitude, order, phase in zip(amplitudes[w], orders[w], phases[w]):
            if amplitude == 0.0 or order == 0.0:
                continue
            omega = order * lin.rolling_rate[w]
            b, _ = lin.input_vectors(w, order)
            x = (amplitude * np.exp(1j * phase)) * np.linalg.solve(dynamic_matrix(lin, omega), b)
            X += x
            X_rate += 1j * omega * x
    return X.real, X_rate.real


def tendency_curve(lin: Linearisation, wheel: int, frequencies_hz: np.ndarray,
                   inputs: KernelInputs | None = None) -> np.ndarray:
    """E at each frequency (Hz) of OOR on ``wheel`` (own wear), orders θ = ω / Ω_e.

    The same response as :func:`harmonic_response` (with ``inputs``: the outputs along the
    motion, ``linear.trajectory``), by the modal expansion of the first-order system
    ``x' = S x + B u`` (S = [[0, I], [A_q, A_v]] = V Λ V⁻¹): ``x(ω) = V (iω − Λ)⁻¹ V⁻¹ B``,
    one eigen-decomposition for the whole curve instead of a solve per frequency (agrees with
    the direct solve to rounding, tests/linear/test_linear_response.py)."""
    f = np.asarray(frequencies_hz, dtype=float)
    n = lin.A_q.shape[0]
    k = lin.patches_of(wheel)
    worn = [p for p in k if lin.y0[lin.out_index(p, "wear_depth_m")] > 0.0]
    rows = [lin.out_index(p, name) for p in worn for name in ("wear_depth_m", "wear_angle_rad")]
    system = np.block([[np.zeros((n, n)), np.eye(n)], [lin.A_q, lin.A_v]])
    lam, V = np.linalg.eig(system)
    zeros = np.zeros((n, len(k)))
    P = np.linalg.solve(V, np.vstack([zeros, lin.J[:, k]]))          # V⁻¹ B per patch
    P_rate = np.linalg.solve(V, np.vstack([zeros, lin.J_rate[:, k]]))
    omega = 2 * np.pi * f
    order = omega / lin.rolling_rate[wheel]
    phase = np.exp(1j * order[:, None] * lin.patch_phase[k][None, :])           # (F, patches)
    i_omega = 1j * omega[:, None]
    modal = (phase @ P.T + i_omega * (phase @ P_rate.T)) / (i_omega - lam[None, :])    # (F, 2n)
    if inputs is None:
        Y = (modal @ (lin.C_q[rows] @ V[:n]).T + i_omega * (modal @ (lin.C_v[rows] @ V[:n]).T)
             + phase @ lin.G[rows][:, k].T + i_omega * (phase @ lin.G_rate[rows][:, k].T))
    else:
        Q = modal @ V[:n].T                                                      # (F, n)
        Y = np.array([trajectory_outputs(lin, inputs, wheel, o, q, (wheel,))[rows] for o, q in zip(order, Q)])
    wear = np.zeros(len(f), dtype=complex)
    for i, p in enumerate(worn):
        depth0 = lin.y0[lin.out_index(p, "wear_depth_m")]
        s0 = lin.y0[lin.out_index(p, "wear_angle_rad")]
        wear += np.exp(-1j * order * s0) * (Y[:, 2 * i] - 1j * order * depth0 * Y[:, 2 * i + 1])
    return -wear.real


__all__ = ["HarmonicResponse", "OUT", "dynamic_matrix", "harmonic_response", "periodic_start", "tendency_curve",
           "wheel_wear"]
