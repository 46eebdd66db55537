"""The wheels of the tram module's bogie, in index order 0..3 (docs/conventions.md §1).

A module of its own, with no imports, so that light readers (the ETC plot, the stored
linear curves) take the names from the same place as the vehicle model and the kernel.
"""

WHEELS: tuple[str, ...] = ("front_outer", "front_inner", "rear_outer", "rear_inner")
"""Wheel order of every per-wheel array."""


def wheelset_partner(wheel: str) -> str:
    """The other wheel of ``wheel``'s wheelset (front_outer <-> front_inner, rear_outer <->
    rear_inner)."""
    i = WHEELS.index(wheel)
    return WHEELS[i ^ 1]
