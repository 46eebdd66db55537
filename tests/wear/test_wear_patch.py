"""Local Archard wear on the FASTSIM grid and patch aggregation (docs/design.md §2 step 3, §5):
analytic references (Archard's law for FASTSIM's full-slip field, manufactured slip fields
integrated by scipy), second-order grid convergence, contract edges."""

import math

import numpy as np
import pytest

from tramwear_cli.wear import (
    DEFAULT_HARDNESS_PA,
    DEFAULT_WEAR_PARAMS,
    WearMap,
    patch_wear,
    patch_wear_kernel,
    patch_wear_params_kernel,
)

H = DEFAULT_HARDNESS_PA
V = 6.24  # rolling speed, m/s


def fastsim_like_patch(a=6e-3, b=4e-3, normal_force=46e3, nx=25, ny=20, mu=0.3, speed=V):
    """Element arrays laid out as FASTSIM returns them (docs/conventions.md §3): strips
    y_j = −b + (j−½)Δy, half-lengths a_j = a√(1−y_j²/b²), elements x_i = a_j − (i−½)Δx_j
    from the leading edge (docs/references.md §3.3 step 2), Hertz pressure, the trailing 60 % of
    each strip in slip with q = μp and a slip growing towards the trailing edge."""
    dy = 2 * b / ny
    p = np.zeros(nx * ny)
    vs = np.zeros_like(p)
    slip = np.zeros_like(p)
    dx = np.zeros_like(p)
    xc = np.zeros_like(p)
    p0 = 3 * normal_force / (2 * math.pi * a * b)
    for j in range(ny):
        y = -b + (j + 0.5) * dy
        aj = a * math.sqrt(1 - (y / b) ** 2)
        dxj = 2 * aj / nx
        for i in range(nx):
            e = j * nx + i
            x = aj - (i + 0.5) * dxj
            p[e] = p0 * math.sqrt(max(0.0, 1 - (x / a) ** 2 - (y / b) ** 2))
            dx[e] = dxj
            xc[e] = x
            if x < aj - 0.4 * 2 * aj:
                slip[e] = 1.0
                # |s| from 1e-3 to 0.2 across the slip zone: v_s spans K2, K3 and K4.
                vs[e] = speed * (1e-3 + 0.2 * (aj - 0.4 * 2 * aj - x) / (1.2 * aj))
    q = mu * p * slip
    return dict(p=p, vs=vs, slip=slip, dx=dx, xc=xc, nx=nx, ny=ny, dy=dy, q=q)


@pytest.fixture(params=["jit", "python"])
def params_kernel(request):
    return patch_wear_params_kernel if request.param == "jit" else getattr(patch_wear_params_kernel, "py_func", patch_wear_params_kernel)


def test_adhesion_and_unloaded_elements_do_not_wear():
    g = fastsim_like_patch()
    stick = np.zeros_like(g["slip"])
    assert patch_wear_kernel(g["p"], g["vs"], stick, g["dx"], g["xc"], g["nx"], g["ny"], V, H) == (0.0, 0.0)
    zero_p = np.zeros_like(g["p"])
    assert patch_wear_kernel(zero_p, g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H) == (0.0, 0.0)


def test_contract_kernel_equals_params_kernel_with_the_default_map(params_kernel):
    g = fastsim_like_patch()
    d0, x0 = patch_wear_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H)
    d1, x1, status = params_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H, 0.0,
                                   DEFAULT_WEAR_PARAMS, np.empty(0))
    assert status == 0 and d0 == d1 and x0 == x1
    assert d0 > 0.0 and -6e-3 < x0 < 0.0             # wear in the trailing slip zone


