"""Per-region measurements (the paper's X Y Z, O A T, L W H, C) and the generic shape class.

A region is a visible surface, not an object: its size is the smallest box bounding what is seen, and its
height H is how far it stands above what it borders below (a thin step counting only where the region could
lie on that surface). A plate that hides a smaller box with only the tray around it therefore measures as
a tall box, the deliberate failure of vision the paper names. Within a heap, a region too large in plan
for any parcel face is a flat however high it stands, and coplanar fragments of one plate cut apart by an
object across it share the plate's extent and thinnest step. A plate propped up on the heap is a flat where
its low edge meets the tray within a plate's thickness, however high the rest of it stands. A tube shows
two kinds of surface: its barrel (curved: C is about 1 / r, and the barrel is no wider than its diameter)
and, when it lies tilted, a planar end face meeting the barrel at a crease, no longer than the diameter:
that disc is a tube too.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import lru_cache
from typing import NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.borders import Steps
from heapseg.perception.params import LookParams
from heapseg.perception.regions import Labels
from heapseg.perception.surface import Surface

Vec3 = tuple[float, float, float]


class Shape(StrEnum):
    """The paper's generic shapes."""

    FLAT = "flat"
    BOX = "box"
    TUBE = "tube"


@dataclass(frozen=True)
class Region:
    """One visible, spatially connected surface region and its measurements (tray frame, metres)."""

    id: int
    shape: Shape
    centroid: Vec3
    """Centre of gravity of the region's points."""
    normal: Vec3
    """Unit normal of the plane fitted to the points nearest the centroid, pointing up."""
    size: Vec3
    """(L, W, H): L >= W from the minimum-area rectangle of the points in plan; H above its support."""
    yaw_deg: float
    """Direction of L in the tray plane, degrees from +x, in (-90, 90]."""
    curvature: float
    """Maximum principal curvature (1/m) of a quadric fit: about 1/r on a tube, 0 on planes."""
    pixels: int
    top_z: float
    """Height of the region's highest part (95th percentile), metres."""
    bbox: tuple[int, int, int, int]
    """Image bounding box (x, y, width, height), pixels."""
    image_centroid: tuple[float, float]
    """Mean pixel (u, v), for drawing."""


class _Fits(NamedTuple):
    """Per-region least-squares fits, all regions at once (arrays indexed by region order)."""

    centroid: NDArray[np.float64]  # (n, 3)
    normal: NDArray[np.float64]  # (n, 3)
    curvature: NDArray[np.float64]  # (n,)


_UPPER6 = np.triu_indices(6)


