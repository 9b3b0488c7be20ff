"""Footprint sampling and distance fields: the geometry every planner's free-space test stands on."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.control.planners.clearance import (
    FAR,
    coarse_free,
    distance_to,
    footprint_clearance,
    grid_offsets,
    place,
    unit_axes,
)
from heapseg.control.planners.heightmap import build_height_map
from perception.synthetic import render


def test_distance_to_matches_brute_force() -> None:
    rng = np.random.default_rng(3)
    blocked = rng.random((40, 50)) < 0.02
    cell = 0.0025
    dist = distance_to(blocked, cell)
    br, bc = np.nonzero(blocked)
    rr, cc = np.mgrid[0:40, 0:50]
    exact = np.sqrt((rr[..., None] - br) ** 2 + (cc[..., None] - bc) ** 2).min(axis=-1) * cell
    assert np.abs(dist - exact).max() <= 0.03 * exact.max() + 1e-9  # OpenCV's 5x5 mask: within 2 %
    assert (dist[blocked] == 0).all()


def test_nothing_blocked_is_far_everywhere() -> None:
    assert (distance_to(np.zeros((5, 7), bool), 0.01) == FAR).all()


@settings(max_examples=40, deadline=None)
@given(
    half_a=st.floats(0.002, 0.05),
    half_n=st.floats(0.002, 0.05),
    spacing=st.floats(0.001, 0.01),
    yaw=st.floats(-180.0, 180.0),
)
def test_rectangle_samples_cover_the_rectangle(
    half_a: float, half_n: float, spacing: float, yaw: float
) -> None:
    """Every point of the rectangle lies within spacing / sqrt(2) of a sample, whatever its turn."""
    offsets = grid_offsets(-half_a, half_a, -half_n, half_n, spacing)
    a, n = unit_axes(yaw)
    pts = place(np.zeros((1, 2)), a[None], n[None], offsets)[0]
    probe = np.random.default_rng(0).uniform(-1, 1, (300, 2)) * [half_a, half_n]
    world = probe[:, :1] * a + probe[:, 1:] * n
    nearest = np.linalg.norm(world[:, None, :] - pts[None], axis=-1).min(axis=1)
    assert nearest.max() <= spacing / np.sqrt(2) + 1e-9
    assert np.abs(offsets[:, 0]).max() == half_a and np.abs(offsets[:, 1]).max() == half_n


def test_a_footprint_is_as_clear_as_its_nearest_obstacle() -> None:
    hm = build_height_map(render([]))
    blocked = np.zeros(hm.shape, bool)
    r, c = hm.index(np.array([0.05, 0.0]))
    blocked[r, c] = True
    dist = distance_to(blocked, hm.cell)
    a, n = unit_axes(0.0)
    finger = grid_offsets(-0.01, 0.01, -0.005, 0.005, 0.002)
    centres = np.array([[0.0, 0.0], [0.03, 0.0], [0.05, 0.0]])
    clear = footprint_clearance(
        hm, dist, place(centres, np.repeat(a[None], 3, 0), np.repeat(n[None], 3, 0), finger)
    )
    assert clear[2] == 0.0
    assert abs(clear[1] - (0.05 - 0.03 - 0.01)) <= hm.cell
    assert abs(clear[0] - 0.04) <= hm.cell


def test_the_coarse_map_never_misses_what_the_fine_map_holds() -> None:
    """A 1 cm post anywhere under a palm-sized footprint makes it not free on the coarse map."""
    from perception.synthetic import Box

    for x, y in ((0.0, 0.0), (0.021, -0.09), (-0.024, 0.093), (0.013, 0.05)):
        hm = build_height_map(render([Box.resting(x, y, (0.01, 0.01, 0.1))]))
        a, n = unit_axes(0.0)
        assert not coarse_free(hm, np.zeros((1, 2)), a[None], n[None], (0.025, 0.095), 0.05)[0]
        assert coarse_free(hm, np.array([[0.15, 0.0]]), a[None], n[None], (0.025, 0.095), 0.05)[0]
