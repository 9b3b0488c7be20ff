"""The suction planner: the seal point is where the region is flattest and farthest from its border.

Candidates are a lattice of the region's height-map cells. For each: the distance to the region's border or
a hole (a distance transform of the region's cells: a hole shows the lower surface through it, so it is not
the region's), and a plane fitted to the region's cells under the cup (moments from integral images: every
candidate at once). Feasible when the whole cup lies on the region, the surface is planar and not tilted too
far for a cup coming straight down, nothing around the cup stands above the fitted plane, the palm clears
what is taller, and the arm reaches. Not the centroid when that lies near an edge or a hole.

Expected seal: from the border distance, the flatness and the tilt; the plan's score also weighs the distance
from the visible centroid (the torque of the test lift).
"""

from __future__ import annotations

import cv2
import numpy as np

from heapseg.control.planners.heightmap import F64, HeightMap, Mask
from heapseg.control.planners.plans import Rejection, Seal, SuctionPlan
from heapseg.control.planners.scene import PlanningScene

REACH_BELOW = 0.01
"""`actions.pick` checks the reach this far below the point (but not below the tray)."""
MAX_SEALS = 400
"""About this many seal points are weighed on a large region (the lattice coarsens to keep to it)."""
RUNNERS_UP = 5
"""Feasible seals kept beside the best (the page shows them)."""
LEVEL = 0.0015
"""m: a seen cell of the object that no region claims (the Look leaves the pixels along a flat's creases and
wrinkles unlabelled) is the region's surface when it lies this near the region's cells around it; a hole
shows something lower (a flat is 2 mm thick and more; range noise is 0.3 mm)."""
LEVEL_WINDOW = 5
"""Cells per side of the neighbourhood a cell's level is compared with (about a centimetre)."""


