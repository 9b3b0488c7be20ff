"""What the builders and the range sensor agree on: geom groups (what it sees) and the camera's name."""

from __future__ import annotations

GROUP_TRAY = 0
GROUP_OBJECT = 1
GROUP_ROBOT = 2
GROUP_FIXTURE = 3
"""Geom groups: the range sensor sees the tray and the objects, not the robot or the fixtures beside it."""

CAMERA = "range_sensor"
