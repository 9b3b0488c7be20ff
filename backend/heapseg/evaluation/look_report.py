"""One Look on a scene, with its truth and timings: what `heapseg look` prints."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from heapseg.cell.cell import Cell
from heapseg.cell.truth import Truth, truth
from heapseg.evaluation.matching import RegionMatch, match_regions, object_edges
from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult, perceive
from heapseg.scene.spec import SceneSpec
from heapseg.vocabulary import ActionKind


@dataclass(frozen=True, eq=False)
class LookReport:
    scene: SceneSpec
    seed: int
    image: RangeImage
    look: LookResult
    truth: Truth
    matches: dict[int, RegionMatch]
    sense_ms: float
    perceive_ms: float
    settle_seconds: float
    settle_wall_seconds: float
    sensor_backend: str
    object_labels: np.ndarray
    """Ground truth: object id per pixel (evaluation only)."""

    @property
    def agrees(self) -> bool:
        return self.look.state == self.truth.state

    def to_json(self) -> dict[str, Any]:
        g = self.truth.graph
        perceived = self.look.to_json()
        for r in perceived["regions"]:
            match = self.matches.get(r["id"])
            r["object"] = match.object if match else 0
        return {
            "scene": self.scene.name,
            "seed": self.seed,
            "state": self.look.state.name,
            "regions": perceived["regions"],
            "edges": perceived["edges"],
            "object_edges": sorted([list(e) for e in object_edges(self.look.graph, self.matches)]),
            "truth": {
                "state": self.truth.state.name,
                "objects": [
                    {
                        "id": int(n),
                        "name": a["name"],
                        "kind": a["kind"],
                        "shape": a["shape"],
                        "visible_pixels": a["visible_pixels"],
                    }
                    for n, a in sorted(g.nodes(data=True))
                ],
                "edges": sorted([[int(u), int(v)] for u, v in g.edges]),
                "hidden": list(self.truth.hidden),
                "layers": self.truth.layers,
            },
            "vision_matches_truth": self.agrees,
            "note": self.note(),
            "timing_ms": {
                "sense": round(self.sense_ms, 3),
                "perceive": round(self.perceive_ms, 3),
                ActionKind.LOOK: round(self.sense_ms + self.perceive_ms, 3),
            },
            "settle": {
                "sim_seconds": round(self.settle_seconds, 3),
                "wall_seconds": round(self.settle_wall_seconds, 3),
            },
            "sensor": {
                "backend": self.sensor_backend,
                "width": self.image.camera.width,
                "height": self.image.camera.height,
            },
        }

    def note(self) -> str:
        if self.agrees:
            return "vision agrees with the truth"
        why = "vision alone differs from the truth"
        if self.truth.hidden:
            names = ", ".join(self.truth.graph.nodes[n]["name"] for n in self.truth.hidden)
            why += f": hidden from the sensor: {names} (only contact sensors can find it)"
        return why


def look_at(cell: Cell) -> LookReport:
    """Take one range image of the cell, perceive it, and compute the truth beside it."""
    t0 = time.perf_counter()
    image = cell.sense()
    t1 = time.perf_counter()
    look = perceive(image)
    t2 = time.perf_counter()
    labels = cell.label_image()
    tr = truth(cell, labels)
    matches = match_regions(np.asarray(look.labels), labels)
    r = cell.settle_report
    return LookReport(
        cell.scene,
        cell.seed,
        image,
        look,
        tr,
        matches,
        (t1 - t0) * 1e3,
        (t2 - t1) * 1e3,
        r.sim_seconds,
        r.wall_seconds,
        cell.sensor.backend,
        labels,
    )
