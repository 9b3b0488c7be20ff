"""What the page draws of a plan: finger footprints, the seal and the cup's rim, the pusher's way; rejected
candidates labelled with their reason; the same shapes in the plan's trace record."""

from __future__ import annotations

import json
import math

import numpy as np

from heapseg.control.planners import Rejection, plan_grasp, plan_push, plan_suction
from heapseg.control.planners.drawing import CUP_RIM_POINTS, PlanShape, plan_record, shapes_of
from perception.synthetic import Box

from ._staging import region_at, stage

GAP = 0.004


def row_of_three() -> list[Box]:
    return [Box.resting(x, 0.0, (0.06, 0.08, 0.05)) for x in (-0.06 - GAP, 0.0, 0.06 + GAP)]


def centre_of(shape: PlanShape) -> np.ndarray:
    return np.mean(np.array(shape.points), axis=0)


def test_a_grasp_draws_two_finger_footprints_on_the_free_sides_and_the_rejected_ones_with_their_reason() -> (
    None
):
    scene, look = stage(row_of_three())
    plan = plan_grasp(scene, region_at(look, 0.0, 0.0).id)
    assert plan.best is not None
    shapes = shapes_of(plan)
    fingers = [s for s in shapes if s.chosen and s.kind == "polygon"]
    assert len(fingers) == 2 and all(len(f.points) >= 4 for f in fingers)
    # The neighbours stand along x: the chosen fingers come down beside the block along y, not on them.
    for f in fingers:
        x, y, z = centre_of(f)
        assert abs(x) < 0.02 and abs(y) > 0.04
        assert math.isclose(z, plan.best.tip_z, abs_tol=1e-6)
    rejected = [s for s in shapes if not s.chosen]
    assert rejected and all(s.label.startswith("rejected: ") for s in rejected)
    assert any(str(Rejection.FINGER_ON_OBJECT) in s.label for s in rejected)


def test_a_seal_draws_its_point_and_the_cups_rim_around_it() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.08, 0.10, 0.04))])
    plan = plan_suction(scene, look.regions[0].id)
    assert plan.best is not None
    point, rim = (s for s in shapes_of(plan) if s.chosen)
    assert point.kind == "point" and point.points == (plan.best.point,)
    assert rim.kind == "polygon" and len(rim.points) == CUP_RIM_POINTS
    for p in rim.points:
        distance = math.dist(p[:2], plan.best.point[:2])
        assert math.isclose(distance, plan.best.cup_radius, rel_tol=1e-6)


def test_a_push_draws_the_pusher_down_and_stopped_along_its_path_from_its_contact() -> None:
    scene, look = stage(row_of_three())
    plan = plan_push(scene, region_at(look, 0.0, 0.0).id, (0.0, 1.0))
    assert plan.best is not None
    chosen = {
        s.label.split(" ")[0] if s.kind == "polygon" else s.kind: s for s in shapes_of(plan) if s.chosen
    }
    path = chosen["path"]
    assert path.points == (plan.best.descent, plan.best.end)
    down, stops = (s for s in shapes_of(plan) if s.chosen and s.label.startswith(str(plan.tool)))
    # The pusher stops further along the push direction than where it came down, by the path's length.
    travelled = centre_of(stops) - centre_of(down)
    assert travelled[1] > 0.0
    assert math.isclose(
        float(np.linalg.norm(travelled[:2])), math.dist(path.points[0][:2], path.points[1][:2]), rel_tol=0.05
    )
    assert chosen["point"].points == (plan.best.contact,)


def test_the_trace_record_of_a_plan_holds_its_shapes_as_plain_json() -> None:
    scene, look = stage(row_of_three())
    plan = plan_grasp(scene, region_at(look, 0.0, 0.0).id)
    record = json.loads(json.dumps(plan_record(plan)))
    assert record["tool"] == str(plan.tool) and record["chosen"] is not None
    assert record["shapes"] == [s.to_json() for s in shapes_of(plan)]
    assert record["rejected"][str(Rejection.FINGER_ON_OBJECT)] >= 1
