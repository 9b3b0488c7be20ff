"""The region model: one visible surface and its measurements, the paper's X Y Z, O A T, L W H and C.

A region is a visible surface, not an object: its size is the smallest box bounding what is seen, and its
height H is how far it stands above what it borders below (`heapseg.perception.support`).
"""

from __future__ import annotations

from dataclasses import dataclass

from heapseg.vocabulary import Shape

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Region:
    """One visible, spatially connected surface region and its measurements (tray frame, metres)."""

    id: int
    shape: Shape
    centroid: Vec3
    """Centre of gravity of the region's points."""
    normal: Vec3
    """Unit normal of the plane fitted to the points nearest the centroid, pointing up."""
    size: Vec3
    """(L, W, H): L >= W from the minimum-area rectangle of the points in plan; H above its support."""
    yaw_deg: float
    """Direction of L in the tray plane, degrees from +x, in (-90, 90]."""
    curvature: float
    """Maximum principal curvature (1/m) of a quadric fit: about 1/r on a tube, 0 on planes."""
    pixels: int
    top_z: float
    """Height of the region's highest part (95th percentile), metres."""
    bbox: tuple[int, int, int, int]
    """Image bounding box (x, y, width, height), pixels."""
    image_centroid: tuple[float, float]
    """Mean pixel (u, v), for drawing."""
