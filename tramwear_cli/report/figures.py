"""Figures of the report: ETCs of a sweep (joint normalisation), the speed × order heat map
and the coupled (solid-axle) ETC. Each function returns a matplotlib Figure (not kept in
pyplot's state); :func:`figure_png` renders it for embedding."""

from __future__ import annotations

import io
import math
from typing import Sequence

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from tramwear_cli.etc import plot_etc
from tramwear_cli.etc.labels import describe_cases
from tramwear_cli.etc.plot import STYLE
from tramwear_cli.wheels import WHEELS

DPI = 300
"""Resolution of the PNGs (embedded and in figures/): what a printed page needs; a 7 in wide
figure is 2100 px (the browser scales it to the page width)."""


def figure_png(fig: Figure, dpi: int = DPI) -> bytes:
    """PNG bytes of a figure."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)  # constrained layout already fits the artists
    return buffer.getvalue()


def etc_figure(etc: pd.DataFrame, *, title: str, legend_title: str, cases: dict[str, dict] | None = None,
               scenario: str | None = None) -> Figure:
    """ETC curves of one sweep (or of several compared studies), one panel per wheel, E over
    frequency, jointly normalised over every curve of the figure (docs/design.md §2 step 5) so
    that the amplitudes compare across the sweep. With ``cases`` (case id → resolved case)
    the title names what the cases share (R, v, configuration, friction, ...) and the legend
    what differs (``tramwear_cli.etc.labels``); otherwise ``title`` and the ``label`` column."""
    ok = etc[etc["status"] == "ok"]
    wheels = [w for w in WHEELS if w in set(ok["wheel"])]
    axes = None
    if len(wheels) > 2:  # two panels a row; plot_etc sizes a single row itself
        n_curves = ok.groupby(["scenario", "case_id"]).ngroups
        rows = math.ceil(len(wheels) / 2)
        with matplotlib.rc_context(STYLE):  # the axes take the ETC style when they are made
            fig = Figure(figsize=(7.2, rows * (3.4 + 0.17 * n_curves)), layout="constrained")
            grid = fig.subplots(rows, 2, squeeze=False).ravel()
        for ax in grid[len(wheels):]:
            ax.set_visible(False)
        axes = list(grid[: len(wheels)])
    if cases:
        shown = [dict(cases[cid], case_id=cid) for cid in pd.unique(ok["case_id"]) if cid in cases]
        described = describe_cases(shown, scenario)
        labels = {cid: described.labels.get(cid) or scenario or cid for cid in pd.unique(ok["case_id"])}
        return plot_etc(ok, curve_by="case_id", labels=labels, wheels=wheels, normalization="joint",
                        legend_title=described.legend_title or legend_title, title=described.title or title,
                        axes=axes)
    return plot_etc(ok, curve_by=["label"], wheels=wheels, normalization="joint", legend_title=legend_title,
                    title=title, axes=axes)


def speed_heatmap_figure(etc: pd.DataFrame, *, title: str, mode_lines: Sequence[tuple[float, str]] = ()) -> Figure:
    """Heat map of E over speed (km/h, y) and OOR order (x), one panel per wheel.

    Colours: E jointly normalised over the whole map (max |E| = 1), diverging colour map
    centred at zero (red = growth, blue = decay, white = neutral); missing cells (failed
    units) stay grey. ``mode_lines`` (frequency Hz, name) are drawn as the curves of constant
    excitation frequency θ = 2π r f / v (docs/references.md §6.1) with the wheel's mean rolling
    radius r: a growth band along such a curve is a structural resonance.
    """
    ok = etc[etc["status"] == "ok"].copy()
    scale = float(np.nanmax(np.abs(ok["evolution_tendency"].to_numpy(float)))) if len(ok) else 1.0
    scale = scale if scale > 0 else 1.0
    wheels = [w for w in WHEELS if w in set(etc["wheel"])]
    orders = np.array(sorted(set(etc["order"])), dtype=float)
    speeds = np.array(sorted(set(np.round(etc["speed_mps"].to_numpy(float) * 3.6, 6))), dtype=float)
    fig = Figure(figsize=(max(6.5, 3.9 * len(wheels) + 0.8), 3.4 + 0.25 * math.ceil(len(mode_lines) / 2)),
                 layout="constrained")
    axes = fig.subplots(1, len(wheels), sharey=True, squeeze=False)[0]
    cmap = matplotlib.colormaps["RdBu_r"].with_extremes(bad="0.8")
    mesh = None
    for ax, wheel in zip(axes, wheels):
        grid = np.full((speeds.size, orders.size), np.nan)
        part = ok[ok["wheel"] == wheel]
        for r in part.itertuples():
            i = int(np.argmin(np.abs(speeds - r.speed_mps * 3.6)))
            j = int(np.searchsorted(orders, r.order))
            grid[i, j] = r.evolution_tendency / scale
        mesh = ax.pcolormesh(_edges(orders), _edges(speeds), np.ma.masked_invalid(grid), cmap=cmap,
                             vmin=-1.0, vmax=1.0, shading="flat")
        radius = float(part["rolling_radius_m"].mean()) if len(part) else math.nan
        v_line = np.linspace(speeds.min(), speeds.max(), 100)
        for n, (f, name) in enumerate(mode_lines):
            theta = 2.0 * math.pi * radius * f / (v_line / 3.6)
            inside = (theta >= orders.min() - 0.5) & (theta <= orders.max() + 0.5)
            if not inside.any():
                continue
            ax.plot(theta[inside], v_line[inside], color="black", lw=0.9, ls=("--", ":", "-.", (0, (5, 1, 1, 1)))[n % 4],
                    label=f"{f:.1f} Hz {name}")
        ax.set_xlim(orders.min() - 0.5, orders.max() + 0.5)
        ax.set_xlabel("OOR order θ (–)")
        ax.set_title(wheel.replace("_", " "), loc="left", fontsize=9)
    axes[0].set_ylabel("speed (km/h)")
    if mode_lines:
        handles, labels = axes[0].get_legend_handles_labels()
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 2), frameon=False, fontsize=7.5)
    if mesh is not None:
        bar = fig.colorbar(mesh, ax=list(axes), shrink=0.9)
        bar.set_label(f"E / max|E|  (max|E| = {scale:.3g} per rev.)", fontsize=8)
    fig.suptitle(title, fontsize=9.5)
    return fig


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted centres (midpoints; half a step beyond the ends)."""
    if centres.size == 1:
        return np.array([centres[0] - 0.5, centres[0] + 0.5])
    mid = 0.5 * (centres[1:] + centres[:-1])
    return np.concatenate([[2 * centres[0] - mid[0]], mid, [2 * centres[-1] - mid[-1]]])


