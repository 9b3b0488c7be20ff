"""Every metric of an evaluation, defined once, on episode summaries (the lines of ``episodes.jsonl``).

Two families:

- The paper's (Tsikos & Bajcsy, EXPERIMENTS): whether a strategy converges, how many actions of each kind it
  takes, how many tools and objects it loses, whether it damages the sensor, which states it enters.
- The push-and-grasp literature's (e.g. Zeng et al. 2018, "Learning synergies between pushing and
  grasping"): completion, grasp success and action efficiency.

A crashed episode (``ok: false``) has no summary: it counts in `Aggregate.crashed` and in no rate. Rates over
no episodes, and ratios over nothing, are None (shown as "-"), never 0.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from statistics import fmean
from typing import Any

from heapseg.control.catalogue import manipulations as catalogued_manipulations
from heapseg.control.vocabulary import SCENE_STATES
from heapseg.episode.summary import summary_actions
from heapseg.vocabulary import Pathological

Summary = Mapping[str, Any]
"""A line of ``episodes.jsonl``: `heapseg.episode.summary.EpisodeSummary.to_dict()` and the job's header."""

ACTION_KINDS = summary_actions()
MANIPULATIONS = catalogued_manipulations()
"""The paper's manipulation actions, which touch the heap; Looks and tool changes are not actions on the
scene."""
COMPLETION_MAX_FAILURES = 10
"""Completion allows at most this many consecutive failed actions (as in the grasping literature)."""


def converged(s: Summary) -> bool:
    """The automaton reached its goal state (EMPTY as the sensors see it)."""
    return bool(s["converged"])


def manipulations(s: Summary) -> int:
    """Actions on the heap: picks + pushes + shakes (`MANIPULATIONS`)."""
    return sum(int(s["actions"].get(k, 0)) for k in MANIPULATIONS)


def completed(s: Summary) -> bool:
    """Completion: every object removed, with no more than 10 consecutive failed actions on the way."""
    return (
        int(s["objects_removed"]) == int(s["objects"])
        and int(s["max_consecutive_failures"]) <= COMPLETION_MAX_FAILURES
    )


def grasp_success(s: Summary) -> float | None:
    """Successful picks / pick attempts in one episode; None without an attempt."""
    attempts = int(s["pick_attempts"])
    return int(s["picks_succeeded"]) / attempts if attempts else None


def action_efficiency(s: Summary) -> float | None:
    """Objects removed / actions on the heap (picks, pushes, shakes); 1.0 is one pick per object, no waste.
    None when the robot never acted (an empty tray)."""
    n = manipulations(s)
    return int(s["objects_removed"]) / n if n else None


def actions_per_object(s: Summary) -> float | None:
    """Actions on the heap per object removed; None when nothing was removed."""
    removed = int(s["objects_removed"])
    return manipulations(s) / removed if removed else None


def sensor_damage(s: Summary) -> int:
    """Times the action sensors reported the pathological state ``sensor_damaged``."""
    return int(s.get("pathological", {}).get(Pathological.SENSOR_DAMAGED, 0))


def entered(s: Summary, state: str) -> bool:
    """The automaton entered `state` at least once (a scene state, or a pathological one)."""
    return int(s.get("states_visited", {}).get(state, 0)) > 0


def look_shares(s: Summary) -> dict[str, float]:
    """Share of this episode's Looks that saw each scene state (sums to 1 over the Looks taken)."""
    seen = {k: int(s.get("scene_states_seen", {}).get(k, 0)) for k in SCENE_STATES}
    total = sum(seen.values())
    return {k: (v / total if total else 0.0) for k, v in seen.items()}


def _mean(values: Iterable[float | None]) -> float | None:
    vs = [v for v in values if v is not None]
    return fmean(vs) if vs else None


def _rate(flags: list[bool]) -> float | None:
    return sum(flags) / len(flags) if flags else None


@dataclass(frozen=True)
class Aggregate:
    """The metrics of a group of episodes (one strategy, or one strategy on one scene class)."""

    episodes: int
    """Lines in the group, crashed ones included."""
    crashed: int
    """Episodes that raised instead of finishing (recorded with their error)."""
    converged_rate: float | None
    """Paper: share of finished episodes whose automaton reached the goal state."""
    completion_rate: float | None
    """Literature: share of finished episodes that removed every object within 10 consecutive failures."""
    grasp_success: float | None
    """Literature: picks succeeded / pick attempts, pooled over the group's episodes."""
    action_efficiency: float | None
    """Literature: objects removed / actions on the heap, pooled over the group's episodes."""
    actions_per_object: float | None
    """Actions on the heap per object removed, pooled (the inverse of action efficiency)."""
    actions: dict[str, float]
    """Paper: mean actions of each kind per episode (look, pick, push, shake, tool_change)."""
    tool_losses: float | None
    """Paper: mean tool losses per episode."""
    object_losses: float | None
    """Paper: mean objects lost (dropped away from the workspace) per episode."""
    sensor_damage: float | None
    """Paper: mean ``sensor_damaged`` reports per episode."""
    objects_removed: float | None
    """Mean share of each episode's objects that were removed."""
    entered: dict[str, float] = field(default_factory=dict)
    """Paper: share of finished episodes that entered each state (scene and pathological)."""
    look_share: dict[str, float] = field(default_factory=dict)
    """Share of all Looks (time spent looking) that saw each scene state, pooled."""


def aggregate(records: Iterable[Summary]) -> Aggregate:
    """The metrics of a group of lines of ``episodes.jsonl``."""
    rows = list(records)
    ok = [r for r in rows if r.get("ok", True)]
    picks = sum(int(r["pick_attempts"]) for r in ok)
    removed = sum(int(r["objects_removed"]) for r in ok)
    acted = sum(manipulations(r) for r in ok)
    states = sorted({s for r in ok for s in r.get("states_visited", {})})
    looks = {k: sum(int(r.get("scene_states_seen", {}).get(k, 0)) for r in ok) for k in SCENE_STATES}
    all_looks = sum(looks.values())
    return Aggregate(
        episodes=len(rows),
        crashed=len(rows) - len(ok),
        converged_rate=_rate([converged(r) for r in ok]),
        completion_rate=_rate([completed(r) for r in ok]),
        grasp_success=sum(int(r["picks_succeeded"]) for r in ok) / picks if picks else None,
        action_efficiency=removed / acted if acted else None,
        actions_per_object=acted / removed if removed else None,
        actions={k: (fmean(int(r["actions"].get(k, 0)) for r in ok) if ok else 0.0) for k in ACTION_KINDS},
        tool_losses=_mean(int(r["tool_losses"]) for r in ok),
        object_losses=_mean(int(r["objects_lost"]) for r in ok),
        sensor_damage=_mean(sensor_damage(r) for r in ok),
        objects_removed=_mean(
            int(r["objects_removed"]) / int(r["objects"]) if int(r["objects"]) else None for r in ok
        ),
        entered={s: sum(entered(r, s) for r in ok) / len(ok) for s in states} if ok else {},
        look_share={k: (v / all_looks if all_looks else 0.0) for k, v in looks.items()},
    )
