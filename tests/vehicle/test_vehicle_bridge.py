"""Axle-bridge component modes: tuned frequencies, √c_eff scaling, truncation, shapes, mass."""

import math

import numpy as np
import pytest

from tramwear_cli.vehicle import DEFAULT_PARAMETERS as P
from tramwear_cli.vehicle import axle_bridge_modes, bridge_fe_frequencies
from tramwear_cli.vehicle.axle_bridge import DEFAULT_GEOMETRY, reduce_bridge, tuned_bridge


@pytest.mark.parametrize("config", ["C", "D"])
def test_bending_modes_at_21_and_50_hz(config):
    modes = axle_bridge_modes(P, 1.0, config)
    assert len(modes) == 2
    assert modes[0].frequency_hz == pytest.approx(21.0, abs=1.0)
    assert modes[1].frequency_hz == pytest.approx(50.0, abs=2.0)
    assert "vertical bending, symmetric" in modes[0].label
    assert "vertical bending, antisymmetric" in modes[1].label


@pytest.mark.parametrize("config", ["C", "D"])
@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_frequencies_move_with_sqrt_of_stiffness_factor(config, factor):
    base = [m.frequency_hz for m in axle_bridge_modes(P, 1.0, config)]
    scaled = [m.frequency_hz for m in axle_bridge_modes(P, factor, config)]
    np.testing.assert_allclose(scaled, np.array(base) * math.sqrt(factor), rtol=1e-9)
    # The full FE model (not only the retained modes) scales the same way.
    np.testing.assert_allclose(bridge_fe_frequencies(P, config, factor, 4),
                               bridge_fe_frequencies(P, config, 1.0, 4) * math.sqrt(factor), rtol=1e-9)


@pytest.mark.parametrize("config", ["A", "B"])
def test_rigid_bridge_has_no_modes(config):
    assert axle_bridge_modes(P, 1.0, config) == []
    assert reduce_bridge(P, config, 1.0).basis.shape[1] == 6


@pytest.mark.parametrize("rigid, flexible", [("A", "C"), ("B", "D")])
def test_rigid_configuration_uses_its_own_wheel_masses(rigid, flexible):
    """A rigid-bridge configuration carries the wheels of its flexible twin (A: rigid wheels like
    C; B: resilient wheels like D): the same mass distribution in the reduction and in the FE
    check. Rigid wheels attach the rim mass too, so A's FE modes lie below B's."""
    np.testing.assert_array_equal(bridge_fe_frequencies(P, rigid, 1.0, 4), bridge_fe_frequencies(P, flexible, 1.0, 4))
    np.testing.assert_array_equal(reduce_bridge(P, rigid, 1.0).M, reduce_bridge(P, flexible, 1.0).M[:6, :6])
    attached_a = tuned_bridge(P, "C", DEFAULT_GEOMETRY).M_attached.sum()
    attached_b = tuned_bridge(P, "D", DEFAULT_GEOMETRY).M_attached.sum()
    assert attached_a == pytest.approx(attached_b + 2 * 3 * P.rim_mass + 4 * P.rim_tilt_inertia)


@pytest.mark.parametrize("config", ["C", "D"])
def test_truncated_modes_lie_above_the_retained_ones(config):
    f = bridge_fe_frequencies(P, config, 1.0, 4)
    assert f[2] > 1.4 * f[1]  # the first left-out mode (horizontal bending / torsion) is well above 50 Hz


def test_mode_shapes_symmetry_and_stub_tilt():
    sym, anti = axle_bridge_modes(P, 1.0, "D")
    left, right = sym.end_shapes
    # Symmetric: both stub ends move down together, wheels spread laterally and camber oppositely.
    assert left[2] == pytest.approx(right[2]) and left[1] == pytest.approx(-right[1])
    assert left[3] == pytest.approx(-right[3])
    left, right = anti.end_shapes
    assert left[2] == pytest.approx(-right[2]) and left[3] == pytest.approx(right[3])
    # A modal coordinate of 1 m is the largest stub-end translation.
    for mode in (sym, anti):
        assert np.abs(mode.end_shapes[:, :3]).max() == pytest.approx(1.0)
        assert mode.modal_mass_kg > 0.0


def test_bridge_mass_and_reduced_mass_matrix():
    assert DEFAULT_GEOMETRY.total_mass == pytest.approx(450.0, abs=1.0)  # docs/tram_data.md §12.3
    red = reduce_bridge(P, "D", 1.0)
    assert red.mass == pytest.approx(DEFAULT_GEOMETRY.total_mass, rel=1e-9)
    # Rigid block: diagonal mass (translations) = beam mass; no mass coupling translation–rotation at the CoG.
    np.testing.assert_allclose(np.diag(red.M)[:3], red.mass, rtol=1e-9)
    assert np.abs(red.M[:3, 3:6]).max() < 1e-9 * red.mass
    assert np.all(np.linalg.eigvalsh(red.M) > 0.0)
    # Modal stiffness is ω² times the component modal mass (with the hubs attached).
    np.testing.assert_allclose(np.diag(red.K)[6:], red.modal_masses * (2 * math.pi * red.frequencies_hz) ** 2)
    np.testing.assert_allclose(np.diag(red.C)[6:],
                               2 * P.bridge_modal_damping * red.modal_masses * 2 * math.pi * red.frequencies_hz)


def test_rigid_basis_is_stress_free():
    fe = tuned_bridge(P, "D")
    red = reduce_bridge(P, "D", 1.0)
    assert np.abs(fe.K @ red.basis[:, :6]).max() < 1e-6 * np.abs(fe.K).max()
