"""The push planner on staged range images: contact on the object's edge, a free descent, a clearing push."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from heapseg.control.geometry import edge_point
from heapseg.control.model import RegionInfo
from heapseg.control.planners import DEFAULT_HAND, DEFAULT_PARAMS, Rejection, plan_push
from heapseg.control.planners.drag import plan_drag
from heapseg.control.planners.roll import plan_roll, rollable
from heapseg.vocabulary import Tool
from perception.synthetic import Box, Cylinder, plate

from ._staging import region_at, stage

WS_X, WS_Y = 0.295, 0.22
"""The staged workspace's half sizes (`Workspace.centred(0.60, 0.45)`)."""


def box_frame(x: float, y: float, yaw_deg: float, point: tuple[float, ...]) -> tuple[float, float]:
    """`point` in the frame of a box at (x, y) turned by `yaw_deg`: (along its L, across it)."""
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    dx, dy = point[0] - x, point[1] - y
    return dx * c + dy * s, -dx * s + dy * c


def test_the_contact_on_a_tube_at_an_angle_is_on_its_silhouette_not_its_box() -> None:
    """A 30 cm tube at 30 degrees pushed along +x: the blade meets it on its barrel, where the bounding box's
    extent (the resolver's `edge_point`) lies centimetres short of it."""
    scene, look = stage([Cylinder.lying(0.0, 0.0, 0.025, 0.30, yaw_deg=30.0)])
    tube = max(look.regions, key=lambda r: r.pixels)
    plan = plan_push(scene, tube.id, (1.0, 0.0))
    ahead = next(c for c in plan.candidates if c.direction == (1.0, 0.0) and c.feasible)
    along, across = box_frame(0.0, 0.0, 30.0, ahead.contact)
    # On the barrel's outline: within its length, at its radius from the axis (or on an end cap).
    on_barrel = abs(along) <= 0.15 + 0.004 and abs(abs(across) - 0.025) <= 0.004
    on_cap = abs(abs(along) - 0.15) <= 0.004 and abs(across) <= 0.025 + 0.004
    assert on_barrel or on_cap
    info = RegionInfo(tube.id, "tube", tube.centroid, tube.size, tube.yaw_deg)
    old_along, old_across = box_frame(0.0, 0.0, 30.0, edge_point(info, (1.0, 0.0)))
    assert abs(abs(old_across) - 0.025) > 0.01 and abs(old_along) < 0.15  # off the barrel, inside its length


def test_a_block_in_a_row_is_pushed_out_of_the_row() -> None:
    """The middle of three blocks 4 mm apart along x, pushed along +y: clear of its neighbours after about
    its own 8 cm plus the separation; the lane beside the 8 cm blade holds the neighbours."""
    gap = 0.004
    scene, look = stage([Box.resting(x, 0.0, (0.06, 0.08, 0.05)) for x in (-0.06 - gap, 0.0, 0.06 + gap)])
    middle = region_at(look, 0.0, 0.0)
    best = plan_push(scene, middle.id, (0.0, 1.0)).best
    assert best is not None
    assert best.clean
    assert abs(math.degrees(math.atan2(best.direction[1], best.direction[0])) - 90.0) < 21.0
    assert best.separation >= DEFAULT_PARAMS.separation
    assert 0.08 <= best.length <= 0.08 + DEFAULT_PARAMS.separation + 0.015
    assert best.contact[1] < -0.035  # on its back face


def test_the_blade_never_comes_down_between_a_box_and_the_wall_it_lies_against() -> None:
    scene, look = stage([Box.resting(WS_X - 0.04 - 0.003, 0.0, (0.08, 0.06, 0.05))])
    plan = plan_push(scene, look.regions[0].id, (-1.0, 0.0))
    away = [c for c in plan.candidates if c.direction[0] < -0.99]
    assert away and all(c.rejection is Rejection.BLADE_ON_WALL for c in away)
    best = plan.best
    assert best is not None
    assert best.direction[0] > -0.5  # slid along the wall or pushed back from the side, not from behind


