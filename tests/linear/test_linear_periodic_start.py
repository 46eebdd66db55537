"""The start of an OOR run on the linear steady response (``solver.unit_start: linear``).

Reference: the linearised model's steady harmonic response q0 + Re(A Q e^{iωt}) itself
(``linear.response``), which the time domain must follow from the first step when it starts
there, to the small nonlinear and discretisation remainder; started at rest with the OOR
switched on at once, it departs from it by the order of the response (the free vibration that
``solver.unit_start: rest`` waits out)."""

import numpy as np
import pytest

from tramwear_cli.linear.response import dynamic_matrix, periodic_start
from tramwear_cli.simulation.runs import run

ORDER = 27.0
AMPLITUDE_M = 1.0e-6


def _largest_departure(r60_linear, q0, v0, amp, orders, Q, wheel, omega, cycles=2, chunk=25):
    """Largest |rim displacement − linear prediction| of the excited rim's translations over
    ``cycles`` periods, relative to the predicted amplitude."""
    inputs, lin = r60_linear.inputs, r60_linear.lin
    rim = inputs.structure.rim_map[wheel][:3]
    spin0 = inputs.spin_row @ q0       # the rolling angles' reference: β = 0 at the start
    q, v, t, worst = q0, v0, 0.0, 0.0
    for _ in range(int(round(cycles * 2 * np.pi / omega / inputs.dt / chunk))):
        out = run(inputs, q, v, chunk, oor_amp=amp, oor_order=orders, spin_row0=spin0, t_start=t)
        assert out.ok
        q, v, t = out.q, out.v, t + chunk * inputs.dt
        predicted = rim @ (lin.q0 + (Q * np.exp(1j * omega * t)).real)
        worst = max(worst, float(np.abs(rim @ q - predicted).max()))
    return worst / float(np.abs(rim @ Q).max())


@pytest.mark.parametrize("wheel", [0, 1])
def test_a_run_started_on_the_linear_response_follows_it(r60_linear, wheel):
    lin = r60_linear.lin
    amp, orders = np.zeros(4), np.full(4, ORDER)
    amp[wheel] = AMPLITUDE_M
    dq, dv = periodic_start(lin, amp[:, None], orders[:, None], np.zeros((4, 1)))
    omega = ORDER * lin.rolling_rate[wheel]
    b, _ = lin.input_vectors(wheel, ORDER)
    Q = AMPLITUDE_M * np.linalg.solve(dynamic_matrix(lin, omega), b)
    on_response = _largest_departure(r60_linear, lin.q0 + dq, lin.v0 + dv, amp, orders, Q, wheel, omega)
    at_rest = _largest_departure(r60_linear, lin.q0, lin.v0, amp, orders, Q, wheel, omega)
    assert on_response < 0.01, on_response      # 0.2 % on the front outer wheel
    assert at_rest > 0.5, at_rest               # the free vibration of switching the OOR on


def test_the_start_adds_the_harmonics_of_every_wheel(r60_linear):
    """Linear superposition: the start of two harmonics on two wheels, one with a phase, is the
    sum of the starts of each; a phase of π/2 is a quarter period later (i Q)."""
    lin = r60_linear.lin
    a = np.zeros((4, 1)); a[0] = 1e-6
    b = np.zeros((4, 1)); b[1] = 2e-6
    orders = np.full((4, 1), 12.0)
    zero = np.zeros((4, 1))
    qa, va = periodic_start(lin, a, orders, zero)
    qb, vb = periodic_start(lin, b, orders, zero)
    qab, vab = periodic_start(lin, np.hstack([a, b]), np.hstack([orders, orders]), np.hstack([zero, zero]))
    assert np.allclose(qab, qa + qb, rtol=1e-12, atol=1e-18) and np.allclose(vab, va + vb, rtol=1e-12, atol=1e-15)
    # cos(θβ + π/2) = −sin(θβ): the response at the start is −Im of the phase-0 one's complex amplitude
    omega = 12.0 * lin.rolling_rate[0]
    b0, _ = lin.input_vectors(0, 12.0)
    Q = 1e-6 * np.linalg.solve(dynamic_matrix(lin, omega), b0)
    q_quarter, _ = periodic_start(lin, a, orders, np.full((4, 1), np.pi / 2))
    assert np.allclose(q_quarter, -Q.imag, rtol=1e-9, atol=1e-20)
