"""Least-squares fits of every region at once: the plane of the normal and the quadric of the curvature.

Points arrive grouped by region (one contiguous run each), so every sum is one `np.add.reduceat` and no
Python loop runs over the regions.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray


class Fits(NamedTuple):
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
"""Row of the moment sum x^i y^j in `fit_all`'s moments (the point count last)."""
_ATA_ROWS = np.array(
    [[_MOMENT_ROW[(a + c, b + d)] for c, d in _DESIGN_POWERS] for a, b in _DESIGN_POWERS], np.intp
)
_UPPER3 = np.triu_indices(3)


def group_starts(counts: NDArray[Any]) -> NDArray[Any]:
    """Start of each group of `counts` members in a grouped array (np.r_ is several times slower)."""
    return np.concatenate(([0], np.cumsum(counts[:-1])))


def fit_all(
    pts: NDArray[np.float64],
    counts: NDArray[np.intp],
    centroid: NDArray[np.float64],
    near_r2: NDArray[np.float64],
    max_points: int,
) -> Fits:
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
    starts = group_starts(counts)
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
    near_starts = group_starts(w).astype(np.intp)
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
    fit_starts = group_starts(cnt).astype(np.intp)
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
    return Fits(centroid, normal, curvature)
