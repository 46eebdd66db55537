"""The ETC method's premises, checked on the full model (issue 4 "Linearity").

The method treats the wear response to a small OOR as linear: E must not depend on the
amplitude, and wear from OOR on two wheels must be the sum of the wear from each alone.
Both use a shortened recording window (the premises do not depend on its length).
"""

import numpy as np
import pytest

from tramwear_cli.etc import evolution_tendency, fourier_coefficient, harmonic_deviation
from tramwear_cli.scenario import load_scenario
from tramwear_cli.units.recipes import oor_wear
from tramwear_cli.units.settle import settle_case

SHORT = ["solver.time_step_s=5e-5", "solver.settle_s=1.0", "solver.revolutions=2", "solver.transient_s=0.2"]
ORDERS = (3, 17, 30)

SUPERPOSITION_TOLERANCE = 0.02
"""Largest difference between the order-θ wear coefficients of the combined run and the sum
of the single runs, relative to the largest single-run coefficient."""


@pytest.fixture(scope="module")
def settled_r60():
    case = load_scenario("scenarios/r60.yaml", overrides=SHORT).cases()[0].to_dict()
    return case, settle_case(case)


def _tendency(case, settled, wheel, order, amplitude):
    amps = np.zeros(4)
    amps[wheel] = amplitude
    wear, out = oor_wear(case, settled, amps, np.full(4, order))
    assert out.ok, out.reason
    n = wear.shape[1]
    return evolution_tendency(wear[wheel], harmonic_deviation(order, n, amplitude), order, wear_is_bin_average=True)


@pytest.mark.slow
@pytest.mark.parametrize("order", ORDERS)
def test_evolution_tendency_does_not_depend_on_amplitude(settled_r60, order):
    case, settled = settled_r60
    e1 = _tendency(case, settled, 0, order, 1.0e-6)
    e2 = _tendency(case, settled, 0, order, 2.0e-6)
    assert e2.evolution_tendency == pytest.approx(e1.evolution_tendency, rel=0.05)
    assert e2.phase_deg == pytest.approx(e1.phase_deg, abs=3.0)


@pytest.mark.slow
def test_wear_from_two_excited_wheels_superposes(settled_r60):
    """OOR on both front wheels at once: each wheel's wear at the order (the Fourier
    coefficient the ETC uses) is the sum of those caused by each wheel's OOR alone."""
    case, settled = settled_r60
    order = 17
    a = np.array([1e-6, 0.0, 0.0, 0.0])
    b = np.array([0.0, 1e-6, 0.0, 0.0])
    orders = np.full(4, order)
    wa, _ = oor_wear(case, settled, a, orders)
    wb, _ = oor_wear(case, settled, b, orders)
    wab, _ = oor_wear(case, settled, a + b, orders)
    ca, cb, cab = (np.array([fourier_coefficient(w, order) for w in x]) for x in (wa, wb, wab))
    scale = np.abs(np.concatenate([ca, cb])).max()
    error = np.abs(cab - (ca + cb)).max() / scale
    print(f"superposition error at order {order}: {100 * error:.2f} % of the largest coefficient")
    assert error < SUPERPOSITION_TOLERANCE
