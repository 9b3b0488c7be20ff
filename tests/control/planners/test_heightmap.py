"""The height map: surfaces where the sensor saw them, the ray's bound where it did not, walls outside."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.control.planners.clearance import grid_offsets, highest, place, unit_axes
from heapseg.control.planners.heightmap import NO_PIXEL, build_height_map
from heapseg.perception.look import perceive
from perception.synthetic import SENSOR_Z, Box, render


def test_an_empty_tray_is_level_and_seen() -> None:
    hm = build_height_map(render([], noise=0.0003))
    inside = hm.top[hm.inside]
    assert np.abs(inside).max() < 0.0015
    assert not hm.hidden[hm.inside].any()
    assert hm.cell >= hm.gsd


def test_a_box_stands_at_its_height_inside_its_footprint_and_nowhere_else() -> None:
    box = Box.resting(0.05, -0.03, (0.10, 0.06, 0.04), yaw_deg=30.0)
    hm = build_height_map(render([box]))
    a, n = unit_axes(30.0)
    on = place(np.array([[0.05, -0.03]]), a[None], n[None], grid_offsets(-0.045, 0.045, -0.025, 0.025, 0.003))
    assert np.allclose(hm.heights_at(on), 0.04, atol=0.001)
    off = place(np.array([[0.05, -0.03]]), a[None], n[None], grid_offsets(-0.09, 0.09, 0.06, 0.08, 0.003))
    assert highest(hm, off)[0] < 0.002  # 3 cm beside it, beyond its shadow (about 4 mm here)


def test_the_shadow_behind_a_tall_box_is_bounded_by_the_grazing_ray() -> None:
    """A 12 cm box near the tray's corner hides the floor behind it (away from the camera) from the sensor:
    there the map holds the lowest ray it saw pass, falling from the box's top edge to the floor."""
    h, far_x = 0.12, 0.20  # the box's far face
    box = Box.resting(far_x - 0.03, 0.0, (0.06, 0.06, h))
    hm = build_height_map(render([box]))
    shadow = h * far_x / (SENSOR_Z - h)  # 2.2 cm of floor hidden
    xs = far_x + np.linspace(0.003, shadow - 0.003, 8)
    heights = hm.heights_at(np.stack([xs, np.zeros_like(xs)], axis=1))
    bound = h - (SENSOR_Z - h) * (xs - far_x) / far_x  # the ray past the top edge, at each x
    assert (heights >= -0.001).all()
    assert (heights <= bound + 0.004).all()
    assert heights[0] > 0.05  # right behind the edge the ray is still high: nothing is known free there
    assert hm.hidden[hm.index(np.array([far_x + shadow / 2, 0.0]))]
    beyond = hm.heights_at(np.array([[far_x + shadow + 0.005, 0.0]]))
    assert beyond[0] < 0.002


def test_cells_carry_the_region_of_the_pixel_on_top() -> None:
    image = render([Box.resting(0.0, 0.0, (0.08, 0.08, 0.05))])
    look = perceive(image)
    hm = build_height_map(image, look.labels)
    rid = look.regions[0].id
    centre = hm.index(np.array([0.0, 0.0]))
    assert hm.labels[centre] == rid
    assert hm.labels[hm.index(np.array([0.15, 0.1]))] == 0  # the tray: seen, no region
    assert (hm.labels[hm.inside] != NO_PIXEL).mean() > 0.97


def test_the_walls_are_outside_and_their_distance_is_metric() -> None:
    hm = build_height_map(render([]))
    ws = hm.workspace
    assert not hm.inside[hm.index(np.array([ws.x_max + 0.01, 0.0]))]
    assert hm.inside[hm.index(np.array([ws.x_max - 0.01, 0.0]))]
    d = hm.wall_distance[hm.index(np.array([ws.x_max - 0.03, 0.0]))]
    assert abs(d - 0.03) <= hm.cell


def test_a_window_reads_like_the_whole_map() -> None:
    hm = build_height_map(render([Box.resting(0.1, 0.05, (0.05, 0.05, 0.03))]))
    win = hm.window(np.array([0.08, 0.03]), np.array([0.12, 0.07]), 0.05)
    pts = np.random.default_rng(0).uniform([0.04, -0.01], [0.16, 0.11], (200, 2))
    assert np.array_equal(win.heights_at(pts), hm.heights_at(pts))
    assert win.shape[0] < hm.shape[0] and win.shape[1] < hm.shape[1]


@settings(max_examples=20, deadline=None)
@given(
    x=st.floats(-0.15, 0.15),
    y=st.floats(-0.10, 0.10),
    yaw=st.floats(-90.0, 90.0),
)
def test_a_free_footprint_stays_free_when_the_scene_moves(x: float, y: float, yaw: float) -> None:
    """Beside a box, 3 cm off its side (beyond any shadow it casts here), a finger-sized footprint is free
    wherever the box stands; moved onto the box's side, it never is."""
    box = Box.resting(x, y, (0.08, 0.05, 0.05), yaw_deg=yaw)
    hm = build_height_map(render([box], noise=0.0003, seed=1))
    a, n = unit_axes(yaw)
    centre = np.array([[x, y]])
    finger = grid_offsets(-0.012, 0.012, -0.005, 0.005, 0.002)
    for side in (1.0, -1.0):
        beside = centre + side * (0.025 + 0.03 + 0.005) * n[None]
        assert highest(hm, place(beside, a[None], n[None], finger))[0] < 0.003
        astride = centre + side * (0.025 - 0.002) * n[None]
        assert highest(hm, place(astride, a[None], n[None], finger))[0] > 0.045
    assert math.isfinite(float(hm.top[hm.inside].max()))
