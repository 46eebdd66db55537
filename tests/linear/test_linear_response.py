"""Linear layer against closed forms: a mass–spring–damper driven through a wheel.

The system: a body of mass m on a suspension (k, c) above a wheel whose rim touches the
rail at two patches (a tread patch and a flange-like patch, contact stiffnesses k1, k2 and
dampers c1', c2' (the kernel's normal contact damping), at the material-angle offsets c1, c2
of the OOR). The OOR Δr = A0 cos(θ(β + c_k)) at patch k pushes the rim up; the normal force
is N_k = N0_k + k_k (r_k − z) + c'_k (dr_k/dt − dz/dt), the wear depth per
passage D_k = α_k N_k and the wear position's angle s_k = s0_k + γ_k z. A fake ``evaluate``
stands for the kernel, so ``linear.jacobian`` (central differences, the per-patch
separation of the OOR input) and ``linear.response`` (the wear coefficient) are checked
against the closed-form harmonic solution

    z = Σ_k κ_k r̂_k / (k + Σ κ_k − m ω² + iωc),   r̂_k = e^{iθ c_k},  κ_k = k_k + iω c'_k,
    Ŵ = Σ_k e^{−iθ s0_k} (α_k κ_k (r̂_k − z) − iθ α_k N0_k γ_k z).
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

import tramwear_cli.linear.jacobian as J
from tramwear_cli.linear.response import harmonic_response
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.kernel import MAX_PATCHES

M, K, C = 120.0, 4.0e6, 900.0
KC = np.array([3.0e8, 1.0e8])          # contact stiffness of the two patches (N/m)
CN = np.array([3.0e4, 1.0e4])          # contact damping of the two patches (N s/m)
X_LEAD = np.array([0.004, 0.023])      # lead of the contact points (m)
RADIUS = 0.32
N0 = np.array([30.0e3, 20.0e3])
ALPHA = np.array([1.0e-12, 0.0])       # wear depth per newton; the second patch does not wear
GAMMA = np.array([40.0, 0.0])          # wear-position angle per metre of rim lift
S0 = np.array([-0.005, 0.0])
RATE = 19.5                            # rolling rate of the wheel (rad/s)


def _fake_evaluate(inputs, q, v, beta=None, oor_amp=None, oor_order=None):
    z, zd = q[0], v[0]
    beta = np.zeros(4) if beta is None else beta
    amp = 0.0 if oor_amp is None else oor_amp[0]
    order = 0.0 if oor_order is None else oor_order[0]
    patches = np.zeros((4, MAX_PATCHES, L.K_SIZE))
    force = 0.0
    for k in range(2):
        r = amp * math.cos(order * (beta[0] + X_LEAD[k] / RADIUS))
        r_rate = -amp * order * math.sin(order * (beta[0] + X_LEAD[k] / RADIUS)) * RATE
        n = N0[k] + KC[k] * (r - z) + CN[k] * (r_rate - zd)
        force += n - N0[k]
        rec = patches[0, k]
        rec[L.K_NORMAL] = n
        rec[L.K_WEAR_DEPTH] = ALPHA[k] * n
        rec[L.K_RADIUS] = RADIUS
        rec[L.K_X_LEAD] = X_LEAD[k]
        rec[L.K_X_WEAR] = RADIUS * (S0[k] + GAMMA[k] * z)
    acc = np.array([(-K * z - C * zd + force) / M])
    return acc, patches, np.array([2, 0, 0, 0])


@pytest.fixture
def lin(monkeypatch):
    monkeypatch.setattr(J, "evaluate", _fake_evaluate)
    inputs = SimpleNamespace(params=SimpleNamespace(spin_rate=RATE, r0=RADIUS), spin_row=np.zeros((4, 1)), model=SimpleNamespace(dof_labels=("body.z",)),
                             structure=SimpleNamespace(rim_map=np.zeros((4, 6, 1))))
    # the fake stands for the whole model's evaluate: difference it (the default per-wheel blocks
    # need the kernel; tests/test_linear_blocks.py checks them against this path)
    return J.linearise_state(inputs, np.zeros(1), np.zeros(1), blocks=False)


def _closed_form(order: float):
    omega = order * RATE
    r = np.exp(1j * order * X_LEAD / RADIUS)
    kappa = KC + 1j * omega * CN
    z = np.sum(kappa * r) / (K + KC.sum() - M * omega**2 + 1j * omega * (C + CN.sum()))
    wear = np.sum(np.exp(-1j * order * S0) * (ALPHA * kappa * (r - z) - 1j * order * ALPHA * N0 * GAMMA * z))
    return z, wear


@pytest.mark.parametrize("order", [1.0, 7.3, 17.0, 31.5, 45.0])
def test_response_equals_closed_form(lin, order):
    resp = harmonic_response(lin, 0, order)
    z, wear = _closed_form(order)
    assert resp.Q[0] == pytest.approx(z, rel=1e-6)
    assert resp.wear[0] == pytest.approx(wear, rel=1e-6)
    assert resp.frequency_hz == pytest.approx(order * RATE / (2 * math.pi))
    n_hat = (KC[0] + 1j * order * RATE * CN[0]) * (np.exp(1j * order * X_LEAD[0] / RADIUS) - z)
    assert resp.Y[lin.out_index(0, "normal_force_n")] == pytest.approx(n_hat, rel=1e-6)


def test_patches_are_separated(lin):
    """The per-patch input derivatives: a radius deviation at patch k acts through k_k alone,
    its rate through c'_k alone."""
    assert lin.J[0] == pytest.approx(KC / M, rel=1e-6)
    assert lin.J_rate[0] == pytest.approx(CN / M, rel=1e-6)
    assert lin.patch_phase == pytest.approx(X_LEAD / RADIUS)


def test_resonance_frequency(lin):
    """|z| peaks at the undamped natural frequency sqrt((k + Σk_c)/m) (light damping)."""
    f_n = math.sqrt((K + KC.sum()) / M) / (2 * math.pi)
    orders = np.linspace(0.5, 2 * f_n * 2 * math.pi / RATE, 4001)
    amps = [abs(harmonic_response(lin, 0, o).Q[0]) for o in orders]
    f_peak = orders[int(np.argmax(amps))] * RATE / (2 * math.pi)
    assert f_peak == pytest.approx(f_n, rel=2e-3)
