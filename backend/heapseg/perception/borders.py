"""What lies between regions: each pixel's nearest surface, the shared borders, the height steps across them.

Every pixel that is not a region or the tray (edges, walls, dropouts) is given to its nearest surface by a
distance transform, so two surfaces share a border where their grown areas meet, even across a wall several
pixels wide. At each pair of border pixels the two surfaces are compared pointwise: each side's tangent
plane is followed (a short way) to the other side's seed, and the step is the smaller vertical gap between
the two planes at the two ends, or zero where the planes cross in between. So a crease or a tilted plane
shows no step, while an occluding surface, which hovers over the one below all along the gap, shows its
height. Where the gap between two surfaces dips below both (the tray, or the bottom of a crevice, shows
between them), the higher one's wall goes down past the lower surface: they stand side by side there, and
such points are no evidence that either is on top (`BorderEvidence.above`). Touching flush, or with the gap
hidden behind the taller one's top edge (off-nadir), side by side looks like an overhang to a range image, and
stays an edge.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.params import LookParams
from heapseg.perception.regions import Labels, Segmentation
from heapseg.perception.surface import Surface

I64 = NDArray[np.int64]
F64 = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Voronoi:
    """Each pixel's nearest seed (a region pixel, a tray pixel, or a pixel outside the workspace)."""

    seed_label: Labels
    """(height, width): region id, `tray` id, `outside` id of the seed pixels; 0 elsewhere."""
    seed_number: NDArray[np.int32]
    """(height * width,) number 1..k of the nearest seed pixel (seeds numbered in raster order)."""
    seed_pixel: I64
    """(k + 1,) flat index of seed number i (entry 0 unused)."""
    grown: Labels
    """(height, width) the label of the nearest seed."""
    dist: NDArray[np.float32]
    """(height, width) pixels to the nearest seed."""
    tray: int
    outside: int

    def nearest_at(self, idx: I64) -> I64:
        """Flat index of the nearest seed pixel of the flat pixels `idx`. Only the few pixels on borders and
        next to regions need it, so it is looked up on demand rather than built for the whole image."""
        return np.asarray(self.seed_pixel[self.seed_number[idx]], dtype=np.int64)

    @property
    def nearest(self) -> I64:
        """(height * width,) flat index of the nearest seed pixel."""
        return np.asarray(np.take(self.seed_pixel, self.seed_number), dtype=np.int64)


@dataclass(frozen=True, eq=False)
class BorderEvidence:
    """Per unordered pair of neighbouring surfaces (a < b, the tray included): the steps across their border.

    Arrays are aligned, one entry per pair; `up` counts border points where a is higher than b by more than
    the On-Top-Of step, `down` where b is higher than a; the medians are of those steps (metres, positive).
    """

    a: I64
    b: I64
    count: I64
    up: I64
    down: I64
    up_median: F64
    down_median: F64
    up_mean: F64
    down_mean: F64
    trough: I64
    """Border points where the gap between the two surfaces dips below both (see `border_evidence`)."""
    up_clear: I64
    down_clear: I64
    """Of `up` and `down`, the points with no trough: where the higher side hovers over the lower one."""
    up_thin: I64
    down_thin: I64
    """Of `up` and `down`, the points where the step is thinner than a plate (`flat_max_height_m`)."""
    up_thin_median: F64
    down_thin_median: F64
    """Median of those thin steps (metres, positive; 0 where there are none)."""
    a_z: F64
    b_z: F64
    """Mean height of a's and of b's side of the border (the seed pixels the steps are measured from)."""
    tray: int

    def __len__(self) -> int:
        return len(self.a)

    def above(self, min_points: int, min_fraction: float) -> Steps:
        """The relations "upper is higher than lower" with enough support; both ways where both hold.

        Between two regions only the border points where the upper side hovers over the lower one count: it
        is higher and the gap between them shows no trough (`trough`: something lower than both, where the
        higher one's wall goes down past the lower surface, side by side). They must be at least
        `min_points` and `min_fraction` of the border. So a border that is side by side along one stretch and
        an overhang along another (a box lying across a plate's edge and standing beside the rest of it) is
        an overhang, while two surfaces standing apart all along are not related. Against the tray (which
        only gives H) every higher point counts.
        """
        n = np.maximum(self.count, 1)
        frac_up, frac_down = self.up / n, self.down / n
        tray = (self.a == self.tray) | (self.b == self.tray)
        up = np.where(tray, self.up, self.up_clear)
        down = np.where(tray, self.down, self.down_clear)
        fw = (up >= min_points) & (up / n >= min_fraction)
        bw = (down >= min_points) & (down / n >= min_fraction)
        return Steps(
            np.concatenate((self.a[fw], self.b[bw])),
            np.concatenate((self.b[fw], self.a[bw])),
            np.concatenate((self.count[fw], self.count[bw])),
            np.concatenate((frac_up[fw], frac_down[bw])),
            np.concatenate((self.up_median[fw], self.down_median[bw])),
            np.concatenate((self.up_mean[fw], self.down_mean[bw])),
            np.concatenate((self.up_thin[fw], self.down_thin[bw])),
            np.concatenate((self.up_thin_median[fw], self.down_thin_median[bw])),
            np.concatenate((self.a_z[fw], self.b_z[bw])),
        )

    def flush(self, min_points: int, max_fraction: float) -> tuple[I64, I64]:
        """Pairs of regions (not the tray) that meet over at least `min_points` border points with no step
        either way and no gap between them (each under `max_fraction` of the points): a crease, where two
        faces of one object meet (or two surfaces touch exactly level)."""
        n = np.maximum(self.count, 1)
        ok = (
            (self.count >= min_points)
            & (self.up / n < max_fraction)
            & (self.down / n < max_fraction)
            & (self.trough / n < max_fraction)
            & (self.a != self.tray)
            & (self.b != self.tray)
        )
        return self.a[ok], self.b[ok]


