"""The tray's walls as the robot knows them (cell geometry, not simulation truth): how far a region can be
pushed along a direction before its footprint reaches a wall, and which push direction has room.

A push never shoves an object over a wall, so an object lying against a wall cannot be pushed into it. When
the asked direction has no room, the resolver slides the object along the wall instead (the direction with
its components into the blocking walls dropped), or else pushes it straight away from them; a region with
room in none of these directions is no push target. An edge push also needs its blade to come down inside
the tray, behind the object: never between an object and the wall it lies against (`blade_inside`). The push
action clips its travel with the same `room`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

WALL_MARGIN = 0.015
"""Metres a pushed footprint keeps from the tray's walls."""
MIN_PUSH = 0.01
"""A push with less room than this is not made (the object is against a wall): unable_to_push."""
EDGE_CLEARANCE = 0.03
"""Metres behind the contact point where an edge push's blade comes down (plus the tool's own thickness)."""
BLADE_BACK = EDGE_CLEARANCE + 0.012
"""Metres behind the contact point the blade (or a gripper's finger) of an edge push is at its farthest."""

Workspace = tuple[float, float]
"""Half sizes (x, y) of the tray floor inside its walls, metres, tray frame (origin at the floor's centre)."""
Direction = tuple[float, float]


def footprint(
    centre: Sequence[float], length: float, width: float, yaw_deg: float
) -> list[tuple[float, float]]:
    """The corners of a region's plan rectangle (L along yaw, W across)."""
    yaw = math.radians(yaw_deg)
    ax, ay = math.cos(yaw) * length / 2, math.sin(yaw) * length / 2
    bx, by = -math.sin(yaw) * width / 2, math.cos(yaw) * width / 2
    cx, cy = float(centre[0]), float(centre[1])
    return [(cx + sa * ax + sb * bx, cy + sa * ay + sb * by) for sa in (-1, 1) for sb in (-1, 1)]


def axis_rooms(
    corners: Sequence[tuple[float, float]], u: Direction, workspace: Workspace, margin: float = WALL_MARGIN
) -> tuple[float, float]:
    """Per axis (x, y): how far along `u` the footprint goes before it is `margin` from the wall ahead on
    that axis (inf when `u` does not move along the axis; negative when it already overhangs)."""
    out = []
    for axis in (0, 1):
        if abs(u[axis]) < 1e-6:
            out.append(math.inf)
            continue
        sign = math.copysign(1.0, u[axis])
        edge = max(c[axis] * sign for c in corners)
        out.append((workspace[axis] - margin - edge) / abs(u[axis]))
    return out[0], out[1]


def room(
    centre: Sequence[float],
    length: float,
    width: float,
    yaw_deg: float,
    u: Direction,
    workspace: Workspace,
    margin: float = WALL_MARGIN,
) -> float:
    """How far the footprint can be pushed along unit `u` before it is `margin` from a wall (>= 0)."""
    rx, ry = axis_rooms(footprint(centre, length, width, yaw_deg), u, workspace, margin)
    return max(0.0, min(rx, ry))


def blade_inside(
    point: Sequence[float], u: Direction, workspace: Workspace, margin: float = WALL_MARGIN
) -> bool:
    """Whether an edge push touching at `point` along `u` brings its blade down inside the tray, `margin`
    from the walls (`BLADE_BACK` behind the contact point)."""
    x, y = float(point[0]) - BLADE_BACK * u[0], float(point[1]) - BLADE_BACK * u[1]
    return abs(x) <= workspace[0] - margin and abs(y) <= workspace[1] - margin


def unit(x: float, y: float) -> Direction | None:
    """(x, y) scaled to length 1; None for a null vector."""
    norm = math.hypot(x, y)
    return (x / norm, y / norm) if norm > 1e-9 else None


def free_direction(
    centre: Sequence[float],
    length: float,
    width: float,
    yaw_deg: float,
    u: Direction,
    workspace: Workspace,
    need: float,
    start_ok: Callable[[Direction], bool] | None = None,
) -> tuple[Direction, str] | None:
    """The push direction nearest `u` along which the footprint has at least `need` m of room (and that
    `start_ok` accepts: an edge push's blade must come down inside the tray), with a note saying how it
    differs from `u` ('' when it does not): `u`; else `u` slid along the walls it runs into; else straight
    away from those walls. None when none of them will do."""
    corners = footprint(centre, length, width, yaw_deg)

    def fits(d: Direction) -> bool:
        return min(axis_rooms(corners, d, workspace)) >= need and (start_ok is None or start_ok(d))

    if fits(u):
        return u, ""
    rooms = axis_rooms(corners, u, workspace)
    blocked = [axis for axis in (0, 1) if rooms[axis] < need]
    slide = unit(*(0.0 if axis in blocked else u[axis] for axis in (0, 1)))
    if slide is not None and fits(slide):
        return slide, "slid along the tray wall it lies against"
    away = unit(*(-math.copysign(1.0, u[axis]) if axis in blocked else 0.0 for axis in (0, 1)))
    if away is not None and fits(away):
        return away, "pushed away from the tray wall it lies against"
    return None
