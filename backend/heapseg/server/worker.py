"""The thread that owns the simulation. MuJoCo's renderer is bound to the thread that made it, so
everything that touches the episode runs here: requests queue commands and wait for their result, and
between commands the worker calls `idle` (the run loop)."""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any, TypeVar

from heapseg.threads import name_os_thread

T = TypeVar("T")

POLL = 0.02
"""Seconds the worker waits for a command before it calls `idle` again."""


class Worker:
    def __init__(self, name: str, idle: Callable[[], None]) -> None:
        self.name = name
        self._idle = idle
        self._commands: queue.Queue[tuple[Callable[[], Any], Future[Any]]] = queue.Queue()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def submit(self, fn: Callable[[], T]) -> Future[T]:
        """Queue `fn`; its future holds its result or its exception."""
        fut: Future[T] = Future()
        self._commands.put((fn, fut))
        return fut

    def call(self, fn: Callable[[], T], timeout: float = 120.0) -> T:
        """Run `fn` on the worker and return its result (or raise its exception)."""
        return self.submit(fn).result(timeout)

    def has_commands(self) -> bool:
        """Whether commands wait (the run loop cuts its pause between steps short for them)."""
        return not self._commands.empty()

    def stop(self, timeout: float = 5.0) -> None:
        self._stop.set()
        self._thread.join(timeout)

    def _work(self) -> None:
        name_os_thread(self.name)
        while not self._stop.is_set():
            try:
                fn, fut = self._commands.get(timeout=POLL)
            except queue.Empty:
                self._idle()
                continue
            try:
                fut.set_result(fn())
            except BaseException as exc:  # handed to the caller
                fut.set_exception(exc)
