"""The grasp planner on staged range images: free axes, walls, neighbours, shapes the jaws cannot take."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heapseg.control.planners import Rejection, plan_grasp, plan_suction
from heapseg.control.planners.clearance import unit_axes
from perception.synthetic import Box, Cylinder, plate

from ._staging import region_at, stage

GAP = 0.004
"""Blocks this far apart are seen apart (1 mm apart the Look sees one block: the cell's packed scenes)."""


WIDTH_EXCESS = 0.009
"""The seen width is an upper bound: the object's outermost cells, a cell's width, its unlabelled sides and
the sliver of floor its far side hides."""


def closing_axis_deg(yaw_deg: float) -> float:
    """Direction the jaws close along, in [0, 180)."""
    return (yaw_deg + 90.0) % 180.0


def axis_difference(a: float, b: float) -> float:
    d = abs(a - b) % 180.0
    return min(d, 180.0 - d)


def row_of_three() -> list[Box]:
    """Three 6 x 8 x 5 cm blocks in a row along x, GAP apart: the middle one has neighbours across 6 cm."""
    return [Box.resting(x, 0.0, (0.06, 0.08, 0.05)) for x in (-0.06 - GAP, 0.0, 0.06 + GAP)]


def test_a_block_between_two_others_is_gripped_across_its_free_axis() -> None:
    scene, look = stage(row_of_three())
    middle = region_at(look, 0.0, 0.0)
    plan = plan_grasp(scene, middle.id)
    assert plan.best is not None
    # Its neighbours are along x: the jaws close along y, across the 8 cm, with both fingers on free floor.
    assert axis_difference(closing_axis_deg(plan.best.yaw_deg), 90.0) < 1.0
    assert 0.08 - 0.002 <= plan.best.width <= 0.08 + WIDTH_EXCESS
    assert plan.best.opening <= 0.16
    assert math.hypot(*plan.best.centre[:2]) < 0.01
    # Closing along x, across the 6 cm, would put a finger on a neighbour.
    across = [c for c in plan.candidates if axis_difference(closing_axis_deg(c.yaw_deg), 0.0) < 1.0]
    assert across and all(c.rejection is Rejection.FINGER_ON_OBJECT for c in across)


def test_a_block_boxed_in_on_every_side_has_no_grasp_but_suction_takes_it() -> None:
    """The middle of a 3 x 3 grid: no finger fits anywhere, so there is no gripper grasp (not a blind try);
    its top is flat and wide, so the suction planner seals on it."""
    pitch = 0.06 + GAP
    blocks = [Box.resting(i * pitch, j * pitch, (0.06, 0.06, 0.05)) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    scene, look = stage(blocks)
    middle = region_at(look, 0.0, 0.0)
    plan = plan_grasp(scene, middle.id)
    assert plan.best is None
    assert plan.score == 0.0
    assert plan.why_not == Rejection.FINGER_ON_OBJECT.value
    seal = plan_suction(scene, middle.id)
    assert seal.best is not None and seal.best.seal > 0.8


def test_a_grasp_whose_finger_would_land_on_the_wall_is_rejected() -> None:
    """A block 2 mm from the tray wall, its 8 cm side along the wall: closing across the wall is rejected
    for the wall; closing along it is the plan."""
    ws_x = 0.295
    box = Box.resting(ws_x - 0.04 - 0.002, 0.0, (0.08, 0.06, 0.05))
    scene, look = stage([box])
    region = look.regions[0]
    plan = plan_grasp(scene, region.id)
    toward_wall = [c for c in plan.candidates if axis_difference(closing_axis_deg(c.yaw_deg), 0.0) < 1.0]
    assert toward_wall and all(c.rejection is Rejection.FINGER_ON_WALL for c in toward_wall)
    assert plan.best is not None
    assert axis_difference(closing_axis_deg(plan.best.yaw_deg), 90.0) < 1.0
    for finger in plan.best.fingers:
        assert max(x for x, _ in finger) <= ws_x


def test_a_lone_box_is_gripped_across_its_width_at_its_centroid() -> None:
    scene, look = stage([Box.resting(-0.05, 0.04, (0.10, 0.05, 0.04), yaw_deg=25.0)])
    plan = plan_grasp(scene, look.regions[0].id)
    best = plan.best
    assert best is not None
    assert axis_difference(best.yaw_deg, 25.0) < 1.0
    assert 0.05 - 0.002 <= best.width <= 0.05 + WIDTH_EXCESS
    assert math.hypot(best.centre[0] + 0.05, best.centre[1] - 0.04) < 0.006
    assert best.tip_z == pytest.approx(0.04 - 0.75 * 0.04, abs=0.003)
    assert best.score > 0.9
    assert 0.0 <= best.score <= 1.0 and all(0.0 <= c.score <= 1.0 for c in plan.candidates)


def test_the_finger_footprints_lie_outside_the_object_at_the_opening() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.09, 0.05, 0.04))])
    best = plan_grasp(scene, look.regions[0].id).best
    assert best is not None
    _, n = unit_axes(best.yaw_deg)
    centre = np.array(best.centre[:2])
    inner = [min(abs(float((np.array(p) - centre) @ n)) for p in finger) for finger in best.fingers]
    assert inner == pytest.approx([best.opening / 2] * 2, abs=1e-6)
    assert best.opening / 2 >= 0.025 + 0.006 - 1e-6


