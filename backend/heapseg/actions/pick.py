"""Acquisition (pick) with the gripper or the suction tool: grasp, verify, weigh, transport, place in the bin.

The grasp is verified by contact sensors: the jaw forces at the set point and the opening (the refined
width) or the vacuum; a slow test lift measures the weight and the torque of a pick off the centre of
gravity. Above the torque threshold the object is put back (refused); above the coupling's limit a tool
slips off; above the sensor's rating the sensor is damaged.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions import supervision as sv
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.place import PLACE, place_in_bin
from heapseg.actions.push import TOOL_SETTLE
from heapseg.actions.toolchange import change_tool
from heapseg.cell.robot import GRAVITY
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import ActionKind, Pathological, Shape, Tool

TEST_LIFT = 0.02
FLOOR_CLEARANCE = 0.008
"""Metres above the tray floor (z = 0, a cell constant) the fingertips stop: a finger pressed into the floor
while the jaws close drags on it and overloads the wrist."""
OPEN_CLEARANCE = 0.04
"""Metres the jaws open beyond the object's expected width before a grasp (and when letting it go)."""
TOO_WIDE_MARGIN = 0.01
"""An object is refused when its width comes within this of the jaws' full opening (``max_opening``)."""
MIN_WEIGHT = 0.08
"""N: less than this after the test lift means nothing was lifted (objects weigh at least 0.2 N)."""

PICKED = "picked"
"""The outcome event of a pick that let its object go over the bin."""

P = Pathological
_COMMON_FINALS = {
    "PICKED": FinalState(PICKED),
    "UNREACHABLE": FinalState("unreachable", P.UNABLE_TO_REACH_OBJECT),
    "REFUSED": FinalState("refused", P.UNABLE_TO_PICK),
    "SLIPPED": FinalState("slipped", P.UNABLE_TO_PICK),
    "NO_CONTACT": FinalState("no_contact", P.UNABLE_TO_PICK),
    "BLOCKED": FinalState("collision", P.UNABLE_TO_PICK),
    "LEAK": FinalState("leak", P.UNABLE_TO_PICK),
    "NO_TOOL": FinalState("no_tool", P.UNABLE_TO_GET_TOOL),
    "LOST_ABOVE": FinalState("dropped", P.LOST_OBJECT_ABOVE_WORKSPACE),
    "LOST_AWAY": FinalState("dropped", P.LOST_OBJECT_AWAY_FROM_WORKSPACE),
    "TOOL_LOST": FinalState("tool_lost", P.LOST_TOOL),
    "TOOL_AND_OBJECT_LOST": FinalState("tool_lost", P.TOOL_AND_OBJECT_LOST),
    "DAMAGED": FinalState("damaged", P.SENSOR_DAMAGED),
}

_CARRY = (
    ("TEST_LIFT", "lifted", "WEIGH"),
    ("TEST_LIFT", "overload", "PUT_BACK"),
    ("WEIGH", "held", "PLACE"),
    ("WEIGH", "no_weight", "RETREAT_SLIPPED"),
    ("PLACE", "placed", "PICKED"),
    ("PUT_BACK", "done", "REFUSED"),
    ("RETREAT_SLIPPED", "done", "SLIPPED"),
    ("RETREAT_EMPTY", "done", "NO_CONTACT"),
    ("RETREAT_BLOCKED", "done", "BLOCKED"),
    ("RETREAT_LEAK", "done", "LEAK"),
    (ANY, "dropped_above", "LOST_ABOVE"),
    (ANY, "dropped_away", "LOST_AWAY"),
    (ANY, P.TOOL_AND_OBJECT_LOST, "TOOL_AND_OBJECT_LOST"),
    (ANY, "tool_lost", "TOOL_LOST"),
    (ANY, "unreachable", "UNREACHABLE"),
    (ANY, "no_tool", "NO_TOOL"),
    (ANY, "damaged", "DAMAGED"),
    (ANY, "collision", "RETREAT_BLOCKED"),
)

