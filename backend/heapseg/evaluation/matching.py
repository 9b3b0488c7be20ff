"""Matching perceived regions to true objects through the ground-truth label image."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import networkx as nx
import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class RegionMatch:
    """The object a region mostly shows, and how purely."""

    region: int
    object: int
    """0 when the region lies mostly on the tray (a phantom)."""
    purity: float
    pixels: int


def match_regions(
    region_labels: NDArray[np.int32], object_labels: NDArray[np.int32]
) -> dict[int, RegionMatch]:
    """For each region, the object covering most of its pixels."""
    out: dict[int, RegionMatch] = {}
    mask = region_labels > 0
    pairs = np.stack([region_labels[mask], object_labels[mask]], axis=1)
    if len(pairs) == 0:
        return out
    uniq, counts = np.unique(pairs, axis=0, return_counts=True)
    for rid in np.unique(uniq[:, 0]):
        rows = uniq[:, 0] == rid
        objs, cnt = uniq[rows, 1], counts[rows]
        best = int(np.argmax(cnt))
        total = int(cnt.sum())
        out[int(rid)] = RegionMatch(int(rid), int(objs[best]), float(cnt[best]) / total, total)
    return out


SLIVER_PX = 3
"""Visible parts of an object narrower than this (pixels) are no surface region in any range segmentation:
the depth edges on either side (each about two pixels wide) cover them."""


def segmentable_parts(object_labels: NDArray[np.int32], min_pixels: int = 30) -> NDArray[np.int32]:
    """The object label image without what no region can be made of: slivers under `SLIVER_PX` wide (removed
    by a morphological opening) and connected pieces under `min_pixels` left after it (0 there)."""
    out = np.zeros_like(object_labels)
    kernel = np.ones((SLIVER_PX, SLIVER_PX), np.uint8)
    for oid in np.unique(object_labels[object_labels > 0]).tolist():
        core = cv2.morphologyEx((object_labels == oid).astype(np.uint8), cv2.MORPH_OPEN, kernel)
        _, comp, stats, _ = cv2.connectedComponentsWithStats(core, connectivity=4)
        big = np.flatnonzero(stats[:, cv2.CC_STAT_AREA] >= min_pixels)
        big = big[big > 0]
        out[np.isin(comp, big)] = oid
    return out


def adjacent_objects(
    object_labels: NDArray[np.int32], gap_px: int = 6, min_pixels: int = 30
) -> set[frozenset[int]]:
    """Pairs of objects whose segmentable visible parts (`segmentable_parts`) meet in the image, directly or
    across at most `gap_px` pixels of anything else (tray, no return, slivers, specks).

    Each object's parts are grown one pixel at a time, `gap_px` times, but never into another object's
    segmentable part; a pair is adjacent when one's grown area touches the other. A plain dilation instead
    paired objects with a third object's region between them, and an object's sliver (a strip one or two
    pixels wide, all depth edge) counted as a border with its neighbour, though the range image shows no
    border between the two regions there and so no relation can be perceived.
    """
    parts = segmentable_parts(object_labels, min_pixels)
    pairs: set[frozenset[int]] = set()
    free = (parts == 0).astype(np.uint8)
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    square = np.ones((3, 3), np.uint8)
    for oid in np.unique(parts[parts > 0]).tolist():
        grown = (parts == oid).astype(np.uint8)
        for _ in range(gap_px):
            grown = cv2.dilate(grown, cross) & (free | grown)
        touch = cv2.dilate(grown, square) > 0
        for other in np.unique(parts[touch]).tolist():
            if other > 0 and other != oid:
                pairs.add(frozenset((int(oid), int(other))))
    return pairs


def object_edges(graph: nx.DiGraph, matches: dict[int, RegionMatch]) -> set[tuple[int, int]]:
    """The perceived region edges, mapped to object pairs (self-pairs dropped)."""
    out: set[tuple[int, int]] = set()
    for u, v in graph.edges:
        mu, mv = matches.get(int(u)), matches.get(int(v))
        if mu is None or mv is None:
            continue
        if mu.object and mv.object and mu.object != mv.object:
            out.add((mu.object, mv.object))
    return out
