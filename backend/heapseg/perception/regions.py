"""Segmentation: a range image's object pixels, cut along depth edges and creases, into connected regions.

A pixel belongs to some region when it is inside the workspace, has a return, is not the tray, is not a steep
side wall, and lies on neither a depth discontinuity nor a crease. What is left is labelled into 4-connected
components; tiny ones are noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.params import LookParams
from heapseg.perception.surface import F32, Mask, Surface

Labels = NDArray[np.int32]


@dataclass(frozen=True, eq=False)
class Segmentation:
    """The region pixels of a range image."""

    labels: Labels
    """(height, width) int32; 0 = no region, 1..count = region ids, in raster order of first pixel."""
    count: int
    edges: Mask
    """Pixels on a depth discontinuity or a crease, or on a steep wall (not regions, but not the tray)."""


_DIRECTIONS = ((0, 1), (1, 0), (1, 1), (1, -1))


def _line_kernel(dr: int, dc: int, taps: dict[int, float]) -> NDArray[np.float32]:
    """A 7x7 correlation kernel with weight taps[k] at offset k * (dr, dc) from the centre."""
    k = np.zeros((7, 7), np.float32)
    for off, wgt in taps.items():
        k[3 + off * dr, 3 + off * dc] = wgt
    return k


_STEP_TAPS = {-2: 0.25, 0: -1.25, 1: 1.25, 3: -0.25}
"""jump = z[p + d] - z[p] less the planar prediction ((z[p] - z[p - 2d]) + (z[p + 3d] - z[p + d])) / 4."""


@lru_cache(maxsize=16)
def _kernels(dr: int, dc: int) -> tuple[NDArray[np.float32], NDArray[np.uint8]]:
    """Along d: the step-residual kernel and the five-pixel line of the non-maximum suppression."""
    line = (_line_kernel(dr, dc, {k: 1.0 for k in range(-2, 3)}) > 0).astype(np.uint8)
    return _line_kernel(dr, dc, _STEP_TAPS), line


def step_residual(z: F32, dr: int, dc: int) -> F32:
    """|jump - planar prediction| for each pixel p and its neighbour p + d, d = (dr, dc), stored on p.

    jump = z[p + d] - z[p]; the prediction is the mean slope either side over two steps,
    ((z[p] - z[p - 2d]) + (z[p + 3d] - z[p + d])) / 4: a linear filter (OpenCV's filter2D).
    """
    taps, _ = _kernels(dr, dc)
    return np.abs(cv2.filter2D(z, cv2.CV_32F, taps, borderType=cv2.BORDER_REPLICATE))


def _shifted(mask: Mask, dr: int, dc: int) -> Mask:
    """out[p + d] = mask[p] (False where p + d falls outside)."""
    h, w = mask.shape
    out = np.zeros_like(mask)
    rs, rd = (slice(0, h - dr), slice(dr, h)) if dr >= 0 else (slice(-dr, h), slice(0, h + dr))
    cs, cd = (slice(0, w - dc), slice(dc, w)) if dc >= 0 else (slice(-dc, w), slice(0, w + dc))
    out[rd, cd] = mask[rs, cs]
    return out


def depth_edges(z_level: F32, z_tilted: F32, level: Mask, threshold: float) -> Mask:
    """Depth discontinuities that a local plane does not explain, along x, y and both diagonals.

    Across each pair of neighbours (p, p + d) the jump is compared with the slope either side, estimated over
    two pixels. On any plane, tilted or not, the residual is zero (and on any quadric too, so a tube's top is
    no edge); on a step of height h it is h. Where the surface is `level`, the residual comes from the
    bilateral-filtered heights, sharp and quiet enough for a 2 mm plate on a plate; elsewhere from the
    box-filtered ones, which keep tilted planes planar (steps there blur over the filter width and are caught
    when they are several millimetres, or by the normals). The pairs next to a step see a quarter of it in
    their slopes; keeping only the largest residual within two pairs along d (non-maximum suppression) leaves
    a line two pixels wide. The diagonals close the gaps that staircase edges and the corners of rotated
    plates leave in the axis-aligned tests.
    """
    out = np.zeros(z_level.shape, bool)
    t = np.float32(threshold)
    use_level = level.view(np.uint8)
    res, alt, local_max = (np.empty(z_level.shape, np.float32) for _ in range(3))
    for dr, dc in _DIRECTIONS:
        taps, line = _kernels(dr, dc)
        # Into kept buffers, and the level pixels by OpenCV's masked copy: fresh image-sized temporaries
        # and numpy's `where` cost more here than the filters.
        cv2.filter2D(z_tilted, cv2.CV_32F, taps, dst=res, borderType=cv2.BORDER_REPLICATE)
        cv2.filter2D(z_level, cv2.CV_32F, taps, dst=alt, borderType=cv2.BORDER_REPLICATE)
        cv2.copyTo(alt, use_level, res)
        np.abs(res, out=res)
        cv2.dilate(res, line, dst=local_max)
        peak = (res > t) & (res >= local_max)
        out |= peak | _shifted(peak, dr, dc)
    return out


def level_mask(surface: Surface, max_slope: float, scale: int) -> Mask:
    """Pixels with a nearly level surface somewhere within two pixels (so both sides of a step between level
    surfaces count as level, though the derivatives across the step itself are steep)."""
    g = np.maximum(np.abs(surface.grad_x), np.abs(surface.grad_y))
    k = np.ones((4 * scale + 1, 4 * scale + 1), np.uint8)
    return np.asarray(cv2.erode(g, k) <= np.float32(max_slope))


def crease_edges(normal: tuple[F32, F32, F32], usable: Mask, max_deg: float, step: int) -> Mask:
    """Pixels whose neighbours `step` pixels away on either side (along x or y) differ in normal by > max_deg.

    Only `usable` normals are compared: not steep ones or those on a depth edge, whose derivative stencils
    straddle the step (the step itself is an edge already).
    """
    c = np.float32(np.cos(np.radians(max_deg)))
    nx, ny, nz = normal
    h, w = nx.shape
    out = np.zeros((h, w), bool)
    s = step
    for a, b, mid, fits in (
        (np.s_[:, : w - 2 * s], np.s_[:, 2 * s :], np.s_[:, s : w - s], w > 2 * s),
        (np.s_[: h - 2 * s], np.s_[2 * s :], np.s_[s : h - s], h > 2 * s),
    ):
        if fits:
            dot = nx[a] * nx[b]
            dot += ny[a] * ny[b]
            dot += nz[a] * nz[b]
            crease = dot < c
            crease &= usable[a]
            crease &= usable[b]
            out[mid] |= crease
    return out


def segment(surface: Surface, params: LookParams) -> Segmentation:
    """Label the spatially connected surface regions of `surface`."""
    s = surface.scale
    objects = surface.inside & surface.valid & ~surface.tray
    steep = surface.nz < np.float32(np.cos(np.radians(params.steep_deg)))
    level = level_mask(surface, params.level_slope, s)
    steps = depth_edges(surface.z_level, surface.z_tilted, level, params.step_edge_m)
    crease = crease_edges(
        (surface.nx, surface.ny, surface.nz), objects & ~steep & ~steps, params.crease_deg, s
    )
    edges = objects & (steep | steps | crease)
    core = (objects & ~edges).astype(np.uint8)
    # Labels alone, then areas by bincount: OpenCV's statistics pass costs more than both together here.
    count, cc = cv2.connectedComponents(core, connectivity=4, ltype=cv2.CV_32S)
    labels: Labels = np.asarray(cc, np.int32)
    keep = np.bincount(labels.ravel(), minlength=count) >= params.min_region_px * s * s
    keep[0] = False
    kept = int(keep.sum())
    # Nothing too small: the labels are already 1..count - 1. Else renumber (np.take beats fancy indexing).
    if kept == count - 1:
        return Segmentation(labels, kept, edges)
    remap = np.zeros(count, np.int32)
    remap[keep] = np.arange(1, kept + 1, dtype=np.int32)
    relabelled = np.take(remap, labels)
    # The dropped components' pixels become edges (object pixels outside every core are edges already).
    return Segmentation(relabelled, kept, edges | ((labels > 0) & (relabelled == 0)))
