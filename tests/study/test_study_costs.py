"""This machine's record of unit and settle costs (study.costs, issue 25 item 6): every run adds
its medians per solver method; a store that has measured nothing estimates from them, not from
the development machine's constants; the record stays out of the test suite (conftest)."""

import json
from pathlib import Path

import pytest
from helpers.studies import FAKE

from tramwear_cli.scenario import load_scenario
from tramwear_cli.study import costs
from tramwear_cli.study.preview import DEFAULT_SETTLE_S, DEFAULT_UNIT_S, dry_run_lines, measured_costs
from tramwear_cli.study.runner import execute_run
from tramwear_cli.study.store import ResultStore

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def record(tmp_path, monkeypatch):
    path = tmp_path / "state" / "costs.json"
    monkeypatch.setenv(costs.COSTS_ENV, str(path))
    return path


def test_the_record_keeps_per_method_medians_and_gives_their_median(record):
    costs.record_run("time", [1.0, 3.0, 2.0], [4.0])
    costs.record_run("time", [5.0], [])
    costs.record_run("linear", [0.01, 0.03], [6.0])
    assert costs.machine_costs("time") == (pytest.approx(3.5), pytest.approx(4.0), 2, False)   # medians 2 and 5; one settle
    assert costs.machine_costs("linear") == (pytest.approx(0.02), pytest.approx(6.0), 1, False)
    assert costs.machine_costs("other") == (None, None, 0, False)
    for _ in range(costs.MAX_RUNS + 5):
        costs.record_run("time", [1.0], [])
    assert len(json.loads(record.read_text())["time"]) == costs.MAX_RUNS   # the oldest dropped


def test_off_reads_and_writes_nothing_and_a_bad_record_counts_as_empty(tmp_path, monkeypatch, record):
    record.parent.mkdir(parents=True)
    record.write_text("not json")
    assert costs.machine_costs("time") == (None, None, 0, False)
    costs.record_run("time", [2.0], [3.0])   # replaces the unreadable record
    assert costs.machine_costs("time").unit_s == 2.0
    monkeypatch.setenv(costs.COSTS_ENV, "off")
    assert costs.record_path() is None and costs.machine_costs("time") == (None, None, 0, False)
    costs.record_run("time", [9.0], [9.0])
    assert costs.machine_costs("time") == (None, None, 0, False)


def test_the_runs_of_the_current_code_come_first(record):
    """Runs made by another code version (faster or slower units) count only while the current
    code has made none; records written before the version was kept count as another version."""
    costs.record_run("time", [1.2], [4.0])            # a record from before the key
    costs.record_run("time", [1.3], [4.2], "old")
    assert costs.machine_costs("time", "new") == (pytest.approx(1.25), pytest.approx(4.1), 2, False)
    costs.record_run("time", [0.9], [2.9], "new")
    assert costs.machine_costs("time", "new") == (pytest.approx(0.9), pytest.approx(2.9), 1, True)
    assert costs.machine_costs("time") == (pytest.approx(1.2), pytest.approx(4.0), 3, False)   # no version: all


def test_a_run_adds_to_the_record_and_a_new_store_estimates_from_it(tmp_path, record):
    """A store without units of its own: the defaults before any run on this machine, the
    machine's medians after one (and the dry run says where its figures come from); the store
    that has measured its own keeps them."""
    scenario = load_scenario(ROOT / "scenarios" / "smoke.yaml")
    fresh = ResultStore(tmp_path / "new")
    before = measured_costs(fresh)
    assert (before.unit_s, before.settle_s, before.unit_from_machine) == (DEFAULT_UNIT_S, DEFAULT_SETTLE_S, False)

    store = ResultStore(tmp_path / "s")
    summary = execute_run(scenario, store, jobs=1, work_module=FAKE, command=["test"], use_cache=False)
    walls = sorted(o.wall_time_s for o in summary.outcomes)
    machine = costs.machine_costs("time")
    assert machine.runs == 1 and machine.unit_s == pytest.approx(walls[len(walls) // 2])
    assert machine.settle_s == pytest.approx(summary.settle_wall_times_s[0])

    after = measured_costs(fresh)
    assert after.unit_from_machine and after.unit_s == machine.unit_s and after.settle_s == machine.settle_s
    lines = "\n".join(dry_run_lines(scenario, fresh, orders=None, wheels=None, retry_failed=False, fresh=False,
                                    workers=2))
    # the fake work functions' code is not the installed package's
    assert "s per unit (this machine's earlier runs (median of 1, made by another version of tramwear))" in lines
    own = measured_costs(store)
    assert own.measured_units == len(walls) and not own.unit_from_machine
