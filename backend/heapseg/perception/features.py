"""Per-region measurements (the paper's X Y Z, O A T, L W H, C) and the generic shape class.

A region is a visible surface, not an object: its size is the smallest box bounding what is seen, and its
height H is how far it stands above what it borders below (a thin step counting only where the region could
lie on that surface). A plate that hides a smaller box with only the tray around it therefore measures as
a tall box, the deliberate failure of vision the paper names. Within a heap, a region too large in plan
for any parcel face is a flat however high it stands, and so is one reaching lower than any box face of its
tilt can (a box resting on one edge holds each visible face a whole box side times the cosine of its tilt
above the tray); coplanar fragments of one plate cut apart by an object across it share the plate's extent,
thinnest step and lowest point. A plate propped up on the heap is a flat where its low edge meets the tray
within a plate's thickness, however high the rest of it stands. A tube shows two kinds of surface: its
barrel (curved: C is about 1 / r, and the barrel is no wider than its diameter) and, when it lies tilted, a
planar end face meeting the barrel at a crease, no longer than the diameter: that disc is a tube too.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.borders import Steps
from heapseg.perception.params import LookParams
from heapseg.perception.regions import Labels
from heapseg.perception.surface import Surface
from heapseg.vocabulary import Shape

Vec3 = tuple[float, float, float]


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


_DESIGN_POWERS = ((2, 0), (1, 1), (0, 2), (1, 0), (0, 1), (0, 0))
"""(i, j) of the quadric design's columns x^i y^j."""
_MOMENT_ROW = {
    **{(2, 0): 0, (1, 1): 1, (0, 2): 2, (1, 0): 3, (0, 1): 4, (3, 0): 5, (2, 1): 6, (1, 2): 7, (0, 3): 8},
    **{(4, 0): 9, (3, 1): 10, (2, 2): 11, (1, 3): 12, (0, 4): 13, (0, 0): 14},
}
"""Row of the moment sum x^i y^j in `_fit_all`'s moments (the point count last)."""
_ATA_ROWS = np.array(
    [[_MOMENT_ROW[(a + c, b + d)] for c, d in _DESIGN_POWERS] for a, b in _DESIGN_POWERS], np.intp
)
_UPPER3 = np.triu_indices(3)


def _starts(counts: NDArray[Any]) -> NDArray[Any]:
    """Start of each group of `counts` members in a grouped array (np.r_ is several times slower)."""
    return np.concatenate(([0], np.cumsum(counts[:-1])))


