"""Friction law and the named friction variants I–IV (docs/design.md §4).

Polach's velocity-dependent friction (Polach 2005, Wear 258, eq. (4); docs/references.md §4.1):
``mu(w) = mu0 [(1 - A) exp(-B w) + A]``, ``w`` the slip velocity (m/s), ``A = mu_inf/mu0``,
``B`` (s/m). ``B = 0`` gives Coulomb friction ``mu0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba

from tramwear_cli.choices import check_choice


@numba.njit(cache=True)
def polach_friction_kernel(mu0, A, B, w):
    """Polach's ``mu(w)`` for slip velocity ``w`` (m/s); docs/references.md §4.1."""
    return mu0 * ((1.0 - A) * math.exp(-B * abs(w)) + A)


@numba.njit(cache=True)
def polach_global_mu_kernel(mu0, A, B, speed, xi_x, xi_y):
    """Friction coefficient for Polach's method from the global slip velocity
    ``w = V sqrt(xi_x^2 + xi_y^2)`` (creepage x speed, as in Polach 2005; docs/references.md §4.1)."""
    w = speed * math.sqrt(xi_x * xi_x + xi_y * xi_y)
    return mu0 * ((1.0 - A) * math.exp(-B * w) + A)


@dataclass(frozen=True)
class FrictionVariant:
    """One friction condition. ``mu0`` static friction, ``A = mu_inf/mu0``, ``B`` (s/m) of
    Polach's law; ``kA``, ``kS`` Polach's reduction factors (1 = none); ``method`` the
    tangential model: ``"fastsim"`` (variants I, II) or ``"polach"`` (III, IV; the wear
    evaluation then uses FASTSIM with the matched reduced slope, see
    :func:`tramwear_cli.contact.polach.fastsim_flex_factor`)."""

    name: str
    mu0: float
    A: float
    B: float
    kA: float
    kS: float
    method: str
    description: str

    def mu(self, slip_velocity: float) -> float:
        return float(polach_friction_kernel(self.mu0, self.A, self.B, slip_velocity))


FRICTION_VARIANTS = {
    "I": FrictionVariant("I", 0.30, 0.4, 0.4, 1.0, 1.0, "fastsim", "dry (baseline)"),
    "II": FrictionVariant("II", 0.25, 0.4, 0.2, 1.0, 1.0, "fastsim", "wet"),
    "III": FrictionVariant("III", 0.25, 0.4, 0.2, 0.30, 0.5 * 0.30, "polach", "friction modifier"),
    "IV": FrictionVariant("IV", 0.13, 0.4, 0.2, 0.15, 0.334 * 0.15, "polach", "contaminated (leaves, oil)"),
}
"""docs/design.md §4 table: kS given there as kS/kA (0.5 and 0.334)."""

FRICTION_ALIASES = {"dry": "I", "wet": "II", "friction modifier": "III", "modifier": "III",
                    "contaminated": "IV", "leaves": "IV", "oil": "IV"}
"""Words users write for the variants (their descriptions): suggested in the error, not accepted."""


def friction_variant(name: str) -> FrictionVariant:
    """The variant named exactly ``name``; a wrong name (also ``ii`` for ``II``) raises
    ``ValueError`` with a suggestion, by the rule the scenario files follow
    (:mod:`tramwear_cli.choices`)."""
    return FRICTION_VARIANTS[check_choice(name, FRICTION_VARIANTS, "friction variant ", FRICTION_ALIASES)]
