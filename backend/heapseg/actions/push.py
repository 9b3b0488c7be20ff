"""Local displacement (push) with the gripper, the push tool (spatula) or the suction tool.

Boxes and tubes are pushed at an edge (rule 10): the tip goes down beside the object, behind the contact
point (a planned push: at its planned descent point, with the suction cup's side too), and translates along
the push direction under force guard. A planned roll comes down on a tube's back instead and rolls it.
Flats are pushed by suction at the visible centroid (rule 9): the cup seals on the flat and drags it along.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions import supervision as sv
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.toolchange import change_tool
from heapseg.control.model import ActionRequest
from heapseg.control.walls import EDGE_CLEARANCE, MIN_PUSH, room
from heapseg.vocabulary import ActionKind, Pathological, Tool

CLEARANCE = EDGE_CLEARANCE
"""Metres behind the contact point where an edge push starts (the resolver keeps that inside the tray)."""
SUSTAINED = 3
"""Guard checks in a row over a threshold that stop a push (an impact's spike alone does not)."""
HARD = 1.5
"""A push stops at once past this multiple of a threshold (the default torque limit's 1.5 times stays under
the tool coupling's holding limit); below it only a sustained overload stops it."""
TOUCH_MEAN = 0.04
"""N: mean resistance along the push direction over the translation below which the tool touched nothing.
The hand's own inertia cancels over a rest-to-rest move (it reads +-0.5 N only while speeding up and slowing
down); the lightest object (0.2 N) slides at 0.12 N and a card tube rolls off the blade at less, both far
under the contact force, so a threshold on the force alone missed them."""
TOOL_SETTLE = 0.05
"""Seconds at rest after the retreat's lift before the tool is weighed: just after a lift's settle the load
still reads about 0.6 N (half the tool's weight) light; get_tool's check waits as long."""
SETBACKS = 2
"""Further tries of an edge push's descent, each `CLEARANCE` further back, when the tool lands on something
well above the goal (a flat overhanging the object, a neighbour, the occluded part of the object itself)."""

PUSH = ActionAutomaton(
    name=ActionKind.PUSH,
    initial="CHECK_REACH",
    states={
        "CHECK_REACH": "(reach envelope)",
        "CHANGE_TOOL": "get_tool | release_tool",
        "ABOVE": "move_to",
        "DESCEND": "descend_until_contact",
        "ATTACH": "vacuum_on (suction only)",
        "PUSH": "translate",
        "RETREAT": "vacuum_off+lift",
        "RETREAT_FAILED": "vacuum_off+lift",
    },
    transitions=(
        ("CHECK_REACH", "ok", "CHANGE_TOOL"),
        ("CHECK_REACH", "unreachable", "UNREACHABLE"),
        ("CHECK_REACH", "at_wall", "NOT_PUSHED"),
        ("CHANGE_TOOL", "ok", "ABOVE"),
        ("CHANGE_TOOL", "no_tool", "NO_TOOL"),
        ("ABOVE", "arrived", "DESCEND"),
        ("ABOVE", "collision", "RETREAT_FAILED"),
        ("DESCEND", "ready", "ATTACH"),
        ("DESCEND", "blocked", "RETREAT_FAILED"),
        ("ATTACH", "sealed", "PUSH"),
        ("ATTACH", "not_needed", "PUSH"),
        ("ATTACH", ANY, "RETREAT_FAILED"),
        ("PUSH", "moved", "RETREAT"),
        ("PUSH", "no_contact", "RETREAT_FAILED"),
        ("PUSH", "blocked", "RETREAT_FAILED"),
        ("PUSH", "short", "RETREAT"),
        ("RETREAT", "done", "PUSHED"),
        ("RETREAT_FAILED", "done", "NOT_PUSHED"),
        (ANY, "tool_lost", "TOOL_LOST"),
        (ANY, "damaged", "DAMAGED"),
    ),
    finals={
        "PUSHED": FinalState("pushed"),
        "NOT_PUSHED": FinalState("blocked", Pathological.UNABLE_TO_PUSH),
        "UNREACHABLE": FinalState("unreachable", Pathological.UNABLE_TO_REACH_OBJECT),
        "NO_TOOL": FinalState("no_tool", Pathological.UNABLE_TO_GET_TOOL),
        "TOOL_LOST": FinalState("tool_lost", Pathological.LOST_TOOL),
        "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED),
    },
)


def _geometry(ctx: ActionContext) -> tuple[np.ndarray, np.ndarray, float]:
    req = ctx.request
    assert req is not None
    point = req.point or req.target_centroid
    if point is None:
        raise ValueError("push needs a point or a target centroid")
    u = np.array(req.direction or (1.0, 0.0), dtype=float)
    u /= max(float(np.linalg.norm(u)), 1e-9)
    distance = req.distance if req.distance is not None else ctx.params.push_distance
    if req.descent is not None:  # planned on the object's seen outline, walls included
        return np.array(point, dtype=float), u, float(distance)
    return np.array(point, dtype=float), u, min(float(distance), _room(ctx, u))


def _room(ctx: ActionContext, u: np.ndarray) -> float:
    """How far the region can be pushed along `u` before its footprint (vision's L x W at its yaw) comes
    within `heapseg.control.walls.WALL_MARGIN` of the tray's walls: a push never shoves an object over a
    wall (a plate lying on a box is above the wall's height). The resolver chose `u` by the same measure."""
    req = ctx.request
    assert req is not None
    centre = req.target_centroid or req.point
    if centre is None or "length" not in ctx.plan:
        return math.inf
    direction = (float(u[0]), float(u[1]))
    plan = ctx.plan
    return room(
        centre, plan["length"], plan["width"], plan.get("yaw", 0.0), direction, ctx.cell.config.inner_half
    )


def _planned_descent(ctx: ActionContext) -> np.ndarray | None:
    """A planned edge push's descent point (the blade's centre, its edge's height), if the request has one."""
    req = ctx.request
    if req is None or req.descent is None:
        return None
    return np.array(req.descent, dtype=float)


def handlers(tool: str, edge_planned: bool = False) -> dict[str, Callable[[ActionContext], str]]:
    """`edge_planned`: a planned edge push (the request's descent), which the suction tool too makes with
    its cup's side, vacuum off; else the suction tool seals on the object and drags it (rule 9)."""
    by_suction = tool == Tool.SUCTION and not edge_planned

    def start(ctx: ActionContext, setback: float | None = None) -> np.ndarray:
        point, u, _ = _geometry(ctx)
        if by_suction:
            return point
        extra = ctx.plan.get("setback", 0.0) if setback is None else setback
        descent = _planned_descent(ctx)
        if descent is not None:  # where the range image shows the blade's footprint free
            return descent - extra * np.array([u[0], u[1], 0.0])
        tip_z = max(0.008, point[2] - 0.012)
        back = CLEARANCE + (0.012 if tool == Tool.GRIPPER else 0.006) + extra
        return np.array([point[0] - back * u[0], point[1] - back * u[1], tip_z])

    def travel(ctx: ActionContext, dist: float) -> float:
        """How far the tip translates from where it came down: to the object, then `dist`."""
        req = ctx.request
        extra = ctx.plan.get("setback", 0.0)
        if req is not None and req.travel is not None and req.descent is not None and not by_suction:
            return req.travel + extra
        return dist + (0.0 if by_suction else CLEARANCE + extra)

    def check_reach(ctx: ActionContext) -> str:
        _, u, dist = _geometry(ctx)
        if dist < MIN_PUSH:
            return ctx.record("check_reach", "at_wall")
        s = start(ctx)
        end = s[:2] + u * travel(ctx, dist)
        ok = all(ctx.robot.reachable(float(x), float(y), float(s[2])) for x, y in (s[:2], end))
        return ctx.record("check_reach", "ok" if ok else "unreachable")

    def change(ctx: ActionContext) -> str:
        res = change_tool(ctx, tool)
        if res == "ok" and tool == Tool.GRIPPER:
            p.open_jaws(ctx, 0.01)
        return res

    def above(ctx: ActionContext) -> str:
        _, u, _ = _geometry(ctx)
        s = start(ctx)
        yaw = math.degrees(math.atan2(u[1], u[0]))
        return p.move_to(ctx, np.array([s[0], s[1], s[2] + ctx.robot.tip_offset + 0.04]), yaw)

    def descend(ctx: ActionContext) -> str:
        s = start(ctx)
        goal = s[2] + ctx.robot.tip_offset - (0.015 if by_suction else 0.0)
        res = p.descend_until_contact(ctx, goal)
        if res == "damaged":
            return res
        if by_suction:
            return "ready" if res == "contact" else "blocked"
        if ctx.request is not None and ctx.request.rolls:
            # A roll lands on the tube's back on purpose; that touch is the contact (a rolling tube offers
            # the blade little resistance). Without one the blade is beside it, and pushes it all the same.
            ctx.plan["landed"] = 1.0 if res == "contact" else 0.0
            return "ready"
        for _ in range(SETBACKS):
            tip = ctx.robot.wrist_pos()[2] - ctx.robot.tip_offset
            if res != "contact" or tip <= s[2] + 0.012:
                return "ready"
            # landed on something above the goal: up clear of it, back along -u, down again
            _, u, dist = _geometry(ctx)
            extra = ctx.plan.get("setback", 0.0) + CLEARANCE
            s = start(ctx, extra)
            end = s[:2] + u * (travel(ctx, dist) + CLEARANCE)
            if not all(ctx.robot.reachable(float(x), float(y), float(s[2])) for x, y in (s[:2], end)):
                return "blocked"
            ctx.plan["setback"] = extra
            if p.lift(ctx, 0.01, sv.collision_guard) != "lifted":
                return "blocked"
            here = ctx.robot.target
            if p.approach(ctx, np.array([s[0], s[1], here[2]])) != "arrived":
                return "blocked"
            res = p.descend_until_contact(ctx, goal)
            if res == "damaged":
                return res
            if res == "contact" and ctx.robot.wrist_pos()[2] - ctx.robot.tip_offset <= s[2] + 0.012:
                return "blocked"  # set back, it still lands on something: not free floor, do not drag on it
        return "blocked" if res == "contact" else "ready"

    def attach(ctx: ActionContext) -> str:
        if not by_suction:
            return "not_needed"
        res = p.vacuum_on(ctx)
        if res in ("sealed", "cavity"):
            ctx.holding = Tool.SUCTION
            return "sealed"
        return res

    def push(ctx: ActionContext) -> str:
        _, u, dist = _geometry(ctx)
        length = travel(ctx, dist)
        setback = length - dist
        ctx.plan["touched"] = 0.0
        resistance: list[float] = []
        origin = ctx.robot.wrist_pos()

        def guard(c: ActionContext) -> str | None:
            df = sv.force_change(c)
            horizontal = float(np.linalg.norm(df[:2]))
            resistance.append(float(np.dot(df[:2], u)))
            if horizontal > c.rc.contact_force:
                c.plan["touched"] = 1.0
            _, t = c.robot.wrench()
            if by_suction and sv.holding_lost(c):
                return "dropped"
            torque = float(np.linalg.norm(t))
            if horizontal > HARD * c.params.collision_threshold or torque > HARD * c.params.torque_limit:
                return "blocked"  # not a spike: pressed against a wall, it builds up within a check
            over = horizontal > c.params.collision_threshold or torque > c.params.torque_limit
            c.plan["over"] = c.plan.get("over", 0.0) + 1.0 if over else 0.0
            return "blocked" if c.plan["over"] >= SUSTAINED else None

        res = p.translate(ctx, np.array([u[0], u[1], 0.0]) * length, guard)
        moved = float(np.dot(ctx.robot.wrist_pos()[:2] - origin[:2], u))
        ctx.measured["pushed"] = max(0.0, moved - setback)
        ctx.measured["peak_force"] = ctx.peak_force
        if resistance:
            ctx.measured["resistance"] = float(np.mean(resistance))
            if ctx.measured["resistance"] > TOUCH_MEAN:
                ctx.plan["touched"] = 1.0
        if res == "damaged":
            return res
        if not by_suction and not (ctx.plan["touched"] or ctx.plan.get("landed")):
            return "no_contact"
        if res == "moved":
            return "moved"
        return "short" if ctx.measured["pushed"] > 0.3 * dist else "blocked"

    def retreat(ctx: ActionContext) -> str:
        if by_suction:
            p.vacuum_off(ctx)
            ctx.holding = None
        p.lift(ctx, max(0.0, ctx.rc.travel_z - ctx.robot.target[2]))
        # Weigh for a slipped tool only now, hanging free and at rest: right after the push the tool still
        # bears on the heap (a sealed cup pressed onto a flat, a blade against a box), which carries part
        # of its weight and reads as a loss while the coupling holds.
        if ctx.robot.tool != Tool.GRIPPER:
            p.wait(ctx, TOOL_SETTLE)
            if sv.tool_lost(ctx):
                ctx.robot.tool, ctx.robot.tool_weight = Tool.GRIPPER, 0.0
                return "tool_lost"
        return "done"

    return {
        "CHECK_REACH": check_reach,
        "CHANGE_TOOL": change,
        "ABOVE": above,
        "DESCEND": descend,
        "ATTACH": attach,
        "PUSH": push,
        "RETREAT": retreat,
        "RETREAT_FAILED": retreat,
    }


AUTOMATA = (PUSH,)


def select(request: ActionRequest, tool: str) -> Selection:
    return PUSH, handlers(tool, request.descent is not None)