def test_the_blade_comes_down_past_a_low_neighbour_behind_or_over_a_lower_one() -> None:
    """A low bar 1 cm behind a 6 cm box (along the push): 2.5 cm tall, the blade's edge (1.8 cm up, 1.2 cm
    under the box's mid-height) would land on it at the nearest setbacks, so it comes down beyond it; 1.2
    cm tall, the blade passes over it and comes down at one of the nearest setbacks."""
    box = Box.resting(0.0, 0.0, (0.06, 0.06, 0.06))
    for height, past in ((0.025, True), (0.012, False)):
        bar = Box.resting(-0.03 - 0.01 - 0.006, 0.0, (0.012, 0.10, height))
        scene, look = stage([box, bar])
        plan = plan_push(scene, region_at(look, 0.0, 0.0).id, (1.0, 0.0))
        ahead = next(c for c in plan.candidates if c.direction == (1.0, 0.0) and c.feasible)
        assert ahead.descent[2] > 0.012 + DEFAULT_PARAMS.height_tolerance
        beyond = ahead.descent[0] < -0.03 - 0.01 - 0.012 - DEFAULT_HAND.blade_half[0]
        assert beyond is past
        if not past:
            near = DEFAULT_PARAMS.setbacks[1]  # the nearest setbacks (the box's side blurs by a cell)
            assert ahead.descent[0] > -0.03 - near - DEFAULT_HAND.blade_half[0] - 0.004


def test_a_flat_is_too_low_for_the_blade() -> None:
    scene, look = stage([plate(0.0, 0.0, (0.15, 0.10, 0.004))])
    plan = plan_push(scene, look.regions[0].id, (1.0, 0.0))
    assert plan.best is None
    assert plan.why_not == Rejection.TOO_LOW.value


def test_without_a_direction_every_way_is_weighed() -> None:
    scene, look = stage([Box.resting(0.05, 0.0, (0.06, 0.06, 0.05))])
    plan = plan_push(scene, look.regions[0].id)
    directions = {(round(c.direction[0], 6), round(c.direction[1], 6)) for c in plan.candidates}
    assert len(directions) == DEFAULT_PARAMS.push_directions
    assert plan.best is not None and plan.best.clean


@settings(max_examples=20, deadline=None)
@given(
    x=st.floats(-0.24, 0.24),
    y=st.floats(-0.17, 0.17),
    yaw=st.floats(-90.0, 90.0),
    heading=st.floats(-180.0, 180.0),
)
@example(x=0.0, y=-0.16796875, yaw=-40.0, heading=0.0)  # a contact 4.08 mm off a 40-degree side
@example(x=-0.24, y=0.0, yaw=28.0, heading=0.0)  # 4.43 mm: a shadow cell of the ring, on the far side
def test_a_push_touches_the_object_and_keeps_it_in_the_tray(
    x: float, y: float, yaw: float, heading: float
) -> None:
    """Anywhere in the tray, any way asked: the contact is a point of the object's outline, the blade comes
    down clear of it, and the pushed object stays inside the walls (no nearer them than the margin, or
    than it was)."""
    size = (0.08, 0.05, 0.05)
    scene, look = stage([Box.resting(x, y, size, yaw_deg=yaw)])
    region = max(look.regions, key=lambda r: r.pixels)
    u = (math.cos(math.radians(heading)), math.sin(math.radians(heading)))
    plan = plan_push(scene, region.id, u)
    slack = scene.heightmap.cell * (1 + math.sqrt(0.5))  # a cell of blur, half a cell's diagonal of raster
    # The object's cells take in the ring of no-return cells round its region (`PlanningScene.target`):
    # on the side away from the camera that ring lies in its shadow, a cell beyond its outline.
    beyond = slack + scene.heightmap.cell
    for c in plan.candidates:
        along, across = box_frame(x, y, yaw, c.contact)
        assert abs(along) <= size[0] / 2 + beyond and abs(across) <= size[1] / 2 + beyond
        assert abs(along) >= size[0] / 2 - slack or abs(across) >= size[1] / 2 - slack
    already = wall_margin(scene.target(region.id, 0.01).edge)
    for c in plan.candidates:
        if not c.feasible:
            continue
        blade_along, blade_across = box_frame(x, y, yaw, c.descent)
        outside = max(abs(blade_along) - size[0] / 2, abs(blade_across) - size[1] / 2)
        assert (
            outside >= DEFAULT_HAND.blade_half[0]
        )  # the blade's centre clears the box by its half thickness
        after = wall_margin(np.array(c.moved))
        assert after >= min(DEFAULT_PARAMS.wall_margin, already) - slack


def wall_margin(points: np.ndarray) -> float:
    """The least distance of plan points (N, 2) to the workspace's sides."""
    return float(np.minimum(WS_X - np.abs(points[:, 0]), WS_Y - np.abs(points[:, 1])).min())


