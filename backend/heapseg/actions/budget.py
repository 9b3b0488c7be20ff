"""Physical budgets: every action ends, in simulated time and in wall-clock time, and can be interrupted.

A request is checked before anything moves (`request_problem`): its numbers within the strategy language's
ranges (`heapseg.control.ranges`) and finite, since a request can come from the workbench by hand as well
as from a checked strategy file. While it runs, every physics step of the action passes its `ActionClock`,
which ends the action when it has run `ActionBudget.sim_seconds` simulated or `wall_seconds` on the wall
clock, or when its owner sets the executor's `cancel` event (a session paused, reset or stopped). The action
then ends with the outcome event `over_budget` or `interrupted`, never a hang: a 1e12 s shake once kept a
session's worker busy until it was killed.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from typing import Final

import mujoco

from heapseg.control import ranges
from heapseg.control.observation import ActionRequest

ACTION_SECONDS: Final = 60.0
"""Simulated seconds one action may take: six times the longest the shipped runs need (a pick with its
tool change and place, 9.4 s; a push 8.5 s; a shake of the longest duration 10.3 s)."""
ACTION_WALL_SECONDS: Final = 300.0
"""Wall-clock seconds one action may take, whatever the machine: 60 s simulated take under a minute on a
busy one. The bound is for a machine that stalls, not a result: within it an action's course is the same."""
OVER_BUDGET: Final = "over_budget"
INTERRUPTED: Final = "interrupted"
REFUSED: Final = "refused"


@dataclass(frozen=True)
class ActionBudget:
    """How long one action may run: simulated seconds and wall-clock seconds."""

    sim_seconds: float = ACTION_SECONDS
    wall_seconds: float = ACTION_WALL_SECONDS


class ActionInterrupted(Exception):
    """Raised inside an action to end it at once; the executor turns it into an outcome with `event`."""

    def __init__(self, event: str, why: str) -> None:
        self.event = event
        self.why = why
        super().__init__(why)


class ActionClock:
    """The budget of one running action, checked at every physics step."""

    def __init__(self, d: mujoco.MjData, budget: ActionBudget, cancel: threading.Event | None = None) -> None:
        self.budget = budget
        self.sim_end = float(d.time) + budget.sim_seconds
        self.wall_end = time.perf_counter() + budget.wall_seconds
        self.cancel = cancel

    def check(self, d: mujoco.MjData) -> None:
        """Raise `ActionInterrupted` when the action is out of time or its owner wants it to stop."""
        if self.cancel is not None and self.cancel.is_set():
            raise ActionInterrupted(INTERRUPTED, "interrupted by its owner")
        if d.time > self.sim_end:
            raise ActionInterrupted(OVER_BUDGET, f"ran past its {self.budget.sim_seconds:g} s simulated")
        if time.perf_counter() > self.wall_end:
            raise ActionInterrupted(
                OVER_BUDGET, f"ran past its {self.budget.wall_seconds:g} s of wall-clock time"
            )

    def sim_left(self, d: mujoco.MjData) -> float:
        return max(0.0, self.sim_end - float(d.time))


def _finite(values: object) -> bool:
    items = values if isinstance(values, tuple | list) else (values,)
    return all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in items)


def request_problem(request: ActionRequest) -> str | None:
    """Why `request` must not run (a number out of its range, or not finite), or None."""
    for name, (rng, what) in ranges.ARGS.items():
        value = getattr(request, name, None)
        if value is not None and not rng.contains(value):
            shown = f"{value:g}" if isinstance(value, int | float) else repr(value)
            return f"{what} must be {rng.words()}, got {shown}"
    for name in ("point", "target_centroid", "direction", "yaw_deg"):
        value = getattr(request, name, None)
        if value is not None and not _finite(value):
            return f"{name} must be finite numbers, got {value!r}"
    return None
