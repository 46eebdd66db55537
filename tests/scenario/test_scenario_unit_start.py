"""``solver.unit_start`` and ``solver.transient_s: auto``: the wait each start resolves to, and
the case ids (a rest start at the old default wait keeps the id of before the keys)."""

from pathlib import Path

import pytest

from tramwear_cli.scenario import ScenarioError, load_scenario
from tramwear_cli.scenario.schema import LINEAR_START_TRANSIENT_S, REST_START_TRANSIENT_S, SolverModel
from tramwear_cli.simulation.setup import kernel_inputs

R60 = Path(__file__).resolve().parents[2] / "scenarios" / "r60.yaml"


def _case(*overrides):
    return load_scenario(R60, list(overrides)).cases()[0]


def test_auto_transient_resolves_per_start():
    assert SolverModel().unit_start == "linear"
    assert SolverModel().transient_time_s == LINEAR_START_TRANSIENT_S
    assert SolverModel(unit_start="rest").transient_time_s == REST_START_TRANSIENT_S == 0.2
    assert SolverModel(unit_start="rest", transient_s=0.5).transient_time_s == 0.5


def test_kernel_inputs_carry_the_start_and_its_wait():
    linear = kernel_inputs(_case().to_dict())
    rest = kernel_inputs(_case("solver.unit_start=rest").to_dict())
    assert linear.linear_start and linear.transient_s == LINEAR_START_TRANSIENT_S
    assert not rest.linear_start and rest.transient_s == REST_START_TRANSIENT_S


def test_case_ids():
    rest = _case("solver.unit_start=rest")
    assert _case("solver.unit_start=rest", "solver.transient_s=0.2").case_id == rest.case_id
    assert _case().case_id != rest.case_id
    assert _case("solver.transient_s=0.05").case_id == _case().case_id      # auto, written out
    assert _case("solver.transient_s=0.1").case_id != _case().case_id


@pytest.mark.parametrize("value", ["-1", "61", "soon", "true"])
def test_bad_transient_is_one_clear_error(value):
    with pytest.raises(ScenarioError, match="transient_s"):
        _case(f"solver.transient_s={value}")


def test_bad_start_names_the_choices():
    with pytest.raises(ScenarioError, match="linear.*rest|rest.*linear"):
        _case("solver.unit_start=ramp")
