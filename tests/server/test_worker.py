"""The worker: commands run on its own thread, one at a time; between commands it runs `idle`."""

from __future__ import annotations

import threading
import time

import pytest

from heapseg.server.worker import Worker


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
