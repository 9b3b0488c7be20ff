"""Stepping one primitive: the running action is held on the simulation thread after a primitive, until
the user steps again, finishes the action, runs on, or does something else (which abandons the action;
the session then restores the timeline's last point)."""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass

from heapseg.actions.observer import ActionAborted
from heapseg.actions.outcome import PrimitiveRecord


@dataclass(frozen=True)
class Held:
    """Where an action is held: after `record.primitive` ran in the action automaton's `record.state`."""

    action: str
    record: PrimitiveRecord
    count: int
    """Holds so far in this session (tells a new hold from the one before)."""


class PrimitiveGate:
    """Holds the action after a primitive while armed; the controls release or abort it from other threads."""

    def __init__(self, on_hold: Callable[[Held], None]) -> None:
        self._cond = threading.Condition()
        self._on_hold = on_hold
        self._armed = False
        self._go = False
        self._abort = False
        self._count = 0
        self.held: Held | None = None

    def arm(self, armed: bool = True) -> None:
        """Hold after the next primitive (or, False, stop holding)."""
        with self._cond:
            self._armed = armed

    def primitive_done(self, action: str, record: PrimitiveRecord) -> None:
        """Called on the simulation thread after every primitive: returns at once unless armed."""
        with self._cond:
            if not self._armed:
                return
            self._count += 1
            held = self.held = Held(action, record, self._count)
            self._go = self._abort = False
            self._cond.notify_all()
        self._on_hold(held)
        with self._cond:
            while not self._go:
                self._cond.wait()
            self.held = None
            aborted, self._abort = self._abort, False
        if aborted:
            raise ActionAborted(f"{action} abandoned after {record.primitive}")

    @property
    def count(self) -> int:
        """Holds so far (`wait_hold` waits for a newer one)."""
        with self._cond:
            return self._count

    def release(self, hold_again: bool) -> int:
        """Let the held action go on, holding after its next primitive when `hold_again`; the hold count."""
        with self._cond:
            self._armed = hold_again
            self._go = True
            self._cond.notify_all()
            return self._count

    def abort(self) -> bool:
        """Abandon the held action (True if one was held)."""
        with self._cond:
            if self.held is None:
                return False
            self._armed = False
            self._abort = self._go = True
            self._cond.notify_all()
            return True

    def wake(self) -> None:
        """Wake `wait_hold` callers (their step ended without a new hold)."""
        with self._cond:
            self._cond.notify_all()

    def wait_hold(self, after: int, done: Callable[[], bool], timeout: float) -> bool:
        """Wait until a hold newer than `after` happens (True) or `done()` (False; call `wake` then)."""

        def new_hold() -> bool:
            return self.held is not None and self.held.count > after

        with self._cond:
            self._cond.wait_for(lambda: new_hold() or done(), timeout)
            return new_hold()
