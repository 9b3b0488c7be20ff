"""The roll: a tube no edge push can reach (against a wall, in a corner) is rolled away across its axis.

An edge push needs free floor behind the object for the blade; a tube lying along a wall leaves none, and
the fingers cannot get between it and the wall either, nor does the cup fit on its crown. Tubes roll (their
rolling friction is millimetres), so the pusher comes down on the tube's top, `CONTACT_DEGS` from the crown
on the side it is pushed from, and translates across the axis: pressed forward and down, the tube rolls
ahead of it, away from the wall, and can then be taken. Only across the axis, only for tubes, and scored
under any edge push (`ROLL_FACTOR`): a roll goes where the tube's round side takes it.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from heapseg.control.planners.clearance import (
    distance_to,
    footprint_clearance,
    grid_offsets,
    place,
    rectangle,
)
from heapseg.control.planners.plans import Push, PushPlan, Rejection, Vec2
from heapseg.control.planners.push import directions_around, hand_free
from heapseg.control.planners.scene import PlanningScene
from heapseg.control.planners.slide import outline_points, slide_path, wall_room
from heapseg.vocabulary import Shape, Tool

CONTACT_DEGS = (40.0, 30.0, 20.0)
"""Where the pusher's front edge meets the tube: this far round from its crown, on the side it is pushed
from (steep enough that the push has a forward part, shallow enough that it lands on the tube and not past
it); the steepest at which the pusher fits."""
PRESS = 0.004
"""The pusher's planned tip height is this far under the tube's surface at the contact: the descent stops
on the surface, at its first contact."""
ROLL_LENGTH = 0.05
"""m: a roll goes at least this far (where the walls allow): a finger's width and margins behind the tube."""
ROLL_FACTOR = 0.5
"""A roll's score against an edge push's: the tube's motion is less certain than a slide's."""


