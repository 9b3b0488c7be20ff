"""Tool acquisition and release at the rack (get_tool, release_tool), and the tool change a pick or push
makes when it needs a different tool than the one held.

A tool is verified by the finger-position sensor (the jaws closed on its handle) and by weight: the wrist
load grows by the tool's weight when it is lifted out of the rack, and shrinks by it when it is released.
"""

from __future__ import annotations

import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions import supervision as sv
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState, run
from heapseg.actions.context import ActionContext, Selection
from heapseg.cell.build.tools import HANDLE_WIDTH, TOOL_LENGTH, TOOL_MASS, rack_pose
from heapseg.cell.robot import GRAVITY
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import ActionKind, Pathological, Tool

TOOL_WEIGHT = TOOL_MASS * GRAVITY

GET_TOOL = ActionAutomaton(
    name=ActionKind.GET_TOOL,
    initial="CHECK",
    states={
        "CHECK": "(held tool?)",
        "RELEASE_OTHER": ActionKind.RELEASE_TOOL,
        "ABOVE_RACK": "move_to",
        "GRASP_HANDLE": "close",
        "LIFT_OUT": "lift",
        "VERIFY": "wait",
    },
    transitions=(
        ("CHECK", "held", "HAS_TOOL"),
        ("CHECK", "other", "RELEASE_OTHER"),
        ("CHECK", "free", "ABOVE_RACK"),
        ("CHECK", "unreachable", "NO_TOOL"),
        ("RELEASE_OTHER", "released", "ABOVE_RACK"),
        ("RELEASE_OTHER", Pathological.LOST_TOOL, "ABOVE_RACK"),
        ("ABOVE_RACK", "arrived", "GRASP_HANDLE"),
        ("ABOVE_RACK", ANY, "NO_TOOL"),
        ("GRASP_HANDLE", "coupled", "LIFT_OUT"),
        ("GRASP_HANDLE", ANY, "NO_TOOL"),
        ("LIFT_OUT", "lifted", "VERIFY"),
        ("LIFT_OUT", ANY, "NO_TOOL"),
        ("VERIFY", "tool", "GOT_TOOL"),
        ("VERIFY", ANY, "NO_TOOL"),
        (ANY, "damaged", "DAMAGED"),
    ),
    finals={
        "HAS_TOOL": FinalState("has_tool"),
        "GOT_TOOL": FinalState("got_tool"),
        "NO_TOOL": FinalState("no_tool", Pathological.UNABLE_TO_GET_TOOL),
        "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED),
    },
)

RELEASE_TOOL = ActionAutomaton(
    name=ActionKind.RELEASE_TOOL,
    initial="CHECK",
    states={
        "CHECK": "(held tool?)",
        "ABOVE_RACK": "move_to",
        "LOCK": "open",
        "LIFT_AWAY": "lift",
        "VERIFY": "wait",
    },
    transitions=(
        ("CHECK", "none", "NOTHING"),
        ("CHECK", "held", "ABOVE_RACK"),
        ("CHECK", "lost", "LOST"),
        ("CHECK", "unreachable", "LOST"),
        ("ABOVE_RACK", "arrived", "LOCK"),
        ("ABOVE_RACK", ANY, "LOST"),
        ("LOCK", "opened", "LIFT_AWAY"),
        ("LOCK", ANY, "LOST"),
        ("LIFT_AWAY", "lifted", "VERIFY"),
        ("LIFT_AWAY", ANY, "LOST"),
        ("VERIFY", "released", "RELEASED"),
        ("VERIFY", ANY, "LOST"),
        (ANY, "damaged", "DAMAGED"),
    ),
    finals={
        "NOTHING": FinalState("no_tool"),
        "RELEASED": FinalState("released"),
        "LOST": FinalState("tool_lost", Pathological.LOST_TOOL),
        "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED),
    },
)


def _forget_tool(ctx: ActionContext) -> None:
    ctx.robot.tool = Tool.GRIPPER
    ctx.robot.tool_weight = 0.0


def _rack_wrist(ctx: ActionContext, tool: str) -> np.ndarray:
    return np.array(rack_pose(ctx.cell.config, tool))


