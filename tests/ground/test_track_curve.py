"""Curve offsets of the track centre line in the track-following frame."""

import math

import numpy as np
import pytest

from tramwear_cli.curve import curvature, rail_offsets, rail_offsets_kernel


@pytest.mark.parametrize("radius", [25.0, 60.0, 600.0, -60.0])
@pytest.mark.parametrize("x", [0.9, -0.9, 5.0])
def test_points_lie_on_the_circle(radius, x):
    dy, dpsi = rail_offsets(x, radius)
    # Centre of the (left-bending for R > 0) curve at (0, R): (x, dy) is on the circle of radius |R|.
    assert math.hypot(x, dy - radius) == pytest.approx(abs(radius), rel=1e-13)
    # The tangent there turns by arcsin(x/R); its slope is dy/dx of the circle.
    assert dpsi == pytest.approx(math.asin(x / radius), rel=1e-13)
    slope = x / math.sqrt(radius**2 - x**2) * math.copysign(1.0, radius)
    assert math.tan(dpsi) == pytest.approx(slope, rel=1e-12)


def test_small_offset_limit_and_straight_track():
    dy, dpsi = rail_offsets(0.9, 60.0)
    assert dy == pytest.approx(0.9**2 / 120.0, rel=1e-4)  # x²/(2R)
    assert dpsi == pytest.approx(0.9 / 60.0, rel=1e-4)
    assert rail_offsets(0.9, None) == (0.0, 0.0)
    assert rail_offsets(0.9, math.inf) == (0.0, 0.0)
    assert curvature(None) == 0.0 and curvature(-50.0) == -0.02


def test_errors():
    with pytest.raises(ValueError, match="beyond"):
        rail_offsets(30.0, 25.0)
    with pytest.raises(ValueError, match="non-zero"):
        curvature(0.0)
    assert all(math.isnan(v) for v in rail_offsets_kernel(30.0, 1 / 25.0))


@pytest.mark.parametrize("x, kappa", [(0.9, 1 / 60.0), (-0.9, 1 / 25.0), (3.0, 0.0)])
def test_kernel_matches_pure_python(x, kappa):
    # Same function with numba off (coverage of the kernel body); under NUMBA_DISABLE_JIT=1 the
    # kernel is the plain Python function already.
    py_func = getattr(rail_offsets_kernel, "py_func", rail_offsets_kernel)
    np.testing.assert_allclose(rail_offsets_kernel(x, kappa), py_func(x, kappa), rtol=1e-15)
