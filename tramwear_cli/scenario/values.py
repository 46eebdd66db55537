"""Allowed values of the enumerated scenario keys, as the scenario layer sees them.

The names belong to the layers that implement them and are taken from there, so a value the
schema accepts is always one the model knows: friction variants from ``contact.friction``,
flexibility configurations from ``vehicle.axle_bridge``, wheelset types and wheel names from
``vehicle.model``, named profiles from ``profiles``.
"""

from __future__ import annotations

from tramwear_cli.contact.friction import FRICTION_ALIASES  # noqa: F401 - words suggested for the variants
from tramwear_cli.contact.friction import FRICTION_VARIANTS as _FRICTION_PRESETS
from tramwear_cli.profiles import RAIL_PROFILES as _RAIL_PROFILES
from tramwear_cli.profiles import WHEEL_PROFILES as _WHEEL_PROFILES
from tramwear_cli.vehicle.axle_bridge import CONFIGS
from tramwear_cli.vehicle.model import WHEELSET_TYPES
from tramwear_cli.wheels import WHEELS  # noqa: F401 - the allowed wheel names, in index order 0..3

FRICTION_VARIANTS: tuple[str, ...] = tuple(_FRICTION_PRESETS)
"""Friction variants I–IV (dry, wet, friction modifier, contaminated; docs/contact.md)."""

FLEXIBILITIES: tuple[str, ...] = tuple(CONFIGS)
"""A rigid bridge + rigid wheel, B rigid bridge + resilient wheel, C flexible bridge + rigid
wheel, D flexible bridge + resilient wheel (docs/vehicle_model.md)."""

WHEELSETS: tuple[str, ...] = tuple(WHEELSET_TYPES)
"""Independently rotating wheels on an axle bridge, or a solid rotating axle."""

WHEEL_PROFILES: tuple[str, ...] = tuple(_WHEEL_PROFILES)
"""Named wheel profiles; any other value must be a profile file path."""

RAIL_PROFILES: tuple[str, ...] = tuple(_RAIL_PROFILES)
"""Named rail profiles; any other value must be a profile file path."""

UNSWEEPABLE_KEYS: tuple[str, ...] = ("excitation.orders", "excitation.wheels")
"""Keys that expand into work units rather than cases, so a sweep over them makes no sense."""