def _fit_all(
    pts: NDArray[np.float64],
    counts: NDArray[np.intp],
    centroid: NDArray[np.float64],
    near_r2: NDArray[np.float64],
    max_points: int,
) -> _Fits:
    """Plane normals near the centroid and quadric curvatures of all regions at once, with no Python loop.

    `pts` are grouped by region (`counts` each, all > 0). The normal is the smallest-eigenvalue eigenvector of
    the covariance of the points within sqrt(near_r2) of the centroid in plan (of all points where fewer than
    6 are that close, e.g. a bent region whose centroid lies outside it). The curvature is that of the quadric
    z = a x^2 + b xy + c y^2 + d x + e y + f fitted to every k-th point (at most about `max_points`): with
    gradient p = (d, e) and Hessian K = [[2a, b], [b, 2c]] the principal curvatures are the eigenvalues of
    I^-1 II, with I = 1 + p p^T and II = K / sqrt(1 + |p|^2) (the surface taken as a graph over the tray).
    """
    n = len(counts)
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    rep = np.repeat(np.arange(n), counts)
    q = pts - centroid[rep]
    d2 = q[:, 0] ** 2 + q[:, 1] ** 2
    near = d2 <= near_r2[rep]
    few = np.bincount(rep[near], minlength=n) < 6
    k = np.maximum(1, counts // max_points)
    fit = ((np.arange(len(rep)) - starts[rep]) % k[rep]) == 0
    near |= few[rep] & fit

    # Every region keeps at least its first point in `fit`, hence in `near`: no group below is empty, so
    # np.add.reduceat over each group's contiguous run is its sum.
    qn = q[near]
    near_starts = np.r_[0, np.cumsum(np.bincount(rep[near], minlength=n))[:-1]]
    w = np.diff(np.r_[near_starts, len(qn)]).astype(np.float64)
    mean = np.add.reduceat(qn, near_starts, axis=0) / w[:, None]
    second = np.add.reduceat((qn[:, :, None] * qn[:, None, :]).reshape(-1, 9), near_starts, axis=0)
    cov = second.reshape(n, 3, 3) / w[:, None, None] - mean[:, :, None] * mean[:, None, :]
    _, vecs = np.linalg.eigh(cov)
    normal = vecs[:, :, 0]
    normal = normal * np.where(normal[:, 2:3] < 0, -1.0, 1.0)

    g = rep[fit]
    fit_starts = np.r_[0, np.cumsum(np.bincount(g, minlength=n))[:-1]]
    cnt = np.diff(np.r_[fit_starts, len(g)]).astype(np.float64)
    # Per-region scale (about the region's radius) keeps the 6x6 normal equations well conditioned.
    sc = np.sqrt(np.add.reduceat(d2[fit], fit_starts) / cnt) + 1e-9
    x, y, z = (q[fit] / sc[g][:, None]).T
    design = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], axis=1)  # (m, 6)
    # Only the 21 products of the upper triangle (the matrix is symmetric, and d_i d_j == d_j d_i exactly).
    iu, ju = _UPPER6
    upper = np.add.reduceat(design[:, iu] * design[:, ju], fit_starts, axis=0)
    ata = np.empty((n, 6, 6))
    ata[:, iu, ju] = upper
    ata[:, ju, iu] = upper
    atb = np.add.reduceat(design * z[:, None], fit_starts, axis=0)
    ata += np.eye(6) * (1e-9 * np.trace(ata, axis1=1, axis2=2) + 1e-12)[:, None, None]
    coef = np.linalg.solve(ata, atb[..., None])[..., 0]
    # Back to metres: z/sc = A (x/sc)^2 + ... gives a = A / sc, the gradient unchanged.
    a, b, c = coef[:, 0] / sc, coef[:, 1] / sc, coef[:, 2] / sc
    p = coef[:, 3:5]
    first = np.eye(2) + p[:, :, None] * p[:, None, :]
    hess = np.stack([np.stack([2 * a, b], -1), np.stack([b, 2 * c], -1)], axis=1)
    second = hess / np.sqrt(1.0 + (p * p).sum(-1))[:, None, None]
    kappa = np.linalg.eigvals(np.linalg.solve(first, second))
    curvature = np.where(cnt >= 12, np.abs(kappa).max(axis=1), 0.0)
    return _Fits(centroid, normal, np.real(curvature))


def _yaw(angle_deg: float, w: float, h: float) -> float:
    """Direction of the long side of an OpenCV rotated rectangle, in (-90, 90]."""
    yaw = angle_deg if w >= h else angle_deg + 90.0
    yaw = (yaw + 90.0) % 180.0 - 90.0
    return 90.0 if yaw == -90.0 else yaw


