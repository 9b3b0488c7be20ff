"""Turning an episode's state into messages: the frame, the range image, the log entry."""

from __future__ import annotations

import math
import time
import zlib
from typing import Any

import msgpack
import numpy as np

from heapseg.perception.graphops import cycles, top_most
from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult
from heapseg.server import messages as M
from heapseg.server import strictjson

DEPTH_UNIT = 1e-4
"""Range images travel in uint16 units of 0.1 mm."""


def encode(msg: Any) -> str:
    """A message as standard JSON text: a non-finite float (a diverged simulation's) travels as null."""
    return strictjson.dumps(M.to_dict(msg))


BINARY_LEVEL = 1
"""zlib level of binary messages: a range image with its labels shrinks about 3x (0.3 MB to 0.09 on a
30-object heap) in about 3 ms."""


def encode_binary(msg: Any) -> bytes:
    """A binary message: its msgpack map, zlib-compressed. Compressed here, once for every tab (the
    websocket itself does not compress: see `heapseg.commands.serve`), and kept as sent by the timeline."""
    return zlib.compress(msgpack.packb(M.to_dict(msg), use_bin_type=True), BINARY_LEVEL)


def region_objects(look: LookResult, truth: np.ndarray | None) -> dict[int, int]:
    """The object most of each region's pixels show, from the truth label image (linked selection only)."""
    if truth is None or truth.shape != look.labels.shape:
        return {}
    lab = look.labels.ravel().astype(np.int64)
    obj = truth.ravel().astype(np.int64)
    keep = (lab > 0) & (obj > 0)
    if not keep.any():
        return {}
    n_obj = int(obj.max()) + 1
    counts = np.bincount(lab[keep] * n_obj + obj[keep], minlength=(int(lab.max()) + 1) * n_obj)
    counts = counts.reshape(-1, n_obj)
    return {int(r): int(counts[r].argmax()) for r in np.flatnonzero(counts.sum(axis=1))}


def region_views(look: LookResult | None, owners: dict[int, int]) -> list[M.RegionView]:
    if look is None:
        return []
    top = set(top_most(look.graph))
    return [
        M.RegionView(
            int(r.id),
            str(r.shape.value),
            r.id in top,
            int(r.pixels),
            [float(v) for v in r.centroid],
            [float(v) for v in r.image_centroid],
            owners.get(int(r.id), 0),
        )
        for r in look.regions
    ]


def digraph(look: LookResult | None) -> tuple[list[list[int]], list[list[int]]]:
    if look is None:
        return [], []
    edges = [[int(u), int(v)] for u, v in sorted(look.graph.edges)]
    return edges, [[int(v) for v in c] for c in cycles(look.graph, limit=20)]  # type: ignore[call-overload]


def plain(v: object) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def finite(d: dict[str, float]) -> dict[str, float]:
    return {k: float(v) for k, v in d.items() if isinstance(v, int | float) and math.isfinite(v)}


def range_image(step: int, image: RangeImage | None, look: LookResult | None, live: bool) -> M.RangeImageMsg:
    if image is None:
        return M.RangeImageMsg(step, 0, 0, b"", b"", live, time.time())
    depth = np.clip(np.round(image.depth / DEPTH_UNIT), 0, 65535).astype("<u2")
    h, w = depth.shape
    labels = look.labels.astype("<u2") if look is not None else np.zeros((h, w), "<u2")
    return M.RangeImageMsg(step, w, h, depth.tobytes(), labels.tobytes(), live, time.time())
