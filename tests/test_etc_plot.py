"""ETC figures: the plotted data, axes and files (not pixels)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pandas as pd
import pytest

from matplotlib.backends.backend_agg import FigureCanvasAgg

from tramwear_cli.etc import order_to_frequency_hz, plot_etc, save_figure, varying_parameters

ORDERS = np.arange(1, 46)
SPEED = 6.24
RADIUS = {"front_outer": 0.3215, "front_inner": 0.3185}


def etc_table():
    rows = []
    for n, mu in enumerate((0.30, 0.25, 0.13)):
        for wheel, r in RADIUS.items():
            e = (n + 1) * 1e-3 * np.sin(2 * np.pi * (ORDERS - 0.3 - 2 * n) / 20) * (1.5 if wheel == "front_outer" else 1.0)
            rows.append(pd.DataFrame({
                "scenario": "r60", "case_id": f"c{n}", "contact.mu0": mu, "track.radius_m": 60.0,
                "wheel": wheel, "order": ORDERS, "frequency_hz": order_to_frequency_hz(ORDERS, SPEED, r),
                "speed_mps": SPEED, "rolling_radius_m": r, "evolution_tendency": e,
            }))
    return pd.concat(rows, ignore_index=True)


def curve_lines(ax):
    """The ETC lines of a panel (markers-only peak artists and the zero line left out)."""
    return [ln for ln in ax.get_lines() if ln.get_linestyle() != "None" and len(ln.get_xdata()) > 2]


def test_panels_curves_and_normalised_data():
    table = etc_table()
    fig = plot_etc(table, curve_by="contact.mu0")
    main_axes = [ax for ax in fig.axes if ax.get_title(loc="left")]
    assert [ax.get_title(loc="left") for ax in main_axes] == ["(a) Front outer wheel", "(b) Front inner wheel"]
    for ax, wheel in zip(main_axes, ("front_outer", "front_inner")):
        lines = curve_lines(ax)
        assert len(lines) == 3
        for line in lines:
            assert np.max(np.abs(line.get_ydata())) == pytest.approx(1.0)   # per-curve normalisation
        part = table[(table["wheel"] == wheel) & (table["case_id"] == "c0")]
        line = next(ln for ln in lines if ln.get_label() == "0.3")
        np.testing.assert_allclose(line.get_xdata(), part["frequency_hz"])
        np.testing.assert_allclose(line.get_ydata(), part["evolution_tendency"] / part["evolution_tendency"].abs().max())
        assert "Hz" in ax.get_xlabel()
        # Positive peaks are marked (interior at orders 5 and 25 for c0 → one triangle each).
        triangles = [ln for ln in ax.get_lines() if ln.get_marker() == "^"]
        assert len(triangles) >= 3
    legend = fig.legends[0]
    assert legend.get_title().get_text() == "contact.mu0"
    assert [t.get_text() for t in legend.get_texts()] == ["0.13", "0.25", "0.3", "positive peak"]


def test_secondary_order_axis_maps_frequency_to_order():
    fig = plot_etc(etc_table(), curve_by="contact.mu0")
    FigureCanvasAgg(fig)
    main = [ax for ax in fig.axes if ax.get_title(loc="left")][0]
    secondary = [c for c in main.child_axes]
    assert len(secondary) == 1
    assert "order" in secondary[0].get_xlabel()
    ratio = SPEED / (2 * np.pi * RADIUS["front_outer"])
    fig.canvas.draw()
    np.testing.assert_allclose(secondary[0].get_xlim(), np.array(main.get_xlim()) / ratio, rtol=1e-12)


def test_joint_normalisation_and_automatic_curve_parameter():
    table = etc_table()
    assert varying_parameters(table) == ["contact.mu0"]
    fig = plot_etc(table, normalization="joint")
    assert fig.legends[0].get_title().get_text() == "contact.mu0"
    peak = max(np.max(np.abs(ln.get_ydata())) for ax in fig.axes for ln in curve_lines(ax))
    assert peak == pytest.approx(1.0)
    smallest = min(np.max(np.abs(ln.get_ydata())) for ax in fig.axes for ln in curve_lines(ax))
    assert smallest == pytest.approx(1.0 / 4.5)          # 1e-3 inner against 4.5e-3 outer peak


def test_no_order_axis_when_speeds_differ_and_bad_arguments():
    table = etc_table()
    table.loc[table["case_id"] == "c1", "frequency_hz"] *= 1.2      # another speed
    fig = plot_etc(table, curve_by="contact.mu0", wheels=["front_inner"])
    assert len(fig.axes[0].child_axes) == 0
    with pytest.raises(ValueError, match="curve_by"):
        plot_etc(table, curve_by="contact.nope")
    with pytest.raises(ValueError, match="rear_outer"):
        plot_etc(table, wheels=["rear_outer"])
    with pytest.raises(ValueError, match="normalization"):
        plot_etc(table, normalization="max")


def test_save_png_pdf_svg(tmp_path):
    fig = plot_etc(etc_table(), curve_by="contact.mu0", title="test")
    written = save_figure(fig, tmp_path / "sub" / "etc")
    assert [p.suffix for p in written] == [".png", ".pdf", ".svg"]
    assert all(p.stat().st_size > 1000 for p in written)
    assert save_figure(fig, tmp_path / "one.svg") == [tmp_path / "one.svg"]
    with pytest.raises(ValueError, match="png, pdf or svg"):
        save_figure(fig, tmp_path / "x", formats=["jpg"])


def test_value_column_is_plotted_as_it_is():
    table = etc_table()
    table["etc_normalized"] = 0.5 * np.sign(table["evolution_tendency"])
    fig = plot_etc(table, curve_by="contact.mu0", value="etc_normalized")
    ys = np.concatenate([ln.get_ydata() for ax in fig.axes for ln in curve_lines(ax)])
    assert set(np.unique(ys)) <= {-0.5, 0.0, 0.5}
    fig = plot_etc(table, curve_by=["contact.mu0", "track.radius_m"], value="evolution_tendency")
    main = [ax for ax in fig.axes if ax.get_title(loc="left")][0]
    assert "per revolution" in main.get_ylabel()
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels[0] == "contact.mu0 = 0.13, track.radius_m = 60"
    import matplotlib.pyplot as plt

    plt.close(fig)  # what the study layer does with the returned figure: must not fail
