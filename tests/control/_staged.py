"""Staged range images for control tests: synthetic scenes seen by the real Look, observed with their
planners as the episode observes them."""

from __future__ import annotations

from collections.abc import Sequence

from heapseg.control.model import Observation
from heapseg.control.planners.planner import Planner
from heapseg.episode.observe import observation
from heapseg.perception.look import LookResult, perceive
from perception.synthetic import Primitive, render

NOISE = 0.0003
"""The simulated sensor's range noise."""


def staged(objects: Sequence[Primitive], tool: str = "gripper") -> tuple[Observation, LookResult]:
    """Render `objects`, Look, and observe it with `tool` in the hand and the planners on the image."""
    image = render(list(objects), noise=NOISE, seed=0)
    look = perceive(image)
    ws = image.workspace
    return observation(look, "ok", {}, tool, (ws.x_max, ws.y_max), planner=Planner(image, look)), look
