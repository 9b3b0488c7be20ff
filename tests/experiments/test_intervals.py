"""Wilson's and Newcombe's intervals against published values, and their coverage of the truth."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from heapseg.experiments.intervals import Mean, Rate, difference, mean_interval, wilson


@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [(0, 20, 0.0, 0.1611), (10, 20, 0.2993, 0.7007), (20, 20, 0.8389, 1.0), (81, 263, 0.2553, 0.3662)],
)
def test_wilson_matches_the_published_values(k: int, n: int, low: float, high: float) -> None:
    lo, hi = wilson(k, n) or (-1.0, -1.0)
    assert lo == pytest.approx(low, abs=1e-4) and hi == pytest.approx(high, abs=1e-4)


def test_newcombe_matches_his_worked_example() -> None:
    """Newcombe (1998), method 10: 56/70 against 48/80 gives 0.0524 to 0.3339."""
    lo, hi = difference(Rate(56, 70), Rate(48, 80)) or (0.0, 0.0)
    assert lo == pytest.approx(0.0524, abs=1e-4) and hi == pytest.approx(0.3339, abs=1e-4)


@given(st.integers(1, 200), st.data())
def test_the_interval_holds_the_rate_and_stays_in_0_1(n: int, data: st.DataObject) -> None:
    k = data.draw(st.integers(0, n))
    lo, hi = wilson(k, n) or (2.0, -1.0)
    assert 0.0 <= lo <= k / n <= hi <= 1.0


def test_wilson_covers_the_true_rate_about_95_in_100() -> None:
    rng = np.random.default_rng(0)
    n, p = 20, 0.3
    hits = 0
    for k in rng.binomial(n, p, size=2000):
        lo, hi = wilson(int(k), n) or (1.0, 0.0)
        hits += lo <= p <= hi
    assert 0.92 < hits / 2000 < 0.98


def test_no_trials_no_interval_and_bad_counts_refused() -> None:
    assert wilson(0, 0) is None and Rate(0, 0).interval is None and str(Rate(0, 0)) == "0 of 0"
    with pytest.raises(ValueError, match="0 <= k <= n"):
        wilson(5, 3)
    assert difference(Rate(1, 2), Rate(0, 0)) is None


def test_mean_interval() -> None:
    assert mean_interval([1.0]) is None
    lo, hi = mean_interval([1.0, 2.0, 3.0]) or (0.0, 0.0)
    assert lo == pytest.approx(2 - 1.96 / np.sqrt(3), abs=1e-3) and hi == pytest.approx(
        2 + 1.96 / np.sqrt(3), abs=1e-3
    )
    assert str(Mean((1.0, 2.0, 3.0))).startswith("2.00 [")
