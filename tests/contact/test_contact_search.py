"""Multi-point contact search: tread and flange patches, symmetry, the rolling-radius
difference function, yaw lead, roll, case A against the baseline (docs/design.md §4)."""

import math

import numpy as np
import pytest

from tramwear_cli.contact import (
    MAX_PATCHES,
    NFIELDS,
    P_PENETRATION,
    P_S_WHEEL,
    contact_modulus,
    contact_tables,
    hertz,
    hertz_from_penetration_kernel,
    search_contact,
    search_contact_kernel,
    touch_point,
    wheelset_geometry,
)
from tramwear_cli.profiles import FLANGEWAY_CLEARANCE_M, load_rail_profile, load_wheel_profile

TAPER = 1.0 / 20.0
E_STAR = contact_modulus(210e9, 0.3)


@pytest.fixture(scope="module")
def rail():
    return load_rail_profile("ri60n")


@pytest.fixture(scope="module")
def base(rail):
    return contact_tables(load_wheel_profile("baseline"), rail)


@pytest.fixture(scope="module")
def case_a(rail):
    return contact_tables(load_wheel_profile("case_a"), rail)


def _tread_dz(u, pen):
    """Wheel-centre height for a vertical tread overlap ``pen`` at shift u (the cone's radius
    at the contact grows by TAPER*u)."""
    return TAPER * u - pen


def test_centred_wheel_one_tread_patch(base):
    """Centred wheel: one patch on the tape circle, contact angle atan(1/20), Hertz curvatures
    A = cos(delta)/(2 r0), B = 1/(2*0.3 m) (cone on the 300 mm crown); penetration as set."""
    assert abs(base.touch_offset) < 1e-8  # the parametric pair touches at s = 0 by design
    (p,) = search_contact(base, 0.0, -50e-6)
    assert p.s_wheel == pytest.approx(0.0, abs=2e-5) and p.s_rail == pytest.approx(0.0, abs=2e-5)
    assert p.contact_angle == pytest.approx(math.atan(TAPER), abs=1e-4)
    assert p.rolling_radius == pytest.approx(0.32, abs=1e-6)
    assert p.A == pytest.approx(math.cos(math.atan(TAPER)) / (2 * 0.32), rel=1e-5)
    assert p.B == pytest.approx(1 / 0.6, rel=1e-3)
    assert p.penetration == pytest.approx(50e-6 * math.cos(math.atan(TAPER)), rel=1e-4)
    assert p.x == 0.0 and p.y == pytest.approx(p.s_rail) and p.z == pytest.approx(-0.32, abs=1e-4)
    # the static wheel load of the baseline tram (46 kN) needs ~58 µm on this patch
    n, a, b, p0 = hertz_from_penetration_kernel(p.A, p.B, p.penetration, E_STAR)
    h = hertz(p.A, p.B, n)
    assert h.penetration == pytest.approx(p.penetration, rel=1e-10)


def test_root_patch_appears_before_the_flangeway_closes(base):
    """Tread loaded (60 µm): one patch up to u = 4.3 mm; from u = 4.4 mm a second patch in the
    flange root, whose contact angle climbs the root arc (35° at 4.4 mm, 63° at 6 mm) while
    the rail's 13 mm gauge corner rolls in the 18 mm root. The root closes the gap 0.6 mm
    before the flank would at the 5 mm flangeway clearance, because it reaches towards the rail."""
    c = FLANGEWAY_CLEARANCE_M
    for u in np.linspace(-c, 4.3e-3, 12):
        patches = search_contact(base, u, _tread_dz(u, 60e-6))
        assert len(patches) == 1 and abs(patches[0].s_wheel + u) < 5e-4
    angles = []
    for u in np.linspace(4.4e-3, 6.0e-3, 9):
        root, tread = search_contact(base, u, _tread_dz(u, 60e-6))
        assert -0.039 < root.s_wheel < -0.032 and -0.01 < tread.s_wheel
        assert tread.penetration == pytest.approx(60e-6 * math.cos(math.atan(TAPER)), rel=0.01)
        angles.append(math.degrees(root.contact_angle))
    assert angles[0] == pytest.approx(34.7, abs=1.0) and angles[-1] == pytest.approx(62.7, abs=1.0)
    assert (np.diff(angles) > 0).all()


