"""The integrator against conservation laws (issue 4 "Conservation").

With damping, gravity and contact removed (the vehicle lifted off the rails), the free
vehicle is a conservative linear system; velocity Verlet must keep its energy
E = ½ vᵀMv + ½ qᵀKq. Gyroscopic forces do no work, so adding them must not change that.
"""

import dataclasses

import numpy as np
import pytest

from tramwear_cli.scenario import load_scenario
from tramwear_cli.simulation import layout as L
from tramwear_cli.simulation.runs import run
from tramwear_cli.simulation.setup import kernel_inputs

ENERGY_TOLERANCE = 1.0e-3
"""Largest relative energy deviation over 0.4 s at dt = 2e-5 s. Velocity Verlet's energy error
is bounded and of order (ω dt)² for the stiffest free mode (rim on rubber, ≈ 200 Hz: 6e-4)."""


def _free_flight_inputs(with_gyroscopic: bool):
    case = load_scenario("scenarios/r60.yaml", overrides=["solver.time_step_s=2e-5"]).cases()[0].to_dict()
    inputs = kernel_inputs(case)
    model = inputs.model
    Minv = np.linalg.inv(model.M)
    C = model.damping_parts["gyroscopic"] if with_gyroscopic else np.zeros_like(model.C)
    structure = inputs.structure.with_matrices(a0=np.zeros(model.n_dof), AC=np.ascontiguousarray(Minv @ C))
    # the lifted vehicle has no contact on purpose
    return dataclasses.replace(inputs, structure=structure, params=inputs.params._replace(loss_time=1.0e9))


def _lifted_state(model, rng):
    q = np.zeros(model.n_dof)
    for label in ("carbody.z", "frame.z", "front_bridge.z", "rear_bridge.z"):
        q[model.dof_index(label)] = 0.05  # rigid lift: no strain, wheels 50 mm above the rails
    bounded = np.array(["spin" not in label for label in model.dof_labels])
    q[bounded] += 1.0e-4 * rng.standard_normal(bounded.sum())
    v = 1.0e-2 * rng.standard_normal(model.n_dof)
    return q, v


def _energy(model, q, v):
    return 0.5 * v @ model.M @ v + 0.5 * q @ model.K @ q


@pytest.mark.parametrize("with_gyroscopic", [False, True], ids=["plain", "gyroscopic"])
def test_free_vehicle_keeps_its_energy(with_gyroscopic):
    inputs = _free_flight_inputs(with_gyroscopic)
    model = inputs.model
    q, v = _lifted_state(model, np.random.default_rng(7))
    e0 = _energy(model, q, v)
    deviations = []
    for _ in range(4):
        out = run(inputs, q, v, 5000)
        assert out.ok, out.reason
        assert (out.n_patches == 0).all()
        q, v = out.q, out.v
        deviations.append(abs(_energy(model, q, v) - e0) / e0)
    assert max(deviations) < ENERGY_TOLERANCE
