"""Runtime handle on the tools: the rack locks, the couplings, the magazine of spares and the vacuum sensor.

Exactly one of a tool's two welds (see `heapseg.cell.build.tools`) is active while the tool is racked or held;
neither once it is lost, and it falls. The coupling engages only when the mount is within `COUPLE_TOLERANCE`
of the tool (a mechanical fact, not a sensing one) and breaks when the torque it carries exceeds the holding
limit (see `heapseg.actions.supervision`) or when the jaws open off the handle (see
`heapseg.cell.robot.Robot.set_jaws`). The rack has a magazine of spares: a lost tool is replaced (the lost
copy taken away) when the rack is next asked for it.

The suction cup's seal depends on what it touches: the vacuum sensor's reading is computed from the cup's
contacts and the material of the touched object (`porous`, `hole`: leak; `cavity`: an intermediate vacuum
that still holds).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType

import mujoco
import numpy as np

from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.build.robot import HAND
from heapseg.cell.build.tools import CUP_MARGIN, SUCTION_ACTUATOR, TOOLS, rack_pose, tool_body
from heapseg.cell.config import CellConfig, RobotConfig
from heapseg.cell.physics import object_geoms
from heapseg.vocabulary import Tool

COUPLE_TOLERANCE = 0.006
"""Metres between the mount and a tool's origin within which the coupling (or the rack lock) engages."""


@dataclass(frozen=True)
class ToolState:
    """The cell's (not the robot's) record of a tool: racked, held or lost, and the spares left."""

    racked: bool = True
    coupled: bool = False
    spares: int = 0


@dataclass(frozen=True)
class ToolRackState:
    """A snapshot of the rack's Python-side state (its welds are MuJoCo's, in the cell's physics state)."""

    tools: Mapping[str, ToolState]
    vacuum_on: bool