PICK_GRIPPER = ActionAutomaton(
    name="pick(gripper)",
    initial="CHECK_REACH",
    states={
        "CHECK_REACH": "(reach envelope)",
        "CHANGE_TOOL": ActionKind.RELEASE_TOOL,
        "OPEN": "open",
        "ABOVE": "move_to",
        "DESCEND": "descend_until_contact",
        "GRASP": "close",
        "TEST_LIFT": "lift",
        "WEIGH": "wait",
        "PLACE": ActionKind.PLACE,
        "PUT_BACK": "approach+open+lift",
        "RETREAT_EMPTY": "open+lift",
        "RETREAT_SLIPPED": "open+lift",
        "RETREAT_BLOCKED": "open+lift",
        "RETREAT_LEAK": "lift",
    },
    transitions=(
        ("CHECK_REACH", "ok", "CHANGE_TOOL"),
        ("CHANGE_TOOL", "ok", "OPEN"),
        ("OPEN", "opened", "ABOVE"),
        ("OPEN", "too_wide", "REFUSED"),
        ("ABOVE", "arrived", "DESCEND"),
        ("DESCEND", "contact", "GRASP"),
        ("DESCEND", "no_contact", "GRASP"),
        ("DESCEND", "blocked", "RETREAT_BLOCKED"),
        ("GRASP", "gripped", "TEST_LIFT"),
        ("GRASP", "empty", "RETREAT_EMPTY"),
        ("GRASP", "blocked", "RETREAT_BLOCKED"),
        *_CARRY,
    ),
    finals=_COMMON_FINALS,
)

PICK_SUCTION = ActionAutomaton(
    name="pick(suction)",
    initial="CHECK_REACH",
    states={
        "CHECK_REACH": "(reach envelope)",
        "CHANGE_TOOL": ActionKind.GET_TOOL,
        "ABOVE": "move_to",
        "DESCEND": "descend_until_contact",
        "GRASP": "vacuum_on",
        "TEST_LIFT": "lift",
        "WEIGH": "wait",
        "PLACE": ActionKind.PLACE,
        "PUT_BACK": "approach+vacuum_off+lift",
        "RETREAT_EMPTY": "lift",
        "RETREAT_SLIPPED": "vacuum_off+lift",
        "RETREAT_BLOCKED": "lift",
        "RETREAT_LEAK": "vacuum_off+lift",
    },
    transitions=(
        ("CHECK_REACH", "ok", "CHANGE_TOOL"),
        ("CHANGE_TOOL", "ok", "ABOVE"),
        ("ABOVE", "arrived", "DESCEND"),
        ("DESCEND", "contact", "GRASP"),
        ("DESCEND", "no_contact", "RETREAT_EMPTY"),
        ("GRASP", "sealed", "TEST_LIFT"),
        ("GRASP", "cavity", "TEST_LIFT"),
        ("GRASP", "leak", "RETREAT_LEAK"),
        ("GRASP", "no_seal", "RETREAT_LEAK"),
        *_CARRY,
    ),
    finals=_COMMON_FINALS,
)


def _target(ctx: ActionContext) -> np.ndarray:
    req = ctx.request
    assert req is not None
    point = req.point or req.target_centroid
    if point is None:
        raise ValueError("pick needs a point or a target centroid")
    return np.array(point, dtype=float)


def _loss(ctx: ActionContext, result: str) -> str:
    """Classify a lost object from sensors: tool gone too, or where the wrist was when weight vanished."""
    if result != "dropped":
        return result
    sv.wait(ctx, 0.04)
    if ctx.robot.tool != Tool.GRIPPER and sv.tool_lost(ctx):
        ctx.robot.tool, ctx.robot.tool_weight = Tool.GRIPPER, 0.0
        ctx.holding = None
        return P.TOOL_AND_OBJECT_LOST
    ctx.holding = None
    return "dropped_above" if ctx.lost_over_tray else "dropped_away"


