"""Polach's fast creep-force method with reduction factors (physics.md §4.2; Polach 1999,
VSD 33 suppl. 728–739; Polach 2005, Wear 258, 992–1000, eqs. (2)–(3)), and the FASTSIM
flexibility factor that reproduces its reduced creep curve for the wear evaluation.

Translational part: ``F = (2 Q mu/pi) [kA eps/(1 + (kA eps)^2) + arctan(kS eps)]`` with
``eps = pi G a b C_jj xi_C / (4 Q mu)``, ``C_jj = sqrt((C11 xi_x/s)^2 + (C22 xi_y/s)^2)``,
``s = sqrt(xi_x^2 + xi_y^2)``, ``xi_C = sqrt(xi_x^2 + xi_yC^2)`` and the spin rule
``xi_yC = xi_y + phi a`` if ``|xi_y + phi a| > |xi_y|`` else ``xi_y`` (physics.md §4.2: with
this rule the small-spin limit is Kalker's; the opposite test of S5 gives zero force in
pure spin). Components ``Fx = -F xi_x/xi_C``, ``Fy = -F xi_y/xi_C + F_yS``.

Spin part (Polach 1999 via S5): ``K_S = 1 + 6.3 (1 - exp(-a/b))``,
``eps_phi = (8/3) G b sqrt(ab) C23 |xi_yC| / (K_S Q mu)``,
``delta = (eps_phi^2 - 1)/(eps_phi^2 + 1)``,
``F_yS = -(9/16) a Q mu K_S [eps_phi (delta^2/2 - delta^3/3 - 1/6) + (1 - delta^2)^{3/2}/3] phi/xi_C``.
The reduction factors are not applied to the spin term (not verified whether Polach 2005
does; physics.md §10). Denominator ``1 + (kA eps)^2`` as physics.md recommends (the S4
form ``1 + kA eps^2`` is taken as a transcription error).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba

from .kalker import kalker_coefficients_kernel


@numba.njit(cache=True)
def _polach_eps(a, b, normal_force, G, C11, C22, mu, xi_x, xi_y, phi):
    """(eps, xi_C, xi_yC) of Polach's translational part (physics.md §4.2)."""
    s = math.sqrt(xi_x * xi_x + xi_y * xi_y)
    yc = xi_y + phi * a
    xi_yc = yc if abs(yc) > abs(xi_y) else xi_y
    xi_c = math.sqrt(xi_x * xi_x + xi_yc * xi_yc)
    if s > 0.0:
        cjj = math.sqrt((C11 * xi_x / s) ** 2 + (C22 * xi_y / s) ** 2)
    else:
        cjj = C22  # pure spin: the spin-corrected creepage is lateral
    eps = math.pi * G * a * b * cjj * xi_c / (4.0 * normal_force * mu)
    return eps, xi_c, xi_yc


@numba.njit(cache=True)
def polach_kernel(a, b, normal_force, G, C11, C22, C23, mu, kA, kS, xi_x, xi_y, phi):
    """Polach's creep forces on the wheel ``(fx, fy)`` (N); module docstring for formulas.

    a, b (m), normal_force Q (N), G (Pa), C11, C22, C23, mu (use
    :func:`polach_global_mu_kernel` for the velocity-dependent law), kA, kS reduction
    factors, creepages xi_x, xi_y, spin phi (1/m). Zero for Q <= 0, mu <= 0 or no creepage."""
    if normal_force <= 0.0 or mu <= 0.0 or a <= 0.0 or b <= 0.0:
        return 0.0, 0.0
    eps, xi_c, xi_yc = _polach_eps(a, b, normal_force, G, C11, C22, mu, xi_x, xi_y, phi)
    if xi_c <= 0.0:
        return 0.0, 0.0
    ka_e = kA * eps
    F = 2.0 * normal_force * mu / math.pi * (ka_e / (1.0 + ka_e * ka_e) + math.atan(kS * eps))
    fx = -F * xi_x / xi_c
    fy = -F * xi_y / xi_c
    if phi != 0.0:
        ks_sp = 1.0 + 6.3 * (1.0 - math.exp(-a / b))
        e_p = (8.0 / 3.0) * G * b * math.sqrt(a * b) * C23 * abs(xi_yc) / (ks_sp * normal_force * mu)
        d = (e_p * e_p - 1.0) / (e_p * e_p + 1.0)
        one_d2 = 1.0 - d * d
        if one_d2 < 0.0:
            one_d2 = 0.0
        bracket = e_p * (0.5 * d * d - d * d * d / 3.0 - 1.0 / 6.0) + one_d2**1.5 / 3.0
        fy += -(9.0 / 16.0) * a * normal_force * mu * ks_sp * bracket * phi / xi_c
    return fx, fy