def test_a_tube_against_the_wall_in_a_corner_is_rolled_away_from_the_wall() -> None:
    """A tube lying along the -x wall, 4 mm from it, one end near the -y wall: no blade fits behind it any
    way, so it is rolled: the pusher lands on its top, on the wall's side of the crown, and goes +x."""
    radius = 0.0185
    x = -WS_X + radius + 0.004
    scene, look = stage([Cylinder.lying(x, -WS_Y + 0.01 + 0.0985, radius, 0.197, yaw_deg=90.0)])
    tube = max(look.regions, key=lambda r: r.pixels)
    edge = plan_push(scene, tube.id)
    assert edge.best is None
    plan = plan_roll(scene, tube.id, tool=Tool.PUSH_TOOL)
    best = plan.best
    assert best is not None and best.rolls
    assert best.direction[0] > 0.99  # away from the wall, across the axis
    assert x - radius < best.descent[0] < x  # on its top, on the wall's side of the crown
    assert 2 * radius * 0.75 < best.descent[2] < 2 * radius  # on the tube, not on the floor behind it
    assert best.length >= DEFAULT_PARAMS.min_push
    assert best.length >= 0.04  # far enough for a finger to get behind it next
    asked_outward = plan_roll(scene, tube.id, (-1.0, 0.0), Tool.PUSH_TOOL).best  # into the wall
    assert asked_outward is not None and asked_outward.direction[0] > 0.99
    # The closed fingers are 2.4 cm thick along the push: between the crown and the wall they do not fit.
    fingers = plan_roll(scene, tube.id, tool=Tool.GRIPPER)
    assert fingers.best is None and any(c.rejection is Rejection.NO_LANDING for c in fingers.candidates)
    # The planner falls back to the roll only where no edge push exists, and says which it is.
    assert plan_push(scene, tube.id, tool=Tool.PUSH_TOOL).best is None


def test_a_box_is_never_rolled() -> None:
    scene, look = stage([Box.resting(-WS_X + 0.03 + 0.004, 0.0, (0.06, 0.10, 0.05))])
    assert not rollable(scene, look.regions[0].id)


def test_a_tube_is_pushed_below_its_axis_on_the_tray_and_on_a_box() -> None:
    """A 4 cm tube seen from above shows an H of about 2.4 cm: the blade's edge goes under its axis (its
    height is its diameter, which its width shows), not over it where the blade rides up its barrel."""
    radius = 0.02
    for support in (None, Box.resting(0.0, 0.0, (0.20, 0.20, 0.03))):
        z0 = 0.0 if support is None else 0.03
        tube_shape = Cylinder.lying(0.0, 0.0, radius, 0.16, z0=z0)
        scene, look = stage([tube_shape] if support is None else [support, tube_shape])
        tube = next(r for r in look.regions if r.shape == "tube")
        best = plan_push(scene, tube.id, (0.0, 1.0)).best
        assert best is not None
        assert best.descent[2] < z0 + radius  # the blade's edge under the axis
        assert abs(best.contact[2] - (z0 + radius)) < 0.006  # it meets the barrel about its equator


def test_a_flat_across_two_boxes_is_dragged_off_them_not_onto_more_of_them() -> None:
    """A 14 x 10 cm flat lying across two boxes (20 x 12 cm together), dragged with +x asked: along x no
    length within reach takes it off (the seen part of the boxes alone made any slide look like one), so
    the drag turns and takes it off across them."""
    boxes = [Box.resting(-0.05, 0.0, (0.10, 0.12, 0.04)), Box.resting(0.051, 0.0, (0.10, 0.12, 0.04))]
    scene, look = stage([*boxes, plate(0.0, 0.0, (0.14, 0.10, 0.004), z0=0.04)])
    flat = region_at(look, 0.0, 0.0)
    best = plan_drag(scene, flat.id, (1.0, 0.0)).best
    assert best is not None
    dx, dy = best.length * best.direction[0], best.length * best.direction[1]
    off_x = abs(dx) - 0.07 >= 0.101
    off_y = abs(dy) - 0.05 >= 0.06
    assert off_x or off_y


