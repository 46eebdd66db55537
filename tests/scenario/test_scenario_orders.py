"""Order specifications: ranges, lists, both (issue 2)."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tramwear_cli.scenario import format_orders, parse_orders
from tramwear_cli.scenario.orders import MAX_ORDER


@pytest.mark.parametrize(
    "spec, expected",
    [
        ("1-45", list(range(1, 46))),
        (7, [7]),
        ("7", [7]),
        ([1, 3, 2], [1, 2, 3]),
        (["1-10", 20, "30-45"], list(range(1, 11)) + [20] + list(range(30, 46))),
        ("1-3, 9", [1, 2, 3, 9]),
        (["1-5", "3-7"], list(range(1, 8))),  # overlaps merge
        ("4-4", [4]),
    ],
)
def test_parse_orders(spec, expected):
    assert parse_orders(spec) == expected


@pytest.mark.parametrize(
    "spec, match",
    [
        ("10-5", "runs backwards; write it as 5-10"),
        ("0", "outside the allowed orders"),
        (f"1-{MAX_ORDER + 1}", "outside the allowed orders"),
        ("a", "not an order or a range"),
        ([1.5], "not an order or a range"),
        ([True], "not an order or a range"),
        ([], "no orders given"),
        ("1--3", "not an order or a range"),
    ],
)
def test_parse_orders_rejects(spec, match):
    with pytest.raises(ValueError, match=match):
        parse_orders(spec)


@given(st.sets(st.integers(1, MAX_ORDER), min_size=1, max_size=60))
def test_format_then_parse_round_trips(orders):
    assert parse_orders(format_orders(sorted(orders))) == sorted(orders)


def test_format_orders_is_compact():
    assert format_orders([1, 2, 3, 7, 9, 10]) == "1-3,7,9-10"
