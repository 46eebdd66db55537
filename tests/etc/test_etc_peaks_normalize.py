"""ETC normalisation and features (peaks, zero crossings)."""

import numpy as np
import pandas as pd
import pytest

from tramwear_cli.etc import (
    features_table,
    find_etc_peaks,
    find_features,
    normalize_curve,
    normalize_curves,
    normalize_etc,
    normalize_frame,
)

ORDERS = np.arange(1, 46)
F_PER_ORDER = 3.1  # Hz per order, v/(2πr)


def test_normalize_modes():
    a = np.array([0.5, -2.0, 1.0])
    b = np.array([0.1, 0.2, -0.4])
    np.testing.assert_allclose(normalize_curve(a), [0.25, -1.0, 0.5])
    per_curve = normalize_curves([a, b], "curve")
    assert [np.max(np.abs(c)) for c in per_curve] == [1.0, 1.0]
    joint = normalize_curves([a, b], "joint")
    np.testing.assert_allclose(joint[0], a / 2.0)
    np.testing.assert_allclose(joint[1], b / 2.0)        # ratio between the curves kept
    none = normalize_curves([a, b], "none")
    np.testing.assert_array_equal(none[0], a)
    np.testing.assert_array_equal(normalize_curve(np.zeros(3)), np.zeros(3))  # zero stays zero
    with pytest.raises(ValueError, match="curve, joint, none"):
        normalize_curves([a], "max")


def test_normalize_frame_groups_by_curve():
    frame = pd.DataFrame({
        "scenario": ["s"] * 6, "case_id": ["c1"] * 3 + ["c2"] * 3, "wheel": ["front_outer"] * 6,
        "evolution_tendency": [1.0, -4.0, 2.0, 0.5, 0.25, -0.1],
    })
    np.testing.assert_allclose(normalize_frame(frame, "curve"), [0.25, -1.0, 0.5, 1.0, 0.5, -0.2])
    np.testing.assert_allclose(normalize_frame(frame, "joint"), frame["evolution_tendency"] / 4.0)
    np.testing.assert_allclose(normalize_frame(frame, "none"), frame["evolution_tendency"])


def test_peaks_and_zero_crossings_of_a_sampled_sine():
    # E = sin(2π(θ − 0.3)/20): maxima at θ = 5.3, 25.3 (samples 5, 25; 45 at the edge),
    # minima at 15.3, 35.3, zeros at 10.3, 20.3, 30.3, 40.3 (linear interpolation is
    # accurate to O(h³) there since E'' = 0 at a zero of a sine).
    e = np.sin(2 * np.pi * (ORDERS - 0.3) / 20)
    feats = find_features(ORDERS, F_PER_ORDER * ORDERS, e)
    assert [p.order for p in feats.positive_peaks] == [5.0, 25.0, 45.0]
    assert feats.positive_peaks[-1].at_edge and not feats.positive_peaks[0].at_edge
    assert feats.positive_peaks[0].frequency_hz == pytest.approx(5 * F_PER_ORDER)
    assert feats.positive_peaks[0].value == pytest.approx(np.sin(2 * np.pi * 4.7 / 20))
    assert [p.order for p in feats.negative_peaks] == [15.0, 35.0]
    np.testing.assert_allclose([z.order for z in feats.zero_crossings], [10.3, 20.3, 30.3, 40.3], atol=3e-3)
    np.testing.assert_allclose([z.frequency_hz for z in feats.zero_crossings],
                               F_PER_ORDER * np.array([z.order for z in feats.zero_crossings]), rtol=1e-12)
    no_edges = find_features(ORDERS, F_PER_ORDER * ORDERS, e, include_edges=False)
    assert [p.order for p in no_edges.positive_peaks] == [5.0, 25.0]
    # Unsorted input gives the same answer.
    perm = np.random.default_rng(1).permutation(ORDERS.size)
    shuffled = find_features(ORDERS[perm], F_PER_ORDER * ORDERS[perm], e[perm])
    assert shuffled == feats


