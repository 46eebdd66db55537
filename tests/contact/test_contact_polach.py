"""Polach's creep-force method (docs/references.md §4), the friction presets, and the agreement of
FASTSIM with the matched reduced slope (variants III/IV wear evaluation)."""

import math

import numpy as np
import pytest

from tramwear_cli.contact import (
    FRICTION_VARIANTS,
    fastsim,
    fastsim_flex_factor,
    friction_variant,
    initial_slope_flex_factor,
    kalker_coefficients,
    polach,
    polach_flex_factor_kernel,
    polach_global_mu_kernel,
    polach_kernel,
)

A_, B_, N_, G_, NU = 6e-3, 5e-3, 46e3, 80.8e9, 0.3


@pytest.mark.parametrize("kernel", [polach_kernel, getattr(polach_kernel, "py_func", polach_kernel)], ids=["jit", "py"])
def test_linear_limit_matches_kalker(kernel):
    """kA = kS = 1, small creepage: Fx = -G a b C11 xi_x, Fy = -G a b C22 xi_y (docs/references.md §2.1)."""
    C = kalker_coefficients(A_ / B_, NU)
    fx, fy = kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 1e-7, 0.0, 0.0)
    assert fx == pytest.approx(-G_ * A_ * B_ * C[0] * 1e-7, rel=1e-6)
    fx, fy = kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 0.0, 1e-7, 0.0)
    assert fy == pytest.approx(-G_ * A_ * B_ * C[1] * 1e-7, rel=1e-6) and fx == 0.0


@pytest.mark.parametrize("a, b", [(6e-3, 5e-3), (3e-3, 8e-3), (9e-3, 3e-3)])
def test_pure_spin_limit_is_kalker(a, b):
    """Small pure spin: Fy -> -G (ab)^1.5 C23 phi (docs/references.md §4.2 with the xi_yC rule)."""
    C = kalker_coefficients(a / b, NU)
    fx, fy = polach_kernel(a, b, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 0.0, 0.0, 1e-4)
    assert fy == pytest.approx(-G_ * (a * b) ** 1.5 * C[2] * 1e-4, rel=1e-5)
    assert fx == 0.0
    _, fy_neg = polach_kernel(a, b, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 0.0, 0.0, -1e-4)
    assert fy_neg == pytest.approx(-fy, rel=1e-12)


def test_saturation_and_closed_form_curve():
    """F = (2 mu Q/pi)[eps/(1+eps^2) + atan eps] for kA = kS = 1 (Polach 1999/2005): at
    eps = 1 F = mu Q (1/2 + pi/4)(2/pi); F -> mu Q for large creepage."""
    C = kalker_coefficients(A_ / B_, NU)
    xi = 4 * N_ * 0.3 / (math.pi * G_ * A_ * B_ * C[0])  # eps = 1
    fx, _ = polach_kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, xi, 0.0, 0.0)
    assert -fx == pytest.approx(0.3 * N_ * (2 / math.pi) * (0.5 + math.pi / 4), rel=1e-12)
    fx, fy = polach_kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 0.3, 0.4, 0.0)
    assert math.hypot(fx, fy) == pytest.approx(0.3 * N_, rel=2e-3)
    assert fx / fy == pytest.approx(0.3 / 0.4)  # force along the creepage


def test_reduction_factors_lower_initial_slope():
    """kA, kS reduce the initial slope by (kA + kS)/2 and keep the saturation at mu Q."""
    C = kalker_coefficients(A_ / B_, NU)
    full = polach_kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 1.0, 1.0, 0.0, 1e-7, 0.0)[1]
    red = polach_kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 0.3, 0.15, 0.0, 1e-7, 0.0)[1]
    assert red / full == pytest.approx(0.225, rel=1e-6)
    sat = polach_kernel(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 0.3, 0.15, 0.0, 10.0, 0.0)[1]
    assert -sat == pytest.approx(0.3 * N_, rel=2e-3)


def test_velocity_dependent_mu_gives_falling_branch():
    """With Polach's law at the global slip velocity (variant II at 6 m/s), the force peaks
    and falls towards mu_inf Q = A mu0 Q."""
    v = FRICTION_VARIANTS["II"]
    xis = np.geomspace(1e-4, 1.0, 60)
    f = np.array([-polach(A_, B_, N_, G_, NU, v.mu0, 0, x, 0, friction=(v.A, v.B), speed=6.0).fy for x in xis])
    k = int(np.argmax(f))
    assert 0 < k < len(f) - 5
    assert (np.diff(f[k + 1:]) < 0).all()
    mu_end = v.mu0 * ((1 - v.A) * math.exp(-v.B * 6.0) + v.A)
    assert f[-1] / N_ == pytest.approx(mu_end, rel=0.01)
    assert polach_global_mu_kernel(0.3, 0.4, 0.4, 6.0, 0.0, 0.0) == 0.3