class Steps(NamedTuple):
    """Directed steps down across shared borders, one entry per (upper, lower) relation."""

    upper: I64
    lower: I64
    border: I64
    """Border points shared by the two surfaces."""
    fraction: F64
    """Share of the border points where upper is higher by more than the On-Top-Of step."""
    median_step: F64
    mean_step: F64
    """Of the step heights at those points, metres."""
    thin: I64
    """Of those points, the ones where the step is thinner than a plate (`LookParams.flat_max_height_m`)."""
    thin_median: F64
    """Median of those thin steps, metres (0 where there are none)."""
    upper_z: F64
    """Mean height of the upper's side of the border (the seed pixels the steps are measured from), metres."""


def voronoi(surface: Surface, seg: Segmentation) -> Voronoi:
    """Grow the regions, the tray and the outside over the remaining pixels (nearest seed, Euclidean)."""
    tray, outside = seg.count + 1, seg.count + 2
    seed = seg.labels.copy()
    seed[surface.tray] = tray
    seed[~surface.inside] = outside
    src = (seed == 0).view(np.uint8)
    flat_seed = np.flatnonzero(seed)
    if len(flat_seed) == 0 or not src.any():
        number = np.arange(1, seed.size + 1, dtype=np.int32)
        pixel = np.arange(-1, seed.size, dtype=np.int64)
        return Voronoi(seed, number, pixel, seed, np.zeros(seed.shape, np.float32), tray, outside)
    dist, lab = cv2.distanceTransformWithLabels(src, cv2.DIST_L2, 5, labelType=cv2.DIST_LABEL_PIXEL)
    # DIST_LABEL_PIXEL numbers the seed pixels 1..k in raster order: look-up tables with an unused entry 0
    # map those numbers straight to pixels and labels (np.take, much faster than fancy indexing).
    flat_lab = lab.ravel()
    pixel = np.concatenate(([0], flat_seed))
    grown = np.take(np.take(seed.ravel(), pixel).astype(seed.dtype), flat_lab).reshape(seed.shape)
    return Voronoi(seed, flat_lab, pixel, grown, dist, tray, outside)


def _extrapolate(surface: Surface, seeds: I64, tx: F64, ty: F64, limit: float) -> F64:
    """Height of each seed's tangent plane at (tx, ty), followed at most `limit` metres."""
    x, y, z, gx, gy = (
        np.take(c.ravel(), seeds).astype(np.float64)
        for c in (surface.x, surface.y, surface.z, surface.grad_x, surface.grad_y)
    )
    dx, dy = tx - x, ty - y
    length = np.hypot(dx, dy)
    k = np.where(length > limit, limit / np.maximum(length, 1e-12), 1.0)
    return np.asarray(z + k * (gx * dx + gy * dy), dtype=np.float64)


