"""Jendel's wear map (docs/references.md §5.2): regions, boundaries, adopted values, smoothing."""

import math

import numpy as np
import pytest

from tramwear_cli.wear import (
    DEFAULT_HARDNESS_PA,
    DEFAULT_WEAR_MAP,
    WearMap,
    wear_coefficient,
    wear_coefficient_kernel,
    wear_coefficient_params_kernel,
)

H = DEFAULT_HARDNESS_PA
# docs/references.md §5.2 ranges (×1e-4) per region.
RANGES = {"k1": (300e-4, 400e-4), "k2": (1e-4, 10e-4), "k3": (30e-4, 40e-4), "k4": (1e-4, 10e-4)}


@pytest.fixture(params=["jit", "python"])
def kernel(request):
    """The contract kernel compiled and as plain Python (coverage with JIT off)."""
    return wear_coefficient_kernel if request.param == "jit" else getattr(wear_coefficient_kernel, "py_func", wear_coefficient_kernel)


def test_adopted_values_lie_in_the_cited_ranges_and_bounds_match():
    m = DEFAULT_WEAR_MAP
    for name, (lo, hi) in RANGES.items():
        assert lo <= getattr(m, name) <= hi, name
    # Adopted: geometric centres of the ranges, rounded (WearMap docstring).
    assert (m.k1, m.k2, m.k3, m.k4) == (350e-4, 3e-4, 35e-4, 3e-4)
    assert (m.v1_mps, m.v2_mps, m.pressure_ratio) == (0.2, 0.7, 0.8)
    assert m.velocity_smoothing_mps == 0.0 and m.pressure_smoothing_ratio == 0.0  # map as cited


def test_default_hardness_is_260_brinell():
    # docs/references.md §5.1: H[Pa] ≈ HB × 9.81e6; 260 HB ≈ 2.55 GPa.
    assert DEFAULT_HARDNESS_PA == pytest.approx(260 * 9.81e6, rel=1e-15)
    assert DEFAULT_HARDNESS_PA == pytest.approx(2.55e9, rel=1e-3)


@pytest.mark.parametrize(
    "p_over_h, v, expected",
    [
        (0.5, 0.05, 3e-4),    # K2: mild, low sliding velocity
        (0.5, 0.45, 35e-4),   # K3: severe
        (0.5, 1.5, 3e-4),     # K4: mild, high sliding velocity
        (0.9, 0.05, 350e-4),  # K1: seizure, at any velocity
        (0.9, 0.45, 350e-4),
        (1.5, 3.0, 350e-4),
        (0.0, 0.45, 35e-4),   # zero pressure still maps (the patch kernel skips it)
    ],
)
def test_region_interiors(kernel, p_over_h, v, expected):
    assert kernel(p_over_h * H, v, H) == expected


def test_boundaries_belong_to_the_lower_region(kernel):
    eps = 1e-9
    assert kernel(0.5 * H, 0.2, H) == 3e-4           # v = 0.2 m/s: K2
    assert kernel(0.5 * H, 0.2 + eps, H) == 35e-4    # just above: K3
    assert kernel(0.5 * H, 0.7, H) == 35e-4          # v = 0.7 m/s: K3
    assert kernel(0.5 * H, 0.7 + eps, H) == 3e-4     # just above: K4
    assert kernel(0.8 * H, 0.45, H) == 35e-4         # p = 0.8 H: not K1
    assert kernel(0.8 * H * (1 + 1e-12), 0.45, H) == 350e-4


def test_pressure_boundary_scales_with_hardness(kernel):
    for hardness in (2.0e9, 3.5e9):
        assert kernel(0.79 * hardness, 0.1, hardness) == 3e-4
        assert kernel(0.81 * hardness, 0.1, hardness) == 350e-4


def test_kernel_signals_invalid_input_with_nan(kernel):
    assert math.isnan(kernel(1e9, 0.1, 0.0))
    assert math.isnan(kernel(1e9, -0.1, H))
    assert math.isnan(kernel(np.nan, 0.1, H))
    assert math.isnan(kernel(1e9, np.inf, H))


