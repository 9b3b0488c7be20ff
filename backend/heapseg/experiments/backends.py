"""Where the episodes run: a local process pool, or Ray. Both take the same jobs and the same job function
and yield the same records (in the order they finish), so results do not depend on the backend.

Every worker runs one episode at a time on one thread (`single_thread_env`): N workers use N cores. MuJoCo
and its EGL context live in the worker process; heapseg is imported once per process.
"""

from __future__ import annotations

import multiprocessing
import os
from abc import ABC, abstractmethod
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from typing import Any

from heapseg.errors import HeapsegError
from heapseg.experiments.jobs import JobFn, execute, failure, init_worker, single_thread_env
from heapseg.experiments.plan import Job, PlanError

BACKENDS = ("local", "ray")

MAX_CRASHES = 2
"""A job in flight when a worker process died this many times is recorded as a failure, not retried."""


class Backend(ABC):
    """Runs jobs; `imap` yields one record per job as each finishes."""

    def __init__(self, workers: int) -> None:
        if workers < 1:
            raise PlanError(f"--workers must be at least 1, got {workers}")
        self.workers = workers

    @abstractmethod
    def imap(self, fn: JobFn, jobs: Sequence[Job]) -> Iterator[dict[str, Any]]: ...


@contextmanager
def _environment(env: dict[str, str]) -> Iterator[None]:
    """Set `env` in this process for the block, so spawned children inherit it before they import numpy."""
    old = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class LocalBackend(Backend):
    """A pool of `workers` processes (spawn context: a fresh interpreter each, no forked MuJoCo state).

    At most `workers` jobs are in flight, so when a worker process dies (a segfault in the simulator) only
    the jobs that were running are suspected: each is retried once in a new pool, then recorded as a failure.
    """

    def imap(self, fn: JobFn, jobs: Sequence[Job]) -> Iterator[dict[str, Any]]:
        queue = list(jobs)
        crashes: dict[tuple[str, str, int], int] = {}
        dead_pools = 0
        with _environment(single_thread_env()):
            while queue:
                pool = ProcessPoolExecutor(
                    self.workers, mp_context=multiprocessing.get_context("spawn"), initializer=init_worker
                )
                running: dict[Future[dict[str, Any]], Job] = {}
                finished = 0
                try:
                    while queue or running:
                        while queue and len(running) < self.workers:
                            job = queue.pop(0)
                            running[pool.submit(execute, fn, job)] = job
                        done, _ = wait(running, return_when=FIRST_COMPLETED)
                        try:
                            records = [f.result() for f in done]
                        except BrokenProcessPool:
                            break
                        for f, record in zip(done, records, strict=True):
                            running.pop(f)
                            finished += 1
                            yield record
                except BaseException:
                    _stop(pool)
                    raise
                pool.shutdown(wait=True)
                if not running:
                    continue
                dead_pools = 0 if finished else dead_pools + 1
                if dead_pools >= MAX_CRASHES:
                    raise HeapsegError(
                        "the worker processes die before finishing any episode "
                        "(is the main module guarded by `if __name__ == '__main__'`?)"
                    )
                retry = []
                for job in running.values():
                    crashes[job.key] = crashes.get(job.key, 0) + 1
                    if crashes[job.key] >= MAX_CRASHES:
                        yield failure(job, f"the worker process died ({MAX_CRASHES} times running it)")
                    else:
                        retry.append(job)
                queue = retry + queue


def _stop(pool: ProcessPoolExecutor) -> None:
    """Interrupted: drop the queued jobs and end this pool's own workers now (their episodes are not recorded,
    so a resumed run does them again)."""
    processes = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=5)


class RayBackend(Backend):
    """Ray tasks, one CPU each, on a local Ray started for the run (`num_cpus = workers`) or on the cluster at
    `address`. A task whose worker dies is recorded as a failure."""

    def __init__(self, workers: int, address: str | None = None) -> None:
        super().__init__(workers)
        self.address = address

    def imap(self, fn: JobFn, jobs: Sequence[Job]) -> Iterator[dict[str, Any]]:
        try:
            import ray
        except ImportError:
            raise HeapsegError("--backend ray: ray is not installed (pip install ray)") from None
        runtime_env = {"env_vars": single_thread_env()}
        if self.address:
            ray.init(address=self.address, runtime_env=runtime_env, log_to_driver=False)
        else:
            ray.init(
                num_cpus=self.workers,
                include_dashboard=False,
                runtime_env=runtime_env,
                log_to_driver=False,
                configure_logging=False,
            )
        remaining: list[Any] = []
        try:
            task = ray.remote(num_cpus=1, max_retries=0)(execute)
            fn_ref = ray.put(fn)
            refs = {task.remote(fn_ref, job): job for job in jobs}
            remaining = list(refs)
            while remaining:
                done, remaining = ray.wait(remaining, num_returns=1)
                for ref in done:
                    try:
                        yield ray.get(ref)
                    except ray.exceptions.RayError as exc:
                        yield failure(refs[ref], f"{type(exc).__name__}: {exc}".splitlines()[0])
        finally:
            for ref in remaining:
                ray.cancel(ref, force=True)
            ray.shutdown()


def make_backend(name: str, workers: int, address: str | None = None) -> Backend:
    if name == "local":
        if address:
            raise PlanError("--address is for --backend ray")
        return LocalBackend(workers)
    if name == "ray":
        return RayBackend(workers, address)
    raise PlanError(f"--backend: unknown backend {name!r} (one of {', '.join(BACKENDS)})")
