"""3-D Euler–Bernoulli frame element (stiffness and consistent mass) for the axle-bridge model.

Nodal DOFs in the global frame: [ux, uy, uz, rx, ry, rz] at each of the two nodes.
Element matrices after Przemieniecki, *Theory of Matrix Structural Analysis* (1968), §5.4
(stiffness, eq. 5.116) and §11.2 (consistent mass, eq. 11.35); the same matrices are in
Cook et al., *Concepts and Applications of FEA* (4th ed.), eqs. 2.3-5 and 11.3-5.
"""

from __future__ import annotations

import numpy as np


def frame_element_matrices(
    node_a: np.ndarray,
    node_b: np.ndarray,
    ei_1: float,
    ei_2: float,
    gj: float,
    ea: float,
    mass_per_length: float,
    rotary_inertia_per_length: float,
    binormal: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Global 12×12 stiffness (N/m …) and consistent mass (kg …) of a straight beam element.

    ``binormal`` (unit vector ⟂ the element) is the local axis 2; ``ei_1`` (N·m²) is the
    bending stiffness for bending *about* local axis 2 (deflection along local axis 3 =
    e1 × e2), ``ei_2`` for bending about local axis 3 (deflection along axis 2). ``gj``
    (N·m²) torsion, ``ea`` (N) axial. ``mass_per_length`` μ (kg/m); ``rotary_inertia_per_length``
    (kg·m) is the polar mass moment per length about the element axis (torsional inertia).
    Rotary inertia of the sections in bending is neglected (Euler–Bernoulli, slender parts).
    """
    d = np.asarray(node_b, float) - np.asarray(node_a, float)
    length = float(np.linalg.norm(d))
    e1 = d / length
    e2 = np.asarray(binormal, float) - np.dot(binormal, e1) * e1
    e2 /= np.linalg.norm(e2)
    e3 = np.cross(e1, e2)
    L = length

    k = np.zeros((12, 12))
    m = np.zeros((12, 12))
    # axial (local dof 0, 6) and torsion (3, 9)
    for (i, j), value in (((0, 6), ea / L), ((3, 9), gj / L)):
        k[np.ix_([i, j], [i, j])] += value * np.array([[1.0, -1.0], [-1.0, 1.0]])
    ax = mass_per_length * L / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    m[np.ix_([0, 6], [0, 6])] += ax
    m[np.ix_([3, 9], [3, 9])] += rotary_inertia_per_length * L / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])

    kb = np.array([[12.0, 6 * L, -12.0, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                   [-12.0, -6 * L, 12.0, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]) / L**3
    mb = mass_per_length * L / 420.0 * np.array(
        [[156.0, 22 * L, 54.0, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
         [54.0, 13 * L, 156.0, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    # Bending with deflection v along local 2 and rotation about local 3 (θ3 = +dv/dx).
    idx_v = [1, 5, 7, 11]
    k[np.ix_(idx_v, idx_v)] += ei_2 * kb
    m[np.ix_(idx_v, idx_v)] += mb
    # Bending with deflection w along local 3 and rotation about local 2 (θ2 = -dw/dx):
    # the same matrices with the rotation sign flipped.
    idx_w = [2, 4, 8, 10]
    flip = np.diag([1.0, -1.0, 1.0, -1.0])
    k[np.ix_(idx_w, idx_w)] += ei_1 * flip @ kb @ flip
    m[np.ix_(idx_w, idx_w)] += flip @ mb @ flip

    lam = np.vstack([e1, e2, e3])  # rows: local axes in global coordinates
    t = np.zeros((12, 12))
    for block in range(4):
        t[3 * block:3 * block + 3, 3 * block:3 * block + 3] = lam
    return t.T @ k @ t, t.T @ m @ t
