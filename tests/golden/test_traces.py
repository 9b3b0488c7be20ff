"""Behaviour is pinned: a few whole episodes give the same trace, step by step, as when they were recorded."""

from __future__ import annotations

import json

import pytest
from tests.golden.episodes import EPISODES, TRACES, name, trace


@pytest.mark.slow
@pytest.mark.parametrize(("scene", "strategy", "seed", "budget"), EPISODES, ids=lambda v: str(v))
def test_trace_is_unchanged(scene: str, strategy: str, seed: int, budget: int) -> None:
    path = TRACES / f"{name(scene, strategy, seed)}.jsonl"
    pinned = [json.loads(line) for line in path.read_text().splitlines()]
    fresh = trace(scene, strategy, seed, budget)
    for step, (old, new) in enumerate(zip(pinned, fresh, strict=False)):
        assert new == old, f"step {step} of {path.name} differs"
    assert len(fresh) == len(pinned)
