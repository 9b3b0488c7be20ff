"""The hand's geometry as the planners see it: fingers, palm, suction cup, push blade and reach.

The values are the cell's constants, copied (the planners import nothing of the cell, hence no MuJoCo);
`tests/control/planners/test_hand.py` checks that they agree with the cell's. Hand frame: x along the
fingers' length (the hand's yaw), y the jaws' closing axis, z up; lengths in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from heapseg.vocabulary import Tool

HalfSize = tuple[float, float]
"""Half sizes along a push and across it, metres."""


@dataclass(frozen=True)
class Pusher:
    """What of the hand pushes at an edge, and what rides above it: footprints in the push's frame (along
    the push, across it), the pusher's from its lower edge (the tip) up, the others at a height above it."""

    tool: Tool
    half: HalfSize
    """The part that meets the object: the push tool's blade, the suction cup, the closed fingers."""
    above: tuple[tuple[HalfSize, float], ...]
    """(half sizes, height of its underside above the tip) of each part higher up (fingers, palm)."""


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
    push_opening: float = 0.01
    """`actions.push`: the jaws' opening when the bare gripper pushes (its fingers are the blade)."""

    def pusher(self, tool: str) -> Pusher:
        """The pushing part of `tool` and the parts above it. A held tool's fingers, closed on its handle,
        and the palm ride above the blade or the cup; the bare gripper pushes with its closed fingers (both
        together, across the push), its palm above them."""
        fh0, fh1 = self.finger_half
        palm = (self.palm_half, self.finger_length)
        if tool == Tool.GRIPPER:
            return Pusher(Tool.GRIPPER, (fh0, self.push_opening / 2 + 2 * fh1), (palm,))
        on_handle = ((fh0, self.handle_width / 2 + 2 * fh1), self.finger_above_tool_tip)
        held = (on_handle, (self.palm_half, self.palm_above_tool_tip))
        if tool == Tool.SUCTION:
            return Pusher(Tool.SUCTION, (self.cup_radius, self.cup_radius), held)
        return Pusher(Tool.PUSH_TOOL, (self.blade_half[0], self.blade_half[1]), held)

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
