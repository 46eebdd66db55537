"""The wear-coefficient maps as data: Jendel's regions (:class:`WearMap`), a user's table
(:class:`TableWearMap`), the wheel steel's hardness that scales their pressure axis, and the
parameter arrays through which the kernels read them (``wear.coefficient``).

One source of truth for the map is :data:`DEFAULT_WEAR_MAP`; the kernels read it through
the parameter array :data:`DEFAULT_WEAR_PARAMS` (layout: :meth:`WearMap.as_array`).

References
----------
[1] T. Jendel (2002), "Prediction of wheel profile wear - comparisons with field
    measurements", Wear 253, 89-99 (map after Olofsson & Telliskivi pin-on-disc data).
    Not read here; the map is taken from docs/references.md §5.2, where the regions and
    ranges of coefficients are marked UNVERIFIED.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Hardness of the wheel steel.
BRINELL_TO_PA = 9.81e6
"""Brinell number (kgf/mm²) to Pa: H[Pa] ≈ HB × 9.81e6 (docs/references.md §5.1)."""

DEFAULT_WHEEL_HARDNESS_HB = 260.0
"""Brinell hardness of the tram wheel (tyre) steel: 260 HB.

No tram-wheel hardness is sourced in the project references (docs/references.md §5.2 says it
must come from the project). 260 HB is adopted as a typical value for unalloyed wheel
steel of the ER7 class (EN 13262 asks for ≥ 235 HB in the rim; recollection,
UNVERIFIED) and equals the nominal hardness of the R260 grooved-rail grade of the
baseline track (docs/tram_data.md T6, §12.1), i.e. wheel and rail of equal hardness. Replace by
the operator's tyre specification when available."""

DEFAULT_HARDNESS_PA = DEFAULT_WHEEL_HARDNESS_HB * BRINELL_TO_PA
"""Default hardness H of the worn body, Pa: 260 HB × 9.81e6 = 2.5506 GPa (docs/references.md §5.1)."""


@dataclass(frozen=True)
class WearMap:
    """Jendel's wear-coefficient map (docs/references.md §5.2 after Jendel 2002, Wear 253:89-99).

    Regions (boundaries as commonly quoted, UNVERIFIED in docs/references.md):

    ====  ==========================================  =====================  ==========
    name  condition                                   quoted range (§5.2)    adopted
    ====  ==========================================  =====================  ==========
    K1    p > 0.8 H (any v_s)  - seizure               300-400 × 1e-4         350 × 1e-4
    K2    p ≤ 0.8 H, v_s ≤ 0.2 m/s - mild              1-10 × 1e-4            3 × 1e-4
    K3    p ≤ 0.8 H, 0.2 < v_s ≤ 0.7 m/s - severe      30-40 × 1e-4           35 × 1e-4
    K4    p ≤ 0.8 H, v_s > 0.7 m/s - mild              1-10 × 1e-4            3 × 1e-4
    ====  ==========================================  =====================  ==========

    Adopted values: the geometric centre of each quoted range, rounded (sqrt(300·400) = 346,
    sqrt(1·10) = 3.16, sqrt(30·40) = 34.6). The ranges span up to a factor of ten, so the
    uncertainty is multiplicative and the geometric centre keeps the worst-case error
    factor smallest (√10 ≈ 3.2 for K2/K4). The coefficient is dimensionless (Archard's
    volume form V = k N s / H, docs/references.md §5.1). Boundary points belong to the lower
    region (v_s = 0.2 m/s is K2, v_s = 0.7 m/s is K3, p = 0.8 H is not K1), following the
    ≤ signs of the table.

    Smoothing (optional, default off: the map as cited). A discontinuous map makes a
    linearised small-perturbation method noisy: an element whose pressure or slip
    velocity sits near a boundary jumps by a factor of ten under the 1 µm OOR. With
    ``velocity_smoothing_mps`` > 0 (``pressure_smoothing_ratio`` > 0) each step is
    replaced by a C¹ smoothstep ramp of that full width centred on the boundary
    (velocity in m/s, pressure as a fraction of H), which keeps the mean of k across the
    ramp equal to that of the step. This is a numerical choice, not part of Jendel's map.
    """

    k1: float = 350e-4
    k2: float = 3e-4
    k3: float = 35e-4
    k4: float = 3e-4
    v1_mps: float = 0.2
    v2_mps: float = 0.7
    pressure_ratio: float = 0.8
    velocity_smoothing_mps: float = 0.0
    pressure_smoothing_ratio: float = 0.0

    def __post_init__(self) -> None:
        for name in ("k1", "k2", "k3", "k4"):
            value = getattr(self, name)
            if not (value >= 0.0 and math.isfinite(value)):
                raise ValueError(f"WearMap.{name} must be a finite coefficient >= 0, got {value!r}")
        if not (0.0 <= self.v1_mps <= self.v2_mps and math.isfinite(self.v2_mps)):
            raise ValueError(
                f"WearMap velocity bounds must satisfy 0 <= v1_mps <= v2_mps, got "
                f"v1_mps={self.v1_mps!r}, v2_mps={self.v2_mps!r}"
            )
        if not (self.pressure_ratio > 0.0 and math.isfinite(self.pressure_ratio)):
            raise ValueError(f"WearMap.pressure_ratio must be > 0, got {self.pressure_ratio!r}")
        if not (self.velocity_smoothing_mps >= 0.0 and self.pressure_smoothing_ratio >= 0.0):
            raise ValueError("WearMap smoothing widths must be >= 0 (0 = the map as cited)")

    @classmethod
    def constant(cls, k: float) -> "WearMap":
        """A map with the same coefficient ``k`` everywhere: plain Archard wear."""
        return cls(k1=k, k2=k, k3=k, k4=k)

    def as_array(self) -> np.ndarray:
        """Kernel parameter array: [k1, k2, k3, k4, v1 (m/s), v2 (m/s), pressure ratio,
        velocity smoothing width (m/s), pressure smoothing width (fraction of H)]."""
        return np.array(
            [
                self.k1, self.k2, self.k3, self.k4, self.v1_mps, self.v2_mps,
                self.pressure_ratio, self.velocity_smoothing_mps, self.pressure_smoothing_ratio,
            ],
            dtype=np.float64,
        )