def test_plateau_reports_its_first_sample():
    e = np.array([0.0, 1.0, 3.0, 3.0, 1.0, -2.0, -2.0, 0.5])
    o = np.arange(1.0, 9.0)
    feats = find_features(o, o, e)
    assert [p.order for p in feats.positive_peaks] == [3.0, 8.0]
    assert [p.order for p in feats.negative_peaks] == [6.0]


def test_threshold_drops_small_peaks_and_exact_zero_sample_counts_once():
    e = np.array([-1.0, 0.02, -0.5, 0.0, 0.8, 0.3])
    o = np.arange(1.0, 7.0)
    feats = find_features(o, 2 * o, e, threshold=0.05)
    assert [p.order for p in feats.positive_peaks] == [5.0]
    assert [p.order for p in feats.negative_peaks] == [1.0, 3.0]
    assert [z.order for z in feats.zero_crossings] == pytest.approx([1.0 + 1 / 1.02, 2.0 + 0.02 / 0.52, 4.0])


def test_features_table_per_curve():
    rows = []
    for case, shift in (("c1", 0.0), ("c2", 3.0)):
        e = np.sin(2 * np.pi * (ORDERS - 0.3 - shift) / 20)
        rows.append(pd.DataFrame({"scenario": "s", "case_id": case, "wheel": "front_outer", "order": ORDERS,
                                  "frequency_hz": F_PER_ORDER * ORDERS, "evolution_tendency": e}))
    table = features_table(pd.concat(rows), include_edges=False)
    pos = table[table["kind"] == "positive"]
    assert list(pos[pos["case_id"] == "c1"]["order"]) == [5.0, 25.0]
    assert list(pos[pos["case_id"] == "c2"]["order"]) == [8.0, 28.0]
    assert list(table.columns) == ["scenario", "case_id", "wheel", "kind", "order", "frequency_hz",
                                   "evolution_tendency", "at_edge"]


def test_find_etc_peaks_table_and_normalize_etc_positional_keys():
    e = np.sin(2 * np.pi * (ORDERS - 0.3) / 20)
    peaks = find_etc_peaks(ORDERS, F_PER_ORDER * ORDERS, e)
    assert list(peaks.columns) == ["kind", "order", "frequency_hz", "evolution_tendency", "at_edge"]
    assert list(peaks[peaks["kind"] == "positive"]["order"]) == [5.0, 25.0, 45.0]
    assert list(peaks["order"]) == sorted(peaks["order"])
    frame = pd.DataFrame({"case_id": ["a", "a", "b"], "wheel": ["front_outer"] * 3,
                          "evolution_tendency": [2.0, -1.0, 0.5]})
    np.testing.assert_allclose(normalize_etc(frame, "curve", ["case_id", "wheel"]), [1.0, -0.5, 1.0])


def test_one_growth_peak_rule_for_etc_and_report():
    """Issue 14 point 4: `tramwear etc` (dominant orders) and the report (distinctive peaks)
    list the same peaks: E and prominence at least PEAK_FRACTION of the curve's max|E|."""
    from tramwear_cli.etc import PEAK_FRACTION, growth_peaks, prominence
    from tramwear_cli.report.peaks import distinctive_peaks
    from tramwear_cli.study.aggregate import dominant_orders

    o = np.arange(1.0, 21.0)
    e = np.full(o.size, -1.0)
    e[:3] = [0.0, 6e-4, 0.0]             # noise: E > 0 at 0.0006 of max|E|
    e[6:9] = [0.3, 0.5, 0.3]             # a clear peak at order 8
    e[12:17] = [0.2, 0.5, 0.8, 0.78, 0.79]   # order 15, and a shoulder at 17 of prominence 0.01
    assert PEAK_FRACTION == 0.10
    assert prominence(o, e, 17) == pytest.approx(0.01)
    assert [p.order for p in growth_peaks(o, o, e)] == [15.0, 8.0]
    table = pd.DataFrame({"scenario": "s", "case_id": "c", "label": "c", "wheel": "front_outer", "order": o.astype(int),
                          "frequency_hz": o, "rolling_radius_m": 0.32, "speed_mps": 6.0, "evolution_tendency": e,
                          "etc_normalized": e, "status": "ok"})
    assert list(dominant_orders(table, [], top=5)["order"]) == [15, 8]
    assert list(distinctive_peaks(table)["order"]) == [15, 8]
