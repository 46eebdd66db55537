"""A ``--set KEY=VALUE`` override read: the dotted key (``base.`` allowed) and its value
as YAML. ``loader.scenario_from_dict`` applies it to the base and pins the swept key."""

from __future__ import annotations

from typing import Any

import yaml

from tramwear_cli.scenario.errors import ScenarioError


def _parse_override(text: str) -> tuple[str, Any]:
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ScenarioError(f"--set {text}: expected KEY=VALUE, e.g. vehicle.axle_stiffness_factor=1.5")
    if key.startswith("base."):
        key = key[len("base."):]
    try:
        parsed = yaml.safe_load(value) if value.strip() else None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"--set {text}: the value is not valid YAML: {exc}") from None
    return key, parsed