TABLE_INTERPOLATIONS = ("steps", "linear")
"""How a :class:`TableWearMap` reads its axes: region edges, or interpolation nodes."""


@dataclass(frozen=True, eq=False)
class TableWearMap:
    """A wear-coefficient table k(p/H, v_s), e.g. a user's calibration (file format:
    ``tramwear_cli.wear.map_file``, docs/wear_and_etc.md §1).

    ``pressure_ratios`` (p/H) and ``velocities_mps`` are increasing axes starting at 0, ``k``
    has shape (len(pressure_ratios), len(velocities_mps)). ``interpolation``:

    - ``"steps"``: the axis values are the lower edges of bands; cell (i, j) holds k for
      p/H in (r_i, r_{i+1}] and v_s in (v_j, v_{j+1}] (the first band includes 0, the last
      is open; a boundary point belongs to the lower band, as in :class:`WearMap`). The
      band edges are smoothed by C¹ ramps of full width ``velocity_smoothing_mps`` and
      ``pressure_smoothing_ratio`` (0 = steps), as :class:`WearMap` does;
    - ``"linear"``: the axis values are nodes, k is bilinear between them and constant
      beyond the last node (a continuous map; the smoothing widths are not used).
    """

    pressure_ratios: tuple
    velocities_mps: tuple
    k: tuple
    interpolation: str = "steps"
    velocity_smoothing_mps: float = 0.0
    pressure_smoothing_ratio: float = 0.0
    source: str = ""

    def __post_init__(self) -> None:
        p = np.asarray(self.pressure_ratios, dtype=np.float64)
        v = np.asarray(self.velocities_mps, dtype=np.float64)
        k = np.asarray(self.k, dtype=np.float64)
        if self.interpolation not in TABLE_INTERPOLATIONS:
            raise ValueError(f"TableWearMap.interpolation must be one of {', '.join(TABLE_INTERPOLATIONS)}, "
                             f"got {self.interpolation!r}")
        for name, axis in (("pressure_ratios", p), ("velocities_mps", v)):
            if axis.ndim != 1 or axis.size < 1 or axis[0] != 0.0 or np.any(np.diff(axis) <= 0.0) \
                    or not np.all(np.isfinite(axis)):
                raise ValueError(f"TableWearMap.{name} must increase strictly from 0, got {axis.tolist()}")
        if k.shape != (p.size, v.size) or not np.all(np.isfinite(k)) or np.any(k < 0.0):
            raise ValueError(f"TableWearMap.k must be {p.size}x{v.size} finite coefficients >= 0")
        if not (self.velocity_smoothing_mps >= 0.0 and self.pressure_smoothing_ratio >= 0.0):
            raise ValueError("TableWearMap smoothing widths must be >= 0 (0 = steps)")

    def as_array(self) -> np.ndarray:
        """Kernel parameter array: [-1 (table tag), 0 steps | 1 linear, n_p, n_v, velocity
        smoothing (m/s), pressure smoothing (fraction of H), p/H axis, v axis, k row by row]."""
        p = np.asarray(self.pressure_ratios, dtype=np.float64)
        v = np.asarray(self.velocities_mps, dtype=np.float64)
        head = [-1.0, float(TABLE_INTERPOLATIONS.index(self.interpolation)), float(p.size), float(v.size),
                self.velocity_smoothing_mps, self.pressure_smoothing_ratio]
        return np.concatenate([head, p, v, np.asarray(self.k, dtype=np.float64).ravel()])


DEFAULT_WEAR_MAP = WearMap()
"""The wear map used by default everywhere (values: :class:`WearMap`)."""

DEFAULT_WEAR_PARAMS = DEFAULT_WEAR_MAP.as_array()
""":data:`DEFAULT_WEAR_MAP` as a kernel parameter array (compile-time constant in the kernels)."""


def _params(wear_map: WearMap | None) -> np.ndarray:
    return DEFAULT_WEAR_PARAMS if wear_map is None else wear_map.as_array()