def test_invalid_input():
    g = fastsim_like_patch(nx=4, ny=3)
    bad = patch_wear_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], 5, 3, V, H)
    assert all(math.isnan(v) for v in bad)
    assert all(math.isnan(v) for v in patch_wear_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], 4, 3, 0.0, H))
    with pytest.raises(ValueError, match="expected nx\\*ny = 15"):
        patch_wear(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], 5, 3, V)
    with pytest.raises(ValueError, match="speed_mps must be > 0"):
        patch_wear(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], 4, 3, -1.0)
    vs = g["vs"].copy()
    vs[0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        patch_wear(g["p"], vs, g["slip"], g["dx"], g["xc"], 4, 3, V)


def test_full_slip_wear_equals_archards_law_for_fastsims_slip_field(params_kernel):
    """Analytic reference: FASTSIM in full slip under pure longitudinal creepage (Coulomb)
    has q = μp along x, and the frictional power ∫∫ q w dA = μ V (ξ N + L μ ∫∫ p ∂p/∂x dA)
    = μ V ξ N (the p ∂p/∂x term integrates to zero along every strip). With a constant wear
    coefficient Archard's law then gives the wear volume rate k V ξ N / H, i.e. a
    width-averaged depth per passage k ξ N / (2 b H) (docs/references.md §5.1). The step-interval
    quadrature converges to it at second order in the grid."""
    fastsim_mod = pytest.importorskip("tramwear_cli.contact.fastsim")
    k, mu, xi, a, b, normal = 2e-3, 0.3, 0.02, 6e-3, 4e-3, 46e3
    exact = k * xi * normal / (2 * b * H)
    errors = []
    for n in (10, 20, 40):
        res = fastsim_mod.fastsim(a, b, normal, 82e9, 0.28, mu, xi, 0.0, 0.0, nx=n, ny=n, speed=V)
        assert res.slip.all()                        # full slip
        depth, _, status = params_kernel(res.pressure, res.slip_velocity, res.slip.astype(float), res.dx,
                                         res.xc, n, n, V, H, 2 * normal / (math.pi * a * b),
                                         WearMap.constant(k).as_array(), np.empty(0))
        assert status == 0
        errors.append(abs(depth / exact - 1))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 2e-3 and (orders > 1.8).all(), (errors, orders)


def test_partial_slip_wear_converges_at_second_order():
    """Grid refinement with creepage, spin and Polach's velocity-dependent friction (the
    simulation's FASTSIM): the depth and its sensitivity to the lateral creepage (what the
    ETC linearises) converge at second order in nx, the wear position to < 1 % of a."""
    fastsim_mod = pytest.importorskip("tramwear_cli.contact.fastsim")
    a, b, normal, xi_y = 4.4e-3, 4.2e-3, 40e3, 4e-3

    def wear(n, xy):
        res = fastsim_mod.fastsim(a, b, normal, 80e9, 0.28, 0.3, 1e-3, xy, 0.15, nx=n, ny=8,
                                  speed=6.25, friction=(0.4, 0.4))
        assert 0.05 < res.slip.mean() < 0.95          # partial slip
        out = patch_wear(res.pressure, res.slip_velocity, res.slip, res.dx, res.xc, n, 8, 6.25,
                         wear_map=WearMap.constant(3e-4))
        return out.depth_m, out.x_wear_m

    values = []
    for n in (10, 20, 40, 160):
        d0, x0 = wear(n, xi_y)
        d1, _ = wear(n, xi_y * 1.001)
        values.append((d0, (d1 - d0) / (1e-3 * xi_y), x0))
    ref = values[-1]
    err = np.array([[abs(v[0] / ref[0] - 1), abs(v[1] / ref[1] - 1), abs(v[2] - ref[2]) / a] for v in values[:-1]])
    orders = np.log2(err[:-1, :2] / err[1:, :2])
    assert (err[1] < 0.01).all(), err                 # nx = 20: within 1 %
    assert (orders > 1.6).all(), orders


# --- manufactured slip fields: the element arrays FASTSIM would give for a known field ----

A_M, P0_M, V_M = 4e-3, 1.2e9, 6.25
CONST_K = WearMap.constant(3e-4).as_array()
SMOOTHED_JENDEL = WearMap(velocity_smoothing_mps=0.1, pressure_smoothing_ratio=0.1).as_array()


def _slip_velocity(x, xb):
    """Adhesion ahead of xb, a jump to 0.08 m/s at the onset (as in FASTSIM) and a smooth
    rise towards the trailing edge, into the map's K2 -> K3 ramp (m/s)."""
    return 0.0 if x > xb else 0.08 + 25.0 * (xb - x) + 2000.0 * (xb - x) ** 2


def _strip_arrays(nx, xb):
    """One strip of half-length A_M laid out as FASTSIM does, with vs_i the mean slip velocity
    over the march step I_i = [x_i, x_{i-1}] (vs_i step_i / V = the sliding distance over
    I_i, which is what FASTSIM's backward difference gives); an element slips if its centre
    does."""
    quad = pytest.importorskip("scipy.integrate").quad
    h = 2 * A_M / nx
    xc = A_M - (np.arange(nx) + 0.5) * h
    p = P0_M * (1 - xc ** 2 / A_M ** 2)
    vs = np.zeros(nx)
    sl = np.zeros(nx)
    for i in range(nx):
        hi = A_M if i == 0 else xc[i - 1]
        if xc[i] < xb:
            sl[i] = 1.0
            vs[i] = quad(lambda x: _slip_velocity(x, xb), xc[i], min(hi, xb))[0] / (hi - xc[i])
    return p, vs, sl, np.full(nx, h), xc


def _exact_depth(xb, params):
    """∫ k(p, v) p v / (V H) dx over the sliding part of the strip (scipy quad)."""
    quad = pytest.importorskip("scipy.integrate").quad
    from tramwear_cli.wear.coefficient import wear_coefficient_params_kernel

    def f(x):
        pr = P0_M * (1 - x * x / A_M ** 2)
        v = _slip_velocity(x, xb)
        return wear_coefficient_params_kernel(pr, v, H, params) * pr * v / (V_M * H)
    return quad(f, -A_M, xb, limit=200, points=[xb])[0]


def _depth(kernel, nx, xb, params):
    d, _, status = kernel(*_strip_arrays(nx, xb), nx, 1, V_M, H, 0.0, params, np.empty(0))
    assert status == 0
    return d


@pytest.mark.parametrize("params", [CONST_K, SMOOTHED_JENDEL], ids=["constant_k", "jendel_smoothed"])
def test_manufactured_strip_converges_at_second_order(params_kernel, params):
    xb = 0.3 * A_M + 1e-5                             # onset inside an interval on every grid
    exact = _exact_depth(xb, params)
    err = [abs(_depth(params_kernel, n, xb, params) / exact - 1) for n in (20, 40, 80)]
    assert math.log2(err[1] / err[2]) > 1.7 and err[0] < 0.01, err


def test_onset_crossing_elements_moves_depth_smoothly():
    """As the stick/slip boundary crosses element centres the depth follows the exact one
    without a saw-tooth (the onset interval slides only over its sliding part)."""
    nx = 16
    xbs = np.linspace(0.2 * A_M, 0.2 * A_M + 2 * (2 * A_M / nx), 41)
    err = np.array([_depth(patch_wear_params_kernel, nx, xb, SMOOTHED_JENDEL) / _exact_depth(xb, SMOOTHED_JENDEL) - 1
                    for xb in xbs])
    assert np.max(np.abs(err)) < 0.02 and np.ptp(err) < 0.01, err


def test_x_wear_of_a_known_peak_is_third_order():
    """Wear density with a smooth maximum near x = -1.3 mm moving over two intervals: x_wear
    within O(h^3) of the exact maximum, and it follows the peak continuously (slope 1 to
    O(h^2), no saw-tooth when the largest interval changes)."""
    from scipy.optimize import minimize_scalar

    def density(x, x0):
        return np.exp(-((x - x0) / (0.9 * A_M)) ** 2) * (1 - x ** 2 / A_M ** 2) ** 2

    def arrays(nx, x0):
        h = 2 * A_M / nx
        xc = A_M - (np.arange(nx) + 0.5) * h
        p = P0_M * (1 - xc ** 2 / A_M ** 2)
        mid = xc + np.where(np.arange(nx) == 0, h / 4, h / 2)   # midpoints of the march steps
        vs = 0.1 * density(mid, x0) / (1 - mid ** 2 / A_M ** 2)  # k p vs ∝ density (constant k)
        return p, vs, np.ones(nx), np.full(nx, h), xc

    for nx in (10, 20, 40):
        x0s = np.linspace(-1.3e-3, -1.3e-3 + 2 * (2 * A_M / nx), 21)
        xw = np.array([patch_wear_params_kernel(*arrays(nx, x0), nx, 1, V_M, H, 0.0, CONST_K, np.empty(0))[1]
                       for x0 in x0s])
        exact = np.array([minimize_scalar(lambda x: -density(x, x0), bounds=(-A_M, A_M), method="bounded",
                                          options={"xatol": 1e-12}).x for x0 in x0s])
        assert np.max(np.abs(xw - exact)) < 4e-3 * A_M * (10 / nx) ** 3
        slope = np.diff(xw) / np.diff(exact)
        assert np.all(np.abs(slope - 1) < 0.15 * (10 / nx) ** 2)


def test_strips_are_averaged_and_positions_weighted_by_their_wear():
    """depth = mean over the strips of the strip sums; x_wear = mean of the strips' maximum
    positions weighted by the strips' wear (each strip evaluated alone as the reference)."""
    nx = 12
    strips = [_strip_arrays(nx, xb) for xb in (0.3 * A_M, -0.2 * A_M)]
    strips.append(tuple(np.zeros(nx) if k in (1, 2) else arr for k, arr in enumerate(_strip_arrays(nx, 0.0))))
    alone = [patch_wear_params_kernel(*st, nx, 1, V_M, H, 0.0, SMOOTHED_JENDEL, np.empty(0))[:2] for st in strips]
    joined = [np.concatenate([st[k] for st in strips]) for k in range(5)]
    per_strip = np.zeros(3)
    depth, x_wear, status = patch_wear_params_kernel(*joined, nx, 3, V_M, H, 0.0, SMOOTHED_JENDEL, per_strip)
    d = np.array([a[0] for a in alone])
    assert status == 0 and d[2] == 0.0 and (d[:2] > 0).all()
    np.testing.assert_allclose(per_strip, d, rtol=1e-14)
    assert depth == pytest.approx(d.mean(), rel=1e-14)
    assert x_wear == pytest.approx((d[0] * alone[0][1] + d[1] * alone[1][1]) / d.sum(), rel=1e-12)


# --- a patch whose centre lies above the map's seizure boundary (flange-root contact) ----

def _seizure_patch(nx, ny, a=7e-3, b=1.5e-3, peak=1.03 * H, vs=0.26):
    """FASTSIM's layout of a full-slip patch with its parabolic pressure (peak 1.03 H, as on
    the R = 60 m flange root) and one slip velocity, so that only k(p) varies."""
    p = np.zeros(nx * ny)
    dx = np.zeros_like(p)
    xc = np.zeros_like(p)
    for j in range(ny):
        u = -1 + (2 * j + 1) / ny
        aj = a * math.sqrt(1 - u * u)
        h = 2 * aj / nx
        for i in range(nx):
            x = aj - (i + 0.5) * h
            p[j * nx + i] = peak * max(0.0, 1 - (x / a) ** 2 - u * u)
            dx[j * nx + i] = h
            xc[j * nx + i] = x
    return p, np.full_like(p, vs), np.ones_like(p), dx, xc


def _exact_seizure_depth(a=7e-3, b=1.5e-3, peak=1.03 * H, vs=0.26):
    """Width-averaged depth (1/2b) ∫∫ k(p) p vs / (V H) dx dy over the ellipse (scipy)."""
    integrate = pytest.importorskip("scipy.integrate")
    from tramwear_cli.wear.coefficient import wear_coefficient_params_kernel

    def along(u):
        half = a * math.sqrt(1 - u * u)
        pts = [x for x in (-0.5 * half, 0.5 * half)]  # help quad near the ramp
        f = lambda x: (lambda pr: wear_coefficient_params_kernel(pr, vs, H, SMOOTHED_JENDEL) * pr)(
            peak * max(0.0, 1 - (x / a) ** 2 - u * u))
        return integrate.quad(f, -half, half, limit=400, points=pts)[0]
    # (1/2b) ∫ dy = (1/2) ∫ du over u = y/b in [-1, 1]
    return 0.5 * integrate.quad(along, -1, 1, limit=400, points=[-0.5, 0.5])[0] * vs / (V_M * H)


def test_seizure_zone_inside_a_patch_is_integrated_on_a_coarse_grid(params_kernel):
    """Jendel's K1 step (0.8 H, smoothed over 0.1 H) cuts an ellipse out of the patch centre,
    narrower than a 12 x 6 element: the sub-element Gauss quadrature of k(p) p gives the
    exact depth within 1.5 % on that grid (1.05 %) and converges (0.12 %, 0.04 % at 24 x 12, 48 x 24); without the lateral pressure model
    (p_peak = 0) the strip-centre rule errs by several per cent."""
    peak = 1.03 * H
    exact = _exact_seizure_depth(peak=peak)
    errors = []
    for nx, ny in ((12, 6), (24, 12), (48, 24)):
        d, _, status = params_kernel(*_seizure_patch(nx, ny, peak=peak), nx, ny, V_M, H, peak,
                                     SMOOTHED_JENDEL, np.empty(0))
        assert status == 0
        errors.append(abs(d / exact - 1))
    flat, _, _ = params_kernel(*_seizure_patch(12, 6, peak=peak), 12, 6, V_M, H, 0.0,
                               SMOOTHED_JENDEL, np.empty(0))
    assert errors[0] < 0.015 and errors[2] < errors[1] < errors[0] and errors[2] < 1e-3, errors
    assert abs(flat / exact - 1) > 3 * errors[0], (flat / exact - 1, errors)


def test_patch_below_the_seizure_ramp_is_unchanged_by_the_lateral_model(params_kernel):
    """A patch whose peak is below the ramp takes the strip-centre rule exactly."""
    peak = 0.6 * H
    arrays = _seizure_patch(12, 6, peak=peak)
    with_peak = params_kernel(*arrays, 12, 6, V_M, H, peak, SMOOTHED_JENDEL, np.empty(0))
    without = params_kernel(*arrays, 12, 6, V_M, H, 0.0, SMOOTHED_JENDEL, np.empty(0))
    assert with_peak == without
