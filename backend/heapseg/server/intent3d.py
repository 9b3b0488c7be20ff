"""The robot's intent drawn in the 3D view: each shape of an `Intent` (a target point, a push path, a
polygon such as a finger footprint) in one colour, with its label, replaced as a whole by the next intent
and removed when the robot is idle."""

from __future__ import annotations

import threading
from typing import Any

import numpy as np

from heapseg.server import messages as M

INTENT_COLOUR = (20, 200, 120)
REJECTED_COLOUR = (150, 150, 150)
"""A planner's rejected candidate: grey, thinner, beside the chosen plan in green."""
POINT_SIZE = 0.012
LINE_THICKNESS = 0.004
LIFT_M = 0.003
"""Drawn this far above the point (a point on a surface would hide in it)."""


def segments(shape: M.IntentShape) -> np.ndarray:
    """The line segments (N, 2, 3) that draw a path or a closed polygon."""
    pts = np.asarray(shape.points, dtype=np.float32).reshape(-1, 3)
    if len(pts) < 2:
        return np.zeros((0, 2, 3), np.float32)
    ends = np.roll(pts, -1, axis=0) if shape.kind == "polygon" else pts[1:]
    starts = pts if shape.kind == "polygon" else pts[:-1]
    return np.stack([starts, ends], axis=1)


class IntentDrawing:
    """Owns the scene nodes under /intent of one viser server."""

    def __init__(self, server: Any) -> None:
        self.server = server
        self._handles: list[Any] = []
        self._lock = threading.Lock()
        self.shown: list[str] = []
        """The labels drawn now (for tests: the browser's WebGL cannot be read back)."""

    def show(self, intent: M.Intent) -> None:
        with self._lock:
            # Labels before their shapes: removing a shape removes its label too (viser warned of each).
            for h in reversed(self._handles):
                h.remove()
            self._handles, self.shown = [], []
            if not intent.action:
                return
            lift = np.array([0.0, 0.0, LIFT_M], np.float32)
            for i, s in enumerate(intent.shapes):
                pts = np.asarray(s.points, dtype=np.float32).reshape(-1, 3) + lift
                if len(pts) == 0:
                    continue
                name = f"/intent/{i}"
                colour = INTENT_COLOUR if s.chosen else REJECTED_COLOUR
                scale = 1.0 if s.chosen else 0.5
                colours = np.broadcast_to(np.array(colour, np.uint8), pts.shape).copy()
                if s.kind in ("point", "points"):
                    h = self.server.scene.add_point_cloud(
                        name, pts, colours, point_size=POINT_SIZE * scale, point_shape="circle"
                    )
                else:
                    seg = segments(s) + lift
                    h = self.server.scene.add_line_segments(
                        name, seg, colour, thickness=LINE_THICKNESS * scale
                    )
                self._handles.append(h)
                label = self.server.scene.add_label(f"{name}/label", s.label, position=tuple(pts[0] + lift))
                self._handles.append(label)
                self.shown.append(s.label)
            if intent.target_point is None and not intent.shapes:
                return
            title = f"{intent.action} with {intent.tool}" if intent.tool else intent.action
            at = np.asarray(intent.target_point or intent.shapes[0].points[0], np.float32) + 6 * lift
            self._handles.append(self.server.scene.add_label("/intent/title", title, position=tuple(at)))
            self.shown.append(title)
