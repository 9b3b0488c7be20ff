"""The overhead range sensor: depth rendering where a GL context exists, else ray casting; seeded noise.

Also the ground-truth label image (object id per pixel), for evaluation only: perception never reads it.
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.cell.model import CAMERA, GROUP_OBJECT, GROUP_TRAY
from heapseg.perception.image import CameraModel, RangeImage, Workspace

MAX_RANGE = 3.0


class RangeSensor:
    """Takes range images of the tray. `capture` is the noisy reading; `clean` and `labels` are truths."""

    def __init__(self, m: mujoco.MjModel, config: CellConfig) -> None:
        self.m = m
        self.config: SensorConfig = config.sensor
        s = self.config
        fovy = s.fov_y_deg(config.tray_size)
        self.camera = CameraModel.overhead(s.width, s.height_px, fovy, s.height)
        self.workspace = Workspace.centred(*config.tray_size)
        self._directions = self.camera.ray_directions().reshape(-1, 3)
        self._axis_cos = self._directions @ self.camera.optical_axis()
        self._groups = np.zeros(6, dtype=np.uint8)
        self._groups[GROUP_TRAY] = self._groups[GROUP_OBJECT] = 1
        self._renderer: Any = None
        self._seg_renderer: Any = None
        self._pool: ThreadPoolExecutor | None = None
        self._lock = threading.Lock()
        self.backend = self._choose_backend(s.backend)

    def _choose_backend(self, wanted: str) -> str:
        if wanted == "raycast":
            return "raycast"
        try:
            renderer = mujoco.Renderer(self.m, self.config.height_px, self.config.width)
            renderer.enable_depth_rendering()
            self._scene_option = mujoco.MjvOption()
            self._scene_option.geomgroup[:] = 0
            self._scene_option.geomgroup[GROUP_TRAY] = self._scene_option.geomgroup[GROUP_OBJECT] = 1
            self._renderer = renderer
            return "render"
        except Exception:
            if wanted == "render":
                raise
            return "raycast"

    def close(self) -> None:
        for r in (self._renderer, self._seg_renderer):
            if r is not None:
                r.close()
        self._renderer = self._seg_renderer = None
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def clean(self, d: mujoco.MjData) -> NDArray[np.float32]:
        """Noise-free depth along the optical axis, (height, width); 0 where nothing is in range."""
        with self._lock:
            if self.backend == "render":
                self._renderer.update_scene(d, camera=CAMERA, scene_option=self._scene_option)
                depth = np.asarray(self._renderer.render(), dtype=np.float32)
                depth[depth >= MAX_RANGE] = 0.0
                return depth
            dist, _ = self._cast(d)
            depth = np.where(dist >= 0, dist * self._axis_cos, 0.0).astype(np.float32)
            return depth.reshape(self.config.height_px, self.config.width)

    def labels(self, d: mujoco.MjData, geom_to_object: NDArray[np.int32]) -> NDArray[np.int32]:
        """Object id (1-based) seen at each pixel; 0 = the tray or nothing."""
        with self._lock:
            if self.backend == "render":
                if self._seg_renderer is None:
                    self._seg_renderer = mujoco.Renderer(self.m, self.config.height_px, self.config.width)
                    self._seg_renderer.enable_segmentation_rendering()
                self._seg_renderer.update_scene(d, camera=CAMERA, scene_option=self._scene_option)
                seg = np.asarray(self._seg_renderer.render())
                ids, types = seg[..., 0], seg[..., 1]
                is_geom = (types == int(mujoco.mjtObj.mjOBJ_GEOM)) & (ids >= 0)
                out = np.zeros(ids.shape, dtype=np.int32)
                out[is_geom] = geom_to_object[ids[is_geom]]
                return out
            _, geom = self._cast(d)
            out = np.where(geom >= 0, geom_to_object[np.maximum(geom, 0)], 0).astype(np.int32)
            return out.reshape(self.config.height_px, self.config.width)

    def capture(self, d: mujoco.MjData, rng: np.random.Generator) -> RangeImage:
        """A noisy range image: Gaussian range noise, dropouts at grazing incidence and at random."""
        depth = self.clean(d)
        noisy = add_noise(depth, self.camera, self.config, rng)
        return RangeImage(noisy, self.camera, self.workspace)

    def _cast(self, d: mujoco.MjData) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
        n = len(self._directions)
        dist = np.empty(n)
        geom = np.empty(n, dtype=np.int32)
        origin = np.asarray(self.camera.position, dtype=np.float64)
        chunks = np.array_split(np.arange(n), max(1, self.config.ray_threads))

        def run(idx: NDArray[np.intp]) -> None:
            vec = np.ascontiguousarray(self._directions[idx]).ravel()
            dd, gg = np.empty(len(idx)), np.empty(len(idx), dtype=np.int32)
            mujoco.mj_multiRay(self.m, d, origin, vec, self._groups, 1, -1, gg, dd, None, len(idx), MAX_RANGE)
            dist[idx], geom[idx] = dd, gg

        if len(chunks) == 1:
            run(chunks[0])
        else:
            if self._pool is None:
                self._pool = ThreadPoolExecutor(len(chunks))
            list(self._pool.map(run, chunks))
        return dist, geom


def surface_normals(depth: NDArray[np.float32], camera: CameraModel) -> NDArray[np.float64]:
    """Per-pixel unit normals (tray frame) from the depth image's gradients; NaN where undefined."""
    pts = RangeImage(depth, camera).points()
    du, dv = _one_sided(pts, 1), _one_sided(pts, 0)
    n = np.cross(du, dv)
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = n / norm
    return n


def _one_sided(pts: NDArray[np.float64], axis: int) -> NDArray[np.float64]:
    """The forward or backward difference along `axis`, whichever steps less in z: it does not straddle an
    occluding edge, so the pixels beside an edge keep the normal of their own surface."""
    fwd = np.diff(pts, axis=axis, append=np.take(pts, [-1], axis=axis))
    bwd = np.diff(pts, axis=axis, prepend=np.take(pts, [0], axis=axis))
    fz, bz = np.abs(np.nan_to_num(fwd[..., 2], nan=np.inf)), np.abs(np.nan_to_num(bwd[..., 2], nan=np.inf))
    use_fwd = (fz <= bz) & (fz > 0) | (bz == 0)
    return np.where(use_fwd[..., None], fwd, bwd)


def add_noise(depth: NDArray[np.float32], camera: CameraModel, s: SensorConfig,
              rng: np.random.Generator) -> NDArray[np.float32]:
    valid = depth > 0
    normals = surface_normals(depth, camera)
    rays = camera.ray_directions()
    cos_inc = np.abs(np.einsum("hwc,hwc->hw", np.nan_to_num(normals), rays))
    incidence = np.degrees(np.arccos(np.clip(cos_inc, 0.0, 1.0)))
    ramp = np.clip((incidence - s.dropout_start_deg) / (s.dropout_full_deg - s.dropout_start_deg), 0.0, 1.0)
    p_drop = np.where(np.isnan(normals[..., 0]), s.dropout_random, ramp + s.dropout_random)
    dropped = rng.random(depth.shape) < p_drop
    noisy = depth + rng.normal(0.0, s.noise_sigma, depth.shape).astype(np.float32)
    return np.where(valid & ~dropped, noisy, 0.0).astype(np.float32)
