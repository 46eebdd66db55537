"""One ``tramwear run``: lock the store, record the study's plan and the manifest, run the
selected units, finish the manifest (the plan's counts and this run's record)."""

from __future__ import annotations

import hashlib
import json
import platform
import re
import sys
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd

import tramwear_cli
from tramwear_cli.scenario import Scenario, format_orders
from tramwear_cli.wheels import WHEELS
from tramwear_cli.study.cache import code_version, configured_dir, open_cache
from tramwear_cli.study.executor import (
    DEFAULT_JOBS,
    Progress,
    RunSummary,
    check_work_module,
    count_units,
    plan_units,
    run_study,
    work_module_name,
)
from tramwear_cli.study.costs import record_run, scenario_method
from tramwear_cli.study.store import ResultStore, StoreError, utc_now
from tramwear_cli.study.tasks import refuse_spawned_import

RESULTS_DIR = Path("results")
"""Default parent of the result stores (relative to the working directory)."""

_DEPENDENCIES = ("numpy", "scipy", "numba", "pandas", "pyarrow", "pydantic", "pyyaml", "typer", "matplotlib")


def default_store_dir(scenario: Scenario, set_overrides: Sequence[str] = ()) -> Path:
    """``results/<name>``, or ``results/<name>+<overrides>`` when ``--set`` (or ``--sweep``, whose
    texts the caller passes too) changed the scenario, so that the changed run never mixes
    with the plain one."""
    if not set_overrides:
        return RESULTS_DIR / scenario.name
    slug = "+".join(re.sub(r"[^A-Za-z0-9_.=-]+", "_", o.strip()) for o in set_overrides)
    if len(slug) > 80:  # keep folder names short; the manifest lists the overrides in full
        slug = hashlib.sha256(slug.encode()).hexdigest()[:12]
    return RESULTS_DIR / f"{scenario.name}+{slug}"


def versions() -> dict[str, str]:
    out = {"tramwear": tramwear_cli.__version__, "python": platform.python_version()}
    for name in _DEPENDENCIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def cases_frame(scenario: Scenario) -> pd.DataFrame:
    """The cases table: id, label, swept parameters (dotted names), speed, full case as JSON."""
    rows = []
    for case in scenario.cases():
        row: dict[str, Any] = {"scenario": scenario.name, "case_id": case.case_id, "label": case.label()}
        row.update(case.parameters)
        row["speed_mps"] = case.speed_mps
        row["case_json"] = json.dumps(case.to_dict(), sort_keys=True)
        rows.append(row)
    return pd.DataFrame(rows)


def store_cases(scenario: Scenario, store: ResultStore) -> pd.DataFrame:
    """The plan's cases, then the cases of earlier runs that are no longer in it but still
    have units in the store (a store is the study: nothing it holds is dropped)."""
    frame = cases_frame(scenario)
    if not store.cases_path.is_file():
        return frame
    old = store.read_cases()
    with_units = {k.case_id for k in store.unit_keys()}
    kept = old[~old["case_id"].isin(frame["case_id"]) & old["case_id"].isin(with_units)]
    return pd.concat([frame, kept], ignore_index=True) if len(kept) else frame


