"""The pinned episodes: (scene, strategy, seed, action budget), and the trace of one without its timings.

A trace pinned here was recorded by `python -m tests.golden.record`; the golden test compares a fresh run
with it line by line. Re-record only for a change of behaviour that is meant, and say which in the commit.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
TRACES = Path(__file__).resolve().parent / "traces"

EPISODES = (
    ("overlapped", "strategy-1", 0, 40),
    ("ambiguous", "strategy-3", 0, 40),
    ("dispersed", "strategy-2", 0, 40),
    ("unstable", "strategy-2", 1, 12),
    ("paper-heap", "strategy-4", 0, 8),
)

TIMINGS = frozenset({"wall_ms", "look_ms"})
"""Wall-clock fields: they differ from run to run and are not behaviour."""


def name(scene: str, strategy: str, seed: int) -> str:
    return f"{scene}--{strategy}--{seed}"


def without_timings(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def trace(scene: str, strategy: str, seed: int, max_actions: int) -> list[dict[str, Any]]:
    """The `heapseg run --trace` lines of one episode, timings removed, as JSON round-trips them."""
    from heapseg.control.loader import load_strategy
    from heapseg.episode import Episode
    from heapseg.scene import load_scene

    lines = []
    spec = load_scene(ROOT / "scenes" / f"{scene}.yaml")
    with Episode(
        spec, load_strategy(ROOT / "strategies" / f"{strategy}.yaml"), seed=seed, max_actions=max_actions
    ) as ep:
        while not ep.done:
            lines.append(without_timings(json.loads(json.dumps(ep.step().to_json()))))
    return lines
