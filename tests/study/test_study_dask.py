"""The Dask executor (issue 15) on a LocalCluster: same store as the local executor, a dying
worker is retried or its unit recorded as failed, and the errors without the extra or a
scheduler (Ctrl-C: tests/cli/test_cli_run.py, parametrized over both executors).

Skipped when the [dask] extra (dask, distributed) is not installed, except the test of the
message that asks for it."""

import importlib.util

import pandas as pd
from helpers.cli import SCENARIOS, invoke, needs_dask
from helpers.studies import FAKE, small_scenario, store_rows

import tramwear_cli.study.executor as executor
from tramwear_cli.study.columns import NONDETERMINISTIC_COLUMNS
from tramwear_cli.study.runner import execute_run
from tramwear_cli.study.store import ResultStore

SMOKE = SCENARIOS / "smoke.yaml"


def test_without_the_extra_dask_is_a_user_error_naming_the_install(tmp_path, monkeypatch):
    monkeypatch.setattr(executor, "DEFAULT_WORK_MODULE", FAKE)
    real = importlib.util.find_spec
    # both hidden: the message must not depend on whether this environment has the extra
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name in ("dask", "distributed") else real(name, *a))
    result = invoke("run", SMOKE, "--out", tmp_path / "s", "--executor", "dask")
    assert result.exit_code == 2
    assert result.output.strip() == ('error: --executor dask needs the optional packages dask and distributed '
                                     '(dask, distributed not installed); install them with: pip install -e ".[dask]"')
    assert not (tmp_path / "s").exists()
    result = invoke("run", SMOKE, "--out", tmp_path / "s", "--scheduler", "tcp://127.0.0.1:8786")
    assert result.exit_code == 2 and "--scheduler tcp://127.0.0.1:8786: only used with --executor dask" in result.output


@needs_dask
def test_dask_store_equals_the_local_store_and_the_manifest_names_the_executor(tmp_path, monkeypatch):
    s = small_scenario(orders="1-4", sweep={"vehicle.flexibility": ["B", "D"]})
    local, dask = ResultStore(tmp_path / "local"), ResultStore(tmp_path / "dask")
    execute_run(s, local, jobs=1, work_module=FAKE)
    calls = tmp_path / "calls"
    calls.mkdir()
    monkeypatch.setenv("TRAMWEAR_FAKE_LOG_DIR", str(calls))
    summary = execute_run(s, dask, jobs=2, work_module=FAKE, executor="dask")
    assert summary.counts == {"ok": 16, "nonlinear": 0, "failed": 0, "pending": 0}
    assert len(list(calls.glob("warm-*"))) == 2  # the kernels are loaded once per worker
    assert len(list(calls.glob("settle-*"))) == 2  # each case settled once
    pd.testing.assert_frame_equal(store_rows(local, s), store_rows(dask, s))
    m = dask.read_manifest()
    assert m["executor"] == "dask" and m["scheduler"].startswith("LocalCluster tcp://127.0.0.1:")
    assert m["runs"][-1]["executor"] == "dask" and len(m["runs"][-1]["settle_wall_times_s"]) == 2
    assert sorted(p.name for p in dask.settled_dir.iterdir()) == sorted(f"{c.case_id}.npz" for c in s.cases())
    # resume and --retry-failed behave as locally
    assert execute_run(s, dask, jobs=2, work_module=FAKE, executor="dask").outcomes == []


@needs_dask
def test_a_worker_dying_once_is_retried_by_the_scheduler(tmp_path, monkeypatch):
    monkeypatch.setenv("TRAMWEAR_FAKE_CRASH_ORDER", "3")
    monkeypatch.setenv("TRAMWEAR_FAKE_CRASH_ONCE_DIR", str(tmp_path))
    s = small_scenario(orders="1-5")
    store = ResultStore(tmp_path / "s")
    summary = execute_run(s, store, jobs=2, work_module=FAKE, executor="dask")
    assert (tmp_path / "crashed-3").is_file()  # a worker did die in the middle of the run
    assert summary.counts == {"ok": 10, "nonlinear": 0, "failed": 0, "pending": 0}
    assert store.read_manifest()["status"] == "complete"
    _assert_complete_files_only(store)