def _get_handlers(tool: str) -> dict:
    def check(ctx: ActionContext) -> str:
        x, y, z = rack_pose(ctx.cell.config, tool)
        if ctx.robot.tool == tool and not sv.tool_lost(ctx):
            return "held"
        if not ctx.robot.reachable(x, y, z - TOOL_LENGTH):
            return "unreachable"
        if ctx.robot.tool != Tool.GRIPPER:
            return "other"
        return "free"

    def release_other(ctx: ActionContext) -> str:
        final = run(RELEASE_TOOL, _release_handlers(), ctx)
        if final == "DAMAGED":
            return "damaged"
        return "released" if final == "RELEASED" else Pathological.LOST_TOOL

    def above_rack(ctx: ActionContext) -> str:
        # Open first: a tool still on the hand though believed lost falls off here, and the magazine
        # replaces it (restocking before would find it coupled, and the rack empty once it fell).
        if (r := p.open_jaws(ctx)) != "opened":
            return r
        ctx.robot.tools.restock(tool)
        return p.move_to(ctx, _rack_wrist(ctx, tool), 0.0)

    def grasp_handle(ctx: ActionContext) -> str:
        ctx.robot.set_jaws(HANDLE_WIDTH)
        if sv.wait(ctx, 0.12) == "damaged":
            return "damaged"
        coupled = ctx.robot.tools.couple(tool)
        if coupled:
            ctx.robot.tools.unlock(tool)
        return ctx.record("close", "coupled" if coupled and ctx.robot.handle_held() else "no_handle")

    def lift_out(ctx: ActionContext) -> str:
        ctx.robot.tool = tool
        ctx.robot.tool_weight = TOOL_WEIGHT
        return p.lift(ctx, 0.06)

    def verify(ctx: ActionContext) -> str:
        p.wait(ctx, 0.05)
        load = ctx.robot.wrench()[0][2] - ctx.robot.bare_force[2]
        ctx.measured["tool_weight"] = float(load)
        if abs(load - TOOL_WEIGHT) < 0.4 * TOOL_WEIGHT:
            ctx.robot.tool_weight = float(load)
            return ctx.record("verify", "tool")
        ctx.robot.tools.decouple(tool)
        _forget_tool(ctx)
        return ctx.record("verify", "no_tool")

    return {
        "CHECK": check,
        "RELEASE_OTHER": release_other,
        "ABOVE_RACK": above_rack,
        "GRASP_HANDLE": grasp_handle,
        "LIFT_OUT": lift_out,
        "VERIFY": verify,
    }


def _release_handlers() -> dict:
    def check(ctx: ActionContext) -> str:
        if ctx.robot.tool == Tool.GRIPPER:
            return "none"
        if sv.tool_lost(ctx):
            _forget_tool(ctx)
            return "lost"
        x, y, z = rack_pose(ctx.cell.config, ctx.robot.tool)
        return "held" if ctx.robot.reachable(x, y, z - TOOL_LENGTH) else "unreachable"

    def above_rack(ctx: ActionContext) -> str:
        return p.move_to(ctx, _rack_wrist(ctx, ctx.robot.tool), 0.0)

    def lock(ctx: ActionContext) -> str:
        tools, tool = ctx.robot.tools, ctx.robot.tool
        if tools.coupled() == tool:
            tools.lock_in_rack(tool)
            tools.decouple(tool)
        return p.open_jaws(ctx)

    def lift_away(ctx: ActionContext) -> str:
        return p.lift(ctx, max(0.0, ctx.rc.travel_z - ctx.robot.target[2]))

    def verify(ctx: ActionContext) -> str:
        p.wait(ctx, 0.04)
        load = ctx.robot.wrench()[0][2] - ctx.robot.bare_force[2]
        _forget_tool(ctx)
        return ctx.record("verify", "released" if abs(load) < 0.4 * TOOL_WEIGHT else "still_loaded")

    return {"CHECK": check, "ABOVE_RACK": above_rack, "LOCK": lock, "LIFT_AWAY": lift_away, "VERIFY": verify}


def get_tool(ctx: ActionContext, tool: str) -> str:
    """Run the get_tool automaton; returns its final state."""
    return run(GET_TOOL, _get_handlers(tool), ctx)


def release_tool(ctx: ActionContext) -> str:
    return run(RELEASE_TOOL, _release_handlers(), ctx)


def change_tool(ctx: ActionContext, tool: str) -> str:
    """Make `tool` (gripper, suction, push_tool) the one held: ok, no_tool or damaged (a tool that is lost
    on the way back to the rack leaves the bare gripper, which is what a gripper action wants)."""
    if tool == Tool.GRIPPER:
        final = release_tool(ctx)
        return {"DAMAGED": "damaged"}.get(final, "ok")
    final = get_tool(ctx, tool)
    return {"HAS_TOOL": "ok", "GOT_TOOL": "ok", "DAMAGED": "damaged"}.get(final, "no_tool")


AUTOMATA = (GET_TOOL, RELEASE_TOOL)


def select_get(request: ActionRequest, tool: str) -> Selection:
    """Fetch `tool`; the bare gripper is had by putting the held tool away."""
    if tool == Tool.GRIPPER:
        return RELEASE_TOOL, _release_handlers()
    return GET_TOOL, _get_handlers(tool)


def select_release(request: ActionRequest, tool: str) -> Selection:
    return RELEASE_TOOL, _release_handlers()
