"""Physical budgets (issue 12): a request out of range never moves; a running action ends at its simulated or
wall-clock budget, or when its owner cancels it from another thread, with a clear outcome."""

from __future__ import annotations

import math
import threading
import time

import mujoco
import pytest

from heapseg.actions import ActionExecutor
from heapseg.actions.budget import INTERRUPTED, OVER_BUDGET, REFUSED, ActionBudget
from heapseg.actions.params import ActionParams
from heapseg.control.model import ActionRequest

from ._cells import ObjectSpec, cell

TUBE = ObjectSpec("tube", (0.2, 0.05), (0.0, 0.0))


def _stage(c: object) -> list[float]:
    m, d = c.m, c.d  # type: ignore[attr-defined]
    return [
        float(d.ctrl[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, n)]) for n in ("stage_x", "stage_y")
    ]


@pytest.mark.parametrize(
    ("request_", "why"),
    [
        (ActionRequest("shake", duration=1e12), "shake duration must be more than 0 to 10 s, got 1e+12"),
        (ActionRequest("shake", duration=math.nan), "shake duration must be"),
        (ActionRequest("shake", amplitude=math.inf), "shake amplitude must be"),
        (ActionRequest("shake", frequency=-1.0), "shake frequency must be"),
        (
            ActionRequest(
                "push", tool="gripper", point=(0.0, 0.0, 0.05), direction=(1.0, 0.0), distance=50.0
            ),
            "push distance must be",
        ),
        (ActionRequest("pick", tool="gripper", point=(math.nan, 0.0, 0.05)), "point must be finite numbers"),
        (
            ActionRequest("push", tool="gripper", point=(0.0, 0.0, 0.05), direction=(math.inf, 0.0)),
            "direction",
        ),
    ],
)
def test_a_request_out_of_range_is_refused_before_anything_moves(request_: ActionRequest, why: str) -> None:
    c = cell(TUBE)
    qpos, t0 = c.d.qpos.copy(), c.d.time
    out = ActionExecutor(c, {}).execute(request_)
    assert (out.event, out.pathological, out.final_state) == (REFUSED, None, "REFUSED")
    assert why in out.steps[-1].result
    assert c.d.time == t0 and (c.d.qpos == qpos).all()


def test_a_shake_past_its_simulated_budget_ends_over_budget_with_the_stage_at_rest() -> None:
    """A duration beyond every range, as code (not a checked file) could set it: the budget ends it."""
    c = cell(TUBE)
    runner = ActionExecutor(c, ActionParams(shake_duration=1e12), budget=ActionBudget(sim_seconds=0.5))
    start = time.perf_counter()
    out = runner.execute(ActionRequest("shake"))
    assert (out.event, out.final_state, out.pathological) == (OVER_BUDGET, "OVER_BUDGET", None)
    assert 0.5 <= out.sim_seconds < 0.51
    assert "ran past its 0.5 s simulated" in out.steps[-1].result
    assert _stage(c) == [0.0, 0.0]
    assert time.perf_counter() - start < 30


def test_a_move_past_its_wall_clock_budget_ends_over_budget() -> None:
    c = cell(TUBE)
    runner = ActionExecutor(c, {}, budget=ActionBudget(wall_seconds=0.0))
    out = runner.execute(ActionRequest("push", tool="gripper", point=(0.0, 0.0, 0.05), direction=(1.0, 0.0)))
    assert out.event == OVER_BUDGET and "wall-clock" in out.steps[-1].result
    assert out.sim_seconds < 0.01  # ended at its first step


def test_an_owner_cancels_a_running_action_from_another_thread() -> None:
    c = cell(TUBE)
    runner = ActionExecutor(c, ActionParams(shake_duration=1e12), budget=ActionBudget(sim_seconds=1e9))
    outcome = []
    worker = threading.Thread(target=lambda: outcome.append(runner.execute(ActionRequest("shake"))))
    worker.start()
    time.sleep(0.5)
    asked = time.perf_counter()
    runner.cancel.set()
    worker.join(timeout=30)
    assert not worker.is_alive()
    assert time.perf_counter() - asked < 2.0
    (out,) = outcome
    assert out.event == INTERRUPTED and out.sim_seconds > 0 and _stage(c) == [0.0, 0.0]
    assert runner.execute(ActionRequest("look")).event == INTERRUPTED  # until the owner clears it
    runner.cancel.clear()
    assert runner.execute(ActionRequest("look")).event == "parked"


def test_within_the_budget_an_action_runs_as_before() -> None:
    c = cell(TUBE)
    out = ActionExecutor(c, {}).execute(ActionRequest("shake", amplitude=0.015, frequency=4.0, duration=1.0))
    assert out.event == "shaken" and out.sim_seconds > 1.0