def test_a_tube_is_gripped_across_its_axis() -> None:
    scene, look = stage([Cylinder.lying(0.0, 0.0, 0.025, 0.20, yaw_deg=30.0)])
    tube = max(look.regions, key=lambda r: r.pixels)
    best = plan_grasp(scene, tube.id).best
    assert best is not None
    assert axis_difference(closing_axis_deg(best.yaw_deg), 120.0) < 1.0
    assert 0.05 - 0.004 <= best.width <= 0.05 + WIDTH_EXCESS
    assert best.tip_z < 0.025 + 0.002  # below the axis: the widest point


def test_a_flat_on_the_tray_is_too_thin_for_the_jaws() -> None:
    scene, look = stage([plate(0.0, 0.0, (0.15, 0.10, 0.004))])
    plan = plan_grasp(scene, look.regions[0].id)
    assert plan.best is None
    assert {c.rejection for c in plan.candidates} == {Rejection.TOO_THIN}


def test_a_box_wider_than_the_jaws_either_way_is_refused() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.20, 0.17, 0.05))])
    plan = plan_grasp(scene, look.regions[0].id)
    assert plan.best is None
    assert plan.why_not == Rejection.TOO_WIDE.value


def test_the_palm_keeps_clear_of_a_taller_neighbour() -> None:
    """A low block beside a 15 cm tower, 5 cm apart along the jaws' closing axis: the fingers fit, but the
    palm (9 cm above the fingertips, 9.5 cm either side) would hit the tower, so the jaws close the other
    way."""
    low = Box.resting(0.0, 0.0, (0.05, 0.05, 0.02))
    tower = Box.resting(0.0, 0.025 + 0.05 + 0.03, (0.06, 0.06, 0.15))
    scene, look = stage([low, tower])
    block = region_at(look, 0.0, 0.0)
    plan = plan_grasp(scene, block.id)
    along_y = [c for c in plan.candidates if axis_difference(closing_axis_deg(c.yaw_deg), 90.0) < 1.0]
    assert along_y and all(c.rejection is Rejection.PALM_BLOCKED for c in along_y)
    assert plan.best is not None
    assert axis_difference(closing_axis_deg(plan.best.yaw_deg), 0.0) < 1.0


def test_a_neighbour_level_with_the_fingertips_is_in_their_way() -> None:
    """The fingertips stop 3.75 cm below a 5 cm box's top (1.25 cm up). A slab beside it, where a finger
    comes down, blocks that finger when its top is level with the fingertips (1.2 cm), not when it lies
    well below them (6 mm): the finger lands on the first, and clears the second. In the cell a finger once
    came down onto a neighbour 0.7 mm under the tip and the jaws reported themselves blocked."""
    box = Box.resting(0.0, 0.0, (0.08, 0.05, 0.05))
    for height, blocked in ((0.012, True), (0.006, False)):
        slab = Box.resting(0.0, 0.025 + 0.008 + 0.015, (0.08, 0.03, height))
        scene, look = stage([box, slab])
        plan = plan_grasp(scene, region_at(look, 0.0, 0.0).id)
        across = [c for c in plan.candidates if axis_difference(closing_axis_deg(c.yaw_deg), 90.0) < 1.0]
        assert across
        assert all(c.rejection is Rejection.FINGER_ON_OBJECT for c in across) is blocked
