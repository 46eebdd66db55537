"""The wheels of the tram module's bogie, in index order 0..3 (docs/conventions.md §1).

A module of its own, with no imports, so that light readers (the ETC plot, the stored
linear curves) take the names from the same place as the vehicle model and the kernel.
"""

WHEELS: tuple[str, ...] = ("front_outer", "front_inner", "rear_outer", "rear_inner")
"""Wheel order of every per-wheel array."""

WHEELSET_WHEELS: dict[str, tuple[str, str]] = {
    "front": ("front_outer", "front_inner"),
    "rear": ("rear_outer", "rear_inner"),
}
"""The two wheels of each wheelset (docs/conventions.md §1); the first is wheel 0 of the
coupled ETC's transfer matrix (``etc.coupled``)."""


def wheelset_partner(wheel: str) -> str:
    """The other wheel of ``wheel``'s wheelset (front_outer <-> front_inner, rear_outer <->
    rear_inner)."""
    for pair in WHEELSET_WHEELS.values():
        if wheel in pair:
            return pair[1 - pair.index(wheel)]
    raise ValueError(f"unknown wheel {wheel!r}; allowed: {', '.join(WHEELS)}")
