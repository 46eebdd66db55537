"""What a run would do (``tramwear run --dry-run``) and where a store stands (``tramwear status``).

Both only read the store. The wall-time estimate uses the costs measured in the store
itself: the median ``wall_time_s`` of its successful units and the median settling time the
manifest recorded (timed after the process loaded or compiled its kernels,
``study.tasks.settle_task``, so a first store's settle holds no compilation); a store without
them uses ``DEFAULT_UNIT_S`` and ``DEFAULT_SETTLE_S``. Units and settled cases with an entry
in the case cache (``study.cache``) cost nothing in the estimate (their entries are not read).
"""

from __future__ import annotations

import json
import math
import statistics
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pyarrow.parquet as pq

from tramwear_cli.scenario import Scenario, ScenarioError, load_scenario
from tramwear_cli.study.cache import CaseCache, code_version
from tramwear_cli.study.costs import machine_costs, scenario_method
from tramwear_cli.study.executor import DEFAULT_WORK_MODULE, pending_units, plan_units
from tramwear_cli.study.store import ResultStore, UnitKey

DEFAULT_UNIT_S = 0.41
"""Wall time of one work unit without measurements: the median r60 unit (0.378 s simulated,
default solver: the linear start, one revolution, the automatic step of 1.2e-4 s and the
excited wheel's wear) in a ``--jobs 2`` study on the 2-core development machine, idle (alone
on one core a unit takes 0.37 s on the front outer wheel, 0.34 s on the inner; README,
"Run time")."""

DEFAULT_SETTLE_S = 2.0
"""Wall time of settling one case without measurements, in the same study: relaxation,
Newton's method, the stability check and the choice of the step, the settle run and the
no-OOR baseline run (≈ 0.5 s), beside the workers' first units (README, "Run time")."""

START_UP_S = 3.0
"""Worker start-up with the compiled kernels cached (imports and loading them); the very
first run on a machine compiles them instead (about 60 s)."""


@dataclass(frozen=True)
class Costs:
    unit_s: float
    settle_s: float
    measured_units: int  # units the unit cost is the median of (0: not the store's own)
    measured_settles: int
    machine_runs: int = 0       # runs of this machine's cost record behind what the store lacks
    machine_current: bool = False   # those runs were made by this code version
    unit_from_machine: bool = False
    settle_from_machine: bool = False


def measured_costs(store: ResultStore | None, method: str = "time") -> Costs:
    """Median wall times of the store's successful units and of its recorded settlings; what
    the store has not measured yet comes from this machine's record of earlier runs with the
    same solver ``method`` (``study.costs``), else from the defaults."""
    walls = []
    settles = []
    if store is not None and store.is_store():
        for key in store.unit_keys():
            table = pq.read_table(store.unit_path(key), columns=["status", "wall_time_s"])
            if set(table.column("status").to_pylist()) == {"ok"}:
                walls.append(float(table.column("wall_time_s")[0].as_py()))
        manifest = store.read_manifest() or {}
        settles = [float(t) for run in manifest.get("runs", []) for t in run.get("settle_wall_times_s", [])]
    machine = machine_costs(method, code_version(DEFAULT_WORK_MODULE)) if not (walls and settles) else None
    unit_from_machine = not walls and machine is not None and machine.unit_s is not None
    settle_from_machine = not settles and machine is not None and machine.settle_s is not None
    unit_s = statistics.median(walls) if walls else machine.unit_s if unit_from_machine else DEFAULT_UNIT_S
    settle_s = (statistics.median(settles) if settles else machine.settle_s if settle_from_machine
                else DEFAULT_SETTLE_S)
    return Costs(unit_s=unit_s, settle_s=settle_s, measured_units=len(walls), measured_settles=len(settles),
                 machine_runs=machine.runs if machine is not None else 0,
                 machine_current=machine is not None and machine.current_code,
                 unit_from_machine=unit_from_machine, settle_from_machine=settle_from_machine)


def estimate_wall_s(units: int, settles: int, workers: int, costs: Costs) -> float:
    """Settling, then the units, each phase spread over ``workers``, plus the start-up."""
    if units == 0:
        return 0.0
    return (START_UP_S + math.ceil(settles / workers) * costs.settle_s
            + math.ceil(units / workers) * costs.unit_s)


def _cost_source(costs: Costs) -> str:
    machine = (f"this machine's earlier runs (median of {costs.machine_runs}"
               + (")" if costs.machine_current else ", made by another version of tramwear)"))
    unit = (f"median of {costs.measured_units} units in the store" if costs.measured_units
            else machine if costs.unit_from_machine else "default: no units measured in the store or on this machine")
    settle = (f"median of {costs.measured_settles} settlings recorded" if costs.measured_settles
              else machine if costs.settle_from_machine else "default")
    return f"{costs.unit_s:.2f} s per unit ({unit}), {costs.settle_s:.2f} s per case settled ({settle})"


