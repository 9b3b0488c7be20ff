"""The local pool and Ray run the same jobs to the same lines; a crashing episode is a failure line."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

from heapseg.experiments import Job, LocalBackend, RayBackend, evaluate
from heapseg.experiments.jobs import WALL_FIELDS, episode_summary
from heapseg.experiments.synthetic import Synthetic

from .conftest import ROOT

FN = Synthetic(work_ms=2, crash_seeds=(2,))


def comparable(records: list[dict[str, Any]]) -> list[str]:
    out = []
    for r in records:
        r = {k: v for k, v in r.items() if k not in (*WALL_FIELDS, "traceback")}
        out.append(json.dumps(r, sort_keys=True))
    return sorted(out)


def test_local_pool_records_every_job_once_and_crashes_as_failures(jobs: list[Job], tmp_path: Path) -> None:
    result = evaluate(jobs, tmp_path, LocalBackend(2), fn=FN, progress=False)
    lines = (tmp_path / "episodes.jsonl").read_text().splitlines()
    assert len(lines) == len(jobs) == result.ran
    assert {tuple(json.loads(x)[k] for k in ("strategy", "scene", "seed")) for x in lines} == {
        j.key for j in jobs
    }
    failed = [r for r in result.records if not r["ok"]]
    assert len(failed) == result.failures == 6 and all("synthetic crash" in r["error"] for r in failed)
    for name in (
        "by-strategy.csv",
        "by-strategy.md",
        "by-scene-class.csv",
        "convergence.png",
        "losses.png",
        "actions-per-object.png",
        "look-share.png",
    ):
        assert (tmp_path / name).stat().st_size > 0
    assert all(r["versions"]["mujoco"] and len(r["strategy_sha256"]) == 64 for r in result.records)


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray is not installed")
def test_real_short_episodes_agree_across_backends(tmp_path: Path) -> None:
    from heapseg.experiments import parse_seeds, plan

    jobs = plan(
        [str(ROOT / "strategies/strategy-1.yaml")],
        [str(ROOT / "scenes/dispersed.yaml"), str(ROOT / "scenes/overlapped.yaml")],
        parse_seeds("0"),
        max_actions=2,
    )
    local = evaluate(
        jobs, tmp_path / "local", LocalBackend(2), fn=episode_summary, progress=False, reports=False
    )
    ray = evaluate(jobs, tmp_path / "ray", RayBackend(2), fn=episode_summary, progress=False, reports=False)
    assert all(r["ok"] for r in local.records), [r.get("error") for r in local.records]
    assert comparable(local.records) == comparable(ray.records)
