"""Segmentation: tray and workspace removed, depth edges and creases cut, tilted planes kept whole."""

from __future__ import annotations

import numpy as np
from synthetic import Box, Cylinder, plate, render, rotation

from heapseg.perception.params import LookParams
from heapseg.perception.regions import depth_edges, segment
from heapseg.perception.surface import compute_surface

P = LookParams()
NOISE = 0.0003


def _segment(objects, noise=NOISE, seed=0, **kw):
    img = render(objects, noise=noise, seed=seed, **kw)
    surf = compute_surface(img, P.scale(img.camera.width), P.smooth_range_m)
    return surf, segment(surf, P)


def test_empty_tray_has_no_regions() -> None:
    for seed in range(3):
        _, seg = _segment([], seed=seed, dropout_rate=0.002)
        assert seg.count == 0


def test_a_box_is_one_region_and_labels_are_dense() -> None:
    _, seg = _segment([Box.resting(0.02, -0.03, (0.1, 0.07, 0.05), 25)])
    assert seg.count == 1
    assert seg.labels.dtype == np.int32
    assert set(np.unique(seg.labels)) == {0, 1}


def test_a_plate_lying_on_a_plate_is_separated_by_its_2mm_step() -> None:
    for yaw in (0.0, 20.0, 45.0, 70.0):
        for seed in range(2):
            objs = [plate(0, 0, (0.25, 0.18, 0.002)), plate(0.03, 0.02, (0.12, 0.08, 0.002), yaw, 0.002)]
            _, seg = _segment(objs, seed=seed)
            assert seg.count == 2, (yaw, seed)


def test_a_plate_tilted_45_degrees_is_not_shattered() -> None:
    _, seg = _segment([Box.posed((0, 0, 0.075), (0.2, 0.1, 0.004), rotation(20, 45, 0))])
    assert seg.count == 1


def test_two_faces_of_a_tilted_box_split_at_the_crease() -> None:
    _, seg = _segment([Box.posed((0, 0, 0.06), (0.1, 0.08, 0.06), rotation(20, 40, 0))])
    assert seg.count == 2


def test_a_tube_top_stays_one_region() -> None:
    for r in (0.015, 0.04):
        _, seg = _segment([Cylinder.lying(0, 0, r, 0.25, 30)])
        assert seg.count == 1


def test_outside_the_workspace_is_ignored() -> None:
    _, seg = _segment([Box.resting(0.33, 0.0, (0.04, 0.2, 0.05))])
    assert seg.count == 0


def test_depth_edges_ignore_planes_of_any_tilt_and_find_steps() -> None:
    yy, xx = np.mgrid[0:60, 0:80].astype(np.float32)
    tilted = (0.002 * xx + 0.001 * yy).astype(np.float32)
    level = np.ones(tilted.shape, bool)
    assert not depth_edges(tilted, tilted, level, 0.0009)[6:-6, 6:-6].any()
    assert not depth_edges(tilted, tilted, ~level, 0.0009)[6:-6, 6:-6].any()
    step = np.where(xx >= 40, 0.002, 0.0).astype(np.float32)
    found = depth_edges(step, step, level, 0.0009)
    assert found[10:50, 39].all() and found[10:50, 40].all()
    assert not found[10:50, :37].any() and not found[10:50, 43:].any()