def test_friction_presets():
    """docs/design.md §4 table."""
    I, II, III, IV = (FRICTION_VARIANTS[k] for k in ("I", "II", "III", "IV"))
    assert (I.mu0, I.A, I.B, I.method) == (0.30, 0.4, 0.4, "fastsim")
    assert (II.mu0, II.A, II.B, II.method) == (0.25, 0.4, 0.2, "fastsim")
    assert (III.mu0, III.kA, III.kS / III.kA, III.method) == (0.25, 0.30, pytest.approx(0.5), "polach")
    assert (IV.mu0, IV.kA, IV.kS / IV.kA, IV.method) == (0.13, 0.15, pytest.approx(0.334), "polach")
    assert I.mu(0.0) == 0.30 and I.mu(1e6) == pytest.approx(0.12)
    assert friction_variant("III") is III
    with pytest.raises(ValueError, match=r"friction variant 'iii' is not allowed; did you mean 'III'\?"):
        friction_variant("iii")  # one rule with the scenario files (tramwear_cli.choices)
    with pytest.raises(ValueError, match="friction variant 'V' is not allowed; allowed: I, II, III, IV"):
        friction_variant("V")


@pytest.mark.parametrize("variant", ["III", "IV"])
@pytest.mark.parametrize("a, b", [(6e-3, 5e-3), (3e-3, 6e-3), (8e-3, 4e-3)])
def test_fastsim_with_matched_flex_factor_agrees_with_polach(variant, a, b):
    """Variants III/IV: FASTSIM (20x20) with the creepage-dependent flex_factor reproduces
    Polach's reduced creep forces within 2.5 % from 1e-5 to 0.2 creepage, in three creepage
    directions; the constant initial-slope factor (kA+kS)/2 alone is right only at small
    creepage (up to +45 % off in between)."""
    v = FRICTION_VARIANTS[variant]
    worst, worst_const = 0.0, 0.0
    for xi in np.geomspace(1e-5, 0.2, 25):
        for xx, xy in ((0.0, xi), (xi, 0.0), (0.6 * xi, 0.8 * xi)):
            p = polach(a, b, N_, G_, NU, v.mu0, xx, xy, 0.0, kA=v.kA, kS=v.kS)
            k = fastsim_flex_factor(a, b, N_, G_, NU, v.mu0, v.kA, v.kS, xx, xy)
            f = fastsim(a, b, N_, G_, NU, v.mu0, xx, xy, 0.0, nx=20, ny=20, flex_factor=k)
            f0 = fastsim(a, b, N_, G_, NU, v.mu0, xx, xy, 0.0, nx=20, ny=20,
                         flex_factor=initial_slope_flex_factor(v.kA, v.kS))
            P = math.hypot(p.fx, p.fy)
            worst = max(worst, abs(math.hypot(f.fx, f.fy) / P - 1))
            worst_const = max(worst_const, abs(math.hypot(f0.fx, f0.fy) / P - 1))
            if xi < 3e-4:
                assert abs(math.hypot(f0.fx, f0.fy) / P - 1) < 5e-3
    assert worst < 0.025
    assert worst_const > 0.2


def test_flex_factor_limits():
    assert polach_flex_factor_kernel(0.3, 0.15, 0.0) == pytest.approx(0.225)
    assert polach_flex_factor_kernel(0.3, 0.15, 1e-6) == pytest.approx(0.225, rel=1e-3)
    # kA = kS = 1: FASTSIM and Polach's curve differ by ~7 % at mid creepage (measured), k stays near 1
    assert all(abs(polach_flex_factor_kernel(1.0, 1.0, e) - 1) < 0.15 for e in (0.1, 0.5, 1.0))
    ks = np.array([polach_flex_factor_kernel(0.3, 0.15, e) for e in np.geomspace(1e-3, 1e3, 50)])
    assert (ks > 0).all() and ks.max() < 0.225 * 1.1
    assert ks[-1] < 0.1 * ks[0]  # the reduced curve (kS < kA) saturates much more slowly
