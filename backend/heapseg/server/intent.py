"""What the robot is doing now, as an `Intent`: the action, its tool, its target region and point, a push's
direction and path, and the rule notes, with every shape also projected into the range image.

A request that follows a plan (`heapseg.control.planners`) adds the plan's shapes: the grasp's finger
footprints, the seal point and the cup's rim, the pusher's way, and one rejected candidate of each reason,
labelled with it. A shape is a kind, a label and tray-frame points, so the page draws it without knowing what
made it; callers may add more through `extra`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from heapseg.control.model import ActionRequest
from heapseg.control.planners.drawing import shapes_of
from heapseg.perception.image import CameraModel
from heapseg.server import messages as M
from heapseg.vocabulary import ActionKind

IDLE_TOOL = ""
DEFAULT_PATH_M = 0.05
"""A push's drawn path when its request names no distance."""


def shape(
    kind: str,
    label: str,
    points: Sequence[Sequence[float]],
    camera: CameraModel | None,
    chosen: bool = True,
) -> M.IntentShape:
    """A shape from tray-frame points (x, y, z), with their pixels in `camera`'s image (none without one);
    `chosen` False for a rejected candidate."""
    pts = [[float(v) for v in p] for p in points]
    pixels: list[list[float]] = []
    if camera is not None and pts:
        uv = camera.project(np.asarray(pts, dtype=np.float64))
        pixels = [[round(float(u), 2), round(float(v), 2)] for u, v in uv]
    return M.IntentShape(kind, label, pts, pixels, chosen)  # type: ignore[arg-type]


def intent(
    step: int,
    request: ActionRequest,
    tool: str,
    camera: CameraModel | None,
    extra: Sequence[M.IntentShape] = (),
) -> M.Intent:
    """The intent of `request`, about to make step `step`, acting with `tool`."""
    shapes: list[M.IntentShape] = []
    point = list(request.point) if request.point is not None else None
    if point is None and request.target_centroid is not None:
        point = list(request.target_centroid)
    direction = list(request.direction) if request.direction is not None else None
    if point is not None:
        label = "contact point" if request.kind == ActionKind.PUSH else f"{tool or request.kind} target"
        shapes.append(shape("point", label, [point], camera))
    if point is not None and direction is not None:
        reach = request.distance if request.distance is not None else DEFAULT_PATH_M
        end = [point[0] + direction[0] * reach, point[1] + direction[1] * reach, point[2]]
        shapes.append(shape("path", f"push path {reach * 100:.0f} cm", [point, end], camera))
    if (
        request.plan is not None
    ):  # the planner's drawing: the chosen grasp, seal or push, and what it rejected
        shapes.extend(shape(s.kind, s.label, s.points, camera, s.chosen) for s in shapes_of(request.plan))
    shapes.extend(extra)
    return M.Intent(
        step=step,
        action=str(request.kind),
        tool=tool,
        target_region=int(request.target_region or 0),
        target_point=point,
        direction=direction,
        notes=list(request.notes),
        shapes=shapes,
    )


def idle(step: int) -> M.Intent:
    """Nothing under way (the page clears its drawing)."""
    return M.Intent(step, "", IDLE_TOOL, 0, None, None, [], [])
