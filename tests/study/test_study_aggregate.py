"""ETC aggregation helpers: dominant growing orders, store discovery (issue 2)."""

import numpy as np
import pandas as pd
import pytest

from tramwear_cli.study.aggregate import dominant_orders, find_stores
from tramwear_cli.study.store import ResultStore, StoreError


def curve(e, wheel="front_outer"):
    order = np.arange(1, len(e) + 1)
    return pd.DataFrame({"scenario": "s", "case_id": "c", "vehicle.flexibility": "D", "wheel": wheel,
                         "order": order, "frequency_hz": 3.0 * order, "wavelength_m": 2.0 / order,
                         "evolution_tendency": e, "status": "ok"})


def test_dominant_orders_are_the_largest_growing_peaks():
    # peaks at orders 3 (E = 1.0), 7 (0.5) and 10 (0.01: below 5 % of max |E|, not dominant)
    e = [0.1, 0.5, 1.0, 0.2, -0.8, 0.1, 0.5, -0.3, -0.1, 0.01, -0.2]
    peaks = dominant_orders(curve(e), ["vehicle.flexibility"], top=3)
    assert list(peaks["order"]) == [3, 7]
    assert list(peaks["frequency_hz"]) == [9.0, 21.0]
    assert list(peaks["wavelength_mm"]) == pytest.approx([2000.0 / 3, 2000.0 / 7])   # the peak order's row
    assert list(peaks["evolution_tendency"]) == [1.0, 0.5]
    assert set(peaks["vehicle.flexibility"]) == {"D"}
    assert list(dominant_orders(curve(e), [], top=1)["order"]) == [3]


def test_no_growing_order_gives_an_empty_table():
    assert dominant_orders(curve([-0.1, -0.5, -0.2]), []).empty


def test_find_stores(tmp_path):
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        ResultStore(tmp_path / name).write_json(tmp_path / name / "manifest.json", {"scenario": name})
    (tmp_path / "notes").mkdir()
    assert [s.root.name for s in find_stores([tmp_path])] == ["a", "b"]
    assert [s.root.name for s in find_stores([tmp_path / "b"])] == ["b"]
    with pytest.raises(StoreError, match="neither a result store"):
        find_stores([tmp_path / "notes"])
    with pytest.raises(StoreError, match="no such folder"):
        find_stores([tmp_path / "missing"])
