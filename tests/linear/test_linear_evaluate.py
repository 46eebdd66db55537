"""``linear.evaluate`` against references outside it (R = 60 m, the Newton steady state of
``r60_linear`` in tests/conftest.py, and the static estimate).

``evaluate``:
- its accelerations are the ones the time-domain integrator steps with: one velocity-Verlet
  step of ``simulation.runs.run`` moves q by dt v + dt²/2 a, so a follows from the step the
  integrator took (another entry into the kernel, without wear, the rolling angle set by
  the run's own ``spin_row0`` rule);
- lifted off the rails the model is its linear structure, a0 − AK q − AC v (numpy, dense);
- a constant OOR of amplitude A is a radius increase: every patch carries the normal force it
  carries with its rim lowered by A (a physical identity of a surface of revolution, reached
  here through the contact search instead of the OOR);
- the OOR is read at the material angle β + c_k (docs/conventions.md §3): at β = −c_k patch k
  sees the full +A, at β = π/θ − c_k the full −A; no amplitude is no OOR.

``wheel_harmonics``:
- it is the discrete Fourier coefficient of ``evaluate``'s records at the 16 points of the
  cycle (the whole model's evaluation, summed with numpy), with the OOR alone or with a motion;
- along a small motion it is the derivative along that motion, the central difference of
  ``evaluate`` in q and v (V = iωQ: the velocity in quadrature);
- the opposite motion gives the opposite harmonic, no motion and no OOR none, and a motion
  that lifts the wheel (its patches change along the cycle) None.
"""

import numpy as np
import pytest

from tramwear_cli.linear.evaluate import evaluate, wheel_harmonics
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.runs import run
from tramwear_cli.units.settle import STEADY_RESIDUAL_TOL, static_estimate

A = 2.5e-7       # amplitude of the probing motion (m), as linear.trajectory's
PHASES = 16


@pytest.fixture(scope="module")
def state(r60_linear):
    """(inputs, q, v, patches, counts) at the Newton steady state."""
    inputs, lin = r60_linear.inputs, r60_linear.lin
    _, patches, counts = evaluate(inputs, lin.q0, lin.v0)
    return inputs, lin.q0, lin.v0, patches, counts


def _rim_direction(inputs, w, rim_motion):
    """Coordinates moving rim w by ``rim_motion`` ([ux, uy, uz, rx, ry, rz]): the least-norm
    solution of rim_map[w] d = rim_motion (rim_map[w] has full row rank)."""
    rim_map = inputs.structure.rim_map[w]
    rim_motion = np.asarray(rim_motion, dtype=float)
    d = np.linalg.lstsq(rim_map, rim_motion, rcond=None)[0]
    assert np.abs(rim_map @ d - rim_motion).max() <= 1e-12 * np.abs(rim_motion).max()
    return d


def _single(w, amplitude, order):
    amp, orders = np.zeros(4), np.zeros(4)
    amp[w], orders[w] = amplitude, order
    return amp, orders


# --------------------------------------------------------------------------------------------
# evaluate


@pytest.mark.parametrize("where", ["steady", "static"])
def test_accelerations_are_those_the_integrator_steps_with(state, where):
    """One Verlet step from (q, v): q1 = q + dt v + dt²/2 a(q, v), so 2 (q1 − q − dt v)/dt² is
    the integrator's acceleration at the start (``integrate_kernel``: no wear, the rolling
    angle from ``run``'s ``spin_row0``). Both with an OOR of order 7 at rolling angles β
    (``run`` takes spin_row0 = ry − β, so that its β = Ω t + ry − ry0 is β at t = 0). Rounding
    of q1 − q leaves ≈ 1e-8 m/s² at dt = 4e-5 s."""
    inputs, q, v, _, _ = state
    if where == "static":
        q, v = static_estimate(inputs), np.zeros_like(q)
    dt = inputs.dt
    beta = np.array([0.3, -1.1, 2.0, 0.7])
    amp, orders = np.full(4, 1e-6), np.full(4, 7.0)
    for oor in ({}, dict(oor_amp=amp, oor_order=orders, spin_row0=inputs.spin_row @ q - beta)):
        out = run(inputs, q, v, 1, **oor)
        assert out.ok
        a_step = 2.0 * (out.q - q - dt * v) / dt**2
        acc, _, _ = evaluate(inputs, q, v, beta, amp, orders) if oor else evaluate(inputs, q, v)
        assert np.abs(acc - a_step).max() < 1e-6 + 1e-9 * np.abs(acc).max()


