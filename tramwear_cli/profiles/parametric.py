"""Parametric wheel and rail profiles built from straight lines and circular arcs.

All shapes are written as a surface height ``z(s)`` in profile coordinates
(docs/conventions.md §1: ``s`` lateral, + towards the field side, 0 at the tape circle /
nominal contact point; ``z`` up). For the wheel the surface height at nominal position is
``z_w(s) = -dr(s)``. A profile is a list of segments sorted by ``s``, each of which is
either a line ``z = m s + c`` or an arc ``z = zc + sigma*sqrt(R^2 - (s - sc)^2)``
(``sigma = +1``: upper half circle, centre below the surface; ``-1``: lower half).
Heights, slopes and second derivatives are evaluated analytically, so the sampled
tables carry exact derivatives (no smoothing needed for parametric profiles).

Dimensions (metres) and their sources are the dataclass defaults below; the reasoning is
in docs/contact.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .geometry import (
    BACK_TO_BACK_M,
    GAUGE_MEASURING_DEPTH_M,
    HALF_CONTACT_SPACING_M,
    TRACK_GAUGE_M,
    WHEELSET_GAUGE_M,
)

# ----------------------------------------------------------------------------------------
# Segments


@dataclass(frozen=True)
class Line:
    m: float
    c: float
    s_start: float
    s_end: float


@dataclass(frozen=True)
class Arc:
    sc: float
    zc: float
    R: float
    sigma: float
    s_start: float
    s_end: float


def evaluate(segments, s):
    """Height, slope and second derivative of a piecewise line/arc profile at ``s`` (m).

    Points outside the segments' span take the nearest segment's formula (callers sample
    only inside the span)."""
    s = np.asarray(s, dtype=float)
    z = np.empty_like(s)
    d1 = np.empty_like(s)
    d2 = np.empty_like(s)
    edges = np.array([seg.s_end for seg in segments[:-1]])
    idx = np.searchsorted(edges, s, side="right")
    for k, seg in enumerate(segments):
        sel = idx == k
        x = s[sel]
        if isinstance(seg, Line):
            z[sel] = seg.m * x + seg.c
            d1[sel] = seg.m
            d2[sel] = 0.0
        else:
            d = x - seg.sc
            root = np.sqrt(np.maximum(seg.R * seg.R - d * d, 1e-30))
            z[sel] = seg.zc + seg.sigma * root
            d1[sel] = -seg.sigma * d / root
            d2[sel] = -seg.sigma * seg.R * seg.R / root**3
    return z, d1, d2


def _foot_on_line(m, c, sp, zp):
    """Foot of the perpendicular from (sp, zp) on the line z = m s + c (its s coordinate)."""
    return (sp + m * (zp - c)) / (1.0 + m * m)


def fillet_line_line(m1, c1, m2, c2, R, side1, side2):
    """Centre (sc, zc) of a circle of radius R tangent to two lines ``z = m_i s + c_i``.

    ``side_i = +1`` puts the centre below line i (``m_i sc - zc + c_i > 0``), -1 above.
    Returns (sc, zc, s_t1, s_t2) with the tangent points' s on both lines."""
    k1 = math.sqrt(1.0 + m1 * m1)
    k2 = math.sqrt(1.0 + m2 * m2)
    r1 = side1 * R * k1 - c1  # m1 sc - zc = r1
    r2 = side2 * R * k2 - c2
    sc = (r1 - r2) / (m1 - m2)
    zc = m1 * sc - r1
    return sc, zc, _foot_on_line(m1, c1, sc, zc), _foot_on_line(m2, c2, sc, zc)


def fillet_circle_line(s0c, z0c, R0, m, c, Rf):
    """Circle of radius Rf internally tangent to the convex arc (centre (s0c, z0c), radius
    R0, centre below the surface) and tangent to the line ``z = m s + c`` with its centre
    below the line; of the two solutions the one near the top of the arc.
    Returns (sc, zc, s_tangent_arc, s_tangent_line)."""
    k = math.sqrt(1.0 + m * m)
    # centre on the offset line z = m s + c - Rf k, at distance R0 - Rf from the arc centre
    cc = c - Rf * k - z0c
    qa = 1.0 + m * m
    qb = -2.0 * s0c + 2.0 * m * cc
    qc = s0c * s0c + cc * cc - (R0 - Rf) ** 2
    disc = qb * qb - 4.0 * qa * qc
    if disc < 0.0:
        raise ValueError("fillet does not fit between arc and line")
    roots = ((-qb - math.sqrt(disc)) / (2 * qa), (-qb + math.sqrt(disc)) / (2 * qa))
    sc = max(roots, key=lambda x: m * x)  # the higher centre, near the top of the arc
    zc = m * sc + c - Rf * k
    scale = R0 / (R0 - Rf)
    s_ta = s0c + (sc - s0c) * scale
    return sc, zc, s_ta, _foot_on_line(m, c, sc, zc)


