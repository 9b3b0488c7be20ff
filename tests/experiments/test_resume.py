"""An interrupted evaluation resumes where it stopped: no episode lost, none repeated."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

from heapseg.experiments import Job, LocalBackend, evaluate
from heapseg.experiments.backends import Backend
from heapseg.experiments.jobs import JobFn
from heapseg.experiments.results import ResultsLog
from heapseg.experiments.synthetic import Synthetic

from .conftest import ROOT


class Interrupted(Backend):
    """Yields `after` records of the inner backend, then acts as if Ctrl-C was pressed."""

    def __init__(self, inner: Backend, after: int) -> None:
        super().__init__(inner.workers)
        self.inner, self.after = inner, after

    def imap(self, fn: JobFn, jobs: Sequence[Job]) -> Iterator[dict[str, Any]]:
        for i, record in enumerate(self.inner.imap(fn, jobs)):
            if i == self.after:
                raise KeyboardInterrupt
            yield record


def keys(path: Path) -> list[tuple[str, str, int]]:
    return [(r["strategy"], r["scene"], r["seed"]) for r in map(json.loads, path.read_text().splitlines())]


def test_ctrl_c_then_resume(jobs: list[Job], tmp_path: Path) -> None:
    fn = Synthetic()
    with pytest.raises(KeyboardInterrupt):
        evaluate(jobs, tmp_path, Interrupted(LocalBackend(2), after=7), fn=fn, progress=False)
    assert len(keys(tmp_path / "episodes.jsonl")) == 7
    again = evaluate(jobs, tmp_path, LocalBackend(2), fn=fn, progress=False)
    assert (again.skipped, again.ran) == (7, len(jobs) - 7)
    got = keys(tmp_path / "episodes.jsonl")
    assert len(got) == len(set(got)) == len(jobs) and set(got) == {j.key for j in jobs}
    assert evaluate(jobs, tmp_path, LocalBackend(2), fn=fn, progress=False).ran == 0


def test_a_torn_last_line_is_cut_and_its_episode_run_again(jobs: list[Job], tmp_path: Path) -> None:
    path = tmp_path / "episodes.jsonl"
    evaluate(jobs[:5], tmp_path, LocalBackend(1), fn=Synthetic(), progress=False, reports=False)
    text = path.read_text().splitlines(keepends=True)
    path.write_text("".join(text[:4]) + text[4][: len(text[4]) // 2])  # killed in the middle of a write
    with ResultsLog(path) as log:
        assert len(log.keys) == 4
    again = evaluate(jobs[:5], tmp_path, LocalBackend(1), fn=Synthetic(), progress=False, reports=False)
    assert again.ran == 1 and sorted(keys(path)) == sorted(j.key for j in jobs[:5])


def test_sigterm_then_resume(tmp_path: Path) -> None:
    script = tmp_path / "run.py"
    script.write_text(
        textwrap.dedent(f"""
        import signal, sys
        from pathlib import Path
        from heapseg.commands.evaluate import _terminate
        from heapseg.experiments import LocalBackend, evaluate, parse_seeds, plan
        from heapseg.experiments.synthetic import Synthetic
        if __name__ == "__main__":
            signal.signal(signal.SIGTERM, _terminate)
            strategy = {str(ROOT / "strategies/strategy-1.yaml")!r}
            jobs = plan([strategy], [{str(ROOT / "scenes/dispersed.yaml")!r}], parse_seeds("0-39"))
            evaluate(jobs, Path(sys.argv[1]), LocalBackend(2), fn=Synthetic(work_ms=100), progress=False)
    """)
    )
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "backend")}
    proc = subprocess.Popen(
        [sys.executable, str(script), str(out)], env=env, stderr=subprocess.PIPE, text=True
    )
    log = out / "episodes.jsonl"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and (not log.exists() or len(log.read_text().splitlines()) < 6):
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert "interrupted" in err
    first = keys(log)
    assert 6 <= len(first) < 40
    proc = subprocess.run(
        [sys.executable, str(script), str(out)], env=env, capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0, proc.stderr
    got = keys(log)
    assert got[: len(first)] == first
    assert len(got) == len(set(got)) == 40
