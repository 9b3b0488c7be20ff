"""H, the height a region stands above its support: the smallest step down across its borders that is
evidence of its own thickness (a plate's few millimetres, a box's side), not of something beside it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heapseg.perception.borders import Steps
from heapseg.perception.fits import Fits
from heapseg.perception.params import LookParams

REST_MAX_CURVATURE = 12.0
"""A surface more curved than this (1/m, a radius under about 8 cm) is no support a plate lies flat on."""


def support_heights(
    ids: NDArray[np.intp],
    fits: Fits,
    steps: Steps,
    params: LookParams,
    tray_thin_px: int = 4,
    creased: frozenset[int] = frozenset(),
) -> dict[int, float]:
    """H per region (by id): the smallest median step down to a neighbour it may stand on.

    Which steps are evidence of the region's own height, and why:

    1. A step under `flat_min_step_m` to another region is none: noise between fragments of one surface.
    2. A thin step (under `flat_max_height_m`) to another region counts only where a plate could rest on
       that surface: it is not strongly curved (`REST_MAX_CURVATURE`), and the region lies nearly parallel
       to it (`rest_max_deg`) or is propped with its low edge on it (`rest_edge_drop_m`) without meeting
       another face at a crease (`creased`: a box's faces meet at a ridge, a plate has one face).
       Otherwise something leans against the region's wall, which says nothing of its thickness.
    3. A thin step to the tray always counts, and over `tray_thin_px` border points already (not only as the
       median): nothing leans on the tray from beside a region, and a propped plate touches the tray only
       along its low edge.
    4. Any other step counts as it is: the region stands that high over its neighbour.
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
