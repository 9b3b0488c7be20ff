"""Runtime handle on the manipulator: wrist targets, jaw commands and the contact sensors' readings.

The `Robot` holds the robot's own state (the tool it believes it holds, whether its sensor is damaged);
everything it reports comes from sensors (`d.sensordata`) and its own commands, never from object truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.build.robot import FINGER_TIP, HAND, JAWS, SENSORS, WRIST, WRIST_SITE, WRIST_TARGET
from heapseg.cell.build.tools import HANDLE_WIDTH, TOOL_LENGTH
from heapseg.cell.config import CellConfig
from heapseg.cell.tools import ToolRack, ToolRackState
from heapseg.vocabulary import Tool

GRAVITY = 9.81
HANDLE_TOLERANCE = 0.004
"""Metres either side of `HANDLE_WIDTH` within which the jaws are on the handle; opened wider, they let go."""

Readings = dict[str, float]


def yaw_quat(yaw_deg: float) -> NDArray[np.float64]:
    half = math.radians(yaw_deg) / 2
    return np.array([math.cos(half), 0.0, 0.0, math.sin(half)])


@dataclass(frozen=True)
class RobotState:
    """A snapshot of the robot's own state (its beliefs and counts) and its tool rack's."""

    tool: str
    tool_weight: float
    damaged: bool
    yaw: float
    vacuum: float
    placed: int
    tools: ToolRackState


class Robot:
    """The arm, the gripper and the tools of one cell. Create after compiling, before building the heap."""

    def __init__(
        self, m: mujoco.MjModel, d: mujoco.MjData, config: CellConfig, objects: list[ObjectEntry]
    ) -> None:
        self.m, self.d, self.config = m, d, config
        self.rc = config.robot
        body = mujoco.mjtObj.mjOBJ_BODY
        self.mocap = int(m.body_mocapid[mujoco.mj_name2id(m, body, WRIST_TARGET)])
        self.wrist = mujoco.mj_name2id(m, body, WRIST)
        self.hand = mujoco.mj_name2id(m, body, HAND)
        self.site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, WRIST_SITE)
        self.jaw_act = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, j) for j in JAWS]
        self._adr = {}
        for name in SENSORS:
            sid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, name)
            self._adr[name] = (int(m.sensor_adr[sid]), int(m.sensor_dim[sid]))
        self.tools = ToolRack(m, d, config, objects)
        self.tool: str = Tool.GRIPPER
        """The tool the robot believes it holds: a `Tool`."""
        self.tool_weight = 0.0
        """N, the held tool's weight as measured when it was fetched."""
        self.damaged = False
        self.yaw = 0.0
        self.vacuum = 0.0
        self.placed = 0
        """Objects this robot has let go over the bin (it spreads its drops over the bin's floor)."""
        self.park()
        self.bare_force = np.array([0.0, 0.0, float(m.body_subtreemass[self.hand]) * GRAVITY])
        """Wrist force of the bare hand at rest (its calibrated weight): the tare of every weighing."""

    # --- snapshots --------------------------------------------------------------------------------------
    def snapshot(self) -> RobotState:
        return RobotState(
            self.tool,
            self.tool_weight,
            self.damaged,
            self.yaw,
            self.vacuum,
            self.placed,
            self.tools.snapshot(),
        )

    def restore(self, state: RobotState) -> None:
        self.tool, self.tool_weight, self.damaged = state.tool, state.tool_weight, state.damaged
        self.yaw, self.vacuum, self.placed = state.yaw, state.vacuum, state.placed
        self.tools.restore(state.tools)

    # --- commands ---------------------------------------------------------------------------------------
    def park(self) -> None:
        """Teleport the arm to home with the jaws open (only when building the cell)."""
        home = np.array(self.rc.home)
        self.d.mocap_pos[self.mocap] = home
        self.d.mocap_quat[self.mocap] = yaw_quat(0.0)
        adr = int(self.m.jnt_qposadr[self.m.body_jntadr[self.wrist]])
        self.d.qpos[adr : adr + 3] = home
        self.d.qpos[adr + 3 : adr + 7] = [1, 0, 0, 0]
        for j, a in zip(JAWS, self.jaw_act, strict=True):
            jid = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, j)
            self.d.qpos[self.m.jnt_qposadr[jid]] = self.rc.max_opening / 2
            self.d.ctrl[a] = self.rc.max_opening / 2
        mujoco.mj_forward(self.m, self.d)

    @property
    def target(self) -> NDArray[np.float64]:
        return np.array(self.d.mocap_pos[self.mocap])

    def set_target(self, pos: NDArray[np.float64], yaw_deg: float) -> None:
        self.d.mocap_pos[self.mocap] = pos
        self.d.mocap_quat[self.mocap] = yaw_quat(yaw_deg)
        self.yaw = yaw_deg

    def set_jaws(self, opening: float) -> None:
        half = float(np.clip(opening / 2, 0.0, self.rc.max_opening / 2))
        for a in self.jaw_act:
            self.d.ctrl[a] = half
        self._let_go_of_handle()

    def set_jaw(self, side: int, half: float) -> None:
        """Command one jaw (0: left, 1: right) to `half`, its face's distance from the hand's centre."""
        self.d.ctrl[self.jaw_act[side]] = float(np.clip(half, 0.0, self.rc.max_opening / 2))
        self._let_go_of_handle()

    def _let_go_of_handle(self) -> None:
        """A tool is held by the jaws closed on its handle (the coupling weld stands for that grip, the handle
        has no contacts): jaws commanded open off the handle release the coupling, and the tool falls. This
        holds whatever the robot believes, so a tool it wrongly thinks lost does not ride along unseen."""
        held = self.tools.coupled()
        if held is not None and self.jaw_command() > HANDLE_WIDTH + HANDLE_TOLERANCE:
            self.tools.decouple(held)

    def jaw_command(self) -> float:
        return float(sum(self.d.ctrl[a] for a in self.jaw_act))

    # --- robot state ------------------------------------------------------------------------------------
    @property
    def tip_offset(self) -> float:
        """Metres from the wrist (mount) down to the working tip of what is held."""
        return FINGER_TIP if self.tool == Tool.GRIPPER else TOOL_LENGTH

    def wrist_pos(self) -> NDArray[np.float64]:
        return np.array(self.d.xpos[self.hand])

    def reachable(self, x: float, y: float, tip_z: float) -> bool:
        """Whether the tip can be put at (x, y, tip_z): inside the horizontal radius and the height range."""
        bx, by = self.rc.base
        lo, hi = self.rc.reach_z
        return math.hypot(x - bx, y - by) <= self.rc.reach_radius and lo <= tip_z <= hi

    def over_tray(self) -> bool:
        hx, hy = self.config.inner_half
        p = self.wrist_pos()
        return abs(p[0]) < hx + 0.02 and abs(p[1]) < hy + 0.02

    # --- sensors ----------------------------------------------------------------------------------------
    def _sensor(self, name: str) -> NDArray[np.float64]:
        a, n = self._adr[name]
        return np.array(self.d.sensordata[a : a + n])

    def wrench(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Wrist force and torque in the world frame: what the wrist holds up (a hanging load reads +z)."""
        rot = self.d.site_xmat[self.site].reshape(3, 3)
        return rot @ self._sensor("wrist_force"), rot @ self._sensor("wrist_torque")

    def opening(self) -> float:
        return float(self._sensor("jaw_l_pos")[0] + self._sensor("jaw_r_pos")[0])

    def jaw_positions(self) -> tuple[float, float]:
        """Each jaw face's distance from the hand's centre (the finger position sensors), metres."""
        return float(self._sensor("jaw_l_pos")[0]), float(self._sensor("jaw_r_pos")[0])

    def jaw_forces(self) -> tuple[float, float]:
        """Force across each jaw's face (the pads' sensors' closing-axis component), N."""
        return abs(float(self._sensor("pad_l_force")[1])), abs(float(self._sensor("pad_r_force")[1]))

    def handle_held(self) -> bool:
        """Finger position sensor: the jaws closed on a tool handle."""
        return abs(self.opening() - HANDLE_WIDTH) < HANDLE_TOLERANCE

    def base_force(self) -> NDArray[np.float64]:
        """The wrist force of the hand and its tool alone (the tare for weighing a held object)."""
        base = self.bare_force.copy()
        if self.tool != Tool.GRIPPER:
            base[2] += self.tool_weight
        return base

    def readings(self, tare: NDArray[np.float64] | None = None) -> Readings:
        """The sensor readings in the vocabulary's names; `weight` is the load relative to `tare`."""
        f, t = self.wrench()
        left, right = self.jaw_forces()
        weight = float(f[2] - tare[2]) if tare is not None else 0.0
        return {
            "wrist_force": float(np.linalg.norm(f)),
            "wrist_torque": float(np.linalg.norm(t)),
            "jaw_force_left": left,
            "jaw_force_right": right,
            "opening": self.opening(),
            "vacuum": self.vacuum,
            "weight": weight,
        }
