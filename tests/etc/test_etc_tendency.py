"""Evolution tendency against analytic cases (docs/design.md §2 step 4, docs/references.md §6)."""

import math

import numpy as np
import pytest

from tramwear_cli.etc import (
    bin_average_attenuation,
    evolution_tendency,
    fourier_coefficient,
    frequency_hz_to_order,
    harmonic_deviation,
    order_to_frequency_hz,
    order_to_wavelength_m,
    wavelength_m_to_frequency_hz,
)
from tramwear_cli.wear import bin_centres_rad

N = 720
A0 = 1e-6
BETA = bin_centres_rad(N)


def circ_diff_deg(a, b):
    return abs((a - b + 180.0) % 360.0 - 180.0)


@pytest.mark.parametrize("order", [1, 17, 45, 359])
@pytest.mark.parametrize("phi_deg", [0.0, 90.0, 180.0, 270.0, 37.5, 123.4, 222.2, 301.0])
def test_single_harmonic_wear_gives_exact_ratio_phase_and_e(order, phi_deg):
    c = 3.7e-9
    phi = math.radians(phi_deg)
    wear = c * np.cos(order * BETA + phi)
    res = evolution_tendency(wear, harmonic_deviation(order, N, A0), order)
    assert res.amplitude_ratio == pytest.approx(c / A0, rel=1e-12)
    assert 0.0 <= res.phase_deg < 360.0
    assert circ_diff_deg(res.phase_deg, phi_deg) < 1e-9
    assert res.evolution_tendency == pytest.approx(-(c / A0) * math.cos(phi), abs=1e-12 * c / A0)
    assert res.wear_amplitude_m == pytest.approx(c, rel=1e-12)
    assert res.initial_amplitude_m == pytest.approx(A0, rel=1e-12)


def test_sign_convention_growth_between_90_and_270_degrees():
    order, c = 12, 1e-9
    for phi_deg, grows in [(0, False), (60, False), (100, True), (180, True), (260, True), (300, False)]:
        wear = c * np.cos(order * BETA + math.radians(phi_deg))
        e = evolution_tendency(wear, harmonic_deviation(order, N, A0), order).evolution_tendency
        assert (e > 0) == grows, phi_deg
    # φ = 180°: the wear is largest in the troughs of the radius (wear = −c cos θβ).
    e180 = evolution_tendency(-c * np.cos(order * BETA), harmonic_deviation(order, N, A0), order)
    assert e180.evolution_tendency == pytest.approx(c / A0, rel=1e-12)


def test_e_is_the_first_order_growth_of_the_next_deviation():
    """Δr0 − W: the order-θ amplitude changes by |Â − Ŵ|/|Â| − 1 = E + O(|Ŵ/Â|²)."""
    order, c = 9, 2e-9
    for phi_deg in (20.0, 150.0, 250.0):
        initial = harmonic_deviation(order, N, A0)
        wear = c * np.cos(order * BETA + math.radians(phi_deg))
        res = evolution_tendency(wear, initial, order)
        after = abs(fourier_coefficient(initial - wear, order)) / A0 - 1.0
        assert after == pytest.approx(res.evolution_tendency, abs=(c / A0) ** 2)


def test_mean_and_other_orders_do_not_leak():
    rng = np.random.default_rng(3)
    order, c, phi = 23, 1e-9, math.radians(211.0)
    clean = c * np.cos(order * BETA + phi)
    polluted = clean + 5e-8                            # mean wear, 50 × the signal
    for other in list(range(1, 46)) + [100, 200, 359]:
        if other != order:
            polluted += rng.uniform(0, 3e-9) * np.cos(other * BETA + rng.uniform(0, 2 * np.pi))
    initial = harmonic_deviation(order, N, A0) + 2e-7 + 3e-7 * np.cos(2 * BETA)  # offset, ovality
    ref = evolution_tendency(clean, harmonic_deviation(order, N, A0), order)
    res = evolution_tendency(polluted, initial, order)
    assert res.amplitude_ratio == pytest.approx(ref.amplitude_ratio, rel=1e-10)
    assert circ_diff_deg(res.phase_deg, ref.phase_deg) < 1e-8
    assert res.evolution_tendency == pytest.approx(ref.evolution_tendency, rel=1e-10)


