"""The tools (a suction tool and a push tool, the spatula), their rack, the couplings and the vacuum sensor.

Each tool is a free body with two weld equalities: a rack lock (to the world, at its rack place) and a
coupling to the hand (identity pose: the tool's origin is the hand's mount). Exactly one is active while the
tool is racked or held; neither once it is lost, and it falls. The coupling engages only when the mount is
within `COUPLE_TOLERANCE` of the tool (a mechanical fact, not a sensing one) and breaks when the torque it
carries exceeds the holding limit (see `heapseg.actions.supervision`) or when the jaws open off the handle
(see `heapseg.cell.manipulator.Robot.set_jaws`). The rack has a magazine of spares:
a lost tool is replaced (the lost copy taken away) when the rack is next asked for it.

The suction cup is a jointless child body with a MuJoCo `adhesion` actuator. Its seal depends on what it
touches: the vacuum sensor's reading is computed from the cup's contacts and the material of the touched
object (`porous`, `hole`: leak; `cavity`: an intermediate vacuum that still holds).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from heapseg.cell.config import CellConfig, RobotConfig
from heapseg.cell.model import GROUP_FIXTURE, GROUP_ROBOT, ObjectEntry

TOOLS = ("suction", "push_tool")
TOOL_LENGTH = 0.16
"""Metres from the mount (hand origin) down to the tool tip: the cup's face, the blade's lower edge."""
HANDLE_WIDTH = 0.024
"""The opening of a gripper closed on a tool's handle."""
HANDLE_TOLERANCE = 0.004
"""Metres either side of `HANDLE_WIDTH` within which the jaws are on the handle; opened wider, they let go."""
TOOL_MASS = 0.12
COUPLE_TOLERANCE = 0.006
CUP_RADIUS = 0.02
CUP_MARGIN = 0.001
"""Metres: the cup's contact margin, within which the adhesion actuator pulls. Below the thinnest flat (3 mm),
so the cup never reaches through a flat to what lies under it."""
BLADE_HALF = (0.004, 0.04, 0.015)
"""Half sizes of the push tool's blade: thickness (along the tool's x, the push direction), width, height."""


def tool_body(tool: str) -> str:
    return f"tool:{tool}"


def rack_pose(config: CellConfig, tool: str) -> tuple[float, float, float]:
    """Where the tool's origin is while it is racked: its tip on the rack site."""
    x, y, z = dict(config.rack_places)[tool]
    return (x, y, z + TOOL_LENGTH)


def add_tools(spec: mujoco.MjSpec, config: CellConfig, hand: str, hand_bodies: tuple[str, ...]) -> None:
    """The tool bodies at their rack places, their welds, the cup's adhesion actuator, the rack posts."""
    blue = [0.25, 0.45, 0.75, 1]
    for tool in TOOLS:
        pos = rack_pose(config, tool)
        name = tool_body(tool)
        body = spec.worldbody.add_body(name=name, pos=list(pos))
        body.add_freejoint(name=f"{name}:free")
        common = dict(group=GROUP_ROBOT, rgba=blue)
        body.add_geom(
            name=f"{name}:flange",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.02, 0.02, 0.005],
            pos=[0, 0, -0.025],
            mass=0.04,
            **common,
        )
        body.add_geom(
            name=f"{name}:handle",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.01, HANDLE_WIDTH / 2, 0.02],
            pos=[0, 0, -0.05],
            mass=0.02,
            contype=0,
            conaffinity=0,
            **common,
        )
        shaft_bottom = TOOL_LENGTH - (0.01 if tool == "suction" else 2 * BLADE_HALF[2])
        body.add_geom(
            name=f"{name}:shaft",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.008, (shaft_bottom - 0.03) / 2, 0],
            pos=[0, 0, -(shaft_bottom + 0.03) / 2],
            mass=0.04,
            **common,
        )
        if tool == "suction":
            cup = body.add_body(name=f"{name}:cup", pos=[0, 0, -(TOOL_LENGTH - 0.005)])
            cup.add_geom(
                name=f"{name}:cup",
                type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[CUP_RADIUS, 0.005, 0],
                mass=0.02,
                margin=CUP_MARGIN,
                gap=CUP_MARGIN,
                friction=[1.0, 0.01, 0.0001],
                condim=4,
                group=GROUP_ROBOT,
                rgba=[0.15, 0.15, 0.15, 1],
            )
            act = spec.add_actuator(name="suction", target=f"{name}:cup", trntype=mujoco.mjtTrn.mjTRN_BODY)
            act.set_to_adhesion(gain=config.robot.suction_force)
            act.ctrlrange = [0, 1]
            for other in hand_bodies:
                spec.add_exclude(bodyname1=f"{name}:cup", bodyname2=other)
        else:
            body.add_geom(
                name=f"{name}:blade",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=list(BLADE_HALF),
                pos=[0, 0, -(TOOL_LENGTH - BLADE_HALF[2])],
                mass=0.02,
                friction=[0.3, 0.005, 0.0001],
                **common,
            )
        for other in hand_bodies:
            spec.add_exclude(bodyname1=name, bodyname2=other)
        lock = spec.add_equality(
            name=f"{name}:rack", type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY, name1=name
        )
        lock.data = [*pos, 0, 0, 0, 1, 0, 0, 0, 1, 0]  # anchor at the rack pose (world frame)
        couple = spec.add_equality(
            name=f"{name}:hand",
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=name,
            name2=hand,
            active=False,
        )
        couple.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0]
        couple.solref = [0.01, 1.0]
        rx, ry, rz = dict(config.rack_places)[tool]
        spec.worldbody.add_geom(
            name=f"rack:{tool}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.03, 0.03, 0.005],
            pos=[rx, ry, rz - 0.01],
            contype=0,
            conaffinity=0,
            group=GROUP_FIXTURE,
            rgba=[0.4, 0.4, 0.45, 1],
        )