def plan_roll(
    scene: PlanningScene, region_id: int, direction: Vec2 | None = None, tool: Tool = Tool.PUSH_TOOL
) -> PushPlan:
    """The best roll of tube region `region_id` with `tool` across its axis, the way nearer `direction`
    preferred when one is asked."""
    p, hand = scene.params, scene.hand
    pusher = hand.pusher(tool)
    bt, bw = pusher.half
    target = scene.target(region_id, p.max_push + p.separation + 2 * bt + p.blade_margin)
    region, hm, c0 = target.region, target.window, target.centroid_xy
    radius = max(0.5 * (region.top_z - target.bottom_z), hand.floor_clearance)
    angles, turns = _across(region.yaw_deg, direction)
    u_ax, n_ax = (
        np.stack([np.cos(angles), np.sin(angles)], -1),
        np.stack([-np.sin(angles), np.cos(angles)], -1),
    )
    # The pusher's flat underside lands with its front edge on the tube's back slope, `CONTACT_DEG` round
    # from the crown, or nearer the crown where the pusher would not fit (a wall behind): its footprint,
    # below the tube's crown, must meet nothing but the tube.
    crown_z = target.bottom_z + 2 * radius
    others = ((hm.top > target.bottom_z + radius) & ~(target.body | target.shadow)) | ~hm.inside
    clear = distance_to(others, hm.cell)
    blade = grid_offsets(-bt, bt, -bw, bw, p.blade_margin)
    contact = np.repeat(c0[None, :], len(angles), axis=0)
    centre = contact.copy()
    surface_z = np.full(len(angles), crown_z)
    landing = np.zeros(len(angles), bool)
    for deg in CONTACT_DEGS:  # steepest first
        a = math.radians(deg)
        at = c0[None, :] - radius * math.sin(a) * u_ax
        mid = at - bt * u_ax
        free = footprint_clearance(hm, clear, place(mid, u_ax, n_ax, blade)) >= p.blade_margin
        new = free & ~landing
        contact[new], centre[new] = at[new], mid[new]
        surface_z[new] = target.bottom_z + radius * (1.0 + math.cos(a))
        landing |= free
    tip_z = np.maximum(hand.floor_clearance, surface_z - PRESS)
    hand_ok = np.array(
        [
            hand_free(scene, pusher, hm, centre[d : d + 1], u_ax[d : d + 1], float(tip_z[d]))[0]
            for d in range(len(angles))
        ]
    )
    length, separation, room, clean, _ = slide_path(scene, target, u_ax)
    # Far enough from the wall for a finger to get behind it afterwards, where the walls allow.
    ahead = wall_room(hm, outline_points(target.edge, 2 * hm.cell), u_ax, p.wall_margin)
    length = np.where(room, np.maximum(length, np.minimum(ROLL_LENGTH, ahead)), length)
    end = centre + length[:, None] * u_ax
    reach = hand.reachable_all(centre, tip_z) & hand.reachable_all(end, tip_z)
    feasible = room & landing & hand_ok & reach
    f_sep = 0.3 + 0.7 * np.clip(separation / p.separation, 0.0, 1.0)
    f_turn = 0.3 + 0.35 * (1.0 + np.cos(np.radians(turns)))
    score = np.where(feasible, ROLL_FACTOR * f_sep * np.where(clean, 1.0, 0.5) * f_turn, 0.0)
    hull = np.asarray(
        cv2.convexHull(np.ascontiguousarray(target.edge, np.float32)).reshape(-1, 2), np.float64
    )
    candidates = []
    for d in range(len(angles)):
        u, n = u_ax[d], n_ax[d]
        blades = tuple(rectangle(at, u, n, -bt, bt, -bw, bw) for at in (centre[d], end[d]))
        why = None
        if not feasible[d]:
            why = _rejection(bool(room[d]), bool(landing[d]), bool(hand_ok[d]), bool(reach[d]))
        candidates.append(
            Push(
                direction=(float(u_ax[d, 0]), float(u_ax[d, 1])),
                contact=(float(contact[d, 0]), float(contact[d, 1]), float(surface_z[d])),
                descent=(float(centre[d, 0]), float(centre[d, 1]), float(tip_z[d])),
                length=float(length[d]),
                travel=float(length[d]),
                separation=float(separation[d]),
                clean=bool(clean[d]),
                blade=(blades[0], blades[1]),
                moved=tuple((float(x), float(y)) for x, y in hull + length[d] * u),
                score=float(score[d]),
                rejection=why,
                rolls=True,
            )
        )
    candidates.sort(key=lambda c: (c.rejection is not None, -c.score))
    best = candidates[0] if candidates[0].feasible else None
    return PushPlan(region_id, best, tuple(candidates), tool)


def rollable(scene: PlanningScene, region_id: int) -> bool:
    """Whether region `region_id` is a tube (a round object the Look saw lying)."""
    return scene.region(region_id).shape == Shape.TUBE


def _across(yaw_deg: float, direction: Vec2 | None) -> tuple[np.ndarray, np.ndarray]:
    """Roll angles (radians) across a tube at `yaw_deg`, and each one's turn from `direction` (degrees).
    Both ways are weighed whatever is asked: a tube against a wall is asked outward, into the wall."""
    normals = np.radians(np.array([yaw_deg + 90.0, yaw_deg - 90.0]))
    if direction is None:
        return normals, np.zeros(2)
    angles, _ = directions_around(direction, (0.0,), 1)
    asked = math.radians(float(angles[0]))
    return normals, np.degrees(np.abs(np.angle(np.exp(1j * (normals - asked)))))


def _rejection(room: bool, landing: bool, hand: bool, reach: bool) -> Rejection:
    if not room:
        return Rejection.NO_ROOM
    if not landing:
        return Rejection.NO_LANDING
    if not hand:
        return Rejection.HAND_BLOCKED
    if not reach:
        return Rejection.OUT_OF_REACH
    raise AssertionError("a feasible roll has no rejection")
