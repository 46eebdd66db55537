"""Wear-map files: a user's wear-coefficient table k(p/H, v_s) (docs/wear_and_etc.md §1).

Format (text; ``#`` starts a comment, blank lines are ignored, numbers are separated by
whitespace, commas or semicolons)::

    interpolation: steps          # steps (regions with edges) | linear (nodes)
    scale: 1e-4                   # optional: every k below is multiplied by this
    velocity_mps: 0  0.2  0.7     # sliding-velocity axis (m/s), increasing from 0
    0.0   3    35   3             # one row per p/H value (increasing from 0):
    0.8   350  350  350           #   p/H, then k for each velocity

With ``steps`` the axis values are the lower edges of the regions (the example is Jendel's
map, the default of ``wear.wear_map.WearMap``); a point on an edge belongs to the lower region.
With ``linear`` they are nodes of a bilinear interpolation (k constant beyond the last
node). k is dimensionless (Archard: V = k N s / H).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from tramwear_cli.textfile import data_lines, fields, is_number

from tramwear_cli.wear.wear_map import TABLE_INTERPOLATIONS, TableWearMap

_KEYS = ("interpolation", "scale", "velocity_mps")


class WearMapFileError(ValueError):
    """A malformed wear-map file; the message names the file and line."""


def read_wear_map_file(path, *, velocity_smoothing_mps: float = 0.0,
                       pressure_smoothing_ratio: float = 0.0) -> TableWearMap:
    """Read a wear-map file into a :class:`TableWearMap` (format: module docstring).

    The smoothing widths apply to ``steps`` maps. Raises :class:`WearMapFileError` naming
    the file and line for unknown directives, non-numbers, NaN/inf, negative k, axes that do
    not increase from 0, and rows of the wrong length.
    """
    path = Path(path)
    directives: dict[str, tuple[str, int]] = {}
    ratios, rows, lines = [], [], []
    for lineno, body in data_lines(path, "wear-map file", WearMapFileError):
        key, colon, rest = body.partition(":")
        if colon and not _numbers_only(key):
            key = key.strip()
            if key not in _KEYS:
                raise WearMapFileError(f"{path}:{lineno}: unknown directive {key!r}; allowed: {', '.join(_KEYS)}")
            if key in directives:
                raise WearMapFileError(f"{path}:{lineno}: {key} repeats line {directives[key][1]}")
            directives[key] = (rest.strip(), lineno)
            continue
        if "velocity_mps" not in directives:
            raise WearMapFileError(f"{path}:{lineno}: a table row before the 'velocity_mps:' axis line")
        values = _numbers(body, path, lineno)
        rows.append(values[1:])
        ratios.append(values[0])
        lines.append(lineno)
    for key in ("interpolation", "velocity_mps"):
        if key not in directives:
            raise WearMapFileError(f"{path}: missing the '{key}:' line (format: docs/wear_and_etc.md §1)")
    interpolation, where = directives["interpolation"]
    if interpolation not in TABLE_INTERPOLATIONS:
        raise WearMapFileError(
            f"{path}:{where}: interpolation {interpolation!r} is not allowed; allowed: {', '.join(TABLE_INTERPOLATIONS)}"
        )
    scale = 1.0
    if "scale" in directives:
        text_scale, where = directives["scale"]
        (scale,) = _numbers(text_scale, path, where, count=1)
        if not scale > 0.0:
            raise WearMapFileError(f"{path}:{where}: scale {scale:g} must be > 0")
    text_v, where_v = directives["velocity_mps"]
    velocities = _numbers(text_v, path, where_v)
    _check_axis(velocities, path, where_v, "velocity_mps", "m/s")
    if not rows:
        raise WearMapFileError(f"{path}: no table rows (p/H, then one k per velocity)")
    for values, lineno in zip(rows, lines):
        if len(values) != len(velocities):
            raise WearMapFileError(
                f"{path}:{lineno}: {len(values)} coefficients for {len(velocities)} velocities; a row is p/H, "
                "then one k per velocity"
            )
        negative = [v for v in values if v < 0.0]
        if negative:
            raise WearMapFileError(f"{path}:{lineno}: wear coefficient {negative[0]:g} must be >= 0")
    for k in range(1, len(ratios)):
        if ratios[k] <= ratios[k - 1]:
            raise WearMapFileError(f"{path}:{lines[k]}: p/H must increase ({ratios[k - 1]:g} then {ratios[k]:g})")
    if ratios[0] != 0.0:
        raise WearMapFileError(f"{path}:{lines[0]}: the first row must be at p/H = 0, got {ratios[0]:g}")
    return TableWearMap(
        pressure_ratios=tuple(ratios),
        velocities_mps=tuple(velocities),
        k=tuple(tuple(v * scale for v in row) for row in rows),
        interpolation=interpolation,
        velocity_smoothing_mps=velocity_smoothing_mps,
        pressure_smoothing_ratio=pressure_smoothing_ratio,
        source=str(path),
    )


def _numbers_only(text: str) -> bool:
    return all(is_number(p) for p in fields(text))


def _numbers(body: str, path: Path, where: int, count: int | None = None) -> list[float]:
    parts = fields(body)
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise WearMapFileError(f"{path}:{where}: not a number in {body!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise WearMapFileError(f"{path}:{where}: NaN or infinite value in {body!r}")
    if count is not None and len(values) != count:
        raise WearMapFileError(f"{path}:{where}: expected {count} number(s), got {body!r}")
    if not values:
        raise WearMapFileError(f"{path}:{where}: expected numbers, got nothing")
    return values


def _check_axis(axis: list[float], path: Path, lineno: int, name: str, unit: str) -> None:
    if axis[0] != 0.0:
        raise WearMapFileError(f"{path}:{lineno}: {name} must start at 0 {unit}, got {axis[0]:g}")
    steps = np.diff(axis)
    if np.any(steps <= 0.0):
        k = int(np.nonzero(steps <= 0.0)[0][0]) + 1
        raise WearMapFileError(f"{path}:{lineno}: {name} must increase ({axis[k - 1]:g} then {axis[k]:g} {unit})")