def test_wear_coefficient_is_vectorised_and_agrees_with_the_kernel():
    p = np.array([[0.5], [0.9]]) * H
    v = np.array([0.1, 0.3, 0.7, 0.9])
    k = wear_coefficient(p, v, H)
    assert k.shape == (2, 4)
    expected = [[3e-4, 35e-4, 35e-4, 3e-4], [350e-4] * 4]
    np.testing.assert_array_equal(k, expected)
    assert isinstance(wear_coefficient(0.5 * H, 0.3, H), float)
    assert wear_coefficient(0.5 * H, 0.3) == wear_coefficient_kernel(0.5 * H, 0.3, H)


def test_wear_coefficient_rejects_bad_input():
    with pytest.raises(ValueError, match="magnitude"):
        wear_coefficient(1e9, -0.1, H)
    with pytest.raises(ValueError, match="hardness_pa must be > 0"):
        wear_coefficient(1e9, 0.1, 0.0)
    with pytest.raises(ValueError, match="finite"):
        wear_coefficient(np.nan, 0.1, H)


def test_wear_map_validation():
    with pytest.raises(ValueError, match="k2"):
        WearMap(k2=-1e-4)
    with pytest.raises(ValueError, match="v1_mps <= v2_mps"):
        WearMap(v1_mps=0.8, v2_mps=0.7)
    assert np.all(WearMap.constant(1e-3).as_array()[:4] == 1e-3)


def test_custom_map_through_the_params_kernel():
    m = WearMap(k1=4e-2, k2=1e-4, k3=3e-3, k4=1e-3, v1_mps=0.1, v2_mps=0.5)
    params = m.as_array()
    assert wear_coefficient_params_kernel(0.5 * H, 0.05, H, params) == 1e-4
    assert wear_coefficient_params_kernel(0.5 * H, 0.3, H, params) == 3e-3
    assert wear_coefficient_params_kernel(0.5 * H, 0.6, H, params) == 1e-3
    assert wear_coefficient(0.5 * H, 0.3, H, wear_map=m) == 3e-3


def test_smoothed_map_is_continuous_and_equal_outside_the_ramps():
    m = WearMap(velocity_smoothing_mps=0.05, pressure_smoothing_ratio=0.04)
    v = np.linspace(0.0, 1.2, 24001)
    k = wear_coefficient(0.5 * H, v, H, wear_map=m)
    # Continuous: the largest change between grid points is the smoothstep's maximum
    # slope 1.5·Δk/width times the spacing (the cited map jumps by Δk = 32e-4).
    dv = v[1] - v[0]
    assert np.max(np.abs(np.diff(k))) <= 1.5 * 32e-4 / 0.05 * dv * (1 + 1e-9)
    # Outside the ramps (|v − bound| ≥ 0.025 m/s) it is the cited map.
    cited = wear_coefficient(0.5 * H, v, H)
    far = (np.abs(v - 0.2) >= 0.025) & (np.abs(v - 0.7) >= 0.025)
    np.testing.assert_array_equal(k[far], cited[far])
    # Centred on the boundary: at the bound k is the mean of the neighbouring regions,
    # and the ramp preserves the integral of k across it.
    assert wear_coefficient(0.5 * H, 0.2, H, wear_map=m) == pytest.approx(0.5 * (3e-4 + 35e-4), rel=1e-12)
    band = (v > 0.1) & (v < 0.3)
    assert np.sum(k[band]) * dv == pytest.approx(np.sum(cited[band]) * dv, rel=2e-3)
    # Pressure ramp: mean of K3 and K1 at p = 0.8 H, K1 above the ramp.
    assert wear_coefficient(0.8 * H, 0.45, H, wear_map=m) == pytest.approx(0.5 * (35e-4 + 350e-4), rel=1e-12)
    assert wear_coefficient(0.83 * H, 0.45, H, wear_map=m) == 350e-4
