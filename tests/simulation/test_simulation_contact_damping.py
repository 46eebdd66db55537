"""Normal contact damping in the wheel–rail element: N = max(0, N_Hertz(δ) + c_n δ̇).

Checked against the rigid-body kinematics of a wheel on a straight rail, by hand: δ̇ is the
approach of the wheel body to the rail (−v·n for a vertical rim velocity v on the tread,
n = (0, −sin d, cos d)), the spin about the wheel's own axle does not change δ, and a radius
deviation A cos(θβ) passing the contact at the rolling rate Ω_s changes it at
−A θ Ω_s sin(θβ) cos d.
"""

import math

import numpy as np
import pytest

from tramwear_cli.contact.damping import NORMAL_CONTACT_DAMPING_NSPM
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.bundles import excitation

from helpers.wheel_on_rail import DROP_M, straight_inputs, wheel_contact


@pytest.fixture(scope="module")
def straight():
    return straight_inputs()


def _patch(inputs, vel, *, structure=None, ex=None, beta=0.0):
    """The single tread patch (K_SIZE,) of the left front wheel at DROP_M, or None."""
    patches, _ = wheel_contact(inputs, [0.0, 0.0, -DROP_M, 0.0, 0.0, 0.0], vel, 0, beta=beta,
                               structure=structure, ex=ex)
    assert len(patches) <= 1
    return patches[0] if len(patches) else None


def test_default_value_on_every_wheel(straight):
    np.testing.assert_array_equal(straight.structure.contact_damping, NORMAL_CONTACT_DAMPING_NSPM)


@pytest.mark.parametrize("vz", [-2e-3, 1e-3])
def test_vertical_rate_adds_c_n_times_approach_rate(straight, vz):
    rest = _patch(straight, np.zeros(6))
    moving = _patch(straight, [0, 0, vz, 0, 0, 0])
    cd = math.cos(rest[L.K_DELTA])
    expected = -NORMAL_CONTACT_DAMPING_NSPM * cd * vz  # δ̇ = −v·n = −vz cos d
    assert moving[L.K_NORMAL] - rest[L.K_NORMAL] == pytest.approx(expected, rel=1e-9)
    assert moving[L.K_PRESSURE] / rest[L.K_PRESSURE] == pytest.approx(moving[L.K_NORMAL] / rest[L.K_NORMAL], rel=1e-12)
    assert moving[L.K_PENETRATION] == rest[L.K_PENETRATION]  # the patch geometry is Hertz's


def test_without_damping_the_rate_does_not_act(straight):
    undamped = straight.structure._replace(contact_damping=np.zeros(4))
    rest = _patch(straight, np.zeros(6), structure=undamped)
    moving = _patch(straight, [0, 0, -2e-3, 0, 0, 0], structure=undamped)
    assert moving[L.K_NORMAL] == rest[L.K_NORMAL]


def test_spin_does_not_change_the_penetration(straight):
    rest = _patch(straight, np.zeros(6))
    spinning = _patch(straight, [0, 0, 0, 0, 5.0, 0])  # 5 rad/s faster than rolling
    assert spinning[L.K_NORMAL] == pytest.approx(rest[L.K_NORMAL], rel=1e-12)


def test_dashpot_does_not_pull(straight):
    """Lifting off faster than Hertz unloads: the patch is dropped, no tensile force."""
    rest = _patch(straight, np.zeros(6))
    v_lift = 1.5 * rest[L.K_NORMAL] / (NORMAL_CONTACT_DAMPING_NSPM * math.cos(rest[L.K_DELTA]))
    assert _patch(straight, [0, 0, v_lift, 0, 0, 0]) is None


def test_passing_radius_deviation_damps_with_its_rate(straight):
    """At θβ = π/2 the deviation is zero and falling fastest (the contact recedes):
    ΔN = −c_n A θ Ω_s cos d, plus the small Hertz change of the deviation left at the
    contact's lead x/r."""
    amp, order = 1e-6, 20.0
    ex = excitation(straight.model.n_dof, oor_amp=[amp, 0, 0, 0], oor_order=[order, 0, 0, 0])
    beta = 0.5 * math.pi / order
    rest = _patch(straight, np.zeros(6))
    with_oor = _patch(straight, np.zeros(6), ex=ex, beta=beta)
    beta_c = beta + with_oor[L.K_X_LEAD] / with_oor[L.K_RADIUS]
    cd = math.cos(rest[L.K_DELTA])
    spin = straight.params.spin_rate
    hertz_change = 1.5 * rest[L.K_NORMAL] / rest[L.K_PENETRATION] * amp * math.cos(order * beta_c) * cd
    damping_change = -NORMAL_CONTACT_DAMPING_NSPM * amp * order * spin * math.sin(order * beta_c) * cd
    change = with_oor[L.K_NORMAL] - rest[L.K_NORMAL]
    assert change == pytest.approx(damping_change + hertz_change, rel=1e-3)
    assert abs(hertz_change) < 1e-3 * abs(damping_change)  # x/r = 0 on the centred tread
