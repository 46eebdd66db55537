"""Settled states against statics (issue 4 "Static equilibrium", "Steady curving")."""

import numpy as np
import pytest

from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.units.inspect import angles_of_attack_mrad, force_balance, patch_table, wheel_forces
from tramwear_cli.units.settle import settle_case, steady_curving_state

FAST = ["solver.time_step_s=3e-5", "solver.settle_s=1.0", "solver.revolutions=1", "solver.transient_s=0.05"]


def _case(*overrides):
    return load_scenario("scenarios/r60.yaml", overrides=list(overrides)).cases()[0].to_dict()


def test_straight_track_wheels_share_the_weight():
    case = _case("track.curve_radius_m=null", "operation.lateral_acceleration_mps2=null",
                 "operation.speed_kmh=30", *FAST)
    inputs = kernel_inputs(case)
    settled = settle_case(case)
    vertical = wheel_forces(inputs, settled)[:, 2]
    share = inputs.model.total_mass * inputs.model.gravity / 4.0
    np.testing.assert_allclose(vertical, share, rtol=0.01)
    for wheel in patch_table(inputs, settled):
        assert len(wheel["patches"]) == 1, wheel
        assert abs(wheel["patches"][0]["contact_angle_deg"]) < 10.0  # tread contact


@pytest.mark.slow
def test_steady_curving_r60_balances_the_centrifugal_force():
    """R = 60 m, 22.5 km/h, case D, friction I (the shipped r60 scenario, default solver)."""
    case = _case()
    inputs = kernel_inputs(case)
    settled = settle_case(case)
    balance = force_balance(inputs, settled)
    # The rails push the module inwards (+y for a left-hand curve) with its centrifugal force.
    assert balance["lateral_contact_force_n"] == pytest.approx(balance["centrifugal_force_n"], rel=0.01)
    assert balance["vertical_contact_force_n"] == pytest.approx(balance["weight_n"], rel=0.01)
    wheels = {w["wheel"]: w["patches"] for w in patch_table(inputs, settled)}
    outer = sorted(wheels["front_outer"], key=lambda p: p["contact_angle_deg"])
    assert [p["region"] for p in outer] == ["tread", "flange root"]  # two-point contact
    # on the root arc: above the tread, short of the 70° flank (docs/contact.md §1.3: 47.5°)
    assert 30.0 < outer[1]["contact_angle_deg"] < 65.0
    inner = wheels["front_inner"]
    assert len(inner) == 1 and inner[0]["region"] == "tread"
    attack = angles_of_attack_mrad(inputs, settled)
    # Leading bridge turned outwards of the tangent (flange-leading), a few tens of mrad at most.
    assert -40.0 < attack["front_bridge"] < -5.0


@pytest.mark.slow
def test_solid_axle_reaches_a_steady_curving_state():
    """The solid axle at R = 60 m: the car body yaws towards its state with a time constant of
    about 1 s under the relaxation's damping, so Newton's method converges only after ≈ 6 s
    of relaxation (it used to give up after 1.9 s). The settled state must be steady (the car
    body at rest to 1e-6 rad/s) and balance the centrifugal force."""
    case = _case("vehicle.wheelset=solid")
    inputs = kernel_inputs(case)
    q, v, steady = steady_curving_state(inputs)
    assert steady
    settled = settle_case(case, baseline=False)
    yaw = inputs.model.dof_labels.index("carbody.yaw")
    assert abs(settled.v[yaw]) < 1e-6
    balance = force_balance(inputs, settled)
    assert balance["lateral_contact_force_n"] == pytest.approx(balance["centrifugal_force_n"], rel=0.01)
