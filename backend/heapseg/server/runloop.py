"""The run loop and its breakpoints: while running, the worker steps the episode between commands, at the
session's speed, and stops at the end, at an error, at an abandoned action, or at a breakpoint."""

from __future__ import annotations

import math
import time
import traceback
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from typing import Protocol

from heapseg.actions.observer import ActionAborted
from heapseg.control.model import Strategy
from heapseg.server import frames
from heapseg.server import messages as M
from heapseg.server.errors import SessionError
from heapseg.server.timeline import Point, Timeline

STEP_PAUSE = 0.25
"""Seconds between steps at speed 1 (speed 100 and more: no pause)."""
MIN_SPEED, MAX_SPEED = 0.05, 1000.0


@dataclass(frozen=True)
class Breakpoints:
    """Pause the run on entering one of `states`, on firing one of `transitions`, or when the scene state
    changes (`scene_change`)."""

    states: frozenset[str] = field(default_factory=frozenset)
    transitions: frozenset[int] = field(default_factory=frozenset)
    scene_change: bool = False
    titles: Mapping[int, str] = field(default_factory=dict, compare=False)
    """What the page calls each of `transitions` (its name or note), for the log line."""

    @classmethod
    def checked(
        cls, strategy: Strategy, states: Collection[str], transitions: Collection[int], scene_change: bool
    ) -> Breakpoints:
        """Breakpoints on `strategy`, refused when it has no such state or transition. A transition stands
        for its entry in the file: every copy of a ``from: "@any"`` (or a list of states) is caught."""
        unknown = [s for s in states if s not in strategy.states]
        if unknown:
            raise SessionError(f"unknown states {unknown}")
        indices = {t.index for t in strategy.transitions}
        missing = sorted(t for t in transitions if t not in indices)
        if missing:
            raise SessionError(
                f"no transition {', '.join(f't{t}' for t in missing)} in {strategy.name} "
                f"(t0..t{max(indices, default=0)})"
            )
        caught = {c for t in transitions for c in strategy.copies(t)}
        titles = {t.index: t.title for t in strategy.transitions if t.index in caught}
        return cls(frozenset(states), frozenset(caught), scene_change, titles)

    def hit(self, point: Point, previous: Point | None) -> bool:
        return bool(self.why(point, previous))

    def why(self, point: Point, previous: Point | None) -> str:
        """Why the run stops at `point` ('' when it goes on). The first Look's scene state follows step 0's
        "none": that is no change of the scene."""
        if point.transition in self.transitions:
            return f"fired “{self.titles.get(point.transition, f't{point.transition}')}”"
        if point.state_after in self.states:
            return f"entered {point.state_after}"
        if self.scene_change and previous is not None:
            before, after = previous.scene_state, point.scene_state
            if frames.NO_LOOK not in (before, after) and before != after:
                return f"the scene state changed: {before} → {after}"
        return ""

    def as_dict(self) -> dict[str, list[str]]:
        """As the frame carries them: lists of strings (the scene change as ["on"] or [])."""
        return {
            "states": sorted(self.states),
            "transitions": [str(t) for t in sorted(self.transitions)],
            "scene_change": ["on"] if self.scene_change else [],
        }


class Stepper(Protocol):
    """What the run loop drives (the session)."""

    timeline: Timeline

    def over(self) -> bool:
        """Whether the episode has ended."""

    def step_once(self) -> Point:
        """One transition, recorded on the timeline; raises `ActionAborted` when it was abandoned."""

    def halted(self, entry: M.LogEntry | None) -> None:
        """The run stopped (`entry` says why, when it should be logged): show it."""

    def has_commands(self) -> bool:
        """Whether requests wait for the worker."""


class RunLoop:
    def __init__(self, speed: float) -> None:
        self.running = False
        self.speed = speed
        self.breakpoints = Breakpoints()

    def set_speed(self, speed: float) -> None:
        if not (math.isfinite(speed) and MIN_SPEED <= speed <= MAX_SPEED):
            raise SessionError(f"speed must be between {MIN_SPEED} and {MAX_SPEED:g}")
        self.speed = speed

    def pause_between_steps(self) -> float:
        return STEP_PAUSE / max(self.speed, 1e-3) if self.speed < 100 else 0.0

    def tick(self, stepper: Stepper) -> None:
        """One step of the run (on the worker, between commands), then the pause the speed asks for."""
        if not self.running:
            return
        if stepper.over():
            self.running = False
            stepper.halted(None)
            return
        try:
            point = stepper.step_once()
        except ActionAborted:  # the user abandoned a held action: the session has shown it
            self.running = False
            return
        except Exception as exc:
            self.running = False
            traceback.print_exc()
            stepper.halted(frames.info(stepper.timeline.cursor, f"run stopped: {exc}"))
            return
        why = self.breakpoints.why(point, stepper.timeline.previous(point))
        if why:
            self.running = False
            text = f"breakpoint at step {point.step}: {why}"
            stepper.halted(M.LogEntry(point.step, "breakpoint", text, "", point.state_after))
            return
        delay = self.pause_between_steps()
        deadline = time.monotonic() + delay
        while self.running and time.monotonic() < deadline and not stepper.has_commands():
            time.sleep(min(0.01, delay))
