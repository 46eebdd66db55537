"""Wheel–rail contact: multi-point contact search, Hertz, Kalker's coefficients, FASTSIM,
Polach and the friction variants (docs/design.md §4, docs/conventions.md §2–3, docs/contact.md).

Kernels (numba, floats and arrays): ``hertz_from_penetration_kernel``,
``hertz_from_force_kernel``, ``kalker_coefficients_kernel``, ``fastsim_kernel``,
``polach_kernel``, ``polach_global_mu_kernel``, ``fastsim_flex_factor_kernel``,
``search_contact_kernel`` (with ``MAX_PATCHES``, ``NFIELDS`` and the ``P_*`` field indices).
Python API: :func:`hertz`, :func:`kalker_coefficients`, :func:`fastsim`, :func:`polach`,
:func:`search_contact`, :data:`FRICTION_VARIANTS`.
"""

from .fastsim import FastsimResult, fastsim, fastsim_kernel
from .friction import (
    FRICTION_VARIANTS,
    FrictionVariant,
    friction_variant,
    polach_friction_kernel,
    polach_global_mu_kernel,
)
from .hertz import (
    HertzResult,
    contact_modulus,
    hertz,
    hertz_from_force_kernel,
    hertz_from_penetration,
    hertz_from_penetration_kernel,
)
from .kalker import kalker_coefficients, kalker_coefficients_kernel
from .polach import (
    PolachResult,
    fastsim_flex_factor,
    fastsim_flex_factor_kernel,
    initial_slope_flex_factor,
    polach,
    polach_flex_factor_kernel,
    polach_kernel,
)
from .kinematic import touch_point, wheelset_geometry
from .patch import (
    MAX_PATCHES,
    NFIELDS,
    P_A,
    P_B,
    P_DELTA,
    P_OVERLAP,
    P_PENETRATION,
    P_RADIUS,
    P_S_RAIL,
    P_S_WHEEL,
    P_X,
    P_Y,
    P_Z,
)
from .search import ContactPatch, search_contact, search_contact_kernel
from .tables import ContactTables, contact_tables

__all__ = [name for name in dir() if not name.startswith("_")]
