"""The one door from a case to the simulation (``simulation.setup.kernel_inputs``)."""

import math
import pickle

from tramwear_cli.scenario import load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.setup import kernel_inputs
from tramwear_cli.simulation.vehicle_case import model_from_case


def test_resolved_dict_and_model_give_the_same_inputs():
    case = load_scenario("scenarios/smoke.yaml").cases()[0]
    model = CaseModel.from_resolved(case.to_dict())
    assert pickle.loads(pickle.dumps(model)) == model  # crosses process boundaries
    assert kernel_inputs(case.to_dict()) is kernel_inputs(model)  # cached on the model's sections
    assert model.speed_mps == case.speed_mps


def test_excitation_does_not_enter_the_inputs():
    model = CaseModel.from_resolved(load_scenario("scenarios/smoke.yaml").cases()[0].to_dict())
    other = model.model_copy(update={"excitation": model.excitation.model_copy(update={"amplitude_m": 2e-6})})
    assert kernel_inputs(other) is kernel_inputs(model)


def test_vehicle_model_reads_the_schema_values():
    """Defaults come from the schema only; cant h over the contact spacing 2 L_c: sin = h/(2 L_c)."""
    model = model_from_case(CaseModel(track={"cant_mm": 50.0}))
    assert model.flexibility == "D" and model.wheelset == "irw" and model.axle_stiffness_factor == 1.0
    assert model.curve_radius_m == 60.0
    assert math.sin(model.cant_rad) == 0.05 / (2 * model.half_contact_spacing)