def border_evidence(surface: Surface, vor: Voronoi, params: LookParams) -> BorderEvidence:
    """Compare the heights on the two sides of every shared border, pointwise, and aggregate per pair."""
    s = surface.scale
    g, d = vor.grown, vor.dist
    h, w = g.shape
    p_list = []
    # Each pair test fills a full-size mask (the last column or row stays False), so np.flatnonzero gives
    # flat indices directly, in the same raster order as np.nonzero and several times faster. Only the few
    # pixels where the grown label changes are tested further.
    for gp, gq, view in ((g[:, :-1], g[:, 1:], np.s_[:, :-1]), (g[:-1], g[1:], np.s_[:-1])):
        hit = np.zeros((h, w), bool)
        np.not_equal(gp, gq, out=hit[view])
        p_list.append(np.flatnonzero(hit))
    p = np.concatenate(p_list)
    q = p + np.repeat(np.array([1, w]), [len(f) for f in p_list])
    flat_g, flat_d = g.ravel(), d.ravel()
    lp, lq = np.take(flat_g, p), np.take(flat_g, q)
    near = (lp != vor.outside) & (lq != vor.outside)
    near &= np.take(flat_d, p) + np.take(flat_d, q) <= params.max_gap_px * s
    p, q, lp, lq = p[near], q[near], lp[near].astype(np.int64), lq[near].astype(np.int64)
    keep = ~((lp == vor.tray) & (lq == vor.tray))
    p, q, lp, lq = p[keep], q[keep], lp[keep], lq[keep]
    sp, sq = vor.nearest_at(p), vor.nearest_at(q)
    xs, ys = surface.x.ravel(), surface.y.ravel()
    xp, yp, xq, yq = (c.astype(np.float64) for c in (xs[sp], ys[sp], xs[sq], ys[sq]))
    limit = params.extrapolate_px * s * surface.gsd
    # The vertical gap between the two tangent planes at either end of the segment joining the seeds.
    at_p = surface.z.ravel()[sp] - _extrapolate(surface, sq, xp, yp, limit)
    at_q = _extrapolate(surface, sp, xq, yq, limit) - surface.z.ravel()[sq]
    step = np.where(at_p * at_q <= 0.0, 0.0, np.where(np.abs(at_p) < np.abs(at_q), at_p, at_q))
    swap = lp > lq
    a, b = np.where(swap, lq, lp), np.where(swap, lp, lq)
    step = np.where(swap, -step, step)
    zp, zq = surface.z.ravel()[sp], surface.z.ravel()[sq]
    z_a, z_b = np.where(swap, zq, zp), np.where(swap, zp, zq)
    # Side by side: the gap between the two surfaces (the two border pixels, half-way between the seeds)
    # dips below both by more than `side_gap_m`. Where one surface lies over the other, the gap shows one of
    # the two (the upper's edge, or the lower going on under it), never something deeper than both.
    zs, valid = surface.z.ravel(), surface.valid.ravel()
    floor = np.minimum(zs[sp], zs[sq]) - params.side_gap_m
    trough = (valid[p] & (zs[p] < floor)) | (valid[q] & (zs[q] < floor))
    return _aggregate(a, b, step, trough, z_a, z_b, params.on_top_step_m, params.flat_max_height_m, vor.tray)


