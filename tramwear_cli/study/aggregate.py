"""Reduce a result store to its ETC table (``etc.parquet``), figures and dominant orders.

The ETC of a wheel uses only the wear that its own OOR causes on it (rows with
``wheel == excited_wheel``; docs/design.md §2, IRW). The Fourier, phase and tendency math and the
plots belong to ``tramwear_cli.etc``; this module only gathers the rows and adds the
kinematic columns.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from tramwear_cli.wheels import WHEELS
from tramwear_cli.study.store import ResultStore, StoreError, atomic_write_table

NORMALIZE_MODES = ("curve", "joint", "none")
FIGURE_FORMATS = ("png", "pdf", "svg")
CURVE_KEYS = ("scenario", "case_id", "wheel")
"""Columns that identify one ETC curve: one case of one scenario, one (excited) wheel."""

WEAR_IS_BIN_AVERAGE = True
"""The stored wear comes from the conservative circumferential accumulation
(docs/conventions.md §3, ``accumulate_arc_kernel``), i.e. bin averages, while the initial
deviation is sampled at the bin angles; ``evolution_tendency`` corrects the wear's
sinc(πθ/N) attenuation accordingly (tramwear_cli.etc.tendency)."""


def etc_module():
    """The ETC layer (imported lazily: matplotlib is only needed by ``tramwear etc``)."""
    from tramwear_cli import etc

    return etc


def find_stores(paths: Iterable[Path]) -> list[ResultStore]:
    """Each path that is a result store, or the stores directly inside it (a results folder)."""
    stores: list[ResultStore] = []
    for path in paths:
        path = Path(path)
        if not path.exists():
            raise StoreError(f"{path}: no such folder")
        store = ResultStore(path)
        if store.is_store():
            stores.append(store)
            continue
        inner = [ResultStore(p) for p in sorted(path.iterdir()) if p.is_dir() and ResultStore(p).is_store()]
        if not inner:
            raise StoreError(f"{path}: neither a result store (no manifest.json) nor a folder of stores")
        stores.extend(inner)
    return stores


def etc_table(store: ResultStore, normalize: str = "joint") -> pd.DataFrame:
    """One row per (case, excited wheel, order) with the columns of docs/design.md §6.

    ``frequency_hz = v θ / (2π r)`` and ``wavelength_m = 2π r / θ`` with ``r`` the mean
    rolling radius of the wheel (docs/references.md §6.1); ``wear_amplitude_m`` = |Ŵ|, the
    order-θ wear amplitude per revolution. Failed units keep their row with ``status``/``reason`` and NaN
    results. ``etc_normalized`` follows ``normalize`` (jointly over the store's curves, i.e. its
    figure, by default) and ``etc_normalization`` records which; ``evolution_tendency`` is E
    itself whatever the normalisation.
    """
    if normalize not in NORMALIZE_MODES:
        raise ValueError(f"normalize must be one of {', '.join(NORMALIZE_MODES)}, got {normalize!r}")
    etc = etc_module()
    if not store.cases_path.is_file():
        raise StoreError(f"{store.root}: has no cases.parquet; run `tramwear run` into it first")
    cases = store.read_cases()
    scenario = str(cases["scenario"].iloc[0]) if len(cases) else store.root.name
    parameters = parameter_columns(cases)
    rows = unit_rows(store, cases)
    columns = ["scenario", "case_id", *parameters, "wheel", "order", "frequency_hz", "wavelength_m", "speed_mps",
               "rolling_radius_m", "amplitude_m", "wear_amplitude_m", "amplitude_ratio", "phase_deg",
               "evolution_tendency", "etc_normalized", "etc_normalization", "status", "reason", "method"]
    if rows.empty:
        return pd.DataFrame(columns=columns)
    own = rows[rows["wheel"] == rows["excited_wheel"]].reset_index(drop=True)
    out = pd.DataFrame({
        "scenario": scenario,
        "case_id": own["case_id"].astype(str),
        "wheel": own["wheel"].astype(str),
        "order": own["order"].astype("int64"),
        "speed_mps": own["speed_mps"].astype(float),
        "rolling_radius_m": own["rolling_radius_m"].astype(float),
        "amplitude_m": own["amplitude_m"].astype(float),
        "status": own["status"].astype(str),
        "reason": own["reason"].astype(str),
        # units written before the key existed are time-domain ones
        "method": own["method"].fillna("time").replace("", "time").astype(str) if "method" in own else "time",
    })
    ratio, phase, tendency, wear_amplitude = [], [], [], []
    for wear, initial, order, status in zip(own["wear_m"], own["initial_m"], own["order"], own["status"]):
        if status not in ("ok", "nonlinear"):  # nonlinear: computed, shown as not valid
            for values in (ratio, phase, tendency, wear_amplitude):
                values.append(math.nan)
            continue
        result = etc.evolution_tendency(np.asarray(wear, dtype=float), np.asarray(initial, dtype=float), int(order),
                                        wear_is_bin_average=WEAR_IS_BIN_AVERAGE)
        ratio.append(float(result.amplitude_ratio))
        phase.append(float(result.phase_deg))
        tendency.append(float(result.evolution_tendency))
        wear_amplitude.append(float(result.wear_amplitude_m))
    out["amplitude_ratio"] = ratio
    out["phase_deg"] = phase
    out["evolution_tendency"] = tendency
    out["wear_amplitude_m"] = wear_amplitude
    two_pi_r = 2.0 * np.pi * out["rolling_radius_m"]
    out["frequency_hz"] = out["speed_mps"] * out["order"] / two_pi_r
    out["wavelength_m"] = two_pi_r / out["order"]
    out = out.merge(cases[["case_id", *parameters]], on="case_id", how="left")
    out["etc_normalized"] = math.nan
    out["etc_normalization"] = normalize
    ok = out["status"] == "ok"
    if ok.any():
        # joint: over every curve of the store, i.e. of its one figure
        out.loc[ok, "etc_normalized"] = etc.normalize_frame(out[ok], normalize, curve_keys=CURVE_KEYS).to_numpy()
    return out[columns].sort_values(["case_id", "wheel", "order"], key=_case_order(cases)).reset_index(drop=True)


def unit_rows(store: ResultStore, cases: pd.DataFrame | None = None) -> pd.DataFrame:
    """The rows of every unit in the store, whatever run wrote it (the store is the study:
    ``--orders``/``--wheels`` only chose what ran); ``cases`` is not needed for that."""
    return store.read_units()


def parameter_columns(cases: pd.DataFrame) -> list[str]:
    """The swept parameters of the cases table (dotted names)."""
    fixed = {"scenario", "case_id", "label", "speed_mps", "case_json"}
    return [c for c in cases.columns if c not in fixed]


def _case_order(cases: pd.DataFrame):
    rank = {cid: i for i, cid in enumerate(cases["case_id"])}
    wheel_rank = {w: i for i, w in enumerate(WHEELS)}

    def key(column: pd.Series) -> pd.Series:
        if column.name == "case_id":
            return column.map(rank)
        return column.map(wheel_rank) if column.name == "wheel" else column

    return key


def write_etc_table(store: ResultStore, table: pd.DataFrame) -> Path:
    import pyarrow as pa

    atomic_write_table(store.etc_path, pa.Table.from_pandas(table, preserve_index=False))
    return store.etc_path


def draw_etc(table: pd.DataFrame, *, normalize: str, title: str, path: Path, parameters: Sequence[str],
             cases: pd.DataFrame | None = None, x: str = "frequency_hz", store: ResultStore | None = None) -> Path:
    """Draw the ETC figure of one store (all its curves in one figure) and save it to ``path``.
    With the store's ``cases`` table the title names the physical case and the legend what
    differs between the cases (``tramwear_cli.etc.labels``); ``title`` is then the fallback.
    With ``store``, the fine E(f) curves of its linear cases are drawn as thin lines."""
    etc = etc_module()
    ok = table[table["status"] == "ok"]
    curves = linear_curves(store, ok) if store is not None else None
    if cases is not None and len(cases):
        from tramwear_cli.etc.labels import describe_cases_table

        described = describe_cases_table(cases)
        labels = {cid: described.labels.get(cid) or title for cid in cases["case_id"]}  # one case: the scenario
        figure = etc.plot_etc(ok, curve_by="case_id", labels=labels, legend_title=described.legend_title,
                              normalization=normalize, title=described.title or title, x=x, curves=curves)
    else:
        figure = etc.plot_etc(ok, curve_by=list(parameters) or None, normalization=normalize, title=title, x=x,
                              curves=curves)
    (written,) = etc.save_figure(figure, path)
    return written


def linear_curves(store: ResultStore, table: pd.DataFrame) -> pd.DataFrame | None:
    """The stored E(f) curves of the table's ``solver.method: linear`` cases (None if none)."""
    from tramwear_cli.linear.curves import read_curves

    if "method" not in table.columns:
        return None
    ids = pd.unique(table.loc[table["method"] == "linear", "case_id"])
    frames = [read_curves(store.settled_path(cid), cid) for cid in ids]
    frames = [f for f in frames if not f.empty]
    return pd.concat(frames, ignore_index=True) if frames else None


