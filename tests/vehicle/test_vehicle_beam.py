"""The 3-D frame element against Euler–Bernoulli beam theory (free–free beam)."""

import math

import numpy as np
import pytest
import scipy.linalg

from tramwear_cli.vehicle.beam import frame_element_matrices

# Free–free Euler–Bernoulli beam: β_n L = 4.7300, 7.8532, 10.9956 (Blevins, *Formulas for
# Natural Frequency and Mode Shape*, Table 8-1), f_n = (β_n L)²/(2π L²) √(EI/μ).
BETA_L = (4.73004074, 7.85320462, 10.9956078)


def _free_beam(n_el, direction, ei_1, ei_2, length=1.5, mu=300.0):
    nodes = [np.asarray(direction, float) * length * i / n_el for i in range(n_el + 1)]
    n = 6 * len(nodes)
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    for i in range(n_el):
        k, m = frame_element_matrices(nodes[i], nodes[i + 1], ei_1, ei_2, 0.5 * ei_1, 1e10, mu, mu * 1e-3,
                                      np.array([1.0, 0.0, 0.0]))
        idx = np.r_[6 * i:6 * i + 12]
        K[np.ix_(idx, idx)] += k
        M[np.ix_(idx, idx)] += m
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * math.pi)


def test_free_free_bending_frequencies_match_theory():
    ei, mu, L = 1.6e5, 300.0, 1.5
    # Beam along y; vertical bending (about x, local axis 2) soft, horizontal bending stiff.
    f = _free_beam(20, [0.0, 1.0, 0.0], ei, 100 * ei, L, mu)
    assert np.sum(f < 1e-2) == 6  # six rigid-body modes (Hz)
    elastic = f[6:8]  # (the next one is torsion)
    exact = [b**2 / (2 * math.pi * L**2) * math.sqrt(ei / mu) for b in BETA_L[:2]]
    np.testing.assert_allclose(elastic, exact, rtol=2e-4)


def test_horizontal_bending_uses_the_other_stiffness():
    ei, mu, L = 1.6e5, 300.0, 1.5
    f = _free_beam(20, [0.0, 1.0, 0.0], 100 * ei, ei, L, mu)
    exact = BETA_L[0] ** 2 / (2 * math.pi * L**2) * math.sqrt(ei / mu)
    assert f[6] == pytest.approx(exact, rel=2e-4)


def test_mesh_convergence_is_fourth_order():
    ei, mu, L = 1.6e5, 300.0, 1.5
    exact = BETA_L[1] ** 2 / (2 * math.pi * L**2) * math.sqrt(ei / mu)
    errs = [abs(_free_beam(n, [0.0, 0.0, 1.0], ei, 100 * ei, L, mu)[6 + 1] - exact) for n in (8, 16)]
    # Hermite cubic elements with consistent mass: frequency error ~ h⁴.
    assert math.log2(errs[0] / errs[1]) > 3.8


def test_element_is_invariant_under_rotation_rigid_motions():
    k, _ = frame_element_matrices(np.zeros(3), np.array([0.0, 0.1, 0.17]), 1e5, 8e5, 4e5, 2e9, 250.0, 1.0,
                                  np.array([1.0, 0.0, 0.0]))
    # A rigid rotation about x through the first node must be stress-free.
    u = np.zeros(12)
    u[3] = u[9] = 1.0
    u[6:9] = np.cross([1.0, 0.0, 0.0], [0.0, 0.1, 0.17])
    assert np.abs(k @ u).max() < 1e-6 * np.abs(k).max()
