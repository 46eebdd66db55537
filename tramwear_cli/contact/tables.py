"""The kernel arrays of one wheel/rail pair (:class:`ContactTables`), built from a wheel and
a rail profile table with the rail shifted so that ``dz = 0`` is the touching position."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from tramwear_cli.contact.gap_scan import min_gap_kernel


class ContactTables(NamedTuple):
    """Kernel arrays of one wheel/rail pair; ``r_z`` is the rail height lowered by
    ``touch_offset`` so that ``dz = 0`` is the touching position of the centred wheel."""

    w_s0: float
    w_ds: float
    w_dr: np.ndarray
    w_d1: np.ndarray
    w_d2: np.ndarray
    r_s0: float
    r_ds: float
    r_z: np.ndarray
    r_d1: np.ndarray
    r_d2: np.ndarray
    r0: float
    touch_offset: float

    def kernel_args(self):
        return self[:10]


def contact_tables(wheel, rail, r0=None) -> ContactTables:
    """Arrays for the kernels from a wheel and a rail :class:`~tramwear_cli.profiles.ProfileTable`.
    ``r0`` defaults to the wheel's nominal radius."""
    r0 = float(wheel.r0 if r0 is None else r0)
    if not (r0 > 0.0):
        raise ValueError("the wheel table has no nominal radius r0; pass r0 (m)")
    w = wheel.arrays()
    r = rail.arrays()
    g, _, _ = min_gap_kernel(w[0], w[1], w[2], w[3], r[0], r[1], r[2], r[3], r0, 0.0, 0.0, 0.0, 0.0, 0.0)
    if not math.isfinite(g):
        raise ValueError("wheel and rail profiles do not overlap laterally at u = 0")
    # shift the rail so that the centred wheel just touches at dz = 0
    return ContactTables(*w, r[0], r[1], r[2] + g, r[3], r[4], r0, -float(g))