@dataclass
class ToolState:
    """The cell's (not the robot's) record of a tool: racked, held or lost, and the spares left."""

    racked: bool = True
    coupled: bool = False
    spares: int = 0


class ToolRack:
    """Runtime handle on the tools: couplings, rack locks, the magazine and the vacuum sensor."""

    def __init__(
        self, m: mujoco.MjModel, d: mujoco.MjData, config: CellConfig, objects: list[ObjectEntry]
    ) -> None:
        self.m, self.d, self.config = m, d, config
        rc: RobotConfig = config.robot
        self.rc = rc
        self.body = {t: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, tool_body(t)) for t in TOOLS}
        eq = mujoco.mjtObj.mjOBJ_EQUALITY
        self.lock = {t: mujoco.mj_name2id(m, eq, f"{tool_body(t)}:rack") for t in TOOLS}
        self.couple_eq = {t: mujoco.mj_name2id(m, eq, f"{tool_body(t)}:hand") for t in TOOLS}
        self.state = {t: ToolState(spares=rc.tool_spares) for t in TOOLS}
        self.hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "hand")
        self.cup_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "tool:suction:cup")
        self.suction_act = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "suction")
        self.material: dict[int, str] = {}
        for e in objects:
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, e.body)
            kind = "leak" if (e.spec.porous or e.spec.hole) else ("cavity" if e.spec.cavity else "sealed")
            for g in np.flatnonzero(m.geom_bodyid == b):
                self.material[int(g)] = kind
        self.vacuum_on = False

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
        self.state[tool].coupled = True
        return True

    def unlock(self, tool: str) -> None:
        self.d.eq_active[self.lock[tool]] = 0
        self.state[tool].racked = False

    def decouple(self, tool: str) -> None:
        """Release the coupling; the tool falls from where it is.

        Held still, the tool's sleep countdown ran out (only the weld to the never-sleeping wrist kept it
        awake), so MuJoCo would put it to sleep in mid-air at the next step: the countdown starts over.
        """
        self.d.eq_active[self.couple_eq[tool]] = 0
        self.state[tool].coupled = False
        tree = int(self.m.body_treeid[self.body[tool]])
        if self.d.tree_asleep[tree] < 0:
            self.d.tree_asleep[tree] = -mujoco.mjMINAWAKE

    def lock_in_rack(self, tool: str) -> bool:
        """Engage the rack lock if the tool is at its rack place."""
        want = np.array(rack_pose(self.config, tool))
        if np.linalg.norm(self.d.xpos[self.body[tool]] - want) > COUPLE_TOLERANCE:
            return False
        self.d.eq_active[self.lock[tool]] = 1
        self.state[tool].racked = True
        return True

    def restock(self, tool: str) -> bool:
        """The magazine replaces a lost tool (neither racked nor coupled) if a spare is left."""
        st = self.state[tool]
        if st.racked or st.coupled:
            return True
        if st.spares <= 0:
            return False
        st.spares -= 1
        adr = int(self.m.jnt_qposadr[self.m.body_jntadr[self.body[tool]]])
        dof = int(self.m.jnt_dofadr[self.m.body_jntadr[self.body[tool]]])
        self.d.qpos[adr : adr + 3] = rack_pose(self.config, tool)
        self.d.qpos[adr + 3 : adr + 7] = [1, 0, 0, 0]
        self.d.qvel[dof : dof + 6] = 0
        self.d.eq_active[self.lock[tool]] = 1
        st.racked = True
        mujoco.mj_forward(self.m, self.d)
        return True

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
        if not self.vacuum_on or not self.state["suction"].coupled:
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
