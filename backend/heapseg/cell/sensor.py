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


def _smaller_step(z: NDArray[np.float32], axis: int) -> NDArray[np.float32]:
    """Per pixel, the forward or the backward depth difference along `axis`, whichever is smaller: it does not
    straddle an occluding edge, so the pixels beside an edge keep the slope of their own surface."""
    fwd = np.diff(z, axis=axis, append=np.take(z, [-1], axis=axis))
    bwd = np.diff(z, axis=axis, prepend=np.take(z, [0], axis=axis))
    return np.where(np.abs(fwd) < np.abs(bwd), fwd, bwd)


def incidence_cos(depth: NDArray[np.float32], camera: CameraModel) -> NDArray[np.float32]:
    """|cos| of the angle between each pixel's ray and the surface normal there, from the depth gradients.

    In the camera frame a surface z(u, v) has the normal (-dz/dx, -dz/dy, 1), with dz/dx = (dz/du) fx / z.
    """
    z = depth
    with np.errstate(invalid="ignore", divide="ignore"):
        gx = _smaller_step(z, 1) * np.float32(camera.fx) / z
        gy = _smaller_step(z, 0) * np.float32(camera.fy) / z
        u = (np.arange(camera.width, dtype=np.float32) - np.float32(camera.cx)) / np.float32(camera.fx)
        v = (np.arange(camera.height, dtype=np.float32) - np.float32(camera.cy)) / np.float32(camera.fy)
        dot = -gx * u[None, :] - gy * v[:, None] + 1.0
        norm_n = np.sqrt(gx * gx + gy * gy + 1.0)
        norm_r = np.sqrt(u[None, :] ** 2 + v[:, None] ** 2 + 1.0)
        cos = np.abs(dot) / (norm_n * norm_r)
    return np.where(z > 0, cos, np.float32(1.0)).astype(np.float32)


def add_noise(
    depth: NDArray[np.float32], camera: CameraModel, s: SensorConfig, rng: np.random.Generator
) -> NDArray[np.float32]:
    """Gaussian range noise, dropouts that become certain towards grazing incidence, and random dropouts."""
    valid = depth > 0
    cos_start = np.cos(np.radians(s.dropout_start_deg))
    cos_full = np.cos(np.radians(s.dropout_full_deg))
    ramp = np.clip((cos_start - incidence_cos(depth, camera)) / (cos_start - cos_full), 0.0, 1.0)
    dropped = rng.random(depth.shape, dtype=np.float32) < ramp + np.float32(s.dropout_random)
    noisy = depth + rng.standard_normal(depth.shape, dtype=np.float32) * np.float32(s.noise_sigma)
    return np.where(valid & ~dropped, noisy, np.float32(0.0)).astype(np.float32)
