"""The step controls: a whole transition, or one primitive of it with the action held after it.

While the gate holds an action the worker is parked inside it and takes no commands, so the controls
release or abandon the held step directly instead of queueing on the worker.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from concurrent.futures import Future

from heapseg.actions.observer import ActionAborted
from heapseg.server import messages as M
from heapseg.server.stepping import PrimitiveGate
from heapseg.server.worker import Worker

HOLD_WAIT = 120.0
"""Seconds a control waits for the held step to reach its next hold or its end."""


class Stepper:
    """Steps the session: `ready` (on the worker) readies the episode, `step` makes one transition and
    `frame` is the frame to answer with."""

    def __init__(
        self,
        gate: PrimitiveGate,
        worker: Worker,
        ready: Callable[[], None],
        step: Callable[[], object],
        frame: Callable[[], M.Frame],
    ) -> None:
        self.gate, self.worker = gate, worker
        self._ready, self._step, self._frame = ready, step, frame
        self._held: Future[M.Frame] | None = None
        """The command running the step whose action the gate holds."""

    def abandon(self) -> None:
        """Abandon a held action and wait for its step to unwind (before anything else changes the state)."""
        fut = self._held
        if fut is not None and self.gate.abort():
            with contextlib.suppress(Exception):
                fut.result(30)

    def step(self) -> M.Frame:
        """One transition; when an action is held, the rest of it."""
        fut = self._held
        if fut is not None and self.gate.held is not None:
            self.gate.release(hold_again=False)
            fut.result(HOLD_WAIT)
            return self._frame()

        def one() -> M.Frame:
            self._ready()
            self._step()
            return self._frame()

        return self.worker.call(one, HOLD_WAIT)

    def step_primitive(self) -> M.Frame:
        """Run the current (or next) action up to the end of its next primitive and hold it there; the
        frame's `held` says where. When the action ends first, the step is complete as with `step`."""
        fut = self._held
        if fut is not None and self.gate.held is not None:
            count = self.gate.release(hold_again=True)
        else:
            count = self.gate.count

            def one() -> M.Frame:
                self._ready()
                self.gate.arm()
                try:
                    self._step()
                except ActionAborted:
                    pass
                finally:
                    self.gate.arm(False)
                    self._held = None
                return self._frame()

            fut = self._held = self.worker.submit(one)
            fut.add_done_callback(lambda _: self.gate.wake())
        self.gate.wait_hold(count, fut.done, HOLD_WAIT)
        if fut.done():
            fut.result()  # raises what the step raised
        return self._frame()
