"""The planners' copy of the hand's geometry agrees with the cell's, and the grasp depth with the pick's."""

from __future__ import annotations

import pytest

from heapseg.actions import pick
from heapseg.cell.build import robot, tools
from heapseg.cell.build.spec import build_spec
from heapseg.cell.config import CellConfig, RobotConfig
from heapseg.control.planners import DEFAULT_HAND, HandGeometry
from heapseg.control.planners.grasp import grasp_depth


def test_constants_agree_with_the_cell() -> None:
    hand, rc = DEFAULT_HAND, RobotConfig()
    assert hand.finger_half == robot.FINGER_HALF
    assert hand.finger_length == robot.FINGER_LENGTH
    assert hand.finger_tip == pytest.approx(robot.FINGER_TIP)
    assert hand.max_opening == rc.max_opening
    assert hand.cup_radius == tools.CUP_RADIUS
    assert hand.blade_half == tools.BLADE_HALF
    assert hand.tool_length == tools.TOOL_LENGTH
    assert hand.handle_width == tools.HANDLE_WIDTH
    assert (hand.reach_base, hand.reach_radius, hand.reach_z) == (rc.base, rc.reach_radius, rc.reach_z)
    assert hand.floor_clearance == pick.FLOOR_CLEARANCE


def test_palm_and_blade_agree_with_the_built_model() -> None:
    spec, _ = build_spec(CellConfig(), [])
    palm = spec.geom("hand:palm")
    assert tuple(palm.size[:2]) == pytest.approx(DEFAULT_HAND.palm_half)
    blade = spec.geom("tool:push_tool:blade")
    assert tuple(blade.size) == pytest.approx(DEFAULT_HAND.blade_half)


@pytest.mark.parametrize(
    ("height", "width", "tube"),
    [(0.05, 0.06, False), (0.004, 0.1, False), (0.2, 0.1, False), (0.03, 0.05, True), (0.05, 0.03, True)],
)
def test_grasp_depth_is_the_picks(height: float, width: float, tube: bool) -> None:
    plan = {"height": height, "width": width, "tube": 1.0 if tube else 0.0}
    assert grasp_depth(height, width, tube) == pytest.approx(pick.grasp_depth(plan))


def test_reach_matches_the_robots_rule() -> None:
    hand = HandGeometry(reach_radius=0.5, reach_z=(0.0, 0.3))
    assert hand.reachable(0.3, 0.39, 0.1)
    assert not hand.reachable(0.3, 0.41, 0.1)  # 0.5006 m out
    assert not hand.reachable(0.0, 0.0, -0.001)
    import numpy as np

    xy = np.array([[0.3, 0.39], [0.3, 0.41], [0.0, 0.0]])
    assert hand.reachable_all(xy, np.array([0.1, 0.1, -0.001])).tolist() == [True, False, False]