COUPLED_LINES = (
    ("own_tendency", "own OOR only (−Re H_ii)", "0.45", "-"),
    ("in_phase_tendency", "same polygon on both wheels, in phase (ψ = 0)", "#0072B2", "-"),
    ("worst_tendency", "worst case over ψ (equal amplitudes)", "#D55E00", ":"),
)


def coupled_figure(coupled: pd.DataFrame, *, title: str, irw: pd.DataFrame | None = None) -> Figure:
    """Coupled ETC of one solid-axle case (``tramwear_cli.etc.coupled.coupled_etc_table``),
    one row of panels per wheelset: for each of its wheels the own-OOR E, E with the same
    polygon in phase on both wheels and the worst case over the relative phase; a third
    panel with the growth of the two coupled modes (eigenvalues of H, the fastest first),
    which belong to the wheelset, not to one wheel. Un-normalised E per revolution, over the
    first wheel's excitation frequency. ``irw``: optional ETC rows (own OOR) of an IRW case
    for comparison (thin black line)."""
    ok = coupled[coupled["status"] == "ok"]
    sets = [s for s in ("front", "rear") if s in set(ok["wheelset"])] + sorted(
        s for s in set(ok["wheelset"]) if s not in ("front", "rear"))
    fig = Figure(figsize=(10.5, 2.9 * len(sets) + 0.8), layout="constrained")
    axes = fig.subplots(len(sets), 3, sharey=True, squeeze=False)
    handles = {}
    n = 0
    for row, name in zip(axes, sets):
        part = ok[ok["wheelset"] == name]
        wheels = [w for w in WHEELS if w in set(part["wheel"])]
        for ax, wheel in zip(row[:2], wheels):
            curve = part[part["wheel"] == wheel].sort_values("order")
            for column, label, colour, style in COUPLED_LINES:
                (line,) = ax.plot(curve["frequency_hz"], curve[column], color=colour, ls=style, marker="o", ms=2.0,
                                  lw=1.2, label=label)
                handles.setdefault(label, line)
            if irw is not None:
                ref = irw[(irw["wheel"] == wheel) & (irw["status"] == "ok")].sort_values("order")
                if len(ref):
                    (line,) = ax.plot(ref["frequency_hz"], ref["evolution_tendency"], color="black", lw=0.8,
                                      label="IRW case, own OOR")
                    handles.setdefault(line.get_label(), line)
            ax.set_title(f"({chr(ord('a') + n)}) {wheel.replace('_', ' ')} wheel", loc="left", fontsize=9)
            n += 1
        ax = row[2]
        first = part[part["wheel"] == wheels[0]].sort_values("order")
        (line,) = ax.plot(first["frequency_hz"], first["mode_tendency"], color="#009E73", ls="--", marker="o", ms=2.0,
                          lw=1.2, label="coupled mode, fastest (−Re λ₁)")
        handles.setdefault(line.get_label(), line)
        (line,) = ax.plot(first["frequency_hz"], first["second_mode_tendency"], color="#009E73", ls=":", lw=1.0,
                          label="coupled mode, second (−Re λ₂)")
        handles.setdefault(line.get_label(), line)
        ax.set_title(f"({chr(ord('a') + n)}) {name} wheelset: coupled modes", loc="left", fontsize=9)
        n += 1
        for ax in row:
            ax.axhline(0.0, color="black", lw=0.7)
            ax.grid(True, lw=0.3, ls=":")
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        row[0].set_ylabel("E per revolution (–)")
    for ax in axes[-1]:
        ax.set_xlabel("excitation frequency f (Hz)")
    fig.legend(list(handles.values()), list(handles.keys()), loc="outside lower center", ncols=3, frameon=False,
               fontsize=7.5)
    fig.suptitle(title, fontsize=9.5)
    return fig
