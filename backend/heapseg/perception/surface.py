"""Per-pixel geometry of a range image: tray-frame points, unit normals, the tray and the workspace.

Everything is float32 and vectorised: this is the bulk of the Look's per-pixel work.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.perception.image import CameraModel, RangeImage, Workspace

F32 = NDArray[np.float32]
Mask = NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class Surface:
    """The range image turned into geometry, one value per pixel, shape (height, width)."""

    x: F32
    y: F32
    z: F32
    """Tray-frame coordinates, metres; 0 where there is no return."""
    nx: F32
    ny: F32
    nz: F32
    """Unit normal components, pointing up (n_z >= 0)."""
    valid: Mask
    """A return (after filling isolated dropouts)."""
    inside: Mask
    """Within the workspace rectangle."""
    tray: Mask
    """The tray surface: inside, valid and within the surface tolerance."""
    z_level: F32
    """Heights after an edge-preserving (bilateral) filter: for steps between level surfaces."""
    z_tilted: F32
    """Heights after a box filter: for steps on tilted surfaces."""
    grad_x: F32
    grad_y: F32
    """dz/dx and dz/dy of the tangent plane per pixel (zero on the tray): to follow a surface a short way."""
    scale: int
    """Pixel scale relative to the reference 320x240 sensor."""
    gsd: float
    """Ground sample distance at the tray, metres per pixel."""
    z_camera: float
    """Height of the optical centre, metres (pixel footprints shrink linearly towards it)."""


@lru_cache(maxsize=8)
def _rays(camera: CameraModel) -> tuple[F32, F32, F32]:
    """Tray-frame point per metre of depth: p = position + depth * ray, per pixel (not unit length)."""
    u, v = np.meshgrid(np.arange(camera.width, dtype=np.float64), np.arange(camera.height, dtype=np.float64))
    cam = np.stack([(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, np.ones_like(u)], axis=-1)
    world = cam @ camera.rotation_matrix.T
    return tuple(np.ascontiguousarray(world[..., i], dtype=np.float32) for i in range(3))  # type: ignore[return-value]


@lru_cache(maxsize=8)
def _footprint_inside(camera: CameraModel, workspace: Workspace) -> Mask:
    """Pixels whose ray meets the tray plane inside the workspace: the test for pixels with no return."""
    rx, ry, rz = _rays(camera)
    px, py, pz = camera.position
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (workspace.surface_z - pz) / rz
    x, y = px + t * rx, py + t * ry
    return _in_rect(x, y, workspace) & (t > 0)


def _in_rect(x: F32, y: F32, ws: Workspace) -> Mask:
    return np.asarray((x >= ws.x_min) & (x <= ws.x_max) & (y >= ws.y_min) & (y <= ws.y_max))


def _fill_dropouts(depth: F32) -> F32:
    """Isolated dropouts (most of their 8 neighbours valid) get the mean of their valid neighbours."""
    valid = depth > 0
    if valid.all():
        return depth
    total, count = (
        cv2.boxFilter(c, cv2.CV_32F, (3, 3), normalize=False, borderType=cv2.BORDER_CONSTANT)
        for c in (depth * valid, valid.view(np.uint8))
    )
    fill = np.flatnonzero(~valid & (count >= 5.0))  # few: flat indices beat boolean masks
    out = depth.copy()
    out.ravel()[fill] = total.ravel()[fill] / count.ravel()[fill]
    return out


def compute_surface(image: RangeImage, scale: int, smooth_range_m: float) -> Surface:
    """Points, normals and masks of `image`; normals from Sobel derivatives sized to the pixel scale.

    Two smoothed height maps serve the depth-edge test (see `regions.depth_edges`): a bilateral filter whose
    range sigma (`smooth_range_m`, a few times the sensor noise) keeps steps of a few millimetres sharp while
    cutting the noise about threefold on level surfaces, and a box filter that keeps tilted planes exactly
    planar (where the bilateral filter would terrace them).
    """
    cam, ws = image.camera, image.workspace
    depth = _fill_dropouts(np.asarray(image.depth, dtype=np.float32))
    valid = depth > 0
    rx, ry, rz = _rays(cam)
    px, py, pz = (np.float32(c) for c in cam.position)
    x, y, z = px + depth * rx, py + depth * ry, pz + depth * rz
    # Invalid pixels sit on the tray plane, so derivatives around them see a drop, not a spike.
    z[~valid] = np.float32(ws.surface_z)
    k = 2 * scale + 1
    z_level = (
        np.asarray(cv2.bilateralFilter(z, 2 * k - 1, smooth_range_m, 1.5 * scale), np.float32)
        if smooth_range_m > 0
        else z
    )
    z_tilted = np.asarray(cv2.blur(z, (k, k), borderType=cv2.BORDER_REPLICATE), np.float32)
    ksize = 3 if scale == 1 else min(7, 2 * scale + 1)
    du = [cv2.Sobel(c, cv2.CV_32F, 1, 0, ksize=ksize) for c in (x, y, z)]
    dv = [cv2.Sobel(c, cv2.CV_32F, 0, 1, ksize=ksize) for c in (x, y, z)]
    # The normal (du x dv), unit and upwards, with few image-sized temporaries (each costs page faults).
    nx = du[1] * dv[2]
    nx -= du[2] * dv[1]
    ny = du[2] * dv[0]
    ny -= du[0] * dv[2]
    nz = du[0] * dv[1]
    nz -= du[1] * dv[0]
    norm = nx * nx
    norm += ny * ny
    norm += nz * nz
    np.sqrt(norm, out=norm)
    norm += np.float32(1e-20)
    inv = np.divide(np.float32(1.0), norm, out=norm)
    inv[nz < 0] *= np.float32(-1.0)
    nx *= inv
    ny *= inv
    nz *= inv
    inside = _in_rect(x, y, ws)
    np.copyto(inside, _footprint_inside(cam, ws), where=~valid)
    tray = inside & valid & (np.abs(z - np.float32(ws.surface_z)) <= np.float32(ws.surface_tolerance))
    # Opening drops lone noisy "tray" pixels inside thin plates and lone "object" pixels on the tray.
    kernel = np.ones((3, 3), np.uint8)
    tray = cv2.morphologyEx(tray.view(np.uint8), cv2.MORPH_OPEN, kernel).view(bool)
    not_tray = cv2.morphologyEx((~tray).view(np.uint8), cv2.MORPH_OPEN, kernel).view(bool)
    tray = ~not_tray & inside & valid
    nzc = np.maximum(nz, np.float32(0.2))
    grad_x, grad_y = np.divide(nx, nzc), np.divide(ny, nzc)
    np.negative(grad_x, out=grad_x)
    np.negative(grad_y, out=grad_y)
    grad_x[tray], grad_y[tray] = 0.0, 0.0
    gsd = float((pz - ws.surface_z) / cam.fy) if cam.fy > 0 else 0.0
    return Surface(
        x,
        y,
        z,
        nx,
        ny,
        nz,
        valid,
        inside,
        tray,
        z_level,
        z_tilted,
        grad_x,
        grad_y,
        scale,
        abs(gsd),
        float(pz),
    )
