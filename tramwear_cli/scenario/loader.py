"""Load a scenario file, apply ``--set`` overrides, expand the sweep into resolved cases.

Every user error becomes a ``ScenarioError`` whose message names the file (or the
override), the key path, the bad value and what is allowed.
"""

from __future__ import annotations

import copy
import difflib
import hashlib
import itertools
import json
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError

from tramwear_cli.scenario.schema import LEAF_KEYS, SECTIONS, TOP_LEVEL_KEYS, CaseModel, case_speed_mps
from tramwear_cli.scenario.values import RAIL_PROFILES, UNSWEEPABLE_KEYS, WHEEL_PROFILES
from tramwear_cli.track.speed import DEFAULT_LATERAL_ACCELERATION_MPS2

CASE_ID_LENGTH = 12
"""Hex digits of the case id (a prefix of a SHA-256)."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_PROFILE_KEYS = {"contact.wheel_profile": WHEEL_PROFILES, "contact.rail_profile": RAIL_PROFILES}
# Keys that choose work units, not the physics of a case: left out of the case id, so that
# running more orders or wheels later reuses (resumes) the units already computed. The
# measured OOR is the input of `tramwear evolve`; the ETC units impose their own harmonic.
_UNIT_KEYS = ("excitation.orders", "excitation.wheels", "excitation.oor_file")
_WEAR_MAP_KEY = "contact.wear_map"
_BUILTIN_WEAR_MAPS = ("jendel",)
# Keys added after stores existed: left out of the case id while at their default, so that
# the ids (and stores) of earlier scenarios stay valid.
_ID_DEFAULTS = {"contact.wear_map": "jendel", "contact.wear_map_velocity_ramp_mps": 0.1,
                "contact.wear_map_pressure_ramp": 0.1, "solver.force_grid": None, "solver.wear_sample_mm": 0.0}
"""Keys left out of the case id at these values: the values that give the results of before
the key existed, bit for bit, so those ids (and the stores made with them) stay. A new
default that changes the results (``solver.wear_sample_mm`` 1 mm) enters the id."""
_RAIL_SUPPORT_LEAVES = ("support",) + tuple(
    leaf for leaf in SECTIONS["track"].model_fields if leaf.startswith(("rail_", "support_")))
"""Keys of the elastic track (``track.support`` and its values): on a rigid track they act on
nothing and stay out of the case id, so the ids of rigid-track cases stay those of before."""
_SUPPORT_DAMPING_LEAVES = {"viscous": ("support_damping_vertical_n_s_per_m", "support_damping_lateral_n_s_per_m"),
                           "hysteretic": ("support_loss_factor",)}
"""The elastic track's keys that act with one ``track.support_damping_model`` only: with the
other they stay out of the case id, and giving them where no elastic case uses them is an error."""


class ScenarioError(ValueError):
    """A user error in a scenario file or an override; the message says what and where."""


@dataclass(frozen=True)
class Case:
    """One fully resolved case of a scenario (all defaults filled, speed resolved)."""

    case_id: str
    """Short stable hash of the resolved case (without the orders and excited wheels)."""
    parameters: dict[str, Any]
    """The swept dotted keys and their values in this case (labels, etc.parquet columns)."""
    data: dict[str, Any] = field(repr=False)

    def to_dict(self) -> dict[str, Any]:
        """Nested plain dict of the case plus ``case_id``; ``operation.speed_mps`` resolved (m/s)."""
        out = copy.deepcopy(self.data)
        out["case_id"] = self.case_id
        return out

    @property
    def orders(self) -> list[int]:
        return list(self.data["excitation"]["orders"])

    @property
    def wheels(self) -> list[str]:
        return list(self.data["excitation"]["wheels"])

    @property
    def speed_mps(self) -> float:
        return float(self.data["operation"]["speed_mps"])

    def label(self) -> str:
        """Short human label: the swept parameters, or the case id when nothing is swept."""
        if not self.parameters:
            return self.case_id
        return ", ".join(f"{k}={_show(v)}" for k, v in self.parameters.items())


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: a base case and a sweep, expanded into cases."""

    name: str
    description: str
    path: Path | None
    base: dict[str, Any] = field(repr=False)
    """Base case with every default filled in (before the sweep)."""
    sweep: dict[str, list[Any]]
    """Dotted key -> values; the Cartesian product gives the cases (first key slowest)."""
    overrides: tuple[str, ...]
    """The ``key=value`` overrides applied, as given."""
    _cases: tuple[Case, ...] = field(repr=False)

    def cases(self) -> list[Case]:
        return list(self._cases)

    @property
    def hash(self) -> str:
        """SHA-256 of the resolved scenario (name, base with defaults, sweep)."""
        return hashlib.sha256(_canonical(self.to_dict()).encode()).hexdigest()

    def to_dict(self) -> dict[str, Any]:
        """The resolved scenario as a plain dict, loadable again by ``load_scenario``."""
        out: dict[str, Any] = {"name": self.name}
        if self.description:
            out["description"] = self.description
        out["base"] = copy.deepcopy(self.base)
        if self.sweep:
            out["sweep"] = copy.deepcopy(self.sweep)
        return out

    def to_yaml(self) -> str:
        """The resolved scenario as YAML text (UTF-8 characters as they are, e.g. m/s², not escaped)."""
        return yaml.safe_dump(self.to_dict(), sort_keys=False, default_flow_style=None, allow_unicode=True)