def dry_run_lines(scenario: Scenario, store: ResultStore, *, orders: Sequence[int] | None,
                  wheels: Sequence[str] | None, retry_failed: bool, fresh: bool, workers: int,
                  cache: CaseCache | None = None) -> list[str]:
    """What ``tramwear run`` with these options would do, as lines of text; units in ``cache``
    (the case cache the run would use) count as free."""
    plan = plan_units(scenario)
    selected = plan_units(scenario, orders, wheels)
    exists = store.is_store() and not fresh
    status = {k: store.unit_status(k) for k in selected} if exists else {}
    ok = sum(s == "ok" for s in status.values())
    nonlinear = sum(s == "nonlinear" for s in status.values())
    failed = sum(s == "failed" for s in status.values())
    to_run = pending_units(store, selected, retry_failed) if exists else list(selected)
    cached = {k for k in to_run if cache.has_unit(k)} if cache is not None else set()
    to_run = [k for k in to_run if k not in cached]
    to_settle = {k.case_id for k in to_run if not (exists and store.settled_path(k.case_id).is_file())
                 and not (cache is not None and cache.has_settled(k.case_id))}
    costs = measured_costs(store if exists else None, scenario_method([c.to_dict() for c in scenario.cases()]))
    lines = [f"{scenario.name}: {len(scenario.cases())} case(s), {len(plan)} units in the plan -> {store.root}"]
    for case in scenario.cases():
        lines.append(f"  {case.case_id}  {case.label() if case.parameters else '(base)'}")
    selection = "the plan" if orders is None and wheels is None else "the selection"
    lines.append(f"{selection}: {len(selected)} units; in the store: {ok} ok, "
                 f"{f'{nonlinear} nonlinear, ' if nonlinear else ''}{failed} failed"
                 f"{' (the store would be cleared: --fresh)' if fresh and store.is_store() else ''}")
    lines.append(f"to run: {len(to_run)} units{' (failed ones again: --retry-failed)' if retry_failed and failed else ''}, "
                 f"{len(to_settle)} case(s) to settle"
                 + (f"; {len(cached)} more units from the case cache ({cache.root})" if cached else ""))
    wall = estimate_wall_s(len(to_run), len(to_settle), workers, costs)
    lines.append(f"estimated wall time: {_duration(wall)} on {workers} worker(s) ({_cost_source(costs)})")
    lines.append("nothing was run (--dry-run)")
    return lines


def plan_status(store: ResultStore) -> dict[UnitKey, str | None]:
    """Every unit of the store's study plan with its status (``ok``, ``failed``, ``nonlinear``;
    None: not run yet)."""
    manifest = store.read_manifest() or {}
    cases = store.read_cases() if store.cases_path.is_file() else None
    plan_ids = manifest.get("cases") or ([] if cases is None else list(cases["case_id"]))
    plan: list[UnitKey] = []
    if cases is not None:
        for case_id, text in zip(cases["case_id"], cases["case_json"]):
            if case_id in plan_ids:
                case = json.loads(text)
                plan += [UnitKey(case_id, w, o) for w in case["excitation"]["wheels"] for o in case["excitation"]["orders"]]
    return {k: store.unit_status(k) for k in plan}


def incompleteness(store: ResultStore) -> str:
    """Empty for a study whose every planned unit has run and succeeded; else a short account
    (``"41 of 90 units ok, 45 pending, 4 failed"``) for the ETC's table, figure and legend."""
    status = plan_status(store)
    counts = Counter(status.values())
    if not status or counts.get("ok", 0) + counts.get("nonlinear", 0) == len(status):
        return ""
    parts = [f"{counts.get('ok', 0)} of {len(status)} units ok"]
    if counts.get(None):
        parts.append(f"{counts[None]} pending")
    if counts.get("failed"):
        parts.append(f"{counts['failed']} failed")
    return ", ".join(parts)


