"""Hertz normal contact against closed forms, the exact elliptic-integral solution and the
published test vectors / Table 1 of docs/references.md §1."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1

from tramwear_cli.contact import contact_modulus, hertz, hertz_from_force_kernel, hertz_from_penetration
from tramwear_cli.contact.hertz import ellipse_shape_kernel, hertz_from_penetration_kernel, shape_exact

E_STEEL = 210e9


def exact_g(ratio):
    """Reference: solve docs/references.md §1.2 for g by Brent's method (per call, slow)."""
    if ratio >= 1.0:
        return 1.0
    return brentq(lambda g: shape_exact(g)[0] - ratio, 1e-9, 1.0 - 1e-15, xtol=1e-15, rtol=1e-15)


def exact_hertz(A, B, N, e_star):
    """Reference Hertz solution of docs/references.md §1.3 with exact elliptic integrals."""
    ratio = min(A, B) / max(A, B)
    g = exact_g(ratio)
    K, E = ellipkm1(g * g), ellipe(1 - g * g)
    rho = 2 / (A + B)
    c = (3 * N * rho * E / (4 * math.pi * e_star * math.sqrt(g))) ** (1 / 3)
    major, minor = c / math.sqrt(g), c * math.sqrt(g)
    pen = 2 * minor**2 * K / (rho * E)
    a, b = (major, minor) if A <= B else (minor, major)
    return pen, a, b, 3 * N / (2 * math.pi * a * b)


@pytest.mark.parametrize("R, N", [(0.02, 1e3), (0.32, 46e3), (1.0, 100e3)])
def test_sphere_on_plane_closed_form(R, N):
    es = contact_modulus(E_STEEL, 0.3)
    res = hertz(1 / (2 * R), 1 / (2 * R), N, E_STEEL, 0.3)
    a = (3 * N * R / (4 * es)) ** (1 / 3)
    assert res.a == pytest.approx(a, rel=1e-9)
    assert res.b == pytest.approx(a, rel=1e-9)
    assert res.penetration == pytest.approx(a * a / R, rel=1e-9)
    assert res.max_pressure == pytest.approx(3 * N / (2 * math.pi * a * a), rel=1e-9)


def test_contact_vector_1_fastsim_inp():
    """docs/references.md §1.5 vector 1 (CONTACT examples/fastsim.inp case 1; S1 reference output)."""
    G, nu = 82e9, 0.28
    E = 2 * G * (1 + nu)
    res = hertz(0.8464, 2.406, 82e3, E, nu)  # S1: A = 0.8464e-3, B = 2.406e-3 1/mm
    assert res.a == pytest.approx(8.0e-3, rel=2e-4)
    assert res.b == pytest.approx(4.0e-3, rel=2e-4)
    assert res.penetration == pytest.approx(0.09266e-3, rel=3e-4)
    assert res.max_pressure == pytest.approx(1223e6, rel=1e-3)


@pytest.mark.parametrize("A, B, N, nu, a, b, pen, p0", [
    (1 / 0.66, 1 / 0.60, 40e3, 0.28, 4.4996e-3, 4.2226e-3, 60.39e-6, 1005e6),
    (1 / 0.68, 1 / 0.16, 50e3, 0.30, 5.916e-3, 2.274e-3, 83.79e-6, 1774e6),
])
def test_contact_vectors_2_3(A, B, N, nu, a, b, pen, p0):
    res = hertz(A, B, N, E_STEEL, nu)
    assert res.a == pytest.approx(a, rel=2e-4)
    assert res.b == pytest.approx(b, rel=3e-4)
    assert res.penetration == pytest.approx(pen, rel=2e-4)
    assert res.max_pressure == pytest.approx(p0, rel=5e-4)


# docs/references.md Table 1, computed columns: theta (deg), b/a, m, n, G8
TABLE_1 = [
    (10, 0.04704, 6.612, 0.3110, 0.4280), (20, 0.10801, 3.816, 0.4121, 0.6038),
    (30, 0.18057, 2.731, 0.4931, 0.7263), (40, 0.26562, 2.136, 0.5673, 0.8177),
    (50, 0.36524, 1.754, 0.6407, 0.8867), (60, 0.48263, 1.486, 0.7171, 0.9376),
    (70, 0.62246, 1.285, 0.7999, 0.9726), (80, 0.79155, 1.128, 0.8927, 0.9932),
    (90, 1.0, 1.0, 1.0, 1.0), (2, None, 22.24, 0.1692, 0.1793), (0.5, None, 60.97, 0.1022, 0.0812),
]


