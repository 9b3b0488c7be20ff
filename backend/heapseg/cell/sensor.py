"""The overhead range sensor: depth rendering where a GL context exists, else ray casting; seeded noise.

Also the ground-truth label image (object id per pixel), for evaluation only: perception never reads it.
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from functools import lru_cache
from typing import Any

import cv2
import mujoco
import numpy as np
from numpy.typing import NDArray

from heapseg.cell.build.groups import CAMERA, GROUP_OBJECT, GROUP_TRAY
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.perception.image import CameraModel, RangeImage, Workspace
from heapseg.threads import name_os_thread

MAX_RANGE = 3.0


def _sensor_option() -> mujoco.MjvOption:
    """Scene option showing only what the range sensor sees: the tray and the objects."""
    option = mujoco.MjvOption()
    option.geomgroup[:] = 0
    option.geomgroup[GROUP_TRAY] = option.geomgroup[GROUP_OBJECT] = 1
    return option


class _DepthRenderer:
    """Depth along the optical axis by OpenGL, straight into float32.

    `mujoco.Renderer` does the same (flat ID colours: no lighting, several times cheaper on a software
    rasteriser) but converts the depth buffer in float64 and flips it in separate copies; here the reversed-Z
    buffer is read into a kept array and linearised, flipped and cut at `MAX_RANGE` in one float32 pass
    (errors under a micrometre at a metre, a thousandth of the range noise).
    """

    def __init__(self, m: mujoco.MjModel, width: int, height: int) -> None:
        if width > m.vis.global_.offwidth or height > m.vis.global_.offheight:
            raise ValueError(f"{width}x{height} exceeds the model's offscreen framebuffer")
        self.m = m
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._context)
        self._context.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene = mujoco.MjvScene(m, maxgeom=10000)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = True
        self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = True
        self._option = _sensor_option()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, CAMERA)
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._buffer = np.empty((height, width), np.float32)
        # Reversed Z (glFrustum in float32, as OpenGL has it): depth = d / (buffer + c).
        near = np.float32(m.vis.map.znear * m.stat.extent)
        far = np.float32(m.vis.map.zfar * m.stat.extent)
        self._c = np.float32(0.5) * (far + near) / (far - near) - np.float32(0.5)
        self._d = far * near / (far - near)
        self._far_buffer = self._d / np.float32(MAX_RANGE) - self._c
        """Buffer values at or under this are `MAX_RANGE` or farther."""

    def render(self, d: mujoco.MjData) -> NDArray[np.float32]:
        mujoco.mjv_updateScene(
            self.m, d, self._option, None, self._camera, mujoco.mjtCatBit.mjCAT_ALL.value, self._scene
        )
        self._gl.make_current()
        mujoco.mjr_render(self._rect, self._scene, self._context)
        mujoco.mjr_readPixels(None, self._buffer, self._rect, self._context)
        raw = self._buffer[::-1]  # OpenGL's rows run bottom-up
        depth = np.zeros(raw.shape, np.float32)
        np.divide(self._d, raw + self._c, out=depth, where=raw > self._far_buffer)
        return depth

    def close(self) -> None:
        self._gl.make_current()
        self._context.free()
        self._gl.free()


class RangeSensor:
    """Takes range images of the tray. `capture` is the noisy reading; `clean` and `labels` are truths.

    It keeps no state between images that a snapshot would need: the noise comes from the generator it is
    given (the cell's), and its renderers and thread pools are redrawn from `MjData` each time."""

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
        self._depth: _DepthRenderer | None = None
        self._seg_renderer: Any = None
        self._pool: ThreadPoolExecutor | None = None
        self._noise_pool: ThreadPoolExecutor | None = None
        self._option = _sensor_option()
        self._lock = threading.Lock()
        self.backend = self._choose_backend(s.backend)

    def _choose_backend(self, wanted: str) -> str:
        if wanted == "raycast":
            return "raycast"
        try:
            self._depth = _DepthRenderer(self.m, self.config.width, self.config.height_px)
            return "render"
        except Exception:
            if wanted == "render":
                raise
            return "raycast"

    def close(self) -> None:
        for r in (self._depth, self._seg_renderer):
            if r is not None:
                r.close()
        self._depth = self._seg_renderer = None
        for pool in (self._pool, self._noise_pool):
            if pool is not None:
                pool.shutdown()
        self._pool = self._noise_pool = None

    def clean(self, d: mujoco.MjData) -> NDArray[np.float32]:
        """Noise-free depth along the optical axis, (height, width); 0 where nothing is in range."""
        with self._lock:
            if self._depth is not None:
                return self._depth.render(d)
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
                self._seg_renderer.update_scene(d, camera=CAMERA, scene_option=self._option)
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
        """A noisy range image: Gaussian range noise, dropouts at grazing incidence and at random.

        The noise's random numbers do not depend on the image: they are drawn on a second thread while
        the depth renders (numpy draws without the GIL), the same numbers in the same order from `rng`."""
        if self._noise_pool is None:
            self._noise_pool = ThreadPoolExecutor(1, initializer=name_os_thread, initargs=("heapseg-noise",))
        shape = (self.config.height_px, self.config.width)
        draws = self._noise_pool.submit(noise_draws, rng, shape)
        try:
            depth = self.clean(d)
        finally:
            uniform, normal = draws.result()  # rng is free again before anything else may use it
        noisy = add_noise(depth, self.camera, self.config, uniform, normal)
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
    straddle an occluding edge, so the pixels beside an edge keep the slope of their own surface.

    Both are the one difference array, shifted; on the image border one of them is 0, so the result is too.
    Which one is smaller is as random as the noise, and OpenCV's masked copy is many times faster than
    numpy's `where` on such a mask (no branch per pixel).
    """
    step = np.diff(z, axis=axis)
    size = np.abs(step)
    inner = np.s_[:, 1:-1] if axis == 1 else np.s_[1:-1]
    fwd, bwd = (step[:, 1:], step[:, :-1]) if axis == 1 else (step[1:], step[:-1])
    smaller = (size[:, 1:] < size[:, :-1]) if axis == 1 else (size[1:] < size[:-1])
    out = np.zeros(z.shape, np.float32)
    out[inner] = cv2.copyTo(fwd, smaller.view(np.uint8), bwd.copy())
    return out


@lru_cache(maxsize=8)
def _ray_slopes(camera: CameraModel) -> tuple[NDArray[np.float32], NDArray[np.float32], NDArray[np.float32]]:
    """Per pixel the ray (u, v, 1) in the camera frame: u (1, width), v (height, 1) and 1 / |(u, v, 1)|."""
    u = (np.arange(camera.width, dtype=np.float32) - np.float32(camera.cx)) / np.float32(camera.fx)
    v = (np.arange(camera.height, dtype=np.float32) - np.float32(camera.cy)) / np.float32(camera.fy)
    inv_norm = 1.0 / np.sqrt(u[None, :] ** 2 + v[:, None] ** 2 + 1.0)
    return u[None, :], v[:, None], inv_norm.astype(np.float32)


def incidence_cos(depth: NDArray[np.float32], camera: CameraModel) -> NDArray[np.float32]:
    """|cos| of the angle between each pixel's ray and the surface normal there, from the depth gradients.

    In the camera frame a surface z(u, v) has the normal (-dz/dx, -dz/dy, 1), with dz/dx = (dz/du) fx / z.
    """
    u, v, inv_norm_r = _ray_slopes(camera)
    with np.errstate(invalid="ignore", divide="ignore"):
        inv_z = np.float32(1.0) / depth
        gx = _smaller_step(depth, 1) * inv_z
        gx *= np.float32(camera.fx)
        gy = _smaller_step(depth, 0) * inv_z
        gy *= np.float32(camera.fy)
        dot = np.float32(1.0) - gx * u - gy * v
        gx *= gx
        gy *= gy
        gx += gy
        gx += np.float32(1.0)
        cos = np.asarray(np.abs(dot) * inv_norm_r / np.sqrt(gx), np.float32)
    cos[~(depth > 0)] = 1.0
    return cos


def noise_draws(
    rng: np.random.Generator, shape: tuple[int, int]
) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    """The random numbers `add_noise` uses: uniform (dropouts), then standard normal (range noise)."""
    return rng.random(shape, dtype=np.float32), rng.standard_normal(shape, dtype=np.float32)


def add_noise(
    depth: NDArray[np.float32],
    camera: CameraModel,
    s: SensorConfig,
    uniform: NDArray[np.float32],
    normal: NDArray[np.float32],
) -> NDArray[np.float32]:
    """Gaussian range noise, dropouts that become certain towards grazing incidence, and random dropouts,
    from `noise_draws` (consumed: `normal` becomes the noisy depth)."""
    cos_start = np.float32(np.cos(np.radians(s.dropout_start_deg)))
    cos_full = np.float32(np.cos(np.radians(s.dropout_full_deg)))
    # dropped = uniform < ramp + p, ramp = clip((cos_start - cos) / (cos_start - cos_full), 0, 1)
    ramp = cos_start - incidence_cos(depth, camera)
    ramp *= np.float32(1.0) / (cos_start - cos_full)
    np.clip(ramp, 0.0, 1.0, out=ramp)
    ramp += np.float32(s.dropout_random)
    keep = uniform >= ramp
    keep &= depth > 0
    noisy = normal
    noisy *= np.float32(s.noise_sigma)
    noisy += depth
    # Dropouts by OpenCV's masked copy (numpy's masked assignment branches per pixel).
    return np.asarray(cv2.copyTo(noisy, keep.view(np.uint8), np.zeros_like(depth)), np.float32)
