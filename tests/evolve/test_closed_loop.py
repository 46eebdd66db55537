"""The ETC against the closed loop on r60 (issue 13 "Must show"): orders 5, 17, 26 and 44 at
1 µm each on the front inner wheel, all at once.

- superposition: the multi-order run's wear at each order is the single-order wear
  within SUPERPOSITION_TOLERANCE of the largest single-order wear coefficient;
- closed loop: the growth per revolution of each order over one small step of
  ``evolve`` is E of the single-order run within 10 % of max |E|, with the same sign.
"""

import numpy as np
import pytest

from tramwear_cli.etc import fourier_coefficient
from tramwear_cli.evolve.loop import evolve, initial_coefficients
from tramwear_cli.evolve.simulate import spectrum_simulator
from tramwear_cli.excitation.oor import OorSpectrum
from tramwear_cli.scenario import load_scenario
from tramwear_cli.units.recipes import oor_wear, spectrum_run
from tramwear_cli.units.settle import settle_case

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]
ORDERS = [5, 17, 26, 44]
INNER = 1
A0 = 1e-6
SUPERPOSITION_TOLERANCE = 0.08
"""Measured 1.9 % (the orders interact, docs/wear_and_etc.md §10)."""
CLOSED_LOOP_TOLERANCE = 0.10
"""Of max |E| over the four orders (the issue's criterion); measured 2.3 %."""


@pytest.fixture(scope="module")
def r60():
    case = load_scenario(ROOT / "scenarios" / "r60.yaml").cases()[0].to_dict()
    settled = settle_case(case)
    single = {}
    for order in ORDERS:
        amp = np.zeros(4)
        amp[INNER] = A0
        wear, out = oor_wear(case, settled, amp, np.full(4, float(order)))
        assert out.ok, out.reason
        single[order] = fourier_coefficient(wear[INNER], order, bin_average=True)
    return case, settled, single


@pytest.mark.slow
def test_orders_superpose_on_one_wheel(r60):
    case, settled, single = r60
    amp = np.zeros((4, 4))
    amp[INNER] = A0
    out = spectrum_run(case, settled, amp, np.broadcast_to(np.array(ORDERS, float), (4, 4)), np.zeros((4, 4)))
    assert out.ok, out.reason
    multi = out.wear_per_revolution()[INNER] - settled.baseline_wear[INNER]
    scale = max(abs(c) for c in single.values())
    for order in ORDERS:
        assert abs(fourier_coefficient(multi, order, bin_average=True) - single[order]) < SUPERPOSITION_TOLERANCE * scale


@pytest.mark.slow
def test_closed_loop_growth_matches_the_etc(r60):
    case, settled, single = r60
    e_single = {o: -np.real(c / A0) for o, c in single.items()}
    spectra = {"front_inner": OorSpectrum(np.array(ORDERS), np.full(4, A0), np.zeros(4))}
    rows = evolve(initial_coefficients(spectra, ORDERS), ORDERS, distance_km=0.005, steps=1,
                  simulate=spectrum_simulator(case, settled))
    step = rows[(rows["wheel"] == "front_inner")].set_index("order")
    scale = max(abs(e) for e in e_single.values())
    for order in ORDERS:
        growth = (step.loc[order, "amplitude_m"] / A0 - 1.0) / step.loc[order, "revolutions"]
        assert np.sign(growth) == np.sign(e_single[order])
        assert abs(growth - e_single[order]) < CLOSED_LOOP_TOLERANCE * scale