def test_baseline_is_subtracted():
    order = 30
    baseline = 4e-9 + 1e-9 * np.cos(3 * BETA) + 2e-10 * np.cos(order * BETA + 1.0)  # order-θ noise too
    wear = baseline + 1e-9 * np.cos(order * BETA + math.radians(200.0))
    res = evolution_tendency(wear, harmonic_deviation(order, N, A0), order, baseline=baseline)
    assert circ_diff_deg(res.phase_deg, 200.0) < 1e-9
    assert res.amplitude_ratio == pytest.approx(1e-3, rel=1e-12)


def exact_bin_average(order, c, phi, n):
    """(1/Δ)∫_bin c cos(θβ + φ) dβ over [2πk/N, 2π(k+1)/N), analytically."""
    edges = np.arange(n + 1) * 2 * np.pi / n
    return c * np.diff(np.sin(order * edges + phi)) / (order * 2 * np.pi / n)


@pytest.mark.parametrize("order", [3, 45])
def test_bin_average_correction(order):
    c, phi = 2e-9, math.radians(75.0)
    wear = exact_bin_average(order, c, phi, N)
    point_initial = harmonic_deviation(order, N, A0)
    corrected = evolution_tendency(wear, point_initial, order, wear_is_bin_average=True)
    assert corrected.amplitude_ratio == pytest.approx(c / A0, rel=1e-12)
    assert circ_diff_deg(corrected.phase_deg, 75.0) < 1e-9
    raw = evolution_tendency(wear, point_initial, order)
    assert raw.amplitude_ratio == pytest.approx(bin_average_attenuation(order, N) * c / A0, rel=1e-12)
    # Same kind on both sides: the ratio is exact without correction.
    both = evolution_tendency(wear, exact_bin_average(order, A0, 0.0, N), order)
    assert both.amplitude_ratio == pytest.approx(c / A0, rel=1e-12)
    # Size of the effect (docs/wear_and_etc.md): 0.64 % at order 45 on 720 bins.
    assert bin_average_attenuation(45, 720) == pytest.approx(0.993587, abs=1e-6)


def test_invalid_arguments():
    w = np.zeros(N)
    with pytest.raises(ValueError, match="1 <= order < N/2"):
        evolution_tendency(w, w + 1, 0)
    with pytest.raises(ValueError, match="1 <= order < N/2"):
        evolution_tendency(w, w + 1, 360)
    with pytest.raises(ValueError, match="integer"):
        evolution_tendency(w, w + 1, 2.5)
    with pytest.raises(ValueError, match="same grid"):
        evolution_tendency(w, np.zeros(N - 1), 3)
    with pytest.raises(ValueError, match="no order-3 component"):
        evolution_tendency(w, np.ones(N), 3)


def test_frequency_and_wavelength():
    # docs/references.md §6.1: R0 = 0.30 m, V = 20 km/h: f_rot = 2.95 Hz, a 50 Hz mode ≈ order 17.
    v = 20 / 3.6
    assert order_to_frequency_hz(1, v, 0.30) == pytest.approx(2.947, abs=1e-3)
    assert frequency_hz_to_order(50.0, v, 0.30) == pytest.approx(16.96, abs=0.01)
    # Baseline R = 60 m, 22.5 km/h, r0 = 0.32 m: order 45 at 139.7 Hz, wavelength 44.7 mm.
    v = math.sqrt(0.65 * 60)
    assert order_to_frequency_hz(45, v, 0.32) == pytest.approx(45 * v / (2 * math.pi * 0.32), rel=1e-15)
    assert order_to_wavelength_m(45, 0.32) == pytest.approx(2 * math.pi * 0.32 / 45, rel=1e-15)
    lam = order_to_wavelength_m(np.arange(1, 46), 0.32)
    np.testing.assert_allclose(wavelength_m_to_frequency_hz(lam, v), order_to_frequency_hz(np.arange(1, 46), v, 0.32))
    np.testing.assert_allclose(frequency_hz_to_order(order_to_frequency_hz(np.arange(1, 46), v, 0.32), v, 0.32),
                               np.arange(1, 46))
