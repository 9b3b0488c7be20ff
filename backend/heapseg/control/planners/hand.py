"""The hand's geometry as the planners see it: fingers, palm, suction cup, push blade and reach.

The values are the cell's constants, copied (the planners import nothing of the cell, hence no MuJoCo);
`tests/control/planners/test_hand.py` checks that they agree with the cell's. Hand frame: x along the
fingers' length (the hand's yaw), y the jaws' closing axis, z up; lengths in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class HandGeometry:
    """What of the hand and its tools can collide, and where the arm reaches."""

    finger_half: tuple[float, float] = (0.012, 0.005)
    """Half length (hand x) and half thickness (hand y) of a finger: `cell.robot.FINGER_HALF`. A finger's
    inner face is the jaw face; the finger lies outside it."""
    finger_length: float = 0.09
    """`cell.robot.FINGER_LENGTH`: the palm's underside is this far above the fingertips."""
    palm_half: tuple[float, float] = (0.025, 0.095)
    """Half sizes (hand x, hand y) of the palm box `hand:palm` in `cell.robot.add_robot`."""
    max_opening: float = 0.16
    """`cell.config.RobotConfig.max_opening`: the widest the jaws open."""
    cup_radius: float = 0.02
    """`cell.tools.CUP_RADIUS`."""
    blade_half: tuple[float, float, float] = (0.004, 0.04, 0.015)
    """`cell.tools.BLADE_HALF`: thickness (along the push), width (across it), height of the push blade."""
    tool_length: float = 0.16
    """`cell.tools.TOOL_LENGTH`: from the hand's mount down to a tool's tip (the cup's face, the blade's
    edge)."""
    finger_tip: float = 0.11
    """`cell.robot.FINGER_TIP`: from the mount down to the fingertips."""
    handle_width: float = 0.024
    """`cell.tools.HANDLE_WIDTH`: the opening of the jaws closed on a tool's handle."""
    reach_base: tuple[float, float] = (0.0, 0.0)
    reach_radius: float = 0.56
    reach_z: tuple[float, float] = (-0.005, 0.60)
    """`cell.config.RobotConfig` reach envelope: horizontal radius around the base, tip height range."""
    floor_clearance: float = 0.008
    """`actions.pick.FLOOR_CLEARANCE`: the fingertips stop this far above the tray floor."""

    @property
    def finger_above_tool_tip(self) -> float:
        """How far the fingertips (closed on a tool's handle) are above the tool's tip."""
        return self.tool_length - self.finger_tip

    @property
    def palm_above_tool_tip(self) -> float:
        """How far the palm's underside is above a held tool's tip."""
        return self.tool_length - (self.finger_tip - self.finger_length)

    def reachable(self, x: float, y: float, tip_z: float) -> bool:
        """Whether a tip can be put at (x, y, tip_z), as `cell.robot.Robot.reachable` decides."""
        bx, by = self.reach_base
        lo, hi = self.reach_z
        return (x - bx) ** 2 + (y - by) ** 2 <= self.reach_radius**2 and lo <= tip_z <= hi

    def reachable_all(self, xy: NDArray[np.float64], tip_z: NDArray[np.float64] | float) -> NDArray[np.bool_]:
        """`reachable` for many plan points (N, 2) at once."""
        lo, hi = self.reach_z
        r2 = ((xy - np.asarray(self.reach_base)) ** 2).sum(axis=-1)
        z = np.asarray(tip_z, np.float64)
        return np.asarray((r2 <= self.reach_radius**2) & (z >= lo) & (z <= hi))


DEFAULT_HAND = HandGeometry()
