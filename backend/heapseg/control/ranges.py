"""The range of every number a strategy may give: action arguments, parameters, rule parameters, priorities.

A strategy file is checked against these ranges by its schema (`heapseg.control.schema`), before anything
runs, and the actions check every request against them again (`heapseg.actions.budget`), since a request
can also come from the workbench by hand. Each bound is physical: what the cell can do, or what a step of
the simulation can still resolve, not a guess at taste. A 1e12 s shake passed the old schema and wedged a
session; now it is refused with the file, the line and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Final


@dataclass(frozen=True)
class Range:
    """A closed range [low, high], or (low, high] when `low_open`; `why` says where the bounds come from."""

    low: float
    high: float
    unit: str
    why: str
    low_open: bool = True
    integer: bool = False

    def contains(self, value: object) -> bool:
        if isinstance(value, bool) or not isinstance(value, int | float):
            return False
        if self.integer and not isinstance(value, int):
            return False
        if not math.isfinite(value):
            return False
        above = value > self.low if self.low_open else value >= self.low
        return above and value <= self.high

    def words(self) -> str:
        low = f"more than {self.low:g}" if self.low_open else f"{self.low:g}"
        unit = f" {self.unit}" if self.unit else ""
        return f"{low} to {self.high:g}{unit}"

    def schema(self, description: str) -> dict[str, Any]:
        """The JSON Schema of the range; the description ends with the range and its reason."""
        low = "exclusiveMinimum" if self.low_open else "minimum"
        kind = "integer" if self.integer else "number"
        bounds: dict[str, Any] = {low: self.low, "maximum": self.high}
        if self.integer:
            bounds = {k: int(v) for k, v in bounds.items()}
        return {"type": kind, **bounds, "description": f"{description}; {self.words()}: {self.why}"}


PUSH_DISTANCE: Final = Range(0.0, 1.0, "m", "longer than any tray the arm reaches across")
SHAKE_AMPLITUDE: Final = Range(0.0, 0.03, "m", "the stage travels 3 cm either way")
SHAKE_FREQUENCY: Final = Range(0.0, 25.0, "Hz", "20 physics steps a period at the 2 ms step")
SHAKE_DURATION: Final = Range(0.0, 10.0, "s", "a shake spreads a heap within 1-2 s; longer only costs time")
FORCE: Final = Range(0.0, 600.0, "N", "ten times the wrist sensor's rating")
TORQUE: Final = Range(0.0, 15.0, "N m", "ten times the wrist sensor's rating")
COUNT: Final = Range(0, 10_000, "", "a count no run reaches", low_open=False, integer=True)
SEED: Final = Range(0, 2**31 - 1, "", "what numpy's generators take", low_open=False, integer=True)
PRIORITY: Final = Range(-1e6, 1e6, "", "priorities only order transitions", low_open=False)
RULE_NUMBER: Final = Range(0.0, 1000.0, "", "a rule's thresholds are metres or counts", low_open=False)
RULE_COUNT: Final = Range(0, 10_000, "", "a count no run reaches", low_open=False, integer=True)
OWN_NUMBER: Final = Range(-(10**15), 10**15, "", "the guard language's number range", low_open=False)
"""A number among the file's own parameters, read by its guards only."""
MAX_TEXT: Final = 64
"""Characters of a text parameter: a guard compares it with names and outcomes, which are shorter."""

ARGS: Final = {
    "distance": (PUSH_DISTANCE, "push distance"),
    "amplitude": (SHAKE_AMPLITUDE, "shake amplitude"),
    "frequency": (SHAKE_FREQUENCY, "shake frequency"),
    "duration": (SHAKE_DURATION, "shake duration"),
}
"""The numeric arguments of actions, with what they are."""

PARAMS: Final = {
    "force_limit": FORCE,
    "torque_limit": TORQUE,
    "collision_threshold": FORCE,
    "grip_force": FORCE,
    "push_distance": PUSH_DISTANCE,
    "shake_amplitude": SHAKE_AMPLITUDE,
    "shake_frequency": SHAKE_FREQUENCY,
    "shake_duration": SHAKE_DURATION,
}
"""The physical parameters the actions read (`heapseg.actions.params.ActionParams`); every other known
parameter is a count (``max_*``) bounded by `COUNT`."""
GRIP_FORCE_DOC: Final = "N, the jaw force set point of force-servoed grasping"


def param_range(name: str) -> Range:
    """The range of a known parameter: physical ones by name, ``max_*`` counts."""
    return PARAMS.get(name, COUNT)
