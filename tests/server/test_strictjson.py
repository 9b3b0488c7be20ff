"""Strict JSON in (no NaN, no Infinity, bounded size and depth), always-encodable JSON out."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from heapseg.server.strictjson import JsonRefused, depth, dumps, encode, finite, loads


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ('{"speed": NaN}', "NaN is not JSON"),
        ('{"t": Infinity}', "Infinity is not JSON"),
        ("[-Infinity]", "-Infinity is not JSON"),
        ('{"speed": 1e999}', "out of range"),
        ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
        ("[" * 33 + "]" * 33, "nested too deeply"),
        ("1" * 5000, "not JSON"),  # past Python's 4300 digits
        ("{not json", "not JSON"),
        (b"\xff\xfe{}", "not UTF-8"),
        ('"' + "x" * 200 + '"', "too large"),
    ],
)
def test_what_is_not_strict_json_is_refused_saying_why(text: str | bytes, why: str) -> None:
    with pytest.raises(JsonRefused, match=why):
        loads(text, max_bytes=250_000 if len(text) > 1000 else 100)


def test_standard_json_within_the_bounds_passes() -> None:
    assert loads('{"a": [1, 2.5, -0.0, "\\ud800", null, true]}', 100) == {
        "a": [1, 2.5, -0.0, "\ud800", None, True]
    }
    assert loads("[" * 32 + "]" * 32, 100) is not None


def test_depth_counts_nesting_without_recursion() -> None:
    deep: Any = 0
    for _ in range(10_000):
        deep = [deep]
    assert depth(deep) == 10_000 and depth(1) == 0 and depth({"a": [{}]}) == 3


JSONISH = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats()
    | st.text(alphabet=st.characters(exclude_categories=())),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=5), inner, max_size=4),
    max_leaves=20,
)
"""Anything a reply could hold: NaN, infinities and lone surrogates included."""


@given(JSONISH)
def test_a_reply_always_encodes_to_standard_json(value: Any) -> None:
    body = encode(value)
    back = loads(body, max_bytes=len(body))  # standard JSON: no NaN, no Infinity (json.loads takes them)
    assert back == json.loads(dumps(value)) == finite(value)  # lone surrogates survive, as escapes


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_non_finite_floats_become_null_and_finite_ones_stay(x: float) -> None:
    assert json.loads(encode({"x": x}))["x"] == (x if math.isfinite(x) else None)
