"""The pytest side of fuzzing command lines: a worker process (`worker.py`) that runs each case in-process
under a memory limit, and the assertions every case must pass.

A case passes when the command exits 0, or 2 with one message that names the file, and no exception
escaped it, within `CASE_SECONDS` and without the process passing `MAX_RSS`. A worker that dies (an abort
in C code, an allocation past the limit) or stops answering fails its case, and a fresh worker takes over.
"""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck

WORKER = Path(__file__).with_name("worker.py")
SETTINGS: dict[str, Any] = {
    "deadline": None,
    "suppress_health_check": [
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
    "database": None,
}
"""Hypothesis settings of the file fuzzers: a case runs a whole command, so no deadline and no health check
on its speed or size; no example database (each run draws afresh)."""
ADDRESS_SPACE = 4 << 30
"""Bytes of address space a worker may map: a Look maps about 1.5 GiB (EGL and MuJoCo reserve more than they
touch), and a billion-laughs file or a runaway mesh would map far more."""
MAX_RSS = 1536 << 20
"""Bytes a worker may hold resident, ever: a Look at the largest shipped heap holds about 380 MiB."""
CASE_SECONDS = 60
"""Wall-clock seconds one case may take on a busy machine (the issue counted runs past 60 s as hangs)."""
START_SECONDS = 120


@dataclass
class Tally:
    """What a fuzz run did, for its summary line."""

    cases: int = 0
    codes: dict[str, int] = field(default_factory=dict)
    tracebacks: int = 0
    hangs: int = 0
    slowest: float = 0.0
    max_rss: int = 0

    def add(self, answer: dict[str, Any]) -> None:
        self.cases += 1
        self.tracebacks += answer.get("traceback") is not None
        self.hangs += bool(answer.get("timeout"))
        key = str(answer.get("code"))
        self.codes[key] = self.codes.get(key, 0) + 1
        self.slowest = max(self.slowest, float(answer.get("wall", 0.0)))
        self.max_rss = max(self.max_rss, int(answer.get("max_rss", 0)))

    def summary(self, what: str) -> str:
        codes = ", ".join(f"exit {k}: {v}" for k, v in sorted(self.codes.items()))
        return (
            f"{what}: {self.cases} cases ({codes}); {self.tracebacks} tracebacks, {self.hangs} hangs; "
            f"slowest {self.slowest:.1f} s, peak resident {self.max_rss / 2**20:.0f} MiB"
        )


class Worker:
    """One worker process; `run` sends it a command line and waits for the answer."""

    def __init__(self, env: dict[str, str]) -> None:
        self.env = env
        self.process: subprocess.Popen[str] | None = None
        self.tally = Tally()

    def _start(self) -> subprocess.Popen[str]:
        process = subprocess.Popen(
            [sys.executable, str(WORKER), str(ADDRESS_SPACE)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
            env=self.env,
        )
        self.process = process
        ready = self._answer(START_SECONDS)
        assert ready == {"ready": True}, f"the fuzz worker did not start: {ready}"
        return process

    def _answer(self, seconds: float) -> dict[str, Any] | None:
        assert self.process is not None and self.process.stdout is not None
        ready, _, _ = select.select([self.process.stdout], [], [], seconds)
        if not ready:
            return None
        line = self.process.stdout.readline()
        return json.loads(line) if line else None

    def stop(self) -> None:
        if self.process is not None:
            self.process.kill()  # only the worker this harness started, by its handle
            self.process.wait()
            for pipe in (self.process.stdin, self.process.stdout):
                if pipe is not None:
                    pipe.close()
            self.process = None

    def run(self, argv: Sequence[str]) -> dict[str, Any]:
        process = self.process if self.process is not None and self.process.poll() is None else self._start()
        assert process.stdin is not None
        process.stdin.write(json.dumps({"argv": list(argv), "seconds": CASE_SECONDS}) + "\n")
        process.stdin.flush()
        answer = self._answer(CASE_SECONDS + 30)
        if answer is None:
            status = process.poll()
            self.stop()
            what = "stopped answering (a hang in C code?)" if status is None else f"died (status {status})"
            self.tally.hangs += 1
            pytest.fail(f"heapseg {' '.join(argv)}: the worker {what}")
        self.tally.add(answer)
        return answer


def check_case(
    answer: dict[str, Any],
    argv: Sequence[str],
    file: str,
    codes: tuple[int, ...] = (0, 2),
    prefix: str | None = None,
) -> None:
    """The contract of every command on hostile input: an exit status in `codes`, and for 2 one message that
    starts with `prefix` (by default ``heapseg COMMAND: FILE``)."""
    shown = " ".join(a if len(a) < 80 else a[:80] + "..." for a in argv)
    assert answer["traceback"] is None, f"heapseg {shown}: a traceback\n{answer['traceback']}"
    assert not answer["timeout"], f"heapseg {shown}: ran past {CASE_SECONDS} s"
    assert not answer["memory"], f"heapseg {shown}: ran out of memory"
    assert answer["code"] in codes, f"heapseg {shown}: exit {answer['code']}\n{answer['stderr']}"
    assert answer["max_rss"] < MAX_RSS, f"heapseg {shown}: {answer['max_rss'] >> 20} MiB resident"
    if answer["code"] == 2:
        message = answer["stderr"].strip()
        expected = prefix if prefix is not None else f"heapseg {argv[0]}: {file}"
        assert message.startswith(expected), f"heapseg {shown}: {message[:500]}"
        assert "Traceback" not in message and message.count("\n") < 3, message[:500]


@pytest.fixture(scope="module")
def worker(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Worker]:
    """A worker for the module's cases, with a convex-part cache of its own."""
    env = dict(os.environ, HEAPSEG_CACHE=str(tmp_path_factory.mktemp("cache")))
    w = Worker(env)
    yield w
    w.stop()
    print("\n" + w.tally.summary(Path(os.environ.get("PYTEST_CURRENT_TEST", "fuzz").split("::")[0]).name))
