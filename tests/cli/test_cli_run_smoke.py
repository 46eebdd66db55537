"""End-to-end smoke run with the real simulation: `tramwear run scenarios/smoke.yaml` on two
workers, then `tramwear etc`; checks the store, the Parquet columns and the figure (issue 2).

The numbers of smoke.yaml are not converged; this checks the chain, plus the physical
identities the chain itself must keep (ETC definition, f = vθ/(2πr), λ = 2πr/θ)."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from tramwear_cli.cli import app
from tramwear_cli.study.columns import UNIT_SCHEMA

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "smoke.yaml"

def test_smoke_run_and_etc(tmp_path):
    runner = CliRunner()
    store = tmp_path / "smoke"
    result = runner.invoke(app, ["run", str(SCENARIO), "--out", str(store), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    assert "3 units: 3 ok, 0 failed, 0 pending" in result.output

    manifest = json.loads((store / "manifest.json").read_text())
    assert manifest["status"] == "complete" and manifest["jobs"] == 2
    units = sorted((store / "units").rglob("*.parquet"))
    assert len(units) == 3
    rows = pd.concat([pd.read_parquet(p) for p in units])
    assert list(rows.columns)[: len(UNIT_SCHEMA.names)] == UNIT_SCHEMA.names
    assert len(rows) == 3 * 4 and set(rows["status"]) == {"ok"}
    assert all(len(w) == n for w, n in zip(rows["wear_m"], rows["n_bins"]))

    result = runner.invoke(app, ["etc", str(store)])
    assert result.exit_code == 0, result.output
    table = pd.read_parquet(store / "etc.parquet")
    for column in ("scenario", "case_id", "wheel", "order", "frequency_hz", "speed_mps", "rolling_radius_m",
                   "wear_amplitude_m", "amplitude_ratio", "phase_deg", "evolution_tendency", "etc_normalized"):
        assert column in table.columns
    assert list(table["order"]) == [3, 12, 25] and set(table["wheel"]) == {"front_outer"}
    assert np.all(np.isfinite(table["evolution_tendency"]))
    # E = −|Ŵ/Â| cos φ (docs/design.md §2 step 4)
    phi = np.radians(table["phase_deg"])
    assert table["evolution_tendency"].to_numpy() == pytest.approx(-(table["amplitude_ratio"] * np.cos(phi)).to_numpy())
    # f = v θ / (2π r), λ = 2π r / θ (docs/references.md §6.1); 22.5 km/h at R = 60 m
    r, v, order = table["rolling_radius_m"], table["speed_mps"], table["order"]
    assert table["frequency_hz"].to_numpy() == pytest.approx((v * order / (2 * np.pi * r)).to_numpy())
    assert table["wavelength_m"].to_numpy() == pytest.approx((2 * np.pi * r / order).to_numpy())
    assert v.iloc[0] * 3.6 == pytest.approx(22.5, abs=0.05)
    assert table["etc_normalized"].abs().max() == pytest.approx(1.0)
    assert (store / "figures" / "smoke_etc.png").stat().st_size > 10_000
