"""The case id: a short hash of the resolved case that stays the same for the same physics.
Keys that choose work units, and keys added later while at the value that gives the old
results, stay out of it, so that stores made before keep their ids; files enter by their
content."""

from __future__ import annotations

import copy
import hashlib
from pathlib import Path
from typing import Any

from tramwear_cli.scenario.resolution import _BUILTIN_WEAR_MAPS, _PROFILE_KEYS, _SUPPORT_DAMPING_LEAVES
from tramwear_cli.scenario.schema import SECTIONS, resolved_transient_s
from tramwear_cli.scenario.value_forms import _canonical

CASE_ID_LENGTH = 12
"""Hex digits of the case id (a prefix of a SHA-256)."""

# Keys that choose work units, not the physics of a case: left out of the case id, so that
# running more orders or wheels later reuses (resumes) the units already computed. The
# measured OOR is the input of `tramwear evolve`; the ETC units impose their own harmonic.
_UNIT_KEYS = ("excitation.orders", "excitation.wheels", "excitation.oor_file")
# Keys added after stores existed: left out of the case id while at their default, so that
# the ids (and stores) of earlier scenarios stay valid.
_ID_DEFAULTS = {"contact.wear_map": "jendel", "contact.wear_map_velocity_ramp_mps": 0.1,
                "contact.wear_map_pressure_ramp": 0.1, "solver.force_grid": None, "solver.wear_sample_mm": 0.0,
                "solver.contact_damping": "explicit", "solver.auto_time_step_max_s": 8.0e-5,
                "solver.unit_start": "rest", "solver.wear_wheels": "all",
                "track.gauge_mm": 1435.0, "track.gauge_measuring_depth_mm": 10.0, "track.inclination": 0.0,
                "vehicle.flange_back_mm": 1380.0, "vehicle.axle_yaw_misalignment_mrad": [0.0, 0.0],
                "contact.young_modulus_gpa": 210.0,
                "contact.poisson_ratio": 0.3}
"""Keys left out of the case id at these values: the values that give the results of before
the key existed, bit for bit, so those ids (and the stores made with them) stay. A new
default that changes the results (``solver.wear_sample_mm`` 1 mm) enters the id."""
_PARAMETER_DEFAULTS = {leaf: field.default for leaf, field in SECTIONS["parameters"].model_fields.items()}
"""The ``parameters`` section (added after stores existed): each key at the generic tram's
value stays out of the id, and the section with it when all are, so that the ids of earlier
scenarios stay; a changed parameter enters the id."""
_RAIL_SUPPORT_LEAVES = ("support",) + tuple(
    leaf for leaf in SECTIONS["track"].model_fields if leaf.startswith(("rail_", "support_")))
"""Keys of the elastic track (``track.support`` and its values): on a rigid track they act on
nothing and stay out of the case id, so the ids of rigid-track cases stay those of before."""


def _case_id(data: dict[str, Any]) -> str:
    ident = copy.deepcopy(data)
    if ident.get("solver", {}).get("method") == "time":
        del ident["solver"]["method"]   # the default: case ids from before the key existed stay
    for key in _UNIT_KEYS:
        section, leaf = key.split(".")
        del ident[section][leaf]
    solver = ident["solver"]
    if solver.get("transient_s") == "auto":   # enters as the wait it resolves to (0.2 s at rest: the ids of before)
        solver["transient_s"] = resolved_transient_s("auto", solver.get("unit_start", "linear"))
    for key, default in _ID_DEFAULTS.items():
        section, leaf = key.split(".")
        if ident[section][leaf] == default:
            del ident[section][leaf]
    if ident["solver"]["time_step_s"] != "auto":
        ident["solver"].pop("auto_time_step_max_s", None)   # acts on nothing then
    if ident["solver"].get("method") == "linear":
        ident["solver"].pop("wear_wheels", None)   # the linear rows give every wheel's wear
    parameters = ident.pop("parameters", {})
    changed = {leaf: v for leaf, v in parameters.items() if _PARAMETER_DEFAULTS.get(leaf, object()) != v}
    if changed:
        ident["parameters"] = changed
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