def load_scenario(path: Path | str, overrides: Sequence[str] = ()) -> Scenario:
    """Read, validate and expand the scenario file ``path``.

    ``overrides`` are ``key=value`` strings as given to ``tramwear run --set``: ``key`` is a
    dotted key of the base case (``vehicle.axle_stiffness_factor``), ``value`` is read as
    YAML (``1.5``, ``null``, ``[A, B]``). Overriding a swept key pins it and removes it from
    the sweep. Raises ``ScenarioError`` on any user error.
    """
    path = Path(path)
    raw = _read_yaml(path)
    return scenario_from_dict(raw, source=str(path), base_dir=path.parent, overrides=overrides, path=path)


def scenario_from_dict(
    raw: Any,
    *,
    source: str = "<scenario>",
    base_dir: Path | None = None,
    overrides: Sequence[str] = (),
    path: Path | None = None,
) -> Scenario:
    """Validate and expand a scenario given as a dict (``load_scenario`` without the file)."""
    base_dir = Path.cwd() if base_dir is None else base_dir
    if not isinstance(raw, dict):
        raise ScenarioError(f"{source}: a scenario must be a mapping with keys {', '.join(TOP_LEVEL_KEYS)}")
    for key in raw:
        if key not in TOP_LEVEL_KEYS:
            raise ScenarioError(f"{source}: {_unknown_key(str(key), TOP_LEVEL_KEYS)}")
    name = raw.get("name")
    if not isinstance(name, str) or not _NAME.match(name):
        raise ScenarioError(
            f"{source}: name: {name!r} is not a valid scenario name; it is required and names the "
            "result folder: letters, digits, '_', '.', '-', starting with a letter or digit"
        )
    description = raw.get("description") or ""
    if not isinstance(description, str):
        raise ScenarioError(f"{source}: description: must be text, got {description!r}")
    base = _mapping(raw.get("base"), f"{source}: base")
    sweep = _mapping(raw.get("sweep"), f"{source}: sweep")
    for section, value in base.items():
        if section not in SECTIONS:
            raise ScenarioError(f"{source}: base: {_unknown_key(str(section), tuple(SECTIONS))}")
        _mapping(value, f"{source}: base.{section}")
    base = copy.deepcopy(base)
    sweep = {str(k): v for k, v in sweep.items()}

    overridden: dict[str, str] = {}  # dotted key -> the override text, for messages
    for text in overrides:
        key, value = _parse_override(text)
        _check_leaf_key(key, f"--set {text}")
        section, leaf = key.split(".")
        if key in _PROFILE_KEYS and isinstance(value, str) and value not in _PROFILE_KEYS[key]:
            value = str(Path(value).expanduser().resolve())  # override paths are relative to the cwd
        if key == _WEAR_MAP_KEY and isinstance(value, str) and value not in _BUILTIN_WEAR_MAPS:
            value = str(Path(value).expanduser().resolve())
        if key == "excitation.oor_file" and isinstance(value, dict):
            value = {w: str(Path(f).expanduser().resolve()) if isinstance(f, str) else f for w, f in value.items()}
        base.setdefault(section, {})[leaf] = value
        sweep.pop(key, None)
        overridden[key] = f"--set {text}"

    for key, values in sweep.items():
        where = f"{source}: sweep.{key}"
        _check_leaf_key(key, where)
        if key in UNSWEEPABLE_KEYS:
            raise ScenarioError(
                f"{where}: {key} cannot be swept: orders and excited wheels are expanded into work "
                "units of every case anyway; list them in base.excitation instead"
            )
        if not isinstance(values, list) or not values:
            raise ScenarioError(f"{where}: must be a non-empty list of values, got {values!r}")
        seen = [_canonical(v) for v in values]
        if len(set(seen)) != len(seen):
            raise ScenarioError(f"{where}: values repeat in {values!r}; each case must differ")

    def locate(loc: tuple) -> str:
        dotted = ".".join(str(p) for p in loc[:2])
        if dotted in overridden:
            return f"{overridden[dotted]}: {_render_loc(loc)}"
        return f"{source}: base.{_render_loc(loc)}"

    base_model = _validate(base, locate)

    # Each swept value on its own first, so that an error names the value exactly.
    for key, values in sweep.items():
        section, leaf = key.split(".")
        for i, value in enumerate(values):
            trial = copy.deepcopy(base)
            trial.setdefault(section, {})[leaf] = value
            _validate(trial, lambda loc, i=i, key=key: f"{source}: sweep.{key}[{i}]{_render_loc(loc, key)}")

    cases: list[Case] = []
    seen_ids: dict[str, dict[str, Any]] = {}
    keys = list(sweep)
    for combo in itertools.product(*(sweep[k] for k in keys)) if keys else [()]:
        parameters = dict(zip(keys, combo))
        merged = copy.deepcopy(base)
        for key, value in parameters.items():
            section, leaf = key.split(".")
            merged.setdefault(section, {})[leaf] = value
        where = source if not parameters else f"{source}: case {_show_parameters(parameters)}"
        model = _validate(merged, lambda loc, where=where: f"{where}: {_render_loc(loc)}")
        data = _resolve(model, where if parameters else f"{source}: base", base_dir, overridden)
        case = Case(case_id=_case_id(data), parameters=parameters, data=data)
        if case.case_id in seen_ids:
            raise ScenarioError(
                f"{source}: the cases {_show_parameters(seen_ids[case.case_id])} and "
                f"{_show_parameters(parameters)} are identical after resolution"
            )
        seen_ids[case.case_id] = parameters
        cases.append(case)

    _check_support_damping_keys(base, sweep, overridden, cases, source)
    base_dict = _plain(base_model.model_dump())
    return Scenario(
        name=name,
        description=description.strip(),
        path=path,
        base=base_dict,
        sweep={k: list(v) for k, v in sweep.items()},
        overrides=tuple(overrides),
        _cases=tuple(cases),
    )


