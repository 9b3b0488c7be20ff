"""The planners on one Look: a push kept to separating pushes is not planned when no way sets the object
apart, and the short cut answers what the plan would."""

from __future__ import annotations

import pytest

from heapseg.control import Engine
from heapseg.control.planners import Rejection
from heapseg.control.planners.planner import Planner
from heapseg.episode.observe import observation
from heapseg.perception.look import perceive
from heapseg.vocabulary import Tool
from perception.synthetic import Box, Primitive, plate, render

from .._world import run, strategy
from ._staging import region_at

TOOLS = (Tool.PUSH_TOOL, Tool.SUCTION, Tool.GRIPPER)
DIRECTIONS = ((1.0, 0.0), (0.0, -1.0), None)


def planner(objects: list[Primitive]) -> Planner:
    image = render(objects)
    return Planner(image, perceive(image))


def boxed_in() -> list[Primitive]:
    """A 4 cm cube with a tall block 1 cm off each side: every way it goes it runs into one."""
    off = 0.02 + 0.01 + 0.03
    tall = [Box.resting(x, y, (0.06, 0.06, 0.08)) for x, y in ((off, 0), (-off, 0), (0, off), (0, -off))]
    return [Box.resting(0.0, 0.0, (0.04, 0.04, 0.04)), *tall]


def test_a_separating_push_of_an_object_no_way_frees_is_not_planned() -> None:
    p = planner(boxed_in())
    cube = region_at(p.look, 0.0, 0.0)
    for tool in TOOLS:
        plan = p.push(cube.id, (1.0, 0.0), tool, separating=True)
        assert plan is not None and plan.best is None and plan.why_not == Rejection.NOT_FREED
    assert p.plans == 0, "no tool's plan was made: the object's path alone says no"


def test_a_separating_push_of_an_object_something_lies_on_is_not_planned() -> None:
    """A flat lying on a box: a push or a drag of the box carries the flat along, so none is planned."""
    p = planner([Box.resting(0.0, 0.0, (0.10, 0.12, 0.04)), plate(0.03, 0.0, (0.10, 0.08, 0.004), z0=0.04)])
    box = min(p.look.regions, key=lambda r: r.centroid[2])
    assert p.look.graph.in_degree(box.id) == 1, "the Look sees the flat on the box"
    for tool in TOOLS:
        plan = p.push(box.id, (1.0, 0.0), tool, separating=True)
        assert plan is not None and plan.best is None and plan.why_not == Rejection.CARRIES
    drag = p.drag(box.id, None, separating=True)
    assert drag is not None and drag.best is None and drag.why_not == Rejection.CARRIES
    assert p.plans == 0
    shove = p.push(box.id, (-1.0, 0.0), Tool.PUSH_TOOL)
    assert shove is not None and shove.best is not None and not shove.best.frees


def shoved_only() -> list[Primitive]:
    """A 4 cm cube with blocks 5 mm off three sides and 4 cm off the fourth (-x): the closed fingers fit
    behind it and shove it along +x into the block ahead, which no separating push may do."""
    near, behind = 0.005, 0.04
    return [
        Box.resting(0.0, 0.0, (0.04, 0.04, 0.04)),
        Box.resting(0.02 + near + 0.03, 0, (0.06, 0.2, 0.06)),
        Box.resting(-(0.02 + behind + 0.03), 0, (0.06, 0.2, 0.06)),
        Box.resting(0, 0.02 + near + 0.02, (0.04, 0.04, 0.06)),
        Box.resting(0, -(0.02 + near + 0.02), (0.04, 0.04, 0.06)),
    ]


def test_a_shove_is_no_separating_push() -> None:
    p = planner(shoved_only())
    cube = region_at(p.look, 0.0, 0.0)
    plain = p.push(cube.id, (1.0, 0.0), Tool.GRIPPER)
    assert plain is not None and plain.best is not None and not plain.best.frees
    kept = p.push(cube.id, (1.0, 0.0), Tool.GRIPPER, separating=True)
    assert kept is not None and kept.best is None


@pytest.mark.parametrize(
    "objects",
    [
        boxed_in(),
        shoved_only(),
        [Box.resting(x, 0.0, (0.06, 0.08, 0.05)) for x in (-0.064, 0.0, 0.064)],
        [Box.resting(0.0, 0.0, (0.12, 0.12, 0.03)), Box.resting(0.03, 0.0, (0.05, 0.05, 0.04), z0=0.03)],
        [Box.resting(-0.05, 0.0, (0.10, 0.12, 0.04)), plate(0.0, 0.0, (0.14, 0.10, 0.004), z0=0.04)],
    ],
    ids=["boxed-in", "shoved", "row", "box-on-box", "flat-on-box"],
)
def test_the_short_cut_answers_what_the_separating_plan_would(objects: list[Primitive]) -> None:
    """For every region, pusher and direction: the best separating push with the short cut is the plan's."""
    image = render(objects)
    look = perceive(image)
    quick = Planner(image, look)
    for region in look.regions:
        for direction in DIRECTIONS:
            for tool in TOOLS:
                fast = quick.push(region.id, direction, tool, separating=True)
                slow = Planner(image, look).push(region.id, direction, tool)
                assert fast is not None and slow is not None
                assert fast.best == slow.separating.best, (region.id, direction, tool)
            fast = quick.drag(region.id, direction, separating=True)
            slow = Planner(image, look).drag(region.id, direction)
            assert fast is not None and slow is not None
            assert fast.best == slow.separating.best, (region.id, direction, "drag")


def test_the_decision_says_why_a_separating_push_of_a_covered_object_is_off() -> None:
    """Strategy 4's rule 7 push of the box a flat lies on: the alternative names the plan's reason (it said
    only "no region has room to be pushed")."""
    image = render(
        [Box.resting(0.0, 0.0, (0.10, 0.12, 0.04)), plate(0.03, 0.0, (0.10, 0.08, 0.004), z0=0.04)]
    )
    look = perceive(image)
    seen = observation(look, workspace=(0.30, 0.225), planner=Planner(image, look))
    s = strategy(
        """
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: push, args: {target: partially_visible, separates: true}, priority: 5}
          - {from: "@scene", action: stop}
        """
    )
    e = Engine(s)
    run(e, [(seen.scene, seen)])
    push = next(a for a in e.decide(seen).alternatives if a.label.startswith("push"))
    assert not push.enabled
    assert str(Rejection.CARRIES) in push.reason