def test_symmetric_for_a_centred_wheelset(base):
    """Wheelset (left u = y, roll = +phi; right u = -y, roll = -phi): at y = 0 both wheels
    touch identically with zero roll and zero rolling-radius difference; the geometry is
    odd/even in y (delta_r, roll odd; height even)."""
    y = np.array([-4e-3, -2e-3, -0.5e-3, 0.0, 0.5e-3, 2e-3, 4e-3])
    g = wheelset_geometry(base, y)
    k0 = 3
    assert g.delta_r[k0] == 0.0 and g.roll[k0] == 0.0
    assert g.left["s_wheel"][k0] == g.right["s_wheel"][k0]
    np.testing.assert_allclose(g.delta_r, -g.delta_r[::-1], atol=1e-12)
    np.testing.assert_allclose(g.roll, -g.roll[::-1], atol=1e-15)
    np.testing.assert_allclose(g.z, g.z[::-1], atol=1e-12)
    np.testing.assert_allclose(g.left["rolling_radius"], g.right["rolling_radius"][::-1], atol=1e-12)


def test_rolling_radius_difference_smooth_monotone_then_flange_jump(base):
    """Delta r(y) is smooth and monotone on the tread, close to the cone's 2*(1/20)*y (the
    wheelset roll moves the contact slightly, +4 %), and jumps when the flange root touches
    the gauge corner at y ≈ 4.35 mm (0.65 mm inside the 5 mm flangeway clearance)."""
    y = np.linspace(-6e-3, 6e-3, 121)
    g = wheelset_geometry(base, y)
    assert (np.diff(g.delta_r) > 0).all()  # monotone over the whole range
    tread = np.abs(y) <= 4.0e-3
    ratio = g.delta_r[tread & (y != 0)] / (2 * TAPER * y[tread & (y != 0)])
    assert ratio == pytest.approx(1.04, abs=0.01)
    d2 = np.diff(g.delta_r[tread], 2)
    assert np.abs(d2).max() < 1e-3 * 2 * TAPER * (y[1] - y[0])  # no kinks on the tread
    jump = np.argmax(np.diff(g.delta_r))
    assert abs(0.5 * (y[jump] + y[jump + 1])) == pytest.approx(4.35e-3, abs=1e-4)
    assert np.diff(g.delta_r).max() > 4e-3  # a jump of millimetres in Delta r
    assert g.left["s_wheel"][-1] < -0.035  # beyond it the left wheel touches in its flange root


def test_yaw_lead_of_the_flange_contact(base):
    """Yaw psi: the lowest point of the section at s_w leads by x = -psi (s_w + r dr'(s_w))
    (envelope of the yawed wheel); the flange-root contact (47°) leads by ~psi (r tan(delta) -
    s_w) ≈ 3.9 mm at 10 mrad, the tread contact only by ~psi (r/20 - s_w)."""
    w = load_wheel_profile("baseline")
    for yaw in (0.01, -0.005):
        flange, tread = search_contact(base, 5.2e-3, _tread_dz(5.2e-3, 50e-6), 0.0, yaw)
        for p in (flange, tread):
            d1 = np.interp(p.s_wheel, w.s, w.d1)
            assert p.x == pytest.approx(-math.sin(yaw) * (p.s_wheel + p.rolling_radius * d1), rel=2e-3)
        lead = (flange.rolling_radius * math.tan(flange.contact_angle) - flange.s_wheel) * yaw
        assert flange.x == pytest.approx(lead, rel=0.05)
    (p0,) = search_contact(base, 0.0, -50e-6, 0.0, 0.0)
    assert p0.x == 0.0