# --------------------------------------------------------------------------------------------
# resolution of one case


def _resolve(model: CaseModel, where: str, base_dir: Path, overridden: dict[str, str]) -> dict[str, Any]:
    data = _plain(model.model_dump())

    def at(key: str, *causes: str) -> str:
        """Where to point an error on ``key``: the overrides among ``key`` and the other keys
        that ``causes`` it, if any (the override is what the user just typed), else the file."""
        named = [overridden[k] for k in (key, *causes) if k in overridden]
        if named:
            return f"{'; '.join(named)}: {key}"
        return f"{where}.{key}" if where.endswith(": base") else f"{where}: {key}"

    for key, names in _PROFILE_KEYS.items():
        section, leaf = key.split(".")
        value = data[section][leaf]
        if value in names:
            continue
        candidate = Path(value).expanduser()
        candidate = candidate if candidate.is_absolute() else base_dir / candidate
        if not candidate.is_file():
            raise ScenarioError(
                f"{at(key)}: {value!r} is neither a named profile ({', '.join(names)}) nor an "
                f"existing profile file (looked for {candidate})"
            )
        data[section][leaf] = str(candidate.resolve())

    _resolve_wear_map(data, at, base_dir)
    _resolve_oor_files(data, at, base_dir)

    track, op = data["track"], data["operation"]
    radius, accel, speed_kmh = track["curve_radius_m"], op["lateral_acceleration_mps2"], op["speed_kmh"]
    if accel is not None and speed_kmh is not None:
        speed_keys = ("operation.speed_kmh", "operation.lateral_acceleration_mps2")
        given = [k for k in speed_keys if k in overridden]
        hint = f"; add --set {speed_keys[1 - speed_keys.index(given[0])]}=null" if len(given) == 1 else ""
        raise ScenarioError(
            f"{at('operation', 'operation.speed_kmh', 'operation.lateral_acceleration_mps2')}: give either "
            f"speed_kmh ({_show(speed_kmh)}) or lateral_acceleration_mps2 ({_show(accel)}), not both{hint}"
        )
    if radius is None:
        if speed_kmh is None:
            raise ScenarioError(
                f"{at('operation.speed_kmh', 'track.curve_radius_m')}: straight track (track.curve_radius_m: null) "
                "needs operation.speed_kmh, e.g. speed_kmh: 22.5; a lateral acceleration sets no speed there"
            )
    if speed_kmh is None:
        op["lateral_acceleration_mps2"] = DEFAULT_LATERAL_ACCELERATION_MPS2 if accel is None else accel
    op["speed_mps"] = case_speed_mps(model.track, model.operation)

    bins, highest = data["solver"]["circumferential_bins"], max(data["excitation"]["orders"])
    if bins <= 2 * highest:
        raise ScenarioError(
            f"{at('solver.circumferential_bins', 'excitation.orders')}: {bins} bins cannot resolve order {highest}; "
            f"need more than {2 * highest} (Nyquist), e.g. {max(720, 16 * highest)}"
        )
    return data


