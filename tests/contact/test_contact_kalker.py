"""Kalker's creep coefficients against the published table (docs/references.md §2.2–2.4)."""

import math

import numpy as np
import pytest

from tramwear_cli.contact import kalker_coefficients, kalker_coefficients_kernel
from tramwear_cli.contact.kalker import KALKER_TABLE

# A few rows typed again from docs/references.md Tables 2a/2b (independently of the module's arrays):
# (a/b, nu, C11, C22, C23)
PUBLISHED_ROWS = [
    (0.1, 0.25, 3.31, 2.52, 0.473), (0.5, 0.0, 2.88, 2.88, 0.827), (0.8, 0.25, 3.91, 3.41, 1.25),
    (1.0, 0.5, 5.20, 3.98, 1.63), (1 / 0.5, 0.25, 5.10, 4.90, 2.62), (1 / 0.1, 0.5, 12.9, 16.0, 18.0),
    (1 / 0.3, 0.0, 5.57, 5.57, 3.79), (1 / 0.8, 0.5, 5.42, 4.39, 1.94),
]


@pytest.mark.parametrize("a_over_b, nu, c11, c22, c23", PUBLISHED_ROWS)
def test_published_rows(a_over_b, nu, c11, c22, c23):
    got = kalker_coefficients(a_over_b, nu)
    assert got[:3] == pytest.approx((c11, c22, c23), rel=1e-12)


@pytest.mark.parametrize("kernel", [kalker_coefficients_kernel, getattr(kalker_coefficients_kernel, "py_func", kalker_coefficients_kernel)], ids=["jit", "py"])
def test_every_table_point_is_reproduced(kernel):
    g = KALKER_TABLE["g"]
    for branch, ratio in (("a_le_b", g), ("a_ge_b", 1.0 / g)):
        tab = KALKER_TABLE[branch]
        for k, r in enumerate(ratio):
            for m, nu in enumerate(KALKER_TABLE["nu"]):
                got = kernel(float(r), nu)
                for c, name in enumerate(("C11", "C22", "C23")):
                    assert got[c] == pytest.approx(tab[name][k, m], rel=1e-12), (branch, r, nu, name)
            assert kernel(float(r), 0.3)[3] == pytest.approx(tab["C33"][k], rel=1e-12)


def test_contact_rule_in_nu_test_vectors():
    """docs/references.md §2.4: CONTACT's inverse-quadratic rule at nu = 0.28 and 0.3."""
    assert kalker_coefficients(2.0, 0.28)[:3] == pytest.approx((5.2037, 4.9715, 2.6566), abs=1e-4)
    c = kalker_coefficients(0.1, 0.3)
    assert c[0] == pytest.approx(3.535, abs=1e-3) and c[2] == pytest.approx(0.512, abs=1e-3)
    assert kalker_coefficients(1.0, 0.3)[0] == pytest.approx(4.300, abs=1e-3)


def test_smooth_between_table_points_and_across_a_equal_b():
    """Linear in g between rows: values stay between neighbouring rows, no jumps on a fine
    sweep of a/b from 0.1 to 10, continuous across a/b = 1 (the two tables share g = 1)."""
    ratios = np.exp(np.linspace(math.log(0.1), math.log(10.0), 4001))
    vals = np.array([kalker_coefficients_kernel(r, 0.28) for r in ratios])
    rel_step = np.abs(np.diff(vals, axis=0)) / vals[:-1]
    assert rel_step.max() < 4e-3  # per 0.115 % step in a/b (steepest: C23 ~ g^-1.5 near a/b = 5); a jump would be > 1 %
    below = np.array(kalker_coefficients_kernel(1 - 1e-9, 0.28))
    above = np.array(kalker_coefficients_kernel(1 + 1e-9, 0.28))
    np.testing.assert_allclose(below, above, rtol=1e-7)
    # between two rows the value lies between the row values (ν = 0.25 column)
    for lo, hi in ((0.3, 0.4), (1 / 0.4, 1 / 0.3)):
        mid = kalker_coefficients_kernel(0.5 * (lo + hi), 0.25)
        for c in range(3):
            a, b = kalker_coefficients_kernel(lo, 0.25)[c], kalker_coefficients_kernel(hi, 0.25)[c]
            assert min(a, b) <= mid[c] <= max(a, b)


def test_asymptotes_below_g_0p1():
    """docs/references.md §2.4: asymptotic formulas for g < 0.1, with the documented small jump at 0.1."""
    nu = 0.25
    g = 0.05
    c11, c22, c23, c33 = kalker_coefficients_kernel(g, nu)
    assert c11 == pytest.approx(math.pi**2 / (4 * (1 - nu)))
    assert c22 == pytest.approx(math.pi**2 / 4)
    assert c23 == pytest.approx(math.pi * math.sqrt(g) / (3 * (1 - nu)) * (1 + nu * (math.log(16 / g) - 5)))
    # a > b at g = 0.1: C11 11.3 (table 11.7), C22 12.5 (12.8), C23 14.6 (14.6)
    just_below = kalker_coefficients_kernel(1 / 0.0999999, nu)
    assert just_below[:3] == pytest.approx((11.3, 12.5, 14.6), abs=0.06)
    at_table = kalker_coefficients_kernel(1 / 0.1, nu)
    assert max(abs(x / y - 1) for x, y in zip(just_below[:3], at_table[:3])) < 0.04
    assert all(np.isfinite(kalker_coefficients_kernel(r, 0.3)).all() for r in (1e-4, 1e4))


def test_api_rejects_bad_input():
    with pytest.raises(ValueError, match="a_over_b"):
        kalker_coefficients(0.0, 0.3)
    with pytest.raises(ValueError, match="poisson"):
        kalker_coefficients(1.0, 0.6)
