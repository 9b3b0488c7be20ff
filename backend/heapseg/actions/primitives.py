"""The lowest level of the action hierarchy: simple supervised motions of the arm, the jaws and the cup.

Every primitive runs physics steps under `supervision.tick`, appends a `PrimitiveRecord` and returns its
result (the label of the automaton transition it selects). Positions are wrist (tool mount) positions, metres.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heapseg.actions import supervision as sv
from heapseg.actions.context import ActionContext
from heapseg.vocabulary import Tool

Vec = NDArray[np.float64]
NEAR_ZONE = 0.06
NEAR_SPEED = 0.35
"""The last `NEAR_ZONE` metres down to a goal (over the heap, into the bin) are travelled at `NEAR_SPEED`
m/s: an impact there is soft enough for the guards to stop it before the sensor is loaded."""
PUSH_SPEED = 0.12
"""m/s: pushing speed (an impact faster than this reads as a collision on light boxes)."""


def _fast(ctx: ActionContext) -> tuple[float, float]:
    loaded = ctx.holding is not None or ctx.robot.tool != Tool.GRIPPER
    return ctx.rc.speed, ctx.rc.loaded_accel if loaded else ctx.rc.accel


def move_to(ctx: ActionContext, goal: Vec, yaw: float) -> str:
    """Transit: up to the travel height, across (turning to `yaw`), down to `goal`. Guarded against
    collisions and, while carrying, against losing the object. A held object is first drawn `NEAR_ZONE`
    straight up at `NEAR_SPEED` (out of the heap), and the last `NEAR_ZONE` down to the goal is slow too.

    The hand turns only up at the travel height, on the way across: turning while it rises draws a held
    object round between its neighbours (a block lifted out of a row turned into the next one), and
    turning on the way down sweeps the fingers over what stands beside the goal."""
    vmax, amax = _fast(ctx)
    travel = max(ctx.rc.travel_z, float(goal[2]))
    here = ctx.robot.target
    yaw_now = ctx.robot.yaw
    legs: list[tuple[Vec, float]] = []
    slow_legs = 0
    if ctx.holding is not None and here[2] < travel - NEAR_ZONE - 1e-3:
        legs.append((np.array([here[0], here[1], here[2] + NEAR_ZONE]), yaw_now))  # out of the heap gently
        slow_legs = 1
    if here[2] < travel - 1e-3:
        legs.append((np.array([here[0], here[1], travel]), yaw_now))
    if np.linalg.norm(goal[:2] - here[:2]) > 1e-4 or abs(yaw - yaw_now) > 0.1:
        legs.append((np.array([goal[0], goal[1], travel]), yaw))
    goal = np.asarray(goal, dtype=float)
    if travel - goal[2] > NEAR_ZONE + 1e-3:
        legs.append((goal + np.array([0.0, 0.0, NEAR_ZONE]), yaw))
    result = "arrived"
    for i, (leg, leg_yaw) in enumerate([*legs, (goal, yaw)]):
        near = i < slow_legs or (
            leg is goal and len(legs) > 0 and legs[-1][0][2] - goal[2] <= NEAR_ZONE + 1e-3
        )
        ctx.tare = ctx.robot.wrench()[0]
        result = sv.move(ctx, leg, leg_yaw, NEAR_SPEED if near else vmax, amax, sv.transport_guard)
        if result != "arrived":
            break
    return ctx.record("move_to", result)


def approach(ctx: ActionContext, goal: Vec) -> str:
    """A fast straight move close to a target (e.g. down to just above the surface vision reported)."""
    vmax, amax = _fast(ctx)
    ctx.tare = ctx.robot.wrench()[0]
    return ctx.record(
        "approach", sv.move(ctx, np.asarray(goal, dtype=float), ctx.robot.yaw, vmax, amax, sv.collision_guard)
    )


def _contact_guard(ctx: ActionContext) -> str | None:
    if np.linalg.norm(sv.force_change(ctx)) > ctx.rc.contact_force:
        return "contact"
    return sv.collision_guard(ctx)


def descend_until_contact(ctx: ActionContext, z_min: float) -> str:
    """Slow guarded descent to wrist height `z_min`: 'contact' when the wrist force changes by more than the
    contact force, 'no_contact' when it got there untouched."""
    ctx.tare = ctx.robot.wrench()[0]
    goal = ctx.robot.target
    goal[2] = z_min
    result = sv.move(ctx, goal, ctx.robot.yaw, ctx.rc.slow_speed, ctx.rc.slow_accel, _contact_guard)
    if result == "collision":
        result = "contact"
    return ctx.record("descend_until_contact", "no_contact" if result == "arrived" else result)


def close(ctx: ActionContext, speed: float = 0.4) -> str:
    """Force-servoed grasp that does not shove the object: each jaw closes at `speed` until its face
    touches (`TOUCH_FORCE`) and then holds there, so an object lying off the hand's centre (a tube that
    rolled since the Look) is not pushed across its support by the first finger; once both faces touch,
    both squeeze to the grip force. 'gripped'; 'empty' when the jaws closed on nothing (or the grip force
    never built up); 'blocked' when closing loads the wrist (a finger wedged on a neighbour or the floor:
    the wrist force changes by the collision threshold or the torque passes the torque limit)."""
    robot, grip = ctx.robot, ctx.params.grip_force
    dt = ctx.m.opt.timestep
    command = list(robot.jaw_positions())
    touched = [False, False]
    hold = [True, True]
    ctx.tare = robot.wrench()[0]
    for i in range(round(0.4 / dt)):
        if i % sv.CHECK_EVERY == 0 and _wedged(ctx):
            robot.set_jaws(robot.opening())
            return ctx.record("close", "blocked")
        forces, halves = robot.jaw_forces(), robot.jaw_positions()
        for j in (0, 1):
            if not touched[j] and forces[j] >= TOUCH_FORCE:
                touched[j] = True
                command[j] = halves[j] if hold[j] else command[j]
            if not touched[j] and command[j] <= 0.0 and halves[j] < JAW_CLOSED:
                hold[1 - j] = False  # this jaw closed on nothing: the other pushes the object to its face
                touched[1 - j] = False
        if all(touched):
            break
        if robot.opening() < 2 * JAW_CLOSED and max(command) <= 0.0:
            return ctx.record("close", "empty")
        for j in (0, 1):
            if not touched[j]:
                command[j] = max(0.0, command[j] - speed * dt)
            robot.set_jaw(j, command[j])
        if sv.step(ctx, 1) == "damaged":
            return ctx.record("close", "damaged")
    else:
        return ctx.record("close", "empty")
    return _squeeze(ctx, grip)


TOUCH_FORCE = 1.0
"""N across a jaw's face that means it touches (above the pad's own inertia while the jaw closes)."""
JAW_CLOSED = 0.002
SQUEEZE_TIME = 0.06
"""Seconds over which both jaws ramp from touch to the grip force (no impact on the object)."""


def _squeeze(ctx: ActionContext, grip: float) -> str:
    """Both faces touch: drive each past its face by the grip force's servo error, gently; 'gripped' when
    both forces reach most of the set point."""
    robot = ctx.robot
    dt = ctx.m.opt.timestep
    start = robot.jaw_positions()
    n = max(1, round(SQUEEZE_TIME / dt))
    for i in range(1, n + 1):
        for j in (0, 1):
            robot.set_jaw(j, start[j] - (i / n) * grip / ctx.rc.jaw_kp)
        if i % sv.CHECK_EVERY == 0 and _wedged(ctx):
            robot.set_jaws(robot.opening())
            return ctx.record("close", "blocked")
        if sv.step(ctx, 1) == "damaged":
            return ctx.record("close", "damaged")
    if sv.wait(ctx, 0.03) == "damaged":
        return ctx.record("close", "damaged")
    if min(robot.jaw_forces()) < 0.6 * grip or robot.opening() < 2 * JAW_CLOSED:
        return ctx.record("close", "empty")
    return ctx.record("close", "gripped")


def _wedged(ctx: ActionContext) -> bool:
    f, t = ctx.robot.wrench()
    return bool(
        np.linalg.norm(f - ctx.tare) > ctx.params.collision_threshold
        or np.linalg.norm(t) > ctx.params.torque_limit
    )


def open_jaws(ctx: ActionContext, width: float | None = None) -> str:
    """Open to `width` (default: fully)."""
    robot = ctx.robot
    width = ctx.rc.max_opening if width is None else width
    robot.set_jaws(width)
    for _ in range(40):
        if abs(robot.opening() - min(width, ctx.rc.max_opening)) < 0.003:
            break
        if sv.step(ctx, 2) == "damaged":
            return ctx.record("open", "damaged")
    return ctx.record("open", "opened")


def lift(ctx: ActionContext, dz: float, watch: sv.Watch | None = None, slow: bool = False) -> str:
    """Raise the wrist by `dz`; slow lifts are for weighing and torque checks."""
    ctx.tare = ctx.robot.wrench()[0]
    goal = ctx.robot.target
    goal[2] += dz
    vmax, amax = (ctx.rc.slow_speed, ctx.rc.slow_accel) if slow else _fast(ctx)
    result = sv.move(ctx, goal, ctx.robot.yaw, vmax, amax, watch)
    return ctx.record("lift", "lifted" if result == "arrived" else result)


def vacuum_on(ctx: ActionContext) -> str:
    """Open the vacuum; the reading tells the seal: 'sealed', 'cavity', 'leak' or 'no_seal'."""
    tools, rc = ctx.robot.tools, ctx.rc
    tools.set_vacuum(True)
    if sv.wait(ctx, 0.04) == "damaged":
        return ctx.record("vacuum_on", "damaged")
    v = ctx.robot.vacuum
    if v >= rc.vacuum_sealed - 1e-6:
        result = "sealed"
    elif v >= rc.vacuum_hold:
        result = "cavity"
    elif v > 0.0:
        result = "leak"
    else:
        result = "no_seal"
    return ctx.record("vacuum_on", result)


def vacuum_off(ctx: ActionContext) -> str:
    ctx.robot.tools.set_vacuum(False)
    ctx.robot.vacuum = 0.0
    if sv.wait(ctx, 0.05) == "damaged":
        return ctx.record("vacuum_off", "damaged")
    return ctx.record("vacuum_off", "released")


def translate(ctx: ActionContext, delta: Vec, watch: sv.Watch) -> str:
    """A slow guarded straight move by `delta` (pushing)."""
    ctx.tare = ctx.robot.wrench()[0]
    goal = ctx.robot.target + np.asarray(delta, dtype=float)
    result = sv.move(ctx, goal, ctx.robot.yaw, PUSH_SPEED, ctx.rc.slow_accel, watch)
    return ctx.record("translate", "moved" if result == "arrived" else result)


def wait(ctx: ActionContext, seconds: float, watch: sv.Watch | None = None) -> str:
    result = sv.wait(ctx, seconds, watch)
    return ctx.record("wait", result or "waited")
