"""The push planner: an edge push with the push tool's blade that moves an object clear of its neighbours.

Candidates: directions around the asked one (or all round when none is asked) and, per direction, the
blade's centre at a few offsets across it. The contact is where the blade first meets the object: the
object's border point farthest back along the direction within the blade's width (its real edge, not a
bounding box). The blade comes down behind it at the nearest setback where the range image shows its
footprint free (`blade_margin` from anything higher than its edge, the object included, inside the walls)
and the hand above it clears what stands taller. The object is then slid along the direction: a clean push
is as long as it takes to leave `separation` of free space around it (distances to anything higher than its
underside), short of running into anything, and never brings it nearer a wall than `wall_margin` (or than
it already is); when no length frees it that much, the freest within reach. Where something is right ahead
(in a heap, most ways), the push shoves it along (`shove_length`), scored lower.

Score: the separation reached, a clean path, a lane free of other objects beside the blade (else it shoves
them too), the turn from the asked direction, the blade's offset from the centroid line (a push off it
spins the object), and the setback (a longer approach is likelier to meet something).
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from heapseg.control.planners.clearance import (
    coarse_free,
    distance_to,
    footprint_clearance,
    grid_offsets,
    place,
    unit_axes,
)
from heapseg.control.planners.hand import Pusher
from heapseg.control.planners.heightmap import F32, F64, HeightMap
from heapseg.control.planners.plans import PlanningError, Push, PushPlan, Rejection, Vec2
from heapseg.control.planners.scene import PlanningScene, Target
from heapseg.control.planners.slide import slide_path
from heapseg.vocabulary import Tool

BLADE_BELOW_CONTACT = 0.012
"""`actions.push`: the blade's edge goes this far below the contact point (at the object's mid-height)."""
LANE_SAMPLES = 8
"""Samples along a blade's lane (a soft test: it only lowers the score)."""
SHOVE_FACTOR = 0.5
"""Score factor of a push that runs the object into something (it moves that too, or stops short)."""


