"""Resolving targets and push directions: the tray's walls, the remembered target, a failed push."""

from __future__ import annotations

from dataclasses import replace

import pytest

from heapseg.control import Engine, Observation

from ._world import box, flat, obs, run, strategy

TRAY = (0.30, 0.225)
"""Half sizes of the default tray floor inside its walls."""

OUTWARD = """
rules: {outermost_first: true, boxes_tubes_gripper_edges: true, no_repeat: {x: 3, tolerance: 0.08}}
params: {push_distance: 0.06}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: push, args: {tool: auto, target: outermost, direction: outward}}
  - {from: "@scene", action: stop, priority: -100}
  - {from: unable_to_push, action: look}
"""


def walled(o: Observation) -> Observation:
    return replace(o, workspace=TRAY)


def test_an_outward_push_against_a_wall_slides_along_it() -> None:
    e = Engine(strategy(OUTWARD))
    # the outermost box lies against the +y wall: outward (mostly +y) it has no room
    world = walled(obs("OVERLAPPED", [box(1), box(2, 0.05), box(3, 0.10, 0.19)], [(1, 2)]))
    run(e, [("OVERLAPPED", world)])
    req = e.decide(world).request
    assert req.kind == "push" and req.target_region == 3
    assert req.direction == pytest.approx((1.0, 0.0))
    assert "slid along the tray wall it lies against" in req.notes
    assert req.point == pytest.approx((0.10 - 0.05, 0.19, 0.05 - 0.02))  # the far edge opposite +x
    # without the walls known, the direction is the radial one (into the wall)
    bare = replace(world, workspace=None)
    assert e.decide(bare).request.direction[1] > 0.9


def test_a_region_with_no_room_is_no_push_target() -> None:
    e = Engine(strategy(OUTWARD))
    sheet = box(1, shape="flat", size=(0.58, 0.43, 0.004), z=0.004)  # fills the tray floor
    world = walled(obs("OVERLAPPED", [sheet, box(2, 0.05, 0.05, z=0.05)], [(2, 1)]))
    run(e, [("OVERLAPPED", world)])
    d = e.decide(world)
    assert d.request.kind == "push" and d.request.target_region == 2
    assert "no room to push a region against the tray walls" in d.request.notes
    alone = walled(obs("DISPERSED", [sheet]))
    d = e.decide(alone)
    assert d.request.kind == "stop"
    push = next(a for a in d.alternatives if a.label.startswith("push"))
    assert not push.enabled and "room" in push.reason


def test_an_edge_push_needs_room_for_its_blade_behind_the_object() -> None:
    """Pushed away from the wall it lies against, a box would need the blade between it and the wall: it is
    no edge-push target; a flat is pushed by suction at its centroid, which needs no room behind it."""
    s = strategy(OUTWARD.replace("outermost_first: true,", "outermost_first: true, flats_by_suction: true,"))
    e = Engine(s)
    against = box(2, 0.0, 0.19)  # the heap lies straight toward -y of it: outward is into the wall
    world = walled(obs("OVERLAPPED", [box(1), box(3, 0.0, 0.05), against], [(1, 3)]))
    run(e, [("OVERLAPPED", world)])
    req = e.decide(world).request
    assert req.target_region == 1 and "no room to push a region against the tray walls" in req.notes
    sheet = replace(flat(2, 0.0, 0.19), centroid=(0.0, 0.19, 0.05))
    world = walled(obs("OVERLAPPED", [box(1), box(3, 0.0, 0.05), sheet], [(1, 3)]))
    req = e.decide(world).request
    assert (req.target_region, req.tool, req.point) == (2, "suction", (0.0, 0.19, 0.05))
    assert req.direction == pytest.approx((0.0, -1.0))
    assert "pushed away from the tray wall it lies against" in req.notes


def test_the_last_target_is_the_nearest_region_not_the_outermost() -> None:
    s = strategy(
        """
        rules: {outermost_first: true, displace_non_graspable: true, no_repeat: {x: 3, tolerance: 0.08}}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {target: topmost}}
          - {from: unable_to_pick, action: push, args: {target: last}}
        """
    )
    e = Engine(s)
    # three regions within the tolerance of the picked one; region 2 is the outermost of them
    world = obs(
        "OVERLAPPED",
        [box(1), box(2, 0.06, topmost=False), box(3, -0.03, topmost=False)],
        [(1, 2), (1, 3)],
    )
    run(e, [("OVERLAPPED", world)])
    pick = e.decide(world)
    assert pick.request.target_region == 1
    e.advance(pick, "unable_to_pick", world)
    push = e.decide(world).request
    assert push.kind == "push" and push.target_region == 1


