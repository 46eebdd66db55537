"""Scenarios: typed, validated YAML files expanded into fully resolved, hashed cases.

    from tramwear_cli.scenario import load_scenario, ScenarioError
    scenario = load_scenario("scenarios/r60.yaml", overrides=["vehicle.axle_stiffness_factor=1.5"])
    for case in scenario.cases():
        case.case_id, case.parameters, case.to_dict()
"""

from tramwear_cli.scenario.cases import Case, Scenario
from tramwear_cli.scenario.errors import ScenarioError
from tramwear_cli.scenario.loader import load_scenario, scenario_from_dict
from tramwear_cli.scenario.orders import format_orders, parse_orders
from tramwear_cli.scenario.schema import LEAF_KEYS, CaseModel
from tramwear_cli.scenario.values import (
    FLEXIBILITIES,
    FRICTION_VARIANTS,
    RAIL_PROFILES,
    WHEELS,
    WHEEL_PROFILES,
    WHEELSETS,
)

__all__ = [
    "Case",
    "CaseModel",
    "FLEXIBILITIES",
    "FRICTION_VARIANTS",
    "LEAF_KEYS",
    "RAIL_PROFILES",
    "Scenario",
    "ScenarioError",
    "WHEELS",
    "WHEEL_PROFILES",
    "WHEELSETS",
    "format_orders",
    "load_scenario",
    "parse_orders",
    "scenario_from_dict",
]
