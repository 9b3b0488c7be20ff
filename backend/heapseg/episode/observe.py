"""From a Look to the automaton's Observation: regions with the attributes the guards and rules read."""

from __future__ import annotations

from collections.abc import Mapping

from heapseg.actions.pick import OPEN_CLEARANCE
from heapseg.cell.config import RobotConfig
from heapseg.control.model import Observation, RegionInfo
from heapseg.control.planners.planner import Planner
from heapseg.perception.graphops import top_most
from heapseg.perception.look import LookResult
from heapseg.vocabulary import Shape

JAW_OPENING = RobotConfig.max_opening
"""m: the jaws' full opening (the cell's default robot)."""
MIN_CUP_FACE = 0.04
"""m: a planar face at least this wide on both sides takes the suction cup (rules 9 and 10)."""


def graspable(shape: str, length: float, width: float, jaw_opening: float = JAW_OPENING) -> bool:
    """Whether some tool can acquire the region, by vision alone: flats and wide planar boxes by suction,
    boxes and tubes that fit between the open jaws (`jaw_opening` less the clearance a grasp opens them by)
    by the gripper. A tube too wide for the jaws offers no face for the cup."""
    if shape == Shape.FLAT:
        return True
    if min(length, width) <= jaw_opening - OPEN_CLEARANCE:
        return True
    return shape == Shape.BOX and min(length, width) >= MIN_CUP_FACE


def region_infos(look: LookResult, jaw_opening: float = JAW_OPENING) -> tuple[RegionInfo, ...]:
    top = set(top_most(look.graph))
    out = []
    for r in look.regions:
        shape = str(r.shape)
        covered = look.graph.in_degree(r.id) > 0
        out.append(
            RegionInfo(
                id=r.id,
                shape=shape,
                centroid=(float(r.centroid[0]), float(r.centroid[1]), float(r.centroid[2])),
                size=(float(r.size[0]), float(r.size[1]), float(r.size[2])),
                yaw_deg=r.yaw_deg,
                normal=(float(r.normal[0]), float(r.normal[1]), float(r.normal[2])),
                topmost=r.id in top,
                partially_visible=covered,
                graspable=graspable(shape, r.size[0], r.size[1], jaw_opening),
            )
        )
    return tuple(out)


def observation(
    look: LookResult,
    outcome: str = "none",
    sensors: Mapping[str, float] | None = None,
    tool: str = "none",
    workspace: tuple[float, float] | None = None,
    jaw_opening: float = JAW_OPENING,
    planner: Planner | None = None,
) -> Observation:
    """`workspace`: the half sizes of the tray floor inside its walls (the cell's geometry, which the robot
    knows as it knows its reach), for pushes that respect the walls; `jaw_opening`: the robot's, for what
    the gripper can take; `planner`: the planners on the Look's range image."""
    return Observation(
        scene=look.state.value,
        regions=region_infos(look, jaw_opening),
        edges=tuple((int(u), int(v)) for u, v in look.graph.edges),
        outcome=outcome,
        sensors=dict(sensors or {}),
        tool=tool,
        workspace=workspace,
        planner=planner,
    )