def test_roll_adds_to_the_contact_angle(base):
    """Roll gamma (field side up) tilts the cone: the tread contact moves to where the rail
    slope equals 1/20 + gamma, so delta = atan(1/20) + gamma, the wheel-frame angle stays."""
    for gamma in (0.005, -0.004):
        t = touch_point(base, 0.0, gamma)  # rolling about the centre also lifts/lowers the tread
        (p,) = search_contact(base, 0.0, t.dz - 50e-6, gamma)
        assert p.contact_angle == pytest.approx(math.atan(TAPER) + gamma, abs=2e-4)
        assert p.A == pytest.approx(math.cos(math.atan(TAPER)) / (2 * p.rolling_radius), rel=1e-4)


def test_radius_increase_deepens_the_patch(base):
    (p,) = search_contact(base, 0.0, -40e-6)
    (q,) = search_contact(base, 0.0, -40e-6, dr_extra=5e-6)
    assert q.overlap - p.overlap == pytest.approx(5e-6, rel=1e-6)
    assert q.rolling_radius - p.rolling_radius == pytest.approx(5e-6, rel=1e-9)


def test_case_a_contact_nearer_the_tread_in_a_tight_curve(base, case_a):
    """Outer wheel in a tight curve: the flange-side patch carries 20 kN (tread loaded
    60 µm). Both wheels run in two-point contact tread + flange root; the 20 mm root of case A
    meets the gauge corner nearer the tread (≈ 1.5 mm) at a smaller contact angle (30° against
    35°); the same holds at 5 and 40 kN."""
    def flange_patch(tables, u):
        ps = search_contact(tables, u, _tread_dz(u, 60e-6))
        return ([p for p in ps if p.s_wheel < -0.02] or [None])[0], ps

    def at_force(tables, force):
        lo, hi = 3e-3, 7e-3
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            p, _ = flange_patch(tables, mid)
            n = 0.0 if p is None else hertz_from_penetration_kernel(p.A, p.B, p.penetration, E_STAR)[0]
            lo, hi = (mid, hi) if n < force else (lo, mid)
        return flange_patch(tables, hi)

    for force in (5e3, 20e3, 40e3):
        (pb, all_b), (pa, all_a) = at_force(base, force), at_force(case_a, force)
        assert len(all_b) == len(all_a) == 2
        assert pa.s_wheel > pb.s_wheel + 1e-3
        assert math.degrees(pa.contact_angle) < math.degrees(pb.contact_angle) - 3.0
        if force == 20e3:
            assert math.degrees(pb.contact_angle) == pytest.approx(35.4, abs=1.0)


def test_touch_point_and_kernel_contract(base):
    t = touch_point(base, 0.0)
    assert t.dz == pytest.approx(0.0, abs=1e-8)
    out = np.zeros((MAX_PATCHES, NFIELDS))
    args = base.kernel_args()
    n = search_contact_kernel(*args, base.r0, 5.3e-3, _tread_dz(5.3e-3, 50e-6), 1e-3, 0.01, 0.0, out)
    assert n == 2 and (out[:n, P_PENETRATION] > 0).all() and out[0, P_S_WHEEL] < out[1, P_S_WHEEL]
    assert (out[n:] == 0).all()
    # lifted wheel: no contact; bad out array: status -1
    assert search_contact_kernel(*args, base.r0, 0.0, 1e-3, 0.0, 0.0, 0.0, out) == 0
    assert search_contact_kernel(*args, base.r0, 0.0, 0.0, 0.0, 0.0, 0.0, np.zeros((1, NFIELDS))) == -1
    # the kernel's Python source (as under NUMBA_DISABLE_JIT=1) gives the same patches
    out_py = np.zeros((MAX_PATCHES, NFIELDS))
    n_py = getattr(search_contact_kernel, "py_func", search_contact_kernel)(*args, base.r0, 5.3e-3, _tread_dz(5.3e-3, 50e-6), 1e-3, 0.01, 0.0, out_py)
    n = search_contact_kernel(*args, base.r0, 5.3e-3, _tread_dz(5.3e-3, 50e-6), 1e-3, 0.01, 0.0, out)
    assert n_py == n
    np.testing.assert_allclose(out_py, out, rtol=1e-12, atol=1e-18)


