"""The path of a pushed object: how far it slides along each direction, and how free it is when it stops.

Shared by the edge push (`push`), the suction drag (`drag`) and the roll (`roll`): the object's outline
slides over the height map until it leaves `separation` free around it, short of running into anything and
inside the walls. Made once per target and set of directions (`PlanningScene.memo`): the pushers of every
tool slide the object the same way.
"""

from __future__ import annotations

import cv2
import numpy as np

from heapseg.control.planners.clearance import distance_to, lookup
from heapseg.control.planners.heightmap import F32, F64, HeightMap
from heapseg.control.planners.scene import PlanningScene, Target

PATH_STEP = 0.008
"""The object is followed along a push in steps of this (less than any object it could run into is wide)."""
SUPPORT_SPACING = 0.01
"""The footprint is sampled this far apart inside its outline when it must come off what it lies on."""
WALL_SLACK = 0.003
"""m: a point of an object already nearer a wall than the margin may come this much nearer still."""
JITTER_FRACTION = 40
"""The object's path ignores its closest 1/40 of outline points (rasterisation), at least one."""


def slide_path(
    scene: PlanningScene, target: Target, u_ax: F64
) -> tuple[F64, F64, np.ndarray, np.ndarray, F32]:
    """`_slide_path`, made once per target and directions (the pushers of every tool slide the same way)."""
    key = ("slide", id(target), u_ax.tobytes())
    entry = scene.memo.get(key)
    if entry is None:
        path = _slide_path(scene, target, u_ax)
        for a in path:
            a.setflags(write=False)
        entry = scene.memo[key] = (target, path)  # the target kept with it: its id stays its own
    return entry[1]  # type: ignore[index]