def plan_suction(scene: PlanningScene, region_id: int) -> SuctionPlan:
    """The best suction seal on region `region_id`, with representative candidates."""
    p, hand = scene.params, scene.hand
    r_cup = hand.cup_radius
    target = scene.target(region_id, max(hand.palm_half) + r_cup + 0.01)
    hm, c0 = target.window, target.centroid_xy
    cells = target.cells | _level_with(hm, target.cells, target.body, LEVEL)
    all_r, all_c = np.nonzero(cells)
    border = _distance_inside(cells) * hm.cell
    # A lattice over the region, coarser on large regions (at most about MAX_SEALS seal points where the
    # whole cup fits); the cell nearest the centroid is a candidate too, the last one.
    room = border[all_r, all_c] >= r_cup
    stride = max(p.cup_sample, int(np.ceil(np.sqrt(room.sum() / MAX_SEALS))))
    on_lattice = (all_r % stride == 0) & (all_c % stride == 0)
    near = int(np.argmin(np.hypot(hm.x0 + all_c * hm.cell - c0[0], hm.y0 + all_r * hm.cell - c0[1])))
    rr = np.append(all_r[on_lattice], all_r[near])
    cc = np.append(all_c[on_lattice], all_c[near])
    xy = hm.centres(rr, cc)
    dist = border[rr, cc]
    on_region = dist >= r_cup
    fitted = np.flatnonzero(on_region | (np.arange(len(rr)) == len(rr) - 1))  # the rest overhang anyway
    seal_z, grad, rms = (np.full(len(rr), np.nan), np.zeros((len(rr), 2)), np.full(len(rr), np.nan))
    bounds = (int(all_r.min()), int(all_r.max()), int(all_c.min()), int(all_c.max()))
    fits = _plane_fits(hm, cells, rr[fitted], cc[fitted], _window_half(r_cup, hm.cell), bounds)
    seal_z[fitted], grad[fitted], rms[fitted] = fits
    seal_z = np.where(np.isnan(seal_z), hm.top[rr, cc], seal_z)
    slope = np.hypot(grad[:, 0], grad[:, 1])
    tilt = np.degrees(np.arctan(slope))
    # The cup's rim and the margin around it reach past the region only near its border: only there can
    # something beside the region stand higher than the seal.
    cup_free = np.ones(len(rr), bool)
    reach_r = r_cup + p.finger_margin
    check = np.flatnonzero(on_region & (dist < reach_r + hm.cell))
    if len(check):
        ring = _ring_offsets(r_cup, reach_r, hm.cell)
        ring_top = hm.heights_at(xy[check, None, :] + ring[None]).max(axis=1)
        allowed = seal_z[check] + reach_r * slope[check] + p.height_tolerance
        cup_free[check] = ring_top <= allowed
    palm_z = seal_z + hand.palm_above_tool_tip - p.height_tolerance
    palm_top = np.full(len(rr), -np.inf)
    if (hm.top > palm_z.min()).any():
        palm_top = _box_max(hm.top, hand.palm_half, hm.cell)[rr, cc]
    reach = hand.reachable_all(xy, np.maximum(seal_z - REACH_BELOW, 0.0))
    rejection = np.full(len(rr), "", dtype=object)
    for bad, why in (
        (~reach, Rejection.OUT_OF_REACH),
        (palm_top > palm_z, Rejection.PALM_BLOCKED),
        (~cup_free, Rejection.CUP_BLOCKED),
        (tilt > p.max_tilt_deg, Rejection.TOO_STEEP),
        (~(rms < p.flat_rms_bad), Rejection.NOT_PLANAR),
        (~on_region, Rejection.CUP_OVERHANGS),
    ):
        rejection[bad] = why  # the last assignment wins: the most basic reason
    f_border = 0.6 + 0.4 * np.clip((dist - r_cup) / p.cup_border_scale, 0.0, 1.0)
    f_flat = 1.0 - np.clip((rms - p.flat_rms_good) / (p.flat_rms_bad - p.flat_rms_good), 0.0, 1.0)
    f_tilt = np.clip(1.0 - (tilt / p.max_tilt_deg) ** 2, 0.0, 1.0)
    seal = np.nan_to_num(f_border * f_flat * f_tilt)
    f_centre = np.exp(-0.5 * (np.linalg.norm(xy - c0, axis=1) / p.centre_scale) ** 2)
    feasible = rejection == ""
    score = np.where(feasible, seal * f_centre, 0.0)

    keep = _representatives(score, feasible, rejection)
    normal = np.concatenate([-grad, np.ones((len(grad), 1))], axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    candidates = tuple(
        Seal(
            point=(float(xy[k, 0]), float(xy[k, 1]), float(seal_z[k])),
            normal=(float(normal[k, 0]), float(normal[k, 1]), float(normal[k, 2])),
            border_distance=float(dist[k]),
            flatness=None if np.isnan(rms[k]) else float(rms[k]),
            tilt_deg=None if np.isnan(rms[k]) else float(tilt[k]),
            seal=float(seal[k]) if feasible[k] else 0.0,
            score=float(score[k]),
            cup_radius=r_cup,
            rejection=None if feasible[k] else Rejection(rejection[k]),
        )
        for k in keep
    )
    counts: dict[Rejection, int] = {}
    for why in rejection[:-1][~feasible[:-1]].tolist():
        counts[Rejection(why)] = counts.get(Rejection(why), 0) + 1
    best = candidates[0] if candidates and candidates[0].feasible else None
    return SuctionPlan(region_id, best, candidates, tuple(sorted(counts.items(), key=lambda kv: -kv[1])))


def _representatives(score: F64, feasible: Mask, rejection: np.ndarray) -> list[int]:
    """Indices: the best feasible and runners-up, the centroid's candidate (the last), the first rejected
    candidate of each reason, reasons in the order they first occur (the same in every process)."""
    order = np.argsort(-score, kind="stable")
    keep = [int(k) for k in order[: RUNNERS_UP + 1] if feasible[k]]
    centroid = len(score) - 1
    if centroid not in keep:
        keep.append(centroid)
    for why in dict.fromkeys(rejection[~feasible].tolist()):  # first seen first, not a set's hash order
        k = int(np.flatnonzero(rejection == why)[0])
        if k not in keep:
            keep.append(k)
    return keep


def _level_with(hm: HeightMap, cells: Mask, body: Mask, tolerance: float) -> Mask:
    """The cells of `body` outside `cells` whose top lies within `tolerance` of the mean top of the `cells`
    around them (`LEVEL_WINDOW`): the same surface, left unlabelled."""
    gaps = body & ~cells
    if not gaps.any():
        return gaps
    weight = cells.astype(np.float32)
    top = np.where(cells, hm.top, 0.0).astype(np.float32)
    size = (LEVEL_WINDOW, LEVEL_WINDOW)
    total = cv2.boxFilter(top, -1, size, normalize=False, borderType=cv2.BORDER_CONSTANT)
    count = cv2.boxFilter(weight, -1, size, normalize=False, borderType=cv2.BORDER_CONSTANT)
    with np.errstate(invalid="ignore", divide="ignore"):
        around = total / count
    return gaps & (count > 0.5) & (np.abs(hm.top - around) <= tolerance)


def _distance_inside(cells: Mask) -> F64:
    """Cells from each region cell to the nearest cell that is not the region's (a border or a hole)."""
    padded = np.pad(cells, 1).astype(np.uint8)
    return np.asarray(cv2.distanceTransform(padded, cv2.DIST_L2, cv2.DIST_MASK_5)[1:-1, 1:-1], np.float64)


def _window_half(radius: float, cell: float) -> int:
    """Half side, in cells, of the square with the cup's area."""
    return max(1, round(radius * np.sqrt(np.pi) / 2.0 / cell))


def _plane_fits(
    hm: HeightMap, cells: Mask, rr: np.ndarray, cc: np.ndarray, half: int, bounds: tuple[int, int, int, int]
) -> tuple[F64, F64, F64]:
    """Planes z = z0 + g . (p - p0) fitted to the region's cells in the square of `half` cells around each
    candidate: (height at the candidate, gradient (Q, 2), RMS residual). Sums from integral images over the
    region's bounding cells `bounds` (rows lo, hi, cols lo, hi), grown by `half`."""
    rows, cols = cells.shape
    lo_r, lo_c = max(0, bounds[0] - half), max(0, bounds[2] - half)
    hi_r, hi_c = min(rows, bounds[1] + half + 1), min(cols, bounds[3] + half + 1)
    sub = cells[lo_r:hi_r, lo_c:hi_c]
    w = sub.astype(np.float64)
    z = np.where(sub, hm.top[lo_r:hi_r, lo_c:hi_c], 0.0).astype(np.float64)
    yy, xx = np.mgrid[0 : hi_r - lo_r, 0 : hi_c - lo_c].astype(np.float64) * hm.cell
    terms = (w, xx * w, yy * w, z, xx * xx * w, xx * yy * w, yy * yy * w, xx * z, yy * z, z * z)
    qr, qc = rr - lo_r, cc - lo_c
    r0, r1 = np.clip(qr - half, 0, hi_r - lo_r), np.clip(qr + half + 1, 0, hi_r - lo_r)
    c0, c1 = np.clip(qc - half, 0, hi_c - lo_c), np.clip(qc + half + 1, 0, hi_c - lo_c)
    sums = []
    for t in terms:
        s = cv2.integral(t, sdepth=cv2.CV_64F)
        sums.append(s[r1, c1] - s[r0, c1] - s[r1, c0] + s[r0, c0])
    n, sx, sy, sz, sxx, sxy, syy, sxz, syz, szz = sums
    n = np.maximum(n, 1.0)
    mx, my, mz = sx / n, sy / n, sz / n
    cxx, cxy, cyy = sxx / n - mx * mx, sxy / n - mx * my, syy / n - my * my
    cxz, cyz, czz = sxz / n - mx * mz, syz / n - my * mz, szz / n - mz * mz
    det = cxx * cyy - cxy * cxy
    ok = det > 1e-18
    det = np.where(ok, det, 1.0)
    gx = np.where(ok, (cyy * cxz - cxy * cyz) / det, 0.0)
    gy = np.where(ok, (cxx * cyz - cxy * cxz) / det, 0.0)
    resid = np.maximum(czz - gx * cxz - gy * cyz, 0.0)
    px, py = qc * hm.cell, qr * hm.cell
    height = mz + gx * (px - mx) + gy * (py - my)
    return height, np.stack([gx, gy], axis=1), np.sqrt(resid)


def _ring_offsets(inner: float, outer: float, cell: float) -> F64:
    """Sample offsets (P, 2) on circles from `inner` to `outer` radius, under a cell apart."""
    radii = np.linspace(inner, outer, max(2, int(np.ceil((outer - inner) / cell)) + 1))
    out = []
    for r in radii:
        angles = np.linspace(0.0, 2 * np.pi, max(8, int(np.ceil(2 * np.pi * r / cell))), endpoint=False)
        out.append(r * np.stack([np.cos(angles), np.sin(angles)], axis=1))
    return np.concatenate(out)


def _box_max(top: np.ndarray, half: tuple[float, float], cell: float) -> np.ndarray:
    """Highest cell under an axis-aligned box of half sizes (x, y) centred on each cell (the suction tool
    comes down at yaw 0, the palm's x along the tray's x)."""
    kx, ky = (max(1, int(np.ceil(h / cell))) for h in half)
    return np.asarray(
        cv2.dilate(np.ascontiguousarray(top, np.float32), np.ones((2 * ky + 1, 2 * kx + 1), np.uint8))
    )
