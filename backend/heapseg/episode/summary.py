"""What an episode did, in numbers: the summary `heapseg run --json` prints and each line of
``episodes.jsonl`` carries (`heapseg.experiments.metrics` reads it)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from heapseg.control.catalogue import ACTIONS
from heapseg.vocabulary import Role


def summary_actions() -> tuple[str, ...]:
    """The action counts a summary reports: Looks, each manipulation kind, and tool changes (fetching or
    putting away a tool, also on the way to a pick or push)."""
    kinds = (k for k, spec in ACTIONS.items() if spec.role is Role.SENSING or spec.role.manipulation)
    return (*kinds, Role.TOOL_CHANGE.value)


@dataclass(frozen=True)
class TruthCounts:
    """Simulation truth at the end, for evaluation (the robot never reads it)."""

    objects_in_bin: int
    objects_in_tray: int


@dataclass(frozen=True)
class RobotCounts:
    """What the robot's own sensors reported."""

    objects_picked: int
    """Picks that ended with the object let go over the bin."""
    objects_reported_lost: int
    """Objects the robot reported lost (away from the workspace, or with its tool)."""


@dataclass(frozen=True)
class EpisodeSummary:
    """One episode's summary: what it did, in numbers.

    The mappings are plain dicts (so that ``dataclasses.asdict`` and JSON take the summary as it is); treat
    them as read-only."""

    scene: str
    strategy: str
    seed: int
    converged: bool
    """The automaton reached its goal state."""
    final_state: str
    last_scene_state: str | None
    """The scene state of the last Look (None before any)."""
    why: str
    """Why the episode ended."""
    actions: dict[str, int]
    """Counts by `summary_actions` (look: every Look taken, also those after an action)."""
    objects: int
    objects_removed: int
    """Objects in the release bin at the end (simulation truth: a pick may carry two)."""
    objects_lost: int
    """Objects neither in the bin nor in the tray at the end (simulation truth)."""
    tool_losses: int
    pathological: dict[str, int]
    """Pathological states the action sensors reported, by name."""
    states_visited: dict[str, int]
    """Entries into each automaton state."""
    scene_states_seen: dict[str, int]
    """Looks that saw each scene state."""
    pick_attempts: int
    picks_succeeded: int
    max_consecutive_failures: int
    steps: int
    sim_seconds: float
    wall_seconds: float
    truth: TruthCounts
    robot: RobotCounts

    def to_dict(self) -> dict[str, Any]:
        """The summary as JSON-able data, fields in declaration order (the keys of ``heapseg run --json``)."""
        return dataclasses.asdict(self)