def _slide_path(
    scene: PlanningScene, target: Target, u_ax: F64
) -> tuple[F64, F64, np.ndarray, np.ndarray, F32]:
    """Per direction: the push length, the free distance around the object at its end, whether the walls
    leave room for at least `min_push`, and whether the object gets there without running into anything;
    and the distance map to what it could run into.

    The object's border slides along; obstacles are cells higher than its underside that are not its own
    (nor its shadow); walls bound it analytically, `wall_margin` inside. A clean push goes as far as it
    takes to leave `separation` free around the object, or to the freest place before it would touch
    something. An object lying on others (`Target.support`) must also come off them, every part of its
    footprint: that is what undoes its On-Top-Of edges (a push that only slides it across its support
    leaves the heap as it was); when no length within reach does that, the push goes as far off as it can
    and promises no separation (the object still touches what it lies on).
    Where something is right ahead (in a heap, most ways), the push shoves it along: `shove_length`, within
    the walls, and no separation is promised. Nor is it for an object others lie on (`Target.riders`): they
    come along."""
    p, hm = scene.params, target.window
    obstacles = (hm.top > target.bottom_z + p.object_tolerance) & ~(
        target.body | target.shadow | target.support
    )
    free = distance_to(obstacles, hm.cell)
    pts = outline_points(target.edge, 2 * hm.cell)
    steps = np.arange(0.0, p.max_push + 1e-9, PATH_STEP)  # (L,)
    moved = pts[None, None, :, :] + steps[None, :, None, None] * u_ax[:, None, None, :]  # (D, L, P, 2)
    room_walls = wall_room(hm, pts, u_ax, p.wall_margin)  # (D,)
    # The k-th least distance, not the least: a border cell's rounding can land it on an obstacle cell
    # diagonal to it without any overlap; a real collision covers more of the border at once.
    k = max(1, len(pts) // JITTER_FRACTION)
    moved_cells = hm.index(moved)  # once: every distance map is read at the same cells

    def least(distance: F32) -> F64:
        """(D, L): the k-th least of `distance` over the moved outline's points."""
        return np.partition(np.asarray(distance[moved_cells], np.float64), k, axis=-1)[..., k]

    clearance = least(free)
    long_enough = steps[None, :] >= p.min_push
    within = steps[None, :] <= room_walls[:, None] + 1e-9
    room = (within & long_enough).any(axis=1)
    untouched = np.cumprod(
        np.concatenate([np.ones((len(u_ax), 1), bool), clearance[:, 1:] >= 0.5 * hm.cell], axis=1), axis=1
    ).astype(bool)
    allowed = within & untouched & long_enough
    clean = allowed.any(axis=1)
    enough = allowed & (clearance >= p.separation)
    best_free = np.argmax(np.where(allowed, clearance, -1.0), axis=1)
    on = None
    if target.support.any():  # on others: off them first, then free; else the farthest off it gets
        inside = _footprint_points(pts, SUPPORT_SPACING)
        over = inside[None, None] + steps[None, :, None, None] * u_ax[:, None, None, :]
        on = np.asarray(lookup(hm, target.support, over), bool).mean(axis=-1)  # (D, L) share still on
        # Off its supports it lands on the tray: free there means free of everything standing on the tray,
        # what it lay on included (measured against only what stood higher than its underside, a push
        # "left it free" that dropped it against its neighbours).
        landed = (hm.top > hm.workspace.surface_z + p.object_tolerance) & ~(target.body | target.shadow)
        clearance = least(distance_to(landed, hm.cell))
        enough = allowed & (clearance >= p.separation) & (on == 0.0)
        best_free = np.argmax(np.where(allowed, -on + 1e-3 * clearance, -np.inf), axis=1)
    pick = np.where(enough.any(axis=1), np.argmax(enough, axis=1), best_free)
    rows = np.arange(len(u_ax))
    room_left = np.where(room, steps[np.maximum(within.sum(axis=1) - 1, 0)], 0.0)
    length = np.where(clean, steps[pick], np.minimum(p.shove_length, room_left))
    separation = np.where(clean, clearance[rows, pick], 0.0)
    if on is not None:  # still partly on what it lay on: touching it, whatever is free around
        separation = np.where(on[rows, pick] > 0.0, 0.0, separation)
    if target.riders:  # what lies on it rides along: still touching it, wherever it ends
        separation = np.zeros_like(separation)
    return (
        np.asarray(np.where(room, length, 0.0), np.float64),
        np.asarray(separation, np.float64),
        np.asarray(room),
        np.asarray(clean),
        free,
    )


def _footprint_points(outline: F64, spacing: float) -> F64:
    """The points of `outline` and a lattice `spacing` apart inside its convex hull (the convex outline's
    points are in order round it, either way)."""
    if len(outline) < 3:
        return outline
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    xs = np.arange(lo[0] + spacing / 2, hi[0], spacing)
    ys = np.arange(lo[1] + spacing / 2, hi[1], spacing)
    grid = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    hull = np.asarray(cv2.convexHull(np.ascontiguousarray(outline, np.float32)).reshape(-1, 2), np.float64)
    side = np.roll(hull, -1, axis=0) - hull  # (H, 2)
    rel = grid[:, None, :] - hull[None, :, :]  # (G, H, 2)
    cross = side[None, :, 0] * rel[..., 1] - side[None, :, 1] * rel[..., 0]
    inside = (cross >= 0).all(axis=1) | (cross <= 0).all(axis=1)
    return np.concatenate([outline, grid[inside]])


def outline_points(edge: F64, spacing: float) -> F64:
    """Points along the convex hull of the object's border, `spacing` apart: the footprint a push slides
    (a concavity counts as the object's: whatever lies in it goes along)."""
    hull = np.asarray(cv2.convexHull(np.ascontiguousarray(edge, np.float32)).reshape(-1, 2), np.float64)
    if len(hull) < 2:
        return hull
    side = np.roll(hull, -1, axis=0) - hull
    count = np.maximum(1, np.ceil(np.linalg.norm(side, axis=1) / spacing).astype(np.intp))
    owner = np.repeat(np.arange(len(hull)), count)
    starts = np.cumsum(count) - count
    t = (np.arange(len(owner)) - starts[owner]) / count[owner]
    return np.asarray(hull[owner] + t[:, None] * side[owner], np.float64)


def wall_room(hm: HeightMap, pts: F64, u_ax: F64, margin: float) -> F64:
    """Per direction (D,): how far the outline `pts` (P, 2) can travel before a point comes nearer a wall
    than `margin`, or, when nearer already, by more than `WALL_SLACK` (else any direction a hair off
    parallel to a wall would have no room at all)."""
    ws = hm.workspace
    x, y = pts[:, 0], pts[:, 1]
    near = np.minimum(np.minimum(x - ws.x_min, ws.x_max - x), np.minimum(y - ws.y_min, ws.y_max - y))
    keep = np.minimum(margin, np.maximum(near - WALL_SLACK, 0.0))  # (P,)
    room = np.full(len(u_ax), np.inf)
    for axis, lo, hi in ((0, ws.x_min, ws.x_max), (1, ws.y_min, ws.y_max)):
        c, v = pts[:, axis][None, :], u_ax[:, axis][:, None]  # (1, P), (D, 1)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            ahead = np.where(v > 1e-9, (hi - keep - c) / v, np.where(v < -1e-9, (lo + keep - c) / v, np.inf))
        room = np.minimum(room, ahead.min(axis=1))
    return np.maximum(room, 0.0)
