"""Profile tables: a profile sampled on a fine uniform lateral grid with its first and second
derivatives, the form the numba contact search reads (docs/conventions.md §1).

A wheel table holds the radius deviation ``dr(s)`` (m, radius ``r0 + dr``; flange ``dr > 0``),
a rail table the head height ``z_r(s)`` (m, up). Both are functions of the lateral profile
coordinate ``s`` (m, + towards the field side) on the grid ``s_k = s0 + k*ds``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

DEFAULT_STEP_M = 0.0001
"""Grid step of the tables (0.1 mm): ~60 samples across a 6 mm tread patch, ~5 across the
narrowest (1 mm) flange patches; the contact search refines the deepest point between samples."""

DEFAULT_SMOOTHING_M = 0.0001
"""Gaussian smoothing width (standard deviation, m) applied to profiles read from files.
It biases steep curved parts by about sigma^2/2 * z'' (vertical): ~7 µm in a 10 mm flange
root at 0.1 mm; raise it for noisy measurements (curvature noise falls as sigma^-2.5)."""


@dataclass(frozen=True, eq=False)
class ProfileTable:
    """A sampled profile. ``kind`` is ``"wheel"`` (value = dr, m) or ``"rail"`` (value = z_r, m)."""

    name: str
    kind: str
    s0: float
    ds: float
    value: np.ndarray
    d1: np.ndarray
    d2: np.ndarray
    source: str = ""
    r0: float = float("nan")  # nominal rolling radius (m), wheels only
    points: np.ndarray | None = field(default=None, repr=False)  # raw (s, value) points, m

    def __post_init__(self):
        n = len(self.value)
        if self.kind not in ("wheel", "rail"):
            raise ValueError(f"profile kind must be 'wheel' or 'rail', got {self.kind!r}")
        if len(self.d1) != n or len(self.d2) != n or n < 4:
            raise ValueError("profile table arrays must have equal length >= 4")
        if not (self.ds > 0.0):
            raise ValueError(f"profile table step must be positive, got {self.ds!r}")
        for arr in (self.value, self.d1, self.d2):
            arr.setflags(write=False)

    @property
    def s(self) -> np.ndarray:
        """Grid of lateral coordinates (m)."""
        return self.s0 + self.ds * np.arange(len(self.value))

    @property
    def s_end(self) -> float:
        return self.s0 + self.ds * (len(self.value) - 1)

    def at(self, s):
        """Value (dr or z_r, m) at ``s`` (m), linear interpolation; NaN outside the table."""
        return np.interp(s, self.s, self.value, left=np.nan, right=np.nan)

    def arrays(self):
        """``(s0, ds, value, d1, d2)`` as the contact-search kernel takes them."""
        return (
            float(self.s0),
            float(self.ds),
            np.ascontiguousarray(self.value, dtype=np.float64),
            np.ascontiguousarray(self.d1, dtype=np.float64),
            np.ascontiguousarray(self.d2, dtype=np.float64),
        )

    def surface_height(self) -> np.ndarray:
        """Surface height z (m, up) at the nominal position: ``-dr`` for a wheel, ``z_r`` for a rail."""
        return -self.value if self.kind == "wheel" else self.value


def grid(s_lo: float, s_hi: float, ds: float) -> tuple[float, int]:
    """Start and number of points of a uniform grid with step ``ds`` covering [s_lo, s_hi]
    and passing through s = 0 (so the tape circle / nominal contact point is a sample)."""
    k0 = int(np.ceil(s_lo / ds - 1e-9))
    k1 = int(np.floor(s_hi / ds + 1e-9))
    return k0 * ds, k1 - k0 + 1


def table_from_points(s, v, *, kind, name, ds=DEFAULT_STEP_M, smoothing=DEFAULT_SMOOTHING_M,
                      source="", r0=float("nan")) -> ProfileTable:
    """Sample measured points (s, v in m, s increasing) on a uniform grid, smoothed with a
    Gaussian of standard deviation ``smoothing`` (m); derivatives are central differences of
    the smoothed curve. Within ~3·smoothing of the ends the values are less accurate
    (nearest-value padding)."""
    from scipy.ndimage import gaussian_filter1d

    s = np.asarray(s, dtype=float)
    v = np.asarray(v, dtype=float)
    s0, n = grid(s[0], s[-1], ds)
    sg = s0 + ds * np.arange(n)
    vg = np.interp(sg, s, v)
    sigma = smoothing / ds
    val = gaussian_filter1d(vg, sigma, order=0, mode="nearest") if sigma > 0.0 else vg
    # derivatives of the smoothed curve by central differences (exact for lines, unlike the
    # truncated Gaussian-derivative kernels)
    d1 = np.gradient(val, ds)
    d2 = np.gradient(d1, ds)
    return ProfileTable(name, kind, s0, ds, val, d1, d2, source, r0, np.column_stack([s, v]))
