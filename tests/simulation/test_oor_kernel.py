"""Arbitrary OOR per wheel in the kernel: the radius deviation is the sum of the wheel's
harmonics at the material angle, and a single harmonic of phase 0 given as a measured OOR
reproduces the ETC unit of that order bit for bit."""

import numpy as np
import pytest

from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation.bundles import excitation
from tramwear_cli.simulation.kernel import oor_deviation, oor_deviation_rate, oor_is_on
from tramwear_cli.units.recipes import oor_wear, spectrum_run
from tramwear_cli.units.settle import settle_case

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def test_deviation_is_the_sum_of_the_harmonics():
    amp = np.zeros((4, 3))
    amp[1] = [1e-6, 0.5e-6, 0.0]
    order = np.array([5.0, 17.0, 26.0])
    phase = np.zeros((4, 3))
    phase[1] = [0.3, -2.0, 1.0]
    ex = excitation(10, oor_amp=[0, 0, 0, 0], oor_order=[0, 0, 0, 0], harmonics=(amp, order, phase))
    beta = np.linspace(-3.0, 40.0, 57)
    got = np.array([oor_deviation(ex, 1, 0.5, b) for b in beta])
    want = 0.5 * (amp[1][:, None] * np.cos(order[:, None] * beta + phase[1][:, None])).sum(axis=0)
    assert np.allclose(got, want, rtol=1e-13, atol=1e-22)
    rate = np.array([oor_deviation_rate(ex, 1, 0.5, b, 20.0) for b in beta])
    want_rate = -0.5 * 20.0 * (amp[1][:, None] * order[:, None] * np.sin(order[:, None] * beta + phase[1][:, None])).sum(axis=0)
    assert np.allclose(rate, want_rate, rtol=1e-12, atol=1e-20)
    assert [oor_is_on(ex, w, 0.5) for w in range(4)] == [False, True, False, False]
    assert not oor_is_on(ex, 1, 0.0)


@pytest.mark.slow
def test_single_harmonic_reproduces_the_etc_unit_bit_for_bit():
    case = load_scenario(ROOT / "scenarios" / "smoke.yaml").cases()[0].to_dict()
    settled = settle_case(case)
    amp = np.array([0.0, 1e-6, 0.0, 0.0])
    _, unit = oor_wear(case, settled, amp, np.full(4, 17.0))
    measured = spectrum_run(case, settled, amp[:, None], np.full((4, 1), 17.0), np.zeros((4, 1)))
    assert unit.ok and measured.ok
    assert np.array_equal(unit.wear, measured.wear)
    assert np.array_equal(unit.stats, measured.stats)
    assert np.array_equal(unit.q, measured.q)
