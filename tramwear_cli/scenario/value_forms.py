"""The forms a scenario's values take outside the model: plain (tuples as lists, as JSON
and YAML read back), canonical JSON (the hashes and case ids) and short text (labels and
messages)."""

from __future__ import annotations

import json
import math
from typing import Any


def _plain(value: Any) -> Any:
    """Tuples to lists, recursively, so that the case dict reads the same from JSON/YAML."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False, default=str)


def _show(value: Any) -> str:
    if isinstance(value, float) and math.isfinite(value) and value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return "null" if value is None else str(value)


def _show_parameters(parameters: dict[str, Any]) -> str:
    return ", ".join(f"{k}={_show(v)}" for k, v in parameters.items())
