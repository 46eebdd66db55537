"""Wear-map files: Jendel's map as a file equals the built-in map; linear maps interpolate;
errors name file and line; the scenario key reads and checks the file."""

import dataclasses

import numpy as np
import pytest

from tramwear_cli.scenario import ScenarioError, scenario_from_dict
from tramwear_cli.scenario.schema import CaseModel
from tramwear_cli.simulation.setup import simulation_wear_map
from tramwear_cli.wear.coefficient import wear_coefficient
from tramwear_cli.wear.map_file import WearMapFileError, read_wear_map_file
from tramwear_cli.wear.wear_map import DEFAULT_HARDNESS_PA as H
from tramwear_cli.wear.wear_map import DEFAULT_WEAR_MAP

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]
JENDEL_FILE = ROOT / "examples" / "wear_maps" / "jendel_steps.txt"
CONTINUOUS_FILE = ROOT / "examples" / "wear_maps" / "jendel_continuous.txt"
P = np.linspace(0.0, 1.2, 121)[:, None] * H
V = np.linspace(0.0, 1.5, 151)[None, :]


@pytest.mark.parametrize("ramp_v, ramp_p", [(0.0, 0.0), (0.1, 0.1), (0.3, 0.05)])
def test_jendel_file_equals_the_built_in_map(ramp_v, ramp_p):
    table = read_wear_map_file(JENDEL_FILE, velocity_smoothing_mps=ramp_v, pressure_smoothing_ratio=ramp_p)
    built_in = dataclasses.replace(DEFAULT_WEAR_MAP, velocity_smoothing_mps=ramp_v, pressure_smoothing_ratio=ramp_p)
    a, b = wear_coefficient(P, V, wear_map=table), wear_coefficient(P, V, wear_map=built_in)
    assert np.max(np.abs(a - b) / b) < 1e-13


def test_boundary_points_belong_to_the_lower_region():
    table = read_wear_map_file(JENDEL_FILE)
    assert wear_coefficient(0.5 * H, [0.2, 0.2 + 1e-12, 0.7, 0.7 + 1e-12], wear_map=table).tolist() == \
        pytest.approx([3e-4, 35e-4, 35e-4, 3e-4])
    assert wear_coefficient([0.8 * H, 0.8 * H * (1 + 1e-12)], 0.1, wear_map=table).tolist() == pytest.approx([3e-4, 350e-4])


def test_linear_map_interpolates_between_nodes_and_is_constant_beyond():
    table = read_wear_map_file(CONTINUOUS_FILE)
    k = wear_coefficient(0.3 * H, [0.0, 0.1, 0.275, 0.45, 0.825, 1.2, 5.0], wear_map=table)
    assert k.tolist() == pytest.approx([3e-4, 3e-4, 19e-4, 35e-4, 19e-4, 3e-4, 3e-4], rel=1e-12)
    assert wear_coefficient(0.8 * H, 0.45, wear_map=table) == pytest.approx(0.5 * (35e-4 + 350e-4), rel=1e-12)


@pytest.mark.parametrize("body, message", [
    ("velocity_mps: 0 1\n0 1 1\n", "missing the 'interpolation:' line"),
    ("interpolation: cubic\nvelocity_mps: 0 1\n0 1 1\n", "1: interpolation 'cubic' is not allowed; allowed: steps, linear"),
    ("interpolation: steps\n0 1 1\n", "2: a table row before the 'velocity_mps:' axis line"),
    ("interpolation: steps\nvelocity_mps: 0.1 1\n0 1 1\n", "2: velocity_mps must start at 0 m/s"),
    ("interpolation: steps\nvelocity_mps: 0 1 1\n0 1 1 1\n", "2: velocity_mps must increase (1 then 1 m/s)"),
    ("interpolation: steps\nvelocity_mps: 0 1\n0 1\n", "3: 1 coefficients for 2 velocities"),
    ("interpolation: steps\nvelocity_mps: 0 1\n0 1 -1\n", "3: wear coefficient -1 must be >= 0"),
    ("interpolation: steps\nvelocity_mps: 0 1\n0 1 nan\n", "3: NaN or infinite value"),
    ("interpolation: steps\nvelocity_mps: 0 1\n0.1 1 1\n", "3: the first row must be at p/H = 0"),
    ("interpolation: steps\nvelocity_mps: 0 1\n0 1 1\n0.8 1 1\n0.5 1 1\n", "5: p/H must increase"),
    ("interpolation: steps\nhardness: 3\n", "2: unknown directive 'hardness'"),
    ("interpolation: steps\nscale: -1\nvelocity_mps: 0 1\n0 1 1\n", "2: scale -1 must be > 0"),
])
def test_bad_files_name_file_and_line(tmp_path, body, message):
    path = tmp_path / "map.txt"
    path.write_text(body)
    with pytest.raises(WearMapFileError) as info:
        read_wear_map_file(path)
    assert str(info.value).startswith(str(path)) and message in str(info.value)