def test_coarser_wheel_step_agrees(rail):
    """The simulation scans the wheel at 0.25 mm: patch positions, contact angles and Hertz
    normal forces agree with the 0.1 mm table (forces within 1 % for 1–60 kN patches, measured
    0.4 %; the deepest point is refined between samples)."""
    for name in ("baseline", "case_a"):
        fine = contact_tables(load_wheel_profile(name), rail)
        coarse = contact_tables(load_wheel_profile(name, ds=0.25e-3), rail)
        for u in np.linspace(-4e-3, 5.4e-3, 30):
            for yaw in (0.0, 0.01):
                dz = _tread_dz(u, 60e-6)
                pf = search_contact(fine, u, dz, 1e-3, yaw)
                pc = search_contact(coarse, u, dz, 1e-3, yaw)
                assert len(pf) == len(pc)
                for a, b in zip(pf, pc):
                    na = hertz_from_penetration_kernel(a.A, a.B, a.penetration, E_STAR)[0]
                    nb = hertz_from_penetration_kernel(b.A, b.B, b.penetration, E_STAR)[0]
                    assert abs(a.s_wheel - b.s_wheel) < 1e-4
                    if 1e3 < na < 60e3:
                        assert nb == pytest.approx(na, rel=0.01)
                        assert abs(a.contact_angle - b.contact_angle) < math.radians(0.3)


@pytest.mark.parametrize("start", [(0.0, 0.0, 0.0), (5.3e-3, 1e-3, 0.01), (-4e-3, -5e-3, -0.02)],
                         ids=["tread", "flange_and_tread", "field_side_rolled"])
def test_gap_cache_gives_the_full_search_result(base, start):
    """The cached search (used while time stepping) returns exactly the full search's patches
    along a random walk of the wheel state about a contact state, with steps from 0.1 to 50 µm
    (and rad-scaled equivalents), including steps that leave the cache's validity and refill
    it."""
    from tramwear_cli.contact.gap_cache import C_U, C_VALID, new_gap_cache
    from tramwear_cli.contact.search import search_contact_cached_kernel

    rng = np.random.default_rng(7)
    args = base.kernel_args()
    cache_gap, cache_state = new_gap_cache(len(base.w_dr))
    u0, roll0, yaw0 = start
    reference = np.array([u0, touch_point(base, u0, roll0, yaw0).dz - 100e-6, roll0, yaw0])
    deviation = np.zeros(4)
    reused = refills = contacts = 0
    for k in range(600):
        step = 10.0 ** rng.uniform(-7, -4.3)
        deviation = 0.97 * deviation + step * rng.standard_normal(4) * np.array([1.0, 0.1, 0.01, 0.01])
        state = reference + deviation
        full, cached = np.zeros((MAX_PATCHES, NFIELDS)), np.zeros((MAX_PATCHES, NFIELDS))
        n_full = search_contact_kernel(*args, base.r0, *state, 0.0, full)
        ref_u = cache_state[C_U]
        n_cached = search_contact_cached_kernel(*args, base.r0, *state, cached, cache_gap, cache_state)
        assert n_cached == n_full
        np.testing.assert_array_equal(cached, full)
        if k:
            reused += cache_state[C_U] == ref_u
            refills += cache_state[C_U] != ref_u
        contacts += n_full > 0
    assert cache_state[C_VALID] == 1.0 and reused > 300 and refills > 5 and contacts > 400
