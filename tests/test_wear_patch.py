"""Local Archard wear on the FASTSIM grid and patch aggregation (DESIGN.md §2 step 3, §5)."""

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
    from the leading edge (physics.md §3.3 step 2), Hertz pressure, the trailing 60 % of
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


def test_constant_coefficient_reproduces_archards_global_law(params_kernel):
    """V_w = (k/H) Σ N_e s_e over the slipping elements = k/(μH) × frictional work (physics.md §5.1)."""
    k, mu, duration = 2e-3, 0.3, 0.5
    g = fastsim_like_patch(mu=mu)
    strips = np.zeros(g["ny"])
    depth, x_wear, status = params_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"],
                                          V, H, WearMap.constant(k).as_array(), strips)
    assert status == 0
    patch_width = g["ny"] * g["dy"]                  # 2b
    volume = depth * patch_width * V * duration      # rolled length V·T under the patch width
    area = g["dx"] * g["dy"]
    in_slip = g["slip"] > 0.5
    normal_load = g["p"] * area
    sliding_distance = g["vs"] * duration
    archard = k / H * np.sum(normal_load[in_slip] * sliding_distance[in_slip])
    assert volume == pytest.approx(archard, rel=1e-12)
    frictional_work = np.sum(g["q"] * area * g["vs"] * duration)
    assert volume == pytest.approx(k / (mu * H) * frictional_work, rel=1e-12)
    # The lateral profile carries the same volume.
    assert np.sum(strips) * g["dy"] * V * duration == pytest.approx(volume, rel=1e-12)


def test_single_slipping_element():
    nx, ny = 4, 3
    p = np.zeros(nx * ny)
    vs = np.zeros_like(p)
    slip = np.zeros_like(p)
    dx = np.full_like(p, 1e-3)
    xc = np.tile([1.5e-3, 0.5e-3, -0.5e-3, -1.5e-3], ny)
    e = 1 * nx + 2                                    # strip 1, third element
    p[e], vs[e], slip[e] = 0.5 * H, 0.45, 1.0         # K3 region: k = 35e-4
    depth, x_wear = patch_wear_kernel(p, vs, slip, dx, xc, nx, ny, V, H)
    expected = 35e-4 * p[e] * vs[e] * (1e-3 / V) / H  # Δz = k p v_s Δt / H, Δt = dx / V
    assert depth == pytest.approx(expected / ny, rel=1e-14)
    assert x_wear == -0.5e-3


def test_map_regions_inside_a_patch():
    nx, ny = 2, 1
    p = np.array([0.5 * H, 0.9 * H])
    vs = np.array([0.45, 0.1])                       # K3 and K1
    slip = np.ones(2)
    dx = np.array([1e-3, 2e-3])
    xc = np.array([1e-3, -1e-3])
    res = patch_wear(p, vs, slip, dx, xc, nx, ny, V)
    dz = np.array([35e-4 * p[0] * vs[0] * dx[0], 350e-4 * p[1] * vs[1] * dx[1]]) / (V * H)
    assert res.depth_m == pytest.approx(dz.sum(), rel=1e-14)
    assert res.x_wear_m == -1e-3                      # the K1 element wears most
    np.testing.assert_allclose(res.strip_depth_m, [dz.sum()], rtol=1e-14)


def test_adhesion_and_unloaded_elements_do_not_wear():
    g = fastsim_like_patch()
    stick = np.zeros_like(g["slip"])
    assert patch_wear_kernel(g["p"], g["vs"], stick, g["dx"], g["xc"], g["nx"], g["ny"], V, H) == (0.0, 0.0)
    zero_p = np.zeros_like(g["p"])
    assert patch_wear_kernel(zero_p, g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H) == (0.0, 0.0)