def test_after_a_failed_push_another_target_goes_first() -> None:
    e = Engine(strategy(OUTWARD))
    world = obs("OVERLAPPED", [box(1), box(2, 0.15), box(3, -0.10)], [(1, 2)])
    run(e, [("OVERLAPPED", world)])
    first = e.decide(world)
    assert first.request.target_region == 2
    e.advance(first, "unable_to_push", world)
    look = e.decide(world)
    assert look.request.kind == "look"
    e.advance(look, "OVERLAPPED", world)
    snap = e.snapshot()
    again = e.decide(world).request
    assert again.target_region == 3
    assert "a push failed on it: other regions first" in again.notes
    e.restore(snap)
    assert e.decide(world).request.target_region == 3
    # a push that does not fail clears the memory: outermost first again
    d = e.decide(world)
    e.advance(d, "OVERLAPPED", world)
    assert e.decide(world).request.target_region == 2


def test_get_tool_auto_fetches_the_last_rack_tool_never_the_bare_gripper() -> None:
    s = strategy(
        """
        rules: {flats_by_suction: true, boxes_tubes_gripper_edges: true}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {tool: auto, target: any}}
          - {from: [lost_tool, unable_to_pick], action: get_tool, args: {tool: auto}}
        """
    )
    e = Engine(s)
    parcel = obs("DISPERSED", [box(1)])
    run(e, [("DISPERSED", parcel)])
    assert e.decide(parcel).request.tool == "gripper"
    run(e, [("lost_tool", parcel)], parcel)  # a tool believed held fell off during a gripper pick
    assert e.decide(parcel).request.tool == "suction"  # no rack tool used yet: the suction tool
    sheet = obs("DISPERSED", [flat(2)])
    e2 = Engine(s)
    run(e2, [("DISPERSED", sheet), ("DISPERSED", parcel), ("unable_to_pick", parcel)])
    d = e2.decide(parcel)  # the flat's suction tool, not the parcel's bare gripper
    assert (d.request.kind, d.request.tool) == ("get_tool", "suction")


def test_failed_picks_are_not_repeated_the_same_way() -> None:
    """Rule 10's other tool for a target the gripper failed on, and another target before one that failed
    with the tool it would get again: every pick that failed since the last one that did not counts."""
    s = strategy(
        """
        rules:
          flats_by_suction: true
          boxes_tubes_gripper_edges: true
          topological_acquisition: true
          no_repeat: {x: 3, tolerance: 0.08}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {tool: auto, target: topmost}}
          - {from: unable_to_pick, action: pick, args: {tool: auto, target: topmost}}
        """
    )
    e = Engine(s)
    world = obs("DISPERSED", [box(1, z=0.10), box(2, 0.2, z=0.08)])
    run(e, [("DISPERSED", world)])
    tried = []
    for _ in range(4):
        d = e.decide(world)
        tried.append((d.request.target_region, d.request.tool))
        e.advance(d, "unable_to_pick", world)
    assert tried == [(1, "gripper"), (1, "suction"), (2, "gripper"), (2, "suction")]
    d = e.decide(world)  # every way failed: rule 2 order again
    assert d.request.target_region == 1
    snap = e.snapshot()
    e.restore(snap)
    assert e.decide(world).request == d.request
    e.advance(d, "DISPERSED", world)  # a pick that did not fail: the slate is clean
    assert (e.decide(world).request.target_region, e.decide(world).request.tool) == (1, "gripper")


def test_a_pick_that_dropped_its_object_back_is_not_repeated_the_same_way() -> None:
    s = strategy(
        """
        rules: {boxes_tubes_gripper_edges: true, no_repeat: {x: 3, tolerance: 0.08}}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {tool: auto, target: topmost}}
          - {from: lost_object_above_workspace, action: look}
        """
    )
    e = Engine(s)
    world = obs("UNSTABLE", [box(1)])
    run(e, [("UNSTABLE", world)])
    first = e.decide(world)
    assert first.request.tool == "gripper"
    e.advance(first, "lost_object_above_workspace", world)  # it slipped out of the jaws over the heap
    run(e, [("UNSTABLE", world)], world)  # look again
    again = e.decide(world).request
    assert (again.target_region, again.tool) == (1, "suction")
