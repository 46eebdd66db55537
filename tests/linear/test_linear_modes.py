"""In-curve mode list (linear.modes) of systems with known modes."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from tramwear_cli.linear.modes import in_curve_modes, unique_labels


def _model(M, labels):
    n = len(labels)
    return SimpleNamespace(M=np.asarray(M, float), dof_labels=tuple(labels), rim_map=np.zeros((4, 6, n)),
                           flexibility="A")


def test_two_uncoupled_oscillators():
    """Two masses on springs and dampers: f = sqrt(k/m)/2π, ζ = c/(2 sqrt(km)); a free
    coordinate (zero stiffness, zero damping) is a rigid mode and not listed."""
    m = np.array([2.0, 5.0, 1.0])
    k = np.array([8.0e4, 3.0e5, 0.0])
    c = np.array([40.0, 250.0, 0.0])
    model = _model(np.diag(m), ["carbody.z", "front_bridge.mode2", "front_outer.hub.spin"])
    modes = in_curve_modes(model, np.diag(-k / m), np.diag(-c / m))
    assert len(modes) == 2
    expected = sorted((math.sqrt(k[i] / m[i]) / (2 * math.pi), c[i] / (2 * math.sqrt(k[i] * m[i]))) for i in range(2))
    for mode, (f, zeta) in zip(modes, expected):
        assert mode.frequency_hz == pytest.approx(f, rel=1e-9)
        assert mode.damping_ratio == pytest.approx(zeta, rel=1e-9)
        assert mode.growth_rate_1ps == pytest.approx(-zeta * 2 * math.pi * f, rel=1e-9)
    labels = {m_.label for m_ in modes}
    assert labels == {"carbody, vertical", "front bridge, 2nd bending"}


def test_negative_damping_is_a_growing_mode():
    m, k, c = 3.0, 1.2e5, -60.0
    (mode,) = in_curve_modes(_model([[m]], ["rear_bridge.yaw"]), np.array([[-k / m]]), np.array([[-c / m]]))
    assert mode.growth_rate_1ps == pytest.approx(-c / (2 * m))
    assert mode.growth_rate_1ps > 0 and mode.damping_ratio < 0


def test_labels_are_unique():
    shares = [[("rear bridge, 1st bending", 0.6), ("frame, yaw", 0.2)],
              [("rear bridge, 1st bending", 0.5), ("frame, lateral", 0.3)],
              [("carbody, yaw", 0.9)]]
    labels = unique_labels(shares)
    assert len(set(labels)) == 3
    assert labels[0] == "rear bridge, 1st bending + frame, yaw"
    same = unique_labels([[("a", 1.0)], [("a", 1.0)]])
    assert same == ["a [1 of 2]", "a [2 of 2]"]
