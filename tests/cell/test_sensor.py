"""The range sensor: sees the whole tray, seeded noise, dropouts at grazing angles, a truthful label image."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.cell.sensor import incidence_cos
from heapseg.scene.spec import ObjectSpec, SceneSpec

BOX = ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.0, 0.0, 0.025))


def cell_with(backend: str, noise: float = 0.0003) -> Cell:
    sensor = replace(SensorConfig(), backend=backend, noise_sigma=noise, dropout_random=0.0)
    return Cell(SceneSpec("box", objects=(BOX,)), config=replace(CellConfig(), sensor=sensor), seed=1)


def test_raycast_sees_tray_and_box_at_the_right_range() -> None:
    with cell_with("raycast", noise=0.0) as cell:
        depth = cell.sense().depth
        h, w = depth.shape
        assert (h, w) == (240, 320)
        assert depth[h // 2, w // 2] == pytest.approx(1.2 - 0.05, abs=5e-4)  # box top
        assert depth[10, w // 2] > 1.19  # tray near the image edge
        corners = np.array([[sx * 0.30, sy * 0.225, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
        uv = cell.sensor.camera.project(corners)
        assert np.all((uv >= 0) & (uv <= [w - 1, h - 1]))  # the whole tray is in view


def test_render_and_raycast_agree() -> None:
    with cell_with("raycast", noise=0.0) as ray, cell_with("auto", noise=0.0) as auto:
        if auto.sensor.backend != "render":
            pytest.skip("no GL context on this machine")
        a, b = ray.sensor.clean(ray.d), auto.sensor.clean(auto.d)
        both = (a > 0) & (b > 0)
        assert np.median(np.abs(a[both] - b[both])) < 5e-4
        assert np.mean(np.abs(a[both] - b[both]) < 2e-3) > 0.97  # differ only at silhouette pixels


def test_noise_is_seeded_and_gaussian() -> None:
    with cell_with("raycast") as a, cell_with("raycast") as b:
        ia, ib = a.sense(), b.sense()
        assert np.array_equal(ia.depth, ib.depth)
        clean = a.sensor.clean(a.d)
        flat = (clean > 0) & (ia.depth > 0) & (np.abs(clean - 1.2) < 1e-4)
        assert np.std(ia.depth[flat] - clean[flat]) == pytest.approx(0.0003, rel=0.1)


def test_grazing_incidence_drops_out() -> None:
    # a wall seen almost edge-on in the middle of the image: depth rising 5 cm per pixel
    cam = cell_with("raycast").sensor.camera
    depth = np.full((cam.height, cam.width), 1.2, np.float32)
    depth[:, 140:180] = 1.2 + np.arange(40, dtype=np.float32) * 0.05
    cos = incidence_cos(depth, cam)
    assert cos[:, 40].min() > 0.95  # the level part faces the sensor
    assert cos[:, 160].max() < 0.1  # the wall is seen at grazing incidence


def test_label_image_marks_the_object() -> None:
    with cell_with("raycast") as cell:
        labels = cell.label_image()
        h, w = labels.shape
        assert labels[h // 2, w // 2] == 1 and labels[5, 5] == 0
        # about 0.08 m^2 ... at ~2 mm per pixel the box top is ~50 x 40 pixels
        assert 1500 < int((labels == 1).sum()) < 2600
