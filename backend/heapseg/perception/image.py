"""Range images and the pinhole camera that took them.

Conventions: the camera frame is OpenCV's (x right, y down, z along the optical axis); `depth` is the distance
along the optical axis in metres, and 0 marks a pixel with no return (a dropout, or nothing within range).
World coordinates are the tray frame: origin at the centre of the tray surface, z up.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class CameraModel:
    """A pinhole range sensor: intrinsics, and its pose in the tray frame."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    position: tuple[float, float, float]
    """Optical centre in the tray frame, metres."""
    rotation: tuple[tuple[float, float, float], ...]
    """3x3 rotation, tray frame from camera frame (columns are the camera axes in the tray frame)."""

    @staticmethod
    def overhead(
        width: int, height: int, fov_y_deg: float, z: float, x: float = 0.0, y: float = 0.0
    ) -> CameraModel:
        """A camera at (x, y, z) looking straight down, image x along tray +x, image y along tray -y."""
        fy = (height / 2.0) / np.tan(np.radians(fov_y_deg) / 2.0)
        rot = ((1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0))
        return CameraModel(
            width, height, float(fy), float(fy), (width - 1) / 2.0, (height - 1) / 2.0, (x, y, z), rot
        )

    @property
    def rotation_matrix(self) -> NDArray[np.float64]:
        return np.asarray(self.rotation, dtype=np.float64)

    def ray_directions(self) -> NDArray[np.float64]:
        """Unit ray directions in the tray frame, shape (height, width, 3), row-major pixel order."""
        u, v = np.meshgrid(np.arange(self.width, dtype=np.float64), np.arange(self.height, dtype=np.float64))
        cam = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy, np.ones_like(u)], axis=-1)
        world = cam @ self.rotation_matrix.T
        return world / np.linalg.norm(world, axis=-1, keepdims=True)

    def optical_axis(self) -> NDArray[np.float64]:
        """The camera's +z axis in the tray frame."""
        return self.rotation_matrix[:, 2].copy()

    def project(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pixel coordinates (u, v) of tray-frame points, shape (..., 2)."""
        cam = (np.asarray(points, dtype=np.float64) - np.asarray(self.position)) @ self.rotation_matrix
        return np.stack(
            [self.fx * cam[..., 0] / cam[..., 2] + self.cx, self.fy * cam[..., 1] / cam[..., 2] + self.cy], -1
        )


@dataclass(frozen=True)
class Workspace:
    """The part of the tray frame the Look attends to: the inside of the tray walls."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    surface_z: float = 0.0
    """Height of the tray surface; points within `surface_tolerance` of it are the tray, not objects."""
    surface_tolerance: float = 0.0012

    @staticmethod
    def centred(size_x: float, size_y: float, margin: float = 0.005) -> Workspace:
        hx, hy = size_x / 2.0 - margin, size_y / 2.0 - margin
        return Workspace(-hx, hx, -hy, hy)


@dataclass(frozen=True)
class RangeImage:
    """One range image: depth per pixel and the camera that took it."""

    depth: NDArray[np.float32]
    """(height, width) metres along the optical axis; 0 = no return."""
    camera: CameraModel
    workspace: Workspace = field(default_factory=lambda: Workspace.centred(0.60, 0.45))

    def valid(self) -> NDArray[np.bool_]:
        return np.asarray(self.depth > 0)

    def points(self) -> NDArray[np.float64]:
        """Tray-frame 3D point per pixel, shape (height, width, 3); NaN where there is no return."""
        cam = self.camera
        u, v = np.meshgrid(np.arange(cam.width, dtype=np.float64), np.arange(cam.height, dtype=np.float64))
        z = self.depth.astype(np.float64)
        pc = np.stack([(u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z], axis=-1)
        pw = pc @ cam.rotation_matrix.T + np.asarray(cam.position)
        pw[~self.valid()] = np.nan
        return pw
