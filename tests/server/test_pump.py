"""The live pump sends poses on one thread and renders live range images on another: poses keep flowing
while an image renders (a capture took ~12 ms of each 67 that the poses waited for), and a held action
still gets an image of every state it stops in."""

from __future__ import annotations

import threading
import time
from typing import Any

import mujoco

from heapseg.cell.config import CellConfig
from heapseg.server.hub import Hub
from heapseg.server.pump import LivePump

XML = "<mujoco><worldbody><body><freejoint/><geom size='.05'/></body></worldbody></mujoco>"


class CountingViewer:
    def __init__(self) -> None:
        self.updates = 0

    def update(self, d: mujoco.MjData) -> None:
        self.updates += 1


class Pump(LivePump):
    """A live pump whose image is made-up and takes as long as the test says (`release`)."""

    def __init__(self, viewer: CountingViewer, held: bool = False) -> None:
        super().__init__(Hub(), viewer, 1000.0, lambda: held, lambda image: b"")  # type: ignore[arg-type]
        self.release = threading.Event()
        self.rendering = threading.Event()
        self.images = 0

    def _live_image(self, m: mujoco.MjModel, config: CellConfig, d: mujoco.MjData) -> None:
        self.rendering.set()
        self.release.wait(10)
        self.images += 1
        self.rendering.clear()


def _until(condition: Any, seconds: float = 10.0) -> bool:
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


def test_poses_keep_flowing_while_a_live_image_renders() -> None:
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    viewer = CountingViewer()
    pump = Pump(viewer)
    mirror = pump.attach(m, CellConfig())
    pump.start()
    try:
        with pump.action():
            mirror.offer(d, force=True)
            assert _until(pump.rendering.is_set), "no image started"
            before = viewer.updates
            for _ in range(5):  # the image is still rendering: every new state's poses go out
                seen = viewer.updates
                mirror.offer(d, force=True)
                assert _until(lambda seen=seen: viewer.updates > seen), "poses waited for the image"
            assert viewer.updates >= before + 5 and pump.images == 0
            pump.release.set()
            assert _until(lambda: pump.images >= 1)
    finally:
        pump.release.set()
        pump.stop()


def test_a_held_action_gets_an_image_of_every_state() -> None:
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    pump = Pump(CountingViewer(), held=True)
    pump.release.set()
    mirror = pump.attach(m, CellConfig())
    pump.start()
    try:
        with pump.action():
            for n in range(1, 4):
                mirror.offer(d, force=True)
                assert _until(lambda n=n: pump.images == n), f"state {n} got no image"
    finally:
        pump.stop()