def test_a_box_pushed_off_another_is_promised_free_only_clear_of_what_it_lay_on() -> None:
    """A box on a wider, low one near its +x side, pushed +x: it comes off and lands on the tray, so the room
    the plan promises round it there counts the box it lay on (lower than its underside while it lay on it,
    level with it once down). The plan stopped it just off the edge, against the lower box, as free."""
    under = Box.resting(0.0, 0.0, (0.12, 0.12, 0.03))
    scene, look = stage([under, Box.resting(0.03, 0.0, (0.05, 0.05, 0.04), z0=0.03)])
    top = region_at(look, 0.03, 0.0)
    plan = plan_push(scene, top.id, (1.0, 0.0))
    frees = [c for c in plan.candidates if c.feasible and c.frees]
    assert frees, "some push sets it apart (the tray is free all round)"
    slack = scene.heightmap.cell * (1 + math.sqrt(0.5))
    for c in frees:
        outline = np.array(c.moved)
        gap = np.hypot(
            np.maximum(np.abs(outline[:, 0]) - 0.06, 0), np.maximum(np.abs(outline[:, 1]) - 0.06, 0)
        )
        assert gap.min() >= DEFAULT_PARAMS.separation - slack, (c.direction, c.length, gap.min())
    separating = plan.separating
    assert separating.best is not None and separating.best.frees
    assert separating.best.score == max(c.score for c in frees)


def test_a_plan_kept_to_separating_pushes_rejects_the_shoves() -> None:
    """A box with another 1 cm ahead: pushed that way it only shoves its neighbour, so kept to the pushes
    that set it apart the plan has none that way, each feasible shove rejected as NOT_FREED."""
    row = [Box.resting(x, 0.0, (0.06, 0.06, 0.05)) for x in (0.0, 0.07)]
    scene, look = stage(row)
    middle = region_at(look, 0.0, 0.0)
    plan = plan_push(scene, middle.id, (1.0, 0.0))
    along = [c for c in plan.candidates if c.direction == (1.0, 0.0) and c.feasible]
    assert along and not any(c.frees for c in along), "along the row every push shoves the next box"
    kept = plan.separating
    assert len(kept.candidates) == len(plan.candidates)
    for before, after in zip(plan.candidates, kept.candidates, strict=True):
        if before.feasible and not before.frees:
            assert after.rejection is Rejection.NOT_FREED
        else:
            assert after == before
    assert kept.best is None or kept.best.frees


def test_a_box_with_another_on_it_is_never_promised_free() -> None:
    """A 5 cm box on the middle of a wider, low one: pushed, the lower box carries it along (it rests on it
    by friction), so no push of the lower box, any way, promises to leave it apart; it may still be shoved."""
    under = Box.resting(0.0, 0.0, (0.12, 0.12, 0.03))
    scene, look = stage([under, Box.resting(0.0, 0.0, (0.05, 0.05, 0.04), z0=0.03)])
    low = min(look.regions, key=lambda r: r.centroid[2])  # the wide box's ring round the small one
    high = max(look.regions, key=lambda r: r.centroid[2])
    assert look.graph.has_edge(high.id, low.id), "the Look sees the small box on the wide one"
    plan = plan_push(scene, low.id, None)
    feasible = [c for c in plan.candidates if c.feasible]
    assert feasible, "the wide box can still be pushed"
    assert not any(c.frees or c.separation > 0.0 for c in feasible)
    assert plan.separating.best is None


def test_a_flat_on_the_end_of_a_tube_is_dragged_off_all_of_it_not_only_its_seen_part() -> None:
    """A 12 cm flat over the last 6 cm of a 16 cm tube: the tube goes on under it, in line with its seen
    part, so a drag that promises to set the flat apart takes every part of it off the whole tube (the
    seen part alone let a 2 cm drag look like one)."""
    tube = Cylinder.lying(-0.02, 0.0, 0.015, 0.16)
    scene, look = stage([tube, plate(0.06, 0.0, (0.12, 0.12, 0.003), z0=0.03)])
    flat = next(r for r in look.regions if r.shape == "flat")
    plan = plan_drag(scene, flat.id, None)
    frees = [c for c in plan.candidates if c.feasible and c.frees]
    assert frees, "some drag sets it apart (the tray is free all round)"
    grid = np.stack(np.meshgrid(np.linspace(0.0, 0.12, 25), np.linspace(-0.06, 0.06, 25)), -1).reshape(-1, 2)
    slack = scene.heightmap.cell
    for c in frees:
        moved = grid + c.length * np.asarray(c.direction)
        on_tube = (np.abs(moved[:, 0] + 0.02) < 0.08 - slack) & (np.abs(moved[:, 1]) < 0.015 - slack)
        assert not on_tube.any(), (c.direction, c.length)