def _bisect(f, lo, hi, tol=1e-13, maxiter=200):
    flo = f(lo)
    for _ in range(maxiter):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if (fm > 0.0) == (flo > 0.0):
            lo, flo = mid, fm
        else:
            hi = mid
        if hi - lo < tol:
            break
    return 0.5 * (lo + hi)


# ----------------------------------------------------------------------------------------
# Wheel


FLANK_ANGLE_DEG = 70.0
"""Flank angle of the parametric wheels (docs/tram_data.md §12.2, assumption): the one source
of the 70° that the report's region rule and the tests read."""


@dataclass(frozen=True)
class WheelShape:
    """Parametric tram wheel (docs/contact.md §1.2 gives every dimension's reason).

    - tread: cone 1:20 (W1), radius ``r0`` = 0.32 m at the tape circle ``s = 0`` (W13);
    - flange-root radius 18 mm (estimate): larger than the rail's 13 mm gauge corner so that
      the corner fits into the root (conformal) and flange-side contact runs in the root;
      ``case_a`` 20 mm;
    - flange thickness 22.5 mm measured 10 mm outside the running circle (W6, T3), i.e.
      the flange face passes through ``s = WHEELSET_GAUGE/2 - L_c`` at ``dr = 10 mm``;
    - flange height 20 mm above the tape circle, flank angle 70° (estimates, §12.2);
    - wheel back face at ``s = BACK_TO_BACK/2 - L_c`` (W14), width 110 mm (§12.2);
    - flange tip: a 6 mm arc on the flank side (estimate) and an arc tangent to the back face
      (its radius follows), both lowest at the flange height: the two tip radii of tram
      profiles (BOStrab's r_K,S and r_K,R, docs/tram_data.md W9).
    """

    name: str = "baseline"
    r0: float = 0.32
    taper: float = 1.0 / 20.0
    root_radius: float = 0.018
    flange_thickness: float = 0.5 * (WHEELSET_GAUGE_M - BACK_TO_BACK_M)
    flange_height: float = 0.020
    flange_angle_deg: float = FLANK_ANGLE_DEG
    width: float = 0.110
    back_face_s: float = 0.5 * BACK_TO_BACK_M - HALF_CONTACT_SPACING_M
    thickness_height: float = GAUGE_MEASURING_DEPTH_M
    tip_face_radius: float = 0.006

    @property
    def flange_face_s(self) -> float:
        return self.back_face_s + self.flange_thickness

    def segments(self):
        m = math.tan(math.radians(self.flange_angle_deg))

        def build(c_f):
            # root fillet: centre below tread line and below flank line (concave root)
            sc, zc, s_flank, s_tread = fillet_line_line(m, c_f, self.taper, 0.0, self.root_radius, 1.0, 1.0)
            root = Arc(sc, zc, self.root_radius, 1.0, s_flank, s_tread)
            # flange tip: a face-side arc tangent to the flank and a back-side arc tangent to
            # the back face, both lowest at the flange height (one bottom point, horizontal
            # tangent there), centres above the surface
            k = math.sqrt(1.0 + m * m)
            r_face = self.tip_face_radius
            zct = -self.flange_height + r_face
            sct = (zct - c_f - r_face * k) / m  # distance r_face above the flank line
            r_back = sct - self.back_face_s
            if not (r_back > 0.0):
                raise ValueError(f"wheel {self.name!r}: the flange tip does not fit (back-side radius {r_back:.4g} m)")
            back = Arc(self.back_face_s + r_back, -self.flange_height + r_back, r_back, -1.0, self.back_face_s, sct)
            s_tip_flank = _foot_on_line(m, c_f, sct, zct)
            tip = Arc(sct, zct, r_face, -1.0, sct, s_tip_flank)
            if not (s_tip_flank < s_flank):
                raise ValueError(f"wheel {self.name!r}: root and flange tip leave no straight flank")
            flank = Line(m, c_f, s_tip_flank, s_flank)
            tread = Line(self.taper, 0.0, s_tread, self.back_face_s + self.width)
            return [back, tip, flank, root, tread]

        target_s = self.flange_face_s
        target_z = -self.thickness_height

        def miss(c_f):  # profile height at the flange-thickness point minus the target
            z, _, _ = evaluate(build(c_f), np.array([target_s]))
            return z[0] - target_z

        c0 = target_z - m * target_s  # flank through the point, ignoring the fillet
        c_f = _bisect(miss, c0 - 0.02, c0 + 0.002)
        return build(c_f)

    @property
    def s_range(self) -> tuple[float, float]:
        """Sampled lateral range (m): 1 mm inside the back face (vertical there) to the field face."""
        return self.back_face_s + 0.001, self.back_face_s + self.width


