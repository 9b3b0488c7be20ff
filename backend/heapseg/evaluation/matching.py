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


def match_regions(region_labels: NDArray[np.int32], object_labels: NDArray[np.int32]) -> dict[int, RegionMatch]:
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


def adjacent_objects(object_labels: NDArray[np.int32], gap_px: int = 6) -> set[frozenset[int]]:
    """Pairs of objects whose visible parts come within `gap_px` pixels of each other in the image."""
    pairs: set[frozenset[int]] = set()
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * gap_px + 1, 2 * gap_px + 1))
    for oid in np.unique(object_labels[object_labels > 0]):
        grown = cv2.dilate((object_labels == oid).astype(np.uint8), kernel) > 0
        for other in np.unique(object_labels[grown]):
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