def test_the_newton_state_is_at_rest(state):
    """At the state Newton's method returned (its residual, ``linear.steady``, is the
    kernel's accelerations without wear) the bounded coordinates' accelerations are below
    the acceptance ``STEADY_RESIDUAL_TOL``; the static estimate is far from it."""
    inputs, q, v, _, _ = state
    bounded = inputs.structure.bounded != 0.0
    acc, _, _ = evaluate(inputs, q, v)
    assert np.abs(acc[bounded]).max() < STEADY_RESIDUAL_TOL
    acc_static, _, _ = evaluate(inputs, static_estimate(inputs), np.zeros_like(q))
    assert np.abs(acc_static[bounded]).max() > 1e3 * STEADY_RESIDUAL_TOL


def test_lifted_off_the_rails_the_model_is_its_linear_structure(state):
    """Every rim raised by 1 cm: no patch, and the accelerations are M⁻¹(f − K q − C v) from
    the structure's dense matrices (the kernel uses their sparse lists)."""
    inputs, q, v, _, _ = state
    st = inputs.structure
    up = np.linalg.lstsq(np.vstack(list(st.rim_map)), np.tile([0.0, 0.0, 0.01, 0.0, 0.0, 0.0], 4), rcond=None)[0]
    lifted = q + up
    acc, _, counts = evaluate(inputs, lifted, v)
    assert counts.tolist() == [0, 0, 0, 0]
    reference = st.a0 - st.AK @ lifted - st.AC @ v
    assert np.abs(acc - reference).max() < 1e-12 * np.abs(reference).max()


@pytest.mark.parametrize("w", range(4))
def test_a_constant_oor_is_the_rim_lowered_by_its_amplitude(state, w):
    """OOR of order 0: the radius grows by A everywhere, the wheel's surface moves down by A
    at the contact, as it does when the rim is lowered by A. Each patch's normal force rises
    by the same amount both ways (measured to 1e-10 of the rise, also on the front outer
    wheel's 47° flange-root patch)."""
    inputs, q, v, patches, counts = state
    amp, orders = _single(w, 1e-6, 0.0)
    _, with_oor, n_oor = evaluate(inputs, q, v, None, amp, orders)
    _, lowered, n_low = evaluate(inputs, q + _rim_direction(inputs, w, [0, 0, -1e-6, 0, 0, 0]), v)
    assert n_oor[w] == n_low[w] == counts[w] >= 1
    rise_oor = with_oor[w, :counts[w], L.K_NORMAL] - patches[w, :counts[w], L.K_NORMAL]
    rise_low = lowered[w, :counts[w], L.K_NORMAL] - patches[w, :counts[w], L.K_NORMAL]
    assert np.all(rise_low > 0.0)
    assert rise_oor == pytest.approx(rise_low, rel=1e-6)


@pytest.mark.parametrize("w, order", [(0, 10.0), (1, 10.0), (1, 3.5)])
def test_the_oor_is_read_at_the_material_angle(state, w, order):
    """A cos(θ(β + c_k)), c_k = x_lead / r: at the rolling angle β = −c_k patch k sees +A (and
    no rate), at β = π/θ − c_k it sees −A, as under the constant OOR of ±A (previous test's
    route); the records repeat after a rolling angle of 2π/θ."""
    inputs, q, v, patches, counts = state
    for k in range(counts[w]):
        c_k = patches[w, k, L.K_X_LEAD] / patches[w, k, L.K_RADIUS]
        for shift, sign in ((0.0, 1.0), (np.pi / order, -1.0)):
            beta = np.zeros(4)
            beta[w] = shift - c_k
            _, at_angle, _ = evaluate(inputs, q, v, beta, *_single(w, 1e-6, order))
            _, constant, _ = evaluate(inputs, q, v, None, *_single(w, sign * 1e-6, 0.0))
            assert at_angle[w, k, L.K_NORMAL] == pytest.approx(constant[w, k, L.K_NORMAL], rel=1e-9)
            beta[w] += 2.0 * np.pi / order
            _, turned, _ = evaluate(inputs, q, v, beta, *_single(w, 1e-6, order))
            assert turned[w, k, L.K_NORMAL] == pytest.approx(at_angle[w, k, L.K_NORMAL], rel=1e-9)