@needs_dask
def test_a_unit_that_kills_every_worker_is_recorded_as_failed(tmp_path, monkeypatch):
    monkeypatch.setenv("TRAMWEAR_FAKE_CRASH_ORDER", "2")
    s = small_scenario(orders="1-3", excitation={"orders": "1-3", "wheels": ["front_outer"]})
    store = ResultStore(tmp_path / "s")
    summary = execute_run(s, store, jobs=2, work_module=FAKE, executor="dask")
    assert summary.counts["pending"] == 0 and summary.counts["failed"] >= 1
    # the scheduler also counts a death against a task queued on the same worker, so a
    # neighbour of the culprit may fail with it; each failure says why
    failed = {o.key.order: o.reason for o in summary.failed}
    assert 2 in failed
    assert all(r.startswith("run_unit: the worker running it died repeatedly (dask KilledWorker") for r in failed.values())
    rows = pd.read_parquet(store.unit_path(next(o.key for o in summary.failed if o.key.order == 2)))
    assert set(rows["status"]) == {"failed"} and rows["reason"].iloc[0] == failed[2]
    assert store.read_manifest()["status"] == "complete_with_failures"
    _assert_complete_files_only(store)
    monkeypatch.delenv("TRAMWEAR_FAKE_CRASH_ORDER")
    again = execute_run(s, store, jobs=2, work_module=FAKE, executor="dask", retry_failed=True)
    assert again.counts == {"ok": 3, "nonlinear": 0, "failed": 0, "pending": 0}


@needs_dask
def test_an_unreachable_scheduler_is_a_user_error(tmp_path, monkeypatch):
    import tramwear_cli.study.backends.dask as dask_backend

    monkeypatch.setattr(executor, "DEFAULT_WORK_MODULE", FAKE)
    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT_S", 1)
    result = invoke("run", SMOKE, "--out", tmp_path / "s", "--executor", "dask", "--scheduler", "tcp://127.0.0.1:9")
    assert result.exit_code == 2
    assert "error: --scheduler tcp://127.0.0.1:9: cannot connect to a Dask scheduler there" in result.output


@needs_dask
def test_smoke_unit_files_identical_between_executors(tmp_path):
    """`tramwear run scenarios/smoke.yaml` with the real simulation: --executor dask gives the
    same unit files as --executor local, every column but the wall time."""
    for name, args in (("local", ["--jobs", "1"]), ("dask", ["--executor", "dask", "--jobs", "2"])):
        result = invoke("run", SMOKE, "--out", tmp_path / name, *args)
        assert result.exit_code == 0, result.output
        assert "3 units: 3 ok, 0 failed, 0 pending" in result.output
    local = sorted((tmp_path / "local" / "units").rglob("*.parquet"))
    dask = sorted((tmp_path / "dask" / "units").rglob("*.parquet"))
    assert [p.relative_to(tmp_path / "local") for p in local] == [p.relative_to(tmp_path / "dask") for p in dask]
    for a, b in zip(local, dask):
        pd.testing.assert_frame_equal(pd.read_parquet(a).drop(columns=list(NONDETERMINISTIC_COLUMNS)),
                                      pd.read_parquet(b).drop(columns=list(NONDETERMINISTIC_COLUMNS)))


def _assert_complete_files_only(store: ResultStore) -> None:
    assert not [p for p in store.root.rglob("*") if ".tmp" in p.name]
    for path in store.units_dir.rglob("*.parquet"):
        assert len(pd.read_parquet(path)) == 4


@needs_dask
def test_the_local_cluster_runs_its_periodic_work_rarely():
    """The cluster the tool starts has its own periodic work made rare (backends.dask.QUIET_CLUSTER):
    the workers run with those settings and the scheduler steals no work."""
    import dask

    from tramwear_cli.study.backends.dask import QUIET_CLUSTER, DaskBackend

    backend = DaskBackend(1, FAKE, None, None)
    try:
        backend._ready()
        on_workers = backend.client.run(lambda: {key: dask.config.get(key) for key in QUIET_CLUSTER})
        assert list(on_workers.values()) == [QUIET_CLUSTER]
        assert "stealing" not in backend.cluster.scheduler.extensions
    finally:
        backend.close()
