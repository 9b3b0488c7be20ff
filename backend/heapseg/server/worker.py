"""The thread that owns the simulation. MuJoCo's renderer is bound to the thread that made it, so
everything that touches the episode runs here: requests queue commands and wait for their result, and
between commands the worker calls `idle` (the run loop).

The worker can always be stopped, and the command it runs interrupted: actions call `checkpoint` on every
physics step (through `Interruptible`, the observer the session gives them), which raises `Interrupted`
once `interrupt` was called, so the action is abandoned where it is and the session returns to the step
before it. A reset, a pause that waited long enough, and the server stopping interrupt; the rest wait
their turn, in a bounded queue, for a bounded time."""

from __future__ import annotations

import queue
import threading
import time
from collections.abc import Callable
from concurrent import futures
from concurrent.futures import Future
from typing import Any, TypeVar

import mujoco

from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import PrimitiveRecord
from heapseg.server.errors import Interrupted, SessionBusy, SessionClosed
from heapseg.threads import name_os_thread

T = TypeVar("T")

POLL = 0.02
"""Seconds the worker waits for a command before it calls `idle` again."""
MAX_QUEUED = 16
"""Commands waiting at most; more are refused at once (a flood of requests would otherwise hold every
thread of the server's pool, each waiting its turn)."""
WAIT = 120.0
"""Seconds a request waits for its command by default."""
GRACE = 5.0
"""Seconds a command that ran past its caller's wait is given to end once interrupted."""


class Worker:
    def __init__(self, name: str, idle: Callable[[], None]) -> None:
        self.name = name
        self._idle = idle
        self._commands: queue.Queue[tuple[Callable[[], Any], Future[Any]]] = queue.Queue()
        self._stop = threading.Event()
        self._interrupts = 0
        """Interrupts so far; a command is interrupted when this moved since it started."""
        self._started_at = 0
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def submit(self, fn: Callable[[], T]) -> Future[T]:
        """Queue `fn`; its future holds its result or its exception. Refused (`SessionBusy`) when
        `MAX_QUEUED` commands wait already, and (`SessionClosed`) once the worker is stopping."""
        if self._stop.is_set():
            raise SessionClosed("the server is stopping")
        if self._commands.qsize() >= MAX_QUEUED:
            raise SessionBusy(f"the session has {MAX_QUEUED} commands waiting: try again")
        fut: Future[T] = Future()
        self._commands.put((fn, fut))
        return fut

    def call(self, fn: Callable[[], T], timeout: float = WAIT, interrupt_after: float | None = None) -> T:
        """Run `fn` on the worker and return its result (or raise its exception). After `interrupt_after`
        seconds, whatever the worker runs then is interrupted; after `timeout`, `fn` is dropped if it has
        not started, else interrupted too, and `SessionBusy` says so."""
        fut = self.submit(fn)
        if interrupt_after is not None and not self._wait(fut, interrupt_after):
            self.interrupt()
        if not self._wait(fut, timeout):
            if fut.cancel():
                raise SessionBusy(f"the session was busy for {timeout:g} s: nothing was done")
            self.interrupt()
            if not self._wait(fut, GRACE):
                raise SessionBusy(f"the command ran past {timeout:g} s and did not stop when interrupted")
        return fut.result()

    def _wait(self, fut: Future[Any], seconds: float) -> bool:
        """Wait up to `seconds` for `fut`; whether it is done. A command still queued when the worker
        stops is dropped (`SessionClosed`): nothing would ever run it."""
        deadline = time.monotonic() + seconds
        while not fut.done():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            if self._stop.is_set() and fut.cancel():
                raise SessionClosed("the server is stopping")
            futures.wait([fut], min(left, 0.25))
        return True

    def has_commands(self) -> bool:
        """Whether commands wait (the run loop cuts its pause between steps short for them)."""
        return not self._commands.empty()

    def interrupt(self) -> None:
        """Interrupt the command (or the run loop's step) running now, at its action's next physics step."""
        self._interrupts += 1

    def checkpoint(self) -> None:
        """On the worker, inside actions: raise `Interrupted` when the running command was interrupted."""
        if self._interrupts != self._started_at:
            raise Interrupted("interrupted: the action was abandoned, back at the step before it")

    def halt(self) -> None:
        """Stop taking commands and interrupt the running one; every waiting command fails with
        `SessionClosed`. Returns at once (safe from a signal handler's thread)."""
        self._stop.set()
        self.interrupt()
        while True:
            try:
                _, fut = self._commands.get_nowait()
            except queue.Empty:
                return
            if fut.set_running_or_notify_cancel():
                fut.set_exception(SessionClosed("the server is stopping"))

    def stop(self, timeout: float = 5.0) -> bool:
        """`halt`, then wait up to `timeout` s for the thread to end; whether it did."""
        self.halt()
        self._thread.join(timeout)
        return not self._thread.is_alive()

    def _work(self) -> None:
        name_os_thread(self.name)
        while not self._stop.is_set():
            self._started_at = self._interrupts
            try:
                fn, fut = self._commands.get(timeout=POLL)
            except queue.Empty:
                self._idle()
                continue
            if not fut.set_running_or_notify_cancel():
                continue  # its caller gave up waiting before it started
            self._started_at = self._interrupts
            try:
                fut.set_result(fn())
            except BaseException as exc:  # handed to the caller
                fut.set_exception(exc)
        self.halt()  # commands queued while it stopped


class Interruptible:
    """An action observer that lets the worker interrupt the action, in front of the session's own."""

    def __init__(self, inner: ActionObserver, checkpoint: Callable[[], None]) -> None:
        self.inner, self.checkpoint = inner, checkpoint

    def stepped(self, d: mujoco.MjData) -> None:
        self.checkpoint()
        self.inner.stepped(d)

    def primitive_done(self, action: str, record: PrimitiveRecord) -> None:
        self.checkpoint()
        self.inner.primitive_done(action, record)