def _check_support_damping_keys(base: dict, sweep: dict, overridden: dict[str, str], cases: list[Case],
                                source: str) -> None:
    """A damping key of the elastic track that the user gives must act in some case: the
    dashpots only with ``support_damping_model: viscous``, the loss factor only with
    ``hysteretic`` (a scenario without an elastic case is left alone, as for the other
    support keys on a rigid track)."""
    tracks = [case.data["track"] for case in cases if case.data["track"]["support"] == "elastic"]
    if not tracks:
        return
    used = {track["support_damping_model"] for track in tracks}
    given = set(base.get("track", {})) | {key.split(".", 1)[1] for key in sweep if key.startswith("track.")}
    for model, leaves in _SUPPORT_DAMPING_LEAVES.items():
        for leaf in leaves:
            if leaf not in given or model in used:
                continue
            key = f"track.{leaf}"
            where = (f"{overridden[key]}: {key}" if key in overridden else
                     f"{source}: {'sweep' if key in sweep else 'base'}.{key}")
            raise ScenarioError(
                f"{where}: applies only with track.support_damping_model: {model}, but the elastic "
                f"track here is {', '.join(sorted(used))}; remove the key or set track.support_damping_model: {model}")


def _input_path(value: str, base_dir: Path) -> Path:
    """A file named in a scenario: ``~`` expanded, relative paths relative to the scenario."""
    candidate = Path(value).expanduser()
    return candidate if candidate.is_absolute() else base_dir / candidate