def test_no_amplitude_is_no_oor(state):
    """Orders and rolling angles without amplitude leave every record as without OOR."""
    inputs, q, v, patches, counts = state
    acc0, _, _ = evaluate(inputs, q, v)
    acc, records, n = evaluate(inputs, q, v, np.array([0.4, 1.0, -2.0, 3.0]), np.zeros(4), np.full(4, 12.0))
    assert np.array_equal(n, counts)
    assert np.array_equal(acc, acc0)
    assert np.array_equal(records, patches)


def test_the_results_are_copies(state):
    """(acc, patches, n_patches) are the caller's: a later evaluation does not change them."""
    inputs, q, v, patches, counts = state
    acc, records, n = evaluate(inputs, q, v)
    kept = acc.copy(), records.copy(), n.copy()
    evaluate(inputs, static_estimate(inputs), np.zeros_like(q))
    assert all(np.array_equal(a, b) for a, b in zip((acc, records, n), kept))
    assert np.array_equal(records, patches)


# --------------------------------------------------------------------------------------------
# wheel_harmonics


@pytest.mark.parametrize("w, order, moving", [(0, 10.0, False), (1, 10.0, False), (1, 3.5, False), (0, 10.0, True),
                                             (1, 3.5, True)])
def test_the_harmonic_is_the_fourier_coefficient_of_evaluate_along_the_cycle(state, w, order, moving):
    """The OOR A cos(θ(β + c)) on wheel w, alone (Q = V = 0) or with a motion q0 + A Re(Q e^{iφ}),
    v0 + A Re(V e^{iφ}) (Q moving rim w, complex, V = iωQ): the harmonic is
    (2/(A·16)) Σ_j rec_j e^{−iφ_j} of the whole model's ``evaluate`` at the same 16 points of
    the cycle (β_j = φ_j/θ), every record field (measured: the same bits)."""
    inputs, q, v, patches, counts = state
    Q = np.zeros(len(q), dtype=complex)
    if moving:
        Q = _rim_direction(inputs, w, [0.3, 1.0, 0.5, 1e-3, 0.0, 2e-3]) * (1.0 - 0.7j)
    V = 1j * order * inputs.params.spin_rate * Q
    H = wheel_harmonics(inputs, [w], w, order, q, v, Q, V, A, PHASES)[w]
    amp, orders = _single(w, A, order)
    total = np.zeros_like(H)
    for j in range(PHASES):
        phi = 2.0 * np.pi * j / PHASES
        beta = np.zeros(4)
        beta[w] = phi / order
        at = (q + A * (Q * np.exp(1j * phi)).real, v + A * (V * np.exp(1j * phi)).real)
        _, records, n = evaluate(inputs, *at, beta, amp, orders)
        assert n[w] == counts[w]
        total += records[w, :counts[w]] * np.exp(-1j * phi)
    reference = total * 2.0 / (A * PHASES)
    assert H.shape == (counts[w], L.K_SIZE)
    scale = np.abs(reference).max(axis=0)
    assert np.all(np.abs(H - reference) <= 1e-9 * scale)
    assert np.all(np.abs(H[:, L.K_NORMAL]) > 1e8)   # of the order of the contact stiffness (N/m)


@pytest.fixture(scope="module")
def motion(state):
    """A motion of the front inner (1, tread only) and rear outer (2) rims, OOR on wheel 0,
    order 10: rim translations (0.3, 1, 0.5) per unit, velocity iω times it."""
    inputs, q, v, _, _ = state
    omega = 10.0 * inputs.params.spin_rate
    directions = {w: _rim_direction(inputs, w, [0.3, 1.0, 0.5, 0.0, 0.0, 0.0]) for w in (1, 2)}
    return omega, directions


