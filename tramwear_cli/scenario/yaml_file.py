"""Reading a scenario file: its YAML with every key given once (PyYAML would keep the last
of two silently), every failure a :class:`ScenarioError` with the line and column."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from tramwear_cli.scenario.errors import ScenarioError


def _read_yaml(path: Path) -> Any:
    if not path.exists():
        raise ScenarioError(f"{path}: no such scenario file")
    if not path.is_file():
        raise ScenarioError(f"{path}: is not a file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"{path}: cannot be read: {exc}") from None
    try:
        duplicate = _first_duplicate_key(yaml.compose(text, Loader=yaml.SafeLoader))
        if duplicate is not None:
            key_path, key, first, second = duplicate
            raise ScenarioError(f"{path}: {key_path}: key {key!r} appears twice, at lines {first} and {second}; "
                                "give each key once")
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(f"{path}: {where}not valid YAML: {problem}") from None


def _first_duplicate_key(node: yaml.Node | None, where: str = "") -> tuple[str, str, int, int] | None:
    """(dotted path, key, first line, second line) of the first key that a YAML mapping
    repeats (PyYAML would silently keep the last value), or None."""
    if isinstance(node, yaml.MappingNode):
        lines: dict[str, int] = {}
        for key_node, value_node in node.value:
            key = str(key_node.value) if isinstance(key_node, yaml.ScalarNode) else None
            line = key_node.start_mark.line + 1
            path = f"{where}.{key}" if where else str(key)
            if key is not None and key in lines:
                return path, key, lines[key], line
            if key is not None:
                lines[key] = line
            found = _first_duplicate_key(value_node, path)
            if found is not None:
                return found
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            found = _first_duplicate_key(item, f"{where}[{i}]")
            if found is not None:
                return found
    return None
