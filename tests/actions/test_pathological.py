"""Each pathological state brought about on purpose, detected from sensors, and its recovery."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from heapseg.actions import STRATEGY_1, ActionExecutor
from heapseg.actions import pick as pick_action
from heapseg.actions.context import ActionContext
from heapseg.cell.cell import Cell
from heapseg.cell.config import RobotConfig
from heapseg.control.model import ActionRequest

from ._cells import ObjectSpec, cell, in_bin, pick, settle, top

HEAVY_TUBE = ObjectSpec("tube", (0.30, 0.05), (0.0, 0.0), mass=0.44)


def off_centre(c: Cell, dx: float) -> np.ndarray:
    p = top(c)
    p[0] += dx
    return p


def test_out_of_reach_then_pick_another() -> None:
    c = cell(
        ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.22, 0.15), mass=0.2),
        ObjectSpec("parcel", (0.10, 0.06, 0.05), (-0.05, 0.0), mass=0.2),
        robot=RobotConfig(reach_radius=0.22),
    )
    runner = ActionExecutor(c, {})
    out = pick(runner, c, 0)
    assert (out.event, out.pathological) == ("unreachable", "unable_to_reach_object")
    assert out.sim_seconds < 0.01
    assert pick(runner, c, 1).event == "picked"


def test_off_centre_pick_over_the_torque_threshold_is_refused_and_put_back() -> None:
    c = cell(HEAVY_TUBE)
    out = pick(ActionExecutor(c, {}), c, point=off_centre(c, 0.11), shape="tube")
    assert (out.event, out.pathological) == ("refused", "unable_to_pick")
    assert out.measured["torque"] > 0.4
    settle(c)
    assert c.objects_in_tray()


def test_raised_thresholds_accept_the_same_pick() -> None:
    c = cell(HEAVY_TUBE)
    out = pick(ActionExecutor(c, STRATEGY_1), c, point=off_centre(c, 0.11), shape="tube")
    assert out.event == "picked", out.final_state
    settle(c)
    assert in_bin(c)


def test_over_the_rating_the_sensor_is_damaged_and_stays_so() -> None:
    c = cell(HEAVY_TUBE, robot=RobotConfig(torque_rating=0.3))
    runner = ActionExecutor(c, STRATEGY_1)
    out = pick(runner, c, point=off_centre(c, 0.11), shape="tube")
    assert (out.event, out.pathological) == ("damaged", "sensor_damaged")
    assert runner.execute(ActionRequest("look")).pathological == "sensor_damaged"


def test_suction_tool_slips_off_with_its_object() -> None:
    c = cell(
        ObjectSpec("parcel", (0.15, 0.08, 0.05), (0.0, 0.0), mass=0.44),
        robot=RobotConfig(tool_hold_torque=0.12),
    )
    runner = ActionExecutor(c, STRATEGY_1)
    out = pick(runner, c, tool="suction", point=off_centre(c, 0.06))
    assert out.pathological == "tool_and_object_lost", out.final_state
    assert out.tool == "gripper"
    again = runner.execute(ActionRequest("get_tool", tool="suction"))
    assert again.event == "got_tool" and again.tool == "suction"


def test_a_tool_shaken_off_in_a_failed_pick_is_reported_lost() -> None:
    """A torque peak past the coupling's limit (a held tube swinging into the fingers) can end a pick in a
    collision with the tool gone: the retreat weighs the tool hanging free and reports the loss, with the
    object when it was held, instead of unable_to_pick; a tool still there is not reported lost."""
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.0, 0.0)))
    runner = ActionExecutor(c, {})
    auto, retreat = pick_action.PICK_SUCTION, pick_action.handlers("suction")["RETREAT_BLOCKED"]
    request = ActionRequest("pick", tool="suction", point=tuple(float(v) for v in top(c)))
    for holding, shaken_off, expected in (
        ("suction", False, None),
        ("suction", True, "tool_and_object_lost"),
        (None, True, "lost_tool"),
    ):
        assert runner.execute(ActionRequest("get_tool", tool="suction")).tool == "suction"
        ctx = ActionContext(c, runner.params, request)
        ctx.holding = holding
        if shaken_off:
            c.robot.tools.decouple("suction")
        final = auto.finals[auto.next("RETREAT_BLOCKED", retreat(ctx))]
        assert final.pathological == (expected or "unable_to_pick")
        assert c.robot.tool == ("gripper" if shaken_off else "suction")


def test_push_tool_slips_off_then_get_tool_recovers() -> None:
    c = cell(
        ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.0, 0.0), mass=0.44),
        robot=RobotConfig(tool_hold_torque=0.15),
    )
    runner = ActionExecutor(c, STRATEGY_1)
    out = runner.execute(
        ActionRequest("push", tool="push_tool", point=(0.0, -0.03, 0.04), direction=(0.0, 1.0), distance=0.05)
    )
    assert (out.event, out.pathological) == ("tool_lost", "lost_tool"), out.final_state
    again = runner.execute(ActionRequest("get_tool", tool="push_tool"))
    assert again.event == "got_tool"
    assert c.robot.tools.state["push_tool"].spares == c.config.robot.tool_spares - 1


def test_a_tool_wrongly_believed_lost_falls_off_at_the_rack_and_a_spare_replaces_it() -> None:
    """The robot opens its jaws at the rack before taking a tool: a tool it believes lost but still holds
    falls off there (it does not ride along into the rack), and the magazine replaces it when next asked."""
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.0, 0.0)))
    runner = ActionExecutor(c, {})
    assert runner.execute(ActionRequest("get_tool", tool="suction")).event == "got_tool"
    c.robot.tool, c.robot.tool_weight = "gripper", 0.0  # a wrong conclusion that the tool was lost
    out = runner.execute(ActionRequest("get_tool", tool="push_tool"))
    assert out.event == "got_tool", out.steps[-2:]
    assert c.robot.tools.coupled() == "push_tool"
    again = runner.execute(ActionRequest("get_tool", tool="suction"))
    assert again.event == "got_tool", again.steps[-2:]
    assert c.robot.tools.state["suction"].spares == c.config.robot.tool_spares - 1


def test_getting_the_bare_gripper_puts_the_tool_away() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.0, 0.0)))
    runner = ActionExecutor(c, {})
    assert runner.execute(ActionRequest("get_tool", tool="suction")).tool == "suction"
    out = runner.execute(ActionRequest("get_tool", tool="gripper"))
    assert (out.event, out.pathological, out.tool) == ("released", None, "gripper")
    assert c.robot.tools.coupled() is None and c.robot.tools.state["suction"].racked


def test_no_spare_left_is_unable_to_get_tool() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.0, 0.0)), robot=RobotConfig(tool_spares=0))
    c.robot.tools.unlock("suction")  # the rack's tool fell out and there is no spare
    settle(c, 0.3)
    out = ActionExecutor(c, {}).execute(ActionRequest("get_tool", tool="suction"))
    assert (out.event, out.pathological) == ("no_tool", "unable_to_get_tool")


def test_object_dropped_over_the_tray() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.0, 0.0), mass=0.4))
    runner = ActionExecutor(c, replace(STRATEGY_1, grip_force=2.0))
    out = pick(runner, c)
    assert (out.event, out.pathological) == ("dropped", "lost_object_above_workspace"), out.final_state
    settle(c)
    assert c.objects_in_tray()
