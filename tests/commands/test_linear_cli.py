"""`solver.method: linear` through the CLI (`run` → `etc`), `tramwear frf` and the modes
command's two contact models, on the smoke scenario."""

import json
from pathlib import Path

import numpy as np
import pytest
import pandas as pd
from typer.testing import CliRunner

from tramwear_cli.cli import app
from tramwear_cli.study.columns import UNIT_SCHEMA

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"


def test_linear_run_writes_the_time_domain_rows_and_a_fine_curve(tmp_path):
    runner = CliRunner()
    store = tmp_path / "smoke-linear"
    result = runner.invoke(app, ["run", str(SCENARIO), "--set", "solver.method=linear", "--out", str(store)])
    assert result.exit_code == 0, result.output
    rows = pd.concat([pd.read_parquet(p) for p in sorted((store / "units").rglob("*.parquet"))])
    assert list(rows.columns)[: len(UNIT_SCHEMA.names)] == UNIT_SCHEMA.names
    assert set(rows["method"]) == {"linear"} and set(rows["status"]) == {"ok"}
    result = runner.invoke(app, ["etc", str(store)])
    assert result.exit_code == 0, result.output
    table = pd.read_parquet(store / "etc.parquet")
    assert set(table["method"]) == {"linear"} and np.all(np.isfinite(table["evolution_tendency"]))
    (settled,) = (store / "settled").glob("*.npz")
    with np.load(settled) as d:
        f = d["linear.curve_front_outer_frequency_hz"]
        e = d["linear.curve_front_outer_evolution_tendency"]
        orders = d["linear.curve_front_outer_order"]
    assert np.allclose(np.diff(f), 0.1)
    # the integer-order rows lie on the fine curve
    for order, value in zip(table["order"], table["evolution_tendency"]):
        assert np.interp(order, orders, e) == pytest.approx(value, rel=0.02, abs=1e-3 * np.abs(e).max())


def test_frf_and_modes_commands(tmp_path):
    runner = CliRunner()
    result = runner.invoke(app, ["frf", str(SCENARIO), "--wheel", "front_outer", "--fmin", "40", "--fmax", "60",
                                 "--df", "0.5", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    (table_path,) = tmp_path.glob("*-front_outer.parquet")
    table = pd.read_parquet(table_path)
    assert len(table) == 41 and "front_outer.patch1.normal_force_n_amp" in table.columns
    assert "front_bridge.mode2_amp" in table.columns and table_path.with_suffix(".png").is_file()
    bad = runner.invoke(app, ["frf", str(SCENARIO), "--wheel", "middle"])
    assert bad.exit_code == 2 and "unknown wheel" in bad.output

    result = runner.invoke(app, ["modes", str(SCENARIO), "--json", "--max-hz", "60"])
    assert result.exit_code == 0, result.output
    (case,) = json.loads(result.output)
    labels = [m["label"] for m in case["modes"]]
    assert len(labels) == len(set(labels)) and case["contact_model"] == "linearised"
    assert any("front bridge, 2nd bending" in lab for lab in labels)
    springs = json.loads(runner.invoke(app, ["modes", str(SCENARIO), "--json", "--contact", "springs"]).output)
    labels = [m["label"] for m in springs[0]["modes"]]
    assert len(labels) == len(set(labels)) and springs[0]["contact_model"] == "springs"