def test_strip_average_and_position_of_maximum():
    """depth = mean over strips of the strip sums; x_wear = average over the strips of the
    x of each strip's maximum, weighted by the strip's wear, the maximum refined between
    element centres by the parabola through it and its neighbours (at the ends of a strip
    the element centre itself)."""
    nx, ny = 3, 4
    p = np.full(nx * ny, 0.5 * H)
    vs = np.full(nx * ny, 0.1)                        # K2
    slip = np.zeros(nx * ny)
    dx = np.full(nx * ny, 1e-3)
    xc = np.tile([1e-3, 0.0, -1e-3], ny)
    slip[0 * nx + 0] = 1.0                            # strip 0: max at the leading element, x = +1 mm
    slip[1 * nx + 1] = slip[1 * nx + 2] = 1.0         # strip 1: two elements wear ...
    vs[1 * nx + 2] = 0.05                             # ... the trailing one less: interior maximum
    slip[3 * nx + 2] = 1.0                            # strip 3: max at x = −1 mm; strip 2: no wear
    res = patch_wear(p, vs, slip, dx, xc, nx, ny, V)
    dz = 3e-4 * 0.5 * H * 1e-3 / (V * H)
    per_strip = np.array([dz * 0.1, dz * 0.1 + dz * 0.05, 0.0, dz * 0.1])
    np.testing.assert_allclose(res.strip_depth_m, per_strip, rtol=1e-14)
    assert res.depth_m == pytest.approx(per_strip.mean(), rel=1e-14)
    # strip 1: parabola through (0, 0.1, 0.05) peaks t = 0.5*(0 - 0.05)/(0 - 0.2 + 0.05) = 1/6
    # element behind the centre element
    x1 = 0.0 - (1.0 / 6.0) * 1e-3
    expected = (per_strip[0] * 1e-3 + per_strip[1] * x1 + per_strip[3] * -1e-3) / per_strip.sum()
    assert res.x_wear_m == pytest.approx(expected, rel=1e-12)


def test_position_of_maximum_moves_continuously():
    """A smooth wear bump moving along a strip is tracked between element centres: the
    reported position follows the bump's peak to a small fraction of an element instead of
    jumping from centre to centre."""
    nx = 10
    h = 1e-3
    xc = (nx / 2 - 0.5 - np.arange(nx)) * h
    errors = []
    for peak in np.linspace(-2.2e-3, 2.2e-3, 23):
        vs = 0.05 + 0.04 * np.exp(-((xc - peak) / (2.5 * h)) ** 2)   # K2 everywhere
        res = patch_wear(np.full(nx, 0.5 * H), vs, np.ones(nx), np.full(nx, h), xc, nx, 1, V)
        errors.append(abs(res.x_wear_m - peak))
    assert max(errors) < 0.1 * h


def test_contract_kernel_equals_params_kernel_with_the_default_map(params_kernel):
    g = fastsim_like_patch()
    d0, x0 = patch_wear_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H)
    d1, x1, status = params_kernel(g["p"], g["vs"], g["slip"], g["dx"], g["xc"], g["nx"], g["ny"], V, H,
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


def test_archard_global_law_on_the_projects_fastsim_output():
    """Same law on real FASTSIM element arrays (Coulomb friction: q = μp where slipping)."""
    fastsim_mod = pytest.importorskip("tramwear_cli.contact.fastsim")
    k, mu, duration = 2e-3, 0.3, 0.5
    res = fastsim_mod.fastsim(6e-3, 4e-3, 46e3, 82e9, 0.28, mu, 1e-3, -3e-3, 0.5, nx=30, ny=24, speed=V)
    slip = np.asarray(res.slip, dtype=float)
    p, q, vs, dx, xc = res.pressure, res.traction, res.slip_velocity, res.dx, res.xc
    assert 0.05 < slip.mean() < 0.95                  # partial slip: both zones present
    out = patch_wear(p, vs, slip, dx, xc, res.nx, res.ny, V, wear_map=WearMap.constant(k))
    dy = 2 * 4e-3 / res.ny
    volume = out.depth_m * (2 * 4e-3) * V * duration
    area = dx * dy
    in_slip = slip > 0.5
    np.testing.assert_allclose(q[in_slip], mu * p[in_slip], rtol=1e-9)
    assert volume == pytest.approx(k / H * np.sum(p[in_slip] * area[in_slip] * vs[in_slip] * duration), rel=1e-12)
    assert volume == pytest.approx(k / (mu * H) * np.sum(q[in_slip] * area[in_slip] * vs[in_slip] * duration), rel=1e-9)
    assert -6e-3 < out.x_wear_m < 6e-3