def execute_run(
    scenario: Scenario,
    store: ResultStore,
    *,
    jobs: int = DEFAULT_JOBS,
    fresh: bool = False,
    retry_failed: bool = False,
    set_overrides: Sequence[str] = (),
    command: Sequence[str] | None = None,
    progress: Progress | None = None,
    work_module: str | None = None,
    orders: Sequence[int] | None = None,
    wheels: Sequence[str] | None = None,
    executor: str = "local",
    scheduler: str | None = None,
    cache_dir: Path | str | None = None,
    use_cache: bool = True,
) -> RunSummary:
    """Run ``scenario`` (the study's plan) into ``store``, or only the units of the selection
    ``orders``/``wheels`` (default: the plan's). The store keeps the plan (scenario.yaml,
    cases.parquet) whatever the selection; the manifest counts the plan's units and lists
    every run with its selection. Settled states and units are taken from the case cache
    (``study.cache``: ``cache_dir``, else ``TRAMWEAR_CACHE``, else the user's cache folder;
    ``use_cache=False`` turns it off) and put into it; the run record says how many.

    Raises ``StoreError`` for a locked, foreign or unwritable store (``CacheError``, one of
    them, for an unusable cache folder), ``WorkUnavailable``
    (before touching the store) when the simulation cannot be imported, ``DaskUnavailable``
    for ``executor="dask"`` without the extra, and ``SpawnedImport`` when called while a
    worker process imports the main script (a script without the ``__main__`` guard).
    """
    refuse_spawned_import()
    check_work_module(work_module)
    if executor == "dask":
        from tramwear_cli.study.backends import check_dask

        check_dask()
    orders = sorted({int(o) for o in orders}) if orders is not None else None
    wheels = list(wheels) if wheels is not None else None
    cache = open_cache(work_module_name(work_module), cache_dir, use_cache)
    unknown = [w for w in (wheels or ()) if w not in WHEELS]
    if unknown:
        raise ValueError(f"unknown wheel {', '.join(unknown)}; allowed: {', '.join(WHEELS)}")
    with store.lock():
        manifest = store.read_manifest()
        if manifest is not None and manifest.get("scenario") != scenario.name and not fresh:
            raise StoreError(
                f"{store.root}: holds results of scenario {manifest.get('scenario')!r}, not "
                f"{scenario.name!r}; choose another --out, or --fresh to replace them"
            )
        if fresh:
            store.clear()
            manifest = None
        store.root.mkdir(parents=True, exist_ok=True)
        store.write_text(store.scenario_path, scenario.to_yaml())
        store.write_cases(store_cases(scenario, store))
        plan = plan_units(scenario)
        selected = plan_units(scenario, orders, wheels)
        run_record = {
            "started_utc": utc_now(),
            "finished_utc": None,
            "command": list(command if command is not None else sys.argv),
            "selection": {"orders": format_orders(orders) if orders is not None else "plan",
                          "wheels": list(wheels) if wheels is not None else "plan"},
            "retry_failed": retry_failed,
            "jobs": jobs,
            "executor": executor,
            "scheduler": scheduler,
            "cache": cache_record(cache, cache_dir, use_cache),
            "status": "running",
        }
        runs = list((manifest or {}).get("runs", []))[-MAX_RUNS_KEPT + 1:] + [run_record]
        manifest = {
            "scenario": scenario.name,
            "scenario_hash": scenario.hash,
            "scenario_file": str(scenario.path) if scenario.path else None,
            "versions": versions(),
            "command": run_record["command"],
            "overrides": list(scenario.overrides),
            "set_overrides": list(set_overrides),
            "sweeps": list(scenario.sweeps),
            "jobs": jobs,
            "executor": executor,
            "scheduler": scheduler,
            "started_utc": run_record["started_utc"],
            "finished_utc": None,
            "status": "running",
            "cases": [c.case_id for c in scenario.cases()],
            "plan": plan_summary(scenario),
            "units": unit_counts(store, plan),
            "runs": runs,
        }
        store.write_json(store.manifest_path, manifest)
        summary: RunSummary | None = None
        error = True
        try:
            summary = run_study(scenario, store, jobs=jobs, retry_failed=retry_failed, progress=progress,
                                work_module=work_module, orders=orders, wheels=wheels, executor=executor,
                                scheduler=scheduler, cache=cache)
            error = False
        finally:
            counts = unit_counts(store, plan)
            run_status = ("error" if error else "interrupted" if summary.interrupted
                          else "complete" if not any(o.status == "failed" for o in summary.outcomes)
                          else "complete_with_failures")
            run_record.update(
                finished_utc=utc_now(),
                status=run_status,
                scheduler=summary.scheduler if summary else scheduler,
                units={"selected": len(selected),
                       "run": len(summary.outcomes) if summary else 0,
                       "skipped": summary.skipped_units if summary else 0,
                       "ok": sum(o.status == "ok" for o in summary.outcomes) if summary else 0,
                       "nonlinear": sum(o.status == "nonlinear" for o in summary.outcomes) if summary else 0,
                       "failed": sum(o.status == "failed" for o in summary.outcomes) if summary else 0,
                       "from_cache": summary.cached_units if summary else 0},
                wall_time_s=round(summary.wall_time_s, 3) if summary else None,
                settle_wall_times_s=[round(t, 3) for t in summary.settle_wall_times_s] if summary else [],
            )
            if summary is not None and summary.cache is not None:
                run_record["cache"] = summary.cache
            manifest.update(
                finished_utc=run_record["finished_utc"],
                scheduler=run_record["scheduler"],
                status=study_status(run_status, counts),
                units={**counts, "run_now": run_record["units"]["run"], "skipped": run_record["units"]["skipped"]},
                wall_time_s=run_record["wall_time_s"],
            )
            store.write_json(store.manifest_path, manifest)
        if summary is not None:
            record_costs(scenario, summary, code_version(work_module_name(work_module)))
    return summary


