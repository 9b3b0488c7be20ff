"""Time `perceive` on a synthetic 30-object heap (a script, not a test): python tests/perception/timing.py.

Prints the median and minimum wall time per call at 320x240 and 640x480, and the time per pipeline stage.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from synthetic import heap, render

from heapseg.perception import LookParams, perceive
from heapseg.perception.borders import border_evidence, reclaim, voronoi
from heapseg.perception.digraph import on_top_of
from heapseg.perception.features import measure_regions
from heapseg.perception.regions import segment
from heapseg.perception.surface import compute_surface


def stages(img, params: LookParams, repeat: int) -> dict[str, float]:
    """Minimum time per stage over `repeat` runs, ms."""
    best: dict[str, float] = {}
    for _ in range(repeat):
        t = [time.perf_counter()]
        s = compute_surface(img, params.scale(img.camera.width), params.smooth_range_m)
        t.append(time.perf_counter())
        seg = segment(s, params)
        t.append(time.perf_counter())
        vor = voronoi(s, seg)
        t.append(time.perf_counter())
        evidence = border_evidence(s, vor, params)
        steps = evidence.above(params.on_top_min_px * s.scale, params.on_top_min_fraction)
        flush = evidence.flush(params.end_cap_min_px * s.scale, params.on_top_min_fraction)
        t.append(time.perf_counter())
        labels = reclaim(s, seg, vor, params)
        t.append(time.perf_counter())
        regions = measure_regions(s, labels, seg.count, steps, img.workspace.surface_z, params, flush)
        t.append(time.perf_counter())
        on_top_of(regions, steps, s.gsd)
        t.append(time.perf_counter())
        names = ["surface", "segment", "voronoi", "borders", "reclaim", "features", "digraph"]
        for name, a, b in zip(names, t[:-1], t[1:], strict=True):
            best[name] = min(best.get(name, np.inf), (b - a) * 1e3)
    return best


def main() -> None:
    params = LookParams()
    for w, h in ((320, 240), (640, 480)):
        img = render(heap(30, seed=3), w, h, noise=0.0003, seed=1, dropout_rate=0.001)
        perceive(img, params)
        times = []
        for _ in range(50):
            t0 = time.perf_counter()
            res = perceive(img, params)
            times.append((time.perf_counter() - t0) * 1e3)
        print(
            f"{w}x{h}: {len(res.regions)} regions, {res.graph.number_of_edges()} edges, {res.state.value}; "
            f"perceive median {np.median(times):.2f} ms, min {np.min(times):.2f} ms"
        )
        print("  stages (min ms):", {k: round(v, 2) for k, v in stages(img, params, 20).items()})


if __name__ == "__main__":
    main()
