"""`evaluate`: run the planned episodes that are not yet in ``DIR/episodes.jsonl``, then write the tables
and plots of all the planned ones."""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from heapseg.experiments.backends import Backend
from heapseg.experiments.jobs import JobFn, episode_summary
from heapseg.experiments.plan import Job, Key, PlanError
from heapseg.experiments.plots import write_plots
from heapseg.experiments.results import ResultsLog, key_of
from heapseg.experiments.tables import write_tables

EPISODES = "episodes.jsonl"


@dataclass(frozen=True)
class Evaluation:
    """What a call to `evaluate` did."""

    records: list[dict[str, Any]]
    """The lines of the planned episodes (earlier runs' included), in file order."""
    ran: int
    """Episodes run by this call (the others were already in the file)."""
    skipped: int
    """Planned episodes found in the file and not run again."""
    failures: int
    """Planned episodes recorded as crashed."""
    seconds: float
    files: dict[str, Path]
    """The tables and plots written."""


def _check_compatible(log: ResultsLog, jobs: list[Job]) -> None:
    """A resumed run must be the same experiment: same strategy file contents, same action budget."""
    by_key = {key_of(r): r for r in log}
    for job in jobs:
        old = by_key.get(job.key)
        if old is None:
            continue
        if old.get("strategy_sha256") != job.strategy_sha256:
            raise PlanError(
                f"{log.path} holds results of a different {job.strategy_file} (its hash changed); "
                "use another --out or move the file away"
            )
        if old.get("max_actions") != job.max_actions:
            raise PlanError(
                f"{log.path} was run with --max-actions {old.get('max_actions')}, not "
                f"{job.max_actions}; use another --out"
            )


def evaluate(
    jobs: list[Job],
    out: Path,
    backend: Backend,
    fn: JobFn = episode_summary,
    progress: bool = True,
    reports: bool = True,
) -> Evaluation:
    """Run the jobs not yet in ``out/episodes.jsonl`` (appending each as it finishes), then report.

    Interrupting (KeyboardInterrupt, SIGTERM turned into SystemExit) keeps every finished episode; calling
    again with the same jobs runs only the rest.
    """
    from tqdm import tqdm

    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    planned: set[Key] = {j.key for j in jobs}
    with ResultsLog(out / EPISODES) as log:
        _check_compatible(log, jobs)
        todo = [j for j in jobs if j.key not in log]
        skipped = len(jobs) - len(todo)
        failures = sum(1 for r in log if key_of(r) in planned and not r.get("ok", True))
        ran = 0
        bar = tqdm(
            total=len(jobs),
            initial=skipped,
            unit="ep",
            desc="episodes",
            disable=not progress,
            file=sys.stderr,
            dynamic_ncols=True,
            smoothing=0.1,
        )
        bar.set_postfix(failures=failures)
        try:
            if todo:
                for record in backend.imap(fn, todo):
                    if log.append(record):
                        ran += 1
                        if not record.get("ok", True):
                            failures += 1
                            bar.write(
                                f"episode {record['strategy']} / {record['scene']} / seed {record['seed']} "
                                f"failed: {record['error']}"
                            )
                        bar.update(1)
                        bar.set_postfix(failures=failures)
        except (KeyboardInterrupt, SystemExit):
            bar.close()
            print(
                f"interrupted: {len(planned & log.keys)} of {len(jobs)} episodes are in {log.path}; "
                "run the same command again to resume",
                file=sys.stderr,
            )
            raise
        bar.close()
        records = [r for r in log if key_of(r) in planned]
    files: dict[str, Path] = {}
    if reports and records:
        files.update(write_tables(records, out))
        files.update(write_plots(records, out))
    return Evaluation(records, ran, skipped, failures, time.perf_counter() - t0, files)
