"""The tray's walls: room along a push direction, and the direction with room next to a wall."""

from __future__ import annotations

import math
import random

import pytest

from heapseg.control.walls import BLADE_BACK, WALL_MARGIN, blade_inside, free_direction, room

TRAY = (0.30, 0.225)


def test_room_is_the_distance_from_the_footprint_to_the_wall_ahead() -> None:
    # a 0.10 x 0.06 box at the centre, yaw 0: its +x face is 0.05 from the centre
    assert room((0.0, 0.0), 0.10, 0.06, 0.0, (1.0, 0.0), TRAY) == pytest.approx(0.30 - WALL_MARGIN - 0.05)
    assert room((0.0, 0.0), 0.10, 0.06, 90.0, (1.0, 0.0), TRAY) == pytest.approx(0.30 - WALL_MARGIN - 0.03)
    # diagonal: the nearer wall (y) limits, along the direction
    u = (math.sqrt(0.5), math.sqrt(0.5))
    assert room((0.0, 0.0), 0.10, 0.06, 0.0, u, TRAY) == pytest.approx((0.225 - WALL_MARGIN - 0.03) / u[1])
    # a flat overhanging the wall has no room toward it
    assert room((0.0, 0.24), 0.10, 0.06, 0.0, (0.0, 1.0), TRAY) == 0.0


def test_against_a_wall_the_push_slides_along_it() -> None:
    # a tube lying along y against the +y wall, pushed outward up and to the right
    centre, length, width, yaw = (0.10, 0.10), 0.24, 0.05, 90.0
    u = (0.6, 0.8)
    assert room(centre, length, width, yaw, u, TRAY) == 0.0
    got = free_direction(centre, length, width, yaw, u, TRAY, 0.03)
    assert got is not None
    direction, note = got
    assert direction == pytest.approx((1.0, 0.0)) and "along" in note
    assert free_direction(centre, length, width, yaw, (0.0, -1.0), TRAY, 0.03) == ((0.0, -1.0), "")


def test_straight_into_a_wall_the_push_turns_away_from_it() -> None:
    got = free_direction((0.24, 0.0), 0.06, 0.06, 0.0, (1.0, 0.0), TRAY, 0.03)
    assert got is not None and got[0] == pytest.approx((-1.0, 0.0)) and "away" in got[1]


def test_the_blade_of_an_edge_push_comes_down_inside_the_tray() -> None:
    assert blade_inside((0.0, 0.10), (0.0, 1.0), TRAY)
    edge = 0.225 - WALL_MARGIN
    assert blade_inside((0.0, -edge + BLADE_BACK), (0.0, 1.0), TRAY)
    assert not blade_inside((0.0, -edge + BLADE_BACK - 0.001), (0.0, 1.0), TRAY)


def test_no_direction_when_the_blade_would_come_down_over_the_wall() -> None:
    # a box against the +y wall, pushed straight into it: only away from the wall has room for the box...
    centre, u = (0.0, 0.19), (0.0, 1.0)
    away = ((0.0, -1.0), "pushed away from the tray wall it lies against")
    assert free_direction(centre, 0.10, 0.06, 0.0, u, TRAY, 0.03) == away

    def behind(d: tuple[float, float]) -> bool:  # ...but its far edge, the contact, is at the wall
        return blade_inside((centre[0] - 0.03 * d[0], centre[1] - 0.03 * d[1]), d, TRAY)

    assert free_direction(centre, 0.10, 0.06, 0.0, u, TRAY, 0.03, behind) is None


def test_no_direction_when_the_region_fills_the_tray() -> None:
    assert free_direction((0.0, 0.0), 0.58, 0.43, 0.0, (1.0, 0.0), TRAY, 0.03) is None


def test_a_free_direction_always_has_the_room_asked_for() -> None:
    rng = random.Random(0)
    for _ in range(500):
        centre = (rng.uniform(-0.3, 0.3), rng.uniform(-0.24, 0.24))
        length, width = rng.uniform(0.02, 0.3), rng.uniform(0.005, 0.1)
        yaw = rng.uniform(-180.0, 180.0)
        a = rng.uniform(0.0, 2 * math.pi)
        u = (math.cos(a), math.sin(a))
        need = rng.uniform(0.01, 0.06)
        got = free_direction(centre, length, width, yaw, u, TRAY, need)
        if got is None:
            continue
        direction, note = got
        assert math.hypot(*direction) == pytest.approx(1.0)
        assert room(centre, length, width, yaw, direction, TRAY) >= need - 1e-12
        assert (note == "") == (direction == u)
