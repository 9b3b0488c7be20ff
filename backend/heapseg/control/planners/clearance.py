"""Free-space tests on a height map: oriented footprints sampled as points, distance to the nearest obstacle.

A footprint is tested by sampling it at under a cell's spacing and reading the height map (or a distance
map) at the samples, for many candidate footprints at once: arrays of shape (candidates, samples, 2).
Distances come from OpenCV's distance transform of an obstacle mask, one per plan, so the clearance of any
footprint is the least distance at its samples.
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.control.planners.heightmap import F32, F64, HeightMap, Mask
from heapseg.control.planners.plans import Polygon

SAMPLE_SPACING = 0.7
"""Footprint samples are at most this many cells apart, so no cell a footprint covers is skipped."""


def unit_axes(yaw_deg: F64 | float) -> tuple[F64, F64]:
    """(a, n): unit vectors along yaw and 90 degrees to its left, shape (..., 2)."""
    yaw = np.radians(np.asarray(yaw_deg, np.float64))
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c, s], axis=-1), np.stack([-s, c], axis=-1)


@lru_cache(maxsize=128)
def grid_offsets(lo_a: float, hi_a: float, lo_n: float, hi_n: float, spacing: float) -> F64:
    """Sample offsets (P, 2) covering the rectangle [lo_a, hi_a] x [lo_n, hi_n], edges included (read-only:
    one array per rectangle, shared)."""
    na = max(2, int(np.ceil((hi_a - lo_a) / spacing)) + 1)
    nn = max(2, int(np.ceil((hi_n - lo_n) / spacing)) + 1)
    a, n = np.meshgrid(np.linspace(lo_a, hi_a, na), np.linspace(lo_n, hi_n, nn))
    out = np.stack([a.ravel(), n.ravel()], axis=-1)
    out.setflags(write=False)
    return out


def disc_offsets(radius: float, spacing: float) -> F64:
    """Sample offsets (P, 2) covering a disc, its rim included."""
    k = max(1, int(np.ceil(radius / spacing)))
    g = np.linspace(-radius, radius, 2 * k + 1)
    a, n = np.meshgrid(g, g)
    inside = a * a + n * n <= radius * radius * (1 + 1e-9)
    rim = np.linspace(0, 2 * np.pi, max(8, int(np.ceil(2 * np.pi * radius / spacing))), endpoint=False)
    return np.concatenate(
        [np.stack([a[inside], n[inside]], -1), radius * np.stack([np.cos(rim), np.sin(rim)], -1)]
    )


def place(centres: F64, a_axes: F64, n_axes: F64, offsets: F64) -> F64:
    """Tray-frame points (K, P, 2) of offsets (P, 2) in (a, n) placed at K centres with K frames."""
    return (
        centres[:, None, :]
        + offsets[None, :, 0:1] * a_axes[:, None, :]
        + offsets[None, :, 1:2] * n_axes[:, None, :]
    )


def rectangle(
    centre: F64, a_axis: F64, n_axis: F64, lo_a: float, hi_a: float, lo_n: float, hi_n: float
) -> Polygon:
    """The corners of the rectangle [lo_a, hi_a] x [lo_n, hi_n] in the frame (centre, a, n)."""
    out = []
    for sa, sn in ((lo_a, lo_n), (hi_a, lo_n), (hi_a, hi_n), (lo_a, hi_n)):
        p = centre + sa * a_axis + sn * n_axis
        out.append((float(p[0]), float(p[1])))
    return tuple(out)


FAR = 1.0
"""Metres: the distance reported where no blocked cell is in sight."""


def distance_to(blocked: Mask, cell: float) -> F32:
    """Metres from each cell's centre to the nearest blocked cell's centre (0 on blocked cells; `FAR` when
    nothing is blocked)."""
    if not blocked.any():
        return np.full(blocked.shape, FAR, np.float32)
    free = np.ascontiguousarray(~blocked, dtype=np.uint8)
    dist = cv2.distanceTransform(free, cv2.DIST_L2, cv2.DIST_MASK_5)
    return np.minimum(np.asarray(dist, np.float32) * np.float32(cell), np.float32(FAR))


def lookup(hm: HeightMap, grid: NDArray[np.generic], points: F64) -> NDArray[np.generic]:
    """`grid` (a per-cell array the shape of the height map) at the cells holding `points` (..., 2)."""
    r, c = hm.index(points)
    return grid[r, c]


def footprint_clearance(hm: HeightMap, distance: F32, points: F64) -> F64:
    """Least distance to an obstacle over each footprint's samples: (K, P, 2) -> (K,)."""
    return np.asarray(lookup(hm, distance, points), np.float64).min(axis=-1)


def highest(hm: HeightMap, points: F64) -> F64:
    """Highest cell under each footprint's samples: (K, P, 2) -> (K,)."""
    return np.asarray(hm.heights_at(points), np.float64).max(axis=-1)


def coarse_free(
    hm: HeightMap, centres: F64, a_axes: F64, n_axes: F64, half: tuple[float, float], below: float
) -> Mask:
    """Per footprint (K,): whether nothing under the rectangle of half sizes `half` (along a, n) at each
    centre stands higher than `below`, on the coarse map (sampled a block apart, grown by half a block)."""
    b = hm.coarse.cell
    offsets = grid_offsets(-half[0] - b / 2, half[0] + b / 2, -half[1] - b / 2, half[1] + b / 2, b)
    heights = hm.coarse.heights_at(place(centres, a_axes, n_axes, offsets))
    return np.asarray(heights.max(axis=-1) <= below)


def convex_outline(points: F64) -> Polygon:
    """The convex hull of plan points (N, 2), as a polygon."""
    if len(points) == 0:
        return ()
    hull = cv2.convexHull(np.ascontiguousarray(points, dtype=np.float32)).reshape(-1, 2)
    return tuple((float(x), float(y)) for x, y in hull)