@numba.njit(cache=True)
def _kalker_curve(x):
    """Polach's creep function with kA = kS = 1 (normalised by 2Q mu/pi)."""
    return x / (1.0 + x * x) + math.atan(x)


@numba.njit(cache=True)
def polach_flex_factor_kernel(kA, kS, eps):
    """FASTSIM flexibility factor k(eps) so that the unreduced creep function at ``k eps``
    equals Polach's reduced one at ``eps``:
    ``x/(1+x^2) + atan x = kA eps/(1+(kA eps)^2) + atan(kS eps)``, ``x = k eps``.

    For eps -> 0, k -> (kA + kS)/2, Polach's reduced initial slope (physics.md §4.2).
    Solved by safeguarded Newton (the left side is increasing, derivative 2/(1+x^2)^2)."""
    k0 = 0.5 * (kA + kS)
    if eps <= 1e-12:
        return k0
    ka_e = kA * eps
    target = ka_e / (1.0 + ka_e * ka_e) + math.atan(kS * eps)
    cap = 0.5 * math.pi * (1.0 - 1e-12)
    if target >= cap:
        target = cap
    lo = 0.0
    hi = 1e300
    x = k0 * eps
    for _ in range(100):
        f = _kalker_curve(x) - target
        if f > 0.0:
            hi = x
        else:
            lo = x
        dfx = 2.0 / ((1.0 + x * x) ** 2)
        xn = x - f / dfx
        if not (lo < xn < hi):
            xn = 0.5 * (lo + hi) if hi < 1e299 else 2.0 * x + 1.0
        if abs(xn - x) <= 1e-13 * (1.0 + x):
            x = xn
            break
        x = xn
    return x / eps


@numba.njit(cache=True)
def fastsim_flex_factor_kernel(a, b, normal_force, G, C11, C22, mu, kA, kS, xi_x, xi_y, phi):
    """FASTSIM ``flex_factor`` making FASTSIM's creep force follow Polach's reduced curve at
    this contact's creepage (variants III/IV wear evaluation): evaluates Polach's eps
    (spin-corrected creepage, physics.md §4.2) and returns :func:`polach_flex_factor_kernel`."""
    if normal_force <= 0.0 or mu <= 0.0 or a <= 0.0 or b <= 0.0:
        return 0.5 * (kA + kS)
    eps, _, _ = _polach_eps(a, b, normal_force, G, C11, C22, mu, xi_x, xi_y, phi)
    return polach_flex_factor_kernel(kA, kS, eps)


def initial_slope_flex_factor(kA: float, kS: float) -> float:
    """Constant FASTSIM ``flex_factor`` that matches only Polach's initial slope: (kA + kS)/2."""
    return 0.5 * (kA + kS)


class PolachResult(NamedTuple):
    fx: float
    fy: float
    mu: float


def polach(a, b, normal_force, shear_modulus, poisson, mu, xi_x, xi_y, phi, *, kA=1.0, kS=1.0,
           friction=None, speed=0.0) -> PolachResult:
    """Polach's creep forces on the wheel (N). ``mu`` is mu0; ``friction=(A, B)`` with
    ``speed`` (m/s) evaluates Polach's law at the global slip velocity."""
    if not (a > 0 and b > 0 and normal_force > 0 and shear_modulus > 0 and mu > 0):
        raise ValueError("polach needs a, b > 0 (m), normal_force > 0 (N), shear_modulus > 0 (Pa), mu > 0")
    if not (0 < kS <= kA <= 1.0):
        raise ValueError(f"Polach's reduction factors need 0 < kS <= kA <= 1, got kA={kA}, kS={kS}")
    from .friction import polach_global_mu_kernel

    m = mu if friction is None else polach_global_mu_kernel(mu, friction[0], friction[1], speed, xi_x, xi_y)
    C11, C22, C23, _ = kalker_coefficients_kernel(a / b, poisson)
    fx, fy = polach_kernel(a, b, normal_force, shear_modulus, C11, C22, C23, m, kA, kS, xi_x, xi_y, phi)
    return PolachResult(fx, fy, float(m))


def fastsim_flex_factor(a, b, normal_force, shear_modulus, poisson, mu, kA, kS, xi_x, xi_y, phi=0.0) -> float:
    """Python wrapper of :func:`fastsim_flex_factor_kernel` (Kalker coefficients from a/b, ν)."""
    C11, C22, _, _ = kalker_coefficients_kernel(a / b, poisson)
    return float(fastsim_flex_factor_kernel(a, b, normal_force, shear_modulus, C11, C22, mu, kA, kS,
                                            xi_x, xi_y, phi))
