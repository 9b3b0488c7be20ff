"""The episode summary: a frozen dataclass whose `to_dict` is the JSON of ``heapseg run --json`` and of the
lines of ``episodes.jsonl``, field for field and in that order."""

from __future__ import annotations

import dataclasses
import json

import pytest

from heapseg.episode.summary import EpisodeSummary, RobotCounts, TruthCounts, summary_actions
from heapseg.experiments.plan import Job
from heapseg.experiments.synthetic import Synthetic

KEYS = [
    "scene",
    "strategy",
    "seed",
    "converged",
    "final_state",
    "last_scene_state",
    "why",
    "actions",
    "objects",
    "objects_removed",
    "objects_lost",
    "tool_losses",
    "pathological",
    "states_visited",
    "scene_states_seen",
    "pick_attempts",
    "picks_succeeded",
    "max_consecutive_failures",
    "steps",
    "sim_seconds",
    "wall_seconds",
    "truth",
    "robot",
]
"""The summary's keys as `heapseg run --json` printed them before the summary was a dataclass."""


def example() -> EpisodeSummary:
    return EpisodeSummary(
        scene="overlapped",
        strategy="strategy-1",
        seed=0,
        converged=True,
        final_state="STOPPED",
        last_scene_state="EMPTY",
        why="goal EMPTY reached",
        actions={"look": 5, "pick": 4, "push": 0, "shake": 0, "tool_change": 1},
        objects=4,
        objects_removed=4,
        objects_lost=0,
        tool_losses=0,
        pathological={},
        states_visited={"EMPTY": 1, "OVERLAPPED": 3},
        scene_states_seen={"EMPTY": 1, "OVERLAPPED": 3},
        pick_attempts=4,
        picks_succeeded=4,
        max_consecutive_failures=0,
        steps=6,
        sim_seconds=41.2,
        wall_seconds=3.1,
        truth=TruthCounts(objects_in_bin=4, objects_in_tray=0),
        robot=RobotCounts(objects_picked=4, objects_reported_lost=0),
    )


def test_to_dict_is_the_json_of_a_run() -> None:
    d = example().to_dict()
    assert list(d) == KEYS
    assert d["truth"] == {"objects_in_bin": 4, "objects_in_tray": 0}
    assert d["robot"] == {"objects_picked": 4, "objects_reported_lost": 0}
    assert json.loads(json.dumps(d)) == d


def test_the_summary_is_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        example().converged = False  # type: ignore[misc]


def test_the_reported_actions() -> None:
    assert summary_actions() == ("look", "pick", "push", "shake", "tool_change")


def test_the_synthetic_episode_has_the_real_shape() -> None:
    job = Job("strategy-1", "overlapped", 3, "s.yaml", "o.yaml", "0" * 64, "0" * 64, None)
    d = Synthetic()(job)
    assert list(d) == KEYS and list(d["actions"]) == list(summary_actions())
    assert d["truth"]["objects_in_bin"] == d["objects_removed"]
