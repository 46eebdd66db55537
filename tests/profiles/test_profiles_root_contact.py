"""Flange-root contact of the baseline pair against a hand calculation, the continuity of the
parametric profiles, and the tread / root / flank rule.

Hand geometry: the rail's convex gauge corner (radius R_r, centre C_r) inside the wheel's
concave root (radius R_w > R_r, centre C_w). They touch when |C_r - C_w| = R_w - R_r, and the
contact point lies on the line of centres, P = C_w + R_w n with n = (C_r - C_w)/|C_r - C_w|,
so the contact angle is the angle of that line from the vertical."""

import math

import numpy as np
import pytest

from tramwear_cli.contact import contact_tables, search_contact, touch_point
from tramwear_cli.profiles import load_rail_profile, load_wheel_profile, read_profile_points, write_profile_points
from tramwear_cli.profiles.parametric import BASELINE_WHEEL, CASE_A_WHEEL, RI60N_RAIL, Arc, Line, evaluate
from tramwear_cli.profiles.regions import (
    FLANK_MARGIN_DEG,
    flank_angle_rad,
    patch_region,
    region_below,
    running_surface_max_angle_rad,
)


def _root_and_corner(wheel_shape):
    root = next(seg for seg in wheel_shape.segments() if isinstance(seg, Arc) and seg.sigma > 0)
    corner = RI60N_RAIL.segments()[1]
    assert isinstance(corner, Arc) and corner.R == RI60N_RAIL.gauge_corner_radius
    return root, corner


@pytest.mark.parametrize("shape", [BASELINE_WHEEL, CASE_A_WHEEL], ids=["baseline", "case_a"])
@pytest.mark.parametrize("u", [4.6e-3, 5.0e-3, 5.4e-3])
def test_root_contact_angle_on_the_line_of_centres(shape, u):
    """Kinematic contact with the wheel shifted by u towards the field side (tread lifted):
    the height at which the root first touches, the contact angle and the contact point agree
    with the two-circle construction."""
    root, corner = _root_and_corner(shape)
    tables = contact_tables(load_wheel_profile(shape.name), load_rail_profile("ri60n"))
    t = touch_point(tables, u)
    # wheel profile point s_w sits above rail point s_w + u at height dz + z_w(s_w); the
    # rail table is lowered by touch_offset (≈ 0 for this pair)
    e = root.R - corner.R
    ds = corner.sc - (root.sc + u)
    dz_hand = (corner.zc - tables.touch_offset) - root.zc - math.sqrt(e * e - ds * ds)
    cw = np.array([root.sc + u, root.zc + dz_hand])
    cr = np.array([corner.sc, corner.zc - tables.touch_offset])
    n = (cr - cw) / e
    delta_hand = math.atan2(-n[0], n[1])
    p_hand = cw + root.R * n
    assert t.dz == pytest.approx(dz_hand, abs=2e-7)
    assert math.degrees(t.contact_angle) == pytest.approx(math.degrees(delta_hand), abs=0.05)
    assert t.s_rail == pytest.approx(p_hand[0], abs=2e-5)
    assert t.s_wheel == pytest.approx(p_hand[0] - u, abs=2e-5)
    assert 10.0 < math.degrees(delta_hand) < 60.0  # in the root, well below the 70° flank


def test_two_point_contact_tread_plus_root():
    """Tread loaded 60 µm, wheel pressed towards the gauge corner: two patches, one on the
    tread and one in the flange root, classified as such; the root patch's contact angle is
    the angle of the root arc's normal at its wheel point (within 0.5°: under overlap the
    deepest point is not exactly the tangent point)."""
    tables = contact_tables(load_wheel_profile("baseline"), load_rail_profile("ri60n"))
    flank = flank_angle_rad(load_wheel_profile("baseline"))
    root_p, tread_p = search_contact(tables, 4.8e-3, 4.8e-3 / 20 - 60e-6)
    assert patch_region(tread_p.contact_angle, flank) == "tread"
    assert patch_region(root_p.contact_angle, flank) == "flange root"
    root, corner = _root_and_corner(BASELINE_WHEEL)
    s_w = root_p.s_wheel
    # the angle of the root arc's normal at the patch's wheel point: sin = (s_c - s_w)/R_w
    delta_w = math.asin((root.sc - s_w) / root.R)
    assert math.degrees(root_p.contact_angle) == pytest.approx(math.degrees(delta_w), abs=0.5)


