"""The scenario's user error (:class:`ScenarioError`) and the checks of its shape that raise
it: a mapping where one is due, a known dotted key (else the near misses suggested)."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from typing import Any

from tramwear_cli.scenario.schema import LEAF_KEYS


class ScenarioError(ValueError):
    """A user error in a scenario file or an override; the message says what and where."""


def _mapping(value: Any, where: str) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a mapping of keys to values, got {value!r}")
    return value


def _check_leaf_key(key: str, where: str) -> None:
    if key not in LEAF_KEYS:
        raise ScenarioError(f"{where}: {_unknown_key(key, LEAF_KEYS)}")


def _unknown_key(key: str, allowed: Iterable[str]) -> str:
    allowed = tuple(allowed)
    close = difflib.get_close_matches(key, allowed, n=3, cutoff=0.6)
    if close:  # only the near-best: a shared "section." prefix makes distant leaves look close
        best = difflib.SequenceMatcher(None, key, close[0]).ratio()
        close = [c for c in close if difflib.SequenceMatcher(None, key, c).ratio() >= best - 0.1]
    if not close and "." in key:  # a misspelt leaf under the right section, or vice versa
        leaf = key.rsplit(".", 1)[-1]
        close = difflib.get_close_matches(leaf, [a.rsplit(".", 1)[-1] for a in allowed], n=3, cutoff=0.6)
        close = [a for a in allowed if a.rsplit(".", 1)[-1] in close]
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    return f"unknown key {key!r}{hint} Allowed keys: {', '.join(allowed)}"
