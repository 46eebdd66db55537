"""``solver.wear_wheels``: a unit evaluates the wear of the wheels its ETC takes. The wear does
not act on the dynamics, so leaving the other wheels' wear out changes no bit of the
evaluated wheels' rows nor of any wheel's contact statistics; the other wheels carry NaN."""

from pathlib import Path

import numpy as np
import pytest

from tramwear_cli.scenario import load_scenario
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.units.recipes import unit_wear_wheels
from tramwear_cli.units.work import run_unit, settle_case
from tramwear_cli.wheels import WHEELS, wheelset_partner

SMOKE = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"


def _case(*sets):
    return load_scenario(SMOKE, ["excitation.orders=[12]", *sets]).cases()[0]


def test_the_excited_wheel_and_on_a_solid_axle_its_partner():
    irw = CaseModel.from_resolved(_case().to_dict())
    solid = CaseModel.from_resolved(_case("vehicle.wheelset=solid").to_dict())
    every = CaseModel.from_resolved(_case("solver.wear_wheels=all").to_dict())
    assert irw.solver.wear_wheels == "excited"
    assert unit_wear_wheels(irw, "front_inner").tolist() == [False, True, False, False]
    assert unit_wear_wheels(solid, "rear_outer").tolist() == [False, False, True, True]
    assert unit_wear_wheels(every, "front_outer").tolist() == [True] * 4
    assert [wheelset_partner(w) for w in WHEELS] == ["front_inner", "front_outer", "rear_inner", "rear_outer"]


def test_case_id_names_the_choice_only_for_the_time_domain():
    assert _case().case_id != _case("solver.wear_wheels=all").case_id
    linear = ["solver.method=linear"]
    assert _case(*linear).case_id == _case(*linear, "solver.wear_wheels=all").case_id


@pytest.mark.slow
def test_leaving_out_the_other_wheels_changes_no_bit_of_the_rest():
    every = _case("solver.wear_wheels=all").to_dict()
    excited = _case().to_dict()
    settled = settle_case(every)   # the settling does not depend on the key
    all_rows = run_unit(every, settled, "front_outer", [12])
    rows = run_unit(excited, settled, "front_outer", [12])
    assert list(rows["wheel"]) == list(all_rows["wheel"]) == list(WHEELS)
    assert (rows["status"] == "ok").all()
    for (_, got), (_, want) in zip(rows.iterrows(), all_rows.iterrows()):
        wear = np.asarray(got["wear_m"])
        if got["wheel"] == "front_outer":
            assert np.array_equal(wear, np.asarray(want["wear_m"]))
        else:
            assert np.isnan(wear).all() and np.isfinite(np.asarray(want["wear_m"])).all()
        for column in ("normal_force_mean_n", "normal_force_min_n", "creepage_y_mean", "patches_mean"):
            assert got[column] == want[column]