def grasp_depth(plan: dict[str, float]) -> float:
    """Metres below the top the fingertips go: below the widest point (a tube's axis), since closing above it
    squeezes the object out or wedges it against what it lies on. A tube's visible height undershoots its
    diameter (its flanks turn away from the sensor), its width does not: a tube's depth uses the larger."""
    height = plan.get("height", 0.04)
    if plan.get(Shape.TUBE):
        height = max(height, plan.get("width", height))
    return float(np.clip(0.75 * height, 0.008, 0.045))


def _tool_check(ctx: ActionContext, held: bool) -> str:
    """After a failed pick, up at the travel height: 'done', or the tool is gone (a torque peak past the
    coupling's limit, e.g. a held object swinging into the fingers, shook it off), with the object if it
    was held. Weighed hanging free and at rest, as a push's retreat does (on the heap it may bear on it)."""
    if ctx.robot.tool == Tool.GRIPPER:
        return "done"
    p.wait(ctx, TOOL_SETTLE)
    if not sv.tool_lost(ctx):
        return "done"
    ctx.robot.tool, ctx.robot.tool_weight = Tool.GRIPPER, 0.0
    return ctx.record("weigh", P.TOOL_AND_OBJECT_LOST if held else "tool_lost")


def _torque_guard(ctx: ActionContext) -> str | None:
    f, t = ctx.robot.wrench()
    if sv.holding_lost(ctx):
        ctx.lost_over_tray = ctx.robot.over_tray()
        return "dropped"
    if np.linalg.norm(t) > ctx.params.torque_limit or np.linalg.norm(f) > ctx.params.force_limit:
        ctx.measured["torque"] = float(np.linalg.norm(t))
        return "overload"
    return None


