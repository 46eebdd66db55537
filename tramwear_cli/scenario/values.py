"""Allowed values of the enumerated scenario keys: the one place the scenario layer keeps them.

The names belong to the layers that implement them and are imported from there:
friction variants from ``contact.friction``, flexibility configurations from
``vehicle.axle_bridge``, wheelset types from ``vehicle.model``, named profiles from
``profiles``. The literal tuples are the fallback used only if such a layer cannot be
imported (they equal DESIGN.md §3–§4).
"""

from __future__ import annotations

import importlib

WHEEL_NAMES: tuple[str, ...] = ("front_outer", "front_inner", "rear_outer", "rear_inner")
"""Wheels in index order 0..3 (docs/conventions.md §1, fixed by the issue)."""


def _names(module: str, attribute: str, fallback: tuple[str, ...]) -> tuple[str, ...]:
    try:
        value = getattr(importlib.import_module(module), attribute)
    except (ImportError, AttributeError):
        return fallback
    return tuple(value)  # a mapping gives its keys


FRICTION_VARIANTS: tuple[str, ...] = _names("tramwear_cli.contact.friction", "FRICTION_VARIANTS", ("I", "II", "III", "IV"))
"""Friction variants I–IV of DESIGN.md §4 (dry, wet, friction modifier, contaminated)."""

FLEXIBILITIES: tuple[str, ...] = _names("tramwear_cli.vehicle.axle_bridge", "CONFIGS", ("A", "B", "C", "D"))
"""A rigid bridge + rigid wheel, B rigid bridge + resilient wheel, C flexible bridge + rigid
wheel, D flexible bridge + resilient wheel (DESIGN.md §3)."""

WHEELSETS: tuple[str, ...] = _names("tramwear_cli.vehicle.model", "WHEELSET_TYPES", ("irw", "solid"))
"""Independently rotating wheels on an axle bridge, or a solid rotating axle (DESIGN.md §3)."""

WHEEL_PROFILES: tuple[str, ...] = _names("tramwear_cli.profiles", "WHEEL_PROFILES", ("baseline", "case_a"))
"""Named wheel profiles (DESIGN.md §4); any other value must be a profile file path."""

RAIL_PROFILES: tuple[str, ...] = _names("tramwear_cli.profiles", "RAIL_PROFILES", ("ri60n",))
"""Named rail profiles (DESIGN.md §4); any other value must be a profile file path."""

UNSWEEPABLE_KEYS: tuple[str, ...] = ("excitation.orders", "excitation.wheels")
"""Keys that expand into work units rather than cases, so a sweep over them makes no sense."""