def plan_push(
    scene: PlanningScene, region_id: int, direction: Vec2 | None = None, tool: Tool = Tool.PUSH_TOOL
) -> PushPlan:
    """The best edge push of region `region_id` with `tool` (its blade, its cup's side, the closed fingers),
    along `direction` or near it (any way when None)."""
    p, hand = scene.params, scene.hand
    pusher = hand.pusher(tool)
    bt, bw = pusher.half
    target = push_target(scene, region_id, tool)
    hm, region, c0 = target.window, target.region, target.centroid_xy
    mid_z = 0.5 * (target.bottom_z + region.top_z)
    lowest = target.bottom_z + 2 * p.height_tolerance  # clear of what the object stands on
    tip_z = max(hand.floor_clearance, lowest, mid_z - BLADE_BELOW_CONTACT)
    contact_z = tip_z + BLADE_BELOW_CONTACT

    angles, turns = directions_around(direction, p.push_turns_deg, p.push_directions)
    u_ax, n_ax = unit_axes(angles)  # (D, 2) push direction, and across it (to its left)
    offsets = np.asarray(p.blade_offsets, np.float64)
    setbacks = np.asarray(p.setbacks, np.float64)
    rel = target.edge - c0
    s, lat = rel @ u_ax.T, rel @ n_ax.T  # (N, D)
    band = np.abs(lat[:, :, None] - offsets[None, None, :]) <= bw  # (N, D, O)
    back = np.where(band, s[:, :, None], np.inf)
    first = np.argmin(back, axis=0)  # (D, O): the border point the blade meets first
    s_min = np.take_along_axis(back, first[None], axis=0)[0]
    touches = np.asarray(np.isfinite(s_min))
    s_min = np.where(touches, s_min, 0.0)
    contact_xy = target.edge[first]  # (D, O, 2)

    # The blade comes down at the nearest free setback: its centre `bt` behind its face.
    descent = (
        c0
        + (s_min[:, :, None, None] - setbacks[None, None, :, None] - bt) * u_ax[:, None, None, :]
        + offsets[None, :, None, None] * n_ax[:, None, None, :]
    )  # (D, O, S, 2)
    d_count, o_count = descent.shape[:2]
    chosen_s, blade_ok, has_free = _setbacks(scene, pusher, hm, descent, u_ax, touches, tip_z)
    dd, oo = np.meshgrid(np.arange(d_count), np.arange(o_count), indexing="ij")
    start = descent[dd, oo, chosen_s]  # (D, O, 2)
    setback = setbacks[chosen_s]
    near_wall = np.asarray(hm.wall_distance[hm.index(start)] < bw + p.blade_margin)

    # The object's path: per direction, how far it can go and how free it is when it gets there.
    length, separation, room, clean, free = slide_path(scene, target, u_ax)
    lane_free = _lane_free(scene, bw, target, free, start, u_ax, n_ax, setback + length[:, None])

    reach = hand.reachable_all(start.reshape(-1, 2), tip_z).reshape(d_count, o_count)
    end = start + (setback + length[:, None])[..., None] * u_ax[:, None, :]
    reach &= hand.reachable_all(end.reshape(-1, 2), tip_z).reshape(d_count, o_count)
    tall_enough = region.top_z - tip_z >= p.min_bite
    feasible = tall_enough & touches & has_free & room[:, None] & reach

    f_sep = 0.3 + 0.7 * np.clip(separation / p.separation, 0.0, 1.0)
    f_lane = np.where(lane_free, 1.0, 0.4)
    f_clean = np.where(clean, 1.0, SHOVE_FACTOR)
    f_turn = 0.3 + 0.35 * (1.0 + np.cos(np.radians(turns)))
    f_offset = 1.0 - 0.3 * np.abs(offsets) / max(float(np.abs(offsets).max()), 1e-9)
    f_setback = 1.0 - 0.2 * setback / float(setbacks.max())
    score = (f_sep * f_clean * f_turn)[:, None] * f_lane * f_offset[None, :] * f_setback
    score = np.where(feasible, score, 0.0)

    travel = setback + length[:, None]  # (D, O)
    ends = start + travel[..., None] * u_ax[:, None, :]
    sa, sb = np.array([-1.0, 1.0, 1.0, -1.0]) * bt, np.array([-1.0, -1.0, 1.0, 1.0]) * bw
    corner = sa[None, :, None] * u_ax[:, None, :] + sb[None, :, None] * n_ax[:, None, :]  # (D, 4, 2)
    blades = (
        np.stack([start[:, :, None, :], ends[:, :, None, :]], axis=2) + corner[:, None, None]
    )  # (D, O, 2, 4, 2)
    hull = np.asarray(
        cv2.convexHull(np.ascontiguousarray(target.edge, np.float32)).reshape(-1, 2), np.float64
    )
    moved = (hull[None] + length[:, None, None] * u_ax[:, None, :]).tolist()
    rows = zip(
        start.tolist(),
        travel.tolist(),
        contact_xy.tolist(),
        blades.tolist(),
        score.tolist(),
        feasible.tolist(),
        strict=True,
    )
    candidates = []
    for d, (d_start, d_travel, d_contact, d_blades, d_score, d_ok) in enumerate(rows):
        u = (float(u_ax[d, 0]), float(u_ax[d, 1]))
        outline = tuple((x, y) for x, y in moved[d])
        for o in range(o_count):
            why = None
            if not d_ok[o]:
                why = _rejection(
                    tall_enough,
                    bool(touches[d, o]),
                    bool(reach[d, o]),
                    bool(blade_ok[d, o]),
                    bool(near_wall[d, o]),
                    bool(has_free[d, o]),
                    bool(room[d]),
                )
            candidates.append(
                Push(
                    direction=u,
                    contact=(d_contact[o][0], d_contact[o][1], contact_z),
                    descent=(d_start[o][0], d_start[o][1], tip_z),
                    length=float(length[d]),
                    travel=d_travel[o],
                    separation=float(separation[d]),
                    clean=bool(clean[d]),
                    blade=(tuple(map(tuple, d_blades[o][0])), tuple(map(tuple, d_blades[o][1]))),
                    moved=outline,
                    score=d_score[o],
                    rejection=why,
                )
            )
    # Feasible first, best first; the rejected keep their order (the natural candidate first).
    candidates.sort(key=lambda c: (c.rejection is not None, -c.score))
    best = candidates[0] if candidates and candidates[0].feasible else None
    return PushPlan(region_id, best, tuple(candidates), tool)


def push_target(scene: PlanningScene, region_id: int, tool: Tool) -> Target:
    """Region `region_id` as `tool` pushes it at its edge: the height map as far round it as the push
    reaches (its longest path with the free space at its end, or the approach behind the object)."""
    p, hand = scene.params, scene.hand
    behind = max(p.setbacks) + 2 * hand.pusher(tool).half[0] + max(hand.palm_half)
    return scene.target(region_id, max(p.max_push + p.separation, behind) + p.blade_margin + 0.01)


def may_free(scene: PlanningScene, target: Target, direction: Vec2 | None) -> bool:
    """Whether some direction a push weighs around `direction` slides `target` clean to free space, off what
    it lies on: what a push that sets it apart needs, whatever pushes it (an edge push and a drag slide it
    the same way; a roll's directions are across a tube, not these). The object's path alone, no plan."""
    p = scene.params
    angles, _ = directions_around(direction, p.push_turns_deg, p.push_directions)
    u_ax, _ = unit_axes(angles)
    _, separation, room, clean, _ = slide_path(scene, target, u_ax)
    return bool((room & clean & (separation > 0.0)).any())


