"""A case dict validated by the schema (``CaseModel``), pydantic's errors worded as
scenario errors that point at the key path (``solver.fastsim_grid[1]``) in the file, the
sweep or the override that gave the value."""

from __future__ import annotations

from pydantic import BaseModel, ValidationError

from tramwear_cli.scenario.errors import ScenarioError, _unknown_key
from tramwear_cli.scenario.schema import SECTIONS, CaseModel


def _validate(data: dict, locate) -> CaseModel:
    try:
        return CaseModel.model_validate(data)
    except ValidationError as exc:
        lines = [f"{locate(err['loc'])}: {_describe(err)}" for err in exc.errors()]
        raise ScenarioError("\n".join(lines)) from None


def _describe(err: dict) -> str:
    loc, kind, msg = err["loc"], err["type"], err["msg"]
    if kind == "extra_forbidden":
        parent = _model_at(loc[:-1])
        allowed = tuple(parent.model_fields) if parent is not None else ()
        return _unknown_key(str(loc[-1]), allowed)
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        parent = _model_at(loc)
        keys = f" with keys {', '.join(parent.model_fields)}" if parent is not None else ""
        return f"must be a mapping{keys}, got {err['input']!r}"
    msg = msg.removeprefix("Value error, ")
    if kind == "value_error":  # our own validators already show the value
        return msg
    # pydantic's own "..., got a number with a fractional part": keep one "got", with the value
    return f"{msg.split(', got ')[0]}, got {err['input']!r}"


def _model_at(loc: tuple) -> type[BaseModel] | None:
    if not loc:
        return CaseModel
    if len(loc) == 1:
        return SECTIONS.get(str(loc[0]))
    return None


def _render_loc(loc: tuple, within: str | None = None) -> str:
    """``('solver', 'fastsim_grid', 1)`` -> ``solver.fastsim_grid[1]``; relative to the
    dotted key ``within`` (then with a leading ``.``/``[``, or empty) when given."""
    if within is not None:
        if [str(p) for p in loc[:2]] == within.split("."):
            rest = _render_loc(loc[2:])
            return "" if not rest else (rest if rest.startswith("[") else "." + rest)
        return ": " + _render_loc(loc)
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out
