"""The Look: one range image in, regions, the On-Top-Of digraph and the scene state out."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import networkx as nx
import numpy as np

from heapseg.perception.borders import border_evidence, reclaim, voronoi
from heapseg.perception.digraph import on_top_of
from heapseg.perception.features import measure_regions
from heapseg.perception.image import RangeImage
from heapseg.perception.params import LookParams
from heapseg.perception.region import Region
from heapseg.perception.regions import Labels, segment
from heapseg.perception.state import SceneState, scene_state
from heapseg.perception.surface import compute_surface


@dataclass(frozen=True, eq=False)
class LookResult:
    """What one Look perceived."""

    state: SceneState
    regions: tuple[Region, ...]
    graph: nx.DiGraph
    """On-Top-Of digraph over region ids (see `digraph.on_top_of`)."""
    labels: Labels
    """(height, width) int32 region ids, 0 = none."""
    timing_ms: float
    """Wall time of `perceive`, milliseconds."""

    def region(self, rid: int) -> Region:
        return next(r for r in self.regions if r.id == rid)

    def to_json(self) -> dict[str, Any]:
        """JSON-ready: state, regions (id, shape, centroid, normal, size, curvature, pixels), edges [u, v]."""
        return {
            "state": self.state.value,
            "regions": [
                {
                    "id": r.id,
                    "shape": r.shape.value,
                    "centroid": list(r.centroid),
                    "normal": list(r.normal),
                    "size": list(r.size),
                    "yaw_deg": r.yaw_deg,
                    "curvature": r.curvature,
                    "pixels": r.pixels,
                }
                for r in self.regions
            ],
            "edges": [[int(u), int(v)] for u, v in sorted(self.graph.edges)],
            "timing_ms": self.timing_ms,
        }


DEFAULT_PARAMS = LookParams()


def perceive(image: RangeImage, params: LookParams = DEFAULT_PARAMS) -> LookResult:
    """Segment `image` into surface regions, measure and classify them, and relate them by On-Top-Of."""
    t0 = time.perf_counter()
    surface = compute_surface(image, params.scale(image.camera.width), params.smooth_range_m)
    seg = segment(surface, params)
    vor = voronoi(surface, seg)
    s = surface.scale
    evidence = border_evidence(surface, vor, params)
    steps = evidence.above(params.on_top_min_px * s, params.on_top_min_fraction)
    flush = evidence.flush(params.end_cap_min_px * s, params.on_top_min_fraction)
    labels = reclaim(surface, seg, vor, params)
    ws = image.workspace
    regions = measure_regions(surface, labels, seg.count, steps, ws.surface_z, params, flush)
    # A region no higher than the tray's tolerance is floor that the tray mask's opening left out (a strip
    # under 3 px wide between an object and a wall, say): tray, not an object nor what one lies on.
    regions = tuple(r for r in regions if r.top_z > ws.surface_z + ws.surface_tolerance)
    graph = on_top_of(regions, steps, surface.gsd)
    kept = np.zeros(seg.count + 1, np.int32)
    for r in regions:
        kept[r.id] = r.id
    if len(regions) < seg.count:  # some regions were too small to measure, or floor: clear them
        labels = np.take(kept, labels)
    return LookResult(scene_state(graph), regions, graph, labels, (time.perf_counter() - t0) * 1e3)
