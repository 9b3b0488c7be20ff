"""From a Look to the automaton's Observation: regions with the attributes the guards and rules read."""

from __future__ import annotations

from collections.abc import Mapping

from heapseg.control.model import Observation, RegionInfo
from heapseg.perception.graphops import top_most
from heapseg.perception.look import LookResult

MAX_JAW_OPENING = 0.12
"""m: a box or tube narrower than this across fits between the open jaws."""
MIN_CUP_FACE = 0.04
"""m: a planar face at least this wide on both sides takes the suction cup (rules 9 and 10)."""


def graspable(shape: str, length: float, width: float) -> bool:
    """Whether some tool can acquire the region, by vision alone: flats and wide planar boxes by suction,
    narrow boxes and tubes by the gripper. A tube too wide for the jaws offers no face for the cup."""
    if shape == "flat":
        return True
    if min(length, width) <= MAX_JAW_OPENING:
        return True
    return shape == "box" and min(length, width) >= MIN_CUP_FACE


def region_infos(look: LookResult) -> tuple[RegionInfo, ...]:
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
                graspable=graspable(shape, r.size[0], r.size[1]),
            )
        )
    return tuple(out)


def observation(
    look: LookResult,
    outcome: str = "none",
    sensors: Mapping[str, float] | None = None,
    tool: str = "none",
    workspace: tuple[float, float] | None = None,
) -> Observation:
    """`workspace`: the half sizes of the tray floor inside its walls (the cell's geometry, which the robot
    knows as it knows its reach), for pushes that respect the walls."""
    return Observation(
        scene=look.state.value,
        regions=region_infos(look),
        edges=tuple((int(u), int(v)) for u, v in look.graph.edges),
        outcome=outcome,
        sensors=dict(sensors or {}),
        tool=tool,
        workspace=workspace,
    )
