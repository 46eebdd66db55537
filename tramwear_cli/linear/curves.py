"""The fine E(f) curves that ``solver.method: linear`` keeps in each case's settled-state
file (``settled/<case_id>.npz``, arrays ``linear.curve_<wheel>_*``); read without loading
the simulation (``tramwear etc`` draws them under the integer-order points)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tramwear_cli.wheels import WHEELS

CURVE_COLUMNS = ("case_id", "wheel", "order", "frequency_hz", "evolution_tendency")


def curves_from(arrays, case_id: str = "", prefix: str = "") -> pd.DataFrame:
    """Rows (case_id, wheel, order, frequency_hz, evolution_tendency) of the stored curves;
    ``arrays`` maps ``prefix + "curve_<wheel>_<column>"`` to arrays."""
    frames = []
    for wheel in WHEELS:
        key = f"{prefix}curve_{wheel}_frequency_hz"
        if key in arrays:
            frames.append(pd.DataFrame({
                "case_id": case_id, "wheel": wheel, "order": np.asarray(arrays[f"{prefix}curve_{wheel}_order"]),
                "frequency_hz": np.asarray(arrays[key]),
                "evolution_tendency": np.asarray(arrays[f"{prefix}curve_{wheel}_evolution_tendency"])}))
    return pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=list(CURVE_COLUMNS))


def read_curves(settled_path: Path, case_id: str) -> pd.DataFrame:
    """The curves of one settled-state file (empty for a time-domain case)."""
    path = Path(settled_path)
    if not path.is_file():
        return pd.DataFrame(columns=list(CURVE_COLUMNS))
    with np.load(path) as d:
        return curves_from(d, case_id, prefix="linear.")
