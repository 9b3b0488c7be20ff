"""The request builders with the Look's range image: picks and pushes follow the planners, the tool is
chosen by the plans' scores and the tool in the hand, what no tool can take is pushed (rule 4)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from heapseg.control import ActionRequest, Engine, RegionInfo, load_strategy
from heapseg.control.memory import Context
from heapseg.control.planners import Rejection
from heapseg.control.planners.heightmap import tray_points
from heapseg.control.planners.plans import MAX_SCORE
from heapseg.control.resolve import request_for, resolve
from heapseg.control.rules.tools import CHANGE_FACTOR
from heapseg.vocabulary import ActionKind, Tool
from perception.synthetic import Box, Cylinder

from ._staged import staged

ROOT = Path(__file__).resolve().parents[2]
GAP = 0.004
"""Blocks this far apart are seen apart."""


def row_of_three() -> list[Box]:
    """Three 6 x 8 x 5 cm blocks in a row along x: the middle one has neighbours across its 6 cm."""
    return [Box.resting(x, 0.0, (0.06, 0.08, 0.05)) for x in (-0.06 - GAP, 0.0, 0.06 + GAP)]


def nearest(regions: tuple[RegionInfo, ...], x: float = 0.0, y: float = 0.0) -> RegionInfo:
    return min(regions, key=lambda r: math.hypot(r.centroid[0] - x, r.centroid[1] - y))


def pick_request(
    strategy: str, tool_in_hand: str, objects: list[Box], x: float = 0.0, y: float = 0.0
) -> tuple[ActionRequest, RegionInfo]:
    s = load_strategy(ROOT / "strategies" / f"{strategy}.yaml")
    obs, _ = staged(objects, tool_in_hand)
    region = nearest(obs.regions, x, y)
    ctx = Context(state="DISPERSED", repeats=0, last=None, last_tool=None)
    return request_for(ActionKind.PICK, {"tool": "auto"}, s, obs, ctx, region), region


def test_a_block_between_two_others_is_gripped_across_its_free_axis() -> None:
    req, region = pick_request("strategy-1", Tool.GRIPPER, row_of_three())
    assert req.tool == Tool.GRIPPER
    # The jaws close along y (the free axis), not along x where the neighbours stand 4 mm away.
    closing = math.radians(req.yaw_deg + 90.0)
    assert abs(math.sin(closing)) > 0.99
    assert req.opening is not None and 0.08 < req.opening <= 0.16
    assert req.tip_z is not None and req.tip_z < region.centroid[2] - 0.004
    assert req.plan is not None and req.plan.best is not None
    assert any("rule 10: by the gripper by the plans" in n for n in req.notes)


def test_the_tool_in_the_hand_is_preferred_where_rule_10_allows_both() -> None:
    """With suction in the hand, the block's flat top is taken by suction: no tool change for a grasp
    that promises no more; with the bare gripper, by the gripper."""
    with_suction, _ = pick_request("strategy-1", Tool.SUCTION, row_of_three())
    with_gripper, _ = pick_request("strategy-1", Tool.GRIPPER, row_of_three())
    assert with_suction.tool == Tool.SUCTION and with_suction.normal is not None
    assert with_gripper.tool == Tool.GRIPPER
    assert any("the tool in the hand" in n for n in with_suction.notes)


def test_a_block_boxed_in_on_every_side_is_taken_by_suction() -> None:
    pitch = 0.06 + GAP
    blocks = [Box.resting(i * pitch, j * pitch, (0.06, 0.06, 0.05)) for i in (-1, 0, 1) for j in (-1, 0, 1)]
    req, region = pick_request("strategy-1", Tool.GRIPPER, blocks)
    assert req.tool == Tool.SUCTION
    assert req.point is not None and math.dist(req.point[:2], region.centroid[:2]) < 0.01
    assert any("no gripper plan" in n for n in req.notes)


def test_what_no_tool_can_take_is_pushed_not_picked() -> None:
    """Rule 4 with the planners: a 3 cm cube with a tall block 4 mm away on each side has neither a grasp
    (no finger fits beside it) nor a seal (the 4 cm cup overhangs its top): it is no pick target, and a
    strategy that displaces non-graspable objects pushes it."""
    cube = Box.resting(0.0, 0.0, (0.03, 0.03, 0.03))
    offset = 0.015 + GAP + 0.025
    tall = [
        Box.resting(x, y, (0.05, 0.05, 0.08))
        for x, y in ((offset, 0), (-offset, 0), (0, offset), (0, -offset))
    ]
    obs, _ = staged([cube, *tall])
    region = nearest(obs.regions)
    planner = obs.planner
    assert planner is not None
    grasp, seal = planner.grasp(region.id), planner.suction(region.id)
    assert grasp is not None and grasp.best is None
    assert seal is not None and seal.best is None and seal.why_not == Rejection.CUP_OVERHANGS
    engine = Engine(load_strategy(ROOT / "strategies/strategy-3.yaml"))
    engine.state = "DISPERSED"
    decision = engine.decide(obs)
    picks = [a for a in decision.alternatives if a.request is not None and a.request.kind == "pick"]
    assert all(a.request is not None and a.request.target_region != region.id for a in picks)
    assert any("rule 4" in n for a in picks if a.request for n in a.request.notes)
    # The push (disabled by rule 3 while a pick is enabled, so not resolved) would displace the cube first:
    # rule 4.
    push_transition = next(t for t in engine.strategy.outgoing("DISPERSED") if t.action == "push")
    ctx = Context(state="DISPERSED", repeats=0, last=None, last_tool=None)
    push, _ = resolve(push_transition, engine.strategy, obs, ctx)
    assert push is not None and push.target_region == region.id
    assert any("rule 4: displacing the top-most regions no tool can take first" in n for n in push.notes)


def test_a_push_contact_lies_on_the_objects_pixels_and_the_blade_comes_down_where_planned() -> None:
    """A box against the tray wall, pushed outward: the planned contact is a point of the box's outline,
    the push starts at the planned descent and travels the planned length, inside the tray."""
    box = Box.resting(0.2, 0.05, (0.08, 0.05, 0.05), yaw_deg=20.0)
    other = Box.resting(0.0, 0.0, (0.06, 0.06, 0.05))
    obs, look = staged([box, other])
    region = nearest(obs.regions, 0.2, 0.05)
    s = load_strategy(ROOT / "strategies/strategy-3.yaml")
    ctx = Context(state="OVERLAPPED", repeats=0, last=None, last_tool=None)
    req = request_for(ActionKind.PUSH, {"tool": "auto", "direction": "outward"}, s, obs, ctx, region)
    assert req.descent is not None and req.travel is not None and req.point is not None
    assert req.plan is not None and req.plan.best is not None
    # The contact is within a pixel or two of the region's seen pixels (its outline, not its box).
    pix = look.labels == region.id
    planner = obs.planner
    assert planner is not None
    x, y, _, valid = tray_points(planner.image)
    pts = np.stack([x[pix & valid], y[pix & valid]], axis=1)
    assert np.min(np.hypot(pts[:, 0] - req.point[0], pts[:, 1] - req.point[1])) < 0.006
    assert req.direction is not None
    end = (req.descent[0] + req.direction[0] * req.travel, req.descent[1] + req.direction[1] * req.travel)
    assert abs(end[0]) < 0.30 and abs(end[1]) < 0.225


def test_a_tube_against_the_wall_is_rolled_and_a_stop_would_name_it_with_each_tools_reason() -> None:
    """Nothing can take the tube against the wall: rule 4 names it (its shape and place, each tool's
    reason), so a stop says which object and why; the push that remains is a roll away from the wall."""
    radius, ws_x = 0.0185, 0.295
    x = -ws_x + radius + 0.004
    obs, _ = staged([Cylinder.lying(x, -0.22 + 0.01 + 0.0985, radius, 0.197, yaw_deg=90.0)])
    tube = nearest(obs.regions, x, -0.11)
    engine = Engine(load_strategy(ROOT / "strategies/strategy-2.yaml"))
    engine.state = "DISPERSED"
    decision = engine.decide(obs)
    picks = [a for a in decision.alternatives if a.label.startswith("pick") and a.weighed]  # above the push
    named = f"region {tube.id}, a tube at ({tube.centroid[0]:.2f}, {tube.centroid[1]:.2f}) m"
    assert picks and all(named in a.reason and str(Rejection.FINGER_ON_WALL) in a.reason for a in picks)
    assert decision.request.kind == ActionKind.PUSH and decision.request.rolls
    assert decision.request.direction is not None and decision.request.direction[0] > 0.99


def test_a_tool_whose_plan_could_not_win_is_not_planned() -> None:
    """Suction in the hand, on a block's flat top: the seal promises more than a grasp could after a tool
    change whatever its plan (a score is at most MAX_SCORE), so no grasp is planned; the choice is the one
    the grasp's plan would not have changed, and the note says what was not weighed."""
    s = load_strategy(ROOT / "strategies/strategy-1.yaml")
    obs, _ = staged(row_of_three(), Tool.SUCTION)
    region = nearest(obs.regions)
    planner = obs.planner
    assert planner is not None
    ctx = Context(state="DISPERSED", repeats=0, last=None, last_tool=None)
    req = request_for(ActionKind.PICK, {"tool": "auto"}, s, obs, ctx, region)
    seal = planner.suction(region.id)
    assert seal is not None and seal.score > MAX_SCORE * CHANGE_FACTOR
    assert req.tool == Tool.SUCTION and planner.plans == 1, "the seal alone was planned"
    assert any("gripper not planned (at most 0.70)" in n for n in req.notes), req.notes
    grasp = planner.grasp(region.id)  # planned now: it could not have won
    assert grasp is not None and grasp.score * CHANGE_FACTOR < seal.score