def scenario_change(store: ResultStore) -> str:
    """Empty while the scenario file the store was last run from, read now with the same
    ``--set`` and ``--sweep``, plans the units the store's plan holds; else a short account
    for the ETC's output (the file was edited, or this version of tramwear reads it into
    other cases: a case id holds the physics, so a new default changes it). A file that is no
    longer where the manifest says gives nothing to compare (empty)."""
    manifest = store.read_manifest() or {}
    source = manifest.get("scenario_file")
    if not source or not Path(source).is_file():
        return ""
    try:
        scenario = load_scenario(source, manifest.get("overrides", ()), manifest.get("sweeps", ()))
    except ScenarioError as exc:
        return f"its scenario file no longer loads ({exc})"
    now = set(plan_units(scenario))
    then = set(plan_status(store))
    if now == then:
        return ""
    return (f"{source} now plans other units than this store was run with: {len(then - now)} of the store's "
            f"{len(then)} are no longer in it, {len(now - then)} new ones are not in the store (the file or "
            f"tramwear changed since)")


def status_lines(store: ResultStore, cache: CaseCache | None = None) -> list[str]:
    """Progress of a store's study, failures by reason, and what a resume would do (units in
    ``cache``, the case cache a resume would use, counted as free)."""
    manifest = store.read_manifest() or {}
    cases = store.read_cases() if store.cases_path.is_file() else None
    plan_ids = manifest.get("cases") or ([] if cases is None else list(cases["case_id"]))
    status = plan_status(store)
    plan = list(status)
    ok = sum(s == "ok" for s in status.values())
    failed_keys = [k for k, s in status.items() if s == "failed"]
    pending = [k for k, s in status.items() if s is None]
    in_plan = set(plan)
    outside = [k for k in store.unit_keys() if k not in in_plan]
    p = manifest.get("plan", {})
    name = manifest.get("scenario") or (str(cases["scenario"].iloc[0]) if cases is not None and len(cases) else "?")
    lines = [f"{store.root}: study {name!r}, {len(plan_ids)} case(s)"
             + (f", orders {p['orders']} on {', '.join(p['wheels'])}" if p else "") + f": {len(plan)} units"]
    # "done" would call a study whose every unit failed complete: say how much ran and how much succeeded
    share = (f" ({100 * (ok + len(failed_keys)) / len(plan):.0f} % run, {100 * ok / len(plan):.0f} % ok)"
             if plan else "")
    lines.append(f"  {ok} ok, {len(failed_keys)} failed, {len(pending)} pending{share}"
                 + (f"; {len(outside)} more units outside the plan" if outside else ""))
    if failed_keys:
        lines.append("  failures by reason:")
        reasons = Counter(_reason(store, k) for k in failed_keys)
        for reason, n in reasons.most_common():
            lines.append(f"    {n:4d}  {reason}")
    runs = manifest.get("runs", [])
    if runs:
        last = runs[-1]
        lines.append(f"  last run: {last.get('status')} ({last.get('started_utc')} to {last.get('finished_utc') or '-'}, "
                     f"{last.get('executor', 'local')}, {last.get('jobs')} job(s)): {' '.join(last.get('command', []))}")
    holder = store.lock_holder()
    if holder:
        lines.append(f"  in use now: {holder}")
    command = _resume_command(store, manifest)
    cached = {k for k in pending if cache.has_unit(k)} if cache is not None else set()
    to_compute = [k for k in pending if k not in cached]
    to_settle = {k.case_id for k in to_compute if not store.settled_path(k.case_id).is_file()
                 and not (cache is not None and cache.has_settled(k.case_id))}
    if pending:
        method = scenario_method([json.loads(t) for t in cases["case_json"]] if cases is not None else [])
        costs = measured_costs(store, method)
        jobs = int(manifest.get("jobs") or 2)
        wall = estimate_wall_s(len(to_compute), len(to_settle), jobs, costs)
        lines.append(f"  a resume ({command}) would run {len(to_compute)} pending units"
                     + (f" (and take {len(cached)} more from the case cache)" if cached else "")
                     + f" and settle {len(to_settle)} case(s): about {_duration(wall)} on {jobs} worker(s)")
    elif ok == 0 and failed_keys:
        lines.append("  every unit has run and none succeeded (reasons above); a resume would run nothing")
    else:
        lines.append("  the plan is complete; a resume would run nothing")
    if failed_keys:
        lines.append(f"  with --retry-failed it would also run the {len(failed_keys)} failed units again")
    return lines


def _reason(store: ResultStore, key: UnitKey) -> str:
    reasons = [r for r in pq.read_table(store.unit_path(key), columns=["reason"]).column("reason").to_pylist() if r]
    return reasons[0].splitlines()[0] if reasons else "(no reason recorded)"


def _resume_command(store: ResultStore, manifest: dict) -> str:
    scenario = manifest.get("scenario_file") or "SCENARIO.yaml"
    sets = "".join(f" --set {s}" for s in manifest.get("set_overrides", []))
    return f"tramwear run {scenario} --out {store.root}{sets}"


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.1f} min"
