"""The live pump's own copy of the cell's state: taken on the simulation thread between physics steps, so
the threads that draw it (3D poses, live range images) never read an MjData that is being stepped. Reading
it mid-step crashed the renderer now and then (a segmentation fault in mjr_render)."""

from __future__ import annotations

import threading
import time

import mujoco

_FIELDS = ("qpos", "qvel", "act", "ctrl", "mocap_pos", "mocap_quat", "eq_active")


class StateMirror:
    """`offer(d)` on the simulation thread copies at most `hz` times a second; `take()` on the drawing
    thread waits for a new copy and returns its own MjData, with positions computed (mj_forward)."""

    def __init__(self, m: mujoco.MjModel, hz: float) -> None:
        self.m = m
        self._buffer = mujoco.MjData(m)
        self._draw = mujoco.MjData(m)
        self._lock = threading.Lock()
        self._fresh = threading.Event()
        self._period = 1.0 / hz
        self._next = 0.0

    def offer(self, d: mujoco.MjData, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now < self._next:
            return
        self._next = now + self._period
        with self._lock:
            self._buffer.time = d.time
            for name in _FIELDS:
                getattr(self._buffer, name)[:] = getattr(d, name)
        self._fresh.set()

    def take(self, timeout: float) -> mujoco.MjData | None:
        """The newest copy (None when none came within `timeout` s); valid until the next `take`."""
        if not self._fresh.wait(timeout):
            return None
        self._fresh.clear()
        with self._lock:
            self._draw.time = self._buffer.time
            for name in _FIELDS:
                getattr(self._draw, name)[:] = getattr(self._buffer, name)
        mujoco.mj_forward(self.m, self._draw)
        return self._draw
