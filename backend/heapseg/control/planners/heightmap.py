"""The range image as a height map on a regular grid of the tray frame: what stands where, seen or hidden.

Each cell holds the top of what may occupy it: the highest surface the sensor saw there, or, where it saw
nothing (the shadow behind an object, away from the camera), the lowest ray it saw pass over the cell. A ray
that passes an object's edge and lands beyond it bounds what is hidden below it; between two neighbouring
pixels that land far apart in plan, the segment joining their two points is that bound (the triangulated
range surface), so the segments are rasterised like the points. A footprint whose cells all lie below a
height is known to be free down to it. Cells outside the workspace keep what the sensor saw there (the wall
tops, the floor beyond); `inside` marks the tray's interior, which fingers, cups, blades and pushed objects
must not leave (a palm high above may pass over a wall).

Built once per Look (about 100 k samples scattered with `np.maximum.at`); the planners then only index it.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.image import CameraModel, RangeImage, Workspace

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]
I32 = NDArray[np.int32]
Mask = NDArray[np.bool_]

NO_PIXEL = -1
"""`HeightMap.labels` of a cell no pixel fell into (its height is a ray bound, or its neighbours')."""
MAX_SEGMENT_SAMPLES = 32
"""At most this many samples along one segment between neighbouring pixels (a shadow of up to about 8 cm)."""
HIDDEN_TOLERANCE = 0.002
"""A cell is hidden when its bound stands this much above what its pixels saw (noise is 0.3 mm)."""
POOL = 4
"""Cells per side of a `CoarseMap` block."""
FILL_ITERATIONS = 3
"""Cells still empty after the segments (dropouts) take the highest of their neighbours, this many rings deep;
beyond that they count as unseen and occupied."""


@dataclass(frozen=True, eq=False)
class CoarseMap:
    """The height map's maxima over blocks of `POOL` x `POOL` cells (about a centimetre): a footprint tested
    on it at a block's spacing, grown by half a block, misses nothing. For the hand's parts high above the
    tool's tip, where a centimetre of caution costs nothing."""

    top: F32
    x0: float
    y0: float
    """Lower corner of block (0, 0)."""
    cell: float

    def heights_at(self, xy: F64) -> F32:
        rows, cols = self.top.shape
        inv = 1.0 / self.cell
        c = np.clip(((xy[..., 0] - self.x0) * inv).astype(np.intp), 0, cols - 1)
        r = np.clip(((xy[..., 1] - self.y0) * inv).astype(np.intp), 0, rows - 1)
        return self.top[r, c]


@dataclass(frozen=True, eq=False)
class HeightMap:
    """Heights on a grid of the tray frame: row i is y = y0 + i * cell, column j is x = x0 + j * cell."""

    top: F32
    """(rows, cols) metres: the top of what occupies or may occupy each cell (+inf: unseen, no ray bound)."""
    labels: I32
    """(rows, cols) Look region id of the highest pixel in each cell: 0 none (the tray, unsegmented pixels),
    -1 no pixel at all."""
    x0: float
    y0: float
    cell: float
    """Cell size, metres."""
    gsd: float
    """The range image's ground sample distance (metres per pixel on the tray)."""
    workspace: Workspace
    inside: Mask
    """(rows, cols) cell centre within the workspace (the tray's interior)."""
    wall_distance: F32
    """(rows, cols) metres from each cell's centre to the nearest cell outside the workspace."""
    hidden: Mask
    """(rows, cols) the cell's top is a bound, not a surface seen: higher than every pixel in it (a ray over a
    shadow, a filled dropout)."""
    coarse: CoarseMap
    """The whole map's block maxima (a window shares its map's)."""

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.top.shape
        return rows, cols

    def index(self, xy: F64) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """(rows, cols) of the cells holding tray-frame points `xy` (..., 2), clipped to the grid (whose
        border lies outside the workspace, so a point off the grid reads as outside)."""
        rows, cols = self.shape
        inv, half = 1.0 / self.cell, 0.5 * self.cell
        # Truncation is the floor for the points on the grid; those below it clip to 0 either way.
        c = ((xy[..., 0] - (self.x0 - half)) * inv).astype(np.intp)
        r = ((xy[..., 1] - (self.y0 - half)) * inv).astype(np.intp)
        return np.clip(r, 0, rows - 1), np.clip(c, 0, cols - 1)

    def heights_at(self, xy: F64) -> F32:
        r, c = self.index(xy)
        return self.top[r, c]

    def inside_at(self, xy: F64) -> Mask:
        """Whether points `xy` (..., 2) lie within the workspace (analytically, not by cell)."""
        ws = self.workspace
        x, y = xy[..., 0], xy[..., 1]
        return np.asarray((x >= ws.x_min) & (x <= ws.x_max) & (y >= ws.y_min) & (y <= ws.y_max))

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding the plan point (x, y), clipped to the grid (no arrays)."""
        rows, cols = self.shape
        r = min(max(round((y - self.y0) / self.cell), 0), rows - 1)
        return r, min(max(round((x - self.x0) / self.cell), 0), cols - 1)

    def window(self, lo: F64, hi: F64, pad: float) -> HeightMap:
        """The part of the map covering the plan box [lo, hi] (x, y) plus `pad` (views, not copies). Points
        beyond it read its border cells: `pad` must exceed how far a footprint reaches out of the box."""
        r0, c0 = self.cell_of(float(lo[0]) - pad, float(lo[1]) - pad)
        r1, c1 = self.cell_of(float(hi[0]) + pad, float(hi[1]) + pad)
        r1, c1 = r1 + 1, c1 + 1
        return HeightMap(
            self.top[r0:r1, c0:c1],
            self.labels[r0:r1, c0:c1],
            self.x0 + c0 * self.cell,
            self.y0 + r0 * self.cell,
            self.cell,
            self.gsd,
            self.workspace,
            self.inside[r0:r1, c0:c1],
            self.wall_distance[r0:r1, c0:c1],
            self.hidden[r0:r1, c0:c1],
            self.coarse,
        )

    def centres(self, rows: NDArray[np.intp], cols: NDArray[np.intp]) -> F64:
        """Tray-frame (x, y) of cell centres, shape (..., 2)."""
        return np.stack([self.x0 + cols * self.cell, self.y0 + rows * self.cell], axis=-1).astype(np.float64)


@lru_cache(maxsize=8)
def _rays(camera: CameraModel) -> tuple[F32, F32, F32]:
    """Tray-frame offset per metre of depth, per pixel: p = position + depth * ray."""
    u, v = np.meshgrid(np.arange(camera.width, dtype=np.float64), np.arange(camera.height, dtype=np.float64))
    cam = np.stack([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, np.ones_like(u)], axis=-1)
    world = cam @ camera.rotation_matrix.T
    return tuple(np.ascontiguousarray(world[..., i], dtype=np.float32) for i in range(3))  # type: ignore[return-value]


def ground_sample_distance(camera: CameraModel, surface_z: float = 0.0) -> float:
    """Metres per pixel on the tray plane below the camera (its focal length at the camera's height)."""
    return float((camera.position[2] - surface_z) / max(camera.fx, camera.fy))


def tray_points(image: RangeImage) -> tuple[F32, F32, F32, Mask]:
    """Per-pixel tray-frame x, y, z (float32, shape (height, width)) and the pixels with a return."""
    rx, ry, rz = _rays(image.camera)
    depth = np.asarray(image.depth, dtype=np.float32)
    px, py, pz = (np.float32(c) for c in image.camera.position)
    return px + depth * rx, py + depth * ry, pz + depth * rz, depth > 0


def _segment_samples(x: F32, y: F32, z: F32, valid: Mask, cell: float) -> tuple[F32, F32, F32]:
    """Points along the segments between 4-neighbouring valid pixels more than a cell apart in plan."""
    xs: list[F32] = []
    ys: list[F32] = []
    zs: list[F32] = []
    for a, b in (
        ((slice(None), slice(None, -1)), (slice(None), slice(1, None))),
        ((slice(None, -1), slice(None)), (slice(1, None), slice(None))),
    ):
        both = valid[a] & valid[b]
        dx, dy = x[b] - x[a], y[b] - y[a]
        gap = np.hypot(dx, dy)
        pick = np.flatnonzero((both & (gap > cell)).ravel())
        if len(pick) == 0:
            continue
        steps = np.minimum(np.ceil(gap.ravel()[pick] / cell), MAX_SEGMENT_SAMPLES).astype(np.intp)
        owner = np.repeat(np.arange(len(pick)), steps)
        starts = np.concatenate(([0], np.cumsum(steps)[:-1]))
        t = ((np.arange(len(owner)) - starts[owner] + 0.5) / steps[owner]).astype(np.float32)
        k = pick[owner]
        for out, c in ((xs, x), (ys, y), (zs, z)):
            ca, cb = c[a].ravel()[k], c[b].ravel()[k]
            out.append(ca + t * (cb - ca))
    if not xs:
        empty = np.zeros(0, np.float32)
        return empty, empty, empty
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(zs)


def build_height_map(
    image: RangeImage,
    labels: I32 | None = None,
    cell: float | None = None,
    pad: float = 0.02,
    points: tuple[F32, F32, F32, Mask] | None = None,
) -> HeightMap:
    """The height map of `image` (region ids from `labels`, the Look's, when given).

    `cell` defaults to 1.2 ground sample distances (at least 2 mm), so every cell of the tray floor holds
    at least one pixel; the grid covers the workspace plus `pad` on every side (the walls' band). `points`:
    `tray_points(image)`, when made already.
    """
    ws = image.workspace
    gsd = ground_sample_distance(image.camera, ws.surface_z)
    size = float(cell) if cell is not None else max(1.2 * gsd, 0.002)
    x0, y0 = ws.x_min - pad, ws.y_min - pad
    cols = int(np.ceil((ws.x_max + pad - x0) / size)) + 1
    rows = int(np.ceil((ws.y_max + pad - y0) / size)) + 1
    x, y, z, valid = points if points is not None else tray_points(image)

    def flat_index(px: F32, py: F32) -> NDArray[np.intp]:
        c = np.rint((px - x0) / size).astype(np.intp)
        r = np.rint((py - y0) / size).astype(np.intp)
        keep = (c >= 0) & (c < cols) & (r >= 0) & (r < rows)
        return np.where(keep, r * cols + c, -1)

    seen = np.full(rows * cols, -np.inf, np.float32)
    vx, vy, vz = x[valid], y[valid], z[valid]
    pixel_idx = flat_index(vx, vy)
    keep = pixel_idx >= 0
    np.maximum.at(seen, pixel_idx[keep], vz[keep])
    top = seen.copy()
    sx, sy, sz = _segment_samples(x, y, z, valid, size)
    seg_idx = flat_index(sx, sy)
    keep = seg_idx >= 0
    np.maximum.at(top, seg_idx[keep], sz[keep])
    grid_labels = np.full(rows * cols, NO_PIXEL, np.int32)
    if labels is not None:
        on_grid = pixel_idx >= 0
        winner = on_grid & (vz >= top[np.maximum(pixel_idx, 0)])
        grid_labels[pixel_idx[on_grid]] = 0
        grid_labels[pixel_idx[winner]] = np.asarray(labels, np.int32)[valid][winner]
    top2 = top.reshape(rows, cols)
    _fill_holes(top2)
    hidden = top2 > seen.reshape(rows, cols) + np.float32(HIDDEN_TOLERANCE)
    inside, walls = _interior(ws, float(x0), float(y0), size, rows, cols)
    coarse = _pool(top2, float(x0), float(y0), size)
    return HeightMap(
        top2,
        grid_labels.reshape(rows, cols),
        float(x0),
        float(y0),
        size,
        gsd,
        ws,
        inside,
        walls,
        hidden,
        coarse,
    )


@lru_cache(maxsize=8)
def _interior(ws: Workspace, x0: float, y0: float, size: float, rows: int, cols: int) -> tuple[Mask, F32]:
    """The grid's cells inside the workspace, and each cell's distance to the nearest outside (metres): the
    same for every Look of one cell (read-only)."""
    cx = x0 + np.arange(cols) * size
    cy = y0 + np.arange(rows) * size
    inside = ((cx >= ws.x_min) & (cx <= ws.x_max))[None, :] & ((cy >= ws.y_min) & (cy <= ws.y_max))[:, None]
    walls = cv2.distanceTransform(inside.view(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_5) * np.float32(size)
    for a in (inside, walls):
        a.setflags(write=False)
    return inside, walls


def _pool(top: F32, x0: float, y0: float, cell: float) -> CoarseMap:
    rows, cols = top.shape
    padded = np.full((-(-rows // POOL) * POOL, -(-cols // POOL) * POOL), -np.inf, np.float32)
    padded[:rows, :cols] = top
    blocks = padded.reshape(padded.shape[0] // POOL, POOL, padded.shape[1] // POOL, POOL).max(axis=(1, 3))
    return CoarseMap(blocks, x0 - cell / 2, y0 - cell / 2, POOL * cell)


def _fill_holes(top: F32) -> None:
    """Cells no sample fell into take the highest of their 8 neighbours (a few rings deep), else +inf."""
    for _ in range(FILL_ITERATIONS):
        empty = top == -np.inf
        if not empty.any():
            return
        grown = cv2.dilate(
            top, np.ones((3, 3), np.uint8), borderType=cv2.BORDER_CONSTANT, borderValue=-np.inf
        )
        top[empty] = grown[empty]
    top[top == -np.inf] = np.inf
