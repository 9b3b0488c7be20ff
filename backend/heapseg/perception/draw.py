"""A picture of what the Look saw: colour-mapped depth, region outlines, and each region's id and class."""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult
from heapseg.vocabulary import Shape

_SHAPE_COLOUR = {Shape.FLAT: (255, 255, 255), Shape.BOX: (0, 255, 255), Shape.TUBE: (255, 0, 255)}
"""BGR colour of the label of a region of each shape."""


def draw_regions(image: RangeImage, result: LookResult, scale: int = 2) -> NDArray[np.uint8]:
    """BGR uint8 image (`scale` times the range image): depth in TURBO (near = red), outlines, labels."""
    depth = np.asarray(image.depth, np.float32)
    valid = depth > 0
    if valid.any():
        lo, hi = float(depth[valid].min()), float(depth[valid].max())
        norm = np.clip((hi - depth) / max(hi - lo, 1e-6), 0.0, 1.0)
    else:
        norm = np.zeros_like(depth)
    grey = (norm * 255).astype(np.uint8)
    bgr = cv2.applyColorMap(grey, cv2.COLORMAP_TURBO)
    bgr[~valid] = 0
    size = (image.camera.width * scale, image.camera.height * scale)
    bgr = cv2.resize(bgr, size, interpolation=cv2.INTER_NEAREST)
    labels = cv2.resize(result.labels, size, interpolation=cv2.INTER_NEAREST)
    outline = np.zeros(labels.shape, bool)
    outline[:, 1:] |= labels[:, 1:] != labels[:, :-1]
    outline[1:] |= labels[1:] != labels[:-1]
    bgr[outline] = (0, 0, 0)
    for r in result.regions:
        u, v = int(r.image_centroid[0] * scale), int(r.image_centroid[1] * scale)
        text = f"{r.id}:{r.shape.value}"
        colour = _SHAPE_COLOUR[r.shape]
        cv2.putText(
            bgr, text, (u - 4 * len(text), v + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (0, 0, 0), 3, cv2.LINE_AA
        )
        cv2.putText(
            bgr, text, (u - 4 * len(text), v + 4), cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA
        )
    return bgr
