"""The gripper's grasp planner: where the jaws can close on a region with both fingers on free floor.

Candidates: hand yaws evenly over 180 degrees from the region's (both principal axes and the angles between)
and, per yaw, a few centres along the fingers' length. For each, the object's width between the jaws is what
the region's border pixels measure within the fingers' span (not its bounding box); the jaws centre on it
and open by a gap either side. A candidate is feasible when the fingertips get below the object's top
(`min_bite`), the opening fits the jaws, each finger's footprint is `finger_margin` clear of anything higher
than the fingertips at the bottom of the descent and inside the tray walls, the palm clears what stands
taller, and the arm reaches. The best feasible candidate by score is the plan; with none, there is no
gripper grasp here (not a blind try).

Score: clearance beyond the margin, the gap (wider forgives more error in the seen width), closeness to the
visible centroid (the torque of the test lift), alignment of the closing axis with a principal axis of the
region (across a tube's axis only), how much of the fingers' length touches the object (a face, not a corner),
an opening well inside the jaws' range, and the bite below the top.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from heapseg.control.planners.clearance import (
    coarse_free,
    distance_to,
    unit_axes,
)
from heapseg.control.planners.heightmap import F32, F64, HeightMap, Mask
from heapseg.control.planners.plans import Grasp, GraspPlan, Rejection
from heapseg.control.planners.scene import PlanningScene, Target
from heapseg.vocabulary import Shape

CONTACT_DEPTH = 0.003
"""The object's border within this of a jaw's contact line is where that jaw touches it."""
MIN_CONTACT = 0.25
"""A jaw must touch the object along at least this fraction of the finger's length (a pad on a corner
point does not hold; one at 22.5 degrees to a face turns the box into line as it closes)."""
MAX_BOX_TURN = 35.0
"""Degrees off a box's nearest principal axis beyond which the jaws close across its corners: a square box
gripped on its diagonal turns either way and slips out (the cell's jaws report nothing gripped)."""
BITE_SCALE = 0.02
"""A bite this deep below the top (or deeper) scores fully; shallower grasps hold less."""


def grasp_depth(height: float, width: float, tube: bool) -> float:
    """How far below the region's centroid the fingertips go: `actions.pick.grasp_depth`, which this must
    follow (a test checks they agree): below the widest point, a tube's from its width."""
    if tube:
        height = max(height, width)
    return float(np.clip(0.75 * height, 0.008, 0.045))


def _turn_off_axes(turn_deg: F64) -> F64:
    """Degrees from `turn_deg` to the nearest multiple of 90 (a box's principal axes)."""
    return np.asarray(np.abs((turn_deg + 45.0) % 90.0 - 45.0), np.float64)


def alignment(turn_deg: F64, tube: bool) -> F64:
    """Score of a closing axis `turn_deg` from the region's W axis: 1 on a principal axis, falling to 0.5 at
    45 degrees; for a tube 1 across its axis, falling as cos^2 to 0 along it."""
    if tube:
        off = np.abs((turn_deg + 90.0) % 180.0 - 90.0)
        return np.asarray(np.cos(np.radians(off)) ** 2, np.float64)
    return np.asarray(1.0 - 0.5 * _turn_off_axes(turn_deg) / 45.0, np.float64)


class _Frames(NamedTuple):
    """Candidate grasps' geometry, one row per (yaw, centre along the fingers): K = angles x offsets."""

    turn: F64
    """(K,) degrees of the closing axis from the region's W axis (0: across W)."""
    yaw: F64
    """(K,) the fingers' direction (the hand's yaw), degrees in [-90, 90)."""
    offset: F64
    """(K,) the centre's offset along the fingers from the visible centroid, metres."""
    a: F64
    n: F64
    """(K, 2) unit vectors along the fingers and along the closing axis."""
    centre: F64
    """(K, 2) between the jaws, centred on the object's seen width there."""
    width: F64
    """(K,) the object's width between the jaws: its outermost cells within the fingers' span."""
    contact: F64
    """(K,) fraction of the fingers' length along which the object's border meets the nearer jaw."""
    missed: Mask
    """(K,) the fingers' span holds none of the object's border."""


def _frames(
    target: Target, angles: int, offsets: int, finger_half: tuple[float, float], margin: float
) -> _Frames:
    """Yaws evenly over 180 degrees from the region's, and per yaw centres spread along the fingers over
    the object's extent (the centroid's own first)."""
    region, hm, c0 = target.region, target.window, target.centroid_xy
    fh0 = finger_half[0]
    turns = np.arange(angles, dtype=np.float64) * (180.0 / angles)
    yaws = np.asarray(region.yaw_deg + turns, np.float64)
    a_ax, n_ax = unit_axes(yaws)  # (A, 2)
    rel = target.edge - c0
    s_a, s_n = rel @ a_ax.T, rel @ n_ax.T  # (N, A)
    lo, hi = s_a.min(axis=0) + fh0, s_a.max(axis=0) - fh0
    frac = np.linspace(0.0, 1.0, offsets)
    long_enough = (hi > lo)[:, None]
    spread = np.where(long_enough, lo[:, None] + frac[None, :] * (hi - lo)[:, None], (lo + hi)[:, None] / 2)
    at_centroid = np.where(long_enough[:, 0], np.clip(0.0, lo, hi), (lo + hi) / 2)[:, None]
    offs = np.concatenate([at_centroid, spread], axis=1)  # (A, T)
    band = np.abs(s_a[:, :, None] - offs[None]) <= fh0 + margin  # (N, A, T)
    n_lo = np.where(band, s_n[:, :, None], np.inf).min(axis=0).ravel()
    n_hi = np.where(band, s_n[:, :, None], -np.inf).max(axis=0).ravel()
    missed = ~np.isfinite(n_lo)
    n_lo, n_hi = np.where(missed, 0.0, n_lo), np.where(missed, 0.0, n_hi)
    contact = _contact_span(s_a, s_n, band, n_lo, n_hi, max(CONTACT_DEPTH, 1.5 * hm.cell)) / (2 * fh0)
    t_count = offs.shape[1]
    a_k, n_k = np.repeat(a_ax, t_count, axis=0), np.repeat(n_ax, t_count, axis=0)
    centres = c0 + offs.ravel()[:, None] * a_k + (0.5 * (n_lo + n_hi))[:, None] * n_k
    return _Frames(
        turn=np.repeat(turns, t_count),
        yaw=(np.repeat(yaws, t_count) + 90.0) % 180.0 - 90.0,
        offset=offs.ravel(),
        a=a_k,
        n=n_k,
        centre=centres,
        width=n_hi - n_lo + hm.cell,
        contact=contact,
        missed=np.asarray(missed),
    )


def plan_grasp(scene: PlanningScene, region_id: int) -> GraspPlan:
    """The best gripper grasp of region `region_id`, and every candidate weighed."""
    p, hand = scene.params, scene.hand
    fh0, fh1 = hand.finger_half
    reach_out = max(hand.palm_half[1], hand.max_opening / 2 + 2 * fh1) + p.finger_margin + 0.01
    target = scene.target(region_id, reach_out)
    hm, region, c0 = target.window, target.region, target.centroid_xy
    tube = region.shape is Shape.TUBE
    depth = grasp_depth(region.size[2], region.size[1], tube)
    z_ref = float(region.centroid[2])
    tip_z = max(z_ref - depth, hand.floor_clearance)
    gaps = np.array(sorted(p.finger_gaps), np.float64)  # narrowest first
    f = _frames(target, p.grasp_angles, p.grasp_offsets, hand.finger_half, p.finger_margin)
    half = 0.5 * f.width

    # Feasibility, per candidate and gap (K, G).
    # A finger comes down to tip_z: anything not lower than that by the tolerance is in its way.
    blocked = ((hm.top > tip_z - p.height_tolerance) & ~target.body) | ~hm.inside
    clear_g, wall_g = _finger_clearance(
        hm, distance_to(blocked, hm.cell), f.centre, f.a, f.n, half, gaps, fh0, fh1, p.finger_margin
    )
    opening = f.width[:, None] + 2.0 * gaps[None, :]
    bite_ok = region.top_z - tip_z >= p.min_bite
    reach = hand.reachable_all(f.centre, tip_z)
    fits = opening <= hand.max_opening + 1e-9
    fingers_free = clear_g >= p.finger_margin
    faces = (f.contact >= MIN_CONTACT) & ~((_turn_off_axes(f.turn) > MAX_BOX_TURN) & (not tube))
    feasible = bite_ok & (reach & ~f.missed & faces)[:, None] & fits & fingers_free
    palm_free = np.ones(len(f.centre), bool)  # tested only where the fingers fit: the palm's test is dearer
    maybe = np.flatnonzero(feasible.any(axis=1))
    if len(maybe):
        palm_z = tip_z + hand.finger_length - p.height_tolerance
        palm_free[maybe] = coarse_free(hm, f.centre[maybe], f.a[maybe], f.n[maybe], hand.palm_half, palm_z)
    feasible &= palm_free[:, None]

    f_clear = 0.5 + 0.5 * np.clip((clear_g - p.finger_margin) / p.clearance_scale, 0.0, 1.0)
    f_gap = 0.8 + 0.2 * (gaps - gaps[0]) / max(gaps[-1] - gaps[0], 1e-9)
    f_centre = np.exp(-0.5 * (np.linalg.norm(f.centre - c0, axis=1) / p.centre_scale) ** 2)
    crowded = (f.width + 2 * gaps[0] - 0.75 * hand.max_opening) / (0.25 * hand.max_opening)
    f_width = 1.0 - 0.3 * np.clip(crowded, 0.0, 1.0)
    f_bite = float(np.clip((region.top_z - tip_z) / BITE_SCALE, 0.3, 1.0))
    f_contact = 0.5 + 0.5 * np.clip(f.contact, 0.0, 1.0)
    per_frame = f_centre * alignment(f.turn, tube) * f_width * f_bite * f_contact
    score = np.where(feasible, f_clear * f_gap[None] * per_frame[:, None], -1.0)

    kk = np.arange(len(f.centre))
    chosen = np.where(feasible.any(axis=1), np.argmax(score, axis=1), 0)
    inner = half + gaps[chosen]
    corners = finger_corners(f.centre, f.a, f.n, fh0, inner, inner + 2 * fh1).tolist()  # (K, 2, 4, 2)
    keys = np.stack([np.rint(f.yaw * 10), np.rint(f.offset / hm.cell)], axis=1).astype(int).tolist()
    ok = feasible[kk, chosen].tolist()
    values = zip(
        f.centre.tolist(),
        f.yaw.tolist(),
        opening[kk, chosen].tolist(),
        f.width.tolist(),
        clear_g[kk, chosen].tolist(),
        np.maximum(score[kk, chosen], 0.0).tolist(),
        strict=True,
    )
    candidates = []
    seen: set[tuple[int, int]] = set()
    for k, (centre, yaw, opened, wide, clear, value) in enumerate(values):
        key = (keys[k][0], keys[k][1])
        if key in seen:  # short objects: several offsets fall on one centre
            continue
        seen.add(key)
        why = None
        if not ok[k]:
            why = _rejection(
                bite_ok,
                bool(reach[k]),
                bool(fits[k, 0]),
                bool(f.missed[k]),
                bool(faces[k]),
                bool(wall_g[k, 0] < p.finger_margin),
                bool(fingers_free[k, 0]),
                bool(palm_free[k]),
            )
        left, right = corners[k]
        candidates.append(
            Grasp(
                centre=(centre[0], centre[1], z_ref),
                yaw_deg=yaw,
                opening=opened,
                width=wide,
                depth=depth,
                tip_z=float(tip_z),
                clearance=clear,
                fingers=(tuple(map(tuple, left)), tuple(map(tuple, right))),
                score=value,
                rejection=why,
            )
        )
    # Feasible first, best first; the rejected keep their order (the natural candidate first).
    candidates.sort(key=lambda c: (c.rejection is not None, -c.score))
    best = candidates[0] if candidates and candidates[0].feasible else None
    return GraspPlan(region_id, best, tuple(candidates))


def _finger_clearance(
    hm: HeightMap,
    distance: F32,
    centres: F64,
    a_k: F64,
    n_k: F64,
    half: F64,
    gaps: F64,
    fh0: float,
    fh1: float,
    margin: float,
) -> tuple[F64, F64]:
    """Per candidate and gap (K, G): the least distance from either finger's footprint to an obstacle, and
    to the walls. Samples lie at most `margin` apart: the distance field flags anything between them."""
    cols = np.linspace(-fh0, fh0, max(2, int(np.ceil(2 * fh0 / margin)) + 1))
    per_gap = max(2, int(np.ceil(2 * fh1 / margin)) + 1)
    rows = np.concatenate([np.linspace(g, g + 2 * fh1, per_gap) for g in gaps])  # (G * per_gap,)
    clear = np.full((len(centres), len(gaps)), np.inf)
    walls = np.full((len(centres), len(gaps)), np.inf)
    for side in (1.0, -1.0):
        n_off = side * (half[:, None] + rows[None, :])  # (K, R)
        pts = (
            centres[:, None, None, :]
            + cols[None, None, :, None] * a_k[:, None, None, :]
            + n_off[:, :, None, None] * n_k[:, None, None, :]
        )  # (K, R, C, 2)
        r, c = hm.index(pts)
        d = distance[r, c].reshape(len(centres), len(gaps), -1).min(axis=-1)
        w = hm.wall_distance[r, c].reshape(len(centres), len(gaps), -1).min(axis=-1)
        clear, walls = np.minimum(clear, d), np.minimum(walls, w)
    return clear, walls


def finger_corners(centres: F64, a_k: F64, n_k: F64, half_len: float, inner: F64, outer: F64) -> F64:
    """Corners (K, 2, 4, 2) of both fingers' footprints: n in [inner, outer] and in [-outer, -inner]."""
    sa = np.array([-half_len, half_len, half_len, -half_len])
    out = []
    for lo, hi in ((inner, outer), (-outer, -inner)):
        sn = np.stack([lo, lo, hi, hi], axis=1)  # (K, 4)
        out.append(
            centres[:, None, :] + sa[None, :, None] * a_k[:, None, :] + sn[..., None] * n_k[:, None, :]
        )
    return np.stack(out, axis=1)


def _contact_span(s_a: F64, s_n: F64, band: np.ndarray, n_lo: F64, n_hi: F64, depth: float) -> F64:
    """Per candidate (K,): the shorter, over the two jaws, of the stretch along the fingers over which the
    object's border lies within `depth` of the jaw's contact: about the finger's length on a face parallel
    to the jaws, next to nothing on a corner."""
    shape = band.shape[1:]
    spans = []
    for near in (
        band & (s_n[:, :, None] >= n_hi.reshape(shape)[None] - depth),
        band & (s_n[:, :, None] <= n_lo.reshape(shape)[None] + depth),
    ):
        a = s_a[:, :, None]
        hi = np.where(near, a, -np.inf).max(axis=0)
        lo = np.where(near, a, np.inf).min(axis=0)
        spans.append(np.where(np.isfinite(hi), hi - lo, 0.0).ravel())
    return np.minimum(spans[0], spans[1])


def _rejection(
    bite: bool,
    reach: bool,
    fits: bool,
    missed: bool,
    faces: bool,
    near_wall: bool,
    fingers: bool,
    palm: bool,
) -> Rejection:
    """The first reason, most basic first, that the most permissive gap of a candidate fails."""
    if not bite:
        return Rejection.TOO_THIN
    if not reach:
        return Rejection.OUT_OF_REACH
    if missed:
        return Rejection.MISSES
    if not fits:
        return Rejection.TOO_WIDE
    if not faces:
        return Rejection.CORNER
    if not fingers:
        return Rejection.FINGER_ON_WALL if near_wall else Rejection.FINGER_ON_OBJECT
    if not palm:
        return Rejection.PALM_BLOCKED
    raise AssertionError("a feasible candidate has no rejection")