def _fit_all(
    pts: NDArray[np.float64],
    counts: NDArray[np.intp],
    centroid: NDArray[np.float64],
    near_r2: NDArray[np.float64],
    max_points: int,
) -> _Fits:
    """Plane normals near the centroid and quadric curvatures of all regions at once, with no Python loop.

    `pts` (3, m) are grouped by region (`counts` each, all > 0). The normal is the smallest-eigenvalue
    eigenvector of the covariance of the points within sqrt(near_r2) of the centroid in plan (of all points
    where fewer than 6 are that close, e.g. a bent region whose centroid lies outside it). The curvature is
    that of the quadric z = a x^2 + b xy + c y^2 + d x + e y + f fitted to every k-th point (at most about
    `max_points`): with gradient p = (d, e), g = 1 + |p|^2 and Hessian K = [[2a, b], [b, 2c]] (the surface
    taken as a graph over the tray), the principal curvatures are H +- sqrt(H^2 - G) with the Gaussian
    curvature G = det K / g^2 and the mean curvature H = (tr K - p^T K p / g) / (2 sqrt(g)).
    Arrays are one row per coordinate or product, so every sum is a contiguous `reduceat`.
    """
    n = len(counts)
    starts = _starts(counts)
    rep = np.repeat(np.arange(n), counts)
    q = pts - np.take(np.ascontiguousarray(centroid.T), rep, axis=1)  # (3, m); np.take beats fancy indexing
    d2 = q[0] * q[0] + q[1] * q[1]
    near = d2 <= near_r2[rep]
    few = np.bincount(rep[near], minlength=n) < 6
    k = np.maximum(1, counts // max_points)
    fit = ((np.arange(len(rep)) - starts[rep]) % k[rep]) == 0
    near |= few[rep] & fit

    # Every region keeps at least its first point in `fit`, hence in `near`: no group below is empty, so
    # np.add.reduceat over each group's contiguous run is its sum.
    qn = np.compress(near, q, axis=1)
    w = np.bincount(rep[near], minlength=n).astype(np.float64)
    near_starts = _starts(w).astype(np.intp)
    i3, j3 = _UPPER3
    sums = (
        np.add.reduceat(
            np.concatenate([qn, np.take(qn, i3, axis=0) * np.take(qn, j3, axis=0)]), near_starts, axis=1
        )
        / w
    )  # (9, n)
    mean, second = sums[:3], sums[3:]
    cov = np.empty((n, 3, 3))
    cov[:, i3, j3] = (second - mean[i3] * mean[j3]).T
    cov[:, j3, i3] = cov[:, i3, j3]
    _, vecs = np.linalg.eigh(cov)
    normal = vecs[:, :, 0]
    normal = normal * np.where(normal[:, 2:3] < 0, -1.0, 1.0)

    g = rep[fit]
    cnt = np.bincount(g, minlength=n).astype(np.float64)
    fit_starts = _starts(cnt).astype(np.intp)
    # Per-region scale (about the region's radius) keeps the 6x6 normal equations well conditioned.
    sc = np.sqrt(np.add.reduceat(d2[fit], fit_starts) / cnt) + 1e-9
    x, y, z = np.compress(fit, q, axis=1) / np.take(sc, g)
    # The normal equations of the design [x^2, xy, y^2, x, y, 1] hold only the 15 moments sum x^i y^j,
    # i + j <= 4, and the right-hand side sum z [x^2, xy, y^2, x, y, 1]: 20 products, one `reduceat`.
    prod = np.empty((20, len(x)))
    x2, xy, y2 = (np.multiply(u, v, out=prod[i]) for i, (u, v) in enumerate(((x, x), (x, y), (y, y))))
    prod[3], prod[4] = x, y
    for i, (u, v) in enumerate(
        ((x2, x), (x2, y), (x, y2), (y2, y), (x2, x2), (x2, xy), (x2, y2), (xy, y2), (y2, y2))
    ):
        np.multiply(u, v, out=prod[5 + i])
    np.multiply(prod[:5], z, out=prod[14:19])
    prod[19] = z
    sums = np.add.reduceat(prod, fit_starts, axis=1)
    moments = np.concatenate([sums[:14], cnt[None]])  # rows as in _MOMENT_ROW
    ata = np.ascontiguousarray(moments[_ATA_ROWS].transpose(2, 0, 1))  # (n, 6, 6)
    ata += np.eye(6) * (1e-9 * np.trace(ata, axis1=1, axis2=2) + 1e-12)[:, None, None]
    atb = sums[14:].T
    coef = np.linalg.solve(ata, atb[..., None])[..., 0]
    # Back to metres: z/sc = A (x/sc)^2 + ... gives a = A / sc, the gradient unchanged.
    kxx, kxy, kyy = 2.0 * coef[:, 0] / sc, coef[:, 1] / sc, 2.0 * coef[:, 2] / sc
    px, py = coef[:, 3], coef[:, 4]
    gg = 1.0 + px * px + py * py
    gauss = (kxx * kyy - kxy * kxy) / (gg * gg)
    mean_c = (kxx + kyy - (px * px * kxx + 2.0 * px * py * kxy + py * py * kyy) / gg) / (2.0 * np.sqrt(gg))
    disc = mean_c * mean_c - gauss
    # max |H +- sqrt(disc)|; a (rounding) negative disc makes a complex pair of modulus sqrt(G).
    kappa = np.where(disc >= 0.0, np.abs(mean_c) + np.sqrt(np.abs(disc)), np.sqrt(np.abs(gauss)))
    curvature = np.where(cnt >= 12, kappa, 0.0)
    return _Fits(centroid, normal, curvature)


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
    low: float = np.inf,
    cos_tilt: float = 1.0,
) -> Shape:
    """The paper's generic shape from C, L, W and H.

    Tube when strongly curved for its width (see `LookParams.tube_min_width_m`: the noise of a fitted
    curvature grows as 1 / W^2) and no wider than the barrel it would be (`tube_max_width_diameters`);
    otherwise flat when thin (H under `flat_max_height_m`); else box, unless the region is larger in plan
    than any parcel face, or its lowest part (`low`, above the tray) is lower than any box face of its tilt
    can stand (`parcel_min_size_m` times `cos_tilt`), and it is `in_heap`, on top of or under some other
    visible region: a plate lying high on the heap measures a tall H (the step down to whatever is beside or
    under it), but no box top is that big or that low. A region with only the tray around it is the top of
    one object standing on the tray, as far as vision can tell, and that object is a box as big as the
    region: the paper's flat totally hiding a smaller box, which vision alone gets wrong (and must, for the
    contact sensors to have something to correct). `length`, `width` and `low` may be those of the whole
    surface a region is a fragment of.
    """
    if width >= params.tube_min_fit_width_m:
        needed = max(
            params.tube_min_curvature, params.tube_noise_curvature * (params.tube_min_width_m / width) ** 2
        )
        if curvature >= needed and width * curvature <= 2.0 * params.tube_max_width_diameters:
            return Shape.TUBE
    if height < params.flat_max_height_m:
        return Shape.FLAT
    lowest_box_face = params.parcel_min_size_m * cos_tilt - params.box_low_margin_m
    if in_heap and (
        length > params.box_max_length_m or width > params.box_max_width_m or low < lowest_box_face
    ):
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