@pytest.mark.parametrize("w", [1, 2])
def test_the_harmonic_of_a_motion_is_the_derivative_along_it(state, motion, w):
    """Wheel w (no OOR of its own) along q0 + A Re(Q e^{iφ}), v0 + A Re(iωQ e^{iφ}), Q real:
    the first harmonic per unit amplitude of a smooth output is ∂rec/∂q·Q + iω ∂rec/∂v·Q, by
    central differences of ``evaluate`` (step 1e-7 per unit of Q). Measured, relative to the
    largest: normal force 5e-8, creepages 4e-7 (lateral) and 1.3e-4 (longitudinal), wear
    depth 3.5e-6, wear position 2.4e-5. (The contact geometry, contact angle, rolling radius
    and with them the spin, is piecewise smooth on the profiles' sampling only: its secant
    and its harmonic differ by 2.5–60 %; not compared.)"""
    inputs, q, v, _, counts = state
    omega, directions = motion
    d = directions[w]
    Q = d.astype(complex)
    H = wheel_harmonics(inputs, [w], 0, 10.0, q, v, Q, 1j * omega * Q, A, PHASES)[w]
    h = 1e-7

    def central(dq, dv):
        _, plus, _ = evaluate(inputs, q + h * dq, v + h * dv)
        _, minus, _ = evaluate(inputs, q - h * dq, v - h * dv)
        return (plus[w, :counts[w]] - minus[w, :counts[w]]) / (2 * h)

    reference = central(d, 0 * d) + 1j * omega * central(0 * d, d)
    for field, tol in ((L.K_NORMAL, 1e-5), (L.K_XI_X, 1e-2), (L.K_XI_Y, 1e-4), (L.K_WEAR_DEPTH, 1e-4),
                       (L.K_X_WEAR, 1e-3)):
        assert np.abs(H[:, field] - reference[:, field]).max() <= tol * np.abs(reference[:, field]).max(), field
    assert np.abs(reference[:, L.K_NORMAL].imag).max() > 1e-3 * np.abs(reference[:, L.K_NORMAL]).max()


def test_the_opposite_motion_gives_the_opposite_harmonic(state, motion):
    """φ → φ + π maps the motion −Q onto Q (16 phases: eight steps), so H(−Q) = −H(Q)."""
    inputs, q, v, _, _ = state
    omega, directions = motion
    Q = directions[1].astype(complex) * (1.0 + 0.5j)
    H = wheel_harmonics(inputs, [1], 0, 10.0, q, v, Q, 1j * omega * Q, A, PHASES)[1]
    H_minus = wheel_harmonics(inputs, [1], 0, 10.0, q, v, -Q, -1j * omega * Q, A, PHASES)[1]
    assert np.abs(H_minus + H).max() <= 1e-9 * np.abs(H).max()


def test_no_motion_and_no_oor_gives_no_harmonic(state):
    """The wheels without OOR at the state itself: constant records, whose first harmonic is
    zero but for the rounding of Σ e^{−iφ} (measured ≤ 3.2e-16 of each record over A)."""
    inputs, q, v, patches, counts = state
    zero = np.zeros(len(q), dtype=complex)
    harmonics = wheel_harmonics(inputs, [1, 2, 3], 0, 10.0, q, v, zero, zero, A, PHASES)
    for w, H in harmonics.items():
        assert H.shape == (counts[w], L.K_SIZE)
        assert np.all(np.abs(H) <= 1e-13 * np.abs(patches[w, :counts[w]]) / A)


def test_a_wheel_whose_patches_change_along_the_cycle_gives_none(state):
    """A vertical motion of the front inner rim of 0.5 mm (its tread penetration is ≈ 0.1 mm)
    lifts it off during the cycle: None for it; the rear outer wheel keeps its harmonic."""
    inputs, q, v, _, counts = state
    lift = _rim_direction(inputs, 1, [0.0, 0.0, 0.5e-3 / A, 0.0, 0.0, 0.0]).astype(complex)
    harmonics = wheel_harmonics(inputs, [1, 2], 0, 10.0, q, v, lift, 0 * lift, A, PHASES)
    assert harmonics[1] is None
    assert harmonics[2].shape == (counts[2], L.K_SIZE)
