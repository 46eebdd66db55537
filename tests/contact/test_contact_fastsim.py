"""FASTSIM against Kalker's linear theory, saturation, grid convergence, CONTACT's test case
and the velocity-dependent friction law (docs/references.md §2.1, §3, §4.1)."""

import math

import numpy as np
import pytest

from tramwear_cli.contact import fastsim, fastsim_kernel, kalker_coefficients

A_, B_, N_, G_, NU = 6e-3, 5e-3, 46e3, 80.8e9, 0.3  # a typical tram tread contact


def _linear(a, b, G, C, xi_x, xi_y, phi):
    """Kalker's linear law (docs/references.md §2.1, forces on the wheel)."""
    return (-G * a * b * C[0] * xi_x, -G * a * b * (C[1] * xi_y + math.sqrt(a * b) * C[2] * phi))


@pytest.mark.parametrize("creep", [(1e-6, 0, 0), (0, 1e-6, 0), (0, 0, 1e-4)], ids=["xi_x", "xi_y", "phi"])
def test_linear_limit_each_creepage_second_order(creep):
    """Small creepage, large mu: full adhesion, F = -G a b C xi to grid error, which falls as
    1/n^2 (midpoint tractions): 0.5/n^2 for xi_x, xi_y; ~0.6/n^2 for spin."""
    C = kalker_coefficients(A_ / B_, NU)
    lin = _linear(A_, B_, G_, C, *creep)
    errs = []
    for n in (10, 20, 40):
        r = fastsim(A_, B_, N_, G_, NU, 10.0, *creep, nx=n, ny=n)
        assert not r.slip.any()
        k = 0 if creep[0] else 1
        errs.append(abs(r[k] / lin[k] - 1))
        assert abs(r[1 - k]) < 1e-9 * abs(lin[k])  # no cross force
    assert errs[-1] < 1e-3
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert (orders > 1.9).all()


def test_signs_follow_kalker_convention():
    r = fastsim(A_, B_, N_, G_, NU, 0.3, 1e-4, 2e-4, 0.2)
    assert r.fx < 0 and r.fy < 0
    r = fastsim(A_, B_, N_, G_, NU, 0.3, -1e-4, -2e-4, -0.2)
    assert r.fx > 0 and r.fy > 0


@pytest.mark.parametrize("creep", [(0.05, 0, 0), (0, -0.05, 0), (0.03, 0.04, 0), (0, 0, 40.0)])
def test_saturates_at_mu_n(creep):
    """Large creepage: full slip, |F| -> mu N (the parabolic bound integrates to N)."""
    r = fastsim(A_, B_, N_, G_, NU, 0.3, *creep, nx=40, ny=40)
    f = math.hypot(r.fx, r.fy)
    if creep[2]:  # pure spin: the tractions circulate; lateral force stays below mu N
        assert f < 0.3 * N_
        return
    assert f == pytest.approx(0.3 * N_, rel=2e-3)
    assert r.fx * creep[0] <= 0 and r.fy * creep[1] <= 0
    # FASTSIM's three flexibilities: the full-slip force points along (C11 xi_x, C22 xi_y),
    # not exactly along the creepage (a known property of the simplified theory)
    C = kalker_coefficients(A_ / B_, NU)
    ex, ey = -C[0] * creep[0], -C[1] * creep[1]
    cross = (r.fx * ey - r.fy * ex) / (math.hypot(ex, ey) * f)
    assert abs(cross) < 2e-3 and r.fx * ex + r.fy * ey > 0


def test_element_fields_consistent():
    r = fastsim(A_, B_, N_, G_, NU, 0.3, 2e-4, 1e-3, 0.1, nx=20, ny=16, speed=6.0)
    dA = r.dx * r.dy
    assert (r.pressure * dA).sum() == pytest.approx(N_, rel=3e-3)  # parabolic pressure ~ N
    slip, stick = r.slip, ~r.slip
    assert slip.any() and stick.any()
    np.testing.assert_allclose(r.traction[slip], 0.3 * r.pressure[slip], rtol=1e-12)
    assert (r.traction[stick] <= 0.3 * r.pressure[stick] + 1e-9).all()
    assert (r.slip_velocity[stick] == 0).all() and (r.slip_velocity[slip] > 0).all()
    # adhesion at the leading edge of the middle strips, slip towards the trailing edge
    mid = r.field("slip")[8]
    assert not mid[0] and mid[-1]
    xc = r.field("xc")
    assert (np.diff(xc, axis=1) < 0).all()  # i = 0 at the leading edge, x decreasing
    assert r.field("dx")[8, 0] == pytest.approx(2 * A_ * math.sqrt(1 - (r.yc[8] / B_) ** 2) / 20)


@pytest.mark.parametrize("creep, order_range, tol_160", [
    ((1e-4, -8e-4, 0.5), (0.8, 1.4), 5e-3),   # with spin: first order
    ((0.0, -8e-4, 0.0), (1.6, 2.6), 1e-4),    # translational creepage only: about second order
], ids=["with_spin", "no_spin"])
def test_grid_convergence_partial_slip(creep, order_range, tol_160):
    """Partial slip: Fy converges monotonically as the n x n grid is refined (reference
    640 x 640). Observed order ~1 with spin, ~2 without (measured 3.8/2.1/1.1/0.53/0.23 %
    and 0.99/0.28/0.05/0.013/0.003 % for n = 10…160)."""
    args = (A_, B_, N_, G_, NU, 0.3, *creep)
    ref = fastsim(*args, nx=640, ny=640).fy
    ns = np.array([10, 20, 40, 80, 160])
    errs = np.array([abs(fastsim(*args, nx=n, ny=n).fy / ref - 1) for n in ns])
    assert errs[-1] < tol_160
    assert (np.diff(errs) < 0).all()
    order = -np.polyfit(np.log(ns), np.log(errs), 1)[0]
    assert order_range[0] < order < order_range[1]