def record_costs(scenario: Scenario, summary: RunSummary, code: str | None = None) -> None:
    """Add what this run's units and settlings cost to the machine's record (``study.costs``),
    per solver method and with the code version ``code``: the dry run of a store that has
    measured nothing yet starts from it."""
    methods = {c.case_id: c.to_dict()["solver"].get("method", "time") for c in scenario.cases()}
    walls: dict[str, list[float]] = {}
    for outcome in summary.outcomes:
        if outcome.status == "ok" and outcome.key.case_id in methods:
            walls.setdefault(methods[outcome.key.case_id], []).append(outcome.wall_time_s)
    settle_method = scenario_method([c.to_dict() for c in scenario.cases()])
    for method in set(walls) | ({settle_method} if summary.settle_wall_times_s else set()):
        record_run(method, walls.get(method, []), summary.settle_wall_times_s if method == settle_method else [], code)


def cache_record(cache, cache_dir: Path | str | None, use_cache: bool) -> dict[str, Any]:
    """The run record's ``cache`` before the run: its folder and code version, or why it is off."""
    if cache is not None:
        return cache.use.record()
    root, source = configured_dir(cache_dir, use_cache)
    return {"path": None, "off": source if root is None else f"{root} cannot be written"}


MAX_RUNS_KEPT = 100
"""Runs listed in the manifest (the oldest are dropped beyond this)."""


def plan_summary(scenario: Scenario) -> dict[str, Any]:
    """The plan's orders and excited wheels (the same for every case) and its unit count."""
    cases = scenario.cases()
    first = cases[0]
    return {"cases": len(cases), "orders": format_orders(first.orders), "wheels": list(first.wheels),
            "units": len(plan_units(scenario))}


def unit_counts(store: ResultStore, plan: Sequence) -> dict[str, int]:
    """The plan's units by status (``total``, ``ok``, ``nonlinear``, ``failed``, ``pending``) and the units
    in the store outside the plan (``outside_plan``, e.g. orders run with ``--orders`` beyond
    the file's)."""
    in_plan = set(plan)
    outside = sum(1 for k in store.unit_keys() if k not in in_plan)
    return {"total": len(plan), **count_units(store, plan), "outside_plan": outside}


def study_status(run_status: str, counts: dict[str, int]) -> str:
    """The study's status after a run: the run's own when it did not finish, else whether
    the plan is done (``complete``, ``complete_with_failures``) or not (``incomplete``)."""
    if run_status in ("error", "interrupted"):
        return run_status
    if counts["pending"]:
        return "incomplete"
    return "complete" if counts["failed"] == 0 else "complete_with_failures"


__all__ = ["StoreError", "cases_frame", "default_store_dir", "execute_run", "plan_summary", "study_status",
           "unit_counts", "versions"]
