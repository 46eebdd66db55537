"""Conservative circumferential accumulation of patch wear (docs/design.md §2 step 3)."""

import math

import numba
import numpy as np
import pytest

from tramwear_cli.etc import evolution_tendency, harmonic_deviation
from tramwear_cli.wear import DEFAULT_N_BINS, CircumferentialWear, accumulate_arc_kernel, bin_centres_rad

TWO_PI = 2 * math.pi


@pytest.fixture(params=["jit", "python"])
def accumulate(request):
    return accumulate_arc_kernel if request.param == "jit" else getattr(accumulate_arc_kernel, "py_func", accumulate_arc_kernel)


def test_default_grid_resolves_order_45():
    assert DEFAULT_N_BINS == 720
    assert DEFAULT_N_BINS / 45 == 16                 # bins per wavelength at order 45
    np.testing.assert_allclose(bin_centres_rad(4), [math.pi / 4, 3 * math.pi / 4, 5 * math.pi / 4, 7 * math.pi / 4])


def test_partial_bins_get_the_covered_fraction(accumulate):
    bins = np.zeros(4)                                # bin width π/2
    assert accumulate(bins, 0.25 * math.pi, 1.25 * math.pi, 2.0) == 0
    np.testing.assert_allclose(bins, [1.0, 2.0, 1.0, 0.0], rtol=1e-14)


def test_wrap_around_and_negative_angles(accumulate):
    bins = np.zeros(4)
    accumulate(bins, -0.25 * math.pi, 0.25 * math.pi, 1.0)   # wraps through 0 = 2π
    np.testing.assert_allclose(bins, [0.5, 0.0, 0.0, 0.5], rtol=1e-14, atol=1e-15)
    bins[:] = 0
    accumulate(bins, 7.75 * math.pi, 8.25 * math.pi, 1.0)   # four turns further
    np.testing.assert_allclose(bins, [0.5, 0.0, 0.0, 0.5], rtol=1e-12, atol=1e-12)


def test_whole_turns_add_the_depth_to_every_bin(accumulate):
    bins = np.zeros(6)
    accumulate(bins, 1.0, 1.0 + 3 * TWO_PI + 0.5 * TWO_PI / 6, 1.0)
    assert np.sum(bins > 3 - 1e-12) == 6
    assert bins.sum() * TWO_PI / 6 == pytest.approx(3 * TWO_PI + 0.5 * TWO_PI / 6, rel=1e-13)


def test_total_is_conserved_for_arbitrary_intervals(accumulate):
    rng = np.random.default_rng(7)
    bins = np.zeros(720)
    expected = 0.0
    for _ in range(300):
        start = rng.uniform(-50, 50)
        length = rng.choice([rng.uniform(0, 0.02), rng.uniform(0, 3), rng.uniform(0, 20)])
        depth = rng.uniform(-1e-9, 3e-9)
        assert accumulate(bins, start, start + length, depth) == 0
        expected += depth * length
    assert bins.sum() * TWO_PI / 720 == pytest.approx(expected, rel=1e-11)


def test_invalid_intervals_leave_the_bins_alone(accumulate):
    bins = np.zeros(8)
    assert accumulate(bins, 1.0, 0.5, 1.0) == 1
    assert accumulate(bins, np.nan, 0.5, 1.0) == 1
    assert accumulate(bins, 0.0, np.inf, 1.0) == 1
    assert accumulate(bins, 0.0, 1.0, np.nan) == 1
    assert accumulate(np.zeros(0), 0.0, 1.0, 1.0) == 1
    assert not bins.any()


@numba.njit
def _run(bins, start, steps_per_rev, n_steps, depth):
    d = TWO_PI / steps_per_rev
    beta = start
    for _ in range(n_steps):
        accumulate_arc_kernel(bins, beta, beta + d, depth)
        beta += d
    return beta


@pytest.mark.parametrize("steps_per_rev", [7.3, 97.31, 3217.3])
def test_constant_wear_non_integer_steps_per_revolution(steps_per_rev):
    """Whatever the step, the total is conserved and constant patch wear gives uniform
    wear per revolution over whole revolutions."""
    n_rev, depth = 10, 2e-9
    n_steps = int(round(n_rev * steps_per_rev))
    # Choose the step so that n_steps steps make exactly n_rev revolutions.
    spr = n_steps / n_rev
    bins = np.zeros(DEFAULT_N_BINS)
    end = _run(bins, 0.123, spr, n_steps, depth)
    assert bins.sum() * TWO_PI / DEFAULT_N_BINS == pytest.approx(depth * (end - 0.123), rel=1e-12)
    np.testing.assert_allclose(bins / n_rev, depth, rtol=1e-9)


def test_circumferential_wear_per_revolution_for_a_fractional_window():
    """A window of 3.4 revolutions: the per-bin pass count makes constant wear uniform."""
    cw = CircumferentialWear(n_wheels=2, n_bins=360)
    steps_per_rev, depth = 211.7, 3e-9
    d = TWO_PI / steps_per_rev
    beta = 0.5
    for _ in range(int(3.4 * steps_per_rev)):
        cw.advance(1, beta, beta + d)
        cw.add(1, beta, beta + d, depth)
        beta += d
    assert cw.revolutions(1) == pytest.approx(int(3.4 * steps_per_rev) / steps_per_rev, rel=1e-12)
    np.testing.assert_allclose(cw.wear_per_revolution(1), depth, rtol=1e-9)
    assert cw.total_wear_m_rad(1) == pytest.approx(depth * (beta - 0.5), rel=1e-12)
    with pytest.raises(ValueError, match="at least one full revolution"):
        cw.wear_per_revolution(0)
    with pytest.raises(ValueError, match="beta_end >= beta_start"):
        cw.add(0, 1.0, 0.0, depth)


def test_accumulated_harmonic_gives_the_exact_tendency_after_bin_correction():
    """Patch wear W(β) = c cos(θβ + φ) swept in small steps (depth at the step middle):
    the bins hold bin averages, and the sinc-corrected ETC recovers c/A0 and φ."""
    order, c, phi = 45, 4e-9, math.radians(137.0)
    n_rev, steps_per_rev = 2, 20000.3
    cw = CircumferentialWear(n_wheels=1)
    n_steps = int(n_rev * steps_per_rev)
    d = n_rev * TWO_PI / n_steps          # whole revolutions, 20000.3 steps each
    beta = 0.0
    for _ in range(n_steps):
        mid = beta + 0.5 * d
        cw.advance(0, beta, beta + d)
        cw.add(0, beta, beta + d, c * math.cos(order * mid + phi))
        beta += d
    w = cw.wear_per_revolution(0)
    initial = harmonic_deviation(order, DEFAULT_N_BINS, 1e-6)
    res = evolution_tendency(w, initial, order, wear_is_bin_average=True)
    # Midpoint sampling of steps of θ·Δβ = 0.007 rad: error ~ (θΔβ)²/24 ≈ 2e-6.
    assert res.amplitude_ratio == pytest.approx(c / 1e-6, rel=1e-5)
    assert res.phase_deg == pytest.approx(137.0, abs=1e-4)
    uncorrected = evolution_tendency(w, initial, order)
    attenuation = math.sin(math.pi * order / 720) / (math.pi * order / 720)
    assert uncorrected.amplitude_ratio == pytest.approx(attenuation * c / 1e-6, rel=1e-5)
