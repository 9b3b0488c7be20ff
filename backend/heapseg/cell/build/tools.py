"""Adds the tools to the model: a suction tool and a push tool (the spatula), their rack posts and welds.

Each tool is a free body with two weld equalities: a rack lock (to the world, at its rack place) and a
coupling to the hand (identity pose: the tool's origin is the hand's mount), inactive at first. The suction
cup is a jointless child body with a MuJoCo `adhesion` actuator. What engages, breaks and drives them at run
time is the tool rack's business (`heapseg.cell.tools.ToolRack`).
"""

from __future__ import annotations

import mujoco

from heapseg.cell.build.groups import GROUP_FIXTURE, GROUP_ROBOT
from heapseg.cell.config import CellConfig
from heapseg.vocabulary import Tool

TOOLS = (Tool.SUCTION, Tool.PUSH_TOOL)
TOOL_LENGTH = 0.16
"""Metres from the mount (hand origin) down to the tool tip: the cup's face, the blade's lower edge."""
HANDLE_WIDTH = 0.024
"""The opening of a gripper closed on a tool's handle."""
TOOL_MASS = 0.12
CUP_RADIUS = 0.02
CUP_MARGIN = 0.001
"""Metres: the cup's contact margin, within which the adhesion actuator pulls. Below the thinnest flat (3 mm),
so the cup never reaches through a flat to what lies under it."""
SUCTION_ACTUATOR = "cup_adhesion"
"""The MuJoCo actuator that pulls what the suction cup touches (the vacuum, when on)."""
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
        shaft_bottom = TOOL_LENGTH - (0.01 if tool == Tool.SUCTION else 2 * BLADE_HALF[2])
        body.add_geom(
            name=f"{name}:shaft",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[0.008, (shaft_bottom - 0.03) / 2, 0],
            pos=[0, 0, -(shaft_bottom + 0.03) / 2],
            mass=0.04,
            **common,
        )
        if tool == Tool.SUCTION:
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
            act = spec.add_actuator(
                name=SUCTION_ACTUATOR, target=f"{name}:cup", trntype=mujoco.mjtTrn.mjTRN_BODY
            )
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
