"""The ``tramwear modes`` command and its core function."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tramwear_cli.cli import app
from tramwear_cli.commands.model_cmds import modes_result
from tramwear_cli.scenario.schema import CaseModel

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _case(flexibility="D", radius=60.0, speed_kmh=22.5, factor=1.0):
    return CaseModel(vehicle={"flexibility": flexibility, "wheelset": "irw", "axle_stiffness_factor": factor},
                     track={"curve_radius_m": radius, "cant_mm": 0.0}, operation={"speed_kmh": speed_kmh})


def test_case_modes_core_function():
    result = modes_result(_case("D"), "test", {"vehicle.flexibility": "D"})
    assert result["case_id"] == "test" and result["parameters"] == {"vehicle.flexibility": "D"}
    freqs = [m["frequency_hz"] for m in result["modes"]]
    assert freqs == sorted(freqs) and all(isinstance(m["label"], str) for m in result["modes"])
    bridge = [b["frequency_hz"] for b in result["axle_bridge_modes"]]
    assert bridge == pytest.approx([21.0, 50.0], abs=0.01)
    assert modes_result(_case("B"))["axle_bridge_modes"] == []
    straight = modes_result(_case("A", radius=None, speed_kmh=28.8))
    assert straight["curve_radius_m"] is None
    quarter = modes_result(_case("C", factor=0.25))
    assert [b["frequency_hz"] for b in quarter["axle_bridge_modes"]] == pytest.approx([10.5, 25.0], abs=0.01)


def test_modes_command_json():
    res = CliRunner().invoke(app, ["modes", str(SCENARIOS / "smoke.yaml"), "--json", "--max-hz", "150"])
    assert res.exit_code == 0, res.output
    cases = json.loads(res.output)
    assert isinstance(cases, list) and len(cases) == 1
    case = cases[0]
    assert {"case_id", "parameters", "modes"} <= set(case)
    assert all({"frequency_hz", "label"} <= set(m) for m in case["modes"])
    assert max(m["frequency_hz"] for m in case["modes"]) <= 150.0


def test_modes_command_text_and_errors(tmp_path):
    res = CliRunner().invoke(app, ["modes", str(SCENARIOS / "smoke.yaml"), "--max-hz", "5", "--contact", "springs"])
    assert res.exit_code == 0 and "carbody, vertical" in res.output and "axle bridge component mode" in res.output
    assert "linear springs at the static wheel load" in res.output
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbase:\n  vehicle: {flexibility: Q}\n")
    res = CliRunner().invoke(app, ["modes", str(bad)])
    assert res.exit_code == 2
