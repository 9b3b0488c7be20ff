"""Contact-sensor supervision: every physics step is checked, every motion can be guarded.

Per step (`tick`): the vacuum sensor is updated from the cup's seal; a wrist reading above the sensor's
rating damages it; a torque above the tool coupling's limit makes the tool slip off (the coupling's
mechanics). Guards read sensors only: a collision is a change of wrist force beyond the collision threshold,
a contact a change beyond the (small) contact force, a dropped object a jaw force or vacuum that vanished.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np
from numpy.typing import NDArray

from heapseg.actions.context import ActionContext
from heapseg.vocabulary import Tool

Watch = Callable[[ActionContext], str | None]
CHECK_EVERY = 2
"""Guards run every this many physics steps (4 ms at the default timestep)."""
SETTLE_STEPS = 10
LOST_CHECKS = 4
"""Watch checks in a row without grip (16 ms) that mean the object is gone."""
OVERLOAD_STEPS = 3
"""Steps in a row above a rating that damage the sensor (a one-step contact transient does not)."""


def tick(ctx: ActionContext) -> str | None:
    """Per-step supervision; returns 'damaged' when the force/torque sensor was overloaded. Ends the action
    (`ActionInterrupted`) when it is out of its budget or its owner cancels it."""
    ctx.clock.check(ctx.d)
    robot, rc = ctx.robot, ctx.rc
    if ctx.observer is not None:
        ctx.observer.stepped(ctx.d)
    if robot.tools.vacuum_on:
        robot.vacuum = robot.tools.update_vacuum()
    f, t = robot.wrench()
    fm, tm = float(np.linalg.norm(f)), float(np.linalg.norm(t))
    ctx.peak_force, ctx.peak_torque = max(ctx.peak_force, fm), max(ctx.peak_torque, tm)
    if fm > rc.force_rating or tm > rc.torque_rating:
        ctx.overload_steps += 1
        if ctx.overload_steps >= OVERLOAD_STEPS:
            robot.damaged = True
            return "damaged"
    else:
        ctx.overload_steps = 0
    held = robot.tools.coupled()
    if held is not None and tm > rc.tool_hold_torque:
        robot.tools.decouple(held)
    return None


def step(ctx: ActionContext, n: int, watch: Watch | None = None) -> str | None:
    """`n` physics steps under supervision; stops early on damage or when `watch` fires."""
    for i in range(1, n + 1):
        mujoco.mj_step(ctx.m, ctx.d)
        if (ev := tick(ctx)) is not None:
            return ev
        if watch is not None and i % CHECK_EVERY == 0 and (res := watch(ctx)) is not None:
            return res
    return None


def wait(ctx: ActionContext, seconds: float, watch: Watch | None = None) -> str | None:
    return step(ctx, max(1, round(seconds / ctx.m.opt.timestep)), watch)


def _profile(dist: float, vmax: float, amax: float) -> tuple[float, Callable[[float], float]]:
    """Trapezoidal velocity profile over `dist`: (duration, s(t) in [0, 1])."""
    if dist < 1e-9:
        return 0.0, lambda t: 1.0
    if dist < vmax * vmax / amax:
        vmax = math.sqrt(dist * amax)
    ta = vmax / amax
    total = dist / vmax + ta

    def s(t: float) -> float:
        if t <= ta:
            x = 0.5 * amax * t * t
        elif t <= total - ta:
            x = 0.5 * amax * ta * ta + vmax * (t - ta)
        elif t < total:
            x = dist - 0.5 * amax * (total - t) ** 2
        else:
            x = dist
        return x / dist

    return total, s


def move(
    ctx: ActionContext,
    goal: NDArray[np.float64],
    yaw: float,
    vmax: float,
    amax: float,
    watch: Watch | None = None,
    settle: int = SETTLE_STEPS,
) -> str:
    """Move the wrist target in a straight line to `goal` (turning to `yaw`); 'arrived' or what stopped it."""
    robot = ctx.robot
    start, yaw0 = robot.target, robot.yaw
    dyaw = (yaw - yaw0 + 180.0) % 360.0 - 180.0
    dist = float(np.linalg.norm(goal - start))
    total, s = _profile(dist, vmax, amax)
    total = max(total, abs(dyaw) / 360.0)
    dt = ctx.m.opt.timestep
    n = math.ceil(total / dt)
    for i in range(1, n + 1):
        k = s(i * dt) if dist > 1e-9 else min(1.0, i / n)
        kyaw = min(1.0, i / n)
        robot.set_target(start + k * (goal - start), yaw0 + kyaw * dyaw)
        mujoco.mj_step(ctx.m, ctx.d)
        if (ev := tick(ctx)) is not None:
            return ev
        if watch is not None and i % CHECK_EVERY == 0 and (res := watch(ctx)) is not None:
            robot.set_target(robot.wrist_pos(), robot.yaw)
            return step(ctx, settle) or res
    return step(ctx, settle, watch) or "arrived"


# --- guards -------------------------------------------------------------------------------------------------
def force_change(ctx: ActionContext) -> NDArray[np.float64]:
    return ctx.robot.wrench()[0] - ctx.tare


def collision_guard(ctx: ActionContext) -> str | None:
    """A collision: the wrist force changed by more than the collision threshold or exceeds the force limit,
    or the torque exceeds the torque limit (a held object dragging what lies on it)."""
    f, t = ctx.robot.wrench()
    if (
        np.linalg.norm(f - ctx.tare) > ctx.params.collision_threshold
        or np.linalg.norm(f) > ctx.params.force_limit
        or np.linalg.norm(t) > ctx.params.torque_limit
    ):
        return "collision"
    return None


def holding_lost(ctx: ActionContext) -> bool:
    """The held object is gone: the jaws lost their force (for `LOST_CHECKS` checks in a row: contacts
    chatter) or closed, or the vacuum fell."""
    robot = ctx.robot
    gone = False
    if ctx.holding == Tool.GRIPPER:
        left, right = robot.jaw_forces()
        gone = min(left, right) < 0.25 * ctx.params.grip_force or robot.opening() < 0.003
    elif ctx.holding == Tool.SUCTION:
        gone = robot.vacuum < ctx.rc.vacuum_hold
    ctx.lost_checks = ctx.lost_checks + 1 if gone else 0
    return ctx.lost_checks >= LOST_CHECKS


def tool_lost(ctx: ActionContext) -> bool:
    """At rest: the load no longer includes the tool's weight."""
    if ctx.robot.tool == Tool.GRIPPER:
        return False
    load = ctx.robot.wrench()[0][2] - ctx.robot.bare_force[2]
    return bool(load < 0.5 * ctx.robot.tool_weight)


def transport_guard(ctx: ActionContext) -> str | None:
    """While carrying: a lost object (noting whether the wrist was over the tray), or a collision."""
    if ctx.holding is not None and holding_lost(ctx):
        ctx.lost_over_tray = ctx.robot.over_tray()
        return "dropped"
    return collision_guard(ctx)