def _group(labels: Labels, mask: NDArray[np.bool_], count: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Flat indices of the `mask` pixels grouped by label 0..count (a stable radix sort), and the count per
    label."""
    idx = np.flatnonzero(mask.ravel())
    lab = np.take(labels.ravel(), idx)
    key = lab.astype(np.uint8 if count < 256 else np.uint16)
    return np.take(idx, np.argsort(key, kind="stable")), np.bincount(lab, minlength=count + 1)


def _support_heights(
    ids: NDArray[np.intp],
    fits: _Fits,
    steps: Steps,
    params: LookParams,
    tray_thin_px: int = 4,
    creased: frozenset[int] = frozenset(),
) -> dict[int, float]:
    """H per region: the smallest median step down to a neighbour it may stand on.

    A step under `flat_min_step_m` between two regions is no evidence at all: it is the noise between two
    fragments of one surface (or two tops level with each other), thinner than any plate.

    A step of a plate's thickness (under `flat_max_height_m`) is evidence of a plate only where the plate
    could rest on the lower surface: that surface goes on under it, so it is nearly parallel (within
    `rest_max_deg`) and not strongly curved; or the plate is propped up with its low edge on it (see
    `rest_edge_drop_m`: the border is on the region's low side, and the region is not one of the `creased`
    regions, which meet another face of their object at a crease). Otherwise the thin step is something
    leaning against the region's wall or meeting it at a crease (a tube beside a box, a box's own side face,
    a plate propped on its top edge) and says nothing about the region's thickness. A thin step down to the
    tray always counts: nothing leans on the tray from beside a region, so it is a plate's edge lying on it,
    even a propped one; and it counts over `tray_thin_px` border points already, not only as the median: a
    plate propped up on the heap touches the tray along its low edge only, and stands high over it elsewhere.
    """
    index = {rid: k for k, rid in enumerate(ids.tolist())}
    cos_rest = np.cos(np.radians(params.rest_max_deg))
    support: dict[int, float] = {}
    for up, low, med, thin, thin_med, border_z in zip(
        steps.upper.tolist(),
        steps.lower.tolist(),
        steps.median_step.tolist(),
        steps.thin.tolist(),
        steps.thin_median.tolist(),
        steps.upper_z.tolist(),
        strict=True,
    ):
        if up not in index:
            continue
        if low not in index and thin >= tray_thin_px:
            med = min(med, thin_med)
        if low in index and med < params.flat_min_step_m:
            continue
        if med < params.flat_max_height_m and low in index:
            k, j = index[up], index[low]
            if fits.curvature[j] >= REST_MAX_CURVATURE:
                continue
            parallel = abs(float(fits.normal[k] @ fits.normal[j])) >= cos_rest
            low_edge = up not in creased and fits.centroid[k, 2] - border_z > params.rest_edge_drop_m
            if not (parallel or low_edge):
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
    fits = _fit_all(pts, sub_counts, centroid, near_r2, params.max_fit_points)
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
    support = _support_heights(ids, fits, steps, params, params.tray_thin_min_px * surface.scale, creased)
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
    lowest = bottom - surface_z
    extent: dict[int, tuple[float, float, float, bool, float]] = {}
    members_of: dict[int, list[int]] = {}
    for k, gk in enumerate(group.tolist()):
        members_of.setdefault(gk, []).append(k)
    for gk, members in members_of.items():
        if len(members) == 1:
            (_, (rw, rh), _), k = rects[members[0]], members[0]
            extent[gk] = (
                max(rw, rh) + pix[k],
                min(rw, rh) + pix[k],
                heights[k],
                ids[k] in in_heap,
                float(lowest[k]),
            )
            continue
        pts_g = np.concatenate([bxy[bstarts[ids[k]] : bstarts[ids[k] + 1]] for k in members])
        _, (rw, rh), _ = cv2.minAreaRect(pts_g)
        p = float(pix[members].mean())
        extent[gk] = (
            max(rw, rh) + p,
            min(rw, rh) + p,
            min(heights[k] for k in members),
            any(ids[k] in in_heap for k in members),
            float(lowest[members].min()),
        )
    shapes: list[Shape] = []
    lengths: list[float] = []
    widths: list[float] = []
    for k, (_, (rw, rh), _) in enumerate(rects):
        width = min(rw, rh) + pix[k]
        shape = classify(float(fits.curvature[k]), width, heights[k], params)
        if shape is not Shape.TUBE:
            g_len, g_wid, g_h, g_heap, g_low = extent[int(group[k])]
            shape = classify(0.0, g_wid, g_h, params, g_len, g_heap, g_low, float(fits.normal[k, 2]))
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
