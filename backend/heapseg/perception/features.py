"""The measuring pass of the Look: every region's features (X Y Z, O A T, L W H, C) and its generic shape.

Measurements come from pixel samples of each region, all regions at once (`fits`); H from the steps across
its borders (`support`); the shape from the numbered rules (`shape_rules`), fed with the evidence of the
whole surface each region is a fragment of (`surface_groups`).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.borders import Steps
from heapseg.perception.fits import fit_all
from heapseg.perception.params import LookParams
from heapseg.perception.region import Region
from heapseg.perception.regions import Labels
from heapseg.perception.shape_rules import Evidence, classify, end_caps, is_barrel
from heapseg.perception.support import support_heights
from heapseg.perception.surface import Surface

__all__ = ["Region", "measure_regions", "surface_groups"]


def _yaw(angle_deg: float, w: float, h: float) -> float:
    """Direction of the long side of an OpenCV rotated rectangle, in (-90, 90]."""
    yaw = angle_deg if w >= h else angle_deg + 90.0
    yaw = (yaw + 90.0) % 180.0 - 90.0
    return 90.0 if yaw == -90.0 else yaw


def surface_groups(
    ids: list[int],
    centroid: NDArray[np.float64],
    normal: NDArray[np.float64],
    steps: Steps,
    params: LookParams,
) -> NDArray[np.intp]:
    """Group index per region (in `ids` order): fragments of one planar surface split by an occluder.

    An object lying across a plate cuts the plate's visible surface into several regions. Two regions are
    taken as one surface when some region lies on top of both (it is the occluder) and they are coplanar:
    normals within `coplanar_deg` and each centroid within `coplanar_m` of the other's plane. Side-by-side
    boxes of equal height under one plate would pass too; their union is still measured, so that is a
    (rare) way to call two box tops a flat.
    """
    n = len(ids)
    parent = list(range(n))
    index = {rid: k for k, rid in enumerate(ids)}

    def find(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = parent[k]
        return k

    under: dict[int, list[int]] = {}
    for up, low in zip(steps.upper.tolist(), steps.lower.tolist(), strict=True):
        if up in index and low in index:
            under.setdefault(up, []).append(index[low])
    pairs = [(a, b) for lows in under.values() for i, a in enumerate(lows) for b in lows[i + 1 :]]
    if pairs:
        a, b = np.array(pairs).T
        na, nb, d = normal[a], normal[b], centroid[b] - centroid[a]
        ok = (
            ((na * nb).sum(axis=1) >= np.cos(np.radians(params.coplanar_deg)))
            & (np.abs((na * d).sum(axis=1)) <= params.coplanar_m)
            & (np.abs((nb * d).sum(axis=1)) <= params.coplanar_m)
        )
        for i, j in zip(a[ok].tolist(), b[ok].tolist(), strict=True):
            parent[find(i)] = find(j)
    return np.array([find(k) for k in range(n)], dtype=np.intp)


_CENTROID_POINTS = 400
"""Target lattice points per region for the centroid (the stride is 1 to 3 whatever the size)."""


def _boundary(labels: Labels) -> NDArray[np.bool_]:
    """Region pixels with a 4-neighbour outside their region: enough for the minimum-area rectangle."""
    b = np.zeros(labels.shape, bool)
    b[:, 1:] |= labels[:, 1:] != labels[:, :-1]
    b[:, :-1] |= labels[:, :-1] != labels[:, 1:]
    b[1:] |= labels[1:] != labels[:-1]
    b[:-1] |= labels[:-1] != labels[1:]
    b[0], b[-1], b[:, 0], b[:, -1] = True, True, True, True
    return b & (labels > 0)


@lru_cache(maxsize=64)
def _lattice_mask(shape: tuple[int, int], stride: int) -> NDArray[np.bool_]:
    """Pixels whose row and column are both multiples of `stride`."""
    m = np.zeros(shape, bool)
    m[::stride, ::stride] = True
    return m


def _lattice(labels: Labels, stride: NDArray[np.intp]) -> NDArray[np.bool_]:
    """Each region's pixels on its own square lattice (stride[label]; 0 = not measured)."""
    per_pixel = np.take(stride, labels)
    out = np.zeros(labels.shape, bool)
    for k in np.unique(stride[stride > 0]).tolist():
        out |= (per_pixel == k) & _lattice_mask(labels.shape, k)
    return out


