"""The timeline: one point per recorded step (the episode's snapshot, its frame, its range image, its log),
a cursor the page scrubs, and forks (stepping from a point in the past drops the points after it)."""

from __future__ import annotations

from dataclasses import dataclass

from heapseg.episode.episode import Snapshot
from heapseg.server import messages as M
from heapseg.server.errors import SessionError


@dataclass(frozen=True)
class Point:
    """The state after `step` steps."""

    step: int
    snapshot: Snapshot
    """Opaque to the server: handed back to `Episode.restore` to return here."""
    frame: M.Frame
    image: bytes
    """The range image message (msgpack), sent again when the page scrubs here."""
    log: list[M.LogEntry]
    """What happened at this step; grows when a breakpoint, a fork or a note is logged here."""

    @property
    def state_after(self) -> str:
        return self.frame.automaton_state

    @property
    def scene_state(self) -> str:
        return self.frame.scene_state

    @property
    def transition(self) -> int:
        return self.frame.fired_transition


class Timeline:
    def __init__(self) -> None:
        self.points: list[Point] = []
        self.cursor = 0
        self.restored = -1
        """The step whose snapshot the episode's state was last set to (-1: none yet)."""

    def __len__(self) -> int:
        return len(self.points)

    @property
    def current(self) -> Point:
        """The point the cursor shows."""
        return self.points[self.cursor]

    @property
    def at_end(self) -> bool:
        return self.cursor == len(self.points) - 1

    def clear(self) -> None:
        self.points = []
        self.cursor = 0

    def append(self, point: Point) -> None:
        """Record `point` (its step is the timeline's length) and show it."""
        self.points.append(point)
        self.cursor = point.step

    def previous(self, point: Point) -> Point | None:
        return self.points[point.step - 1] if point.step >= 1 else None

    def checked(self, step: int) -> Point:
        """The point of `step`, refused when the timeline has no such step."""
        if not 0 <= step < len(self.points):
            raise SessionError(f"step {step} is not on the timeline (0..{len(self.points) - 1})")
        return self.points[step]

    def fork(self) -> bool:
        """Drop the points after the cursor (the run goes on from there); whether any were dropped."""
        if self.at_end:
            return False
        self.points = self.points[: self.cursor + 1]
        return True

    def needs_restore(self) -> bool:
        """Whether the episode's state may differ from the point the cursor shows."""
        return not self.at_end or self.restored != self.cursor

    def note(self, entry: M.LogEntry) -> None:
        """Keep `entry` in the log of the point the cursor shows."""
        if self.points:
            self.points[min(self.cursor, len(self.points) - 1)].log.append(entry)

    def entries(self) -> list[M.LogEntry]:
        """The whole log, in order."""
        return [e for p in self.points for e in p.log]
