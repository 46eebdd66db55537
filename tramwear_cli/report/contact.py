"""The contact situation of each case: patches per wheel and where they sit on the profile.

Two sources, both written by ``tramwear run``:

- the unit rows' contact statistics over the recording window (``patches_mean``,
  ``patches_max``, ``normal_force_*_n``, force-weighted mean creepages and spin), taken from
  the runs in which the wheel carries no OOR of its own or, failing that, from its own runs;
  the OOR is 1 µm, so these differ from the settled state only by the small dynamic response;
- the settled state ``settled/<case_id>.npz`` (``patches``: per wheel and patch the record of
  ``simulation.records``), which gives each patch's lateral position on
  the wheel and rail profiles (docs/conventions.md §1: ``s`` + towards the field side, the
  flange at negative ``s``), its contact angle, normal force and semi-axes.

Each patch is named by its contact angle δ (docs/conventions.md §1) with the rule that decides
which patches wear the running surface (``tramwear_cli.profiles.regions``, docs/contact.md
§1.4): ``tread`` below 10°, ``flange root`` up to 5° below the flank angle (65° for the 70°
flank of the shipped wheels), ``flank`` above.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from tramwear_cli.profiles.parametric import FLANK_ANGLE_DEG
from tramwear_cli.profiles.regions import patch_region
from tramwear_cli.wheels import WHEELS
from tramwear_cli.simulation.records import wheel_patches

SHIPPED_FLANK_ANGLE_RAD = math.radians(FLANK_ANGLE_DEG)  # the shipped (parametric) wheels'

WHEEL_COLUMNS = ["case_id", "wheel", "patches_mean", "patches_max", "normal_force_mean_n",
                 "normal_force_min_n", "normal_force_max_n", "creepage_x_mean", "creepage_y_mean",
                 "spin_mean_1pm", "rolling_radius_m", "source"]
PATCH_COLUMNS = ["case_id", "wheel", "patch", "region", "contact_angle_deg", "s_wheel_mm", "s_rail_mm",
                 "normal_force_n", "semi_axis_a_mm", "semi_axis_b_mm", "max_pressure_mpa",
                 "creepage_x", "creepage_y", "spin_1pm"]


_MAX_COLUMNS = ("patches_max", "normal_force_max_n")
_MIN_COLUMNS = ("normal_force_min_n",)


def contact_region(contact_angle_rad: float, flank_angle_rad: float = SHIPPED_FLANK_ANGLE_RAD) -> str:
    """``tread``, ``flange root`` or ``flank`` from the contact angle (module docstring)."""
    return patch_region(contact_angle_rad, flank_angle_rad)


def wheel_statistics(rows: pd.DataFrame) -> pd.DataFrame:
    """Contact statistics per case and wheel from the unit rows (module docstring) over the ok
    runs in which the wheel is not excited (``source = "passive runs"``), else over its own
    runs (``"own runs"``): the median of the means, the smallest minimum and the largest
    maximum. Columns :data:`WHEEL_COLUMNS`."""
    out = []
    if rows.empty:
        return pd.DataFrame(columns=WHEEL_COLUMNS)
    ok = rows[rows["status"] == "ok"]
    stats = [c for c in WHEEL_COLUMNS if c not in ("case_id", "wheel", "source")]
    for (case_id, wheel), part in ok.groupby(["case_id", "wheel"], sort=False):
        passive = part[part["excited_wheel"] != wheel]
        use, source = (passive, "passive runs") if len(passive) else (part, "own runs")
        row = {"case_id": case_id, "wheel": wheel, "source": source}
        for c in stats:
            values = use[c].astype(float)
            row[c] = float(values.max() if c in _MAX_COLUMNS else values.min() if c in _MIN_COLUMNS
                           else values.median())
        out.append(row)
    frame = pd.DataFrame(out, columns=WHEEL_COLUMNS)
    rank = {w: i for i, w in enumerate(WHEELS)}
    return frame.sort_values("wheel", key=lambda s: s.map(rank), kind="stable").reset_index(drop=True)


def settled_patches(path, case_id: str) -> pd.DataFrame | None:
    """Patches of the settled state of a case (columns :data:`PATCH_COLUMNS`, SI converted to
    mm, MPa and degrees), or None when the file is absent or holds no patch record (e.g. a
    store written by a work module that keeps only the baseline)."""
    try:
        with np.load(path) as data:
            if "patches" not in data.files or "n_patches" not in data.files:
                return None
            patches, n_patches = data["patches"], data["n_patches"]
    except (FileNotFoundError, OSError, ValueError):
        return None
    out = []
    for w, wheel in enumerate(WHEELS[: patches.shape[0]]):
        for k, r in enumerate(wheel_patches(patches, n_patches, w)):
            out.append({
                "case_id": case_id, "wheel": wheel, "patch": k + 1,
                "region": contact_region(r["contact_angle_rad"]),
                "contact_angle_deg": math.degrees(r["contact_angle_rad"]),
                "s_wheel_mm": 1e3 * r["s_wheel_m"], "s_rail_mm": 1e3 * r["s_rail_m"],
                "normal_force_n": r["normal_force_n"], "semi_axis_a_mm": 1e3 * r["semi_axis_a_m"],
                "semi_axis_b_mm": 1e3 * r["semi_axis_b_m"], "max_pressure_mpa": 1e-6 * r["max_pressure_pa"],
                "creepage_x": r["creepage_x"], "creepage_y": r["creepage_y"], "spin_1pm": r["spin_1pm"],
            })
    return pd.DataFrame(out, columns=PATCH_COLUMNS)


def baseline_wear_per_revolution(path) -> dict[str, float] | None:
    """Mean wear depth per revolution (m) of each wheel in the no-OOR baseline run of the
    settled state (``baseline_wear``: wheel × circumferential bins, per revolution), or None
    when the settled file is absent or has no baseline record. The ETC uses only the
    fluctuation at order θ; the mean is the wear rate itself, a plausibility check of the
    wear model (docs/design.md §2 step 4: "mean wear is irrelevant" to E, not to the engineer)."""
    try:
        with np.load(path) as data:
            if "baseline_wear" not in data.files:
                return None
            wear = np.asarray(data["baseline_wear"], dtype=float)
    except (FileNotFoundError, OSError, ValueError):
        return None
    return {wheel: float(np.mean(wear[w])) for w, wheel in enumerate(WHEELS[: wear.shape[0]])}


def wear_mm_per_1000_km(depth_per_revolution_m: float, rolling_radius_m: float) -> float:
    """Radius loss (mm) over 1000 km at a mean depth per revolution: 1e6 m / (2π r)
    revolutions (docs/references.md §6.1, one revolution rolls 2π r)."""
    return 1e3 * depth_per_revolution_m * 1.0e6 / (2.0 * math.pi * rolling_radius_m)


def describe_wheel(patches: pd.DataFrame | None, wheel: str) -> str:
    """One line per wheel for the summary, e.g. ``2 patches: flange (69°, s = -38 mm,
    28.7 kN) + tread (2°, s = -2 mm, 33.9 kN)``; ``no contact`` or ``not recorded``."""
    if patches is None:
        return "settled state not recorded"
    part = patches[patches["wheel"] == wheel]
    if part.empty:
        return "no contact"
    items = [f"{r.region} ({r.contact_angle_deg:.0f}°, s = {r.s_wheel_mm:+.0f} mm, {r.normal_force_n / 1e3:.1f} kN)"
             for r in part.sort_values("s_wheel_mm").itertuples()]
    n = len(items)
    return f"{n} patch{'es' if n > 1 else ''}: " + " + ".join(items)
