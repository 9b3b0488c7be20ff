"""What the guard tests share: a namespace, inputs (plain and hostile), and a stack budget."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

from heapseg.control.guards import Namespace, Value
from heapseg.control.vocabulary import PATHOLOGICAL_STATES, SCENE_STATES

NS = Namespace(
    frozenset({*SCENE_STATES, *PATHOLOGICAL_STATES, "START", "STOPPED"}),
    {"limit": 3, "name": "x", "flag": True, "zero": 0, "huge": 10**400, "tiny": 1e-300},
)


class FakeInputs:
    """Inputs with fixed region counts; names read from `values`, else a plain default per root."""

    def __init__(self, **values: Value) -> None:
        self.values = values
        self.counts = {"regions": 4, "topmost": 2, "graspable": 1, "partially_visible": 0}

    def value(self, parts: tuple[str, ...]) -> Value:
        key = ".".join(parts)
        if key in self.values:
            return self.values[key]
        if parts[0] == "params":
            return NS.params[parts[1]]
        if parts[0] == "counters":
            return 0
        if parts[0] == "rules":
            return 2
        return "none"

    def count(self, func: str, shape: str | None) -> int:
        return self.counts[func] - (1 if shape == "tube" else 0)


class HostileInputs(FakeInputs):
    """Every number read is `number` (huge, infinite, NaN, ...); strings and params stay plain."""

    def __init__(self, number: float) -> None:
        super().__init__()
        self.number = number

    def value(self, parts: tuple[str, ...]) -> Value:
        if parts[0] in ("counters", "sensor"):
            return self.number
        return super().value(parts)

    def count(self, func: str, shape: str | None) -> int:
        return 10**18


HOSTILE_NUMBERS = (0.0, -0.0, 1e308, -1e308, 5e-324, float("inf"), float("-inf"), float("nan"), 2.0**63)


def _frames() -> int:
    depth, frame = 0, sys._getframe()
    while frame is not None:
        depth, frame = depth + 1, frame.f_back
    return depth


@contextmanager
def stack_budget(frames: int) -> Iterator[None]:
    """Run the block with Python's recursion limit at `frames` above the caller: a deeper recursion fails."""
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(_frames() + frames)
    try:
        yield
    finally:
        sys.setrecursionlimit(old)