def _aggregate(
    a: I64, b: I64, step: F64, trough: NDArray[np.bool_], z_a: F64, z_b: F64, t: float, thin: float, tray: int
) -> BorderEvidence:
    """Per (a, b) group: counts, medians and means of the steps beyond +-t (and of those under `thin`), by one
    sort and no loop."""
    if len(a) == 0:
        e = np.zeros(0, np.int64)
        z = np.zeros(0)
        return BorderEvidence(e, e, e, e, e, z, z, z, z, e, e, e, e, e, z, z, z, z, tray)
    key = a * (tray + 2) + b
    # np.lexsort((step, key)) in two stable passes, the second a radix sort of the small keys: faster.
    by_step = np.argsort(step, kind="stable")
    small = key.astype(np.uint16) if (tray + 2) ** 2 < 2**16 else key
    order = by_step[np.argsort(small[by_step], kind="stable")]
    key, step, trough, z_a, z_b = key[order], step[order], trough[order], z_a[order], z_b[order]
    starts = np.flatnonzero(np.concatenate(([True], key[1:] != key[:-1])))
    ends = np.append(starts[1:], len(key))
    group = np.repeat(np.arange(len(starts)), ends - starts)
    up = np.bincount(group, step > t, minlength=len(starts)).astype(np.int64)
    down = np.bincount(group, step < -t, minlength=len(starts)).astype(np.int64)
    up_med = np.where(up > 0, step[np.clip(ends - up + up // 2, 0, len(step) - 1)], 0.0)
    down_med = np.where(down > 0, -step[np.clip(starts + down // 2, 0, len(step) - 1)], 0.0)
    up_mean = np.bincount(group, np.where(step > t, step, 0.0), minlength=len(starts)) / np.maximum(up, 1)
    down_mean = np.bincount(group, np.where(step < -t, -step, 0.0), minlength=len(starts)) / np.maximum(
        down, 1
    )
    # The steps are sorted within each group, so the thin ones (t < step < thin) are a contiguous run.
    n_g = len(starts)
    last = len(step) - 1
    up_lo = starts + np.bincount(group, step <= t, minlength=n_g).astype(np.int64)
    up_thin = starts + np.bincount(group, step < thin, minlength=n_g).astype(np.int64) - up_lo
    up_thin_med = np.where(up_thin > 0, step[np.clip(up_lo + up_thin // 2, 0, last)], 0.0)
    down_hi = starts + np.bincount(group, step < -t, minlength=n_g).astype(np.int64)
    down_thin = down_hi - starts - np.bincount(group, step <= -thin, minlength=n_g).astype(np.int64)
    down_thin_med = np.where(down_thin > 0, -step[np.clip(down_hi - 1 - down_thin // 2, 0, last)], 0.0)
    gk = key[starts]
    a_g, b_g = gk // (tray + 2), gk % (tray + 2)
    troughs = np.bincount(group, trough, minlength=n_g).astype(np.int64)
    up_clear = np.bincount(group, (step > t) & ~trough, minlength=n_g).astype(np.int64)
    down_clear = np.bincount(group, (step < -t) & ~trough, minlength=n_g).astype(np.int64)
    return BorderEvidence(
        a_g,
        b_g,
        ends - starts,
        up,
        down,
        up_med,
        down_med,
        up_mean,
        down_mean,
        troughs,
        up_clear,
        down_clear,
        up_thin,
        down_thin,
        up_thin_med,
        down_thin_med,
        np.bincount(group, z_a, minlength=n_g) / (ends - starts),
        np.bincount(group, z_b, minlength=n_g) / (ends - starts),
        tray,
    )


def reclaim(surface: Surface, seg: Segmentation, vor: Voronoi, params: LookParams) -> Labels:
    """Give back to each region the nearby edge pixels that lie on its tangent plane.

    Edge detection marks a ring of pixels around each region (the derivative stencils straddle the edge);
    those that are really on the region are needed to measure its size and centroid.
    """
    s = surface.scale
    g = vor.grown
    # The non-seed pixels (edges, walls, dropouts) are few: test them by flat index.
    idx = np.flatnonzero(vor.seed_label == 0)
    lab = np.take(g.ravel(), idx)
    near = (lab > 0) & (lab <= seg.count) & np.take(surface.valid.ravel(), idx)
    near &= np.take(vor.dist.ravel(), idx) <= params.reclaim_px * s
    idx = idx[near]
    labels = seg.labels.copy()
    if len(idx) == 0:
        return labels
    seeds = vor.nearest_at(idx)
    tx, ty = surface.x.ravel()[idx].astype(np.float64), surface.y.ravel()[idx].astype(np.float64)
    pred = _extrapolate(surface, seeds, tx, ty, np.inf)
    ok = np.abs(surface.z.ravel()[idx] - pred) <= params.reclaim_tol_m
    labels.ravel()[idx[ok]] = g.ravel()[idx[ok]]
    return labels