def _group(labels: Labels, mask: NDArray[np.bool_], count: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Flat indices of the `mask` pixels grouped by label 0..count (a stable radix sort), and the count per
    label."""
    idx = np.flatnonzero(mask.ravel())
    lab = np.take(labels.ravel(), idx)
    key = lab.astype(np.uint8 if count < 256 else np.uint16)
    return np.take(idx, np.argsort(key, kind="stable")), np.bincount(lab, minlength=count + 1)


def measure_regions(
    surface: Surface,
    labels: Labels,
    count: int,
    steps: Steps,
    surface_z: float,
    params: LookParams,
    flush: tuple[NDArray[np.int64], NDArray[np.int64]] | None = None,
) -> tuple[Region, ...]:
    """Measure every region 1..count of `labels` and give it its shape (`shape_rules.SHAPE_RULES`).

    H comes from `steps` (the steps down across borders, `support.support_heights`); `flush` are the pairs
    of regions meeting at a crease (`BorderEvidence.flush`), where a tube's end face meets its barrel.
    Pixel counts use every pixel; centroids and plane fits a square lattice of each region (stride 1 to 3);
    quadric fits at most about `params.max_fit_points` of those; the rectangle the boundary pixels.
    """
    flat = labels.ravel()
    sizes = np.bincount(flat, minlength=count + 1)[: count + 1]
    ids = np.flatnonzero(sizes[1:] >= 3) + 1
    if len(ids) == 0:
        return ()
    counts = sizes[ids]
    stride = np.zeros(count + 1, np.intp)
    stride[ids] = np.clip(np.floor(np.sqrt(counts / _CENTROID_POINTS)), 1, 3).astype(np.intp)
    sub, sub_sizes = _group(labels, _lattice(labels, stride), count)
    sub_counts = sub_sizes[ids]
    pts = np.array([np.take(c.ravel(), sub) for c in (surface.x, surface.y, surface.z)], np.float64)  # (3, m)
    sub_starts = np.concatenate(([0], np.cumsum(sub_counts)))
    # A lattice of stride s shifts the mean by at most (s - 1) / 2 pixels (1 pixel, 2 mm, at s = 3).
    centroid = (np.add.reduceat(pts, sub_starts[:-1], axis=1) / sub_counts).T
    # Footprint of a pixel at the region's height: shrinks linearly towards the camera.
    pix = (
        np.maximum(surface.z_camera - centroid[:, 2], 0.0)
        * surface.gsd
        / max(surface.z_camera - surface_z, 1e-9)
    )
    # The disc holding `normal_fit_points` lattice points.
    s2 = stride[ids].astype(np.float64) ** 2
    near_r2 = params.normal_fit_points * s2 * pix**2 / np.pi
    fits = fit_all(pts, sub_counts, centroid, near_r2, params.max_fit_points)
    border, bsizes = _group(labels, _boundary(labels), count)
    bstarts = np.concatenate(([0], np.cumsum(bsizes)))
    w = labels.shape[1]
    br, bc = np.divmod(border, w)
    bx, by = surface.x.ravel()[border], surface.y.ravel()[border]
    first = bstarts[ids]  # every measured region has boundary pixels
    r0, r1 = np.minimum.reduceat(br, first), np.maximum.reduceat(br, first)
    c0, c1 = np.minimum.reduceat(bc, first), np.maximum.reduceat(bc, first)
    sub_r, sub_c = np.divmod(sub, w)
    mean_r = np.add.reduceat(sub_r, sub_starts[:-1]) / sub_counts
    mean_c = np.add.reduceat(sub_c, sub_starts[:-1]) / sub_counts
    # The 5th and 95th percentiles of height per region (a partial sort of each region's lattice points).
    z_all = pts[2]
    low_rank = (0.05 * (sub_counts - 1)).astype(np.intp).tolist()
    top_rank = (0.95 * (sub_counts - 1)).astype(np.intp).tolist()
    low_top = np.array(
        [
            np.partition(z_all[a:b], (lo, hi))[[lo, hi]]
            for a, b, lo, hi in zip(
                sub_starts[:-1].tolist(), sub_starts[1:].tolist(), low_rank, top_rank, strict=True
            )
        ]
    )
    bottom, top = low_top[:, 0], low_top[:, 1]
    bxy = np.stack([bx, by], axis=1)
    creased = frozenset(np.concatenate(flush).tolist()) if flush is not None else frozenset()
    support = support_heights(ids, fits, steps, params, params.tray_thin_min_px * surface.scale, creased)
    rects = [cv2.minAreaRect(bxy[bstarts[rid] : bstarts[rid + 1]]) for rid in ids.tolist()]
    heights = [min(support.get(rid, np.inf), float(top[k]) - surface_z) for k, rid in enumerate(ids.tolist())]
    group = surface_groups(ids.tolist(), centroid, fits.normal, steps, params)
    index = set(ids.tolist())
    # Regions with an On-Top-Of relation to another region, either way: part of a heap.
    in_heap = {
        r
        for up, low in zip(steps.upper.tolist(), steps.lower.tolist(), strict=True)
        if up in index and low in index
        for r in (up, low)
    }
    groups = _surface_extents(
        group,
        rects,
        pix,
        heights,
        [rid in in_heap for rid in ids.tolist()],
        bottom - surface_z,
        bxy,
        bstarts,
        ids,
    )
    lengths = [float(max(rw, rh) + pix[k]) for k, (_, (rw, rh), _) in enumerate(rects)]
    widths = [min(rw, rh) + pix[k] for k, (_, (rw, rh), _) in enumerate(rects)]
    barrels = [is_barrel(float(fits.curvature[k]), widths[k], params) for k in range(len(rects))]
    caps = set()
    if flush is not None:
        caps = end_caps(
            ids.tolist(), barrels, lengths, [float(w) for w in widths], fits.curvature, flush, params
        )
    out = []
    for k, (rid, (_, (rw, rh), ang)) in enumerate(zip(ids.tolist(), rects, strict=True)):
        whole = groups[int(group[k])]
        evidence = Evidence(
            curvature=float(fits.curvature[k]),
            width=widths[k],
            surface_length=whole.length,
            surface_width=whole.width,
            surface_height=whole.height,
            surface_low=whole.low,
            in_heap=whole.in_heap,
            cos_tilt=float(fits.normal[k, 2]),
            end_cap=k in caps,
        )
        cen, nor = centroid[k].tolist(), fits.normal[k].tolist()
        out.append(
            Region(
                id=rid,
                shape=classify(evidence, params),
                centroid=(cen[0], cen[1], cen[2]),
                normal=(nor[0], nor[1], nor[2]),
                size=(lengths[k], float(widths[k]), float(heights[k])),
                yaw_deg=_yaw(float(ang), float(rw), float(rh)),
                curvature=float(fits.curvature[k]),
                pixels=int(counts[k]),
                top_z=float(top[k]),
                bbox=(int(c0[k]), int(r0[k]), int(c1[k] - c0[k]) + 1, int(r1[k] - r0[k]) + 1),
                image_centroid=(float(mean_c[k]), float(mean_r[k])),
            )
        )
    return tuple(out)


class _Surface(NamedTuple):
    """Shape evidence of a whole surface (one or more coplanar fragments)."""

    length: float
    width: float
    height: float
    """The thinnest step down of its fragments."""
    in_heap: bool
    low: float
    """Its lowest part (5th percentile) above the tray."""


def _surface_extents(
    group: NDArray[np.intp],
    rects: list[Any],
    pix: NDArray[np.float64],
    heights: list[float],
    in_heap: list[bool],
    lowest: NDArray[np.float64],
    bxy: NDArray[Any],
    bstarts: NDArray[np.intp],
    ids: NDArray[np.intp],
) -> dict[int, _Surface]:
    """Per surface group: its extent (the rectangle of all its fragments' boundaries), thinnest step, whether
    any fragment is in a heap, and its lowest part."""
    members_of: dict[int, list[int]] = {}
    for k, gk in enumerate(group.tolist()):
        members_of.setdefault(gk, []).append(k)
    out: dict[int, _Surface] = {}
    for gk, members in members_of.items():
        if len(members) == 1:
            k = members[0]
            _, (rw, rh), _ = rects[k]
            out[gk] = _Surface(
                max(rw, rh) + pix[k], min(rw, rh) + pix[k], heights[k], in_heap[k], float(lowest[k])
            )
            continue
        pts_g = np.concatenate([bxy[bstarts[ids[k]] : bstarts[ids[k] + 1]] for k in members])
        _, (rw, rh), _ = cv2.minAreaRect(pts_g)
        p = float(pix[members].mean())
        out[gk] = _Surface(
            max(rw, rh) + p,
            min(rw, rh) + p,
            min(heights[k] for k in members),
            any(in_heap[k] for k in members),
            float(lowest[members].min()),
        )
    return out
