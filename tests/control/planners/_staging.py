"""Staged range images for the planner tests: synthetic scenes seen by the real Look, ready to plan in."""

from __future__ import annotations

import math
from collections.abc import Sequence

from heapseg.control.planners import PlanningScene
from heapseg.perception.features import Region
from heapseg.perception.look import LookResult, perceive
from perception.synthetic import Primitive, render

NOISE = 0.0003
"""The simulated sensor's range noise (`cell.config.SensorConfig.noise_sigma`)."""


def stage(
    objects: Sequence[Primitive], noise: float = NOISE, seed: int = 0
) -> tuple[PlanningScene, LookResult]:
    """Render `objects` on the tray with the sensor's camera, Look, and build the planning scene."""
    image = render(list(objects), noise=noise, seed=seed)
    look = perceive(image)
    return PlanningScene.from_look(image, look), look


def region_at(look: LookResult, x: float, y: float) -> Region:
    """The region whose centroid lies nearest (x, y) in plan; it must lie within 2 cm."""
    best = min(look.regions, key=lambda r: math.hypot(r.centroid[0] - x, r.centroid[1] - y))
    distance = math.hypot(best.centroid[0] - x, best.centroid[1] - y)
    assert distance < 0.02, f"no region near ({x:.3f}, {y:.3f}): nearest is {best.id} at {distance:.3f} m"
    return best