@pytest.mark.parametrize("shape", [BASELINE_WHEEL, CASE_A_WHEEL, RI60N_RAIL], ids=["baseline", "case_a", "rail"])
def test_profiles_are_continuous_with_continuous_slope(shape):
    """Every joint of the line/arc profile: height and slope equal from both sides (C1), each
    segment has positive length, and the wheel's flange face rises monotonically from the
    flange tip's lowest point to the tread (no hidden undercut)."""
    segs = shape.segments()
    for a, b in zip(segs[:-1], segs[1:]):
        assert a.s_end == pytest.approx(b.s_start, abs=1e-12)
        assert a.s_end > a.s_start
        x = np.array([a.s_end])
        za, da, _ = evaluate([a], x)
        zb, db, _ = evaluate([b], x)
        assert za[0] == pytest.approx(zb[0], abs=1e-9)
        assert da[0] == pytest.approx(db[0], abs=1e-6 * (1 + abs(da[0])))
    assert segs[-1].s_end > segs[-1].s_start
    if shape is not RI60N_RAIL:
        s = np.linspace(segs[1].s_start + 1e-6, segs[-1].s_end, 20000)
        z, d1, _ = evaluate(segs, s)
        assert (d1 > 0).all()  # z_w = -dr rises from the tip bottom to the field face
        flank = next(seg for seg in segs if isinstance(seg, Line) and seg.m > 1.0)
        assert math.degrees(math.atan(flank.m)) == pytest.approx(shape.flange_angle_deg, abs=1e-9)


def test_flank_angle_and_running_surface_limit():
    for name in ("baseline", "case_a"):
        assert math.degrees(flank_angle_rad(load_wheel_profile(name))) == pytest.approx(70.0, abs=1e-6)
    assert math.degrees(running_surface_max_angle_rad(math.radians(70.0))) == pytest.approx(70.0 - FLANK_MARGIN_DEG)


def test_flank_angle_of_a_measured_file(tmp_path):
    """A file (as a measurement would be) of the baseline wheel: the smoothed table's flank
    angle is the parametric 70° within 0.3°; the rule then treats its patches alike."""
    w = load_wheel_profile("baseline")
    path = tmp_path / "wheel.txt"
    write_profile_points(path, w.points[::3, 0], w.points[::3, 1])
    s, v = read_profile_points(path)
    assert len(s) > 100
    measured = load_wheel_profile(str(path))
    assert math.degrees(flank_angle_rad(measured)) == pytest.approx(70.0, abs=0.3)


@pytest.mark.parametrize("deg, flank, region", [
    (2.0, 70.0, "tread"), (-3.0, 70.0, "tread"), (9.99, 70.0, "tread"), (10.0, 70.0, "flange root"),
    (44.9, 70.0, "flange root"), (65.0, 70.0, "flange root"), (65.1, 70.0, "flank"), (69.2, 70.0, "flank"),
    (60.0, 62.0, "flank"), (56.0, 62.0, "flange root"),
])
def test_tread_root_flank_rule(deg, flank, region):
    assert patch_region(math.radians(deg), math.radians(flank)) == region
    limit = running_surface_max_angle_rad(math.radians(flank))
    assert region_below(math.radians(deg), limit) == region


def test_simulation_applies_the_rule():
    """The kernel's threshold (par slot) is the wheel's running-surface limit: 65° here."""
    from tramwear_cli.scenario import load_scenario
    from tramwear_cli.simulation import layout as L
    from tramwear_cli.simulation.setup import kernel_inputs

    inputs = kernel_inputs(load_scenario("scenarios/r60.yaml").cases()[0].to_dict())
    assert math.degrees(inputs.params.running_max_angle) == pytest.approx(65.0, abs=1e-6)
