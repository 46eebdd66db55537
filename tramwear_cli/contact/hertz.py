"""Hertz normal contact of one patch (docs/references.md §1).

The undeformed gap near the contact point is ``h = A x^2 + B y^2`` (A, B in 1/m: half the
relative curvatures along and across the rolling direction x). The ellipse shape follows
from the curvature ratio through complete elliptic integrals (docs/references.md §1.2, after
CONTACT ``eli``/``hzcalc3d``, Vollebregt & Kalker):

    A_min/A_max = g^2 (K - E) / (E - g^2 K),   g = minor/major,  K = K(e), E = E(e), e^2 = 1 - g^2

The kernels do not solve this per call: at import, g, K and E are tabulated against
``t = ln(A_min/A_max)`` on a uniform grid of 8193 points over [ln 1e-6, 0] (solved by bisection with
scipy's elliptic integrals) and interpolated linearly; the relative interpolation error
is < 1e-6 (tests/contact/test_contact_hertz.py). Ratios below 1e-6 are clamped to the table end.

Semi-axes, approach and peak pressure (docs/references.md §1.3, CONTACT ``hzcalc3d``):
``rho = 2/(A+B)``, ``c = sqrt(ab) = [3 N rho E / (4 pi E* sqrt(g))]^(1/3)``,
major = ``c/sqrt(g)``, minor = ``c sqrt(g)``, approach ``delta = 2 minor^2 K / (rho E)``,
``p0 = 3N/(2 pi a b)``; inverse ``c = sqrt(delta rho E / (2 K g))``,
``N = 4 pi E* c^3 sqrt(g) / (3 rho E)``. The major axis lies along the direction of the
smaller curvature (a is major when A <= B).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from scipy.special import ellipe, ellipkm1

from tramwear_cli.materials import STEEL_POISSON, STEEL_YOUNG_MODULUS_PA, contact_modulus

RATIO_MIN = 1e-6
"""Smallest curvature ratio A_min/A_max tabulated; smaller ratios are clamped to it."""

_NT = 8193
_T_MIN = math.log(RATIO_MIN)
_DT = -_T_MIN / (_NT - 1)


def shape_exact(g):
    """Curvature ratio A_min/A_max, K and E for ellipse ratio g = minor/major (vectorised).

    Uses K(m = 1 - g^2) = ellipkm1(g^2) for accuracy at small g (docs/references.md §1.2)."""
    g = np.asarray(g, dtype=float)
    g2 = g * g
    K = ellipkm1(g2)
    E = ellipe(1.0 - g2)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(g2 < 1.0, g2 * (K - E) / (E - g2 * K), 1.0)
    return ratio, K, E


def _build_table():
    t = _T_MIN + _DT * np.arange(_NT)
    target = np.exp(t)
    lo = np.full(_NT, math.log(1e-9))
    hi = np.zeros(_NT)
    for _ in range(90):  # bisection in ln g; the ratio increases with g
        mid = 0.5 * (lo + hi)
        r, _, _ = shape_exact(np.exp(mid))
        below = r < target
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    g = np.exp(0.5 * (lo + hi))
    g[-1] = 1.0
    _, K, E = shape_exact(g)
    K[-1] = E[-1] = 0.5 * math.pi
    return g, K, E


_G_TAB, _K_TAB, _E_TAB = _build_table()


@numba.njit(cache=True)
def ellipse_shape_kernel(A, B):
    """Interpolated ``(g, K, E, a_is_major)`` for curvatures A, B (1/m, both > 0)."""
    if A <= B:
        ratio = A / B
        a_major = True
    else:
        ratio = B / A
        a_major = False
    if ratio < RATIO_MIN:
        ratio = RATIO_MIN
    x = (math.log(ratio) - _T_MIN) / _DT
    i = int(x)
    if i >= _NT - 1:
        i = _NT - 2
    if i < 0:
        i = 0
    f = x - i
    g = _G_TAB[i] + f * (_G_TAB[i + 1] - _G_TAB[i])
    K = _K_TAB[i] + f * (_K_TAB[i + 1] - _K_TAB[i])
    E = _E_TAB[i] + f * (_E_TAB[i + 1] - _E_TAB[i])
    return g, K, E, a_major


@numba.njit(cache=True)
def hertz_from_force_kernel(A, B, normal_force, e_star):
    """Hertz patch from the normal force (docs/references.md §1.3, CONTACT hzcalc3d, force given).

    A, B (1/m) gap coefficients along/across rolling; normal_force (N); e_star (Pa), the
    contact modulus E* = E/(2(1-nu^2)) for equal materials.
    Returns (penetration m, a m, b m, p0 Pa); all zero if normal_force <= 0 or A, B <= 0."""
    if normal_force <= 0.0 or A <= 0.0 or B <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    g, K, E, a_major = ellipse_shape_kernel(A, B)
    rho = 2.0 / (A + B)
    sg = math.sqrt(g)
    c = (3.0 * normal_force * rho * E / (4.0 * math.pi * e_star * sg)) ** (1.0 / 3.0)
    major = c / sg
    minor = c * sg
    pen = 2.0 * minor * minor * K / (rho * E)
    p0 = 3.0 * normal_force / (2.0 * math.pi * major * minor)
    if a_major:
        return pen, major, minor, p0
    return pen, minor, major, p0


@numba.njit(cache=True)
def hertz_from_penetration_kernel(A, B, penetration, e_star):
    """Hertz patch from the approach (docs/references.md §1.3, CONTACT hzcalc3d, penetration given).

    Returns (normal_force N, a m, b m, p0 Pa); all zero if penetration <= 0 or A, B <= 0."""
    if penetration <= 0.0 or A <= 0.0 or B <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    g, K, E, a_major = ellipse_shape_kernel(A, B)
    rho = 2.0 / (A + B)
    sg = math.sqrt(g)
    c = math.sqrt(penetration * rho * E / (2.0 * K * g))
    normal_force = 4.0 * math.pi * e_star * c * c * c * sg / (3.0 * rho * E)
    major = c / sg
    minor = c * sg
    p0 = 3.0 * normal_force / (2.0 * math.pi * major * minor)
    if a_major:
        return normal_force, major, minor, p0
    return normal_force, minor, major, p0


class HertzResult(NamedTuple):
    """One Hertz patch, SI units: semi-axes ``a`` (rolling direction) and ``b`` (m),
    ``penetration`` (approach, m), ``max_pressure`` p0 (Pa), ``normal_force`` (N)."""

    a: float
    b: float
    penetration: float
    max_pressure: float
    normal_force: float


def _check(A, B, young_modulus, poisson):
    if not (A > 0.0 and B > 0.0):
        raise ValueError(f"Hertz needs positive curvature coefficients A, B (1/m), got A={A!r}, B={B!r}")
    if not (young_modulus > 0.0 and -1.0 < poisson < 0.5):
        raise ValueError(f"need E > 0 and -1 < nu < 0.5, got E={young_modulus!r}, nu={poisson!r}")


def hertz(A, B, normal_force, young_modulus=STEEL_YOUNG_MODULUS_PA, poisson=STEEL_POISSON) -> HertzResult:
    """Hertz patch for gap ``h = A x^2 + B y^2`` (A, B in 1/m) pressed by ``normal_force`` (N),
    both bodies of steel with ``young_modulus`` (Pa) and ``poisson``."""
    _check(A, B, young_modulus, poisson)
    if normal_force < 0.0:
        raise ValueError(f"normal force must be >= 0 N, got {normal_force!r}")
    pen, a, b, p0 = hertz_from_force_kernel(A, B, normal_force, contact_modulus(young_modulus, poisson))
    return HertzResult(a, b, pen, p0, float(normal_force))


def hertz_from_penetration(A, B, penetration, young_modulus=STEEL_YOUNG_MODULUS_PA, poisson=STEEL_POISSON) -> HertzResult:
    """Hertz patch from the approach ``penetration`` (m) instead of the force."""
    _check(A, B, young_modulus, poisson)
    n, a, b, p0 = hertz_from_penetration_kernel(A, B, penetration, contact_modulus(young_modulus, poisson))
    return HertzResult(a, b, max(penetration, 0.0), p0, n)
