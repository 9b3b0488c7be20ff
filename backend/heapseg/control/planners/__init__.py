"""Planners for the manipulation actions: where to grasp, seal or push, from one Look's range image.

Pure numpy and OpenCV (no MuJoCo): after a Look, build a `PlanningScene` once, then ask each planner about a
region. Every planner returns its best plan (or none, with why) and the candidates it weighed, each with
a score in [0, 1] comparable across planners::

    scene = PlanningScene.from_look(image, look)       # the height map, once per Look
    plan_grasp(scene, region_id) -> GraspPlan          # gripper: yaw, opening, depth, finger footprints
    plan_suction(scene, region_id) -> SuctionPlan      # suction: seal point, normal, expected seal
    plan_push(scene, region_id, direction) -> PushPlan # push tool: contact, descent, direction, length
"""

from heapseg.control.planners.grasp import plan_grasp
from heapseg.control.planners.hand import DEFAULT_HAND, HandGeometry
from heapseg.control.planners.heightmap import HeightMap, build_height_map
from heapseg.control.planners.params import DEFAULT_PARAMS, PlannerParams
from heapseg.control.planners.plans import (
    Grasp,
    GraspPlan,
    PlanningError,
    Push,
    PushPlan,
    Rejection,
    Seal,
    SuctionPlan,
)
from heapseg.control.planners.push import plan_push
from heapseg.control.planners.scene import PlanningScene, Target
from heapseg.control.planners.suction import plan_suction

__all__ = [
    "DEFAULT_HAND",
    "DEFAULT_PARAMS",
    "Grasp",
    "GraspPlan",
    "HandGeometry",
    "HeightMap",
    "PlannerParams",
    "PlanningError",
    "PlanningScene",
    "Push",
    "PushPlan",
    "Rejection",
    "Seal",
    "SuctionPlan",
    "Target",
    "build_height_map",
    "plan_grasp",
    "plan_push",
    "plan_suction",
]