BASELINE_WHEEL = WheelShape()
CASE_A_WHEEL = WheelShape(name="case_a", root_radius=0.020)
"""Case A: 20 mm flange-root radius, everything else as the baseline. The more open root
meets the 13 mm gauge corner nearer the tread, so the outer wheel's flange-side contact
sits at a smaller contact angle (docs/contact.md §1.3)."""


# ----------------------------------------------------------------------------------------
# Rail


@dataclass(frozen=True)
class RailShape:
    """Grooved rail running head, Ri60N-like (60R2), laid vertical (docs/tram_data.md §12.1).

    - running-surface width 55.83 mm (T13), measured at the gauge level 10 mm below the top;
    - crown radius 300 mm (T18, low authority), its apex ``R sin(atan(1/20))`` = 14.98 mm
      field-side of the nominal contact point so that the 1:20 cone touches the centred
      rail at ``s = 0`` (contact angle atan(1/20) there);
    - gauge-corner radius 13 mm (estimate: the 60E1 Vignole head's gauge-corner radius,
      EN 13674-1; the Ri60N drawing's value was not found), gauge flank 75° (estimate, below
      the 78° of T21 and steeper than the 70° flank so that flange contact sits on the corner);
    - gauge face 10 mm below the top at ``s = TRACK_GAUGE/2 - L_c`` (T1, T2);
    - field corner radius 5 mm, field flank 80° (assumptions; never in contact);
    - groove and guard lip are not part of the contact profile.
    """

    name: str = "ri60n"
    crown_radius: float = 0.300
    crown_apex_offset: float = 0.300 * (1.0 / 20.0) / math.sqrt(1.0 + (1.0 / 20.0) ** 2)
    gauge_corner_radius: float = 0.013
    gauge_flank_angle_deg: float = 75.0
    running_width: float = 0.05583
    field_corner_radius: float = 0.005
    field_flank_angle_deg: float = 80.0
    gauge_face_s: float = 0.5 * TRACK_GAUGE_M - HALF_CONTACT_SPACING_M
    gauge_depth: float = GAUGE_MEASURING_DEPTH_M
    depth: float = 0.040

    def segments(self):
        Rc = self.crown_radius
        s0c = self.crown_apex_offset
        # crown circle through (0, 0): z = z0c + sqrt(Rc^2 - (s - s0c)^2)
        z0c = -math.sqrt(Rc * Rc - s0c * s0c)
        mg = math.tan(math.radians(self.gauge_flank_angle_deg))
        mf = -math.tan(math.radians(self.field_flank_angle_deg))
        field_s = self.gauge_face_s + self.running_width

        def gauge_part(c):
            sc, zc, s_arc, s_line = fillet_circle_line(s0c, z0c, Rc, mg, c, self.gauge_corner_radius)
            return sc, zc, s_arc, s_line

        def field_part(c):
            return fillet_circle_line(s0c, z0c, Rc, mf, c, self.field_corner_radius)

        def build(cg, cf):
            gsc, gzc, g_arc, g_line = gauge_part(cg)
            fsc, fzc, f_arc, f_line = field_part(cf)
            s_lo = (-self.depth - cg) / mg
            s_hi = (-0.5 * self.depth - cf) / mf
            return [
                Line(mg, cg, s_lo, g_line),
                Arc(gsc, gzc, self.gauge_corner_radius, 1.0, g_line, g_arc),
                Arc(s0c, z0c, Rc, 1.0, g_arc, f_arc),
                Arc(fsc, fzc, self.field_corner_radius, 1.0, f_arc, f_line),
                Line(mf, cf, f_line, s_hi),
            ]

        zt = -self.gauge_depth
        cg0 = zt - mg * self.gauge_face_s
        cf0 = zt - mf * field_s

        def miss_g(cg):
            z, _, _ = evaluate(build(cg, cf0), np.array([self.gauge_face_s]))
            return z[0] - zt

        cg = _bisect(miss_g, cg0 - 0.001, cg0 + 0.02)

        def miss_f(cf):
            z, _, _ = evaluate(build(cg, cf), np.array([field_s]))
            return z[0] - zt

        cf = _bisect(miss_f, cf0 - 0.001, cf0 + 0.05)
        return build(cg, cf)

    @property
    def s_range(self) -> tuple[float, float]:
        segs = self.segments()
        return segs[0].s_start, segs[-1].s_end


RI60N_RAIL = RailShape()