def test_contact_fastsim_example_case_2():
    """CONTACT examples/fastsim.inp case 2 (docs/references.md §3.2–3.3): a = 8, b = 4 mm,
    N = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3, xi_y = -6.25e-4, phi = 0.625 1/m.
    CONTACT's FASTSIM (parabolic bound, blended flexibilities) gives Fy/(mu N) = -0.6359 at
    200x200 and Mz = -39.0 N m at 40x40; the full half-space solution is -0.6074. Our plain
    (unblended) FASTSIM at 200x200 must agree within 2 % and lie between full theory and
    +10 %."""
    r = fastsim(8e-3, 4e-3, 82e3, 82e9, 0.28, 0.3, 0.0, -6.25e-4, 0.625, nx=200, ny=200)
    ratio = r.fy / (0.3 * 82e3)
    assert ratio == pytest.approx(-0.6359, rel=0.02)
    assert -0.6074 * 1.1 < ratio < -0.6074
    r40 = fastsim(8e-3, 4e-3, 82e3, 82e9, 0.28, 0.3, 0.0, -6.25e-4, 0.625, nx=40, ny=40)
    assert r40.mz == pytest.approx(-39.0, rel=0.05)


def test_velocity_dependent_friction_gives_falling_branch():
    """Polach's law per element (variant I: mu0 0.3, A 0.4, B 0.4 s/m at 6 m/s, and a fast
    0.6/2 s/m case): the creep curve peaks and then falls; in full slip |F|/N tends to
    mu(w) of the rigid slip velocity w = V xi."""
    V = 6.24
    for fA, fB in ((0.4, 0.4), (0.4, 2.0)):
        xis = np.array([1e-3, 2e-3, 4e-3, 8e-3, 0.02, 0.05, 0.1, 0.2])
        f = np.array([-fastsim(A_, B_, N_, G_, NU, 0.3, 0, x, 0, speed=V, friction=(fA, fB)).fy for x in xis])
        k = int(np.argmax(f))
        assert 0 < k < len(xis) - 1
        assert (np.diff(f[k:]) < 0).all()  # falling branch
        mu_w = 0.3 * ((1 - fA) * math.exp(-fB * V * xis[-1]) + fA)
        assert f[-1] / N_ == pytest.approx(mu_w, rel=0.03)
    # B = 0 reproduces Coulomb exactly
    c = fastsim(A_, B_, N_, G_, NU, 0.3, 0, 5e-3, 0.1)
    v = fastsim(A_, B_, N_, G_, NU, 0.3, 0, 5e-3, 0.1, speed=V, friction=(0.4, 0.0))
    assert (c.fx, c.fy, c.mz) == (v.fx, v.fy, v.mz)


def test_local_slip_velocity_solves_the_friction_law():
    """In every slip element q = mu(vs) p with the element's own slip velocity (iterated)."""
    r = fastsim(A_, B_, N_, G_, NU, 0.3, 0, 3e-3, 0.3, speed=8.0, friction=(0.4, 2.0), nx=30, ny=30)
    s = r.slip
    mu = 0.3 * (0.6 * np.exp(-2.0 * r.slip_velocity[s]) + 0.4)
    np.testing.assert_allclose(r.traction[s], mu * r.pressure[s], rtol=1e-6)  # Newton tolerance


def test_flex_factor_scales_initial_slope():
    lin = fastsim(A_, B_, N_, G_, NU, 10.0, 0, 1e-6, 0, nx=20, ny=20).fy
    red = fastsim(A_, B_, N_, G_, NU, 10.0, 0, 1e-6, 0, nx=20, ny=20, flex_factor=0.225).fy
    assert red / lin == pytest.approx(0.225, rel=1e-12)


def test_python_kernel_matches_jit():
    """The kernel's Python source (as under NUMBA_DISABLE_JIT=1) gives the same numbers."""
    C = kalker_coefficients(A_ / B_, NU)
    out = []
    for k in (fastsim_kernel, getattr(fastsim_kernel, "py_func", fastsim_kernel)):
        arrs = [np.zeros(64) for _ in range(6)]
        out.append((k(A_, B_, N_, G_, C[0], C[1], C[2], 0.3, 0.4, 0.4, 6.0, 1.0, 2e-4, 1e-3, 0.2, 8, 8, *arrs), arrs))
    np.testing.assert_allclose(out[0][0], out[1][0], rtol=1e-12)
    for a1, a2 in zip(out[0][1], out[1][1]):
        np.testing.assert_allclose(a1, a2, rtol=1e-12, atol=1e-300)


def test_degenerate_patch_and_api_errors():
    arrs = [np.ones(4) for _ in range(6)]
    assert fastsim_kernel(0.0, 1e-3, 1e3, G_, 4, 4, 1, 0.3, 1, 0, 1, 1, 1e-3, 0, 0, 2, 2, *arrs) == (0.0, 0.0, 0.0)
    assert not any(a.any() for a in arrs)
    with pytest.raises(ValueError, match="grid"):
        fastsim(A_, B_, N_, G_, NU, 0.3, 0, 0, 0, nx=0)
