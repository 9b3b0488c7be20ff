"""The worker: commands run on its own thread, one at a time; between commands it runs `idle`; a running
command can be interrupted, a waiting one is dropped when its caller gives up, and the worker always stops."""

from __future__ import annotations

import threading
import time

import pytest

from heapseg.actions.observer import ActionAborted
from heapseg.server.errors import Interrupted, SessionBusy, SessionClosed
from heapseg.server.worker import MAX_QUEUED, Interruptible, Worker


def test_commands_run_on_the_worker_and_return_or_raise() -> None:
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    try:
        assert worker.call(lambda: threading.current_thread().name) == "heapseg-test"
        with pytest.raises(ZeroDivisionError):
            worker.call(lambda: 1 / 0)
        assert worker.call(lambda: 42) == 42  # an error does not stop the worker
    finally:
        worker.stop()


def test_idle_runs_between_commands_and_commands_are_seen_waiting() -> None:
    ticks: list[bool] = []
    release = threading.Event()
    worker = Worker("heapseg-test", idle=lambda: ticks.append(True))
    worker.start()
    try:
        blocker = worker.submit(release.wait)
        waiting = worker.submit(lambda: "second")
        time.sleep(0.05)
        assert worker.has_commands()  # the second waits while the first runs
        release.set()
        assert waiting.result(5) == "second" and blocker.result(5)
        deadline = time.monotonic() + 5
        while not ticks and time.monotonic() < deadline:
            time.sleep(0.01)
        assert ticks, "idle runs once no command waits"
    finally:
        worker.stop()


def _spin(worker: Worker, started: threading.Event, steps: list[int]) -> str:
    """A command that runs "physics steps" until interrupted (a 1e12 s shake)."""
    started.set()
    while True:
        worker.checkpoint()
        steps.append(1)
        time.sleep(0.001)


def test_an_interrupt_ends_the_running_command_only() -> None:
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    try:
        started, steps = threading.Event(), []
        endless = worker.submit(lambda: _spin(worker, started, steps))
        after = worker.submit(lambda: worker.checkpoint() or "ran")
        assert started.wait(5)
        worker.interrupt()
        with pytest.raises(Interrupted):
            endless.result(5)
        assert isinstance(endless.exception(), ActionAborted)  # the session restores the step before
        assert after.result(5) == "ran", "the next command is not interrupted"
    finally:
        worker.stop()


def test_a_call_interrupts_after_its_grace_and_then_returns() -> None:
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    try:
        started, steps = threading.Event(), []
        endless = worker.submit(lambda: _spin(worker, started, steps))
        assert started.wait(5)
        t0 = time.monotonic()
        assert worker.call(lambda: "paused", timeout=5, interrupt_after=0.2) == "paused"
        assert time.monotonic() - t0 < 5 and isinstance(endless.exception(1), Interrupted)
    finally:
        worker.stop()


def test_a_command_that_waited_too_long_is_dropped_not_run_later() -> None:
    release, ran = threading.Event(), []
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    try:
        worker.submit(lambda: release.wait(10))
        with pytest.raises(SessionBusy, match="nothing was done"):
            worker.call(lambda: ran.append(1), timeout=0.2)
        release.set()
        assert worker.call(lambda: "next", timeout=5) == "next" and ran == []
    finally:
        worker.stop()


def test_the_queue_is_bounded() -> None:
    release = threading.Event()
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    try:
        worker.submit(lambda: release.wait(10))
        time.sleep(0.1)  # the first runs; the others wait
        waiting = [worker.submit(lambda: None) for _ in range(MAX_QUEUED)]
        with pytest.raises(SessionBusy, match="commands waiting"):
            worker.submit(lambda: None)
        release.set()
        assert all(f.result(5) is None for f in waiting)
    finally:
        worker.stop()


def test_stopping_interrupts_the_running_command_and_refuses_the_waiting_ones() -> None:
    worker = Worker("heapseg-test", idle=lambda: None)
    worker.start()
    started, steps = threading.Event(), []
    endless = worker.submit(lambda: _spin(worker, started, steps))
    waiting = worker.submit(lambda: "never")
    assert started.wait(5)
    t0 = time.monotonic()
    assert worker.stop(timeout=5), "the thread ended"
    assert time.monotonic() - t0 < 5
    assert isinstance(endless.exception(1), Interrupted)
    assert isinstance(waiting.exception(1), SessionClosed)
    with pytest.raises(SessionClosed):
        worker.submit(lambda: None)


def test_a_caller_waiting_when_the_worker_stops_is_told_at_once() -> None:
    worker = Worker("heapseg-test", idle=lambda: None)  # never started: nothing takes its commands
    timer = threading.Timer(0.3, worker.halt)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(SessionClosed):
        worker.call(lambda: None, timeout=60)
    assert time.monotonic() - t0 < 10


def test_the_interruptible_observer_checks_before_the_sessions_own() -> None:
    calls: list[str] = []

    class Inner:
        def stepped(self, d: object) -> None:
            calls.append("stepped")

        def primitive_done(self, action: str, record: object) -> None:
            calls.append("primitive")

    def checkpoint() -> None:
        calls.append("check")

    observer = Interruptible(Inner(), checkpoint)  # type: ignore[arg-type]
    observer.stepped(None)  # type: ignore[arg-type]
    observer.primitive_done("shake", None)  # type: ignore[arg-type]
    assert calls == ["check", "stepped", "check", "primitive"]
