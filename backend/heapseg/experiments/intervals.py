"""95 % intervals for the findings: Wilson's for a rate, Newcombe's for the difference of two rates, and the
normal one for a mean.

Wilson's score interval keeps its coverage at the small counts and the rates near 0 or 1 an experiment of 20
episodes gives (the textbook p +- 1.96 sqrt(p (1 - p) / n) collapses to a point at 0 of 20). Newcombe's
hybrid score interval (his method 10, 1998) combines two Wilson intervals into one for p1 - p2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

Z95 = 1.959963984540054
"""The standard normal quantile of a two-sided 95 % interval."""


@dataclass(frozen=True)
class Rate:
    """k of n, with its 95 % Wilson interval."""

    k: int
    n: int

    @property
    def value(self) -> float | None:
        return self.k / self.n if self.n else None

    @property
    def interval(self) -> tuple[float, float] | None:
        return wilson(self.k, self.n)

    def __str__(self) -> str:
        if not self.n:
            return "0 of 0"
        lo, hi = wilson(self.k, self.n) or (0.0, 1.0)
        return f"{self.k}/{self.n} = {100 * self.k / self.n:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}]"


def wilson(k: int, n: int, z: float = Z95) -> tuple[float, float] | None:
    """Wilson's score interval of a rate k / n; None for n = 0."""
    if n <= 0:
        return None
    if not 0 <= k <= n:
        raise ValueError(f"a rate needs 0 <= k <= n, got {k} of {n}")
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    # At k = 0 and k = n the bound is exactly 0 or 1; rounding must not put the rate outside its interval.
    low = 0.0 if k == 0 else max(0.0, centre - half)
    high = 1.0 if k == n else min(1.0, centre + half)
    return low, high


def difference(a: Rate, b: Rate, z: float = Z95) -> tuple[float, float] | None:
    """Newcombe's interval of a.value - b.value; None when either has no trials."""
    wa, wb = wilson(a.k, a.n, z), wilson(b.k, b.n, z)
    if wa is None or wb is None:
        return None
    pa, pb = a.k / a.n, b.k / b.n
    (la, ua), (lb, ub) = wa, wb
    d = pa - pb
    low = d - math.sqrt((pa - la) ** 2 + (ub - pb) ** 2)
    high = d + math.sqrt((ua - pa) ** 2 + (pb - lb) ** 2)
    return low, high


@dataclass(frozen=True)
class Mean:
    """The mean of some values, with its normal 95 % interval (mean +- z s / sqrt(n))."""

    values: tuple[float, ...]

    @property
    def n(self) -> int:
        return len(self.values)

    @property
    def value(self) -> float | None:
        return sum(self.values) / self.n if self.n else None

    @property
    def interval(self) -> tuple[float, float] | None:
        return mean_interval(self.values)

    def __str__(self) -> str:
        if not self.n:
            return "-"
        lo, hi = self.interval or (math.nan, math.nan)
        return f"{self.value:.2f} [{lo:.2f}, {hi:.2f}] (n {self.n})"


def mean_interval(values: Sequence[float], z: float = Z95) -> tuple[float, float] | None:
    """mean +- z s / sqrt(n); None for fewer than two values."""
    n = len(values)
    if n < 2:
        return None
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m - z * s / math.sqrt(n), m + z * s / math.sqrt(n)
