"""This machine's record of what work units and settlings cost, for the estimates of a store
that has measured none yet (``tramwear run --dry-run``, ``tramwear status``).

A store's own measurements come first (``study.preview.measured_costs``); before it has any,
the dry run used constants measured on the development machine, off by 1.4–3.5× elsewhere
(issue 25 item 6). Every run therefore adds, per solver method (``time``, ``linear``: units
of seconds and of milliseconds), the median wall time of the units it computed and of its
settlings (timed after the kernels were loaded or compiled, ``study.tasks``) to a small JSON
file of the machine, keeping the last ``MAX_RUNS`` per method; the estimate takes the median
of those medians. Each run is recorded with the code version that made it (the case cache's,
``study.cache.code_version``), and the estimate takes only the runs of the current code where
there are any: a change that makes units faster or slower (the linear start and one
revolution: 1.21 → 0.49 s per r60 unit) does not leave the estimates at the old costs for
the next twenty runs.

Where: the environment variable ``TRAMWEAR_COSTS`` (a file, or ``off``), else
``$XDG_STATE_HOME/tramwear/costs.json`` (``~/.local/state/tramwear/costs.json``). Reading or
writing it never fails a run: a record that cannot be read counts as empty, one that cannot
be written is skipped.
"""

from __future__ import annotations

import json
import os
import statistics
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

from tramwear_cli.study.store import atomic_write_bytes, utc_now

COSTS_ENV = "TRAMWEAR_COSTS"
"""Environment variable: the record's file, or ``off``."""

MAX_RUNS = 20
"""Runs kept per method (the oldest are dropped)."""


class MachineCosts(NamedTuple):
    unit_s: float | None     # median of the runs' unit medians (None: no run computed units)
    settle_s: float | None   # median of the runs' settle medians (None: no run settled)
    runs: int                # runs of this method on record that the medians are of
    current_code: bool = False   # those runs were made by the current code version


def record_path() -> Path | None:
    """The record's file, or None when ``TRAMWEAR_COSTS=off``."""
    configured = os.environ.get(COSTS_ENV)
    if configured:
        return None if configured.strip().lower() == "off" else Path(configured).expanduser()
    base = os.environ.get("XDG_STATE_HOME") or str(Path.home() / ".local" / "state")
    return Path(base) / "tramwear" / "costs.json"


def _read(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def record_run(method: str, unit_walls_s: list[float], settle_walls_s: list[float], code: str | None = None) -> None:
    """Add a run's medians for ``method`` to the record (nothing if it computed nothing),
    made by the code version ``code``."""
    path = record_path()
    if path is None or not (unit_walls_s or settle_walls_s):
        return
    data = _read(path)
    runs = [r for r in data.get(method, []) if isinstance(r, dict)][-(MAX_RUNS - 1):]
    runs.append({"utc": utc_now(),
                 "unit_s": statistics.median(unit_walls_s) if unit_walls_s else None, "units": len(unit_walls_s),
                 "settle_s": statistics.median(settle_walls_s) if settle_walls_s else None,
                 "settles": len(settle_walls_s), "code": code})
    data[method] = runs
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, json.dumps(data, indent=1).encode("utf-8"))
    except OSError:
        pass   # a record that cannot be written only leaves the estimates to the defaults


def machine_costs(method: str, code: str | None = None) -> MachineCosts:
    """The record's medians for ``method`` (None where no run on record measured them): of the
    runs made by the code version ``code`` if there are any, else of all."""
    path = record_path()
    runs = [r for r in (_read(path).get(method, []) if path is not None else []) if isinstance(r, dict)]
    current = [r for r in runs if code is not None and r.get("code") == code]
    runs = current or runs

    def median(key: str) -> float | None:
        values = [float(r[key]) for r in runs if isinstance(r.get(key), (int, float)) and r[key] > 0]
        return statistics.median(values) if values else None

    return MachineCosts(median("unit_s"), median("settle_s"), len(runs), bool(current))


def scenario_method(cases: Sequence[dict]) -> str:
    """The solver method most of ``cases`` use (``time`` without cases)."""
    methods = Counter(case.get("solver", {}).get("method", "time") for case in cases)
    return methods.most_common(1)[0][0] if methods else "time"
