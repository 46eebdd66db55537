"""Allowed values of the enumerated scenario keys: the one place the scenario layer keeps them.

Names owned by other layers are imported from them when those layers exist; the literal
lists below are a fallback only until then (the friction variants belong to
``tramwear_cli.contact.friction``).
"""

from __future__ import annotations

WHEEL_NAMES: tuple[str, ...] = ("front_outer", "front_inner", "rear_outer", "rear_inner")
"""Wheels in index order 0..3 (docs/conventions.md §1)."""

FLEXIBILITIES: tuple[str, ...] = ("A", "B", "C", "D")
"""A rigid bridge + rigid wheel, B rigid bridge + resilient wheel, C flexible bridge + rigid
wheel, D flexible bridge + resilient wheel (DESIGN.md §3)."""

WHEELSETS: tuple[str, ...] = ("irw", "solid")
"""Independently rotating wheels on an axle bridge, or a solid rotating axle (DESIGN.md §3)."""

WHEEL_PROFILES: tuple[str, ...] = ("baseline", "case_a")
"""Named wheel profiles (DESIGN.md §4); any other value must be a profile file path."""

RAIL_PROFILES: tuple[str, ...] = ("ri60n",)
"""Named rail profiles (DESIGN.md §4); any other value must be a profile file path."""

_FALLBACK_FRICTION_VARIANTS: tuple[str, ...] = ("I", "II", "III", "IV")


def _friction_variants() -> tuple[str, ...]:
    try:
        from tramwear_cli.contact.friction import FRICTION_VARIANTS
    except ImportError:  # contact layer not there yet: DESIGN.md §4 table
        return _FALLBACK_FRICTION_VARIANTS
    return tuple(FRICTION_VARIANTS)  # a mapping gives its keys


FRICTION_VARIANTS: tuple[str, ...] = _friction_variants()
"""Friction variants I–IV of DESIGN.md §4 (dry, wet, friction modifier, contaminated)."""

UNSWEEPABLE_KEYS: tuple[str, ...] = ("excitation.orders", "excitation.wheels")
"""Keys that expand into work units rather than cases, so a sweep over them makes no sense."""
