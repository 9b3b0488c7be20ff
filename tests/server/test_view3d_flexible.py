"""The 3D view draws a flexible flat plate by plate, posed as the plates lie, and selects it as one object."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.scene.spec import ObjectSpec, SceneSpec
from heapseg.server.view3d import Mesh, View3D


class Handle:
    def __init__(self, **attrs: Any) -> None:
        self.__dict__.update(attrs)
        self.clicked: Callable[[Any], None] | None = None

    def on_click(self, cb: Callable[[Any], None]) -> None:
        self.clicked = cb

    def remove(self) -> None:
        pass


class FakeScene:
    def __init__(self) -> None:
        self.meshes: dict[str, Handle] = {}

    def set_up_direction(self, _: str) -> None:
        pass

    def add_batched_meshes_simple(self, name: str, *_: Any, **kw: Any) -> Handle:
        self.meshes[name] = Handle(**kw)
        return self.meshes[name]

    def add_camera_frustum(self, *_: Any, **__: Any) -> Handle:
        return Handle()


class FakeServer:
    def __init__(self) -> None:
        self.scene = FakeScene()

    @contextlib.contextmanager
    def atomic(self) -> Iterator[None]:
        yield


def test_a_draped_flexible_flat_is_drawn_as_its_plates_and_selected_whole() -> None:
    box = ObjectSpec("parcel", (0.10, 0.10, 0.06), (0.0, 0.0, 0.0305), name="box")
    flat = ObjectSpec("flat", (0.22, 0.12, 0.004), (0.03, 0.0, 0.0625), flexible=True, name="flat")
    config = CellConfig(sensor=SensorConfig(backend="raycast"))
    with Cell(SceneSpec("drape", objects=(box, flat)), config) as cell:
        selected: list[int] = []
        server = FakeServer()
        view = View3D(server, selected.append)
        view.build(cell.m, cell.d, cell.geom_to_object)
        boxes = next(b for b in view.batches if b.shape == Mesh.CUBOID)
        plates = np.flatnonzero(cell.geom_to_object[boxes.geoms] == 2)
        assert len(plates) == 3
        handle = server.scene.meshes["/cell/cuboid"]
        heights = np.asarray(handle.batched_positions)[plates, 2]
        assert np.allclose(heights, cell.d.geom_xpos[boxes.geoms[plates], 2], atol=1e-6)
        assert float(np.ptp(heights)) > 0.002  # not one flat slab: the hanging plate is drawn lower
        assert handle.clicked is not None
        handle.clicked(type("Click", (), {"instance_index": int(plates[-1])})())
        assert selected == [2]
        view.select(2)
        assert {i["instance"] for i in view.selected_instances()} == set(plates.tolist())