def _resolve_wear_map(data: dict[str, Any], at, base_dir: Path) -> None:
    """A wear-map file: resolved to an absolute path and read once, so that its errors are
    scenario errors (file and line) before anything runs."""
    from tramwear_cli.wear.map_file import WearMapFileError, read_wear_map_file

    contact = data["contact"]
    value = contact["wear_map"]
    if value in _BUILTIN_WEAR_MAPS:
        return
    candidate = _input_path(value, base_dir)
    if not candidate.is_file():
        raise ScenarioError(
            f"{at(_WEAR_MAP_KEY)}: {value!r} is neither a built-in wear map ({', '.join(_BUILTIN_WEAR_MAPS)}) nor "
            f"an existing wear-map file (looked for {candidate})"
        )
    try:
        read_wear_map_file(candidate)
    except WearMapFileError as exc:
        raise ScenarioError(f"{at(_WEAR_MAP_KEY)}: {exc}") from None
    contact["wear_map"] = str(candidate.resolve())


def _resolve_oor_files(data: dict[str, Any], at, base_dir: Path) -> None:
    """Measured OOR files per wheel: resolved like profile files and read once (checks)."""
    from tramwear_cli.excitation import OorFileError, read_oor_file

    files = data["excitation"]["oor_file"]
    for wheel, value in files.items():
        candidate = _input_path(value, base_dir)
        if not candidate.is_file():
            raise ScenarioError(f"{at('excitation.oor_file')}.{wheel}: no such OOR file {value!r} (looked for {candidate})")
        try:
            read_oor_file(candidate)
        except OorFileError as exc:
            raise ScenarioError(f"{at('excitation.oor_file')}.{wheel}: {exc}") from None
        files[wheel] = str(candidate.resolve())


def _case_id(data: dict[str, Any]) -> str:
    ident = copy.deepcopy(data)
    if ident.get("solver", {}).get("method") == "time":
        del ident["solver"]["method"]   # the default: case ids from before the key existed stay
    for key in _UNIT_KEYS:
        section, leaf = key.split(".")
        del ident[section][leaf]
    for key, default in _ID_DEFAULTS.items():
        section, leaf = key.split(".")
        if ident[section][leaf] == default:
            del ident[section][leaf]
    track = ident["track"]
    if track.get("support", "rigid") == "rigid":
        for leaf in _RAIL_SUPPORT_LEAVES:
            track.pop(leaf, None)
    else:
        damping_model = track.get("support_damping_model", "viscous")
        for model, leaves in _SUPPORT_DAMPING_LEAVES.items():
            if model != damping_model:
                for leaf in leaves:
                    track.pop(leaf, None)
        if damping_model == "viscous":   # the only model before the key existed: those ids stay
            track.pop("support_damping_model", None)
    if ident["contact"].get("wear_map", "jendel") not in _BUILTIN_WEAR_MAPS:
        ident["contact"]["wear_map"] = "sha256:" + hashlib.sha256(Path(ident["contact"]["wear_map"]).read_bytes()).hexdigest()
    for key, names in _PROFILE_KEYS.items():
        section, leaf = key.split(".")
        value = ident[section][leaf]
        if value not in names:  # a file: its content identifies it, not where it lies
            ident[section][leaf] = "sha256:" + hashlib.sha256(Path(value).read_bytes()).hexdigest()
    return hashlib.sha256(_canonical(ident).encode()).hexdigest()[:CASE_ID_LENGTH]


# --------------------------------------------------------------------------------------------
# helpers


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


def _mapping(value: Any, where: str) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a mapping of keys to values, got {value!r}")
    return value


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
