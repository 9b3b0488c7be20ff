"""The timeline: one point per recorded step (the episode's snapshot, its frame, its range image, its log),
a cursor the page scrubs, and forks (stepping from a point in the past drops the points after it).

Every point keeps what scrubbing shows (its frame, range image and log), but only a bounded number keep
the snapshot a run resumes from: a snapshot is a whole copy of MuJoCo's data plus the Look's planners,
about 5 MB on a 30-object heap, and a session running episodes of up to 400 steps kept every one (the
soak benchmark's server grew by 380 MB in ten minutes). The newest `RECENT` points keep theirs, so the
usual rewind (a few steps back, fork) works as before; older points keep theirs only at step 0 and at
multiples of a stride that doubles whenever more than `OLDER` would be kept, so the kept ones stay spread
over the whole episode. A point without one is shown when scrubbed to, but a run cannot resume from it."""

from __future__ import annotations

from dataclasses import dataclass, replace

from heapseg.episode.episode import Snapshot
from heapseg.server import messages as M
from heapseg.server.errors import SessionError


@dataclass(frozen=True)
class Point:
    """The state after `step` steps."""

    step: int
    snapshot: Snapshot | None
    """Opaque to the server: handed back to `Episode.restore` to return here (None: dropped, see above)."""
    frame: M.Frame
    image: bytes
    """The range image message as sent (compressed: `views.encode_binary`), sent again when the page
    scrubs here."""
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


RECENT = 8
"""The newest points that keep their snapshots."""
OLDER = 8
"""Older points that keep theirs, at most (step 0 and multiples of the stride)."""


def thinned_stride(older: int) -> int:
    """The smallest power of two whose multiples among steps 0..older-1 number at most `OLDER`."""
    stride = 1
    while (older - 1) // stride + 1 > OLDER:
        stride *= 2
    return stride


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
        """Record `point` (its step is the timeline's length) and show it; thin the older snapshots."""
        self.points.append(point)
        self.cursor = point.step
        older = len(self.points) - RECENT
        if older > 0:
            stride = thinned_stride(older)
            for i in range(older):
                p = self.points[i]
                if p.snapshot is not None and i % stride:
                    self.points[i] = replace(p, snapshot=None)

    def restorable(self, step: int) -> Snapshot:
        """The snapshot of `step`, refused when it was dropped (see the module's docstring)."""
        snapshot = self.checked(step).snapshot
        if snapshot is None:
            kept = [p.step for p in self.points if p.snapshot is not None]
            earlier = [k for k in kept if k < step]
            nearest = f"; the nearest earlier one that can is step {earlier[-1]}" if earlier else ""
            raise SessionError(
                f"step {step} is shown but cannot be resumed from: the timeline keeps the snapshots of the "
                f"last {RECENT} steps and of {OLDER} earlier ones{nearest}"
            )
        return snapshot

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
