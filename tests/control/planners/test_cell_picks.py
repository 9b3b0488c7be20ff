"""Planned grasps in the simulated cell: where a pick aimed at the centroid across the region's width lands
a finger on a neighbour, the planned grasp lifts the block into the bin."""

from __future__ import annotations

from dataclasses import replace

import pytest

from heapseg.actions import ActionExecutor
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.control.model import ActionRequest, RegionInfo
from heapseg.control.planners import PlanningScene, plan_grasp
from heapseg.perception.look import perceive
from heapseg.scene.spec import ObjectSpec, SceneSpec

CONFIG = CellConfig(sensor=SensorConfig(backend="raycast"))
GAP = 0.004
ROW = SceneSpec(
    "row-of-three",
    objects=tuple(
        ObjectSpec("parcel", (0.06, 0.08, 0.05), (x, 0.0, 0.0255), name=f"block-{i}")
        for i, x in enumerate((-0.06 - GAP, 0.0, 0.06 + GAP))
    ),
)


def pick(request: ActionRequest, region: RegionInfo) -> str:
    with Cell(ROW, CONFIG, seed=0) as cell:
        return ActionExecutor(cell).execute(request, region).event


@pytest.mark.slow
def test_the_middle_block_is_picked_across_its_free_axis() -> None:
    with Cell(ROW, CONFIG, seed=0) as cell:
        image = cell.sense()
    look = perceive(image)
    middle = min(look.regions, key=lambda r: abs(r.centroid[0]) + abs(r.centroid[1]))
    info = RegionInfo(middle.id, str(middle.shape), middle.centroid, middle.size, middle.yaw_deg)
    # As the resolver aims today: the centroid, the jaws across the region's W (between the neighbours).
    today = ActionRequest("pick", tool="gripper", point=middle.centroid, yaw_deg=middle.yaw_deg)
    assert pick(today, info) == "collision"
    best = plan_grasp(PlanningScene.from_look(image, look), middle.id).best
    assert best is not None
    planned = ActionRequest("pick", tool="gripper", point=best.centre, yaw_deg=best.yaw_deg)
    # The pick opens the jaws to the region's W plus 4 cm: ask for the planned opening that way.
    opened = replace(info, size=(middle.size[0], best.opening - 0.04, middle.size[2]))
    assert pick(planned, opened) == "picked"
