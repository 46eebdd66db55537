"""The linearisation by wheel blocks against the whole model's differences (R = 60 m).

``linear.jacobian.WheelBlocks`` takes the structure's matrices as they are and differences
each wheel's contact alone along the coordinates that move it, with each coordinate's own
step: the same secants as ``WholeModel`` (every coordinate, the whole model), whose other
wheels cancel exactly in the difference. What differs is rounding: the wheel's inputs
``rim_map[w] q`` summed in another order, and the linear structure's own difference in the
whole model. Mostly that leaves 1e-12, but the contact search (which resolves the contact
point to ≈ 2.5e-8 m) can turn a last-bit change of its inputs into a jump of a secant: at one
Newton state the front bridge's 2nd bending column differed by 4.2e-6 of the contact part,
and the whole model's own differences at the state changed in its last bit (q (1 ± ε)) differ
by the same 4.2e-6 (then block and whole model agree to 4e-13 there). Hence the tolerances:
A_q, A_v (their contact part) and the modes 1e-4 relative (measured ≤ 4.2e-6 and 3e-5), E
0.1 % of max |E| (measured ≤ 0.016 %, order 17 next to the 53 Hz bridge mode). The same on
the elastic track, whose rail masses enter each wheel's contact and take its reaction.
Newton's method with the block Jacobian (``linear.steady``) reaches the same steady
state to 1e-9 m (measured 6e-11 m; Newton stops at the residual's noise).
"""

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from tramwear_cli.linear import jacobian as J
from tramwear_cli.linear.modes import in_curve_modes
from tramwear_cli.linear.response import harmonic_response
from tramwear_cli.scenario import load_scenario
from tramwear_cli.linear import steady
from tramwear_cli.simulation.runs import run
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.units.settle import RELAXATION_S, SETTLE_EXTRA_DAMPING_1PS, static_estimate, steady_curving_state

ORDERS = np.arange(1, 46)
MATRIX_TOL = 1e-4
E_TOL = 1e-3            # fraction of the curve's max |E|


def _inputs(*overrides):
    case = load_scenario("scenarios/r60.yaml", ["solver.method=linear", *overrides]).cases()[0].to_dict()
    return kernel_inputs(case)


def _both(inputs, q, v):
    with threadpool_limits(limits=1):
        return J.linearise_state(inputs, q, v), J.linearise_state(inputs, q, v, blocks=False)


@pytest.fixture(scope="module")
def rigid():
    inputs = _inputs()
    with threadpool_limits(limits=1):   # as settle_case: the same bits in every process
        q0 = static_estimate(inputs)
        relaxed = run(inputs, q0, np.zeros_like(q0), int(round(RELAXATION_S / inputs.dt)),
                      extra_damping=SETTLE_EXTRA_DAMPING_1PS * inputs.structure.bounded)
        assert relaxed.ok
        newton = {blocks: steady.steady_state(inputs, relaxed.q, relaxed.v, blocks=blocks) for blocks in (True, False)}
    q, v, residual = newton[True]
    assert residual < 1e-3
    return inputs, newton, _both(inputs, q, v)


@pytest.fixture(scope="module")
def elastic():
    inputs = _inputs("track.support=elastic")
    with threadpool_limits(limits=1):
        q, v, ok = steady_curving_state(inputs)
    assert ok
    return inputs, None, _both(inputs, q, v)


def _contact_part_difference(inputs, block, full):
    """Largest relative difference of A_q and A_v, each against the norm of the whole
    model's contact part (A minus the structure's −AK, −AC)."""
    st = inputs.structure
    return [np.linalg.norm(b - f) / np.linalg.norm(f + s)
            for b, f, s in ((block.A_q, full.A_q, st.AK), (block.A_v, full.A_v, st.AC))]


@pytest.mark.parametrize("track", ["rigid", "elastic"])
def test_jacobians_equal_the_whole_model_differences(track, request):
    inputs, _, (block, full) = request.getfixturevalue(track)
    assert max(_contact_part_difference(inputs, block, full)) < MATRIX_TOL
    for name in ("C_q", "C_v", "J", "J_rate", "G", "G_rate"):
        b, f = getattr(block, name), getattr(full, name)
        assert np.linalg.norm(b - f) <= MATRIX_TOL * np.linalg.norm(f), name
    assert np.array_equal(block.y0, full.y0) and np.array_equal(block.patch_wheel, full.patch_wheel)


@pytest.mark.parametrize("track", ["rigid", "elastic"])
def test_in_curve_modes_agree(track, request):
    inputs, _, (block, full) = request.getfixturevalue(track)
    modes_b = in_curve_modes(inputs.model, block.A_q, block.A_v)
    modes_f = in_curve_modes(inputs.model, full.A_q, full.A_v)
    assert [m.label for m in modes_b] == [m.label for m in modes_f]
    for mb, mf in zip(modes_b, modes_f):
        assert mb.frequency_hz == pytest.approx(mf.frequency_hz, rel=MATRIX_TOL)
        assert mb.damping_ratio == pytest.approx(mf.damping_ratio, rel=MATRIX_TOL, abs=MATRIX_TOL)


@pytest.mark.parametrize("track", ["rigid", "elastic"])
@pytest.mark.parametrize("wheel", [0, 1])
def test_tendency_agrees_at_every_order(track, wheel, request):
    inputs, _, (block, full) = request.getfixturevalue(track)
    e_b = np.array([harmonic_response(block, wheel, float(o), inputs).tendency(wheel) for o in ORDERS])
    e_f = np.array([harmonic_response(full, wheel, float(o), inputs).tendency(wheel) for o in ORDERS])
    assert np.abs(e_b - e_f).max() < E_TOL * np.abs(e_f).max()


def test_newton_with_the_block_jacobian_reaches_the_same_state(rigid):
    inputs, newton, _ = rigid
    (q_b, v_b, res_b), (q_f, v_f, res_f) = newton[True], newton[False]
    assert max(res_b, res_f) < 1e-3
    assert np.abs(q_b - q_f).max() < 1e-9
    assert np.abs(v_b - v_f).max() < 1e-7


def test_a_wheel_is_differenced_only_along_the_coordinates_that_move_it(rigid, monkeypatch):
    """Coordinates that do not move a wheel's contact (car body, frames, the rubber's arms,
    the spin angles) keep the structure's columns exactly, and each wheel is evaluated once
    per input state: about 40 evaluations per wheel, a tenth of the whole model's 4n."""
    inputs, _, (block, _) = rigid
    st = inputs.structure
    touching = np.any(st.rim_map[:, [0, 1, 2, 3, 5], :] != 0.0, axis=(0, 1))
    assert np.array_equal(block.A_q[:, ~touching], -st.AK[:, ~touching])
    calls = []
    original = J.WW.wheel_contact
    monkeypatch.setattr(J.WW, "wheel_contact", lambda *a, **k: calls.append(a[1]) or original(*a, **k))
    J.linearise_state(inputs, block.q0, block.v0)
    per_wheel = np.bincount(calls, minlength=4)
    assert per_wheel.max() <= 60 and per_wheel.sum() < 0.4 * 4 * len(block.q0)
