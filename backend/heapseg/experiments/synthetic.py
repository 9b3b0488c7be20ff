"""A stand-in for a MuJoCo episode: a summary of the right shape, a pure function of the job.

It drives the machinery (pools, Ray, resuming, tables, plots) in tests and benches without a simulation,
and can burn CPU for a while (`work_ms`) so that scaling with workers can be measured.
"""

from __future__ import annotations

import hashlib
import random
import time
from dataclasses import dataclass
from typing import Any

from heapseg.control.vocabulary import DEFAULT_STOPPED, SCENE_STATES
from heapseg.episode.summary import EpisodeSummary, RobotCounts, TruthCounts
from heapseg.experiments.plan import Job
from heapseg.vocabulary import ActionKind, Pathological, Role, SceneState


@dataclass(frozen=True)
class Synthetic:
    """A picklable job function: ``Synthetic(work_ms=50, crash_seeds=(3,))(job) -> summary``."""

    work_ms: float = 0.0
    """CPU time to burn per episode (a busy loop, so workers really compete for cores)."""
    crash_seeds: tuple[int, ...] = ()
    """Seeds whose episode raises, to exercise failure lines."""

    def __call__(self, job: Job) -> dict[str, Any]:
        return self.summary(job).to_dict()

    def summary(self, job: Job) -> EpisodeSummary:
        t0 = time.perf_counter()
        if job.seed in self.crash_seeds:
            raise RuntimeError(f"synthetic crash on seed {job.seed}")
        digest = hashlib.sha256(f"{job.strategy}|{job.scene}|{job.seed}".encode()).digest()
        rng = random.Random(digest)
        x = 0
        while (time.perf_counter() - t0) * 1e3 < self.work_ms:
            x = (x * 1103515245 + 12345) % 2**31
        objects = rng.randint(3, 12)
        removed = rng.randint(0, objects)
        picks = removed + rng.randint(0, 4)
        pushes, shakes = rng.randint(0, 5), rng.randint(0, 3)
        looks = 1 + picks + pushes + shakes
        seen = {s: rng.randint(0, 3) for s in SCENE_STATES}
        converged = removed == objects
        tool_changes = rng.randint(0, 2)
        lost = rng.randint(0, 1)
        return EpisodeSummary(
            scene=job.scene,
            strategy=job.strategy,
            seed=job.seed,
            converged=converged,
            final_state=SceneState.EMPTY if converged else DEFAULT_STOPPED,
            last_scene_state=SceneState.EMPTY if converged else SceneState.OVERLAPPED,
            why="goal EMPTY reached" if converged else "stopped by the failure budget",
            actions={
                ActionKind.LOOK: looks,
                ActionKind.PICK: picks,
                ActionKind.PUSH: pushes,
                ActionKind.SHAKE: shakes,
                Role.TOOL_CHANGE: tool_changes,
            },
            objects=objects,
            objects_removed=removed,
            objects_lost=lost,
            tool_losses=rng.randint(0, 1),
            pathological={Pathological.UNABLE_TO_PICK: picks - removed} if picks > removed else {},
            states_visited={s: n for s, n in seen.items() if n},
            scene_states_seen={s: n for s, n in seen.items() if n},
            pick_attempts=picks,
            picks_succeeded=removed,
            max_consecutive_failures=rng.randint(0, 12),
            steps=looks,
            sim_seconds=round(rng.uniform(10, 100), 3),
            wall_seconds=round(time.perf_counter() - t0, 3),
            truth=TruthCounts(objects_in_bin=removed, objects_in_tray=max(0, objects - removed - lost)),
            robot=RobotCounts(objects_picked=removed, objects_reported_lost=lost),
        )
