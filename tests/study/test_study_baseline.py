"""The no-OOR baseline as a task of its own (issue 14 point 15): it runs once per settled
case, in parallel with the case's units, and the store is the one the unsplit work
functions give (``settle_case`` with its baseline, then ``run_unit``), bit for bit but the
wall times."""

import numpy as np
import pandas as pd
import pytest
from helpers.cli import SCENARIOS
from helpers.studies import FAKE, small_scenario, store_rows

from tramwear_cli.scenario import load_scenario
from tramwear_cli.study.columns import NONDETERMINISTIC_COLUMNS, to_arrow
from tramwear_cli.study.executor import plan_units
from tramwear_cli.study.runner import execute_run
from tramwear_cli.study.store import ResultStore


def _unsplit_rows(module, scenario, keys) -> pd.DataFrame:
    """The rows of ``keys`` as the unsplit work functions make them, in this process."""
    cases = {c.case_id: c.to_dict() for c in scenario.cases()}
    settled = {cid: module.settle_case(case) for cid, case in cases.items()}
    tables = [to_arrow(module.run_unit(cases[k.case_id], settled[k.case_id], k.excited_wheel, [k.order]), k.case_id)
              for k in keys]
    rows = pd.concat([t.to_pandas() for t in tables], ignore_index=True)
    return rows.drop(columns=list(NONDETERMINISTIC_COLUMNS))


@pytest.mark.parametrize("jobs", [1, 2])
def test_the_baseline_runs_once_per_case_and_the_rows_are_those_of_the_unsplit_functions(tmp_path, monkeypatch, jobs):
    import helpers.fake_work as fake

    s = small_scenario(orders="1-4", sweep={"vehicle.flexibility": ["B", "D"]})
    calls = tmp_path / "calls"
    calls.mkdir()
    monkeypatch.setenv("TRAMWEAR_FAKE_LOG_DIR", str(calls))
    store = ResultStore(tmp_path / "s")
    summary = execute_run(s, store, jobs=jobs, work_module=FAKE)
    assert summary.counts == {"ok": 16, "nonlinear": 0, "failed": 0, "pending": 0}
    assert len(list(calls.glob("settle-*"))) == 2 and len(list(calls.glob("baseline-*"))) == 2
    assert len(summary.settle_wall_times_s) == 2
    # the store keeps each case's state with its baseline; a resume runs neither again
    for case in s.cases():
        assert fake.SettledState.load(store.settled_path(case.case_id)).baseline is not None
    assert execute_run(s, store, jobs=jobs, work_module=FAKE, orders=[5]).counts["ok"] == 4
    assert len(list(calls.glob("settle-*"))) == 2 and len(list(calls.glob("baseline-*"))) == 2

    keys = plan_units(s)
    pd.testing.assert_frame_equal(store_rows(store, s), _unsplit_rows(fake, s, keys))


def test_a_failed_baseline_fails_its_cases_units_with_the_reason(tmp_path, monkeypatch):
    monkeypatch.setenv("TRAMWEAR_FAKE_FAIL_BASELINE", "B")
    s = small_scenario(orders="1-2", sweep={"vehicle.flexibility": ["B", "D"]})
    store = ResultStore(tmp_path / "s")
    summary = execute_run(s, store, jobs=2, work_module=FAKE)
    assert summary.counts == {"ok": 4, "nonlinear": 0, "failed": 4, "pending": 0}
    assert {o.reason for o in summary.failed} == {"settling failed: baseline run: loss of contact (synthetic)"}
    failed_case = {o.key.case_id for o in summary.failed}.pop()
    assert not store.settled_path(failed_case).exists()  # settled again on the next run
    assert store.read_manifest()["status"] == "complete_with_failures"


def test_smoke_store_equals_the_unsplit_simulation(tmp_path):
    """scenarios/smoke.yaml with the real simulation on two workers: every unit file (all
    columns but the wall time) and the settled state are those of ``settle_case`` +
    ``run_unit`` called in one process, bit for bit."""
    from tramwear_cli.units import work

    s = load_scenario(SCENARIOS / "smoke.yaml")
    store = ResultStore(tmp_path / "s")
    summary = execute_run(s, store, jobs=2)
    assert summary.counts["ok"] == 3
    keys = plan_units(s)
    split = store.read_units(keys).drop(columns=list(NONDETERMINISTIC_COLUMNS)).reset_index(drop=True)
    unsplit = _unsplit_rows(work, s, keys)
    assert split.columns.tolist() == unsplit.columns.tolist()
    for column in split.columns:  # exact: the lists of floats compared as their reprs
        assert repr(split[column].tolist()) == repr(unsplit[column].tolist()), column

    case = s.cases()[0]
    direct = tmp_path / "direct.npz"
    work.settle_case(case.to_dict()).save(direct)
    with np.load(store.settled_path(case.case_id)) as a, np.load(direct) as b:
        assert sorted(a.files) == sorted(b.files)
        for name in a.files:
            if name != "wall_time_s":
                assert a[name].dtype == b[name].dtype and a[name].tobytes() == b[name].tobytes(), name
