"""The track-geometry and elastic-constant keys (issue 24): gauge and its measuring depth,
rail inclination, flange-back distance, E and ν. At their defaults the case ids and the
kernel's inputs are those of before the keys existed; set, they enter the id and act."""

import math
from pathlib import Path

import numpy as np
import pytest

from tramwear_cli.materials import STEEL_CONTACT_MODULUS_PA, STEEL_POISSON, STEEL_SHEAR_MODULUS_PA
from tramwear_cli.profiles.geometry import BACK_TO_BACK_M, GAUGE_MEASURING_DEPTH_M, TRACK_GAUGE_M
from tramwear_cli.scenario import ScenarioError, load_scenario, scenario_from_dict
from tramwear_cli.scenario.schema import CaseModel

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
R60_ID = "e04442867b6c"
"""The r60 case id computed by the code of before these keys (commit 0842311), whose integrator
is today's ``solver.contact_damping: explicit`` with the automatic step's cap of then,
``solver.auto_time_step_max_s: 8e-5``, and whose runs started at rest and recorded two
revolutions, ``solver.unit_start: rest``, ``solver.revolutions: 2``, and evaluated the wear of
every wheel, ``solver.wear_wheels: all`` (``BEFORE``)."""
BEFORE = ["solver.contact_damping=explicit", "solver.auto_time_step_max_s=8e-5", "solver.unit_start=rest",
          "solver.revolutions=2", "solver.wear_wheels=all"]

DEFAULTS = {"track.gauge_mm": 1435, "track.gauge_measuring_depth_mm": 10, "track.inclination": 0,
            "vehicle.flange_back_mm": 1380, "contact.young_modulus_gpa": 210, "contact.poisson_ratio": 0.3}
OTHER = {"track.gauge_mm": 1437, "track.gauge_measuring_depth_mm": 14, "track.inclination": "'1:40'",
         "vehicle.flange_back_mm": 1382, "contact.young_modulus_gpa": 205, "contact.poisson_ratio": 0.28}


def test_defaults_are_the_constants_of_before():
    c = CaseModel()
    assert c.track.gauge_mm / 1e3 == TRACK_GAUGE_M and c.track.gauge_measuring_depth_mm / 1e3 == GAUGE_MEASURING_DEPTH_M
    assert c.vehicle.flange_back_mm / 1e3 == BACK_TO_BACK_M and c.track.inclination == 0.0
    assert c.contact.young_modulus_gpa == 210.0 and c.contact.poisson_ratio == STEEL_POISSON


def test_case_ids_unchanged_at_the_defaults_and_changed_when_set():
    (r60,) = load_scenario(SCENARIOS / "r60.yaml", BEFORE).cases()
    assert r60.case_id == R60_ID
    explicit = load_scenario(SCENARIOS / "r60.yaml", BEFORE + [f"{k}={v}" for k, v in DEFAULTS.items()]).cases()[0]
    assert explicit.case_id == R60_ID
    ids = {load_scenario(SCENARIOS / "r60.yaml", BEFORE + [f"{k}={v}"]).cases()[0].case_id for k, v in OTHER.items()}
    assert len(ids) == len(OTHER) and R60_ID not in ids


def test_kernel_inputs_at_the_defaults_take_the_profiles_and_constants_as_before():
    from tramwear_cli.contact.tables import contact_tables
    from tramwear_cli.profiles import load_rail_profile, load_wheel_profile
    from tramwear_cli.simulation.setup import WHEEL_SEARCH_STEP_M, elastic_constants, kernel_inputs

    (case,) = load_scenario(SCENARIOS / "r60.yaml").cases()
    inputs = kernel_inputs(case.to_dict())
    before = contact_tables(load_wheel_profile("baseline", ds=WHEEL_SEARCH_STEP_M), load_rail_profile("ri60n"),
                            r0=inputs.model.r0)
    for a, b in zip(inputs.tables, before):
        assert np.array_equal(a, b)
    p = inputs.params
    assert (p.shear_modulus, p.poisson, p.e_star) == (STEEL_SHEAR_MODULUS_PA, STEEL_POISSON, STEEL_CONTACT_MODULUS_PA)
    g, nu, e_star = elastic_constants(CaseModel.model_validate({"contact": {"young_modulus_gpa": 100,
                                                                            "poisson_ratio": 0.25}}).contact)
    assert (g, nu, e_star) == pytest.approx((100e9 / 2.5, 0.25, 100e9 / (2 * (1 - 0.0625))))


def test_set_keys_act_on_the_contact():
    """A wider gauge opens the flangeway, a wider flange-back closes it (the centred wheel's
    touch does not move; the rail moves in the pair's frame); E changes the Hertz patch."""
    from tramwear_cli.simulation.setup import kernel_inputs

    def rail_s0(overrides):
        (case,) = load_scenario(SCENARIOS / "r60.yaml", overrides).cases()
        return kernel_inputs(case.to_dict()).tables.r_s0

    base = rail_s0([])
    assert rail_s0(["track.gauge_mm=1439"]) - base == pytest.approx(0.002, abs=1e-12)
    assert rail_s0(["vehicle.flange_back_mm=1384"]) - base == pytest.approx(-0.002, abs=1e-12)
    assert rail_s0(["track.gauge_measuring_depth_mm=14"]) != base   # the 75° flank: deeper is nearer the centre


@pytest.mark.parametrize("value, message", [
    ("100", "write '1:40' in quotes"), ("'1:0'", "ratio like"), ("0.2", "between 0"), ("x", "ratio like")])
def test_inclination_errors(value, message):
    with pytest.raises(ScenarioError, match=message):
        load_scenario(SCENARIOS / "r60.yaml", [f"track.inclination={value}"])


def test_ratio_and_number_forms_agree():
    a = scenario_from_dict({"name": "x", "base": {"track": {"inclination": "1:40"}}}, source="f.yaml").cases()[0]
    b = scenario_from_dict({"name": "x", "base": {"track": {"inclination": 0.025}}}, source="f.yaml").cases()[0]
    assert a.case_id == b.case_id and a.to_dict()["track"]["inclination"] == 0.025


@pytest.mark.parametrize("key, value", [("track.gauge_mm", 1200), ("vehicle.flange_back_mm", 1500),
                                        ("contact.poisson_ratio", 0.5), ("contact.young_modulus_gpa", 0)])
def test_out_of_range_values_name_the_key(key, value):
    with pytest.raises(ScenarioError, match=key.split(".")[1]):
        load_scenario(SCENARIOS / "r60.yaml", [f"{key}={value}"])


def test_elastic_constants_reach_the_spring_contact_of_the_modes():
    """Hertz: the approach δ ∝ E*^(-2/3), so the linearised normal spring 1.5 N/δ ∝ E^(2/3) at
    the same ν; at the default E the springs of before (the steel constants)."""
    from tramwear_cli.simulation.vehicle_case import case_modes
    from tramwear_cli.vehicle.modes import default_contact_stiffness

    def springs(overrides):
        (case,) = load_scenario(SCENARIOS / "r60.yaml", overrides).cases()
        return case_modes(CaseModel.from_resolved(case.to_dict())).contact

    base, soft = springs([]), springs(["contact.young_modulus_gpa=180"])
    assert base == default_contact_stiffness(case_modes(CaseModel()).model)
    assert soft.vertical / base.vertical == pytest.approx((180 / 210) ** (2 / 3), rel=1e-6)
    assert soft.a / base.a == pytest.approx((210 / 180) ** (1 / 3), rel=1e-6)