@pytest.mark.parametrize("theta, b_over_a, m, n, g8", TABLE_1)
def test_table_1_timoshenko_coefficients(theta, b_over_a, m, n, g8):
    """m, n, G8 against theta (docs/references.md §1.4): cos(theta) = (B - A)/(A + B)."""
    ct = math.cos(math.radians(theta))
    A = 1.0
    B = A * (1 + ct) / (1 - ct) if theta < 90 else A
    N, es = 10e3, contact_modulus(E_STEEL, 0.3)
    pen, a, b, _ = hertz_from_force_kernel(A, B, N, es)
    Z = (3 * N * (2 / (A + B)) / (8 * es)) ** (1 / 3)
    if b_over_a is not None:
        assert b / a == pytest.approx(b_over_a, rel=2e-4)
    assert a / Z == pytest.approx(m, rel=3e-4)
    assert b / Z == pytest.approx(n, rel=5e-4)
    assert pen / ((3 * N / (4 * es)) ** 2 * (A + B)) ** (1 / 3) == pytest.approx(g8, rel=5e-4)


def test_interpolated_shape_matches_exact_solution():
    """The import-time table with linear interpolation is within 1e-6 of the exact Brent solution
    (the brief asks < 1e-4) over curvature ratios 1e-6 … 1, including off-grid points."""
    rng = np.random.default_rng(1)
    ratios = np.concatenate([10 ** rng.uniform(-6, 0, 300), [1e-6, 1e-4, 0.5, 0.999999, 1.0]])
    worst = 0.0
    for r in ratios:
        g, K, E, a_major = ellipse_shape_kernel(r, 1.0)
        ge = exact_g(r)
        _, Ke, Ee = shape_exact(ge)
        worst = max(worst, abs(g / ge - 1), abs(K / Ke - 1) if ge < 1 else 0, abs(E / Ee - 1) if ge < 1 else 0)
        assert a_major
    assert worst < 1e-6


@pytest.mark.parametrize("kernel", [hertz_from_force_kernel, getattr(hertz_from_force_kernel, "py_func", hertz_from_force_kernel)], ids=["jit", "py"])
def test_against_exact_both_orientations(kernel):
    es = contact_modulus(E_STEEL, 0.3)
    for A, B in [(1.56, 1.67), (1.56, 38.5), (20.0, 0.8), (0.5, 5000.0)]:
        got = kernel(A, B, 30e3, es)
        ref = exact_hertz(A, B, 30e3, es)
        np.testing.assert_allclose(got, ref, rtol=2e-6)


def test_swapping_curvatures_swaps_axes():
    r1 = hertz(1.0, 7.0, 20e3)
    r2 = hertz(7.0, 1.0, 20e3)
    assert r1.a == pytest.approx(r2.b, rel=1e-12) and r1.b == pytest.approx(r2.a, rel=1e-12)
    assert r1.a > r1.b  # major axis along the smaller curvature
    assert r1.penetration == pytest.approx(r2.penetration, rel=1e-12)


@pytest.mark.parametrize("kernel", [hertz_from_penetration_kernel, getattr(hertz_from_penetration_kernel, "py_func", hertz_from_penetration_kernel)],
                         ids=["jit", "py"])
def test_inverse_recovers_force(kernel):
    """docs/references.md §1.5 vector 4: N -> delta -> N to round-off; and N ∝ delta^1.5."""
    es = contact_modulus(E_STEEL, 0.3)
    for A, B, N in [(1.56, 1.67, 46e3), (0.52, 38.5, 5e3), (30.0, 2.0, 80e3)]:
        pen, a, b, p0 = hertz_from_force_kernel(A, B, N, es)
        N2, a2, b2, p02 = kernel(A, B, pen, es)
        assert N2 == pytest.approx(N, rel=1e-12)
        assert (a2, b2, p02) == pytest.approx((a, b, p0), rel=1e-12)
        assert kernel(A, B, 2 * pen, es)[0] == pytest.approx(N * 2**1.5, rel=1e-12)


def test_degenerate_inputs_give_zero_and_api_checks():
    es = contact_modulus(E_STEEL, 0.3)
    assert hertz_from_force_kernel(1.0, 1.0, 0.0, es) == (0.0, 0.0, 0.0, 0.0)
    assert hertz_from_penetration_kernel(1.0, 1.0, -1e-6, es) == (0.0, 0.0, 0.0, 0.0)
    assert hertz_from_penetration(1.0, 1.0, 0.0).normal_force == 0.0
    with pytest.raises(ValueError, match="positive curvature"):
        hertz(-1.0, 1.0, 1e3)
    with pytest.raises(ValueError, match="normal force"):
        hertz(1.0, 1.0, -5.0)