def classify(
    curvature: float,
    width: float,
    height: float,
    params: LookParams,
    length: float = 0.0,
    in_heap: bool = False,
) -> Shape:
    """The paper's generic shape from C, L, W and H.

    Tube when strongly curved for its width (see `LookParams.tube_min_width_m`: the noise of a fitted
    curvature grows as 1 / W^2) and no wider than the barrel it would be (`tube_max_width_diameters`);
    otherwise flat when thin (H under `flat_max_height_m`); else box, unless
    the region is larger in plan than any parcel face and is `in_heap`, on top of or under some other
    visible region: a plate lying high on the heap measures a tall H (the step down to whatever is beside
    or under it), but no box top is that big. A region with only the tray around it is the top of one
    object standing on the tray, as far as vision can tell, and that object is a box as big as the region:
    the paper's flat totally hiding a smaller box, which vision alone gets wrong (and must, for the contact
    sensors to have something to correct). `length` and `width` may be those of the whole surface a region
    is a fragment of.
    """
    if width >= params.tube_min_fit_width_m:
        needed = max(
            params.tube_min_curvature, params.tube_noise_curvature * (params.tube_min_width_m / width) ** 2
        )
        if curvature >= needed and width * curvature <= 2.0 * params.tube_max_width_diameters:
            return Shape.TUBE
    if height < params.flat_max_height_m:
        return Shape.FLAT
    if in_heap and (length > params.box_max_length_m or width > params.box_max_width_m):
        return Shape.FLAT
    return Shape.BOX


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
    parent = np.arange(n)
    index = {rid: k for k, rid in enumerate(ids)}

    def find(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = int(parent[k])
        return k

    under: dict[int, list[int]] = {}
    for up, low in zip(steps.upper.tolist(), steps.lower.tolist(), strict=True):
        if up in index and low in index:
            under.setdefault(up, []).append(index[low])
    cos_max = np.cos(np.radians(params.coplanar_deg))
    for lows in under.values():
        for i, a in enumerate(lows):
            for b in lows[i + 1 :]:
                if find(a) == find(b) or float(normal[a] @ normal[b]) < cos_max:
                    continue
                d = centroid[b] - centroid[a]
                if (
                    abs(float(normal[a] @ d)) <= params.coplanar_m
                    and abs(float(normal[b] @ d)) <= params.coplanar_m
                ):
                    parent[find(a)] = find(b)
    return np.array([find(k) for k in range(n)], dtype=np.intp)


REST_MAX_CURVATURE = 12.0
"""A surface more curved than this (1/m, a radius under about 8 cm) is no support a plate lies flat on."""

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


def _group(labels: Labels, mask: NDArray[np.bool_]) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Flat indices of the `mask` pixels grouped by label (a stable radix sort), and the count per label."""
    flat = labels.ravel()
    idx = np.flatnonzero(mask.ravel())
    lab = flat[idx]
    key = lab.astype(np.uint8 if labels.max() < 256 else np.uint16)
    return idx[np.argsort(key, kind="stable")], np.bincount(lab, minlength=int(labels.max()) + 1)


def _support_heights(
    ids: NDArray[np.intp], fits: _Fits, steps: Steps, params: LookParams, tray_thin_px: int = 4
) -> dict[int, float]:
    """H per region: the smallest median step down to a neighbour it may stand on.

    A step of a plate's thickness (under `flat_max_height_m`) is evidence of a plate only where the plate
    could rest on the lower surface: that surface goes on under it, so it is nearly parallel (within
    `rest_max_deg`) and not strongly curved. Otherwise the thin step is something leaning against the
    region's wall or meeting it at a crease (a tube beside a box, a box's own side face, a plate propped on
    its top edge) and says nothing about the region's thickness. A thin step down to the tray always counts:
    nothing leans on the tray from beside a region, so it is a plate's edge lying on it, even a propped one;
    and it counts over `tray_thin_px` border points already, not only as the median: a plate propped up on
    the heap touches the tray along its low edge only, and stands high over it elsewhere.
    """
    index = {rid: k for k, rid in enumerate(ids.tolist())}
    cos_rest = np.cos(np.radians(params.rest_max_deg))
    support: dict[int, float] = {}
    for up, low, med, thin, thin_med in zip(
        steps.upper.tolist(),
        steps.lower.tolist(),
        steps.median_step.tolist(),
        steps.thin.tolist(),
        steps.thin_median.tolist(),
        strict=True,
    ):
        if up not in index:
            continue
        if low not in index and thin >= tray_thin_px:
            med = min(med, thin_med)
        if med < params.flat_max_height_m and low in index:
            k, j = index[up], index[low]
            if (
                abs(float(fits.normal[k] @ fits.normal[j])) < cos_rest
                or fits.curvature[j] >= REST_MAX_CURVATURE
            ):
                continue
        support[up] = min(support.get(up, np.inf), med)
    return support


def _end_caps(
    ids: list[int],
    shapes: list[Shape],
    length: list[float],
    width: list[float],
    curvature: NDArray[np.float64],
    flush: tuple[NDArray[np.int64], NDArray[np.int64]],
    params: LookParams,
) -> set[int]:
    """Regions (indices into `ids`) that are the end face of a tube they meet flush (see `end_cap_max_ratio`).

    The barrel must look like one: curved enough to be a tube and longer than wide (by
    `end_cap_barrel_elongation`; the mail stream's tubes are several diameters long), so a box face that
    only fits as curved (a fit across a fold) does not turn its neighbouring faces into tubes.
    """
    index = {rid: k for k, rid in enumerate(ids)}
    out: set[int] = set()
    for a, b in zip(flush[0].tolist(), flush[1].tolist(), strict=True):
        if a not in index or b not in index:
            continue
        for cap, tube in ((index[a], index[b]), (index[b], index[a])):
            if shapes[cap] is Shape.TUBE or shapes[tube] is not Shape.TUBE:
                continue
            if length[tube] < params.end_cap_barrel_elongation * width[tube]:
                continue
            if length[cap] <= params.end_cap_max_ratio * 2.0 / max(float(curvature[tube]), 1e-9):
                out.add(cap)
    return out


def measure_regions(
    surface: Surface,
    labels: Labels,
    count: int,
    steps: Steps,
    surface_z: float,
    params: LookParams,
    flush: tuple[NDArray[np.int64], NDArray[np.int64]] | None = None,
) -> tuple[Region, ...]:
    """Measure every region 1..count of `labels`; H from `steps` (the supported steps down across borders).

    `flush` are the pairs of regions meeting at a crease (`BorderEvidence.flush`): a planar region meeting a
    tube there, no longer than its diameter, is the tube's end face, and a tube.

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
    sub, sub_sizes = _group(labels, _lattice(labels, stride))
    sub_counts = sub_sizes[ids]
    pts = np.stack([c.ravel()[sub] for c in (surface.x, surface.y, surface.z)], axis=1).astype(np.float64)
    sub_starts = np.r_[0, np.cumsum(sub_counts)]
    # A lattice of stride s shifts the mean by at most (s - 1) / 2 pixels (1 pixel, 2 mm, at s = 3).
    centroid = np.add.reduceat(pts, sub_starts[:-1], axis=0) / sub_counts[:, None]
    # Footprint of a pixel at the region's height: shrinks linearly towards the camera.
    pix = (
        np.maximum(surface.z_camera - centroid[:, 2], 0.0)
        * surface.gsd
        / max(surface.z_camera - surface_z, 1e-9)
    )
    # The disc holding `normal_fit_points` lattice points.
    s2 = stride[ids].astype(np.float64) ** 2
    near_r2 = params.normal_fit_points * s2 * pix**2 / np.pi
    fits = _fit_all(pts, sub_counts, centroid, near_r2, params.max_fit_points)
    border, bsizes = _group(labels, _boundary(labels))
    bstarts = np.r_[0, np.cumsum(bsizes)]
    w = labels.shape[1]
    br, bc = np.divmod(border, w)
    bx, by = surface.x.ravel()[border], surface.y.ravel()[border]
    first = bstarts[ids]  # every measured region has boundary pixels
    r0, r1 = np.minimum.reduceat(br, first), np.maximum.reduceat(br, first)
    c0, c1 = np.minimum.reduceat(bc, first), np.maximum.reduceat(bc, first)
    sub_r, sub_c = np.divmod(sub, w)
    mean_r = np.add.reduceat(sub_r, sub_starts[:-1]) / sub_counts
    mean_c = np.add.reduceat(sub_c, sub_starts[:-1]) / sub_counts
    # The 95th percentile of height per region (a partial sort of each region's lattice points).
    rank = (0.95 * (sub_counts - 1)).astype(np.intp)
    z_all = pts[:, 2]
    top = np.array(
        [
            np.partition(z_all[a:b], k)[k]
            for a, b, k in zip(sub_starts[:-1].tolist(), sub_starts[1:].tolist(), rank.tolist(), strict=True)
        ]
    )
    bxy = np.stack([bx, by], axis=1)
    support = _support_heights(ids, fits, steps, params, params.tray_thin_min_px * surface.scale)
    rects = [cv2.minAreaRect(bxy[bstarts[rid] : bstarts[rid + 1]]) for rid in ids.tolist()]
    heights = [min(support.get(rid, np.inf), float(top[k]) - surface_z) for k, rid in enumerate(ids.tolist())]
    # Shape evidence of the whole surface each region is a fragment of: its extent and its thinnest step.
    group = surface_groups(ids.tolist(), centroid, fits.normal, steps, params)
    index = set(ids.tolist())
    # Regions with an On-Top-Of relation to another region, either way: part of a heap.
    in_heap = {
        r
        for up, low in zip(steps.upper.tolist(), steps.lower.tolist(), strict=True)
        if up in index and low in index
        for r in (up, low)
    }
    extent: dict[int, tuple[float, float, float, bool]] = {}
    for gk in np.unique(group).tolist():
        members = np.flatnonzero(group == gk)
        if len(members) == 1:
            (_, (rw, rh), _), k = rects[members[0]], int(members[0])
            extent[gk] = (max(rw, rh) + pix[k], min(rw, rh) + pix[k], heights[k], ids[k] in in_heap)
            continue
        pts_g = np.concatenate([bxy[bstarts[ids[k]] : bstarts[ids[k] + 1]] for k in members.tolist()])
        _, (rw, rh), _ = cv2.minAreaRect(pts_g)
        p = float(pix[members].mean())
        extent[gk] = (
            max(rw, rh) + p,
            min(rw, rh) + p,
            min(heights[k] for k in members.tolist()),
            any(ids[k] in in_heap for k in members.tolist()),
        )
    shapes: list[Shape] = []
    lengths: list[float] = []
    widths: list[float] = []
    for k, (_, (rw, rh), _) in enumerate(rects):
        width = min(rw, rh) + pix[k]
        shape = classify(float(fits.curvature[k]), width, heights[k], params)
        if shape is not Shape.TUBE:
            g_len, g_wid, g_h, g_heap = extent[int(group[k])]
            shape = classify(0.0, g_wid, g_h, params, g_len, g_heap)
        shapes.append(shape)
        lengths.append(float(max(rw, rh) + pix[k]))
        widths.append(float(width))
    if flush is not None:
        for k in _end_caps(ids.tolist(), shapes, lengths, widths, fits.curvature, flush, params):
            shapes[k] = Shape.TUBE
    out = []
    for k, (rid, (_, (rw, rh), ang)) in enumerate(zip(ids.tolist(), rects, strict=True)):
        length, width = max(rw, rh) + pix[k], min(rw, rh) + pix[k]
        height = heights[k]
        curv = float(fits.curvature[k])
        cen, nor = centroid[k].tolist(), fits.normal[k].tolist()
        shape = shapes[k]
        out.append(
            Region(
                id=rid,
                shape=shape,
                centroid=(cen[0], cen[1], cen[2]),
                normal=(nor[0], nor[1], nor[2]),
                size=(float(length), float(width), float(height)),
                yaw_deg=_yaw(float(ang), float(rw), float(rh)),
                curvature=curv,
                pixels=int(counts[k]),
                top_z=float(top[k]),
                bbox=(int(c0[k]), int(r0[k]), int(c1[k] - c0[k]) + 1, int(r1[k] - r0[k]) + 1),
                image_centroid=(float(mean_c[k]), float(mean_r[k])),
            )
        )
    return tuple(out)
