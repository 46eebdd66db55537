"""One ``tramwear run``: lock the store, record the scenario and manifest, run, finish the manifest."""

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
from tramwear_cli.scenario import Scenario
from tramwear_cli.study.executor import (
    DEFAULT_JOBS,
    Progress,
    RunSummary,
    check_work_module,
    count_units,
    plan_units,
    run_study,
)
from tramwear_cli.study.store import ResultStore, StoreError, utc_now

RESULTS_DIR = Path("results")
"""Default parent of the result stores (relative to the working directory)."""

_DEPENDENCIES = ("numpy", "scipy", "numba", "pandas", "pyarrow", "pydantic", "pyyaml", "typer", "matplotlib")


def default_store_dir(scenario: Scenario, set_overrides: Sequence[str] = ()) -> Path:
    """``results/<name>``, or ``results/<name>+<overrides>`` when ``--set`` changed the scenario,
    so that the overridden run never mixes with the plain one."""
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
) -> RunSummary:
    """Run ``scenario`` into ``store``; raises ``StoreError`` for a locked or foreign store and
    ``WorkUnavailable`` (before touching the store) when the simulation cannot be imported."""
    check_work_module(work_module)
    with store.lock():
        manifest = store.read_manifest()
        if manifest is not None and manifest.get("scenario") != scenario.name and not fresh:
            raise StoreError(
                f"{store.root}: holds results of scenario {manifest.get('scenario')!r}, not "
                f"{scenario.name!r}; choose another --out, or --fresh to replace them"
            )
        if fresh:
            store.clear()
        store.root.mkdir(parents=True, exist_ok=True)
        store.write_text(store.scenario_path, scenario.to_yaml())
        store.write_cases(cases_frame(scenario))
        units = plan_units(scenario)
        manifest = {
            "scenario": scenario.name,
            "scenario_hash": scenario.hash,
            "scenario_file": str(scenario.path) if scenario.path else None,
            "versions": versions(),
            "command": list(command if command is not None else sys.argv),
            "overrides": list(scenario.overrides),
            "set_overrides": list(set_overrides),
            "jobs": jobs,
            "started_utc": utc_now(),
            "finished_utc": None,
            "status": "running",
            "cases": [c.case_id for c in scenario.cases()],
            "units": {"total": len(units), **count_units(store, units)},
        }
        store.write_json(store.manifest_path, manifest)
        summary: RunSummary | None = None
        error = True
        try:
            summary = run_study(scenario, store, jobs=jobs, retry_failed=retry_failed, progress=progress,
                                work_module=work_module)
            error = False
        finally:
            counts = summary.counts if summary is not None else count_units(store, units)
            manifest.update(
                finished_utc=utc_now(),
                status=("error" if error else "interrupted" if summary.interrupted
                        else "complete" if counts["failed"] == 0 else "complete_with_failures"),
                units={"total": len(units), **counts,
                       "run_now": len(summary.outcomes) if summary else 0,
                       "skipped": summary.skipped_units if summary else 0},
                wall_time_s=round(summary.wall_time_s, 3) if summary else None,
            )
            store.write_json(store.manifest_path, manifest)
    return summary


__all__ = ["StoreError", "cases_frame", "default_store_dir", "execute_run", "versions"]