def dominant_orders(table: pd.DataFrame, parameters: Sequence[str], top: int = 3) -> pd.DataFrame:
    """The ``top`` growth peaks (largest E first; the rule of ``tramwear_cli.etc.growth_peaks``,
    shared with the figures and the report) of every curve (case × wheel), with the OOR's
    wavelength on the wheel (mm); ``at_edge`` flags a peak at the first or last order run (the
    true peak may lie outside)."""
    etc = etc_module()
    out = []
    ok = table[table["status"] == "ok"]
    for (case_id, wheel), curve in ok.groupby(["case_id", "wheel"], sort=False):
        peaks = etc.growth_peaks(curve["order"].to_numpy(float), curve["frequency_hz"].to_numpy(float),
                                 curve["evolution_tendency"].to_numpy(float))[:top]
        for peak in peaks:
            row = {"scenario": curve["scenario"].iloc[0], "case_id": case_id}
            row.update({p: curve[p].iloc[0] for p in parameters})
            order = int(round(peak.order))
            at_order = curve[curve["order"] == order]
            wavelength = (float(at_order["wavelength_m"].iloc[0]) if "wavelength_m" in curve and len(at_order)
                          else float("nan"))
            row.update(wheel=wheel, order=order, wavelength_mm=1e3 * wavelength, frequency_hz=peak.frequency_hz,
                       evolution_tendency=peak.value, at_edge=peak.at_edge)
            out.append(row)
    return pd.DataFrame(out, columns=["scenario", "case_id", *parameters, "wheel", "order", "wavelength_mm",
                                      "frequency_hz", "evolution_tendency", "at_edge"])