def scenario(tmp_path, contact, every_step=False):
    # every_step: the wear of every wheel evaluated every step at the fixed explicit step of
    # 4e-5 s from rest, the rules of before
    base = {"contact": contact} | ({"solver": {"wear_sample_mm": 0, "time_step_s": 4.0e-5,
                                               "contact_damping": "explicit", "unit_start": "rest",
                                               "revolutions": 2, "wear_wheels": "all"}}
                                   if every_step else {})
    return scenario_from_dict({"name": "m", "base": base}, source="m.yaml", base_dir=tmp_path)


def test_scenario_key_resolves_the_file_relative_to_the_scenario(tmp_path):
    (tmp_path / "map.txt").write_text(JENDEL_FILE.read_text())
    default = scenario(tmp_path, {}).cases()[0]
    case = scenario(tmp_path, {"wear_map": "map.txt", "wear_map_velocity_ramp_mps": 0.05}).cases()[0]
    assert case.to_dict()["contact"]["wear_map"] == str((tmp_path / "map.txt").resolve())
    assert case.case_id != default.case_id
    wear_map = simulation_wear_map(CaseModel.from_resolved(case.to_dict()).contact)
    assert wear_map.velocity_smoothing_mps == 0.05 and wear_map.pressure_smoothing_ratio == 0.1
    built_in = simulation_wear_map(CaseModel.from_resolved(default.to_dict()).contact)
    assert built_in.as_array().tolist() == dataclasses.replace(
        DEFAULT_WEAR_MAP, velocity_smoothing_mps=0.1, pressure_smoothing_ratio=0.1).as_array().tolist()


def test_default_wear_map_keys_keep_the_case_id(tmp_path):
    # stores written before the wear-map keys existed keep their case ids; the id is that of
    # the r60 baseline with the 24x12 default FASTSIM grid (12x6 gave 60674b1d0ffd: results of
    # another grid are another case and are not resumed into this one) and the wear evaluated
    # every step at 4e-5 s (solver.wear_sample_mm: 0, solver.time_step_s: 4e-5, solver.contact_damping:
    # explicit, as then; the 1 mm default, the automatic step and the implicit contact are other cases)
    explicit = scenario(tmp_path, {"wear_map": "jendel", "wear_map_velocity_ramp_mps": 0.1,
                                   "wear_map_pressure_ramp": 0.1}, every_step=True).cases()[0]
    assert explicit.case_id == scenario(tmp_path, {}, every_step=True).cases()[0].case_id == "3ceae360ac4f"
    assert scenario(tmp_path, {}).cases()[0].case_id != "3ceae360ac4f"


def test_scenario_errors_name_the_key_and_the_file_line(tmp_path):
    with pytest.raises(ScenarioError, match=r"m.yaml: base.contact.wear_map: 'nope.txt' is neither a built-in wear "
                                            r"map \(jendel\) nor an existing wear-map file"):
        scenario(tmp_path, {"wear_map": "nope.txt"})
    (tmp_path / "bad.txt").write_text("interpolation: steps\nvelocity_mps: 0 1\n0 1\n")
    with pytest.raises(ScenarioError, match=r"base.contact.wear_map: .*bad.txt:3: 1 coefficients for 2 velocities"):
        scenario(tmp_path, {"wear_map": "bad.txt"})
    with pytest.raises(ScenarioError, match="wear_map_velocity_ramp_mps"):
        scenario(tmp_path, {"wear_map_velocity_ramp_mps": -0.1})