def handlers(tool: str) -> dict[str, Callable[[ActionContext], str]]:
    gripper = tool == Tool.GRIPPER

    def check_reach(ctx: ActionContext) -> str:
        x, y, z = _target(ctx)
        return (
            "ok"
            if ctx.robot.reachable(x, y, max(z - 0.01, 0.0))
            else ctx.record("check_reach", "unreachable")
        )

    def change(ctx: ActionContext) -> str:
        return change_tool(ctx, tool)

    def open_(ctx: ActionContext) -> str:
        planned = ctx.request.opening if ctx.request is not None else None
        if planned is not None:  # a planned grasp: the opening its fingers have room for
            if planned > ctx.rc.max_opening + 1e-6:
                return ctx.record("open", "too_wide")
            return p.open_jaws(ctx, planned)
        width = ctx.plan.get("width", ctx.rc.max_opening)
        if width + TOO_WIDE_MARGIN > ctx.rc.max_opening:
            return ctx.record("open", "too_wide")
        return p.open_jaws(ctx, min(width + OPEN_CLEARANCE, ctx.rc.max_opening))

    def above(ctx: ActionContext) -> str:
        x, y, z = _target(ctx)
        yaw = ctx.request.yaw_deg if ctx.request and ctx.request.yaw_deg is not None else 0.0
        # Still holding something from an action that did not let go (the robot's belief): losing it on
        # the way is a loss like any other, not a crash.
        goal = np.array([x, y, z + ctx.robot.tip_offset + 0.03])
        return _loss(ctx, p.move_to(ctx, goal, yaw if gripper else 0.0))

    def descend(ctx: ActionContext) -> str:
        _x, _y, z = _target(ctx)
        planned = ctx.request.tip_z if ctx.request is not None else None
        depth = grasp_depth(ctx.plan) if gripper else 0.015
        tip_goal = max(z - depth, FLOOR_CLEARANCE) if gripper else z - depth
        if gripper and planned is not None:  # the fingertips' height the planner found free under them
            tip_goal = max(planned, FLOOR_CLEARANCE)
        res = p.descend_until_contact(ctx, tip_goal + ctx.robot.tip_offset)
        tip = ctx.robot.wrist_pos()[2] - ctx.robot.tip_offset
        if gripper and res == "contact" and tip > z - 0.004:
            return "blocked"
        return res

    def grasp(ctx: ActionContext) -> str:
        res = p.close(ctx) if gripper else p.vacuum_on(ctx)
        if res in ("gripped", "sealed", "cavity"):
            ctx.holding = tool if gripper else Tool.SUCTION
            if gripper:
                ctx.measured["width"] = ctx.robot.opening()
                if "width" in ctx.plan:
                    ctx.measured["width_expected"] = ctx.plan["width"]
            else:
                ctx.measured["vacuum"] = ctx.robot.vacuum
        return res

    def test_lift(ctx: ActionContext) -> str:
        return _loss(ctx, p.lift(ctx, TEST_LIFT, _torque_guard, slow=True))

    def weigh(ctx: ActionContext) -> str:
        res = p.wait(ctx, 0.05, _torque_guard)
        if res == "dropped":
            return _loss(ctx, res)
        weight = float(ctx.robot.wrench()[0][2] - ctx.base_force()[2])
        ctx.measured["weight"] = weight
        ctx.measured["mass"] = weight / GRAVITY
        ctx.measured["torque"] = float(np.linalg.norm(ctx.robot.wrench()[1]))
        if weight < MIN_WEIGHT:
            if ctx.robot.tool != Tool.GRIPPER and sv.tool_lost(ctx):
                ctx.robot.tool, ctx.robot.tool_weight, ctx.holding = Tool.GRIPPER, 0.0, None
                return ctx.record("weigh", P.TOOL_AND_OBJECT_LOST)
            return ctx.record("weigh", "no_weight")
        return ctx.record("weigh", "held")

    def place(ctx: ActionContext) -> str:
        return _loss(ctx, place_in_bin(ctx))

    def release(ctx: ActionContext) -> None:
        if gripper:
            planned = ctx.request.opening if ctx.request is not None else None
            p.open_jaws(ctx, planned or ctx.plan.get("width", ctx.rc.max_opening) + OPEN_CLEARANCE)
        else:
            p.vacuum_off(ctx)
        ctx.holding = None

    def put_back(ctx: ActionContext) -> str:
        held = ctx.holding is not None
        p.approach(ctx, ctx.robot.target - np.array([0.0, 0.0, TEST_LIFT]))
        release(ctx)
        p.lift(ctx, ctx.rc.travel_z - ctx.robot.target[2])
        return _tool_check(ctx, held)

    def retreat(ctx: ActionContext) -> str:
        held = ctx.holding is not None
        release(ctx)
        p.lift(ctx, max(0.0, ctx.rc.travel_z - ctx.robot.target[2]))
        return _tool_check(ctx, held)

    return {
        "CHECK_REACH": check_reach,
        "CHANGE_TOOL": change,
        "OPEN": open_,
        "ABOVE": above,
        "DESCEND": descend,
        "GRASP": grasp,
        "TEST_LIFT": test_lift,
        "WEIGH": weigh,
        "PLACE": place,
        "PUT_BACK": put_back,
        "RETREAT_EMPTY": retreat,
        "RETREAT_SLIPPED": retreat,
        "RETREAT_BLOCKED": retreat,
        "RETREAT_LEAK": retreat,
    }


AUTOMATA = (PICK_GRIPPER, PICK_SUCTION, PLACE)
"""The pick's automata, and its place sub-action's."""


def select(request: ActionRequest, tool: str) -> Selection:
    """By suction, or else with the gripper's jaws."""
    if tool == Tool.SUCTION:
        return PICK_SUCTION, handlers(Tool.SUCTION)
    return PICK_GRIPPER, handlers(Tool.GRIPPER)