class ToolRack:
    """Runtime handle on the tools: couplings, rack locks, the magazine and the vacuum sensor."""

    def __init__(
        self, m: mujoco.MjModel, d: mujoco.MjData, config: CellConfig, objects: list[ObjectEntry]
    ) -> None:
        self.m, self.d, self.config = m, d, config
        rc: RobotConfig = config.robot
        self.rc = rc
        self.body: dict[str, int] = {
            t: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, tool_body(t)) for t in TOOLS
        }
        eq = mujoco.mjtObj.mjOBJ_EQUALITY
        self.lock: dict[str, int] = {t: mujoco.mj_name2id(m, eq, f"{tool_body(t)}:rack") for t in TOOLS}
        self.couple_eq: dict[str, int] = {t: mujoco.mj_name2id(m, eq, f"{tool_body(t)}:hand") for t in TOOLS}
        self.state: dict[str, ToolState] = {t: ToolState(spares=rc.tool_spares) for t in TOOLS}
        self.hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, HAND)
        self.cup_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{tool_body(Tool.SUCTION)}:cup")
        self.suction_act = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, SUCTION_ACTUATOR)
        self.material: dict[int, str] = {}
        for e in objects:
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, e.body)
            kind = "leak" if (e.spec.porous or e.spec.hole) else ("cavity" if e.spec.cavity else "sealed")
            for g in object_geoms(m, b):
                self.material[int(g)] = kind
        self.vacuum_on = False

    # --- snapshots --------------------------------------------------------------------------------------
    def snapshot(self) -> ToolRackState:
        return ToolRackState(MappingProxyType(dict(self.state)), self.vacuum_on)

    def restore(self, state: ToolRackState) -> None:
        self.state = dict(state.tools)
        self.vacuum_on = state.vacuum_on

    # --- couplings and rack -----------------------------------------------------------------------------
    def coupled(self) -> str | None:
        for t in TOOLS:
            if self.d.eq_active[self.couple_eq[t]]:
                return t
        return None

    def couple(self, tool: str) -> bool:
        """Engage the coupling if the tool's mount is at the hand's; release the rack lock."""
        gap = np.linalg.norm(self.d.xpos[self.body[tool]] - self.d.xpos[self.hand])
        if gap > COUPLE_TOLERANCE:
            return False
        self.d.eq_active[self.couple_eq[tool]] = 1
        self.state[tool] = replace(self.state[tool], coupled=True)
        return True

    def unlock(self, tool: str) -> None:
        self.d.eq_active[self.lock[tool]] = 0
        self.state[tool] = replace(self.state[tool], racked=False)

    def decouple(self, tool: str) -> None:
        """Release the coupling; the tool falls from where it is.

        Held still, the tool's sleep countdown ran out (only the weld to the never-sleeping wrist kept it
        awake), so MuJoCo would put it to sleep in mid-air at the next step: the countdown starts over.
        """
        self.d.eq_active[self.couple_eq[tool]] = 0
        self.state[tool] = replace(self.state[tool], coupled=False)
        tree = int(self.m.body_treeid[self.body[tool]])
        if self.d.tree_asleep[tree] < 0:
            self.d.tree_asleep[tree] = -mujoco.mjMINAWAKE

    def lock_in_rack(self, tool: str) -> bool:
        """Engage the rack lock if the tool is at its rack place."""
        want = np.array(rack_pose(self.config, tool))
        if np.linalg.norm(self.d.xpos[self.body[tool]] - want) > COUPLE_TOLERANCE:
            return False
        self.d.eq_active[self.lock[tool]] = 1
        self.state[tool] = replace(self.state[tool], racked=True)
        return True

    def restock(self, tool: str) -> bool:
        """The magazine replaces a lost tool (neither racked nor coupled) if a spare is left."""
        st = self.state[tool]
        if st.racked or st.coupled:
            return True
        if st.spares <= 0:
            return False
        adr = int(self.m.jnt_qposadr[self.m.body_jntadr[self.body[tool]]])
        dof = int(self.m.jnt_dofadr[self.m.body_jntadr[self.body[tool]]])
        self.d.qpos[adr : adr + 3] = rack_pose(self.config, tool)
        self.d.qpos[adr + 3 : adr + 7] = [1, 0, 0, 0]
        self.d.qvel[dof : dof + 6] = 0
        self.d.eq_active[self.lock[tool]] = 1
        self.state[tool] = replace(st, spares=st.spares - 1, racked=True)
        mujoco.mj_forward(self.m, self.d)
        return True

    # --- vacuum -----------------------------------------------------------------------------------------
    def set_vacuum(self, on: bool) -> None:
        self.vacuum_on = on
        self.d.ctrl[self.suction_act] = 0.0

    def seal(self) -> str:
        """What the cup's face touches: 'none', 'leak', 'cavity' or 'sealed' (the tray counts as sealed)."""
        best = "none"
        rank = {"none": 0, "leak": 1, "cavity": 2, "sealed": 3}
        for i in range(self.d.ncon):
            c = self.d.contact[i]
            if self.cup_geom not in (c.geom1, c.geom2) or c.dist > CUP_MARGIN:
                continue
            other = int(c.geom2 if c.geom1 == self.cup_geom else c.geom1)
            kind = self.material.get(other, "sealed")
            if kind == "leak":
                return "leak"
            if rank[kind] > rank[best]:
                best = kind
        return best

    def update_vacuum(self) -> float:
        """Drive the cup from the seal and return the vacuum reading, kPa below ambient."""
        if not self.vacuum_on or not self.state[Tool.SUCTION].coupled:
            self.d.ctrl[self.suction_act] = 0.0
            return 0.0
        seal = self.seal()
        reading = {
            "none": 0.0,
            "leak": self.rc.vacuum_leak,
            "cavity": self.rc.vacuum_cavity,
            "sealed": self.rc.vacuum_sealed,
        }[seal]
        self.d.ctrl[self.suction_act] = 1.0 if reading >= self.rc.vacuum_hold else 0.0
        return reading
