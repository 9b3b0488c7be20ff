"""The metrics on hand-made summaries, where the right answer is known."""

from __future__ import annotations

from typing import Any

import pytest

from heapseg.experiments import metrics as M


def summary(**over: Any) -> dict[str, Any]:
    s: dict[str, Any] = {
        "converged": True,
        "objects": 4,
        "objects_removed": 4,
        "objects_lost": 0,
        "tool_losses": 0,
        "actions": {"look": 6, "pick": 4, "push": 1, "shake": 0, "tool_change": 1},
        "pick_attempts": 4,
        "picks_succeeded": 4,
        "max_consecutive_failures": 0,
        "pathological": {},
        "states_visited": {"START": 1, "OVERLAPPED": 2, "DISPERSED": 2, "EMPTY": 1},
        "scene_states_seen": {"OVERLAPPED": 2, "DISPERSED": 2, "EMPTY": 1},
        "ok": True,
    }
    s.update(over)
    return s


def test_per_episode() -> None:
    s = summary()
    assert M.manipulations(s) == 5  # looks and tool changes do not count
    assert M.completed(s)
    assert M.grasp_success(s) == 1.0
    assert M.action_efficiency(s) == pytest.approx(4 / 5)
    assert M.actions_per_object(s) == pytest.approx(5 / 4)
    assert M.look_shares(s) == {
        "EMPTY": 0.2,
        "DISPERSED": 0.4,
        "OVERLAPPED": 0.4,
        "AMBIGUOUS": 0.0,
        "UNSTABLE": 0.0,
    }
    assert M.entered(s, "OVERLAPPED") and not M.entered(s, "AMBIGUOUS")


def test_completion_needs_every_object_and_at_most_ten_failures_in_a_row() -> None:
    assert M.completed(summary(max_consecutive_failures=10))
    assert not M.completed(summary(max_consecutive_failures=11))
    assert not M.completed(summary(objects_removed=3))
    # converged (the sensors saw EMPTY) is not completion: a hidden object can remain
    s = summary(objects_removed=3)
    assert M.converged(s) and not M.completed(s)


def test_undefined_ratios_are_none() -> None:
    empty = summary(
        objects=0,
        objects_removed=0,
        pick_attempts=0,
        picks_succeeded=0,
        actions={"look": 1, "pick": 0, "push": 0, "shake": 0, "tool_change": 0},
    )
    assert M.grasp_success(empty) is None
    assert M.action_efficiency(empty) is None
    assert M.actions_per_object(empty) is None


def test_aggregate_pools_and_skips_crashes() -> None:
    a = summary()
    b = summary(
        converged=False,
        objects_removed=1,
        pick_attempts=6,
        picks_succeeded=1,
        tool_losses=2,
        objects_lost=1,
        max_consecutive_failures=12,
        pathological={"sensor_damaged": 1, "lost_tool": 2},
        actions={"look": 10, "pick": 6, "push": 0, "shake": 3, "tool_change": 0},
        states_visited={"START": 1, "AMBIGUOUS": 3, "sensor_damaged": 1},
        scene_states_seen={"AMBIGUOUS": 5},
    )
    crashed = {"ok": False, "error": "RuntimeError: boom"}
    agg = M.aggregate([a, b, crashed])
    assert (agg.episodes, agg.crashed) == (3, 1)
    assert agg.converged_rate == 0.5
    assert agg.completion_rate == 0.5
    assert agg.grasp_success == pytest.approx(5 / 10)  # pooled: (4 + 1) / (4 + 6)
    assert agg.action_efficiency == pytest.approx(5 / 14)  # (4 + 1) / ((4+1+0) + (6+0+3))
    assert agg.actions_per_object == pytest.approx(14 / 5)
    assert agg.actions["pick"] == 5.0 and agg.actions["shake"] == 1.5
    assert agg.tool_losses == 1.0 and agg.object_losses == 0.5 and agg.sensor_damage == 0.5
    assert agg.objects_removed == pytest.approx((1 + 0.25) / 2)
    assert agg.entered["AMBIGUOUS"] == 0.5 and agg.entered["EMPTY"] == 0.5 and agg.entered["START"] == 1.0
    assert agg.look_share["AMBIGUOUS"] == pytest.approx(5 / 10)
    assert sum(agg.look_share.values()) == pytest.approx(1.0)


def test_aggregate_of_crashes_only_has_no_rates() -> None:
    agg = M.aggregate([{"ok": False, "error": "x"}])
    assert agg.crashed == 1 and agg.converged_rate is None and agg.grasp_success is None