def _setbacks(
    scene: PlanningScene,
    pusher: Pusher,
    hm: HeightMap,
    descent: F64,
    u_ax: F64,
    touches: np.ndarray,
    tip_z: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per candidate (D, O): the nearest setback where the blade comes down free and the hand above it
    clears what is taller (0 when none does), whether the blade was free at any, and whether both were.
    The blade is tested at every setback at once; the hand at the nearest free one, then (where it fails
    there) at the others."""
    p = scene.params
    bt, bw = pusher.half
    d_count, o_count, s_count = descent.shape[:3]
    flat = descent.reshape(-1, 2)
    # The blade's distance field only where blades come down (the window also holds the pushes' paths).
    reach = bw + bt + 2 * p.blade_margin + hm.cell
    near = hm.window(flat.min(axis=0), flat.max(axis=0), reach)
    blade_dist = distance_to((near.top > tip_z - p.height_tolerance) | ~near.inside, near.cell)
    u_k = np.repeat(u_ax, o_count * s_count, axis=0)
    n_k = np.stack([-u_k[:, 1], u_k[:, 0]], axis=1)
    # Samples along the blade's midline, `blade_margin` apart: anything within the margin of the blade's
    # footprint lies within `need` of one of them.
    blade = grid_offsets(0.0, 0.0, -bw, bw, p.blade_margin)
    need = math.hypot(bt + p.blade_margin, p.blade_margin / 2)
    free = footprint_clearance(near, blade_dist, place(flat, u_k, n_k, blade)) >= need
    free = free.reshape(d_count * o_count, s_count) & touches.reshape(-1, 1)
    usable = free.copy()
    first = np.argmax(free, axis=1)
    rows = np.flatnonzero(free.any(axis=1))
    at = rows * s_count + first[rows]
    retry = rows[~hand_free(scene, pusher, hm, flat[at], u_k[at], tip_z)]
    usable[retry, first[retry]] = False
    rest = np.argwhere(usable[retry])  # the other free setbacks of those, all at once
    if len(rest):
        cand = retry[rest[:, 0]] * s_count + rest[:, 1]
        usable[retry[rest[:, 0]], rest[:, 1]] = hand_free(scene, pusher, hm, flat[cand], u_k[cand], tip_z)
    chosen = np.argmax(usable, axis=1)
    shape = (d_count, o_count)
    return chosen.reshape(shape), free.any(axis=1).reshape(shape), usable.any(axis=1).reshape(shape)


def directions_around(direction: Vec2 | None, turns_deg: tuple[float, ...], count: int) -> tuple[F64, F64]:
    """Push angles (degrees from +x) and their turns from the asked direction (0 when none was asked)."""
    if direction is None:
        return np.arange(count, dtype=np.float64) * (360.0 / count), np.zeros(count)
    norm = math.hypot(direction[0], direction[1])
    if norm < 1e-9:
        raise PlanningError(f"push direction {direction} has no length")
    base = math.degrees(math.atan2(direction[1], direction[0]))
    turns = np.asarray(turns_deg, np.float64)
    return base + turns, turns


def _lane_free(
    scene: PlanningScene,
    half_width: float,
    target: Target,
    dist: F32,
    start: F64,
    u_ax: F64,
    n_ax: F64,
    travel: F64,
) -> np.ndarray:
    """Per candidate (D, O): whether the blade's swept lane meets nothing but the object (else it pushes
    something else along). `dist`: the distance to what the object could run into (what is higher than
    its underside: a little more than the blade meets, which is higher than its edge)."""
    hm, margin = target.window, scene.params.blade_margin
    along = np.linspace(0.0, 1.0, LANE_SAMPLES)
    across = np.linspace(-half_width, half_width, max(2, int(np.ceil(2 * half_width / (2 * margin))) + 1))
    a, n = np.meshgrid(along, across, indexing="ij")
    pts = (
        start[:, :, None, :]
        + (travel[:, :, None] * a.ravel()[None, None, :])[..., None] * u_ax[:, None, None, :]
        + n.ravel()[None, None, :, None] * n_ax[:, None, None, :]
    )  # (D, O, P, 2)
    return np.asarray(footprint_clearance(hm, dist, pts) >= margin)


def hand_free(
    scene: PlanningScene, pusher: Pusher, hm: HeightMap, starts: F64, u_k: F64, tip_z: float
) -> np.ndarray:
    """Per descent point: whether the parts riding above the pusher (fingers closed on a tool's handle, the
    palm) clear everything under them (the hand's x along the push), on the coarse map (they are centimetres
    above the tip)."""
    p = scene.params
    n_k = np.stack([-u_k[:, 1], u_k[:, 0]], axis=1)
    out = np.ones(len(starts), bool)
    highest = float(hm.top.max()) if len(starts) else -np.inf
    for half, above in pusher.above:
        bottom = tip_z + above
        if highest > bottom - p.height_tolerance:  # else nothing in reach stands that high
            out &= coarse_free(hm, starts, u_k, n_k, half, bottom - p.height_tolerance)
    return out


def _rejection(
    tall: bool, touches: bool, reach: bool, blade: bool, near_wall: bool, hand: bool, room: bool
) -> Rejection:
    """The first reason, most basic first, a push candidate fails."""
    if not tall:
        return Rejection.TOO_LOW
    if not touches:
        return Rejection.NO_CONTACT
    if not room:
        return Rejection.NO_ROOM
    if not blade:
        return Rejection.BLADE_ON_WALL if near_wall else Rejection.BLADE_ON_OBJECT
    if not hand:
        return Rejection.HAND_BLOCKED
    if not reach:
        return Rejection.OUT_OF_REACH
    raise AssertionError("a feasible push has no rejection")
