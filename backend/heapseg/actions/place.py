"""Release of a held object over the release bin (site ``bin``): a released object counts as removed.

`PLACE` is the pick's sub-action as an automaton, for diagrams; the pick runs it as `place_in_bin`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext
from heapseg.actions.push import TOOL_SETTLE
from heapseg.vocabulary import ActionKind, Pathological, Tool

RELEASE_CLEARANCE = 0.03
"""Metres between the tip and the bin's rim level (z = 0) when letting go."""

PLACE = ActionAutomaton(
    name=ActionKind.PLACE,
    initial="CHECK",
    states={"CHECK": "(holding?)", "TRANSPORT": "move_to", "RELEASE": "open | vacuum_off"},
    transitions=(
        ("CHECK", "holding", "TRANSPORT"),
        ("CHECK", "empty", "NOTHING"),
        ("TRANSPORT", "arrived", "RELEASE"),
        ("RELEASE", "placed", "PLACED"),
        (ANY, "dropped", "LOST"),
        (ANY, "damaged", "DAMAGED"),
        (ANY, ANY, "LOST"),
    ),
    finals={
        "PLACED": FinalState("placed"),
        "NOTHING": FinalState("nothing_held"),
        "LOST": FinalState("dropped", Pathological.LOST_OBJECT_AWAY_FROM_WORKSPACE),
        "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED),
    },
)


FALL_WAIT = 0.15
"""Seconds the hand stays over the bin after letting go: the object drops below the rim first."""
DROP_SPOTS = ((-0.05, -0.07), (-0.05, 0.07), (0.0, 0.0), (-0.05, 0.0), (0.0, -0.07), (0.0, 0.07))
"""Offsets from the bin's centre where successive objects are let go, spread over its floor (all within
reach) so they do not stack into a tower that the next transport runs into."""


def bin_pose(ctx: ActionContext) -> np.ndarray:
    sid = mujoco.mj_name2id(ctx.m, mujoco.mjtObj.mjOBJ_SITE, "bin")
    x, y, _ = ctx.d.site_xpos[sid]
    dx, dy = DROP_SPOTS[ctx.robot.placed % len(DROP_SPOTS)]
    return np.array([x + dx, y + dy, RELEASE_CLEARANCE + ctx.robot.tip_offset])


def bin_yaw(ctx: ActionContext) -> float:
    """Turn the held object's length (the hand's x) along the bin's long side (y)."""
    return 90.0 if ((ctx.robot.yaw - 90.0 + 90.0) % 180.0) - 90.0 <= 0.0 else -90.0


def place_in_bin(ctx: ActionContext) -> str:
    """Carry the held object over the bin and let go: 'placed', or what interrupted the transport."""
    res = p.move_to(ctx, bin_pose(ctx), bin_yaw(ctx))
    if res == "collision" and _over_bin(ctx):
        res = ctx.record("move_to", "arrived")  # the object touched what is already in the bin: let go here
    if res != "arrived":
        return res
    res = p.vacuum_off(ctx) if ctx.holding == Tool.SUCTION else p.open_jaws(ctx)
    ctx.robot.placed += 1
    ctx.holding = None
    if res != "damaged":
        res = p.wait(ctx, FALL_WAIT)  # let it fall clear of the hand before the next move
    if res != "damaged":
        res = _clear_of_the_bin(ctx)
    return "damaged" if res == "damaged" else "placed"


def _clear_of_the_bin(ctx: ActionContext) -> str:
    """Up to the travel height, and at rest there: what lies in the bin may reach its rim, and the next
    action opens the jaws, weighs a tool or moves off from where the hand is (fingers among the bin's
    contents wedge there); just after a lift a held tool still weighs light (see `TOOL_SETTLE`)."""
    res = p.lift(ctx, max(0.0, ctx.rc.travel_z - ctx.robot.target[2]))
    return res if res == "damaged" else p.wait(ctx, TOOL_SETTLE)


def _over_bin(ctx: ActionContext) -> bool:
    """The wrist is inside the bin's plan, below the travel height (on the way down into it)."""
    w = ctx.robot.wrist_pos()
    return ctx.cell.config.in_bin_plan(float(w[0]), float(w[1])) and w[2] < ctx.rc.travel_z - 0.02
