"""``tramwear run --dry-run``'s estimate (study.preview): its arithmetic and what it reads."""

from __future__ import annotations

from pathlib import Path

import pytest

from tramwear_cli.scenario import load_scenario
from tramwear_cli.study.preview import (DEFAULT_SETTLE_S, DEFAULT_UNIT_S, START_UP_S, Costs, _duration,
                                        dry_run_lines, estimate_wall_s, measured_costs)
from tramwear_cli.study.store import ResultStore

ROOT = Path(__file__).resolve().parents[2]


def test_the_estimate_spreads_settling_and_units_over_the_workers():
    costs = Costs(unit_s=2.0, settle_s=5.0, measured_units=0, measured_settles=0)
    # 12 units of one case on 2 workers: start-up, one settling, 6 units a worker
    assert estimate_wall_s(12, 1, 2, costs) == pytest.approx(START_UP_S + 5.0 + 6 * 2.0)
    # an odd count rounds up (the last worker's extra unit), on one worker all is serial
    assert estimate_wall_s(13, 3, 2, costs) == pytest.approx(START_UP_S + 2 * 5.0 + 7 * 2.0)
    assert estimate_wall_s(13, 3, 1, costs) == pytest.approx(START_UP_S + 3 * 5.0 + 13 * 2.0)
    assert estimate_wall_s(0, 0, 2, costs) == 0.0


def test_a_store_without_measurements_uses_the_defaults(tmp_path):
    costs = measured_costs(ResultStore(tmp_path / "empty"))
    assert (costs.unit_s, costs.settle_s, costs.measured_units) == (DEFAULT_UNIT_S, DEFAULT_SETTLE_S, 0)


def test_dry_run_names_what_it_would_do_and_runs_nothing(tmp_path):
    scenario = load_scenario(ROOT / "scenarios" / "smoke.yaml")
    store = ResultStore(tmp_path / "smoke")
    lines = dry_run_lines(scenario, store, orders=None, wheels=None, retry_failed=False, fresh=False, workers=2)
    n_units = len(scenario.cases()) * len(scenario.cases()[0].orders) * len(scenario.cases()[0].wheels)
    assert f"to run: {n_units} units" in "\n".join(lines)
    expected = estimate_wall_s(n_units, len(scenario.cases()), 2, Costs(DEFAULT_UNIT_S, DEFAULT_SETTLE_S, 0, 0))
    assert any(line.startswith(f"estimated wall time: {_duration(expected)} on 2 worker(s)") for line in lines)
    assert lines[-1] == "nothing was run (--dry-run)"
    assert not store.root.exists()
