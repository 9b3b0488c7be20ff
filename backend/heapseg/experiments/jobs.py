"""What a worker does with a job: run the episode and turn it into one line of ``episodes.jsonl``.

The episode function is a parameter (`JobFn`), so the machinery (pools, Ray, resuming, tables) can be driven
by a cheap stand-in (`heapseg.experiments.synthetic`) as well as by real MuJoCo episodes (`episode_summary`).
A job that raises is recorded as a failure with its error; it never stops the run.
"""

from __future__ import annotations

import contextlib
import os
import traceback
from collections.abc import Callable
from functools import cache
from importlib import metadata
from typing import TYPE_CHECKING, Any

from heapseg.experiments.plan import Job, scene_class

if TYPE_CHECKING:
    from heapseg.episode import Episode

JobFn = Callable[[Job], dict[str, Any]]
"""Runs one episode and returns its summary as a dict (`EpisodeSummary.to_dict()`)."""

THREAD_VARS = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "NUMEXPR_NUM_THREADS",
    "LP_NUM_THREADS",
)
"""Set to 1 in every worker, so N workers use N cores and not N times the BLAS (and llvmpipe EGL) threads."""

WALL_FIELDS = ("wall_seconds",)
"""Fields that depend on the machine and its load, not on the seed: left out when runs are compared."""


def single_thread_env() -> dict[str, str]:
    return {name: "1" for name in THREAD_VARS}


def init_worker() -> None:
    """Pool initializer: one thread per worker, and heapseg's heavy imports done once per process."""
    os.environ.update(single_thread_env())
    with contextlib.suppress(ImportError):  # an incomplete checkout still runs stand-in jobs
        import heapseg.episode  # noqa: F401


def job_episode(job: Job) -> Episode:
    """The episode `job` names: its files loaded, its seed and action budget."""
    from heapseg.control.loader import load_strategy
    from heapseg.episode import Episode
    from heapseg.scene import load_scene

    return Episode(
        load_scene(job.scene_file),
        load_strategy(job.strategy_file),
        seed=job.seed,
        max_actions=job.max_actions,
    )


def episode_summary(job: Job) -> dict[str, Any]:
    """The real job: load the files, run the MuJoCo episode to its end, return its summary."""
    with job_episode(job) as ep:
        return ep.run().to_dict()


@cache
def versions() -> dict[str, str]:
    out = {}
    for dist in ("heapseg", "mujoco"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = "unknown"
    return out


def header(job: Job) -> dict[str, Any]:
    """The fields every line carries, whether the episode finished or crashed."""
    return {
        "strategy": job.strategy,
        "scene": job.scene,
        "seed": job.seed,
        "scene_class": scene_class(job.scene),
        "strategy_file": job.strategy_file,
        "scene_file": job.scene_file,
        "strategy_sha256": job.strategy_sha256,
        "scene_sha256": job.scene_sha256,
        "max_actions": job.max_actions,
        "versions": versions(),
    }


def failure(job: Job, error: str, detail: str = "") -> dict[str, Any]:
    return {**header(job), "ok": False, "error": error, "traceback": detail}


def execute(fn: JobFn, job: Job) -> dict[str, Any]:
    """Run `fn` on `job` in the worker; a crash becomes a failure line, not an exception."""
    try:
        summary = fn(job)
    except Exception as exc:
        return failure(job, f"{type(exc).__name__}: {exc}", traceback.format_exc(limit=8))
    return {**summary, **header(job), "ok": True, "error": None}
