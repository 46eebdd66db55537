"""Parametric wheel and rail profiles honour their documented dimensions
(docs/tram_data.md §12.1–12.2, W14) and their tables carry consistent derivatives."""

import math

import numpy as np
import pytest

from tramwear_cli.profiles import (
    BACK_TO_BACK_M,
    FLANGEWAY_CLEARANCE_M,
    HALF_CONTACT_SPACING_M,
    TRACK_GAUGE_M,
    WHEELSET_GAUGE_M,
    load_rail_profile,
    load_wheel_profile,
)


def test_geometry_constants():
    assert FLANGEWAY_CLEARANCE_M == pytest.approx(0.005)
    assert HALF_CONTACT_SPACING_M == 0.75
    assert WHEELSET_GAUGE_M - BACK_TO_BACK_M == pytest.approx(2 * 0.0225)  # two flange thicknesses


def _crossing(s, v, level):
    """Lateral positions where v crosses level."""
    k = np.nonzero(np.diff(np.sign(v - level)))[0]
    return s[k] + (level - v[k]) * (s[k + 1] - s[k]) / (v[k + 1] - v[k])


@pytest.mark.parametrize("name, root", [("baseline", 0.018), ("case_a", 0.020)])
def test_wheel_dimensions(name, root):
    w = load_wheel_profile(name)
    s, dr = w.s, w.value
    assert w.r0 == 0.32 and w.at(0.0) == pytest.approx(0.0, abs=1e-12)
    # tread 1:20 (radius grows towards the flange)
    tread = (s > -0.02) & (s < 0.045)
    np.testing.assert_allclose(w.d1[tread], -0.05, atol=1e-12)
    # flange thickness 22.5 mm at 10 mm above the running circle, from the back face
    back = BACK_TO_BACK_M / 2 - HALF_CONTACT_SPACING_M
    face = _crossing(s, dr, 0.010)
    assert face.max() - back == pytest.approx(0.0225, abs=1e-6)
    assert face.max() == pytest.approx(WHEELSET_GAUGE_M / 2 - HALF_CONTACT_SPACING_M, abs=1e-6)
    # flange height 20 mm, flank 70 degrees, root radius
    assert dr.max() == pytest.approx(0.020, abs=1e-6)
    assert math.degrees(math.atan(-w.d1.min())) == pytest.approx(70.0, abs=0.05)
    curv = -w.d2 / (1 + w.d1**2) ** 1.5  # wheel transverse curvature, concave root < 0
    assert curv.min() == pytest.approx(-1 / root, rel=1e-6)
    assert s[-1] - back == pytest.approx(0.110, abs=1e-9)  # 110 mm wide (sampled from 1 mm inside the back face)


def test_case_a_root_sits_nearer_the_tread_side():
    """The larger root of case A starts further towards the tread: its tangent point with the
    tread lies at s = -21.8 mm against -22.9 mm."""
    base, case = load_wheel_profile("baseline"), load_wheel_profile("case_a")
    root_end = [w.s[np.nonzero(np.abs(w.d1 + 0.05) > 1e-9)[0]].max() for w in (base, case)]
    assert root_end[1] > root_end[0] + 0.0009


def test_rail_dimensions():
    r = load_rail_profile("ri60n")
    s, z = r.s, r.value
    assert r.at(0.0) == pytest.approx(0.0, abs=1e-12)
    # gauge face 10 mm below the top at TRACK_GAUGE/2 - L_c, running width 55.83 mm
    g = _crossing(s, z, -0.010)
    assert g.min() == pytest.approx(TRACK_GAUGE_M / 2 - HALF_CONTACT_SPACING_M, abs=1e-7)
    assert g.max() - g.min() == pytest.approx(0.05583, abs=1e-7)
    # the 1:20 cone touches at s = 0: rail slope there = 1/20, i.e. contact angle atan(1/20)
    assert r.d1[np.argmin(np.abs(s))] == pytest.approx(0.05, abs=1e-9)
    curv = -r.d2 / (1 + r.d1**2) ** 1.5
    assert curv[np.argmin(np.abs(s))] == pytest.approx(1 / 0.300, rel=1e-9)  # crown R 300 mm
    assert curv[s < 0].max() == pytest.approx(1 / 0.013, rel=1e-6)  # gauge corner R 13 mm
    assert curv.max() == pytest.approx(1 / 0.005, rel=1e-6)  # field corner R 5 mm
    assert math.degrees(math.atan(r.d1.max())) == pytest.approx(75.0, abs=1e-6)


@pytest.mark.parametrize("table", [load_wheel_profile("baseline"), load_rail_profile("ri60n")], ids=["wheel", "rail"])
def test_derivatives_are_consistent(table):
    """d1 and d2 are the derivatives of the sampled values (central differences, away from
    the segment junctions where d2 jumps)."""
    ds = table.ds
    d2 = table.d2
    # away from the vertical flange back and from the samples next to a d2 jump (segment joints)
    smooth = (np.abs(d2[2:] - d2[:-2]) < 0.02 * (np.abs(d2[1:-1]) + 1.0)) & (np.abs(table.d1[1:-1]) < 3.0)
    fd1 = (table.value[2:] - table.value[:-2]) / (2 * ds)
    np.testing.assert_allclose(fd1[smooth], table.d1[1:-1][smooth], rtol=3e-4, atol=1e-6)  # O(ds^2) truncation
    fd2 = (table.d1[2:] - table.d1[:-2]) / (2 * ds)
    np.testing.assert_allclose(fd2[smooth], d2[1:-1][smooth], rtol=1e-3, atol=1e-6)
    assert smooth.mean() > 0.6


def test_unknown_names():
    with pytest.raises(ValueError, match="unknown wheel profile 'foo'"):
        load_wheel_profile("foo")
    with pytest.raises(ValueError, match="unknown rail profile"):
        load_rail_profile("s1002")
