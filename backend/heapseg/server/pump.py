"""The live pump: while an action runs, a second thread sends the 3D view its poses and a third the page live
range images, from the copy of the state the worker makes between physics steps (`StateMirror`), never from
the MjData being stepped. The images come from their own sensor (own GL context, own noise generator), on
their own thread so that poses keep flowing while one renders (a capture releases the GIL: about 12 ms of
each 67 on a 30-object heap, which the poses waited for when one thread did both)."""

from __future__ import annotations

import contextlib
import threading
import time
import traceback
from collections.abc import Callable, Iterator

import mujoco
import numpy as np

from heapseg.actions.outcome import PrimitiveRecord
from heapseg.cell.config import CellConfig
from heapseg.cell.sensor import RangeSensor
from heapseg.control.model import ActionRequest
from heapseg.perception.image import RangeImage
from heapseg.server.hub import Hub
from heapseg.server.mirror import StateMirror
from heapseg.server.sampling import SensorSampler
from heapseg.server.stepping import PrimitiveGate
from heapseg.server.view3d import View3D
from heapseg.threads import name_os_thread

POSE_HZ = 60.0
"""Rate at which the mirror copies the state for the pump (poses to the 3D view) while an action runs."""
HELD_IMAGE_WAIT = 2.0
"""Seconds the pose thread waits, at most, for the image thread to be free when an action is held."""
NOISE_SEED = 12345
"""The live images' noise generator: the pump's own, so the episode's random stream never changes."""


class Watcher:
    """What the session watches in every action: physics steps (for the mirror and the sensor charts),
    primitives (for the gate), each action's start (to show what the robot is doing)."""

    def __init__(
        self,
        mirror: StateMirror,
        gate: PrimitiveGate,
        sampler: SensorSampler | None = None,
        started: Callable[[ActionRequest, str], None] | None = None,
        paced: Callable[[float], None] | None = None,
    ) -> None:
        """`started(request, tool)` as an action begins; `paced(sim_time)` after every physics step (may
        sleep: a slow-motion replay)."""
        self.mirror, self.gate, self.sampler = mirror, gate, sampler
        self._started, self._paced = started, paced

    def action_started(self, request: ActionRequest, tool: str) -> None:
        if self._started is not None:
            self._started(request, tool)

    def stepped(self, d: mujoco.MjData) -> None:
        self.mirror.offer(d)
        if self.sampler is not None:
            self.sampler.offer(float(d.time))
        if self._paced is not None:
            self._paced(float(d.time))

    def primitive_done(self, action: str, record: PrimitiveRecord) -> None:
        if self.sampler is not None:
            self.sampler.flush()  # the page's chart is up to date where the gate may hold the action
        self.gate.primitive_done(action, record)


class LivePump:
    def __init__(
        self,
        hub: Hub,
        viewer: View3D | None,
        live_hz: float,
        held: Callable[[], bool],
        message: Callable[[RangeImage], bytes],
    ) -> None:
        """`held()`: whether an action is held (every new state then gets an image); `message(image)`: the
        live image's payload (the step and the labels of the last Look)."""
        self.hub, self.viewer = hub, viewer
        self._image_period = 1.0 / max(live_hz, 1e-3)
        self._held, self._message = held, message
        self._target: tuple[StateMirror, CellConfig] | None = None
        self._busy = threading.Event()
        self._image_lock = threading.Lock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, name="heapseg-live", daemon=True)
        self._imager = threading.Thread(target=self._image_loop, name="heapseg-liveimg", daemon=True)
        self._shot: tuple[mujoco.MjModel, CellConfig, mujoco.MjData] | None = None
        """The state the image thread renders next: the pose thread's copy, made when the thread is free."""
        self._shot_ready = threading.Event()
        self._shot_free = threading.Event()
        self._shot_free.set()
        self._sensor: RangeSensor | None = None
        self._sensor_model: mujoco.MjModel | None = None
        self._rng = np.random.default_rng(NOISE_SEED)

    def attach(self, m: mujoco.MjModel, config: CellConfig) -> StateMirror:
        """Follow a new episode's cell (on the worker); the mirror its actions offer their state to."""
        mirror = StateMirror(m, POSE_HZ)
        self._target = (mirror, config)
        return mirror

    @contextlib.contextmanager
    def action(self) -> Iterator[None]:
        """While an action runs: the pump sends; no live image is published after the block ends (the
        step's own image comes next)."""
        self._busy.set()
        try:
            yield
        finally:
            with self._image_lock:
                self._busy.clear()

    def start(self) -> None:
        self._thread.start()
        self._imager.start()

    def stop(self, timeout: float = 5.0) -> None:
        self._stop.set()
        self._thread.join(timeout)
        self._imager.join(timeout)

    def _loop(self) -> None:
        name_os_thread("heapseg-live")
        next_image = 0.0
        while not self._stop.is_set():
            target = self._target
            if target is None:
                time.sleep(0.1)
                continue
            mirror, config = target
            d = mirror.take(timeout=0.1)
            if d is None or not self._busy.is_set():
                continue
            if self.viewer is not None:
                with contextlib.suppress(Exception):
                    self.viewer.update(d)  # sends nothing when nothing moved
            t, held = time.monotonic(), self._held()
            if t >= next_image or held:
                if held:  # every state of a held action gets its image: wait for the one rendering
                    self._shot_free.wait(HELD_IMAGE_WAIT)
                if self._shot_free.is_set():
                    next_image = t + self._image_period
                    self._hand_over(mirror.m, config, d)

    def _hand_over(self, m: mujoco.MjModel, config: CellConfig, d: mujoco.MjData) -> None:
        """Give the image thread a copy of `d` (it is free: it renders nothing now)."""
        shot = self._shot
        if shot is None or shot[0] is not m:
            shot = (m, config, mujoco.MjData(m))
        mujoco.mj_copyData(shot[2], m, d)
        self._shot = shot
        self._shot_free.clear()
        self._shot_ready.set()

    def _image_loop(self) -> None:
        name_os_thread("heapseg-liveimg")
        while not self._stop.is_set():
            if not self._shot_ready.wait(0.1):
                continue
            self._shot_ready.clear()
            shot = self._shot
            try:
                if shot is not None:
                    self._live_image(*shot)
            finally:
                self._shot_free.set()
        if self._sensor is not None:
            self._sensor.close()

    def _live_image(self, m: mujoco.MjModel, config: CellConfig, d: mujoco.MjData) -> None:
        try:
            if self._sensor_model is not m:
                if self._sensor is not None:
                    self._sensor.close()
                self._sensor = RangeSensor(m, config)
                self._sensor_model = m
            assert self._sensor is not None
            payload = self._message(self._sensor.capture(d, self._rng))
            with self._image_lock:
                if self._busy.is_set():  # the action is still running: its final image comes after this one
                    self.hub.publish("range_image", payload)
        except Exception:
            traceback.print_exc()
